#pragma once
// The main job end to end (gmi demo): the procedural reaching family with its Table-1 style
// evaluation, and the real walking family with its leave-one-out table. Both write their outputs
// (clips, manifest, models, synthesized BVHs, table.md, table.csv) into a folder.

#include <filesystem>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "gmi/core/progress.hpp"
#include "gmi/eval/compare.hpp"
#include "gmi/eval/evaluate.hpp"
#include "gmi/interp/builder.hpp"

namespace gmi::eval {

struct ReachDemoSettings {
  std::filesystem::path out = "out/demo";              // output folder (created)
  int samples = 16;                                    // clips in the family
  std::uint64_t seed = 1;                              // family and evaluation seed
  int evaluations = 500;                               // S: random control vectors
  std::vector<double> thresholds{0.9, 0.8, 0.7, 0.0};  // rho regions (0 = all)
  geostat::ShapeChoice p;  // variogram exponent; auto = the manifest's (auto)
  // per-pose: choose the axis scales with p by the constraint's leave-one-out
  // (BuildSettings::anisotropy). Default true.
  bool anisotropy = true;
  // Also tabulate every mode aimed (runtime/aim.hpp) with these settings; nullopt = plain rows only.
  std::optional<interp::AimSettings> aim = interp::AimSettings{};
};

struct ReachDemoResult {
  std::vector<ModeRow> rows;
  Eigen::VectorXd rho;  // S
  std::filesystem::path table_md, table_csv, manifest;
  std::vector<std::filesystem::path> synthesized;  // BVHs written
  std::string table;                               // the markdown table
};

ReachDemoResult run_reach_demo(const ReachDemoSettings& settings, Progress& progress);

struct WalkDemoSettings {
  std::filesystem::path data;  // folder with the Bandai walking clips
  std::filesystem::path out = "out/demo-walk";
  // Control = the footprints of the second stride (4D, extractor "footprints") instead of the
  // root displacement.
  bool footprints = false;
  // Modes to tabulate; empty = all five.
  std::vector<Mode> modes;
};

struct WalkModeRow {
  LooResult loo;
};

struct WalkDemoResult {
  std::vector<WalkModeRow> rows;
  FootSliding captured;
  double distance_before = 0, distance_after = 0;
  std::filesystem::path table_md, table_csv, manifest;
  std::string table;
};

// The 26 `normal` walks (straight, turning left, turning right) of the Bandai dataset: manifest
// with gait segmentation (two strides from a left-foot contact), control = floor displacement of
// the root; leave-one-out for every mode, with foot sliding against the captured clips'. Throws
// gmi::Error naming the folder when clips are missing.
// footprints: control = the feet's landing positions in the second stride (4D, extractor
// "footprints"), manifest name "walk-footprints".
std::string walk_manifest_text(const std::filesystem::path& data, bool footprints = false);
WalkDemoResult run_walk_demo(const WalkDemoSettings& settings, Progress& progress);

// --- The style axis (gmi demo --walk --style): the walks of three styles of one actor, control
// (forward, left, energy): forward and left measured by the root-displacement extractor, energy
// declared per group of clips (exhausted 0, normal 0.5, active 1).
struct WalkStyleSettings {
  std::filesystem::path data;  // folder with the Bandai walking clips
  std::filesystem::path out = "out/demo-walk-style";
  std::vector<Mode> modes;  // modes to tabulate; empty = all but per-element (slow here)
  // 0: every clip of each style (26 normal, 24 active, 24 exhausted); else this many of each
  // style, spread evenly over its list (a reduced run).
  int per_style = 0;
  // Where the in-between energies are synthesized (forward, left, file units) and which.
  Eigen::Vector2d at{210, 0};
  std::vector<double> energies{0, 0.25, 0.5, 0.75, 1};
  std::filesystem::path figure;  // the in-between styles' figure; "" = out / "styles.png"
};

// A walk's style by its declared energy: 0, 1, 2 for exhausted (below 0.25), normal (below 0.75)
// and active.
int style_index(double energy);
// The walks of one style (style_index of each clip's first declared value) as a manifest of the
// measured axes alone (forward, left, cm; the declared axis, its values and groups dropped),
// named "walk-" and the style's name: a style's own model.
Manifest one_style_manifest(const Manifest& styled, int style);

// Means of leave-one-out folds (one style's or all).
struct StyleLooRow {
  Mode mode = Mode::PerPose;
  std::string style;  // "exhausted", "normal", "active" or "all"
  int clips = 0;
  double pose_error = 0, jitter_mean = 0, jitter_max = 0;
  double displacement_mean = 0, displacement_max = 0;
  FootSliding sliding;   // the synthesized motions', pooled
  FootSliding captured;  // the captured clips' own, pooled
};

// Gait measures of one motion (a two-stride window).
struct GaitMeasures {
  double step_length = 0;  // mean of its 4 steps: the left foot's travel from its first to its
                           // last touchdown along the body root's travel, over 4 (file units)
  double cadence = 0;      // steps per minute: the window's 4 steps over its duration (the
                           // frames', or the duration gait_measures is given)
  double trunk = 0;        // mean trunk inclination, degrees forward of vertical (body root to
                           // Neck, in the direction of travel)
  std::vector<double> trunk_curve;  // the inclination at 50 points of normalized time
};

struct StyleLevel {
  std::string name;  // "energy 0.25", "exhausted's own model" or the captured style's name
  double energy = 0;
  bool captured = false;
  // A captured style at the same displacement: synthesized at WalkStyleSettings::at by a model
  // of that style's clips alone (forward, left; its own alignment and choices).
  bool own_model = false;
  int clips = 1;      // captured: how many clips are averaged; own model: its clips
  // Synthesized at WalkStyleSettings::at (the cadence from the predicted length A(T-1), not the
  // whole frames of the window), or the captured clips' mean
  GaitMeasures gait;
  Eigen::Vector2d displacement{0, 0};  // achieved (synthesized) or the clips' mean (captured)
};

// One captured style's cadence over all its clips (steps per minute).
struct CadenceSpread {
  std::string style;
  int clips = 0;
  double mean = 0, sd = 0;
  double lo = 0, hi = 0;  // bootstrap 95% interval of the mean (2000 resamples, percentiles)
};

struct WalkStyleResult {
  std::vector<StyleLooRow> loo;      // per mode: all, exhausted, normal, active
  std::vector<StyleLooRow> middle;   // per mode: the normal clips from the other two styles
  std::vector<double> axis_factors;  // the per-pose model's (forward, left, energy)
  geostat::VariogramShape p;         // the per-pose model's
  std::string factor_criterion;      // what chose them (BuildReport::p_criterion)
  std::string factor_scores;         // the search's scores at that p, per searched axis
  // The synthesized energies, then each style's own model, then the captured styles' clips
  std::vector<StyleLevel> levels;
  std::vector<CadenceSpread> cadence;  // per captured style (exhausted, normal, active)
  // What one frame more or less of the window changes the cadence by at energy 0.5's length
  double cadence_per_frame = 0;
  std::filesystem::path table_md, manifest, figure;
  std::string table;
};

// The 26 normal walks of gmi demo --walk (dataset-2 walk, walk-turn-left, walk-turn-right).
std::vector<std::string> walk_normal_clips();

// The Bandai clip `name` (without .bvh) in the folder `data`, as a manifest clip with its absolute
// path; fails naming `data` when the file is missing.
ManifestClip walk_clip(const std::filesystem::path& data, const std::string& name);

// The measures of a two-stride window of the left foot (touchdown to touchdown) whose body root
// is `body_root`, left foot `left`, trunk up to `neck`. duration > 0 (seconds): the window's
// duration for the cadence, e.g. a synthesized motion's predicted length (Synthesizer::
// predicted_length() frames), which its whole frames round; else (frames - 1) * frame_time.
GaitMeasures gait_measures(const Motion& motion, int body_root, int left, int neck,
                           double duration = 0);

// The manifest of the style family (the 26 normal walks of walk_manifest_text, the 3 straight
// and 21 turning walks of each of active and exhausted; energy declared per [[group]]; the
// per-pose model's axis scales chosen by leave-one-out, [variogram] anisotropy = true).
// per_style as in WalkStyleSettings.
std::string walk_style_manifest_text(const std::filesystem::path& data, int per_style = 0);
WalkStyleResult run_walk_style_demo(const WalkStyleSettings& settings, Progress& progress);

}  // namespace gmi::eval

