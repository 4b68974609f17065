#pragma once
// The live controller (runtime/steer.hpp) measured on the player's scripts (docs/steer.md):
// straight ahead, a gentle curve, a sudden 90-degree turn, a zig-zag reversing every stride, a
// target point jumping every half second, the pointer circling. Each script is run by the
// controller (both switching policies), by a blend-space model's controller (the engines' method
// with the same in-phase switching) and by gmi chain on the path the controller walked, and
// measured with gmi::metrics beside the captured windows' own figures.

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "gmi/align/root.hpp"
#include "gmi/core/progress.hpp"
#include "gmi/runtime/model.hpp"
#include "gmi/runtime/steer.hpp"
#include "gmi/motion/motion.hpp"

namespace gmi::eval {

// One timed input: from `time` (seconds) on, `control` (until the next row).
struct SteerInput {
  double time = 0;
  SteerControl control;
  // The declared axes' values (Steer::set_declared), when the script has their columns; empty:
  // the controller's own (the samples' mean).
  std::vector<double> declared = {};
};

// Runs a controller at the model's frame rate for `seconds` under `script` (sorted by time) and
// records the walk (frames at the model's rate). switches: frames where a window started; rho
// per frame; clamped: frames whose newest window's control was clamped.
struct SteerRun {
  Motion motion;
  std::vector<int> switches;
  std::vector<double> rho;
  std::vector<char> clamped;
  std::vector<double> warp;  // per frame: the yaw the orientation warp has added (SteerFrame::warp)
  std::vector<Eigen::Vector2d> window_controls;  // per window synthesized
  std::vector<Eigen::VectorXd> window_axes;      // ... every axis (declared ones after them)
  std::vector<double> window_rho;
  std::vector<align::FloorPlacement> window_frames;
  std::vector<char> window_clamped, window_extrapolated;
};
SteerRun run_steer(std::shared_ptr<const Model> model, const SteerSettings& settings,
                   const std::vector<SteerInput>& script, double seconds, double fps = 0);

// A script of timed inputs (gmi steer --script): CSV, '#' comments and blank lines skipped; the
// header is `time,forward,left` (the model's axes), `time,heading,speed` (degrees, file units per
// second) or `time,x,z` / `time,x,y` (a floor target); then rows of three finite numbers, times
// non-decreasing from 0, every number within +-1e9. After the three, the header may name the
// model's declared axes (`declared_axes`, all of them in the model's order, e.g.
// `time,heading,speed,energy`), whose values each row then sets (Steer::set_declared). Throws
// gmi::Error naming source:line.
std::vector<SteerInput> parse_steer_script(const std::string& text, const std::string& source,
                                           const std::vector<std::string>& declared_axes = {});

// What gmi steer reports per window (as gmi chain per segment) and for the whole walk.
struct SteerWindowReport {
  double time = 0;                  // when it was synthesized, seconds
  SteerControl input;               // the script's control then
  Eigen::Vector2d requested{0, 0};  // the control it was synthesized for (mapped, clamped)
  Eigen::Vector2d achieved{0, 0};   // the model's extractor on the window synthesized alone
  Eigen::VectorXd declared;         // its declared axes' values (empty: none)
  double rho = 0;
  int frames = 0;  // the window's own frames
  bool clamped = false, extrapolated = false;
  double target_distance = -1;  // target scripts: the window's end from the target
};
struct SteerReport {
  std::vector<SteerWindowReport> windows;
  SteerRun run;
  double planted = 0, ankle = 0;  // foot sliding per contact
  int contacts = 0;
  double jitter = 0, switch_jitter = 0, reference_jitter = 0;  // metrics' jitter()
  double p99 = 0, largest = 0;                                 // joint accelerations
  double rho_mean = 0, rho_min = 1, clamped = 0;
  std::vector<Eigen::Vector2d> requested;  // the path the script asks for (targets, or headings
                                           // integrated at their speed), floor points
};
// Runs a script at `fps` (0: the model's rate) for `seconds` and measures it.
SteerReport steer_script(std::shared_ptr<const Model> model, const SteerSettings& settings,
                         const std::vector<SteerInput>& script, double seconds, double fps = 0);
// A top view of the walk (PNG or SVG by the extension): the requested path, the body root's
// track, the footprints and the window switches.
void save_steer_plot(const SteerReport& report, const Model& model,
                     const std::filesystem::path& file, const std::string& title);

struct SteerRow {
  std::string script, method;
  double planted = 0, ankle = 0;  // foot sliding per contact (planted point, ankle)
  int contacts = 0;
  double p99 = 0;          // 99th percentile of joint acceleration
  double switch_max = 0;   // largest acceleration within a frame of a switch (steer) or join
  double overall_max = 0;  // largest anywhere
  double response = -1;    // strides to a new heading (turn scripts), or cm from the target
  double rho_mean = 0, rho_min = 0;
  double clamped = 0;  // fraction of frames clamped
  double warp = -1;    // degrees the orientation warp turned the body, both ways (-1: not steer)
};

struct SteerEvalResult {
  std::vector<SteerRow> rows;
  double captured_planted = 0, captured_ankle = 0, captured_p99 = 0, captured_max = 0;
  std::string table;  // markdown
};

struct SteerEvalSettings {
  std::filesystem::path data;  // the Bandai walking clips
  std::filesystem::path out = "out/demo-steer";
  double seconds = 20;
  // Every method's controller settings, before each method sets its own policy, extrapolation
  // and (the "no warp" row) warp: the defaults, or an experiment's (experiments/steer_warp).
  SteerSettings steer = {};
};

SteerEvalResult run_steer_eval(const SteerEvalSettings& settings, Progress& progress);

}  // namespace gmi::eval
