#include "gmi/geostat/fit.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "gmi/core/error.hpp"

namespace gmi::geostat {

FitBox FitBox::for_variogram(const EmpiricalVariogram& v) {
  const double g = v.max_gamma();
  FitBox b;
  b.lower[0] = 0;
  b.upper[0] = g;
  b.lower[1] = 1e-8 * g;
  b.upper[1] = 10 * g;
  b.lower[2] = v.h_step / 10;
  b.upper[2] = v.h_max;
  return b;
}

void FitSettings::validate() const {
  if (max_iterations < 1)
    fail("fit settings: max_iterations", "must be >= 1, got " + std::to_string(max_iterations));
  if (!(relative_tolerance >= 0)) fail("fit settings: relative_tolerance", "must be >= 0");
}

double cressie_objective(const EmpiricalVariogram& v, const VariogramModel& m) {
  double q = 0;
  for (std::size_t u = 0; u < v.count.size(); ++u) {
    if (v.count[u] <= 0) continue;
    const auto b = static_cast<Eigen::Index>(u);
    const double gm = m.evaluate(v.center[b]);
    if (!(gm > 0)) return std::numeric_limits<double>::infinity();
    const double r = v.gamma[b] / gm - 1;
    q += static_cast<double>(v.count[u]) * r * r;
  }
  return q;
}

namespace {

// The fit problem in scaled units: x = (theta0 / g, theta1 / g, theta2 / H), g = max gamma_u,
// H = h_max. Q is unchanged by the scaling.
struct Problem {
  ModelType type;
  double p;
  double g, H;
  std::vector<double> h, gamma, sqrt_n;  // non-empty bins only
  double lo[3], hi[3];

