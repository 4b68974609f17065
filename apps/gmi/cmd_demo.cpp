// gmi demo: the main job end to end on the built-in reaching family (or, with --walk, on the real
// walking clips). Parsing and printing only; the work is in gmi::eval.

#include <cstdio>
#include <filesystem>

#include "commands.hpp"
#include "gmi/core/error.hpp"
#include "gmi/core/progress.hpp"
#include "gmi/eval/demo.hpp"
#include "gmi/eval/steer_eval.hpp"

namespace gmi::cli {

namespace demo_cmd {

// gmi demo's options.
struct Options {
  std::string out, data = "../shared/data/mocap/bandai-namco-research-motiondataset", p = "auto";
  int samples = 16, evaluations = 500;
  std::uint64_t seed = 1;
  int per_style = 0;
  std::vector<double> at{210, 0};
  std::string plot;
  bool style = false;
  bool walk = false, steer = false, quiet = false, footprints = false, carry = false, isotropic = false,
       no_aim = false, no_keyframes = false;
  std::vector<std::string> modes;
};

// samples_given: --samples was on the command line (the carrying family's default is 40).
void run_carry(const Options& o, bool samples_given, Progress& progress) {
  eval::CarryDemoSettings s;
  if (!o.out.empty()) s.out = o.out;
  s.samples = samples_given ? o.samples : 40;
  s.seed = o.seed;
  s.evaluations = o.evaluations;
  s.keyframes = !o.no_keyframes;
  s.p = geostat::ShapeChoice::parse(o.p, "--p");
  s.anisotropy = !o.isotropic;
  auto r = eval::run_carry_demo(s, progress);
  std::printf("\n%s\ntable: %s and %s\nmanifest: %s\n", r.table.c_str(), r.table_md.c_str(),
              r.table_csv.c_str(), r.manifest.c_str());
}

void run_walk(const Options& o, Progress& progress) {
  eval::WalkDemoSettings s;
  s.data = o.data;
  s.footprints = o.footprints;
  for (const auto& name : o.modes) s.modes.push_back(*parse_mode(name));
  if (!o.out.empty()) s.out = o.out;
  if (!std::filesystem::is_directory(s.data))
    fail(s.data.string(), "no such folder", "pass --data DIR with the Bandai walking clips");
  auto r = eval::run_walk_demo(s, progress);
  std::printf("\n%s\ntable: %s and %s\nmanifest: %s\n", r.table.c_str(), r.table_md.c_str(),
              r.table_csv.c_str(), r.manifest.c_str());
}

void run_walk_style(const Options& o, Progress& progress) {
  eval::WalkStyleSettings s;
  s.data = o.data;
  s.per_style = o.per_style;
  s.at = Eigen::Vector2d(o.at[0], o.at[1]);
  s.figure = o.plot;
  for (const auto& name : o.modes) s.modes.push_back(*parse_mode(name));
  if (!o.out.empty()) s.out = o.out;
  if (!std::filesystem::is_directory(s.data))
    fail(s.data.string(), "no such folder", "pass --data DIR with the Bandai walking clips");
  auto r = eval::run_walk_style_demo(s, progress);
  std::printf("\n%s\ntable: %s\nmanifest: %s\nmodel: %s\nfigure: %s\n", r.table.c_str(),
              r.table_md.c_str(), r.manifest.c_str(), (s.out / "walk-style.gmi").c_str(),
              r.figure.c_str());
}

void run_steer(const Options& o, Progress& progress) {
  eval::SteerEvalSettings s;
  s.data = o.data;
  s.out = o.out.empty() ? std::filesystem::path("out/demo-steer") : std::filesystem::path(o.out);
  if (!std::filesystem::is_directory(s.data))
    fail(s.data.string(), "no such folder", "pass --data DIR with the Bandai walking clips");
  auto r = eval::run_steer_eval(s, progress);
  std::printf("\n%s\ntable: %s\n", r.table.c_str(), (s.out / "steer.md").c_str());
}

void run_reach(const Options& o, Progress& progress) {
  eval::ReachDemoSettings s;
  if (!o.out.empty()) s.out = o.out;
  s.samples = o.samples;
  s.seed = o.seed;
  s.evaluations = o.evaluations;
  s.p = geostat::ShapeChoice::parse(o.p, "--p");
  s.anisotropy = !o.isotropic;
  if (o.no_aim) s.aim.reset();
  auto r = eval::run_reach_demo(s, progress);
  std::printf("\n%s\n", r.table.c_str());
  std::printf(
      "clips and manifest: %s\nmodels: %s\nsynthesized motions (%zu BVH): %s\n"
      "table: %s and %s\n",
      r.manifest.c_str(), (s.out / "models").c_str(), r.synthesized.size(),
      (s.out / "synth").c_str(), r.table_md.c_str(), r.table_csv.c_str());
}

}  // namespace demo_cmd

void register_demo(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "demo",
      "Run the whole method on a built-in example family with known ground truth: generate 16\n"
      "reaching clips (turn 0..220 deg, height 0..200 cm), build per-pose, per-element, rbf,\n"
      "trend and blend-space models, synthesize 500 random targets and tabulate the\n"
      "hand-target error within reliability regions (the paper's Table 1), each mode plain and\n"
      "aimed ('+aim'), with the hand's 3D distance from the noise-free truth. With --walk, run\n"
      "leave-one-out on the 26 real Bandai walking clips instead, each mode's means over the\n"
      "clips (each left out, the model of the others synthesized at its control vector):\n"
      "  pose error: mean position error of the body joints against the captured clip, both in\n"
      "    their facing frame, resampled to its length, body-root floor position removed (cm;\n"
      "    per clip: gmi eval out/demo-walk/walk.toml);\n"
      "  jitter: mean |second difference| of the body joints' positions, over the capture's;\n"
      "  displacement error: ||c - c_hat|| of the body root's floor displacement in the facing\n"
      "    frame (footprint error with --footprints: of both feet's landing positions);\n"
      "  foot sliding: horizontal travel per contact of the planted point (the toe while it is\n"
      "    down, else the ankle) and of the ankle;\n"
      "  aligned_joint_error_cm (CSV only): the body joints' global position error on the\n"
      "    aligned timeline, before the time warp, against the clip's aligned poses.\n"
      "With --walk --style, the same over 74 walks of three styles (24 exhausted, 26 normal, 24\n"
      "active) with control (forward, left, energy): forward and left measured, energy declared\n"
      "per group of clips (exhausted 0, normal 0.5, active 1; the manifest it writes shows how),\n"
      "per style and overall; then the normal clips synthesized from a model of the other two\n"
      "styles only, and energies 0, 0.25, 0.5, 0.75, 1 at one displacement with their step\n"
      "length, cadence (4 steps over the predicted length) and trunk inclination beside each\n"
      "style at that displacement (a model of its clips alone, from 6 clips of the style) and\n"
      "its nearest clips, with each style's cadence spread (a figure, styles.png).\n\n"
      "Examples:\n  gmi demo\n  gmi demo --out /tmp/demo --evaluations 2000\n"
      "  gmi demo --out /tmp/demo-sph --p sph\n  gmi demo --out /tmp/demo-iso --isotropic\n"
      "  gmi demo --out /tmp/demo-plain --no-aim\n"
      "  gmi demo --walk --data ../shared/data/mocap/bandai-namco-research-motiondataset\n"
      "  gmi eval out/demo-walk/walk.toml --samples 100\n"
      "  gmi demo --walk --style --out /tmp/style --plot /tmp/style/styles.svg\n"
      "  gmi demo --walk --style --per-style 6 --modes per-pose,rbf --out /tmp/style-small");
  auto o = std::make_shared<demo_cmd::Options>();
  cmd->add_option("--p", o->p, std::string("reaching models' ") + kShapeChoiceHelp)
      ->capture_default_str()
      ->check(shape_choice_check());
  cmd->add_option("-o,--out", o->out, "output folder (default out/demo, out/demo-walk with --walk)");
  cmd->add_option("--samples", o->samples, "reaching clips to generate")
      ->capture_default_str()
      ->check(CLI::Range(5, 400));
  cmd->add_option("--seed", o->seed, "family and evaluation seed")
      ->check(seed_check())
      ->capture_default_str();
  cmd->add_option("--evaluations", o->evaluations, "random control vectors S")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  cmd->add_flag("--walk", o->walk, "leave-one-out on the real walking family instead");
  cmd->add_flag("--steer", o->steer,
                "the live controller (gmi steer) on the walking family: six player scripts, "
                "beside gmi chain and a blend-space controller (docs/steer.md)");
  cmd->add_option("--data", o->data, "folder with the Bandai walking clips (for --walk)")
      ->capture_default_str();
  cmd->add_flag("--isotropic", o->isotropic,
                "reaching per-pose model: keep the samples' standard deviations as distance "
                "scales (no leave-one-out choice of the axis scales)");
  cmd->add_flag("--no-aim", o->no_aim,
                "reaching family: only the plain rows (by default every mode is tabulated plain and "
                "aimed by constraint correction, '+aim', docs/method.md \"Aiming\")");
  cmd->add_flag("-q,--quiet", o->quiet, "no progress output");
  cmd->add_flag("--carry", o->carry,
                "the carrying family instead (4D: pick and put positions; --samples default 40)");
  cmd->add_flag("--no-keyframes", o->no_keyframes,
                "with --carry: no per-clip pick/put keyframes (DTW on the pose distance alone, "
                "max_run = 1; the family's first version)");
  cmd->add_flag("--footprints", o->footprints,
                "with --walk: control = both feet's landing positions in the second stride (4D, "
                "extractor \"footprints\") instead of the root displacement");
  CLI::Option* style_opt =
      cmd->add_flag("--style", o->style,
                    "with --walk: the style family (forward, left, energy) of 74 walks in three "
                    "styles, per style and overall, the middle style from the other two, and the "
                    "in-between styles")
          ->needs(cmd->get_option("--walk"))
          ->excludes(cmd->get_option("--footprints"));
  cmd->add_option("--per-style", o->per_style,
                  "with --walk --style: this many clips of each style, spread over its list (a "
                  "reduced run; default 0 = all)")
      ->check(CLI::Range(0, 26))
      ->needs(style_opt);
  cmd->add_option("--at", o->at, "with --walk --style: forward,left (cm) of the in-between styles")
      ->delimiter(',')
      ->expected(2)
      ->check(CLI::Range(-1e6, 1e6))
      ->needs(style_opt)
      ->capture_default_str();
  cmd->add_option("--plot", o->plot,
                  "with --walk --style: write the in-between styles' figure here (.png or .svg; "
                  "default OUT/styles.png)")
      ->needs(style_opt);
  cmd->add_option("--modes", o->modes, "with --walk: the modes to tabulate (default all five; with --style all but per-element, whose leave-one-out of 74 walks takes about 20 minutes)")
      ->check(CLI::IsMember({"per-pose", "per-element", "rbf", "trend", "blend-space"}))
      ->delimiter(',');
  cmd->callback([o, cmd] {
    TerminalProgress progress(o->quiet);
    if (o->carry)
      demo_cmd::run_carry(*o, cmd->count("--samples") > 0, progress);
    else if (o->steer)
      demo_cmd::run_steer(*o, progress);
    else if (o->walk && o->style)
      demo_cmd::run_walk_style(*o, progress);
    else if (o->walk)
      demo_cmd::run_walk(*o, progress);
    else
      demo_cmd::run_reach(*o, progress);
  });
}

}  // namespace gmi::cli
