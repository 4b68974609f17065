#pragma once
// Kriging with a fixed variogram model (docs/method.md 5 and 10).
//
// Two forms share one class:
//  - ordinary (the paper's two-step, default): the trend is removed first (TrendDesign) and the
//    residuals are kriged with K = [[Gamma, 1], [1^T, 0]]; [b; lambda] = K^-1 [gamma*(c); 1];
//    weights sum to 1; variance b . gamma* + lambda.
//  - universal (textbook, gstat's krige with a linear drift): K = [[Gamma, F], [F^T, 0]], F = [1
//  C];
//    [b; mu] = K^-1 [gamma*(c); f(c)], f(c) = (1, c); the weights also reproduce the linear trend;
//    the values are kriged directly (no trend removed); variance b . gamma* + mu . f(c).
// Gamma_ij = gamma(||c_i - c_j||) (0 on the diagonal), gamma*(c)_i = gamma(||c_i - c||).
// "P" below is the number of drift terms: 1 (ordinary) or D + 1 (universal).
//
// Dual form: alpha = K^-1 [v; 0] (N + P rows, one column per channel) for channel values v (the
// residuals in ordinary form, the raw values in universal form). Then the kriged part of a
// prediction is [gamma*(c); f(c)] . alpha: N model evaluations and (N + P) x M multiply-adds.
//
// Per frame (interpolator): KrigingSystem system(C, model); system.dual(R, alpha);
// per query: system.gamma_star(c, g); system.predict_dual(c, g, alpha, trend_coefficients, out).
// Weights and variance on request: system.solve(c, g, ws) then ws.weights / ws.multipliers,
// system.variance(c, g, ws), reliability(variance, model).
// The system is immutable after construction; const methods taking caller buffers allocate nothing
// and are thread-safe (one KrigingWorkspace per thread).

#include <Eigen/Core>
#include <Eigen/LU>
#include <memory>

#include "gmi/geostat/model.hpp"

namespace gmi::geostat {

enum class KrigingForm { ordinary, universal };

struct KrigingSettings {
  KrigingForm form = KrigingForm::ordinary;
  // A system whose reciprocal condition number (1-norm estimate) is below this is refused as
  // numerically singular (gmi::Error). Unitless, default 1e-15.
  double min_rcond = 1e-15;
};

class KrigingSystem;
class FactoredKriging;

// Scratch for solving for weights at one query; sized for one system (N + P).
struct KrigingWorkspace {
  KrigingWorkspace() = default;
  explicit KrigingWorkspace(const KrigingSystem& system);
  Eigen::VectorXd rhs;       // [gamma* / sill_scale; f(c)]
  Eigen::VectorXd solution;  // [b; lambda or mu]
  // Views into solution after KrigingSystem::solve.
  Eigen::Ref<const Eigen::VectorXd> weights() const { return solution.head(n_); }
  Eigen::Ref<const Eigen::VectorXd> multipliers() const {
    return solution.tail(solution.size() - n_);
  }

 private:
  friend class KrigingSystem;
  Eigen::Index n_ = 0;
};

// One query's full answer (allocating convenience; see KrigingSystem::estimate).
struct KrigingEstimate {
  double prediction = 0;        // kriged part only (ordinary: the residual; universal: the value)
  double variance = 0;          // kriging variance sigma_E^2, may be ~ -1e-16 at samples
  double reliability = 1;       // rho = 1 - min(1, sqrt(max(0, variance) / (theta0 + theta1)))
  Eigen::VectorXd weights;      // b, N entries
  Eigen::VectorXd multipliers;  // lambda (1) or mu (D + 1)
};

class KrigingSystem {
 public:
  // points: N x D, one row per sample. Throws gmi::Error on duplicate points (naming both 0-based
  // rows), an invalid model, N < 2 (ordinary) or N < D + 2 (universal), or a numerically singular
  // system (reporting its reciprocal condition number).
  KrigingSystem(const Eigen::Ref<const Eigen::MatrixXd>& points, const VariogramModel& model,
                const KrigingSettings& settings = {});

