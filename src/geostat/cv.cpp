#include "format.hpp"
#include "gmi/geostat/cv.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

#include "gmi/core/error.hpp"
#include "gmi/geostat/kriging.hpp"
#include "gmi/geostat/trend.hpp"

namespace gmi::geostat {

namespace {


// Inverts the lower triangle of L in place (the strictly upper part is neither read nor written):
// recursive 2 x 2 blocking, [[A, 0], [C, D]]^-1 = [[A^-1, 0], [-D^-1 C A^-1, D^-1]], so that the
// work (n^3 / 3 flops) is in triangular matrix products.
void invert_lower(Eigen::Ref<Eigen::MatrixXd> l) {
  const Eigen::Index n = l.rows();
  if (n <= 64) {
    Eigen::MatrixXd x = Eigen::MatrixXd::Identity(n, n);
    l.triangularView<Eigen::Lower>().solveInPlace(x);
    l.triangularView<Eigen::Lower>() = x;
    return;
  }
  const Eigen::Index h = n / 2;
  invert_lower(l.topLeftCorner(h, h));
  invert_lower(l.bottomRightCorner(n - h, n - h));
  const Eigen::MatrixXd t =
      l.bottomLeftCorner(n - h, h) * l.topLeftCorner(h, h).triangularView<Eigen::Lower>();
  l.bottomLeftCorner(n - h, h).noalias() =
      -(l.bottomRightCorner(n - h, n - h).triangularView<Eigen::Lower>() * t);
}

// The drift bases: ordinary (the constant) and universal (the linear trend's column space).
enum Drift { kOrdinary = 0, kUniversal = 1 };

}  // namespace

// B below is the inverse of the kriging matrix with its variogram block divided by the sill scale
// s (as KrigingSystem factors it); only its N x N block B_NN is used.
struct LooSystem::Impl {
  Eigen::Index n = 0, d = 0;
  double scale = 1;
  std::optional<TrendDesign> trend;
  Eigen::MatrixXd q;                    // N x (D + 1), orthonormal basis of [1 C]
  Eigen::VectorXd leverage;             // h_ii = |q_i|^2
  Eigen::VectorXd bhat;                 // (B_NN H)_ii of the ordinary system, H = q q^T
  Eigen::VectorXd bdiag[2];             // (B_NN)_ii per drift
  Eigen::Index bad_fold[2] = {-1, -1};  // first fold whose B_ii is not negative (singular fold)
  // Cholesky form: B_NN y = -(M^-1 y - W S^-1 W^T y), M = L L^T, W = M^-1 F, S = F^T W.
  bool cholesky = false;
  Eigen::MatrixXd linv;  // L^-1, lower triangular
  Eigen::MatrixXd w[2], sinv[2];
  // LU form: B_NN itself, per drift.
  Eigen::MatrixXd bnn[2];

