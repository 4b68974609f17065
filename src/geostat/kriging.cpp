#include "format.hpp"
#include "gmi/geostat/kriging.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "gmi/core/error.hpp"
#include "gmi/geostat/factored_kriging.hpp"
#include "gmi/geostat/quadratic_forms.hpp"

namespace gmi::geostat {

void check_distinct(const Eigen::Ref<const Eigen::MatrixXd>& points, const char* where) {
  const Eigen::Index n = points.rows();
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = i + 1; j < n; ++j)
      if ((points.row(i).array() == points.row(j).array()).all())
        fail(where,
             "duplicate points: rows " + std::to_string(i) + " and " + std::to_string(j) +
                 " (0-based) have the same coordinates, so the kriging system is singular",
             "remove or merge one of them");
}

KrigingWorkspace::KrigingWorkspace(const KrigingSystem& system)
    : rhs(system.size() + system.drift_terms()),
      solution(system.size() + system.drift_terms()),
      n_(system.size()) {
  rhs.setZero();
  solution.setZero();
}

KrigingSystem::KrigingSystem(const Eigen::Ref<const Eigen::MatrixXd>& points,
                             const VariogramModel& model, const KrigingSettings& settings)
    : points_(points), model_(model), settings_(settings) {
  const char* where = "kriging system";
  model_.validate();
  const Eigen::Index n = points_.rows(), d = points_.cols();
  if (d < 1) fail(where, "points have no coordinates (D = 0)");
  if (!points_.allFinite()) fail(where, "points contain a non-finite coordinate");
  p_ = settings_.form == KrigingForm::universal ? d + 1 : 1;
  if (settings_.form == KrigingForm::universal && n < d + 2)
    fail(where, "universal kriging in " + std::to_string(d) + " dimensions needs N >= D + 2 = " +
                    std::to_string(d + 2) + " samples, got " + std::to_string(n));
  if (n < 2) fail(where, "need at least 2 samples, got " + std::to_string(n));
  check_distinct(points_, where);
  pt_ = points_.transpose();
  // The variogram block is stored divided by the model's sill, so that K is well scaled (and its
  // condition number meaningful) whatever the unit of the values; solve() and dual() undo it.
  scale_ = model_.sill() > 0 ? model_.sill() : 1.0;
  const Eigen::Index m = n + p_;
  k_.setZero(m, m);
  // Gamma from the pairwise distances in one vectorized evaluation (zero diagonal: gamma(0) = 0).
  Eigen::MatrixXd gamma(n, n);
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = 0; i < n; ++i) gamma(i, j) = (pt_.col(i) - pt_.col(j)).norm();
  Eigen::Map<Eigen::ArrayXd> g(gamma.data(), n * n);
  model_.evaluate(g, g);
  k_.topLeftCorner(n, n) = gamma / scale_;
  k_.block(0, n, n, 1).setOnes();
  k_.block(n, 0, 1, n).setOnes();
  if (settings_.form == KrigingForm::universal) {
    k_.block(0, n + 1, n, d) = points_;
    k_.block(n + 1, 0, d, n) = points_.transpose();
  }
  lu_.compute(k_);
  rcond_ = lu_.rcond();
  if (!(rcond_ >= settings_.min_rcond))
    fail(where,
         "the kriging matrix is numerically singular (reciprocal condition number " + sci(rcond_) +
             " < " + sci(settings_.min_rcond) + ", model " + model_.name() + " theta " +
             sci(model_.theta0) + "," + sci(model_.theta1) + "," + sci(model_.theta2) + ")",
         "add a nugget, shorten the range, or remove nearly coincident samples");
}

void KrigingSystem::gamma_star(const Eigen::Ref<const Eigen::VectorXd>& query,
                               Eigen::Ref<Eigen::VectorXd> out) const {
  [[maybe_unused]] const Eigen::Index n = size();
  const Eigen::Index d = dim();
  eigen_assert(query.size() == d && out.size() == n);
  // Squared distances summed coordinate by coordinate (the same sums, in the same order, as a loop
  // over a per sample), vectorized over the samples; sqrt is exact, so the distances do not depend
  // on how this is evaluated.
  out = (points_.col(0).array() - query[0]).square().matrix();
  for (Eigen::Index a = 1; a < d; ++a)
    out.array() += (points_.col(a).array() - query[a]).square();
  out = out.cwiseSqrt();
  model_.evaluate(out.array(), out.array());
}

