#pragma once
// The live controller (interp/steer.hpp) measured on the player's scripts (docs/steer.md):
// straight ahead, a gentle curve, a sudden 90-degree turn, a zig-zag reversing every stride, a
// target point jumping every half second, the pointer circling. Each script is run by the
// controller (both switching policies), by a blend-space model's controller (the engines' method
// with the same in-phase switching) and by gmi chain on the path the controller walked, and
// measured with gmi::metrics beside the captured windows' own figures.

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "gmi/core/progress.hpp"
#include "gmi/interp/model.hpp"
#include "gmi/interp/steer.hpp"
#include "gmi/motion/motion.hpp"

namespace gmi::eval {

// One timed input: from `time` (seconds) on, `control` (until the next row).
struct SteerInput {
  double time = 0;
  SteerControl control;
};

// Runs a controller at the model's frame rate for `seconds` under `script` (sorted by time) and
// records the walk (frames at the model's rate). switches: frames where a window started; rho
// per frame; clamped: frames whose newest window's control was clamped.
struct SteerRun {
  Motion motion;
  std::vector<int> switches;
  std::vector<double> rho;
  std::vector<char> clamped;
  std::vector<Eigen::Vector2d> window_controls;  // per window synthesized
  std::vector<double> window_rho;
};
SteerRun run_steer(std::shared_ptr<const Model> model, const SteerSettings& settings,
                   const std::vector<SteerInput>& script, double seconds);

// Per-frame, per-joint |second difference| of the body joints' global positions (toes included),
// file units per frame^2: frames-2 rows of body joints, flattened.
std::vector<double> joint_accelerations(const Motion& motion, int body_root);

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
};

SteerEvalResult run_steer_eval(const SteerEvalSettings& settings, Progress& progress);

}  // namespace gmi::eval
