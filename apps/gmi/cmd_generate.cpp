// gmi generate reach: writes the procedural reaching family (BVH clips + manifest) into a folder.
// Parsing and printing only; the generator is gmi::gen (gmi/gen/family.hpp).

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "commands.hpp"
#include "gmi/core/error.hpp"
#include "gmi/gen/carry.hpp"
#include "gmi/gen/family.hpp"

namespace gmi::cli {
namespace {

struct GenerateArgs {
  int samples = 16;
  std::string layout = "scattered";
  std::uint64_t seed = 1;
  bool no_noise = false;
  double noise_scale = 1.0;
  double radius = 40.0;
  std::string output;
  bool quiet = false;
  bool no_keyframes = false;
};

void run_generate_reach(const GenerateArgs& a) {
  gen::ReachSettings s;
  s.samples = a.samples;
  s.layout = *gen::parse_reach_layout(a.layout);  // checked by CLI11
  s.seed = a.seed;
  s.noise = !a.no_noise;
  s.noise_scale = a.noise_scale;
  s.radius = a.radius;
  s.validate();
  const auto t0 = std::chrono::steady_clock::now();
  const gen::ReachFamily family = gen::write_reach_family(a.output, s);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!a.quiet) {
    std::printf("%-10s %9s %9s %7s  %s\n", "clip", "turn_deg", "height_cm", "frames", "file");
    for (const auto& c : family.clips)
      std::printf("%-10s %9.2f %9.2f %7d  %s\n", c.name.c_str(), c.turn_deg, c.height, c.frames,
                  c.file.string().c_str());
  }
  std::printf("wrote %zu clips (%s layout, seed %llu, %s) and the manifest %s in %.2f s\n",
              family.clips.size(), a.layout.c_str(), static_cast<unsigned long long>(a.seed),
              s.noise ? "with noise" : "noise-free", family.manifest.string().c_str(), seconds);
  if (s.layout == gen::ReachLayout::grid && static_cast<int>(family.clips.size()) != a.samples)
    std::printf("note: the grid layout rounds --samples %d to the nearest rectangular grid (%zu)\n",
                a.samples, family.clips.size());
}

void run_generate_carry(const GenerateArgs& a) {
  gen::CarrySettings s;
  s.samples = a.samples;
  s.seed = a.seed;
  s.noise = !a.no_noise;
  s.noise_scale = a.noise_scale;
  s.keyframes = !a.no_keyframes;
  s.validate();
  const gen::CarryFamily family = gen::write_carry_family(a.output, s);
  if (!a.quiet) {
    std::printf("%-10s %9s %11s %8s %10s %10s %9s\n", "clip", "pick_turn", "pick_height",
                "put_turn", "put_height", "pick_frame", "put_frame");
    for (std::size_t i = 0; i < family.names.size(); ++i) {
      const auto r = family.controls.row(static_cast<Eigen::Index>(i));
      std::printf("%-10s %9.2f %11.2f %8.2f %10.2f %10d %9d\n", family.names[i].c_str(), r[0],
                  r[1], r[2], r[3], family.pick_frames[i], family.put_frames[i]);
    }
  }
  std::printf("wrote %zu clips (seed %llu, %s) and the manifest %s\n", family.names.size(),
              static_cast<unsigned long long>(s.seed), s.noise ? "with noise" : "noise-free",
              family.manifest.string().c_str());
}

void add_reach_command(CLI::App* gen) {
  auto a = std::make_shared<GenerateArgs>();
  auto* cmd = gen->add_subcommand(
      "reach",
      "The reaching family of the paper's section 5.1: from a standing pose the right hand\n"
      "reaches a target given by a turning angle (0..220 deg, positive toward +X, the body "
      "turning\n"
      "as needed) and a height (0..200 cm) at 40 cm from the start root's vertical axis. Writes\n"
      "one BVH per sample (cm, Y up, 30 fps) and the manifest <dir>/reach.toml (end-effector\n"
      "control of the joint RightHand at the last frame). Every clip ends with the hand on its\n"
      "target; --no-noise writes the noise-free ground truth.");
  cmd->add_option("-o,--output", a->output, "Output folder (created when missing)")->required();
  cmd->add_option("--samples", a->samples, "Number of clips (grid: nearest rectangular grid)")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  cmd->add_option("--layout", a->layout, "Placement of the samples in the control space")
      ->check(CLI::IsMember({"scattered", "grid", "random"}))
      ->capture_default_str();
  cmd->add_option("--seed", a->seed, "Seed of the layout and of every clip's noise")
      ->check(seed_check())
      ->capture_default_str();
  cmd->add_flag("--no-noise", a->no_noise, "Write noise-free clips (the ground truth)");
  cmd->add_option("--noise-scale", a->noise_scale, "Multiplies every noise amplitude")
      ->check(CLI::Range(0.0, 10.0))
      ->capture_default_str();
  cmd->add_option("--radius", a->radius, "Horizontal distance of the targets, cm")
      ->check(CLI::Range(30.0, 45.0))
      ->capture_default_str();
  cmd->add_flag("-q,--quiet", a->quiet, "Print only the summary line");
  cmd->footer(
      "Example:\n"
      "  gmi generate reach --samples 16 --layout scattered --seed 1 -o out/reach/\n"
      "  gmi build out/reach/reach.toml -o reach.gmi\n");
  cmd->callback([a] { run_generate_reach(*a); });
}

void add_carry_command(CLI::App* gen) {
  auto ca = std::make_shared<GenerateArgs>();
  ca->samples = 40;
  auto* carry = gen->add_subcommand(
      "carry",
      "The carrying family (the paper's Fig. 11): both hands pick an object (30 cm wide, 40 cm\n"
      "from the start root's vertical axis) up at (pick turn, pick height) and put it down at\n"
      "(put turn, put height); turns in [-90, 90] deg, heights in [30, 150] cm: a 4D control\n"
      "with ground truth (the hands are exactly on the grips at the pick and the put). Writes\n"
      "one BVH per sample and the manifest <dir>/carry.toml (explicit controls, and per clip\n"
      "keyframes = [pick frame, put frame] that DTW maps onto the reference's).");
  carry->add_option("-o,--output", ca->output, "Output folder (created when missing)")->required();
  carry->add_option("--samples", ca->samples,
                    "Number of clips (the 16 corners first; at least 7, which p = auto's "
                    "leave-one-out needs)")
      ->check(CLI::Range(7, 1000))
      ->capture_default_str();
  carry->add_option("--seed", ca->seed, "Seed of the layout and of every clip's noise")
      ->check(seed_check())
      ->capture_default_str();
  carry->add_flag("--no-noise", ca->no_noise, "Write noise-free clips (the ground truth)");
  carry->add_option("--noise-scale", ca->noise_scale, "Multiplies every noise amplitude")
      ->check(CLI::Range(0.0, 10.0))
      ->capture_default_str();
  carry->add_flag("--no-keyframes", ca->no_keyframes,
                  "Write no per-clip keyframes (DTW on the pose distance alone, max_run = 1)");
  carry->add_flag("-q,--quiet", ca->quiet, "Print only the summary line");
  carry->footer(
      "Example:\n  gmi generate carry --samples 40 -o out/carry/\n"
      "  gmi build out/carry/carry.toml -o carry.gmi\n");
  carry->callback([ca] { run_generate_carry(*ca); });
}

}  // namespace

void register_generate(CLI::App& app) {
  auto* gen = app.add_subcommand(
      "generate", "Generate a procedural example motion family with known ground truth");
  gen->require_subcommand(1);
  add_reach_command(gen);
  add_carry_command(gen);
}

}  // namespace gmi::cli