Eigen::MatrixXd KrigingSystem::dual(const Eigen::Ref<const Eigen::MatrixXd>& values) const {
  Eigen::MatrixXd alpha(size() + p_, values.cols());
  dual(values, alpha);
  return alpha;
}

void KrigingSystem::dual(const Eigen::Ref<const Eigen::MatrixXd>& values,
                         Eigen::Ref<Eigen::MatrixXd> alpha) const {
  if (values.rows() != size() || alpha.rows() != size() + p_ || alpha.cols() != values.cols())
    fail("kriging dual", "wrong sizes: values " + std::to_string(values.rows()) + "x" +
                             std::to_string(values.cols()) + ", alpha " +
                             std::to_string(alpha.rows()) + "x" + std::to_string(alpha.cols()) +
                             " (expected N x M and (N + P) x M with N = " + std::to_string(size()) +
                             ", P = " + std::to_string(p_) + ")");
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(size() + p_, values.cols());
  rhs.topRows(size()) = values;
  alpha = lu_.solve(rhs);
  alpha.topRows(size()) /= scale_;
}

void KrigingSystem::predict_dual(const Eigen::Ref<const Eigen::VectorXd>& query,
                                 const Eigen::Ref<const Eigen::VectorXd>& gamma_star,
                                 const Eigen::Ref<const Eigen::MatrixXd>& alpha,
                                 const Eigen::Ref<const Eigen::MatrixXd>& trend_coefficients,
                                 Eigen::Ref<Eigen::VectorXd> out) const {
  const Eigen::Index n = size(), d = dim();
  eigen_assert(alpha.rows() == n + p_ && out.size() == alpha.cols());
  out.noalias() = alpha.topRows(n).transpose() * gamma_star;
  out += alpha.row(n).transpose();
  if (p_ > 1) out.noalias() += alpha.middleRows(n + 1, d).transpose() * query;
  if (trend_coefficients.size() > 0) {
    out += trend_coefficients.row(0).transpose();
    out.noalias() += trend_coefficients.bottomRows(d).transpose() * query;
  }
}

void KrigingSystem::solve(const Eigen::Ref<const Eigen::VectorXd>& query,
                          const Eigen::Ref<const Eigen::VectorXd>& gamma_star,
                          KrigingWorkspace& ws) const {
  const Eigen::Index n = size();
  if (ws.rhs.size() != n + p_) {  // first use of a default-constructed workspace
    ws.rhs.resize(n + p_);
    ws.solution.resize(n + p_);
  }
  ws.n_ = n;
  ws.rhs.head(n) = gamma_star / scale_;
  ws.rhs[n] = 1;
  if (p_ > 1) ws.rhs.tail(p_ - 1) = query;
  ws.solution = lu_.solve(ws.rhs);
  ws.solution.tail(p_) *= scale_;
}

double KrigingSystem::variance(const Eigen::Ref<const Eigen::VectorXd>& query,
                               const KrigingWorkspace& ws) const {
  const Eigen::Index n = size();
  double v = scale_ * ws.solution.head(n).dot(ws.rhs.head(n)) + ws.solution[n];
  if (p_ > 1) v += ws.solution.tail(p_ - 1).dot(query);
  return v;
}

void KrigingSystem::predict_weights(const Eigen::Ref<const Eigen::VectorXd>& query,
                                    const KrigingWorkspace& ws,
                                    const Eigen::Ref<const Eigen::MatrixXd>& values,
                                    const Eigen::Ref<const Eigen::MatrixXd>& trend_coefficients,
                                    Eigen::Ref<Eigen::VectorXd> out) const {
  const Eigen::Index n = size(), d = dim();
  eigen_assert(values.rows() == n && out.size() == values.cols());
  out.noalias() = values.transpose() * ws.solution.head(n);
  if (trend_coefficients.size() > 0) {
    out += trend_coefficients.row(0).transpose();
    out.noalias() += trend_coefficients.bottomRows(d).transpose() * query;
  }
}

KrigingEstimate KrigingSystem::estimate(const Eigen::Ref<const Eigen::VectorXd>& query,
                                        const Eigen::Ref<const Eigen::VectorXd>& values) const {
  if (query.size() != dim())
    fail("kriging", "query has " + std::to_string(query.size()) + " coordinates, expected " +
                        std::to_string(dim()));
  if (values.size() != size())
    fail("kriging",
         "expected " + std::to_string(size()) + " values, got " + std::to_string(values.size()));
  KrigingWorkspace ws(*this);
  Eigen::VectorXd g(size());
  gamma_star(query, g);
  solve(query, g, ws);
  KrigingEstimate e;
  e.weights = ws.weights();
  e.multipliers = ws.multipliers();
  e.prediction = e.weights.dot(values);
  e.variance = variance(query, ws);
  e.reliability = reliability(e.variance, model_);
  return e;
}

