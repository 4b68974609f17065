#pragma once
// ModelBuilder: SampleSet -> immutable Model (METHOD.md 5-6). Per aligned frame: linear trend of
// every channel (one factored design for all), the experimental variogram and fitted model of the
// kernel's scalar, the factored kriging system and its dual coefficients.

#include <memory>
#include <optional>
#include <vector>

#include "gmi/core/progress.hpp"
#include "gmi/interp/model.hpp"
#include "gmi/interp/sample_set.hpp"

namespace gmi {

struct BuildSettings {
  Mode mode = Mode::PerPose;       // interpolation mode
  VariogramOptions variogram;      // bins, p ("auto" = leave-one-out), representative frame
  // Samples to use (indices into the SampleSet); empty = all. Leave-one-out and sample reduction
  // build from subsets of one aligned SampleSet.
  std::vector<int> subset;
  // Relative threshold under which a channel's residuals count as zero (the trend is exact).
  double exact_tolerance = 1e-12;
  // Settings from the manifest.
  static BuildSettings from(const Manifest& manifest);
};

// Statistics of a build, for progress lines and benchmarks.
struct BuildReport {
  double p = 0;                 // the exponent used
  int systems = 0;              // kriging systems factored
  int linear_fallbacks = 0;     // variograms with < 2 non-empty bins
  int nugget_retries = 0;       // systems regularized with a tiny nugget after a singular fit
  double seconds = 0;           // wall time of the per-frame stage
};

std::shared_ptr<Model> build_model(const SampleSet& samples, const BuildSettings& settings,
                                   Progress& progress, BuildReport* report = nullptr);

// The uniform cubic B-spline of the RBF baseline (Rose et al. 1998), support radius r: B(d / r)
// with B(x) = 2/3 - 4x^2 + 4x^3 for x < 1/2, (4/3)(1 - x)^3 for 1/2 <= x < 1, 0 beyond.
double rbf_basis(double d, double r);

}  // namespace gmi
