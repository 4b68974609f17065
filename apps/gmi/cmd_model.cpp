// gmi build / synth / weights / model: the interpolator's commands. Parsing, printing and files
// only; the work is in gmi::interp.

#include <charconv>
#include <cmath>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>

#include "commands.hpp"
#include "expected_error_text.hpp"
#include "gmi/core/error.hpp"
#include "gmi/core/io.hpp"
#include "gmi/core/progress.hpp"
#include "gmi/interp/builder.hpp"
#include "gmi/interp/character.hpp"
#include "gmi/interp/manifest.hpp"
#include "gmi/runtime/aim.hpp"
#include "gmi/runtime/synthesizer.hpp"
#include "gmi/gltf/motion_file.hpp"
#include "gmi/motion/bvh_io.hpp"

namespace gmi::cli {

// "210,40" -> {210, 40}; `what` names the option in errors.
Eigen::VectorXd parse_vector(const std::string& text, const std::string& what) {
  std::vector<double> v;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    std::size_t end = text.find(',', pos);
    if (end == std::string::npos) end = text.size();
    std::string item = text.substr(pos, end - pos);
    while (!item.empty() && item.front() == ' ') item.erase(item.begin());
    while (!item.empty() && item.back() == ' ') item.pop_back();
    double x = 0;
    auto [p, ec] = std::from_chars(item.data(), item.data() + item.size(), x);
    if (item.empty() || ec != std::errc() || p != item.data() + item.size() || !std::isfinite(x))
      fail(what, "'" + text + "' is not a comma-separated list of numbers", "write it like 210,40");
    v.push_back(x);
    pos = end + 1;
  }
  return Eigen::Map<Eigen::VectorXd>(v.data(), v.size());
}

CLI::Validator shape_choice_check() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        try {
          geostat::ShapeChoice::parse(text, "");  // CLI11 names the option
        } catch (const Error& e) {
          return e.what();
        }
        return {};
      },
      "auto|sph|P", "variogram exponent");
}

