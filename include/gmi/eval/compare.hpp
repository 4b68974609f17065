#pragma once
// Every interpolation mode and baseline built from the same aligned samples and evaluated on the
// same random targets: the control-accuracy comparison behind `gmi eval --compare` and the reaching
// table of `gmi demo` (the paper's Table 1). One routine builds the rows, one prints them, so the
// two commands cannot drift apart.

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "gmi/core/progress.hpp"
#include "gmi/eval/evaluate.hpp"
#include "gmi/runtime/aim.hpp"
#include "gmi/interp/builder.hpp"
#include "gmi/interp/manifest.hpp"
#include "gmi/interp/sample_set.hpp"

namespace gmi::eval {

// The kriging modes and the three baselines, in table order: per-pose, per-element, rbf, trend,
// blend-space.
const std::vector<Mode>& comparison_modes();

struct ModeRow {
  Mode mode = Mode::PerPose;
  bool aimed = false;  // the row's motions were aimed (ReachDemoSettings::aim)
  AccuracyResult accuracy;
  double build_ms_per_frame = 0;
  geostat::VariogramShape p;
  std::vector<double> axis_factors;  // D: the model's scales over the samples' (1 = isotropic)
};

struct CompareSettings {
  // Modes in table order; empty = the manifest's mode first, then the others of
  // comparison_modes(). rho (the regions and Pearson) comes from the first mode's model.
  std::vector<Mode> modes;
  int evaluations = 500;  // S: control vectors uniform in the first model's bounds (seed)
  std::uint64_t seed = 1;
  std::vector<double> thresholds{0.9, 0.8, 0.7, 0.0};  // rho regions (0 = all)
  geostat::ShapeChoice p;  // the variogram exponent of every mode; auto = the manifest's
  // per-pose rows only: BuildSettings::anisotropy (nullopt = the manifest's).
  std::optional<bool> per_pose_anisotropy;
  // Called with each model as soon as it is built (gmi demo saves them).
  std::function<void(const Model&)> on_model;
  // A ground-truth judge for every row (AccuracyOptions::truth; gmi demo: the hand's 3D distance
  // from the generated family's noise-free target); its `aim` is not used.
  AccuracyOptions accuracy;
  // Also every mode aimed (runtime/aim.hpp) with these settings: rows after the plain ones,
  // ModeRow::aimed; nullopt = plain rows only.
  std::optional<interp::AimSettings> aim;
};

struct Comparison {
  std::vector<ModeRow> rows;  // one per mode, in order
  std::vector<std::shared_ptr<const Model>> models;
  Eigen::MatrixXd controls;  // S x D: the targets every mode was evaluated at
  Eigen::VectorXd rho;       // S: rho of the first model at the targets
};

// Builds every mode from `samples` (BuildSettings::from(manifest), mode and the overrides of
// `settings`) and measures the control accuracy of each at the same targets. Throws gmi::Error when
// the extractor is explicit (nothing to measure) or a mode does not build.
Comparison compare_modes(const Manifest& manifest, const SampleSet& samples,
                         const CompareSettings& settings, Progress& progress);

// The comparison as a markdown table, one line per row and region: mode (+aim for aimed rows),
// region, n, MAX, RMSE, with `truth` the judge's MAX and RMSE (hand 3D MAX cm, hand 3D RMSE cm),
// build ms/frame, synth us/frame ("-" for aimed rows), us/target (motions per target); and as CSV
// (mode,aimed,rho_min,n,max,rmse,hand_max_cm,hand_rmse_cm,build_ms_per_frame,synth_us_per_frame,
// us_per_target,motions_per_target,pearson_error_rho,pearson_hand_rho,p; the hand columns empty
// without `truth`, synth_us_per_frame empty for aimed rows).
std::string comparison_table_md(const std::vector<ModeRow>& rows, bool truth = false);
std::string comparison_table_csv(const std::vector<ModeRow>& rows, bool truth = false);
// The lines under the table: each plain mode's p and axis factors, the aimed rows' misses (when
// there are aimed rows), and Pearson(error, rho) per row (with `truth`: and of the judge's error).
std::string comparison_notes_md(const std::vector<ModeRow>& rows, bool truth = false);

// MAX / RMSE of `errors` within rho >= each threshold (0: all), in the thresholds' order; of
// `truth` too (AccuracyRegion::truth_max / truth_rmse) when it has as many entries.
std::vector<AccuracyRegion> accuracy_regions(const Eigen::VectorXd& errors,
                                             const Eigen::VectorXd& rho,
                                             const std::vector<double>& thresholds,
                                             const Eigen::VectorXd& truth = Eigen::VectorXd());

}  // namespace gmi::eval