void KrigingSystem::predict_batch(const Eigen::Ref<const Eigen::MatrixXd>& queries,
                                  const Eigen::Ref<const Eigen::MatrixXd>& alpha,
                                  const Eigen::Ref<const Eigen::MatrixXd>& trend_coefficients,
                                  Eigen::Ref<Eigen::MatrixXd> out) const {
  if (queries.cols() != dim() || out.rows() != queries.rows() || out.cols() != alpha.cols() ||
      alpha.rows() != size() + p_)
    fail("kriging batch", "wrong sizes: queries " + std::to_string(queries.rows()) + "x" +
                              std::to_string(queries.cols()) + ", alpha " +
                              std::to_string(alpha.rows()) + "x" + std::to_string(alpha.cols()) +
                              ", out " + std::to_string(out.rows()) + "x" +
                              std::to_string(out.cols()));
  Eigen::VectorXd g(size()), q(dim()), o(alpha.cols());
  for (Eigen::Index k = 0; k < queries.rows(); ++k) {
    q = queries.row(k).transpose();
    gamma_star(q, g);
    predict_dual(q, g, alpha, trend_coefficients, o);
    out.row(k) = o.transpose();
  }
}

void KrigingSystem::solve_batch(const Eigen::Ref<const Eigen::MatrixXd>& queries,
                                Eigen::Ref<Eigen::MatrixXd> solution,
                                Eigen::Ref<Eigen::VectorXd> variance_out) const {
  const Eigen::Index n = size(), q = queries.rows();
  if (queries.cols() != dim() || solution.rows() != n + p_ || solution.cols() != q ||
      variance_out.size() != q)
    fail("kriging batch",
         "wrong sizes: queries " + std::to_string(q) + "x" + std::to_string(queries.cols()) +
             ", solution " + std::to_string(solution.rows()) + "x" +
             std::to_string(solution.cols()) + ", variance " + std::to_string(variance_out.size()) +
             " (expected Q x D, (N + P) x Q, Q)");
  Eigen::MatrixXd rhs(n + p_, q);
  Eigen::VectorXd x(dim());
  for (Eigen::Index k = 0; k < q; ++k) {
    x = queries.row(k).transpose();
    gamma_star(x, rhs.col(k).head(n));
    rhs.col(k).head(n) /= scale_;
    rhs(n, k) = 1;
    if (p_ > 1) rhs.col(k).tail(p_ - 1) = x;
  }
  solution = lu_.solve(rhs);
  solution.bottomRows(p_) *= scale_;
  // b . gamma* + multipliers . f = scale (b . gamma* / scale) + multipliers . f.
  variance_out = (scale_ * solution.topRows(n).cwiseProduct(rhs.topRows(n)).colwise().sum() +
                  solution.bottomRows(p_).cwiseProduct(rhs.bottomRows(p_)).colwise().sum())
                     .transpose();
}

void KrigingSystem::variance_batch(const Eigen::Ref<const Eigen::MatrixXd>& queries,
                                   Eigen::Ref<Eigen::VectorXd> variance_out,
                                   Eigen::Ref<Eigen::VectorXd> reliability_out) const {
  if (queries.cols() != dim() || variance_out.size() != queries.rows() ||
      reliability_out.size() != queries.rows())
    fail("kriging batch", "wrong sizes for variance_batch");
  KrigingWorkspace ws(*this);
  Eigen::VectorXd g(size()), q(dim());
  for (Eigen::Index k = 0; k < queries.rows(); ++k) {
    q = queries.row(k).transpose();
    gamma_star(q, g);
    solve(q, g, ws);
    variance_out[k] = variance(q, ws);
    reliability_out[k] = reliability(variance_out[k], model_);
  }
}

KrigingBatch::KrigingBatch(const KrigingSystem& system,
                           const Eigen::Ref<const Eigen::VectorXd>& values)
    : system_(system), values_(values) {
  const Eigen::Index n = system.size();
  if (values.size() != n)
    fail("kriging batch",
         "expected " + std::to_string(n) + " values, got " + std::to_string(values.size()));
  if (auto fk = FactoredKriging::covariance(system)) {
    dual_ = fk->dual(values_);
    factored_ = std::make_shared<const FactoredKriging>(std::move(*fk));
    covariance_form_ = true;
  }
}