  Eigen::MatrixXd apply(int drift, const Eigen::MatrixXd& y) const {
    if (!cholesky) return bnn[drift] * y;
    const Eigen::MatrixXd t = linv.triangularView<Eigen::Lower>() * y;
    Eigen::MatrixXd m = linv.triangularView<Eigen::Lower>().transpose() * t;
    const Eigen::MatrixXd wy = w[drift].transpose() * y;
    m.noalias() -= w[drift] * (sinv[drift] * wy);
    return -m;
  }
};

LooSystem::LooSystem(const Eigen::Ref<const Eigen::MatrixXd>& points, const VariogramModel& model,
                     LooFactorization factorization)
    : impl_(std::make_unique<Impl>()) {
  const char* where = "leave-one-out";
  model.validate();
  Impl& s = *impl_;
  s.n = points.rows();
  s.d = points.cols();
  const Eigen::Index n = s.n;
  if (n < 3) fail(where, "need at least 3 samples, got " + std::to_string(n));
  check_distinct(points, where);
  s.trend.emplace(points);
  s.q = s.trend->orthonormal_basis();
  s.leverage = s.q.rowwise().squaredNorm();
  s.scale = model.sill() > 0 ? model.sill() : 1.0;

  // Gamma / s, with the pair distances of KrigingSystem (summed in coordinate order).
  const Eigen::MatrixXd pt = points.transpose();
  Eigen::MatrixXd g(n, n);
  double gmax = 0;
  for (Eigen::Index j = 0; j < n; ++j) {
    g(j, j) = 0;
    for (Eigen::Index i = j + 1; i < n; ++i) {
      double h2 = 0;
      for (Eigen::Index a = 0; a < s.d; ++a) {
        const double t = pt(a, i) - pt(a, j);
        h2 += t * t;
      }
      g(i, j) = g(j, i) = model.evaluate(std::sqrt(h2)) / s.scale;
      gmax = std::max(gmax, g(i, j));
    }
  }
  const Eigen::MatrixXd f[2] = {
      Eigen::MatrixXd::Constant(n, 1, 1.0 / std::sqrt(static_cast<double>(n))), s.q};

  // Covariance form: M = c 1 1^T - Gamma / s, positive definite for a valid model with a sill and
  // c = 1; c larger for a linear model, whose M is then tried the same way.
  if (factorization == LooFactorization::automatic &&
      (model.type != ModelType::linear || gmax > 0)) {
    const double c = model.type == ModelType::linear ? 2 * gmax : 1.0;
    Eigen::MatrixXd m = Eigen::MatrixXd::Constant(n, n, c) - g;
    Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(m);
    if (llt.info() == Eigen::Success && llt.rcond() >= 1e-13) {
      m.triangularView<Eigen::StrictlyUpper>().setZero();
      invert_lower(m);
      s.linv = std::move(m);
      s.cholesky = true;
      const Eigen::VectorXd minv_diag = s.linv.colwise().squaredNorm().transpose();
      for (int k = 0; k < 2; ++k) {
        const Eigen::MatrixXd t = s.linv.triangularView<Eigen::Lower>() * f[k];
        s.w[k] = s.linv.triangularView<Eigen::Lower>().transpose() * t;
        const Eigen::MatrixXd sm = t.transpose() * t;  // F^T M^-1 F, symmetric positive definite
        s.sinv[k] = sm.llt().solve(Eigen::MatrixXd::Identity(sm.rows(), sm.cols()));
        s.bdiag[k] = -(minv_diag - (s.w[k] * s.sinv[k]).cwiseProduct(s.w[k]).rowwise().sum());
      }
    }
  }
  if (!s.cholesky) {
    for (int k = 0; k < 2; ++k) {
      const Eigen::Index p = f[k].cols();
      Eigen::MatrixXd km = Eigen::MatrixXd::Zero(n + p, n + p);
      km.topLeftCorner(n, n) = g;
      km.topRightCorner(n, p) = f[k];
      km.bottomLeftCorner(p, n) = f[k].transpose();
      const Eigen::PartialPivLU<Eigen::MatrixXd> lu(km);
      const double rc = lu.rcond();
      if (!(rc >= 1e-15))
        fail(where,
             std::string("the ") + (k == kOrdinary ? "ordinary" : "universal") +
                 " kriging matrix is numerically singular (reciprocal condition number " + sci(rc) +
                 ", model " + model.name() + " theta " + sci(model.theta0) + "," +
                 sci(model.theta1) + "," + sci(model.theta2) + ")",
             "add a nugget, shorten the range, or remove nearly coincident samples");
      s.bnn[k] = lu.inverse().topLeftCorner(n, n);
      s.bdiag[k] = s.bnn[k].diagonal();
    }
  }
  for (int k = 0; k < 2; ++k)
    for (Eigen::Index i = 0; i < n && s.bad_fold[k] < 0; ++i)
      if (!(s.bdiag[k][i] < 0)) s.bad_fold[k] = i;
  const Eigen::MatrixXd bq = s.apply(kOrdinary, s.q);
  s.bhat = bq.cwiseProduct(s.q).rowwise().sum();
}

LooSystem::~LooSystem() = default;
LooSystem::LooSystem(LooSystem&&) noexcept = default;
LooSystem& LooSystem::operator=(LooSystem&&) noexcept = default;

Eigen::Index LooSystem::size() const {
  return impl_->n;
}

Eigen::MatrixXd LooSystem::errors(const Eigen::Ref<const Eigen::MatrixXd>& values,
                                  LooVariant variant) const {
  const char* where = "leave-one-out";
  const Impl& s = *impl_;
  const Eigen::Index n = s.n, d = s.d;
  if (values.rows() != n)
    fail(where, "expected " + std::to_string(n) + " values, got " + std::to_string(values.rows()));
  const bool refit =
      variant == LooVariant::two_step_refit || variant == LooVariant::universal;
  if (refit && n < d + 3)
    fail(where, "too few samples: each fold keeps N - 1 = " + std::to_string(n - 1) +
                    " points, a linear trend in " + std::to_string(d) + " dimensions needs " +
                    std::to_string(d + 2));
  const int drift = variant == LooVariant::universal ? kUniversal : kOrdinary;
  if (s.bad_fold[drift] >= 0)
    fail(where, "the kriging system without sample " + std::to_string(s.bad_fold[drift] + 1) +
                    " is singular");
  if (refit)
    for (Eigen::Index i = 0; i < n; ++i)
      if (!(1 - s.leverage[i] > 1e-12))
        fail(where,
             "without sample " + std::to_string(i + 1) +
                 " the other points lie on a lower-dimensional plane (the fold's trend "
                 "design loses rank)",
             "use the fixed-trend variant, or add samples off that plane");
  // Ordinary kriging of the values: B's rows annihilate the constant, so any mean can be left in;
  // the other variants krige the full-data trend residuals (universal: B annihilates the trend).
  const Eigen::MatrixXd r =
      variant == LooVariant::ordinary ? Eigen::MatrixXd(values) : s.trend->residuals(values);
  Eigen::MatrixXd e = s.apply(drift, r);
  if (variant == LooVariant::two_step_refit)
    for (Eigen::Index i = 0; i < n; ++i) e.row(i) += (s.bhat[i] / (1 - s.leverage[i])) * r.row(i);
  for (Eigen::Index i = 0; i < n; ++i) e.row(i) /= s.bdiag[drift][i];
  return e;
}

Eigen::VectorXd LooSystem::variance(LooVariant variant) const {
  const int drift = variant == LooVariant::universal ? kUniversal : kOrdinary;
  return -impl_->scale * impl_->bdiag[drift].cwiseInverse();
}

LooResult LooSystem::run(const Eigen::Ref<const Eigen::VectorXd>& values,
                         LooVariant variant) const {
  LooResult res;
  res.error = errors(values, variant).col(0);
  res.prediction = values - res.error;
  res.variance = variance(variant);
  res.sse = res.error.squaredNorm();
  res.rmse = std::sqrt(res.sse / static_cast<double>(values.size()));
  return res;
}

LooResult leave_one_out(const Eigen::Ref<const Eigen::MatrixXd>& points,
                        const Eigen::Ref<const Eigen::VectorXd>& values,
                        const VariogramModel& model, LooVariant variant) {
  const Eigen::Index n = points.rows(), d = points.cols();
  if (values.size() != n)
    fail("leave-one-out",
         "expected " + std::to_string(n) + " values, got " + std::to_string(values.size()));
  if ((variant == LooVariant::two_step_refit || variant == LooVariant::universal) && n < d + 3)
    fail("leave-one-out", "too few samples: each fold keeps N - 1 = " + std::to_string(n - 1) +
                              " points, a linear trend in " + std::to_string(d) +
                              " dimensions needs " + std::to_string(d + 2));
  return LooSystem(points, model).run(values, variant);
}

PSelection select_p(const Eigen::Ref<const Eigen::MatrixXd>& points,
                    const Eigen::Ref<const Eigen::VectorXd>& values,
                    const PSelectionSettings& settings) {
  SilentProgress quiet;
  return select_p(points, values, settings, quiet);
}

PSelection select_p(const Eigen::Ref<const Eigen::MatrixXd>& points,
                    const Eigen::Ref<const Eigen::VectorXd>& values,
                    const PSelectionSettings& settings, Progress& progress) {
  if (settings.candidates.empty())
    fail("p selection: candidates", "the list of exponents is empty");
  for (const VariogramShape& shape : settings.candidates) shape.validate("p selection: candidates");
  const TrendDesign design(points);
  const Eigen::MatrixXd r = design.residuals(values);
  PSelection sel;
  sel.candidates = settings.candidates;
  sel.variogram = PairBinning(points, settings.variogram).compute(r.col(0));
  progress.stage("choosing p by leave-one-out", settings.candidates.size());
  for (const VariogramShape& shape : settings.candidates) {
    sel.fits.push_back(fit_variogram(sel.variogram, shape, settings.fit));
    sel.loo.push_back(leave_one_out(points, values, sel.fits.back().model, settings.variant));
    if (sel.loo.back().sse < sel.loo[sel.best].sse) sel.best = sel.loo.size() - 1;
    progress.step(sel.loo.size());
  }
  progress.finish();
  return sel;
}

}  // namespace gmi::geostat