  VariogramModel model(const Eigen::Vector3d& x) const {
    VariogramModel m;
    m.type = type;
    m.p = p;
    m.theta0 = x[0] * g;
    m.theta1 = x[1] * g;
    m.theta2 = x[2] * H;
    return m;
  }
  // Residuals r (bins) and Jacobian J (bins x 3) at x; returns Q = |r|^2 (inf if a model value is
  // 0).
  double eval(const Eigen::Vector3d& x, Eigen::VectorXd& r, Eigen::MatrixXd* J) const {
    const VariogramModel m = model(x);
    const Eigen::Index nb = static_cast<Eigen::Index>(h.size());
    r.resize(nb);
    if (J) J->resize(nb, 3);
    for (Eigen::Index u = 0; u < nb; ++u) {
      const auto k = static_cast<std::size_t>(u);
      const double gm = m.evaluate(h[k]);
      if (!(gm > 0)) return std::numeric_limits<double>::infinity();
      r[u] = sqrt_n[k] * (gamma[k] / gm - 1);
      if (J) {
        const auto d = m.gradient(h[k]);
        const double f = -sqrt_n[k] * gamma[k] / (gm * gm);
        (*J)(u, 0) = f * d[0] * g;
        (*J)(u, 1) = f * d[1] * g;
        (*J)(u, 2) = f * d[2] * H;
      }
    }
    return r.squaredNorm();
  }
  Eigen::Vector3d clamp(Eigen::Vector3d x) const {
    for (int i = 0; i < 3; ++i) x[i] = std::min(hi[i], std::max(lo[i], x[i]));
    return x;
  }
};

struct Run {
  Eigen::Vector3d x;
  double q;
  int iterations;
};

// Projected Levenberg-Marquardt: variables at a bound whose gradient points out of the box are held
// fixed; the step on the others is projected back onto the box.
Run lm(const Problem& pb, Eigen::Vector3d x, const FitSettings& s) {
  x = pb.clamp(x);
  Eigen::VectorXd r, r_new;
  Eigen::MatrixXd J;
  double q = pb.eval(x, r, &J);
  Run run{x, q, 0};
  if (!std::isfinite(q)) return run;
  double mu = 1e-3 * std::max(1e-12, (J.transpose() * J).diagonal().maxCoeff());
  int small = 0;
  for (int it = 0; it < s.max_iterations; ++it) {
    run.iterations = it + 1;
    const Eigen::Vector3d grad = J.transpose() * r;
    bool fixed[3];
    int nfree = 0;
    for (int i = 0; i < 3; ++i) {
      fixed[i] = (x[i] <= pb.lo[i] && grad[i] > 0) || (x[i] >= pb.hi[i] && grad[i] < 0);
      if (!fixed[i]) ++nfree;
    }
    if (nfree == 0) break;
    const Eigen::Matrix3d A = J.transpose() * J;
    bool accepted = false;
    while (!accepted) {
      Eigen::Matrix3d M = A;
      Eigen::Vector3d rhs = -grad;
      for (int i = 0; i < 3; ++i) {
        M(i, i) += mu;
        if (fixed[i]) {
          M.row(i).setZero();
          M.col(i).setZero();
          M(i, i) = 1;
          rhs[i] = 0;
        }
      }
      const Eigen::Vector3d step = M.ldlt().solve(rhs);
      const Eigen::Vector3d x_new = pb.clamp(x + step);
      if ((x_new - x).norm() <= 1e-16 * (1 + x.norm())) {
        mu *= 10;
        if (mu > 1e30) break;
        continue;
      }
      const double q_new = pb.eval(x_new, r_new, nullptr);
      if (q_new < q) {
        const double gain = q - q_new;
        x = x_new;
        q = pb.eval(x, r, &J);
        mu = std::max(mu * 0.25, 1e-300);
        accepted = true;
        small = gain <= s.relative_tolerance * q ? small + 1 : 0;
      } else {
        mu *= 4;
        if (mu > 1e30) break;
      }
    }
    if (!accepted || small >= 3) break;
  }
  run.x = x;
  run.q = q;
  return run;
}

}  // namespace

FitResult fit_variogram(const EmpiricalVariogram& v, ModelType type, double p,
                        const FitSettings& settings) {
  settings.validate();
  if (!(v.h_max > 0)) fail("variogram fit", "the variogram has h_max = 0 (all points coincide)");
  if (type == ModelType::stable && !(p > 0 && p <= 2))
    fail("variogram fit", "p must be in (0, 2] for the stable model, got " + std::to_string(p));
  FitResult res;
  const int nonempty = v.nonempty_bins();
  const double gmax = v.max_gamma();
  if (nonempty < 2) {
    res.linear_fallback = true;
    res.model.type = ModelType::linear;
    res.model.p = 1;
    res.model.theta0 = 0;
    res.model.theta2 = v.h_max;
    res.model.theta1 = 1;
    for (std::size_t u = 0; u < v.count.size(); ++u)
      if (v.count[u] > 0 && v.gamma[static_cast<Eigen::Index>(u)] > 0)
        res.model.theta1 = v.gamma[static_cast<Eigen::Index>(u)] * v.h_max /
                           v.center[static_cast<Eigen::Index>(u)];
    res.flat = gmax == 0;
    res.warning = "the experimental variogram has " + std::to_string(nonempty) +
                  " non-empty bin(s), fewer than 2: fell back to a linear variogram model";
    return res;
  }
  res.model.type = type;
  res.model.p = type == ModelType::spherical ? 0 : p;
  if (!(gmax > 0)) {
    res.flat = true;
    res.model.theta0 = 0;
    res.model.theta1 = 1;
    res.model.theta2 = v.h_max / 2;
    res.warning = "all residuals are zero (the trend is exact): variogram model set to unit scale";
    return res;
  }
  Problem pb;
  pb.type = type;
  pb.p = res.model.p;
  pb.g = gmax;
  pb.H = v.h_max;
  for (std::size_t u = 0; u < v.count.size(); ++u)
    if (v.count[u] > 0) {
      pb.h.push_back(v.center[static_cast<Eigen::Index>(u)]);
      pb.gamma.push_back(v.gamma[static_cast<Eigen::Index>(u)]);
      pb.sqrt_n.push_back(std::sqrt(static_cast<double>(v.count[u])));
    }
  const FitBox box = FitBox::for_variogram(v);
  const double scale[3] = {gmax, gmax, v.h_max};
  for (int i = 0; i < 3; ++i) {
    pb.lo[i] = box.lower[i] / scale[i];
    pb.hi[i] = box.upper[i] / scale[i];
  }
  // Starts: a grid of ranges and nuggets; the partial sill of each start is the best scale for
  // zero nugget (closed form: Q = sum n (t a_u - 1)^2 with t = 1/x1, a_u = gamma_u / f_u).
  const double ranges[] = {0.02, 0.05, 0.1, 0.2, 0.35, 0.5, 0.75, 1.0};
  const double first_gamma = pb.gamma.front() / gmax;
  const double nuggets[] = {0, 0.5 * first_gamma, 0.3};
  Run best{Eigen::Vector3d::Zero(), std::numeric_limits<double>::infinity(), 0};
  // Starts stop early (relative gain 1e-10); the polish from the best one uses the full tolerance.
  FitSettings start_settings = settings;
  start_settings.relative_tolerance = std::max(settings.relative_tolerance, 1e-10);
  for (double x2 : ranges)
    for (double x0 : nuggets) {
      Eigen::Vector3d x(0, 1, std::max(pb.lo[2], std::min(pb.hi[2], x2)));
      const VariogramModel unit = pb.model(Eigen::Vector3d(0, 1.0 / gmax, x[2]));  // theta1 = 1
      double sa = 0, saa = 0;
      for (std::size_t k = 0; k < pb.h.size(); ++k) {
        const double f = unit.evaluate(pb.h[k]);
        const double a = pb.gamma[k] / gmax / f;
        const double n = pb.sqrt_n[k] * pb.sqrt_n[k];
        sa += n * a;
        saa += n * a * a;
      }
      const double x1 = sa > 0 ? saa / sa : 1;
      x[0] = x0;
      x[1] = std::max(x1 - x0, pb.lo[1]);
      const Run run = lm(pb, x, start_settings);
      ++res.starts;
      if (run.q < best.q) best = run;
    }
  // Polish from the best start.
  const Run polished = lm(pb, best.x, settings);
  if (polished.q <= best.q) best = polished;
  res.model = pb.model(best.x);
  res.model.theta0 = std::min(box.upper[0], std::max(box.lower[0], res.model.theta0));
  res.model.theta1 = std::min(box.upper[1], std::max(box.lower[1], res.model.theta1));
  res.model.theta2 = std::min(box.upper[2], std::max(box.lower[2], res.model.theta2));
  res.objective = cressie_objective(v, res.model);
  res.iterations = best.iterations;
  return res;
}

FitResult fit_variogram(const EmpiricalVariogram& v, const VariogramShape& shape,
                        const FitSettings& settings) {
  shape.validate("variogram fit");
  return fit_variogram(v, shape.type, shape.p, settings);
}

}  // namespace gmi::geostat