  Eigen::Index size() const { return points_.rows(); }  // N
  Eigen::Index dim() const { return points_.cols(); }   // D
  Eigen::Index drift_terms() const { return p_; }       // P
  KrigingForm form() const { return settings_.form; }
  const VariogramModel& model() const { return model_; }
  const Eigen::MatrixXd& points() const { return points_; }
  // The bordered matrix K as factored, (N + P) x (N + P), with its variogram block Gamma divided by
  // sill_scale() (so that its condition number does not depend on the unit of the values).
  const Eigen::MatrixXd& matrix() const { return k_; }
  // K^-1 from the factorization the system already holds (no second factorization).
  Eigen::MatrixXd inverse() const { return lu_.inverse(); }
  // theta0 + theta1 of the model (1 if that is 0).
  double sill_scale() const { return scale_; }
  // Reciprocal condition number (1-norm, LU-based estimate) of the scaled K.
  double rcond() const { return rcond_; }

  // gamma*(c): query D entries, out N entries. No allocation.
  void gamma_star(const Eigen::Ref<const Eigen::VectorXd>& query,
                  Eigen::Ref<Eigen::VectorXd> out) const;

  // Dual coefficients: values N x M (one column per channel) -> alpha (N + P) x M.
  Eigen::MatrixXd dual(const Eigen::Ref<const Eigen::MatrixXd>& values) const;
  void dual(const Eigen::Ref<const Eigen::MatrixXd>& values,
            Eigen::Ref<Eigen::MatrixXd> alpha) const;

  // out (M) = [gamma*; f(query)] . alpha, plus the trend m(query) when trend_coefficients
  // ((D + 1) x M, from TrendDesign::fit) is non-empty (ordinary form). gamma_star: N entries from
  // gamma_star(query). No allocation.
  void predict_dual(const Eigen::Ref<const Eigen::VectorXd>& query,
                    const Eigen::Ref<const Eigen::VectorXd>& gamma_star,
                    const Eigen::Ref<const Eigen::MatrixXd>& alpha,
                    const Eigen::Ref<const Eigen::MatrixXd>& trend_coefficients,
                    Eigen::Ref<Eigen::VectorXd> out) const;

  // Solves K [b; multipliers] = [gamma*; f(query)] into ws (sized for this system). No allocation.
  void solve(const Eigen::Ref<const Eigen::VectorXd>& query,
             const Eigen::Ref<const Eigen::VectorXd>& gamma_star, KrigingWorkspace& ws) const;
  // Kriging variance from a solved workspace: b . gamma* + multipliers . f(query).
  double variance(const Eigen::Ref<const Eigen::VectorXd>& query, const KrigingWorkspace& ws) const;

  // Weight form of a prediction: out (M) = b^T values (values N x M: the same matrix given to
  // dual()), plus the trend when trend_coefficients is non-empty. ws must be solved. No allocation.
  void predict_weights(const Eigen::Ref<const Eigen::VectorXd>& query, const KrigingWorkspace& ws,
                       const Eigen::Ref<const Eigen::MatrixXd>& values,
                       const Eigen::Ref<const Eigen::MatrixXd>& trend_coefficients,
                       Eigen::Ref<Eigen::VectorXd> out) const;

  // Everything for one query and one channel (values: N entries as for dual()); allocates.
  KrigingEstimate estimate(const Eigen::Ref<const Eigen::VectorXd>& query,
                           const Eigen::Ref<const Eigen::VectorXd>& values) const;