namespace {

using json = nlohmann::ordered_json;

// Refuses nan, inf and anything that is not one number (CLI11 would read "nan" as a double).
CLI::Validator finite_number() {
  return CLI::Validator(
      [](std::string& v) {
        double x = 0;
        const auto r = std::from_chars(v.data(), v.data() + v.size(), x);
        if (r.ec == std::errc() && r.ptr == v.data() + v.size() && std::isfinite(x))
          return std::string();
        return "expected a finite number, got '" + v + "'";
      },
      "FINITE");
}

std::string axes_text(const Model& m) {
  std::string s;
  for (int d = 0; d < m.dimension(); ++d) {
    s += (d ? ", " : "") + m.axes()[d];
    if (!m.units()[d].empty()) s += " [" + m.units()[d] + "]";
    // The extractor measures the first axes; those after them were declared per clip.
    if (m.extractor().kind != ExtractorKind::Explicit && d >= m.extractor().dimension())
      s += " (declared)";
  }
  return s;
}

// Checks a control vector against the model: size and finiteness (gmi::Error), then the samples'
// bounds. Outside them by more than `margin` (a fraction of an axis's range) is an error unless
// allow_extrapolation, which turns it into a warning on stderr; beyond 1e15 ranges it is refused.
void check_at(const Model& m, const Eigen::VectorXd& c, bool allow_extrapolation, double margin) {
  const double excess = m.check_control(c);
  if (excess > margin) {
    std::ostringstream os;
    os << "outside the samples' bounds by " << excess * 100 << "% of an axis's range (allowed "
       << margin * 100 << "%); bounds:";
    for (int d = 0; d < m.dimension(); ++d)
      os << " " << m.axes()[d] << " [" << m.lower()[d] << ", " << m.upper()[d] << "]";
    if (!allow_extrapolation)
      fail("--at", os.str(), "pass --allow-extrapolation to synthesize anyway (reliability drops)");
    // Beyond 1e15 ranges a double cannot tell c from c plus the whole range of the samples.
    if (excess > 1e15)
      fail("--at", os.str() + ": too far to extrapolate",
           "stay within 1e15 times each axis's range of the bounds");
    std::fprintf(stderr, "warning: --at is %s\n", os.str().c_str());
  }
}

void register_build(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "build",
      "Build a model from a manifest: align the clips, fit the kriging systems of every frame.\n\n"
      "Examples:\n  gmi generate reach -o fam && gmi build fam/reach.toml -o reach.gmi\n"
      "  gmi build fam/reach.toml -o reach-rbf.gmi --mode rbf\n"
      "  gmi build fam/reach.toml -o reach-sph.gmi --p sph");
  auto manifest = std::make_shared<std::string>();
  auto output = std::make_shared<std::string>();
  auto mode = std::make_shared<std::string>();
  auto p = std::make_shared<std::string>();
  auto quiet = std::make_shared<bool>(false);
  cmd->add_option("MANIFEST", *manifest, "manifest (TOML), see docs/manifest-reference.toml")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", *output, "model file to write (written atomically)")->required();
  cmd->add_option("--mode", *mode,
                  "override the manifest's mode: per-pose, per-element, rbf, or the baselines "
                  "trend, blend-space")
      ->check(CLI::IsMember({"per-pose", "per-element", "rbf", "trend", "blend-space"}));
  cmd->add_option("--p", *p, std::string("override the manifest's ") + kShapeChoiceHelp)
      ->check(shape_choice_check());
  cmd->add_flag("-q,--quiet", *quiet, "no progress output");
  cmd->callback([=] {
    TerminalProgress progress(*quiet);
    Manifest m = load_manifest(*manifest);
    for (const std::string& w : m.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
    std::vector<std::filesystem::path> inputs{*manifest};
    for (const auto& c : m.clips) inputs.push_back(c.file);
    check_output_is_not_input(*output, inputs);
    BuildSettings settings = BuildSettings::from(m);
    if (!mode->empty()) settings.mode = *parse_mode(*mode);
    if (!p->empty()) settings.variogram.p = geostat::ShapeChoice::parse(*p, "--p");
    const auto start = std::chrono::steady_clock::now();
    SampleSet samples = prepare_samples(m, progress);
    const double prepare_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    BuildReport report;
    auto model = build_model(samples, settings, progress, &report);
    model->save(*output);
    const double total_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!*quiet)
      std::printf(
          "wrote %s: %d samples, %d frames, %d channels, mode %s, p = %s\n"
          "  %.2f s in all: reading and aligning %.2f s, choosing p %.2f s, kernels %.2f s "
          "(%.2f ms per frame)\n",
          output->c_str(), model->samples(), model->frames(), model->channels(),
          std::string(to_string(model->mode())).c_str(), model->shape().name().c_str(), total_s,
          prepare_s, report.p_seconds, report.seconds,
          1000 * report.seconds / std::max(1, model->frames()));
    if (!*quiet)
      for (const auto& takes : samples.takes)
        if (takes.size() > 1)
          std::printf(
              "  %zu repeated takes (equal control vectors) merged into one sample, "
              "their aligned mean: %s\n",
              takes.size(), samples.names[&takes - samples.takes.data()].c_str());
  });
}

// gmi synth's expected-error line for the estimate e (of the plain blend at the target when the
// motion was aimed).
void print_synth_expected_error(const Model& model, const ExpectedError& e, bool aimed) {
  std::string line = expected_error_line(model.error_model(), e, model.mode(), length_units(model));
  if (aimed) line.insert(std::string("expected error").size(), " of the plain blend at the target");
  std::printf("%s", line.c_str());
}

