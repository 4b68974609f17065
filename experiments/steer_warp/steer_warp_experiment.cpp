// Experiment of issue 26 (not a timing benchmark): how fast the live controller (gmi::Steer) can
// take a sudden 90-degree turn, and what it costs the feet and the jitter on the other scripts.
//
// The samples' windows turn at most a chord's angle, 31.6 degrees, per stride, and a request
// waits up to 1.25 strides for the next window, so the 90-degree turn took 3.31 strides (goal
// two). The orientation warp (SteerSettings::warp, warp_beyond, warp_slew) turns the body beyond
// what the blend gives, about the planted foot. This runs gmi demo --steer's evaluation
// (eval::run_steer_eval: six scripts on the 26 Bandai walks) for each setting and prints, for
// the controller's default policy (next stride): the turn's response, and over the six scripts
// the largest planted and ankle sliding per contact, acceleration p99 and largest acceleration
// near a switch as fractions of the captured windows' (goals: <= 1, p99 <= 1.2), with the script
// that sets each; and the same for the re-synthesize policy with the warp.
//   build/release/experiments/steer_warp/gmi_experiment_steer_warp [data folder, default
//   ../shared/data/mocap/bandai-namco-research-motiondataset]

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "gmi/core/progress.hpp"
#include "gmi/eval/steer_eval.hpp"

namespace fs = std::filesystem;

namespace {

struct Worst {
  double v = 0;
  std::string script;
  void see(double x, const std::string& s) {
    if (x > v) v = x, script = s;
  }
};

std::string shortname(const std::string& s) { return s.substr(0, s.find(' ', s.find(' ') + 1)); }

void row(const char* label, const gmi::eval::SteerEvalResult& r, const std::string& method) {
  Worst planted, ankle, p99, sw;
  double turn = -1;
  for (const auto& x : r.rows) {
    if (x.method != method) continue;
    planted.see(x.planted / r.captured_planted, x.script);
    ankle.see(x.ankle / r.captured_ankle, x.script);
    p99.see(x.p99 / r.captured_p99, x.script);
    sw.see(x.switch_max / r.captured_max, x.script);
    if (x.script.find("90") != std::string::npos) turn = x.response;
  }
  std::printf("| %s | %.2f | %.2f (%s) | %.2f (%s) | %.2f (%s) | %.2f (%s) |\n", label, turn,
              planted.v, shortname(planted.script).c_str(), ankle.v,
              shortname(ankle.script).c_str(), p99.v, shortname(p99.script).c_str(), sw.v,
              shortname(sw.script).c_str());
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  gmi::eval::SteerEvalSettings s;
  s.data = argc > 1 ? fs::path(argv[1])
                    : fs::path("../shared/data/mocap/bandai-namco-research-motiondataset");
  s.out = fs::temp_directory_path() / "gmi_experiment_steer_warp";
  fs::create_directories(s.out);
  gmi::SilentProgress quiet;
  std::printf(
      "| warp deg/stride, beyond deg, slew strides, pivot s | 90-degree turn, strides | planted / "
      "captured (worst script) | ankle / captured | p99 / captured | largest near a switch / "
      "captured largest |\n|---|---|---|---|---|---|\n");
  struct Setting {
    double warp, beyond, slew, pivot;
  };
  const gmi::SteerSettings d;
  // The defaults (d), their neighbours, and a pivot left lagging for a second (it swings the body
  // sideways about where the feet were, which the foot lock's IK hides).
  const std::vector<Setting> settings = {
      {0, 10, 0.25, 0.18},  {30, 30, 0.25, 0.18}, {45, 30, 0.25, 0.18}, {60, 30, 0.25, 0.18},
      {60, 15, 0.25, 0.18}, {75, 20, 0.25, 0.18}, {75, 15, 0.25, 0.18}, {75, 10, 0.25, 0.15},
      {75, 10, 0.25, 0.18}, {90, 10, 0.25, 0.12}, {90, 10, 0.25, 0.15},
      {d.warp, d.warp_beyond, d.warp_slew, d.warp_pivot},
      {90, 10, 0.25, 0.22}, {90, 10, 0.1, 0.18},  {90, 20, 0.25, 0.18}, {120, 10, 0.25, 0.18},
      {90, 10, 0.25, 1.0}};
  for (const Setting& x : settings) {
    s.steer = {};
    s.steer.warp = x.warp, s.steer.warp_beyond = x.beyond, s.steer.warp_slew = x.slew;
    s.steer.warp_pivot = x.pivot;
    const auto r = gmi::eval::run_steer_eval(s, quiet);
    const bool is_default = x.warp == d.warp && x.beyond == d.warp_beyond &&
                            x.slew == d.warp_slew && x.pivot == d.warp_pivot;
    char label[128];
    std::snprintf(label, sizeof label, "%s%.0f, %.0f, %.2f, %.2f%s", x.warp == 0 ? "off: " : "",
                  x.warp, x.beyond, x.slew, x.pivot, is_default ? " (default)" : "");
    row(label, r, "steer (next stride)");
    if (is_default) {
      row("the default, re-synthesize", r, "steer (re-synthesize)");
      row("the default, blend space", r, "blend space (next stride)");
    }
  }
  fs::remove_all(s.out);
  return 0;
}
