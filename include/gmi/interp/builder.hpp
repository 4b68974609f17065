#pragma once
// ModelBuilder: SampleSet -> immutable Model (docs/method.md 5-6). Per aligned frame: linear trend
// of every channel (one factored design for all), the experimental variogram and fitted model of
// the kernel's scalar, the factored kriging system and its dual coefficients.

#include <memory>
#include <optional>
#include <vector>

#include "gmi/core/progress.hpp"
#include "gmi/interp/model.hpp"
#include "gmi/interp/sample_set.hpp"

namespace gmi {

// per-pose mode: which kernel blends the four root variables (floor position, height, heading).
//   Pose (gmi default): the frame's pose kernel, like the rotations. One set of weights for the
//     root and the legs keeps a planted foot's world position one fixed blend of the samples'
//     planted feet; with separate weights it slides (Bandai walks, leave-one-out: 3.34 cm per
//     contact against 1.81 with the pose kernel, captured clips 1.98).
//   PerElement: each root variable its own variogram and kernel (docs/method.md 6, the paper's).
enum class RootKernel { Pose, PerElement };
// How p is chosen by leave-one-out at the representative frame.
//   PoseChannels (gmi default): the summed LOO error of every rotation channel blended with the
//     kernel fitted to the pose-distance residuals (what the kernel is used for). On the reaching
//     family the scalar's own LOO picks p = 2, whose runaway Gaussian kernel gives 3.5x the hand
//     error of p = 1.
//   Scalar: the LOO error of the pose-distance scalar itself (docs/method.md 5 read literally).
enum class PCriterion { PoseChannels, Scalar };

struct BuildSettings {
  Mode mode = Mode::PerPose;   // interpolation mode
  VariogramOptions variogram;  // bins, p ("auto" = leave-one-out), representative frame
  // Samples to use (indices into the SampleSet); empty = all. Leave-one-out and sample reduction
  // build from subsets of one aligned SampleSet.
  std::vector<int> subset;
  // Relative threshold under which a channel's residuals count as zero (the trend is exact).
  double exact_tolerance = 1e-12;
  // per-pose mode: the kernel of the four root variables (dA is always per-element).
  RootKernel root_kernel = RootKernel::Pose;
  // How p is chosen when the manifest says "auto".
  PCriterion p_criterion = PCriterion::PoseChannels;
  // Settings from the manifest.
  static BuildSettings from(const Manifest& manifest);
};

// Statistics of a build, for progress lines and benchmarks.
struct BuildReport {
  double p = 0;              // the exponent used
  int systems = 0;           // kriging systems factored
  int linear_fallbacks = 0;  // variograms with < 2 non-empty bins
  int nugget_retries = 0;    // systems regularized with a tiny nugget after a singular fit
  double seconds = 0;        // wall time of the per-frame stage
};

std::shared_ptr<Model> build_model(const SampleSet& samples, const BuildSettings& settings,
                                   Progress& progress, BuildReport* report = nullptr);

// The uniform cubic B-spline of the RBF baseline (Rose et al. 1998), support radius r: B(d / r)
// with B(x) = 2/3 - 4x^2 + 4x^3 for x < 1/2, (4/3)(1 - x)^3 for 1/2 <= x < 1, 0 beyond.
double rbf_basis(double d, double r);

}  // namespace gmi