void register_synth(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "synth",
      "Synthesize a motion for a control vector and write it as BVH (the samples' skeleton and\n"
      "channel layout). Prints the motion's reliability rho (1 at a sample, toward 0 where the\n"
      "samples say little), and its expected error with an 80% interval, in the clips' units: the\n"
      "pose (mean body-joint position error against a capture at that control) and, with an\n"
      "extractor, the control (an end effector's 3D distance from where a capture puts it, else\n"
      "||c - c_hat||), calibrated on the samples' own leave-one-out (docs/method.md \"Expected\n"
      "error\"). What the extractor sees of the control error is measured on the motion, not\n"
      "expected: an end effector's miss of the turn and height asked for is printed as\n"
      "\"measured miss\" and its 3D error adds the reach the samples leave open; a displacement,\n"
      "heading, speed or footprints control is measured whole (\"measured on the motion\").\n\n"
      "With --aim, the motion is aimed (docs/method.md \"Aiming\"): its achieved control c_hat\n"
      "is measured with the model's extractor and the motion re-synthesized at a corrected\n"
      "control (c + (c - c_hat), then secant steps) up to N times (default 4), keeping the\n"
      "motion whose c_hat is nearest c; refused for an explicit extractor.\n\n"
      "Example:\n  gmi synth reach.gmi --at 120,90 -o reach-120-90.bvh\n"
      "  gmi synth reach.gmi --at 120,90 --aim -o reach-120-90-aimed.bvh\n"
      "  gmi synth walk.gmi --at 230,-40 --start 100,0 --heading 90 -o turn.bvh\n"
      "  gmi synth walk.gmi --at 230,-40 --scale 0.01 -o turn_m.bvh  # cm clips, metres out\n"
      "  gmi synth reach.gmi --at 120,90 -o r.bvh --positions r.csv  # and every joint's position");
  auto model_path = std::make_shared<std::string>();
  auto at = std::make_shared<std::string>();
  auto start = std::make_shared<std::string>();
  auto heading = std::make_shared<double>(0);
  auto output = std::make_shared<std::string>();
  auto positions = std::make_shared<std::string>();
  auto allow = std::make_shared<bool>(false);
  auto margin = std::make_shared<double>(0.05);
  auto scale = std::make_shared<double>(1.0);
  cmd->add_option("MODEL", *model_path, "model file from 'gmi build'")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--at", *at, "control vector in the manifest's units, comma-separated")
      ->required();
  add_scale_option(cmd, *scale);
  cmd->add_option("-o,--output", *output, "BVH, .glb or .gltf file to write (atomically; glTF: --scale is metres per unit)")->required();
  cmd->add_option("--positions", *positions,
                  "also write every joint's global position per frame as CSV (frame,joint,x,y,z; "
                  "17 significant digits, times --scale; atomically)");
  cmd->add_option("--start", *start, "start floor position of the body root, e.g. 100,0");
  cmd->add_option(
         "--heading", *heading,
         "start heading in degrees about the up axis: where the character faces (gait models: its "
         "travel over the first stride, docs/facing-frame.md), else the body root's at frame 0")
      ->check(finite_number());
  cmd->add_flag("--allow-extrapolation", *allow, "synthesize outside the bounds (with a warning)");
  auto aim = std::make_shared<std::string>();
  cmd->add_option("--aim", *aim,
                  "aim the motion at the control vector by constraint correction, at most N "
                  "corrections (--aim alone: 4; 0..100)")
      ->expected(0, 1)
      ->check(CLI::Validator(
          [](std::string& v) {
            if (v.empty()) return std::string();
            int n = -1;
            const auto r = std::from_chars(v.data(), v.data() + v.size(), n);
            if (r.ec == std::errc() && r.ptr == v.data() + v.size() && n >= 0 && n <= 100)
              return std::string();
            return "expected a whole number of corrections 0..100, got '" + v + "'";
          },
          "N"));
  cmd->add_option("--margin", *margin,
                  "allowed excess outside the bounds, as a fraction of each axis's range")
      ->check(finite_number())
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->callback([=] {
    check_output_is_not_input(*output, {*model_path});
    if (!positions->empty()) {
      check_output_is_not_input(*positions, {*model_path});
      if (std::filesystem::path(*positions).lexically_normal() ==
          std::filesystem::path(*output).lexically_normal())
        fail("--positions", "is the same file as --output", "name another file");
    }
    auto model = Model::load(*model_path);
    Eigen::VectorXd c = parse_vector(*at, "--at");
    check_at(*model, c, *allow, *margin);
    align::FloorPlacement place;
    if (!start->empty()) {
      Eigen::VectorXd s = parse_vector(*start, "--start");
      if (s.size() != 2) fail("--start", "needs two floor coordinates, e.g. 100,0");
      place.floor = s;
    }
    // Reduced to (-180, 180] first (exactly), so a huge heading such as 1e308 stays finite.
    place.heading = std::remainder(*heading, 360.0) * std::numbers::pi / 180.0;
    Motion motion;
    std::string aimed;
    double rho = 1, predicted_length = 0;
    bool clamped = false;
    ExpectedError expected;
    if (cmd->count("--aim")) {
      Synthesizer synth(model);
      interp::AimSettings as;
      as.start = place;
      if (!aim->empty()) as.max_iterations = std::stoi(*aim);
      interp::AimResult a = interp::aim(synth, c, as);
      motion = std::move(a.motion);
      std::ostringstream os;
      os << "aimed: " << a.syntheses << " motions synthesized, kept #" << a.best
         << "; control used";
      for (int d = 0; d < a.control.size(); ++d) os << (d ? "," : " ") << a.control[d];
      os << ", achieved";
      for (int d = 0; d < a.achieved.size(); ++d) os << (d ? "," : " ") << a.achieved[d];
      os << " (miss " << a.error << " of the axes' ranges; plain " << a.plain_error << ")\n";
      aimed = os.str();
      rho = synth.reliability();
      predicted_length = synth.predicted_length();
      clamped = synth.length_clamped();
      // The aimed motion's control is the corrected one; the expected error is the target's (the
      // weights there), the control's seen part measured on the aimed motion.
      synth.set_control(c);
      expected = model->error_model().estimate(synth, motion);
    } else {
      // One synthesis job: the motion, its rho, its expected error and its length flags in one
      // result.
      SynthesisWorkspace ws(*model);
      SynthesisSettings job;
      job.start = place;
      job.expected_error = true;
      SynthesisResult r;
      synthesize(*model, c, job, ws, r);
      motion = std::move(r.motion);
      rho = r.rho;
      predicted_length = r.predicted_length;
      clamped = r.length_clamped;
      expected = r.expected_error;
    }
    if (clamped)
      std::fprintf(stderr,
                   "warning: the predicted length (%.4g frames) is outside 1/3 to 3 times the "
                   "samples' lengths: clamped to %d frames\n",
                   predicted_length + 1, motion.frames);
    MotionWriteOptions wo;
    wo.scale = output_scale(model->manifest_text(), model->manifest_path(), *output,
                            cmd->count("--scale") > 0, *scale);
    save_motion(motion, *output, wo,
                output_character(model->manifest_text(), model->manifest_path(), *output));
    if (!positions->empty()) {
      const Eigen::MatrixXd p = joint_positions(motion);
      std::string csv = "frame,joint,x,y,z\n";
      char line[160];
      for (int f = 0; f < motion.frames; ++f)
        for (int j = 0; j < motion.joints(); ++j) {
          csv += std::to_string(f) + "," + motion.skeleton->joint(j).name;
          std::snprintf(line, sizeof line, ",%.17g,%.17g,%.17g\n", p(f, 3 * j) * *scale,
                        p(f, 3 * j + 1) * *scale, p(f, 3 * j + 2) * *scale);
          csv += line;
        }
      write_file_atomic(*positions, csv);
    }
    std::printf("wrote %s: %d frames at %g fps, reliability rho = %.4f\n", output->c_str(),
                motion.frames, motion.fps(), rho);
    if (!aimed.empty()) std::printf("%s", aimed.c_str());
    print_synth_expected_error(*model, expected, !aimed.empty());
  });
}

