#pragma once
// The offline builder: SampleSet -> immutable Model (docs/method.md 5-6). build_model runs its
// stages (choose p once; set up the RBF support; fit every aligned frame: linear trend of every
// channel with one factored design for all, the experimental variogram and fitted model of the
// kernel's scalar, the factored kriging system and its dual coefficients) through ModelBuilder, the
// class in builder.cpp that alone writes a Model's private data besides the loader.

#include <memory>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "gmi/core/progress.hpp"
#include "gmi/runtime/model.hpp"
#include "gmi/interp/pose_kernel.hpp"
#include "gmi/interp/sample_set.hpp"

namespace gmi {

// per-pose mode: which kernel blends the four root variables (floor position, height, heading).
//   Pose (gmi default): the frame's pose kernel, like the rotations. One set of weights for the
//     root and the legs keeps a planted foot's world position one fixed blend of the samples'
//     planted feet; with separate weights it slides (Bandai walks, leave-one-out: 3.34 cm per
//     contact against 1.81 with the pose kernel, captured clips 1.98).
//   PerElement: each root variable its own variogram and kernel (docs/method.md 6, the paper's).
enum class RootKernel { Pose, PerElement };
// How p is chosen when it is auto (docs/method.md, "Choosing p").
//   Control (gmi default, with the pairwise kernel): leave-one-out of what the user controls. Each
//     sample is left out, the model rebuilt from the others (the candidate shape fixed), the motion
//     synthesized at its control vector, and the extractor's constraint compared with the
//     sample's: the end effector's 3D position at its frame (its turning angle and height alone
//     leave the distance from the vertical axis free), otherwise the extracted control vector.
//     When the extractor is explicit, or the scores cannot tell the candidates apart (within 1%,
//     e.g. a root displacement the linear trend reproduces exactly), Positions decides.
//   Positions: leave-one-out (trend refitted per fold) of the body joint positions at every frame
//     with the candidate's pairwise kernels.
//   PoseChannels (the criterion of the other modes and of the scalar kernel): the summed
//     leave-one-out error of every rotation channel at the representative frame, blended with the
//     kernel fitted to the pose-distance scalar.
//   Scalar: the leave-one-out error of the pose-distance scalar itself (docs/method.md 5 read
//   literally).
enum class PCriterion { PoseChannels, Scalar, Positions, Control };
// per-pose mode: how the pose kernel's channels treat the linear trend in u.
//   TwoStep (the paper's, default): the trend fitted by least squares, its residuals kriged with
//     weights that sum to 1 (docs/method.md 5).
//   Constant: ordinary kriging of the values themselves (a constant unknown mean, no trend); the
//     pairwise kernel's variogram is then that of the values, not of trend residuals.
enum class PoseTrend { TwoStep, Constant };

// How the constraint's leave-one-out is computed (docs/method.md "Choosing p").
//   ClosedForm: per candidate one model's kernels, fitted on all N samples, held fixed across the
//     folds; every sample's leave-one-out pose vectors from one factorization per aligned frame
//     (geostat::LooSystem), then the same criterion on them. About one build per candidate.
//   FoldByFold: N builds per candidate, each fold's kernels fitted on its N - 1 samples.
//   Auto (default): closed form from kLooClosedFormMinSamples samples, fold by fold below (where
//     the kernels fitted with the left-out sample favour smooth kernels, measured at N = 16, and N
//     builds are cheap).
enum class LooMethod { Auto, ClosedForm, FoldByFold };
inline constexpr int kLooClosedFormMinSamples = 24;

struct BuildSettings {
  Mode mode = Mode::PerPose;   // interpolation mode
  VariogramOptions variogram;  // bins, p (auto = leave-one-out), representative frame
  // Samples to use (indices into the SampleSet); empty = all. Leave-one-out and sample reduction
  // build from subsets of one aligned SampleSet.
  std::vector<int> subset;
  // Relative threshold under which a channel's residuals count as zero (the trend is exact).
  double exact_tolerance = 1e-12;
  // Measure Model::reproduction_errors (N syntheses and pose errors against the captures, for the
  // expected pose error). The builder's own throwaway models (the fold-by-fold leave-one-out of
  // the choice of p, the decoder) leave it off.
  bool reproduction_errors = true;
  // per-pose mode: the kernel of the four root variables.
  RootKernel root_kernel = RootKernel::Pose;
  // How p is chosen when it is auto.
  PCriterion p_criterion = PCriterion::Control;
  // per-pose mode: the kernel from pairs of samples' residual body joint positions, pooled over
  // neighbouring frames (pose_kernel.hpp; default), or from the paper's scalar (false).
  bool pairwise_kernel = true;
  PoseKernelSettings pose_kernel;
  // per-pose mode: the trend of the channels the pose kernel blends.
  PoseTrend pose_trend = PoseTrend::TwoStep;
  // per-pose mode: the time increments dA on the pose kernel too (default), so that one set of
  // weights blends the whole pose and its timing; false: dA per-element (docs/method.md 6).
  bool timing_on_pose = true;
  // Anisotropy (docs/method.md "Anisotropy"): per-axis factors multiplying the samples' scales
  // (the model's distances are |(c - c_i) / (scales * axis_factors)|); empty = all 1.
  std::vector<double> axis_factors;
  // per-pose mode, pairwise kernel: choose axis_factors (axes 0..D-2, one at a time, among
  // anisotropy_candidates; the last axis keeps 1) jointly with p (when auto) by the constraint's
  // leave-one-out (PCriterion::Control). Nothing changes when the extractor is explicit or the
  // scores cannot tell the candidates apart (within 1%). Default false.
  bool anisotropy = false;
  std::vector<double> anisotropy_candidates{0.5, 0.75, 1, 1.5, 2, 3};
  // per-pose mode, pairwise kernel: choose pose_trend between TwoStep and Constant jointly with p
  // (when auto) by the constraint's leave-one-out (PCriterion::Control; an explicit family's
  // constraint is its poses at its keyframes, when it has them). Nothing changes when there is no
  // measurable constraint or the scores cannot tell the choices apart (within 1%). Manifest
  // `[variogram] pose_trend = "auto"`. Default false.
  bool choose_pose_trend = false;
  // How the constraint's leave-one-out that chooses p, the axis factors and the pose trend is
  // computed (docs/method.md "Choosing p", LooMethod). RootKernel::PerElement and
  // timing_on_pose = false always go fold by fold.
  LooMethod loo_method = LooMethod::Auto;
  // Experiments and tests (per-pose mode, pairwise kernel): use these kernels, one per aligned
  // frame, instead of fitting them.
  std::vector<PoseKernel> pose_kernels;
  // rbf mode: each sample's support radius as a multiple of its distance to the nearest other
  // sample (docs/method.md, the rbf baseline; gmi's 2). Comparisons with other baselines' choices.
  double rbf_support = 2.0;
  // Settings from the manifest.
  static BuildSettings from(const Manifest& manifest);
};

// Statistics of a build, for progress lines and benchmarks.
struct BuildReport {
  geostat::VariogramShape shape;  // the exponent used
  int systems = 0;                // kriging systems factored
  int linear_fallbacks = 0;       // variograms with < 2 non-empty bins
  int nugget_retries = 0;         // systems regularized with a tiny nugget after a singular fit
  double seconds = 0;             // wall time of the kernels: pose kernels and per-frame stage
  double p_seconds = 0;           // wall time of the choice of p (0 when p is fixed)
  // (shape, leave-one-out score) of every candidate when the pairwise kernel's shape was chosen.
  std::vector<std::pair<geostat::VariogramShape, double>> p_scores;
  // Which leave-one-out scored them: "constraint" (the extractor's constraint, file units) or
  // "positions" (body joint positions, file units); empty otherwise.
  std::string p_criterion;
  // The axis factors used (D entries; all 1 unless given or chosen) and, when chosen, the
  // constraint's leave-one-out score of the choice.
  std::vector<double> axis_factors;
  double anisotropy_score = 0;
  // The pose trend used, and when it was chosen (choose_pose_trend) the constraint's
  // leave-one-out score of each (trend, shape) tried: "two-step" or "constant", shape, score.
  PoseTrend pose_trend = PoseTrend::TwoStep;
  std::vector<std::tuple<PoseTrend, geostat::VariogramShape, double>> trend_scores;
  // When the axis factors were searched (anisotropy): every (factors, shape, score) tried.
  std::vector<std::tuple<std::vector<double>, geostat::VariogramShape, double>> anisotropy_scores;
  double loo_seconds = 0;  // wall time of every leave-one-out choice (axis factors, trend, p)
};

std::shared_ptr<const Model> build_model(const SampleSet& samples, const BuildSettings& settings,
                                         Progress& progress, BuildReport* report = nullptr);

// The variogram exponent build_model uses for these samples (settings.subset, or all): the
// settings' p when given, else the leave-one-out choice among the candidates at the representative
// frame (settings.p_criterion). Throws gmi::Error like build_model for too few samples.
geostat::VariogramShape choose_p(const SampleSet& samples, const BuildSettings& settings);

// The closed-form leave-one-out pose vectors behind the choice of p (docs/method.md "Choosing p"):
// the per-pose model with the pairwise kernel of `shape` on settings.subset (or all samples), with
// the settings' axis factors and pose trend. Per aligned frame t an N x C matrix whose row k is
// the pose vector predicted at sample k's control by the other N - 1 with the kernels fitted on
// all N held fixed (settings.pose_kernels when given), the trend refitted per fold (two-step) or
// absent (constant): what building each fold with those kernels and
// synthesizing its pose vectors gives, to rounding. Per-pose mode with the root and dA on the
// pose kernel only; throws gmi::Error otherwise.
std::vector<Eigen::MatrixXd> loo_pose_vectors(const SampleSet& samples,
                                              const BuildSettings& settings,
                                              const geostat::VariogramShape& shape);

}  // namespace gmi
