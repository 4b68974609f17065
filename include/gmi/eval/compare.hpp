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
#include "gmi/interp/builder.hpp"
#include "gmi/interp/manifest.hpp"
#include "gmi/interp/sample_set.hpp"

namespace gmi::eval {

// The kriging modes and the three baselines, in table order: per-pose, per-element, rbf, trend,
// blend-space.
const std::vector<Mode>& comparison_modes();

struct ModeRow {
  Mode mode = Mode::PerPose;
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

// The comparison as a markdown table (mode, region, n, MAX, RMSE, build ms/frame, synth us/frame;
// one line per mode and region) and as CSV (mode,rho_min,n,max,rmse,build_ms_per_frame,
// synth_us_per_frame,pearson_error_rho,p).
std::string comparison_table_md(const std::vector<ModeRow>& rows);
std::string comparison_table_csv(const std::vector<ModeRow>& rows);
// The lines under the table: each mode's p and axis factors, and Pearson(error, rho) per mode.
std::string comparison_notes_md(const std::vector<ModeRow>& rows);

// MAX / RMSE of `errors` within rho >= each threshold (0: all), in the thresholds' order.
std::vector<AccuracyRegion> accuracy_regions(const Eigen::VectorXd& errors,
                                             const Eigen::VectorXd& rho,
                                             const std::vector<double>& thresholds);

}  // namespace gmi::eval