  // Batch: queries Q x D (one row per query), alpha from dual(), out Q x M. Adds the trend when
  // trend_coefficients is non-empty. Allocates one gamma* buffer per call.
  void predict_batch(const Eigen::Ref<const Eigen::MatrixXd>& queries,
                     const Eigen::Ref<const Eigen::MatrixXd>& alpha,
                     const Eigen::Ref<const Eigen::MatrixXd>& trend_coefficients,
                     Eigen::Ref<Eigen::MatrixXd> out) const;
  // Batch solve: queries Q x D (one row per query) -> solution (N + P) x Q, column k holding
  // [b; multipliers] of query k as solve() gives them, and variance (Q entries). One gamma* matrix
  // and one LU solve with Q right-hand sides (a matrix product) for the whole batch; the caller
  // splits a large batch into blocks to bound the (N + P) x Q buffer.
  void solve_batch(const Eigen::Ref<const Eigen::MatrixXd>& queries,
                   Eigen::Ref<Eigen::MatrixXd> solution,
                   Eigen::Ref<Eigen::VectorXd> variance) const;
  // Batch variances and reliabilities: queries Q x D, variance and reliability Q entries.
  void variance_batch(const Eigen::Ref<const Eigen::MatrixXd>& queries,
                      Eigen::Ref<Eigen::VectorXd> variance,
                      Eigen::Ref<Eigen::VectorXd> reliability) const;

 private:
  Eigen::MatrixXd points_;
  Eigen::MatrixXd pt_;  // points transposed, D x N (contiguous per sample)
  VariogramModel model_;
  KrigingSettings settings_;
  Eigen::Index p_ = 1;
  Eigen::MatrixXd k_;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu_;
  double rcond_ = 0;
  double scale_ = 1;
};

// Many queries against one system and one channel of values (the `gmi geostat krige` path),
// without a solve of the bordered system per query. For a bounded model (spherical, stable) it
// takes the covariance form of the same system (FactoredKriging::covariance, factored_kriging.hpp),
// as gstat does: per query one lower-triangular product and its signed squared norm, four
// queries at a time in AVX2 with FMA, a quarter of the work of the LU's two triangular solves;
// the prediction is [c; f] . [a; beta] (FactoredKriging::dual). The linear model (no sill), or a
// covariance matrix that is numerically not positive definite, takes the bordered system's LU
// (solve_batch). A query that coincides with a sample (distance exactly 0) gets the system's
// exact solution there: the sample's value, variance 0, multipliers 0. The numbers agree with
// solve()/variance() to rounding (a few 1e-15 of the sill; tests/geostat), not bit for bit.
class KrigingBatch {
 public:
  // values: N entries as for KrigingSystem::dual(). The system must outlive the batch.
  KrigingBatch(const KrigingSystem& system, const Eigen::Ref<const Eigen::VectorXd>& values);

  // queries Q x D; prediction and variance Q entries (the kriged part, as KrigingEstimate's);
  // multipliers: P x Q, or 0 x 0 to skip them. Allocates its block buffers once per call.
  void run(const Eigen::Ref<const Eigen::MatrixXd>& queries, Eigen::Ref<Eigen::VectorXd> prediction,
           Eigen::Ref<Eigen::VectorXd> variance, Eigen::Ref<Eigen::MatrixXd> multipliers) const;
  // False when the batch uses the LU (linear model, or Cs not positive definite).
  bool covariance_form() const { return covariance_form_; }

 private:
  const KrigingSystem& system_;
  Eigen::VectorXd values_;
  bool covariance_form_ = false;
  std::shared_ptr<const FactoredKriging> factored_;  // the covariance form, when it has one
  Eigen::VectorXd dual_;                             // [a; beta], N + P
};

// The reliability of a normalized kriging variance nu = sigma^2 / sill: rho = 1 - min(1,
// sqrt(max(0, nu))), one minus the kriging standard error in units of the prior standard deviation
// (docs/method.md, "Reliability"): 1 at a sample, 0 where kriging knows no more than the mean.
// nu <= 1e-13 (the rounding of a zero variance) gives exactly 1.
double reliability(double nu);
// reliability(variance / model.sill()). A model with zero sill gives 1 for variance <= 0 and 0
// otherwise.
double reliability(double variance, const VariogramModel& model);

// Throws gmi::Error naming the first two identical rows (0-based) of points (N x D), with `where`
// as the message's location.
void check_distinct(const Eigen::Ref<const Eigen::MatrixXd>& points, const char* where);

}  // namespace gmi::geostat