void register_weights(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "weights",
      "Print the kernel weights b(c) of every sample per aligned frame, and the reliability.\n"
      "Weights come from the frame's per-pose kriging kernel and sum to 1. With the default\n"
      "two-step pose trend they weigh the samples' residuals r_i from the trend: the\n"
      "synthesized pose is trend(c) + sum_i b_i r_i, not the blend sum_i b_i q_i of the\n"
      "samples' poses.\n\n"
      "Example:\n  gmi weights reach.gmi --at 120,90\n  gmi weights reach.gmi --at 120,90 --frame "
      "40 --csv");
  auto model_path = std::make_shared<std::string>();
  auto at = std::make_shared<std::string>();
  auto frame = std::make_shared<int>(-1);
  auto csv = std::make_shared<bool>(false);
  cmd->add_option("MODEL", *model_path, "model file")->required()->check(CLI::ExistingFile);
  cmd->add_option("--at", *at, "control vector, comma-separated")->required();
  cmd->add_option("--frame", *frame, "only this aligned frame (default: every frame)")
      ->check(CLI::Range(0, std::numeric_limits<int>::max()));
  cmd->add_flag("--csv", *csv, "CSV: frame,rho_t,<one column per sample>");
  cmd->callback([=] {
    auto model = Model::load(*model_path);
    Eigen::VectorXd c = parse_vector(*at, "--at");
    model->check_control(c);
    Synthesizer synth(model);
    synth.set_control(c);
    const int T = model->frames(), N = model->samples();
    if (*frame >= T) fail("--frame", "must be < " + std::to_string(T));
    Eigen::VectorXd b(N), rho(T);
    synth.reliability_per_frame(rho);
    std::printf(*csv ? "frame,rho" : "%5s %6s", "frame", "rho_t");
    for (auto& n : model->sample_names()) std::printf(*csv ? ",%s" : " %8.8s", n.c_str());
    std::printf("\n");
    for (int t = (*frame >= 0 ? *frame : 0); t < (*frame >= 0 ? *frame + 1 : T); ++t) {
      synth.weights(t, b);
      std::printf(*csv ? "%d,%.6f" : "%5d %6.3f", t, rho[t]);
      for (int i = 0; i < N; ++i) std::printf(*csv ? ",%.6f" : " %8.4f", b[i]);
      std::printf("\n");
    }
    if (!*csv) std::printf("reliability rho = %.4f (of the whole motion, docs/method.md 10)\n", synth.reliability());
  });
}

