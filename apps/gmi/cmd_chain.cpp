// gmi chain: a walk of many steps from a gait model along a path (gmi::chain). Parsing, files and
// printing only.

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <utility>

#include "commands.hpp"
#include "gmi/chain/chain.hpp"
#include "gmi/core/error.hpp"
#include "gmi/core/io.hpp"
#include "gmi/gltf/motion_file.hpp"
#include "gmi/motion/bvh_io.hpp"

namespace gmi::cli {

namespace chain_cmd {

// gmi chain's options.
struct Options {
  std::string model_path, path_file, output, start, track, plot_file;
  double heading = 0, margin = 0.05, scale = 1.0;
  int segments = 0;
  bool strict = false, no_lock = false, open_loop = false, scale_given = false;
};

// Every output checked before the walk is synthesized: outputs that are inputs or one another
// (--track naming -o's file was silently overwritten).
void check_outputs(const Options& o) {
  check_output_is_not_input(o.output, {o.model_path, o.path_file});
  if (!o.track.empty())
    check_output_is_not_input(o.track, {o.model_path, o.path_file, o.output}, "--track");
  if (!o.plot_file.empty())
    check_output_is_not_input(o.plot_file, {o.model_path, o.path_file, o.output}, "--plot");
  const auto same_file = [](const std::string& a, const std::string& b) {
    std::error_code ec1, ec2;
    const auto ca = std::filesystem::weakly_canonical(a, ec1);
    const auto cb = std::filesystem::weakly_canonical(b, ec2);
    return !ec1 && !ec2 && ca == cb;
  };
  for (const auto& [option, file] :
       {std::pair{"--track", o.track}, std::pair{"--plot", o.plot_file}})
    if (!file.empty() && same_file(file, o.output))
      fail(option, "names the file of -o (" + file + "); the walk's BVH would replace it",
           "give each output its own file");
  if (!o.track.empty() && !o.plot_file.empty() && same_file(o.track, o.plot_file))
    fail("--track", "names the file of --plot (" + o.track + "); one would replace the other",
         "give each output its own file");
}

// The chain's settings from the options, checked: the start, and options the path's form does
// not take.
chain::ChainSettings settings(const Options& o, const chain::Path& path) {
  if (o.segments != 0 && path.kind == chain::Path::Kind::Displacements)
    fail("--segments", o.path_file + " is a displacement list: it walks one segment per row",
         "drop --segments, or give an 'x,z' polyline to cut into that many segments");
  chain::ChainSettings s;
  if (!o.start.empty()) {
    Eigen::VectorXd p = parse_vector(o.start, "--start");
    if (p.size() != 2) fail("--start", "needs two floor coordinates, e.g. 100,0");
    if (!(p.cwiseAbs().maxCoeff() <= chain::kMaxPathCoordinate))
      fail("--start", "'" + o.start + "' is beyond +-1e9, the largest floor coordinate a chain walks");
    s.start.floor = p;
  }
  s.start.heading = o.heading * std::numbers::pi / 180.0;
  s.segments = o.segments;
  s.margin = o.margin;
  s.strict = o.strict;
  s.foot_lock = !o.no_lock;
  s.closed_loop = !o.open_loop;
  return s;
}

void print_report(const Model& model, const chain::ChainResult& r, const chain::ChainReport& rep,
                  const std::string& output) {
  std::printf(
      "segment     path (fwd, left)   requested (fwd, left)    achieved (fwd, left)   miss  "
      "  rho frames  end-target\n");
  for (std::size_t k = 0; k < r.segments.size(); ++k) {
    const auto& g = r.segments[k];
    // A model's declared axes (a style) after the displacement: their values per segment.
    std::string declared;
    for (Eigen::Index d = 2; d < g.control.size(); ++d)
      declared +=
          "  " + model.axes()[static_cast<std::size_t>(d)] + " " + gmi::shortest(g.control[d]);
    std::printf("%7zu %9.1f %9.1f %11.1f %11.1f %11.1f %11.1f %6.2f %6.3f %6d %11.2f%s%s%s\n",
                k + 1, g.path_control[0], g.path_control[1], g.control[0], g.control[1],
                g.achieved[0], g.achieved[1], (g.achieved - g.control.head(2)).norm(), g.rho,
                g.frames, (g.end - g.target).norm(), g.clamped ? "  clamped" : "",
                g.extrapolated ? "  extrapolated" : "", declared.c_str());
  }
  std::printf(
      "path: %.1f long; end %.2f from the requested end (%.2f per 1000); distance from the "
      "path mean %.2f, max %.2f\n",
      rep.path_length, rep.end_error,
      rep.path_length > 0 ? 1000 * rep.end_error / rep.path_length : 0.0, rep.mean_path_distance,
      rep.max_path_distance);
  std::printf(
      "foot sliding per contact, planted point (toe, else ankle): at the joins %.2f (%d "
      "contacts), whole chain %.2f, segments alone %.2f; ankle: at the joins %.2f (%d), whole "
      "chain %.2f, segments alone %.2f\n",
      rep.join_planted_sliding, rep.join_planted_contacts, rep.planted_sliding,
      rep.segment_planted_sliding, rep.join_sliding, rep.join_contacts, rep.sliding,
      rep.segment_sliding);
  std::printf(
      "jitter: at the joins %.4f, segments alone %.4f, the model's captured reference %.4f "
      "(at the joins / captured %.2f)\n",
      rep.join_jitter, rep.segment_jitter, rep.reference_jitter,
      rep.reference_jitter > 0 ? rep.join_jitter / rep.reference_jitter : 0.0);
  std::printf("wrote %s: %d frames at %g fps, %zu segments\n", output.c_str(), r.motion.frames,
              r.motion.fps(), r.segments.size());
}

void run(const Options& o) {
  check_outputs(o);
  auto model = Model::load(o.model_path);
  chain::Path path = chain::load_path(o.path_file);
  const chain::ChainSettings s = settings(o, path);
  chain::ChainResult r = chain::chain_walk(model, path, s);
  for (const auto& w : r.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  const chain::ChainReport rep = chain::report(r, *model);
  if (!o.track.empty()) write_file_atomic(o.track, chain::track_csv(r, *model));
  if (!o.plot_file.empty()) {
    chain::save_plot(r, *model, o.plot_file,
                     "gmi chain: " + std::filesystem::path(o.path_file).filename().string() +
                         ", " + std::to_string(r.segments.size()) + " segments");
  }
  MotionWriteOptions wo;
  // The motion file only: the report, --track and --plot keep the model's units.
  wo.scale = output_scale(model->manifest_text(), model->manifest_path(), o.output, o.scale_given,
                          o.scale);
  save_motion(r.motion, o.output, wo,
              output_character(model->manifest_text(), model->manifest_path(), o.output));
  print_report(*model, r, rep, o.output);
}

}  // namespace chain_cmd

void register_chain(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "chain",
      "Chain two-stride segments of a gait model into a walk along a path (the paper's Fig. 1):\n"
      "each segment starts where the previous one's last stride starts, facing its travel, and\n"
      "the overlapping strides are blended with ease-in/out weights in the same gait phase\n"
      "(docs/chain.md). PATH.csv is either 'forward,left' rows (each segment's two-stride\n"
      "displacement in its own facing frame) or 'x,z' rows (a floor polyline, cut into\n"
      "two-stride targets). Both are followed in closed loop: each segment asks for the\n"
      "displacement from where the chain actually is to its target on the path (--open-loop:\n"
      "a displacement list's rows as written). Prints per segment the path's displacement,\n"
      "the one requested of the model, the one achieved, rho and how far the segment's end is\n"
      "from its target; for the whole the end error, the foot sliding and jitter at the joins\n"
      "and the distance from the path.\n\n"
      "Examples:\n  gmi chain walk.gmi --path turns.csv -o walk.bvh\n"
      "  gmi chain walk.gmi --path curve.csv -o curve.bvh --segments 8 --strict\n"
      "  gmi chain walk.gmi --path turns.csv -o walk_m.bvh --scale 0.01  # cm model, metres out");
  auto o = std::make_shared<chain_cmd::Options>();
  cmd->add_option("MODEL", o->model_path, "gait model file from 'gmi build'")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--path", o->path_file, "path CSV: 'forward,left' or 'x,z' header, then rows")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", o->output, "BVH, .glb or .gltf file to write (atomically; glTF: --scale is metres per unit)")->required();
  cmd->add_option("--start", o->start,
                  "displacement paths: the first segment's start floor position, e.g. 100,0");
  cmd->add_option("--heading", o->heading, "displacement paths: start heading, degrees")
      ->check(CLI::Range(-360.0, 360.0));
  cmd->add_option("--segments", o->segments, "polyline paths: number of segments (0 = automatic)")
      ->check(CLI::Range(0, 10000))
      ->capture_default_str();
  cmd->add_option("--margin", o->margin,
                  "excess outside the samples' bounds (fraction of an axis's range) before a "
                  "segment counts as extrapolated")
      ->check(CLI::Range(0.0, 100.0))
      ->capture_default_str();
  cmd->add_flag("--strict", o->strict, "refuse extrapolated segments instead of warning");
  cmd->add_flag("--no-foot-lock", o->no_lock, "leave the feet as blended (no foot locking)");
  cmd->add_flag("--open-loop", o->open_loop,
                "displacement paths: request every row as written, without correcting for where "
                "the previous segments actually ended");
  cmd->add_option("--track", o->track,
                  "also write a CSV of the walk's track: per frame the body root's and both "
                  "feet's positions, and the requested path");
  cmd->add_option("--plot", o->plot_file,
                  "also draw a top view (PNG or SVG by the extension): the requested path, the "
                  "body root's track and the footprints");
  add_scale_option(cmd, o->scale);
  cmd->callback([o, cmd] {
    o->scale_given = cmd->count("--scale") > 0;
    chain_cmd::run(*o);
  });
}

}  // namespace gmi::cli
