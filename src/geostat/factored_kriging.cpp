#include "gmi/geostat/factored_kriging.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <string>

#include "gmi/core/error.hpp"
#include "gmi/geostat/quadratic_forms.hpp"

namespace gmi::geostat {

namespace {

Eigen::Index padded8(Eigen::Index m) { return (m + 7) / 8 * 8; }

std::string dims(Eigen::Index r, Eigen::Index c) {
  return std::to_string(r) + "x" + std::to_string(c);
}

// F = [1 C] (N x P) of the system's points.
Eigen::MatrixXd drift_matrix(const Eigen::MatrixXd& points, Eigen::Index p) {
  Eigen::MatrixXd f(points.rows(), p);
  f.col(0).setOnes();
  if (p > 1) f.rightCols(points.cols()) = points;
  return f;
}

}  // namespace

FactoredKriging::FactoredKriging(const KrigingSystem& system)
    : form_(Form::bordered),
      drift_(system.form()),
      points_(system.points()),
      model_(system.model()),
      p_(system.drift_terms()),
      scale_(system.sill_scale()) {
  m8_ = padded8(m());
  m_ = Eigen::MatrixXd::Zero(m8_, m8_);
  m_.topLeftCorner(m(), m()) = system.inverse();
}

FactoredKriging::FactoredKriging(const Eigen::Ref<const Eigen::MatrixXd>& points,
                                 const VariogramModel& model, KrigingForm drift,
                                 const Eigen::Ref<const Eigen::MatrixXd>& k_inverse)
    : form_(Form::bordered), drift_(drift), points_(points), model_(model) {
  p_ = drift == KrigingForm::universal ? points.cols() + 1 : 1;
  // As KrigingSystem scales its variogram block.
  scale_ = model_.sill() > 0 ? model_.sill() : 1.0;
  if (k_inverse.rows() != m() || k_inverse.cols() != m())
    fail("factored kriging", "K^-1 is " + dims(k_inverse.rows(), k_inverse.cols()) + ", expected " +
                                 dims(m(), m()) + " for " + std::to_string(size()) +
                                 " samples and " + std::to_string(p_) + " drift term(s)");
  m8_ = padded8(m());
  m_ = Eigen::MatrixXd::Zero(m8_, m8_);
  m_.topLeftCorner(m(), m()) = k_inverse;
}

std::optional<FactoredKriging> FactoredKriging::covariance(const KrigingSystem& system) {
  if (system.model().type == ModelType::linear) return std::nullopt;  // no sill
  const Eigen::Index n = system.size(), p = system.drift_terms(), m = n + p;
  // The covariance form of the scaled system: Cs = 1 - Gamma / sill (ones on the diagonal).
  const Eigen::MatrixXd cs = 1.0 - system.matrix().topLeftCorner(n, n).array();
  const Eigen::LLT<Eigen::MatrixXd> llt(cs);
  if (llt.info() != Eigen::Success) return std::nullopt;
  const Eigen::MatrixXd linv = llt.matrixL().solve(Eigen::MatrixXd::Identity(n, n));
  const auto lower = linv.triangularView<Eigen::Lower>();
  const Eigen::MatrixXd g = lower * drift_matrix(system.points(), p);  // L^-1 F
  const Eigen::LLT<Eigen::MatrixXd> q(g.transpose() * g);             // Q = F^T Cs^-1 F = Lq Lq^T
  if (q.info() != Eigen::Success) return std::nullopt;
  const Eigen::MatrixXd lq_inv = q.matrixL().solve(Eigen::MatrixXd::Identity(p, p));
  const Eigen::MatrixXd h = g.transpose() * lower;  // F^T Cs^-1, P x N
  FactoredKriging fk;
  fk.form_ = Form::covariance;
  fk.drift_ = system.form();
  fk.points_ = system.points();
  fk.model_ = system.model();
  fk.p_ = p;
  fk.scale_ = system.sill_scale();
  // T [c; f] = [v; z]: v = L^-1 c, z = Lq^-1 (f - F^T Cs^-1 c); the variance is
  // sill (1 - |v|^2 + |z|^2), the multipliers sill Lq^-T z.
  fk.m8_ = padded8(m);
  fk.m_ = Eigen::MatrixXd::Zero(fk.m8_, fk.m8_);
  fk.m_.topLeftCorner(n, n) = lower;
  fk.m_.block(n, 0, p, n) = -lq_inv * h;
  fk.m_.block(n, n, p, p) = lq_inv.triangularView<Eigen::Lower>();
  fk.sign_ = Eigen::VectorXd::Zero(fk.m8_);
  fk.sign_.head(n).setConstant(-1);
  fk.sign_.segment(n, p).setConstant(1);
  fk.lq_inv_t_ = lq_inv.transpose();
  return fk;
}

Eigen::VectorXd FactoredKriging::dual(const Eigen::Ref<const Eigen::VectorXd>& values) const {
  if (form_ != Form::covariance) fail("factored kriging", "dual() is the covariance form's");
  const Eigen::Index n = size(), p = p_;
  if (values.size() != n)
    fail("factored kriging",
         "expected " + std::to_string(n) + " values, got " + std::to_string(values.size()));
  // [a; beta]: beta the generalized least-squares drift, a = Cs^-1 (v - F beta).
  const auto lower = m_.topLeftCorner(n, n).triangularView<Eigen::Lower>();
  const Eigen::MatrixXd linv = m_.topLeftCorner(n, n);
  const Eigen::MatrixXd g = linv.triangularView<Eigen::Lower>() * drift_matrix(points_, p);
  const Eigen::LLT<Eigen::MatrixXd> q(g.transpose() * g);
  const Eigen::VectorXd u = lower * values;
  const Eigen::VectorXd beta = q.solve(g.transpose() * u);
  Eigen::VectorXd out(n + p);
  out.head(n) = lower.transpose() * (u - g * beta);
  out.tail(p) = beta;
  return out;
}

void FactoredKriging::check_bordered(const char* what) const {
  if (form_ != Form::bordered)
    fail("factored kriging", std::string(what) + " needs the bordered form (K^-1)");
}

void FactoredKriging::kernel(const Eigen::Ref<const Eigen::VectorXd>& h,
                             const Eigen::Ref<const Eigen::VectorXd>& q,
                             Eigen::Ref<Eigen::VectorXd> k) const {
  const Eigen::Index n = size();
  eigen_assert(h.size() == n && k.size() == m() && (p_ == 1 || q.size() == dim()));
  model_.evaluate(h.array(), k.head(n).array());
  k[n] = 1;
  if (p_ > 1) k.tail(p_ - 1) = q;
}

void FactoredKriging::solve(const Eigen::Ref<const Eigen::VectorXd>& k,
                            Eigen::Ref<Eigen::VectorXd> solution) const {
  check_bordered("solve");
  const Eigen::Index n = size();
  eigen_assert(k.size() == m() && solution.size() == m());
  if (scale_ == 1) {
    solution.noalias() = inverse() * k;
    return;
  }
  // K^-1 [k_N / s; k_P]: the variogram part's product divided by s, then the drift part's.
  solution.noalias() = inverse().leftCols(n) * k.head(n);
  solution /= scale_;
  solution.noalias() += inverse().rightCols(p_) * k.tail(p_);
  solution.tail(p_) *= scale_;
}

double FactoredKriging::variance(const Eigen::Ref<const Eigen::VectorXd>& k,
                                 Eigen::Ref<Eigen::VectorXd> scratch, bool at_sample) const {
  check_bordered("variance");
  if (at_sample) return 0;
  const Eigen::Index n = size();
  eigen_assert(k.size() == m() && scratch.size() == m());
  if (scale_ == 1) {
    scratch.noalias() = inverse() * k;
    return std::max(0.0, scratch.dot(k));
  }
  // s r^T K^-1 r with r = [k_N / s; k_P].
  scratch.noalias() = inverse().leftCols(n) * k.head(n);
  scratch /= scale_;
  scratch.noalias() += inverse().rightCols(p_) * k.tail(p_);
  return std::max(0.0, scratch.head(n).dot(k.head(n)) + scale_ * scratch.tail(p_).dot(k.tail(p_)));
}

void FactoredKriging::form_vectors(const Eigen::Ref<const Eigen::MatrixXd>& h,
                                   const Eigen::Ref<const Eigen::MatrixXd>& queries,
                                   FactoredKrigingBlock& block) const {
  const Eigen::Index n = size(), d = dim(), s = h.cols(), s4 = (s + 3) / 4 * 4;
  if (h.rows() != n || (p_ > 1 && (queries.rows() != s || queries.cols() != d)))
    fail("factored kriging", "wrong sizes: distances " + dims(h.rows(), h.cols()) + ", queries " +
                                 dims(queries.rows(), queries.cols()) + " (expected N x S with N = " +
                                 std::to_string(n) + ", and S x D for the universal form)");
  if (block.kernels.rows() != m8_ || block.kernels.cols() < s4)
    block.kernels = Eigen::MatrixXd::Zero(m8_, std::max<Eigen::Index>(s4, block.kernels.cols()));
  block.on_sample.resize(static_cast<std::size_t>(s));
  auto& kv = block.kernels;
  for (Eigen::Index q = 0; q < s; ++q) {
    Eigen::Index at = -1;
    if (h.col(q).minCoeff() == 0) h.col(q).minCoeff(&at);
    block.on_sample[static_cast<std::size_t>(q)] = at;
  }
  if (form_ == Form::bordered) {
    for (Eigen::Index q = 0; q < s; ++q) {
      auto col = kv.col(q);
      model_.evaluate(h.col(q).array(), col.head(n).array());
      if (scale_ != 1) col.head(n) /= scale_;
    }
  } else {
    // One vectorized variogram evaluation for the batch, then c = 1 - gamma* / s.
    if (block.work.rows() != n || block.work.cols() < s) block.work.resize(n, std::max(s, s4));
    block.work.leftCols(s) = h;
    Eigen::Map<Eigen::ArrayXd> g(block.work.data(), n * s);
    model_.evaluate(g, g);
    if (detail::quadratic_forms_fast()) {
      for (Eigen::Index q = 0; q < s; ++q)
        detail::one_minus_scaled_avx2(block.work.col(q).data(), 1.0 / scale_, kv.col(q).data(), n);
    } else {
      kv.topLeftCorner(n, s) = 1.0 - block.work.leftCols(s).array() * (1.0 / scale_);
    }
  }
  kv.row(n).head(s).setOnes();
  if (p_ > 1) kv.block(n + 1, 0, d, s) = queries.transpose();
}

void FactoredKriging::variances(const Eigen::Ref<const Eigen::MatrixXd>& h,
                                const Eigen::Ref<const Eigen::MatrixXd>& queries,
                                Eigen::Ref<Eigen::VectorXd> out, FactoredKrigingBlock& block) const {
  const Eigen::Index n = size(), m = this->m(), s = h.cols(), s4 = (s + 3) / 4 * 4;
  if (out.size() != s)
    fail("factored kriging", "output has " + std::to_string(out.size()) + " entries for " +
                                 std::to_string(s) + " queries");
  form_vectors(h, queries, block);
  auto& kv = block.kernels;
  if (block.forms.size() < s4) block.forms.resize(s4);
  double* forms = block.forms.data();
  const bool fast = detail::quadratic_forms_fast();
  if (form_ == Form::bordered) {
    if (fast) {
      // Columns s..s4 hold zeros or an earlier batch's vectors: finite, their forms unused.
      detail::quadratic_forms_avx2(m_.data(), m8_, kv.data(), s4, forms);
    } else {
      // k^T K^-1 k with K^-1 symmetric: twice the strictly upper part plus the diagonal, half the
      // multiplications of the full product.
      const auto k = kv.topLeftCorner(m, s);
      block.work.noalias() = inverse().triangularView<Eigen::StrictlyUpper>() * k;
      const auto diag = inverse().diagonal().array();
      for (Eigen::Index q = 0; q < s; ++q)
        forms[q] = 2 * block.work.col(q).dot(k.col(q)) + (diag * k.col(q).array().square()).sum();
    }
    for (Eigen::Index q = 0; q < s; ++q)
      out[q] = block.on_sample[static_cast<std::size_t>(q)] >= 0
                   ? 0.0
                   : scale_ * std::max(0.0, forms[q]);
    return;
  }
  if (fast) {
    kv.middleCols(s, s4 - s).setZero();
    detail::lower_triangular_norms_avx2(m_.data(), sign_.data(), m8_, kv.data(), s4, forms);
  } else {
    const Eigen::MatrixXd y =
        m_.topLeftCorner(m, m).triangularView<Eigen::Lower>() * kv.topLeftCorner(m, s);
    Eigen::Map<Eigen::VectorXd>(forms, s) =
        (y.array().square().colwise() * sign_.head(m).array()).colwise().sum().transpose();
  }
  for (Eigen::Index q = 0; q < s; ++q)
    out[q] = block.on_sample[static_cast<std::size_t>(q)] >= 0 ? 0.0 : scale_ * (1.0 + forms[q]);
  (void)n;
}

void FactoredKriging::multipliers(const FactoredKrigingBlock& block, Eigen::Index s,
                                  Eigen::Ref<Eigen::MatrixXd> out) const {
  if (form_ != Form::covariance) fail("factored kriging", "multipliers() is the covariance form's");
  const Eigen::Index n = size(), m = this->m();
  eigen_assert(out.rows() == p_ && out.cols() == s);
  const Eigen::MatrixXd z = m_.block(n, 0, p_, m) * block.kernels.topLeftCorner(m, s);
  out.noalias() = scale_ * lq_inv_t_ * z;
  for (Eigen::Index q = 0; q < s; ++q)
    if (block.on_sample[static_cast<std::size_t>(q)] >= 0) out.col(q).setZero();
}

void FactoredKriging::variances_after(const Eigen::Ref<const Eigen::MatrixXd>& h_c,
                                      const Eigen::Ref<const Eigen::MatrixXd>& h_x,
                                      const Eigen::Ref<const Eigen::MatrixXd>& h_cx,
                                      const Eigen::Ref<const Eigen::MatrixXd>& queries_c,
                                      const Eigen::Ref<const Eigen::MatrixXd>& queries_x,
                                      Eigen::Ref<Eigen::MatrixXd> out) const {
  const Eigen::Index m = this->m(), S = h_c.cols(), E = h_x.cols();
  if (h_cx.rows() != S || h_cx.cols() != E || out.rows() != S || out.cols() != E)
    fail("factored kriging", "wrong sizes: query-to-added distances " +
                                 dims(h_cx.rows(), h_cx.cols()) + ", output " +
                                 dims(out.rows(), out.cols()) + " (expected " + dims(S, E) + ")");
  FactoredKrigingBlock bc, bx;
  form_vectors(h_c, queries_c, bc);
  form_vectors(h_x, queries_x, bx);
  const auto kc = bc.kernels.topLeftCorner(m, S);
  const auto kx = bx.kernels.topLeftCorner(m, E);
  Eigen::MatrixXd g = h_cx;  // gamma(|c - x|)
  Eigen::Map<Eigen::ArrayXd> ga(g.data(), g.size());
  model_.evaluate(ga, ga);
  // The kriging error covariance cov(c, x) and the variances sigma^2(c), sigma^2(x), 0 on a sample.
  Eigen::MatrixXd cov(S, E);
  Eigen::ArrayXd sc(S), sx(E);
  if (form_ == Form::bordered) {
    // cov(c, x) = s r_c^T K^-1 r_x - gamma(|c - x|) (cov(c, c) is variance()'s form).
    const Eigen::MatrixXd wc = inverse() * kc, wx = inverse() * kx;
    cov.noalias() = kc.transpose() * wx;
    if (scale_ != 1) cov *= scale_;
    cov -= g;
    for (Eigen::Index q = 0; q < S; ++q)
      sc[q] = bc.on_sample[static_cast<std::size_t>(q)] >= 0
                  ? 0.0
                  : scale_ * std::max(0.0, wc.col(q).dot(kc.col(q)));
    for (Eigen::Index e = 0; e < E; ++e)
      sx[e] = bx.on_sample[static_cast<std::size_t>(e)] >= 0
                  ? 0.0
                  : scale_ * std::max(0.0, wx.col(e).dot(kx.col(e)));
  } else {
    // cov(c, x) = s (1 - gamma / s + <T c, T x>_sign) = s (1 + <T c, T x>_sign) - gamma.
    const auto t = m_.topLeftCorner(m, m).triangularView<Eigen::Lower>();
    const Eigen::MatrixXd yc = t * kc, yx = t * kx;
    const Eigen::MatrixXd syc = yc.array().colwise() * sign_.head(m).array();
    cov.noalias() = syc.transpose() * yx;
    cov = (scale_ * (1.0 + cov.array())).matrix() - g;
    for (Eigen::Index q = 0; q < S; ++q)
      sc[q] = bc.on_sample[static_cast<std::size_t>(q)] >= 0
                  ? 0.0
                  : std::max(0.0, scale_ * (1.0 + syc.col(q).dot(yc.col(q))));
    const Eigen::MatrixXd syx = yx.array().colwise() * sign_.head(m).array();
    for (Eigen::Index e = 0; e < E; ++e)
      sx[e] = bx.on_sample[static_cast<std::size_t>(e)] >= 0
                  ? 0.0
                  : std::max(0.0, scale_ * (1.0 + syx.col(e).dot(yx.col(e))));
  }
  // Conditioning on x (exact for kriging with the variogram held): sigma^2(c) - cov^2 / sigma^2(x).
  for (Eigen::Index e = 0; e < E; ++e)
    for (Eigen::Index q = 0; q < S; ++q) {
      double s2 = sc[q];
      if (sx[e] > 0) s2 = std::max(0.0, s2 - cov(q, e) * cov(q, e) / sx[e]);
      out(q, e) = s2;
    }
}

Eigen::MatrixXd bordered_inverse(const VariogramModel& model,
                                 const Eigen::Ref<const Eigen::MatrixXd>& distances) {
  const Eigen::Index n = distances.rows();
  Eigen::MatrixXd k(n + 1, n + 1);
  Eigen::ArrayXd column(n);
  for (Eigen::Index j = 0; j < n; ++j) {
    model.evaluate(distances.col(j).array(), column);
    k.col(j).head(n) = column.matrix();
  }
  k.row(n).setOnes();
  k.col(n).setOnes();
  k(n, n) = 0;
  return k.inverse();
}

}  // namespace gmi::geostat
