#pragma once
// Evaluation of models (docs/method.md 9): control accuracy over random control vectors (the
// paper's Table 1), leave-one-out on a sample set (Fig. 6), with foot sliding and timings.

#include <Eigen/Core>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "gmi/core/progress.hpp"
#include "gmi/metrics/foot_sliding.hpp"
#include "gmi/runtime/aim.hpp"
#include "gmi/interp/builder.hpp"
#include "gmi/runtime/expected_error.hpp"
#include "gmi/runtime/model.hpp"
#include "gmi/interp/sample_set.hpp"

namespace gmi {

// S control vectors uniform inside the model's bounds (S x D), drawn from gen::SplitMix64 seeded
// with `seed` (portable: the same vectors with every compiler and standard library).
Eigen::MatrixXd uniform_controls(const Model& model, int count, std::uint64_t seed);

// Reliability rho(c) of each row of `controls` (S x D).
Eigen::VectorXd reliabilities(std::shared_ptr<const Model> model, const Eigen::MatrixXd& controls);

struct AccuracyRegion {
  double threshold = 0;  // rho >= threshold (0: every query)
  int count = 0;         // queries in the region
  double max_error = 0;  // MAX ||c - c_hat|| (axes' units)
  double rmse = 0;       // sqrt(mean ||c - c_hat||^2)
  // Of AccuracyOptions::truth's errors (0 without a judge).
  double truth_max = 0, truth_rmse = 0;
};

struct AccuracyResult {
  std::vector<AccuracyRegion> regions;  // one per threshold, in the order given
  Eigen::VectorXd errors;               // S: ||c - c_hat||
  Eigen::MatrixXd achieved;             // S x D: c_hat
  double pearson = 0;                   // correlation of errors with rho
  double synth_seconds_per_frame = 0;   // mean synthesis time per output frame
  // With AccuracyOptions::truth: its error per query (S), and Pearson of those with rho.
  Eigen::VectorXd truth_errors;
  double truth_pearson = 0;
  // With AccuracyOptions::aim: mean motions synthesized per query, and the controls used (S x D).
  double mean_syntheses = 1;
  // Aimed queries whose kept iterate still misses by more than 1e-3 of the axes' ranges
  // (AimResult::error): where aiming did not converge.
  int aim_misses = 0;
  Eigen::MatrixXd used;
  double seconds_per_query = 0;  // mean wall time per query (synthesis, aim and measuring)
};

struct AccuracyOptions {
  // Aim every query (runtime/aim.hpp) instead of synthesizing it once.
  std::optional<interp::AimSettings> aim;
  // A ground-truth judge: the error of the motion made for query `target` (e.g. the 3D distance
  // of the hand from the noise-free truth of a generated family); empty = none.
  std::function<double(const Motion& motion, const Eigen::VectorXd& target)> truth;
};

// Synthesizes every control vector (S x D), measures c_hat with the model's extractor, and
// summarizes the errors within the regions rho >= thresholds (rho: S entries). Throws gmi::Error
// when the model's extractor is explicit (nothing can be measured). With options.aim each query
// is aimed (its errors are the aimed motion's); with options.truth each motion is also judged.
AccuracyResult control_accuracy(std::shared_ptr<const Model> model, const Eigen::MatrixXd& controls,
                                const Eigen::VectorXd& rho, const std::vector<double>& thresholds,
                                Progress& progress, const AccuracyOptions& options = {});

// Pearson's correlation of two equally long vectors (0 when either is constant).
double pearson(const Eigen::VectorXd& a, const Eigen::VectorXd& b);

struct LooSample {
  std::string name;
  // Aligned joint error (a diagnostic of the kriging alone, not the pose error): mean global
  // position error of the body joints on the aligned timeline (before the time warp), against the
  // sample's own aligned poses, floor position and heading included; file units.
  double joint_error = 0;
  // THE error of the synthesized motion against the captured clip (its canonical window):
  // pose_error() (metrics/motion_metrics.hpp): body joints, both in their own facing frame,
  // resampled uniformly to the clip's length, body-root floor position removed per frame; file
  // units. `pose_errors` is the same per captured frame (pose_errors()).
  double pose_error = 0;
  std::vector<double> pose_errors;
  double jitter = 0;         // jitter() of the synthesized motion over the captured clip's
  // ||c - c_hat|| of the synthesized motion (0 if not measurable); for a root-displacement
  // family the displacement error (metrics/motion_metrics.hpp displacement_error), in the
  // facing frame
  double control_error = 0;
  double rho = 0;            // reliability at c of the model without the sample
  // The expected error at c of the model without the sample (runtime/expected_error.hpp, calibrated
  // on that model's own samples): pose (against pose_error) and control (against control_error).
  ExpectedError expected;
  // What expected.control predicts, measured: an end effector's 3D distance at its frame from the
  // captured clip's (file units), else control_error; NaN without an extractor.
  double constraint_error = std::numeric_limits<double>::quiet_NaN();
  FootSliding sliding;       // of the synthesized motion
};

struct LooResult {
  Mode mode = Mode::PerPose;
  geostat::VariogramShape p;  // the exponent every fold used
  std::vector<LooSample> samples;  // one per fold, in the order of the folds
  std::string constraint_measure;  // what constraint_error measures (ErrorModel::control_measure)
  // Whether the extractor sees the whole control error (every extractor but an end effector's):
  // then each sample's expected control error is its motion's measured one, not a prediction.
  bool constraint_measured = false;
  double mean_joint_error = 0;
  double mean_pose_error = 0;
  double mean_jitter = 0;  // mean over the samples of the jitter ratio (1 = as smooth)
  double max_jitter = 0;
  double max_control_error = 0;
  double mean_control_error = 0;
  double sliding_per_contact = 0;  // synthesized motions, pooled over all contacts
  double planted_sliding_per_contact = 0;  // the same, of the planted point (foot_sliding.hpp)
  double build_seconds_per_frame = 0;
  double synth_seconds_per_frame = 0;
};

// Aligned joint error (LooSample::joint_error) of `model` synthesized at sample `sample`'s control
// vector, on the aligned timeline, against that sample's own aligned poses (file units). The model
// must share the sample set's skeleton and aligned timeline (built from `samples` or a subset).
double aligned_joint_error(const SampleSet& samples, std::shared_ptr<const Model> model,
                           int sample);

// Pose error (LooSample::pose_error) of a motion against sample `sample`'s captured clip (its
// canonical window), in the facing frame of the family's windows (file units).
double sample_pose_error(const SampleSet& samples, const Motion& synthesized, int sample);

// Leave-one-out (gmi eval and gmi demo --walk alike): drops each sample of `folds` (sample
// indices; empty = every sample) in turn, builds from the others (p fixed to
// `settings.variogram.p`, or chosen once on the full set when auto), synthesizes at its control
// vector and compares with its captured clip. Feet for foot sliding: `feet` (joint indices);
// empty = no sliding measured. The means are over the folds. `train` (sample indices; empty =
// every sample): the samples each fold's model is built from, the left-out one taken away, so
// that a group of samples can be predicted from the others only (gmi demo --walk --style: the
// middle style from the two others; one model serves every fold it is the same for).
LooResult leave_one_out(const SampleSet& samples, BuildSettings settings,
                        const std::vector<int>& feet, const FootSlidingSettings& sliding,
                        Progress& progress, const std::vector<int>& folds = {},
                        const std::vector<int>& train = {});

// The captured samples' own foot sliding (their canonical windows), pooled over all contacts.
FootSliding captured_sliding(const SampleSet& samples, const std::vector<int>& feet,
                             const FootSlidingSettings& sliding);

}  // namespace gmi
