#pragma once
// Leave-one-out cross-validation with a fixed variogram model, and the choice of the stable
// exponent p by it (docs/method.md 5).

#include <Eigen/Core>
#include <vector>

#include "gmi/geostat/fit.hpp"
#include "gmi/geostat/model.hpp"
#include "gmi/geostat/variogram.hpp"

namespace gmi::geostat {

enum class LooVariant {
  two_step_refit,        // trend refitted on the N - 1 others, ordinary kriging of their residuals
  two_step_fixed_trend,  // full-data trend residuals, ordinary kriging without point i
  universal,             // universal kriging without point i (gstat's krige.cv)
};

struct LooResult {
  Eigen::VectorXd prediction;  // N: prediction at c_i without sample i
  Eigen::VectorXd error;       // N: observed - prediction
  Eigen::VectorXd variance;    // N: kriging variance at c_i without sample i
  double sse = 0;              // sum of squared errors
  double rmse = 0;             // sqrt(sse / N)
};

// points: N x D, one row per sample; values: N entries. theta fixed in every fold. Needs
// N >= D + 3 for the refit variant and universal (each fold keeps N - 1 >= D + 2 points).
LooResult leave_one_out(const Eigen::Ref<const Eigen::MatrixXd>& points,
                        const Eigen::Ref<const Eigen::VectorXd>& values,
                        const VariogramModel& model,
                        LooVariant variant = LooVariant::two_step_refit);

struct PSelectionSettings {
  std::vector<double> candidates = {0, 0.5, 1, 1.5, 2};  // exponents; 0 = spherical
  VariogramSettings variogram;
  FitSettings fit;
  LooVariant variant = LooVariant::two_step_refit;  // criterion: smallest LOO SSE
};

struct PSelection {
  std::vector<double> candidates;
  std::vector<FitResult> fits;   // per candidate, fitted to the full-data residual variogram
  std::vector<LooResult> loo;    // per candidate, with that fit's theta
  std::size_t best = 0;          // index of the smallest SSE (the first on ties)
  EmpiricalVariogram variogram;  // of the full-data trend residuals
  const FitResult& best_fit() const { return fits[best]; }
};

// Fits every candidate exponent to the variogram of the full-data trend residuals of `values` and
// picks the one with the smallest leave-one-out SSE.
PSelection select_p(const Eigen::Ref<const Eigen::MatrixXd>& points,
                    const Eigen::Ref<const Eigen::VectorXd>& values,
                    const PSelectionSettings& settings = {});

}  // namespace gmi::geostat
