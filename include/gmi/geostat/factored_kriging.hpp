#pragma once
// FactoredKriging: one kriging system's factorization (one variogram over one set of samples: a
// frame of a gmi model, or a `gmi geostat krige` run), and everything asked of it: the weights of
// a query, the kriging variance of one or many queries, and the variance a query would have with
// one more sample (docs/method.md, "Reliability"). The one place where k^T K^-1 k is computed:
// the synthesizer's reliability and weights, Synthesizer::reliabilities (the reliability map),
// nus_after (where to capture next) and KrigingBatch all ask it.
//
// Two forms of the same system (kriging.hpp for K, gamma*, f):
//  - bordered: K^-1 of the bordered matrix K = [[Gamma / s, F], [F^T, 0]] (s = the model's sill,
//    KrigingSystem::sill_scale()), explicit. The kernel vector of a query is k = [gamma*(q); f(q)]
//    (what a dual-form prediction multiplies alpha with); with r = [gamma* / s; f] the solution is
//    K^-1 r (weights b: its first N entries; multipliers: the rest times s) and the variance
//    s r^T K^-1 r. Any variogram (the linear one too). gmi models store K^-1 (FrameModel).
//  - covariance (bounded models): Cs = 1 - Gamma / s = L L^T, Q = F^T Cs^-1 F = Lq Lq^T, and one
//    lower-triangular T with T [c; f] = [L^-1 c; Lq^-1 (f - F^T Cs^-1 c)] for c = 1 - gamma* / s;
//    the variance is s (1 - |L^-1 c|^2 + |Lq^-1 w|^2): (N + P)^2 / 2 multiply-adds a query, four
//    queries at a time in AVX2. gstat's form; `gmi geostat krige`.
// Both give the same numbers to rounding (tests/geostat/factored_kriging_test.cpp checks them
// against a direct dense solve and against gstat's oracle through KrigingBatch).
//
// Distances are the caller's: a query is given by its distances h to the N samples (and its
// coordinates, for the universal form's drift), so that the caller chooses the metric (gmi
// normalizes control axes) and can share one distance vector between frames. A query at distance
// exactly 0 from a sample gets the exact answer there: variance 0.
//
// Immutable after construction; const methods are thread-safe (one FactoredKrigingBlock and one
// scratch vector per thread). Calls taking caller buffers allocate nothing once the buffers have
// their size.

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "gmi/geostat/kriging.hpp"
#include "gmi/geostat/model.hpp"

namespace gmi::geostat {

// Reusable scratch of FactoredKriging::variances for a batch of queries: sized on first use (and
// when the system's size grows); no allocation after that for batches no larger.
struct FactoredKrigingBlock {
  // After variances(): column q (q < the batch's size) holds query q's vector in the form's terms
  // (bordered: r = [gamma* / s; f(q)]; covariance: [1 - gamma* / s; f(q)]), zero beyond N + P rows.
  Eigen::MatrixXd kernels;
  // After variances(): the sample that query q coincides with (distance 0), or -1.
  std::vector<Eigen::Index> on_sample;
  Eigen::MatrixXd work;   // the variogram values (covariance form), the fallback's products
  Eigen::VectorXd forms;  // the quadratic forms of the batch
};

class FactoredKriging {
 public:
  enum class Form { bordered, covariance };

  FactoredKriging() = default;
  // The bordered form of `system` (K^-1 from the system's own LU; no second factorization).
  explicit FactoredKriging(const KrigingSystem& system);
  // The bordered form from a stored K^-1 ((N + P) x (N + P)) of the system of these points (N x D),
  // model and drift form, as KrigingSystem::inverse() gave it. Throws gmi::Error for wrong sizes.
  FactoredKriging(const Eigen::Ref<const Eigen::MatrixXd>& points, const VariogramModel& model,
                  KrigingForm drift, const Eigen::Ref<const Eigen::MatrixXd>& k_inverse);
  // The covariance form of `system`, or nothing when it has none: the linear model (no sill), or a
  // covariance matrix (or its drift's Q) that is numerically not positive definite.
  static std::optional<FactoredKriging> covariance(const KrigingSystem& system);
  // Covariance form: the dual coefficients [a; beta] (N + P) of one channel of values (N, as for
  // KrigingSystem::dual): beta the generalized least-squares drift, a = Cs^-1 (v - F beta); the
  // kriged part of a prediction is [c; f] . [a; beta] with c, f as in block.kernels.
  Eigen::VectorXd dual(const Eigen::Ref<const Eigen::VectorXd>& values) const;

  Form form() const { return form_; }
  KrigingForm drift() const { return drift_; }
  Eigen::Index size() const { return points_.rows(); }  // N
  Eigen::Index dim() const { return points_.cols(); }   // D
  Eigen::Index drift_terms() const { return p_; }       // P: 1 (ordinary) or D + 1 (universal)
  const VariogramModel& model() const { return model_; }
  const Eigen::MatrixXd& points() const { return points_; }
  double sill_scale() const { return scale_; }  // s: the model's sill, 1 if that is 0