void register_model_info(CLI::App& app) {
  auto* cmd = app.add_subcommand("model",
                                 "Summarize a model: samples and bounds, mode, p, and the fitted "
                                 "variogram theta over time.\n\n"
                                 "Example:\n  gmi model reach.gmi\n  gmi model reach.gmi --json");
  auto model_path = std::make_shared<std::string>();
  auto as_json = std::make_shared<bool>(false);
  cmd->add_option("MODEL", *model_path, "model file")->required()->check(CLI::ExistingFile);
  cmd->add_flag("--json", *as_json, "machine-readable output");
  cmd->callback([=] {
    auto m = Model::load(*model_path);
    const int T = m->frames();
    if (*as_json) {
      json j;
      j["name"] = m->name();
      j["mode"] = std::string(to_string(m->mode()));
      j["p"] = m->shape().name();
      j["samples"] = m->samples();
      j["frames"] = T;
      j["channels"] = m->channels();
      j["frame_time"] = m->frame_time();
      j["reference"] = m->sample_names()[m->reference()];
      j["axes"] = m->axes();
      j["units"] = m->units();
      for (int d = 0; d < m->dimension(); ++d) {
        j["lower"].push_back(m->lower()[d]);
        j["upper"].push_back(m->upper()[d]);
        j["scales"].push_back(m->scales()[d]);
      }
      j["manifest_path"] = m->manifest_path();
      for (int i = 0; i < m->samples(); ++i) {
        json s;
        s["name"] = m->sample_names()[i];
        for (int d = 0; d < m->dimension(); ++d) s["control"].push_back(m->controls()(i, d));
        j["sample_list"].push_back(s);
      }
      for (int t = 0; t < T; ++t) {
        const auto& v = m->frame(t).reliability_variogram;
        const double sill = m->frame(t).reliability_sill / v.sill();
        j["variogram"].push_back({{"frame", t},
                                  {"model", v.name()},
                                  {"theta0", v.theta0 * sill},
                                  {"theta1", v.theta1 * sill},
                                  {"theta2", v.theta2}});
      }
      std::cout << j.dump(2, ' ', false, json::error_handler_t::replace) << "\n";
      return;
    }
    std::printf(
        "model '%s': mode %s, p = %s, %d samples, %d aligned frames (%.3g s at %g fps), "
        "%d channels\n",
        m->name().c_str(), std::string(to_string(m->mode())).c_str(), m->shape().name().c_str(),
        m->samples(), T, (T - 1) * m->frame_time(), 1 / m->frame_time(), m->channels());
    if (!m->manifest_path().empty())
      std::printf("built from %s (its clips' relative paths resolve in that folder)\n",
                  m->manifest_path().c_str());
    std::printf("control axes: %s\n", axes_text(*m).c_str());
    for (int d = 0; d < m->dimension(); ++d)
      std::printf("  %-10s bounds [%g, %g], scale %g\n", m->axes()[d].c_str(), m->lower()[d],
                  m->upper()[d], m->scales()[d]);
    std::printf("reference: %s\nsamples:\n", m->sample_names()[m->reference()].c_str());
    for (int i = 0; i < m->samples(); ++i) {
      std::printf("  %-28s", m->sample_names()[i].c_str());
      for (int d = 0; d < m->dimension(); ++d) std::printf(" %10.3f", m->controls()(i, d));
      std::printf("\n");
    }
    std::printf("per-pose variogram over time (every %d frames): frame theta0 theta1 theta2\n",
                std::max(1, T / 10));
    for (int t = 0; t < T; t += std::max(1, T / 10)) {
      const auto& v = m->frame(t).reliability_variogram;
      const double sill = m->frame(t).reliability_sill / v.sill();
      std::printf("  %5d %-6s %12.5g %12.5g %10.4g\n", t, v.name().c_str(), v.theta0 * sill,
                  v.theta1 * sill, v.theta2);
    }
  });
}

}  // namespace