void KrigingBatch::run(const Eigen::Ref<const Eigen::MatrixXd>& queries,
                       Eigen::Ref<Eigen::VectorXd> prediction, Eigen::Ref<Eigen::VectorXd> variance,
                       Eigen::Ref<Eigen::MatrixXd> multipliers) const {
  const KrigingSystem& sys = system_;
  const Eigen::Index n = sys.size(), d = sys.dim(), p = sys.drift_terms(), m = n + p,
                     nq = queries.rows();
  const bool want_mult = multipliers.size() > 0;
  if (queries.cols() != d || prediction.size() != nq || variance.size() != nq ||
      (want_mult && (multipliers.rows() != p || multipliers.cols() != nq)))
    fail("kriging batch",
         "wrong sizes: queries " + std::to_string(nq) + "x" + std::to_string(queries.cols()) +
             ", prediction " + std::to_string(prediction.size()) + ", variance " +
             std::to_string(variance.size()) + ", multipliers " +
             std::to_string(multipliers.rows()) + "x" + std::to_string(multipliers.cols()) +
             " (expected Q x D, Q, Q, P x Q or 0 x 0)");
  if (!covariance_form_) {
    // The bordered system's LU, one solve with the block's right-hand sides.
    constexpr Eigen::Index kBlock = 128;
    Eigen::MatrixXd sol(m, kBlock);
    for (Eigen::Index first = 0; first < nq; first += kBlock) {
      const Eigen::Index b = std::min(kBlock, nq - first);
      auto sb = sol.leftCols(b);
      sys.solve_batch(queries.middleRows(first, b), sb, variance.segment(first, b));
      prediction.segment(first, b).noalias() = sb.topRows(n).transpose() * values_;
      if (want_mult) multipliers.middleCols(first, b) = sb.bottomRows(p);
    }
    return;
  }
  // Blocks of 32 queries: the block's buffers (N x 32 distances, (N + P) x 32 vectors) stay in the
  // first-level cache.
  constexpr Eigen::Index kBlock = 32;
  const FactoredKriging& fk = *factored_;
  const bool fast = detail::quadratic_forms_fast();
  const Eigen::MatrixXd& pts = sys.points();
  Eigen::MatrixXd dist(n, kBlock);
  FactoredKrigingBlock block;
  std::vector<double> qk(static_cast<std::size_t>(d));
  for (Eigen::Index first = 0; first < nq; first += kBlock) {
    const Eigen::Index b = std::min(kBlock, nq - first);
    for (Eigen::Index k = 0; k < b; ++k) {
      auto col = dist.col(k);
      if (fast) {
        // The distances in one AVX2 pass (the same doubles as the expression below).
        for (Eigen::Index a = 0; a < d; ++a) qk[static_cast<std::size_t>(a)] = queries(first + k, a);
        detail::sample_distances_avx2(pts.data(), n, d, qk.data(), col.data());
      } else {
        col = (pts.col(0).array() - queries(first + k, 0)).square().matrix();
        for (Eigen::Index a = 1; a < d; ++a)
          col.array() += (pts.col(a).array() - queries(first + k, a)).square();
        col = col.cwiseSqrt();
      }
    }
    const auto qb = queries.middleRows(first, b);
    fk.variances(dist.leftCols(b), qb, variance.segment(first, b), block);
    for (Eigen::Index k = 0; k < b; ++k) {
      const Eigen::Index at = block.on_sample[static_cast<std::size_t>(k)];
      prediction[first + k] = at >= 0 ? values_[at] : dual_.dot(block.kernels.col(k).head(m));
    }
    if (want_mult) fk.multipliers(block, b, multipliers.middleCols(first, b));
  }
}

double reliability(double nu) {
  // A relative variance below 1e-13 is the rounding of a zero one (sigma^2 is a difference of
  // terms of the order of the sill): without this floor its square root would show as 3e-7.
  if (!(nu > 1e-13)) return 1.0;
  return 1.0 - std::min(1.0, std::sqrt(nu));
}

double reliability(double variance, const VariogramModel& model) {
  const double sill = model.sill();
  if (!(sill > 0)) return variance <= 0 ? 1.0 : 0.0;
  return reliability(variance / sill);
}

}  // namespace gmi::geostat