  // The kernel vector k = [gamma(h); f(q)] (N + P) of a query at distances h (N) from the samples,
  // at q (D coordinates; read by the universal form only, may be empty for the ordinary one).
  void kernel(const Eigen::Ref<const Eigen::VectorXd>& h, const Eigen::Ref<const Eigen::VectorXd>& q,
              Eigen::Ref<Eigen::VectorXd> k) const;

  // Bordered form. solution (N + P) = [b; multipliers] of the query whose kernel vector is k (as
  // KrigingSystem::solve gives them); b sums to 1.
  void solve(const Eigen::Ref<const Eigen::VectorXd>& k, Eigen::Ref<Eigen::VectorXd> solution) const;
  // Bordered form. The kriging variance sigma^2 >= 0 (the model's units) of the query whose kernel
  // vector is k; 0 when at_sample (the query coincides with a sample: exact there, where the
  // product would leave ~1e-16 of cancellation). scratch: N + P entries.
  double variance(const Eigen::Ref<const Eigen::VectorXd>& k, Eigen::Ref<Eigen::VectorXd> scratch,
                  bool at_sample = false) const;

  // Either form. The variances (S) of S queries: h N x S (query q's distances in column q),
  // queries S x D (universal form; 0 x 0 for ordinary). With AVX2 and FMA four queries at a time
  // (quadratic_forms.hpp), else Eigen. Leaves the batch's vectors in block.
  void variances(const Eigen::Ref<const Eigen::MatrixXd>& h,
                 const Eigen::Ref<const Eigen::MatrixXd>& queries, Eigen::Ref<Eigen::VectorXd> out,
                 FactoredKrigingBlock& block) const;
  // Covariance form, after variances() on the same block: the multipliers (P x S, the model's
  // units) of its S queries, 0 at a sample.
  void multipliers(const FactoredKrigingBlock& block, Eigen::Index s,
                   Eigen::Ref<Eigen::MatrixXd> out) const;

  // Either form. The variance at S queries c with one more sample at each of E points x (out S x
  // E): sigma^2(c) - cov(c, x)^2 / sigma^2(x), cov the kriging error covariance of c and x (exact:
  // the variance of the system refitted with x added, the variogram held). h_c N x S and h_x N x E
  // the distances to the samples, h_cx S x E those between the queries and the added points;
  // queries_c S x D and queries_x E x D (universal form; 0 x 0 for ordinary). 0 where c is a
  // sample or coincides with x; the variance as it is where x is a sample. Allocates.
  void variances_after(const Eigen::Ref<const Eigen::MatrixXd>& h_c,
                       const Eigen::Ref<const Eigen::MatrixXd>& h_x,
                       const Eigen::Ref<const Eigen::MatrixXd>& h_cx,
                       const Eigen::Ref<const Eigen::MatrixXd>& queries_c,
                       const Eigen::Ref<const Eigen::MatrixXd>& queries_x,
                       Eigen::Ref<Eigen::MatrixXd> out) const;

  // Bordered form: K^-1, (N + P) x (N + P).
  Eigen::Block<const Eigen::MatrixXd> inverse() const { return m_.topLeftCorner(m(), m()); }

 private:
  Eigen::Index m() const { return size() + p_; }
  void check_bordered(const char* what) const;
  // The form's vectors of S queries into block.kernels (and block.on_sample).
  void form_vectors(const Eigen::Ref<const Eigen::MatrixXd>& h,
                    const Eigen::Ref<const Eigen::MatrixXd>& queries, FactoredKrigingBlock& block) const;
  Form form_ = Form::bordered;
  KrigingForm drift_ = KrigingForm::ordinary;
  Eigen::MatrixXd points_;  // N x D
  VariogramModel model_;
  Eigen::Index p_ = 1;
  double scale_ = 1;
  Eigen::Index m8_ = 0;  // N + P rounded up to a multiple of 8
  // Bordered: K^-1, m8 x m8, zero beyond N + P. Covariance: T, m8 x m8 lower triangular.
  Eigen::MatrixXd m_;
  Eigen::VectorXd sign_;      // covariance: -1 on the first N rows, +1 on the next P, 0 beyond
  Eigen::MatrixXd lq_inv_t_;  // covariance: Lq^-T, P x P (multipliers = s Lq^-T z)
};

// The inverse of the ordinary bordered system [[gamma(d_ij), 1], [1^T, 0]] ((N + 1) x (N + 1)) of
// a variogram over the samples' pairwise distances d (N x N), unscaled: what a gmi kernel group's
// dual coefficients alpha solve, when its variogram is not the frame's stored one. Its diagonal
// gives the closed-form leave-one-out residuals alpha_i / (K^-1)_ii (the expected error's
// calibration, the suggest criterion's error factors).
Eigen::MatrixXd bordered_inverse(const VariogramModel& model,
                                 const Eigen::Ref<const Eigen::MatrixXd>& distances);

}  // namespace gmi::geostat
