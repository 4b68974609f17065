#include "gmi/interp/pose_kernel.hpp"

#include <Eigen/LU>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <limits>

#include "gmi/core/error.hpp"
#include "gmi/geostat/cv.hpp"
#include "gmi/geostat/trend.hpp"
#include "gmi/geostat/variogram.hpp"

namespace gmi {

namespace {

struct LinearFit {
  double theta0 = 0, theta1 = 0, loss = std::numeric_limits<double>::infinity();
};

// For fixed theta2: min sum w (g - theta0 - theta1 f)^2 over theta0, theta1 >= 0.
LinearFit fit_linear(const Eigen::VectorXd& f, const Eigen::VectorXd& g, const Eigen::VectorXd& w,
                     bool nugget) {
  auto loss = [&](double a, double b) {
    return (w.array() * (g.array() - a - b * f.array()).square()).sum();
  };
  LinearFit best;
  auto consider = [&](double a, double b) {
    if (a < 0 || b < 0) return;
    double l = loss(a, b);
    if (l < best.loss) best = {a, b, l};
  };
  const double sw = w.sum(), sf = w.dot(f), sg = w.dot(g);
  const double sff = (w.array() * f.array().square()).sum(),
               sfg = (w.array() * f.array() * g.array()).sum();
  // theta0 = 0: theta1 = sfg / sff.
  if (sff > 0) consider(0, std::max(0.0, sfg / sff));
  if (nugget) {
    const double det = sw * sff - sf * sf;
    if (std::abs(det) > 1e-300) consider((sg * sff - sf * sfg) / det, (sw * sfg - sf * sg) / det);
    if (sw > 0) consider(std::max(0.0, sg / sw), 0);
  }
  return best;
}

}  // namespace

geostat::VariogramModel fit_shape(const Eigen::Ref<const Eigen::VectorXd>& centers,
                                  const Eigen::Ref<const Eigen::VectorXd>& gamma,
                                  const Eigen::Ref<const Eigen::VectorXd>& counts,
                                  const geostat::VariogramShape& shape, double h_min, double h_hi,
                                  bool nugget, bool relative_weights) {
  // Non-empty bins with a positive estimate.
  std::vector<Eigen::Index> keep;
  for (Eigen::Index k = 0; k < gamma.size(); ++k)
    if (counts[k] > 0 && gamma[k] > 0) keep.push_back(k);
  const auto B = static_cast<Eigen::Index>(keep.size());
  if (B == 0) return geostat::VariogramModel::from(shape, 0, 1, h_hi);
  Eigen::VectorXd h(B), g(B), w(B), f(B);
  for (Eigen::Index b = 0; b < B; ++b) {
    h[b] = centers[keep[b]];
    g[b] = gamma[keep[b]];
    w[b] = relative_weights ? counts[keep[b]] / (g[b] * g[b]) : counts[keep[b]];
  }
  // f: the unit-sill, nugget-free model of range exp(lr) at the bin centres (the one kernel
  // evaluation of geostat).
  auto eval = [&](double lr) {
    geostat::VariogramModel::from(shape, 0, 1, std::exp(lr)).evaluate(h.array(), f.array());
    return fit_linear(f, g, w, nugget);
  };
  const double lo = std::log(h_min), hi = std::log(h_hi);
  const int grid = 48;
  double best_lr = lo, best = std::numeric_limits<double>::infinity();
  for (int k = 0; k <= grid; ++k) {
    const double lr = lo + (hi - lo) * k / grid;
    const double l = eval(lr).loss;
    if (l < best) best = l, best_lr = lr;
  }
  // Golden section on the bracketing grid cells.
  const double step = (hi - lo) / grid;
  double a = std::max(lo, best_lr - step), b = std::min(hi, best_lr + step);
  const double phi = 0.5 * (std::sqrt(5.0) - 1);
  double x1 = b - phi * (b - a), x2 = a + phi * (b - a);
  double f1 = eval(x1).loss, f2 = eval(x2).loss;
  for (int it = 0; it < 40; ++it) {
    if (f1 < f2) {
      b = x2, x2 = x1, f2 = f1, x1 = b - phi * (b - a), f1 = eval(x1).loss;
    } else {
      a = x1, x1 = x2, f1 = f2, x2 = a + phi * (b - a), f2 = eval(x2).loss;
    }
  }
  double lr = 0.5 * (a + b);
  if (eval(lr).loss > best) lr = best_lr;
  LinearFit lf = eval(lr);
  if (!(lf.theta1 > 0)) lf.theta1 = std::max(lf.theta0, g.maxCoeff()), lf.theta0 = 0;
  return geostat::VariogramModel::from(shape, lf.theta0, lf.theta1, std::exp(lr));
}

std::vector<PoseKernel> fit_pose_kernels(const Eigen::Ref<const Eigen::MatrixXd>& u,
                                         const std::vector<Eigen::MatrixXd>& features,
                                         const geostat::VariogramShape& shape,
                                         const PoseKernelSettings& settings) {
  return fit_pose_kernels(pose_variograms(u, features, settings), shape, settings);
}

PoseVariograms pose_variograms(const Eigen::Ref<const Eigen::MatrixXd>& u,
                               const std::vector<Eigen::MatrixXd>& features,
                               const PoseKernelSettings& settings) {
  const Eigen::Index N = u.rows();
  const int T = static_cast<int>(features.size());
  const int nb = settings.bins;
  geostat::TrendDesign design(u);
  // Pairs and their bins (gstat's upper-inclusive rule over (0, h_max / 2]).
  struct Pair {
    Eigen::Index i, j;
    int bin;
  };
  std::vector<Pair> pairs;
  double h_max = 0;
  for (Eigen::Index i = 0; i < N; ++i)
    for (Eigen::Index j = i + 1; j < N; ++j) h_max = std::max(h_max, (u.row(i) - u.row(j)).norm());
  const double h_step = h_max / (2.0 * nb);
  Eigen::VectorXd centers(nb), counts = Eigen::VectorXd::Zero(nb);
  for (int b = 0; b < nb; ++b) centers[b] = (b + 0.5) * h_step;
  for (Eigen::Index i = 0; i < N; ++i)
    for (Eigen::Index j = i + 1; j < N; ++j) {
      const double h = (u.row(i) - u.row(j)).norm();
      const double b = std::ceil(h / h_step);
      if (h <= 0 || b < 1 || b > nb) continue;
      pairs.push_back({i, j, static_cast<int>(b) - 1});
      counts[static_cast<int>(b) - 1] += 1;
    }
  // Per frame: the bin means of D^2 / 2 (one raw variogram per frame).
  Eigen::MatrixXd raw = Eigen::MatrixXd::Zero(nb, T);
  Eigen::VectorXd overall = Eigen::VectorXd::Zero(T);  // mean D^2 / 2 over all pairs
  for (int t = 0; t < T; ++t) {
    const Eigen::MatrixXd r =
        settings.detrend ? design.residuals(features[t]) : Eigen::MatrixXd(features[t]);
    const double joints = std::max<Eigen::Index>(1, r.cols() / 3);
    for (const Pair& pr : pairs)
      raw(pr.bin, t) += 0.5 * (r.row(pr.i) - r.row(pr.j)).squaredNorm() / joints;
    for (int b = 0; b < nb; ++b)
      if (counts[b] > 0) raw(b, t) /= counts[b];
  }
  PoseVariograms v;
  v.centers = std::move(centers);
  v.counts = std::move(counts);
  v.raw = std::move(raw);
  v.h_max = h_max;
  v.h_step = h_step;
  return v;
}

std::vector<PoseKernel> fit_pose_kernels(const PoseVariograms& v,
                                         const geostat::VariogramShape& shape,
                                         const PoseKernelSettings& settings) {
  const int T = static_cast<int>(v.raw.cols());
  const int nb = static_cast<int>(v.raw.rows());
  const Eigen::VectorXd& centers = v.centers;
  const Eigen::VectorXd& counts = v.counts;
  const Eigen::MatrixXd& raw = v.raw;
  const double h_max = v.h_max, h_step = v.h_step;
  std::vector<PoseKernel> out(T);
  const int w = std::max(0, settings.pool_half_width);
  for (int t = 0; t < T; ++t) {
    Eigen::VectorXd g = Eigen::VectorXd::Zero(nb);
    double wsum = 0;
    for (int s = std::max(0, t - w); s <= std::min(T - 1, t + w); ++s) {
      const double ws = 1.0 - std::abs(s - t) / (w + 1.0);
      g += ws * raw.col(s);
      wsum += ws;
    }
    g /= wsum;
    geostat::VariogramModel m =
        settings.fixed_range > 0
            ? fit_shape(centers, g, counts, shape, settings.fixed_range,
                        settings.fixed_range * 1.0000001, settings.nugget,
                        settings.relative_weights)
            : fit_shape(centers, g, counts, shape, h_step / 10, settings.range_cap * h_max,
                        settings.nugget, settings.relative_weights);
    PoseKernel k;
    k.sill = m.sill();
    if (k.sill > 0) {
      m.theta0 /= k.sill;
      m.theta1 /= k.sill;
    } else {
      m = geostat::VariogramModel::from(shape, 0, 1, h_max / 2);
    }
    k.model = m;
    out[t] = k;
  }
  // The ranges regularized over time: log theta2 averaged over a triangular window of twice the
  // pooling width, each frame weighted by its sill, so that frames where the samples hardly differ
  // (a still start: tiny sill, a variogram with no structure) borrow the range of the frames that
  // carry the motion, and the kernel weights change smoothly from frame to frame.
  if (settings.fixed_range <= 0 && settings.smooth_ranges) {
    const int W = 2 * (w + 1);
    std::vector<double> lr(T);
    for (int t = 0; t < T; ++t) lr[t] = std::log(out[t].model.theta2);
    for (int t = 0; t < T; ++t) {
      double num = 0, den = 0;
      for (int s = std::max(0, t - W); s <= std::min(T - 1, t + W); ++s) {
        const double ws = (1.0 - std::abs(s - t) / (W + 1.0)) * out[s].sill;
        num += ws * lr[s];
        den += ws;
      }
      if (den > 0) out[t].model.theta2 = std::exp(num / den);
    }
  }
  return out;
}

}  // namespace gmi