std::shared_ptr<const gltf::Character> output_character(const std::string& manifest_text,
                                                        const std::string& manifest_path,
                                                        const std::string& output) {
  if (!gltf::is_gltf_path(output)) return nullptr;
  try {
    return samples_character(parse_manifest(manifest_text, manifest_path));
  } catch (const Error&) {
    return nullptr;  // the generated body instead
  }
}

std::optional<std::string> embedded_length_unit(const std::string& manifest_text,
                                                const std::string& manifest_path) {
  try {
    return parse_manifest(manifest_text, manifest_path).length_unit;
  } catch (const Error&) {
    return std::nullopt;
  }
}

double output_scale(const std::string& manifest_text, const std::string& manifest_path,
                    const std::string& output, bool scale_given, double scale) {
  if (scale_given || !gltf::is_gltf_path(output)) return scale;
  const auto unit = embedded_length_unit(manifest_text, manifest_path);
  // A model whose embedded manifest no longer parses: its lengths as metres.
  return unit ? 1.0 / units_per_metre(*unit) : scale;
}

namespace {

void register_character(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "character",
      "Write the model's character as glTF (docs/gltf.md, \"The model's character\"): the\n"
      "samples' skinned mesh when the model was built from skinned glTF clips (re-read from\n"
      "them), else a generated body (a box along every bone) skinned to the model's skeleton;\n"
      "in the rest pose, without an animation, in metres (the manifest's length_unit). The page\n"
      "of gmi serve draws it (gmi serve hands it out at /api/character.glb; make page writes it\n"
      "to api/character.glb beside the model).\n\n"
      "Example:\n  gmi character reach.gmi -o character.glb\n"
      "  gmi character reach.gmi -o character.glb --scale 0.01   # its cm as metres\n"
      "  gmi character walk.gmi -o walk-character.gltf");
  auto model_path = std::make_shared<std::string>();
  auto output = std::make_shared<std::string>();
  auto scale = std::make_shared<double>(0);
  cmd->add_option("MODEL", *model_path, "model file")->required()->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", *output, ".glb (binary) or .gltf file to write (atomically)")
      ->required();
  cmd->add_option("--scale", *scale,
                  "metres per model unit of the generated body (default: the manifest's "
                  "length_unit, else 1); the samples' skinned mesh keeps its own file's metres")
      ->check(finite_number())
      ->check(CLI::PositiveNumber);
  cmd->callback([=] {
    if (!gltf::is_gltf_path(*output))
      fail("--output", "'" + *output + "' is not a .glb or .gltf file", "name it character.glb");
    check_output_is_not_input(*output, {*model_path});
    auto model = Model::load(*model_path);
    const std::filesystem::path out(*output);
    ModelCharacter ch;
    try {
      ch = model_character(*model, !gltf::is_gltf_json_path(out), *scale);
    } catch (const Error& e) {
      const std::string what = e.what();
      if (what.rfind("glTF output", 0) == 0) throw Error(*model_path + what.substr(11));
      throw;
    }
    write_file_atomic(out, ch.glb);
    std::printf("wrote %s: %s, %d joints, rest pose, %g metres per model unit\n", output->c_str(),
                ch.samples_mesh ? "the samples' skinned mesh" : "the generated body",
                model->skeleton()->size(), ch.metres_per_unit);
  });
}

}  // namespace

void register_model(CLI::App& app) {
  register_build(app);
  register_synth(app);
  register_weights(app);
  register_model_info(app);
  register_character(app);
}

}  // namespace gmi::cli
