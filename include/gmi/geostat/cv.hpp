#pragma once
// Leave-one-out cross-validation with a fixed variogram model, and the choice of the stable
// exponent p by it (docs/method.md 5).
//
// The N folds cost one factorization (Dubrule 1983): with B the inverse of the bordered kriging
// matrix K = [[Gamma, F], [F^T, 0]] of all N samples, the fold without sample i predicts
// z_i - (B [z; 0])_i / B_ii with the kriging variance -1 / B_ii, because K without row and column i
// is the fold's system and its right-hand side at c_i is column i of K. The two-step variant with
// the trend refitted per fold adds the fold's trend change, a rank-one down-date of the
// least-squares fit (beta_-i = beta - (X^T X)^-1 x_i r_i / (1 - h_ii)), which gives (ordinary B,
// hat H = X X^+)
//   error_i = ((B r)_i + (B H)_ii r_i / (1 - h_ii)) / B_ii,   r the full-data trend residuals.
// Each is exact: the results equal the fold-by-fold ones to rounding.
//
// B's variogram block is the same for any bordering F of the same column space, and for a model
// with a sill it equals minus that of the covariance form [[-M, F], [F^T, 0]], M = 1 1^T - Gamma /
// sill (positive definite), so the work is one Cholesky factorization of M and the inverse of its
// triangular factor: about (2/3) N^3 flops for all three variants together (N = 2000: about a
// second on one core). Models without a sill, or an M that is not numerically positive definite,
// use an LU factorization of K itself (about 3 N^3 flops per drift).

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "gmi/core/progress.hpp"
#include "gmi/geostat/fit.hpp"
#include "gmi/geostat/model.hpp"
#include "gmi/geostat/variogram.hpp"

namespace gmi::geostat {

enum class LooVariant {
  two_step_refit,        // trend refitted on the N - 1 others, ordinary kriging of their residuals
  two_step_fixed_trend,  // full-data trend residuals, ordinary kriging without point i
  universal,             // universal kriging without point i (gstat's krige.cv)
  ordinary,              // ordinary kriging of the values themselves without point i (no trend)
};

struct LooResult {
  Eigen::VectorXd prediction;  // N: prediction at c_i without sample i
  Eigen::VectorXd error;       // N: observed - prediction
  Eigen::VectorXd variance;    // N: kriging variance at c_i without sample i
  double sse = 0;              // sum of squared errors
  double rmse = 0;             // sqrt(sse / N)
};

// How LooSystem factors: automatic (the Cholesky covariance form when the model has a sill and M is
// numerically positive definite, else LU), or lu (always the LU of the bordered matrix: slower,
// kept for checking one against the other).
enum class LooFactorization { automatic, lu };

// The factored leave-one-out of one point set and one model, for any number of value vectors
// (O(N^2) each) and every variant. Immutable after construction; const methods are thread-safe.
class LooSystem {
 public:
  // points: N x D, one row per sample, distinct, with a full-rank trend design (N >= D + 2);
  // model: valid. Throws gmi::Error for duplicate points, a rank-deficient design, or a
  // numerically singular kriging system (reciprocal condition number below 1e-15).
  LooSystem(const Eigen::Ref<const Eigen::MatrixXd>& points, const VariogramModel& model,
            LooFactorization factorization = LooFactorization::automatic);
  ~LooSystem();
  LooSystem(LooSystem&&) noexcept;
  LooSystem& operator=(LooSystem&&) noexcept;

  Eigen::Index size() const;  // N
  // values: N entries. Throws gmi::Error when a variant with a trend (refit, universal) needs
  // N >= D + 3 and has fewer, or
  // when a fold is singular (its trend design loses rank without sample i, or its kriging system).
  LooResult run(const Eigen::Ref<const Eigen::VectorXd>& values, LooVariant variant) const;
  // Errors only (observed - prediction), values N x M -> N x M, one column per channel.
  Eigen::MatrixXd errors(const Eigen::Ref<const Eigen::MatrixXd>& values, LooVariant variant) const;
  // Kriging variance of each fold at its left-out sample (N entries).
  Eigen::VectorXd variance(LooVariant variant) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// points: N x D, one row per sample; values: N entries. theta fixed in every fold. Needs
// N >= D + 3 for the refit variant and universal (each fold keeps N - 1 >= D + 2 points), and
// N >= D + 2 (the full-data trend) for the fixed-trend variant. One LooSystem per call.
LooResult leave_one_out(const Eigen::Ref<const Eigen::MatrixXd>& points,
                        const Eigen::Ref<const Eigen::VectorXd>& values,
                        const VariogramModel& model,
                        LooVariant variant = LooVariant::two_step_refit);

struct PSelectionSettings {
  std::vector<VariogramShape> candidates = default_shape_candidates();
  VariogramSettings variogram;
  FitSettings fit;
  LooVariant variant = LooVariant::two_step_refit;  // criterion: smallest LOO SSE
};

struct PSelection {
  std::vector<VariogramShape> candidates;
  std::vector<FitResult> fits;   // per candidate, fitted to the full-data residual variogram
  std::vector<LooResult> loo;    // per candidate, with that fit's theta
  std::size_t best = 0;          // index of the smallest SSE (the first on ties)
  EmpiricalVariogram variogram;  // of the full-data trend residuals
  const FitResult& best_fit() const { return fits[best]; }
};

// Fits every candidate exponent to the variogram of the full-data trend residuals of `values` and
// picks the one with the smallest leave-one-out SSE. Reports one progress step per candidate.
PSelection select_p(const Eigen::Ref<const Eigen::MatrixXd>& points,
                    const Eigen::Ref<const Eigen::VectorXd>& values,
                    const PSelectionSettings& settings = {});
PSelection select_p(const Eigen::Ref<const Eigen::MatrixXd>& points,
                    const Eigen::Ref<const Eigen::VectorXd>& values,
                    const PSelectionSettings& settings, Progress& progress);

}  // namespace gmi::geostat