namespace gmi {

double loo_feature_error(const Eigen::Ref<const Eigen::MatrixXd>& u,
                         const std::vector<Eigen::MatrixXd>& features,
                         const std::vector<PoseKernel>& kernels, const std::vector<bool>& include,
                         bool fold_by_fold) {
  const Eigen::Index N = u.rows(), D = u.cols();
  const int T = static_cast<int>(features.size());
  double total = 0;
  long count = 0;
  Eigen::MatrixXd X(N - 1, D + 1), K(N, N);
  Eigen::VectorXd rhs(N);
  for (int t = 0; t < T; ++t) {
    const Eigen::MatrixXd& F = features[t];
    const geostat::VariogramModel& m = kernels[t].model;
    const double joints = std::max<Eigen::Index>(1, F.cols() / 3);
    bool folds = fold_by_fold;
    if (!folds) {
      try {
        // Every fold of the frame from one factorization (Dubrule; trend refitted per fold).
        const Eigen::MatrixXd e = geostat::LooSystem(u, m).errors(F, geostat::LooVariant::two_step_refit);
        for (Eigen::Index i = 0; i < N; ++i) {
          if (!include.empty() && !include[i]) continue;
          total += std::sqrt(e.row(i).squaredNorm() / joints);
          ++count;
        }
      } catch (const Error&) {
        folds = true;  // a singular fold: the frame fold by fold, as before
      }
    }
    if (!folds) continue;
    for (Eigen::Index i = 0; i < N; ++i) {
      if (!include.empty() && !include[i]) continue;
      Eigen::MatrixXd Fi(N - 1, F.cols());
      Eigen::MatrixXd Ui(N - 1, D);
      for (Eigen::Index k = 0, r = 0; k < N; ++k) {
        if (k == i) continue;
        Fi.row(r) = F.row(k);
        Ui.row(r) = u.row(k);
        X(r, 0) = 1;
        X.row(r).tail(D) = u.row(k);
        ++r;
      }
      const Eigen::MatrixXd coef = X.colPivHouseholderQr().solve(Fi);
      const Eigen::MatrixXd res = Fi - X * coef;
      for (Eigen::Index a = 0; a < N - 1; ++a) {
        for (Eigen::Index b = 0; b < N - 1; ++b)
          K(a, b) = a == b ? 0.0 : m.evaluate((Ui.row(a) - Ui.row(b)).norm());
        K(a, N - 1) = K(N - 1, a) = 1;
        rhs[a] = m.evaluate((Ui.row(a) - u.row(i)).norm());
      }
      K(N - 1, N - 1) = 0;
      rhs[N - 1] = 1;
      const Eigen::VectorXd sol = K.partialPivLu().solve(rhs);
      Eigen::VectorXd x1(D + 1);
      x1[0] = 1;
      x1.tail(D) = u.row(i).transpose();
      const Eigen::RowVectorXd pred = x1.transpose() * coef + sol.head(N - 1).transpose() * res;
      total += std::sqrt((pred - F.row(i)).squaredNorm() / joints);
      ++count;
    }
  }
  return count ? total / count : 0;
}

}  // namespace gmi