namespace gmi::eval {

// The carrying family (gen/carry.hpp) evaluated like the reaching family: for S control vectors
// uniform in the bounds, each mode's motion at the pick (the reference clip's pick frame on the
// aligned timeline) and put (the last aligned frame) against the ground-truth grips. Error of one
// target: the root mean square, over both hands at the pick and at the put (four wrist
// positions), of their distance from the grips, cm.
struct CarryDemoSettings {
  std::filesystem::path out = "out/demo-carry";  // output folder (created)
  int samples = 40;
  std::uint64_t seed = 1;
  int evaluations = 500;
  std::vector<double> thresholds{0.9, 0.8, 0.7, 0.0};
  bool keyframes = true;  // gen::CarrySettings::keyframes: the clips' pick and put as DTW keyframes
  geostat::ShapeChoice p;  // per-pose variogram exponent; auto = the manifest's (auto)
  bool anisotropy = false;  // per-pose: BuildSettings::anisotropy
};

struct CarryModeRow {
  Mode mode = Mode::PerPose;
  std::vector<AccuracyRegion> regions;  // MAX / RMSE of the per-target errors (cm)
  double pearson = 0;                   // Pearson(error, rho of the per-pose model)
  double pick_rmse = 0, put_rmse = 0;   // RMSE of the hands at the pick alone, the put alone (cm)
  // Largest over the targets of the root mean square of both hands at the pick, at the put (cm).
  double pick_max = 0, put_max = 0;
  PoseTrend pose_trend = PoseTrend::TwoStep;  // the per-pose model's (BuildReport::pose_trend)
  std::vector<std::tuple<PoseTrend, geostat::VariogramShape, double>> trend_scores;
  geostat::VariogramShape p;
};

struct CarryDemoResult {
  std::vector<CarryModeRow> rows;
  int pick_frame = 0;  // aligned frame of the pick
  int put_frame = 0;   // aligned frame where the object arrives at the put (the reference's)
  // Where the samples' own pick and put frames land on the aligned timeline: per sample
  // A^-1(its frame) - the reference's frame (A the sample's warp), frames; the reference's are 0.
  std::vector<double> pick_offsets, put_offsets;
  std::filesystem::path manifest, table_md, table_csv;
  std::string table;
};

CarryDemoResult run_carry_demo(const CarryDemoSettings& settings, Progress& progress);

}  // namespace gmi::eval
