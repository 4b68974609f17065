// gmi steer: the live controller (gmi::Steer) run over a script of timed inputs, as a game loop
// would drive it. Parsing, files and printing only; the work is in gmi::eval (steer_eval.hpp).

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "commands.hpp"
#include "gmi/core/error.hpp"
#include "gmi/core/io.hpp"
#include "gmi/eval/steer_eval.hpp"
#include "gmi/motion/bvh_io.hpp"

namespace gmi::cli {

void register_steer(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "steer",
      "Steer a character live with a gait model (docs/steer.md): the controller a game calls\n"
      "every frame, run over a script of timed inputs. Each row holds from its time on: the\n"
      "model's own axes ('time,forward,left': the two-stride displacement), a heading in degrees\n"
      "and a speed ('time,heading,speed'), or a floor point to walk to ('time,x,z'), then\n"
      "optionally the model's declared axes (a style: 'time,heading,speed,energy'). At every\n"
      "completed stride the next two-stride window is synthesized for the input of that moment\n"
      "and blended in phase over the stride the two share, the planted foot held. Prints per\n"
      "window the input, the control requested of the model (clamped to the samples' bounds\n"
      "unless --extrapolate), the one achieved, rho and, for targets, how far the window ends\n"
      "from the target; for the whole the foot sliding, the jitter at the switches and overall,\n"
      "and rho.\n\n"
      "Examples:\n"
      "  gmi steer walk.gmi --script examples/steer/turn.csv -o turn.bvh\n"
      "  gmi steer walk.gmi --script examples/steer/targets.csv -o targets.bvh --plot top.png\n"
      "  gmi steer walk.gmi --script examples/steer/zigzag.csv -o zigzag.bvh --fps 60\n"
      "  gmi steer walk.gmi --script examples/steer/turn.csv -o slow.bvh --warp 0\n"
      "  gmi steer energy.gmi --script examples/steer/tiring.csv -o tiring.bvh\n"
      "walk.gmi: gmi demo --walk --modes per-pose writes out/demo-walk/walk.toml, then\n"
      "  gmi build out/demo-walk/walk.toml -o walk.gmi\n"
      "energy.gmi (forward, left and a declared energy): gmi build examples/walk-energy.toml -o "
      "energy.gmi");
  auto model_path = std::make_shared<std::string>();
  auto script_file = std::make_shared<std::string>();
  auto output = std::make_shared<std::string>();
  auto plot_file = std::make_shared<std::string>();
  auto start = std::make_shared<std::string>();
  auto heading = std::make_shared<double>(0);
  auto duration = std::make_shared<double>(0);
  auto fps = std::make_shared<double>(0);
  auto resynthesize = std::make_shared<bool>(false);
  auto no_lock = std::make_shared<bool>(false);
  auto extrapolate = std::make_shared<bool>(false);
  auto scale = std::make_shared<double>(1.0);
  auto warp = std::make_shared<double>(SteerSettings{}.warp);
  cmd->add_option("MODEL", *model_path, "gait model file from 'gmi build'")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--script", *script_file,
                  "CSV of timed inputs: 'time,forward,left', 'time,heading,speed' or 'time,x,z' "
                  "header, then rows")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", *output, "BVH file to write (atomically)")->required();
  cmd->add_option("--plot", *plot_file,
                  "also draw a top view (PNG or SVG by the extension): the requested path, the "
                  "body root's track, the footprints and the middle of every blend");
  cmd->add_option("--start", *start, "start floor position, e.g. 100,0 (default 0,0)");
  cmd->add_option("--heading", *heading, "start heading, degrees")
      ->check(CLI::Range(-360.0, 360.0));
  cmd->add_option("--duration", *duration, "seconds to walk (default: the last row's time + 4 s)")
      ->check(CLI::Range(0.0, 3600.0));
  cmd->add_option("--fps", *fps, "frames per second of the game loop (default: the model's)")
      ->check(CLI::Range(1.0, 1000.0));
  cmd->add_flag("--resynthesize", *resynthesize,
                "take a new input at once (the incoming window re-synthesized, phase held) "
                "instead of at the next stride boundary");
  cmd->add_flag("--no-foot-lock", *no_lock, "leave the feet as blended (no foot locking)");
  cmd->add_flag("--extrapolate", *extrapolate,
                "allow controls up to 25% of an axis's range beyond the samples' bounds (else "
                "clamped to them)");
  cmd->add_option("--warp", *warp,
                  "orientation warp: a heading or target asked beyond what the next window turns "
                  "is turned by rotating the body about the planted foot, at most this many "
                  "degrees per stride (default 90; 0: off, the turn left to the windows alone)")
      ->check(CLI::Range(0.0, 180.0));
  add_scale_option(cmd, *scale);
  cmd->callback([=] {
    check_output_is_not_input(*output, {*model_path, *script_file});
    if (!plot_file->empty())
      check_output_is_not_input(*plot_file, {*model_path, *script_file, *output}, "--plot");
    {
      std::error_code e1, e2;
      if (!plot_file->empty() &&
          std::filesystem::weakly_canonical(*plot_file, e1) ==
              std::filesystem::weakly_canonical(*output, e2) &&
          !e1 && !e2)
        fail("--plot", "names the file of -o (" + *plot_file + ")",
             "give each output its own file");
    }
    auto model = Model::load(*model_path);
    // Declared axes (a style such as energy, after the two displacement axes): optional columns.
    const std::vector<std::string> declared(model->axes().begin() + std::min(2, model->dimension()),
                                            model->axes().end());
    const auto script =
        eval::parse_steer_script(read_file(*script_file), *script_file, declared);
    SteerSettings s;
    if (!start->empty()) {
      Eigen::VectorXd p = parse_vector(*start, "--start");
      if (p.size() != 2) fail("--start", "needs two floor coordinates, e.g. 100,0");
      if (!(p.cwiseAbs().maxCoeff() <= 1e9)) fail("--start", "'" + *start + "' is beyond +-1e9");
      s.start.floor = p;
    }
    s.start.heading = *heading * std::numbers::pi / 180.0;
    s.policy = *resynthesize ? SteerSwitch::Resynthesize : SteerSwitch::NextStride;
    s.foot_lock = !*no_lock;
    s.extrapolate = *extrapolate;
    s.warp = *warp;
    const double seconds = *duration > 0 ? *duration : script.back().time + 4;
    const double rate = *fps > 0 ? *fps : 1 / model->frame_time();
    if (seconds * rate > 1e6)
      fail("--duration",
           "a walk of " + shortest(std::round(seconds * rate)) +
               " frames is more than gmi steer records (1e6)",
           "walk a shorter script or at a lower --fps");
    const eval::SteerReport r = eval::steer_script(model, s, script, seconds, rate);
    if (!plot_file->empty())
      eval::save_steer_plot(
          r, *model, *plot_file,
          "gmi steer: " + std::filesystem::path(*script_file).filename().string());
    MotionWriteOptions wo;
    wo.scale = *scale;
    save_bvh(r.run.motion, *output, wo);
    const char* kinds[] = {"axes", "heading", "target"};
    std::printf(
        "window   time   input (%s)      requested (fwd, left)    achieved (fwd, left)   miss "
        "   rho frames  end-target\n",
        kinds[static_cast<int>(script.front().control.kind)]);
    for (std::size_t k = 0; k < r.windows.size(); ++k) {
      const auto& w = r.windows[k];
      const double a = w.input.kind == SteerControl::Kind::HeadingSpeed
                           ? w.input.a * 180 / std::numbers::pi
                           : w.input.a;
      char end[32] = "-";
      if (w.target_distance >= 0) std::snprintf(end, sizeof end, "%.1f", w.target_distance);
      std::string style;  // the declared axes' values the window was synthesized for
      for (Eigen::Index d = 0; d < w.declared.size(); ++d)
        style += "  " + declared[static_cast<std::size_t>(d)] + " " +
                 shortest(std::round(w.declared[d] * 1000) / 1000);
      std::printf("%6zu %6.2f %9.1f %9.1f %11.1f %11.1f %11.1f %11.1f %6.2f %6.3f %6d %11s%s%s%s\n",
                  k + 1, w.time, a, w.input.b, w.requested[0], w.requested[1], w.achieved[0],
                  w.achieved[1], (w.achieved - w.requested).norm(), w.rho, w.frames, end,
                  style.c_str(), w.clamped ? "  clamped" : "", w.extrapolated ? "  extrapolated" : "");
    }
    std::printf(
        "foot sliding per contact: planted point (toe, else ankle) %.2f, ankle %.2f (%d "
        "contacts)\n",
        r.planted, r.ankle, r.contacts);
    std::printf(
        "jitter: at the switches %.4f, whole walk %.4f, the model's captured reference %.4f "
        "(at the switches / captured %.2f); joint acceleration p99 %.3f, largest %.3f\n",
        r.switch_jitter, r.jitter, r.reference_jitter,
        r.reference_jitter > 0 ? r.switch_jitter / r.reference_jitter : 0.0, r.p99, r.largest);
    std::printf("rho per frame: mean %.3f, min %.3f; clamped %.0f%% of the frames\n", r.rho_mean,
                r.rho_min, 100 * r.clamped);
    std::printf("wrote %s: %d frames at %g fps, %zu windows\n", output->c_str(),
                r.run.motion.frames, r.run.motion.fps(), r.windows.size());
  });
}

}  // namespace gmi::cli
