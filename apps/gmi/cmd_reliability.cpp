// gmi map / variogram: where a model can be trusted, as pictures and numbers. Parsing, printing
// and files only; the work is in gmi::interp (grids, kernels) and gmi::eval (figures).

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "commands.hpp"
#include "expected_error_text.hpp"
#include "gmi/core/error.hpp"
#include "gmi/core/io.hpp"
#include "gmi/core/progress.hpp"
#include "gmi/eval/compare.hpp"
#include "gmi/eval/evaluate.hpp"
#include "gmi/eval/figures.hpp"
#include "gmi/eval/reliability_tools.hpp"
#include "gmi/interp/builder.hpp"
#include "gmi/interp/frame_variogram.hpp"
#include "gmi/runtime/kernel_series.hpp"
#include "gmi/interp/manifest.hpp"
#include "gmi/interp/manifest_writer.hpp"
#include "gmi/runtime/reliability_grid.hpp"
#include "gmi/runtime/synthesizer.hpp"

namespace gmi::cli {

namespace {

using json = nlohmann::ordered_json;

// An axis by 0-based index or by name; `what` names the option.
int parse_axis(const Model& m, std::string text, const std::string& what) {
  while (!text.empty() && text.front() == ' ') text.erase(text.begin());
  while (!text.empty() && text.back() == ' ') text.pop_back();
  for (int d = 0; d < m.dimension(); ++d)
    if (m.axes()[static_cast<std::size_t>(d)] == text) return d;
  int a = -1;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), a);
  std::string names;
  for (int d = 0; d < m.dimension(); ++d)
    names += (d ? ", " : "") + std::to_string(d) + " = " + m.axes()[static_cast<std::size_t>(d)];
  if (r.ec != std::errc() || r.ptr != text.data() + text.size() || a < 0 || a >= m.dimension())
    fail(what, "'" + text + "' is not an axis of the model", "the axes are " + names);
  return a;
}

// Writes the figure when a path is given, and says so.
void save_figure(const plot::Figure& fig, const std::string& path, const std::string& what) {
  if (path.empty()) return;
  fig.save(path);
  std::fprintf(stderr, "wrote %s: %s\n", path.c_str(), what.c_str());
}

// Checks -o before any work: a .png or .svg that is not one of the inputs.
void check_figure_path(const std::string& path, const std::vector<std::filesystem::path>& inputs) {
  if (path.empty()) return;
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext != ".png" && ext != ".svg")
    fail("-o", "'" + path + "' is neither .png nor .svg",
         "name the figure like map.png or map.svg");
  check_output_is_not_input(path, inputs);
}

// The legend text of the control-error overlay: "control error ||c - c_hat|| cm (orange, thin to
// thick: 2, 4, 8)"; the units once when every axis has the same, else all in order.
std::string error_overlay_label(const Model& model, const std::vector<double>& levels,
                                const char* how) {
  std::string unit = model.units().empty() ? "" : model.units()[0];
  bool same = true;
  for (const auto& u : model.units()) same = same && u == unit;
  if (!same) {
    unit.clear();
    for (const auto& u : model.units()) unit += (unit.empty() ? "" : ", ") + u;
    unit = "(" + unit + ")";
  }
  std::string ls;
  for (double l : levels) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", l);
    ls += (ls.empty() ? "" : ", ") + std::string(b);
  }
  return "control error ||c - c_hat|| " + (unit.empty() ? "" : unit + " ") + "(" + how + ": " +
         ls + ")";
}

// gmi map on a one-axis model: rho along the axis (a line plot), --error's control error below.
void map_one_axis(std::shared_ptr<const Model> model, const std::string& axes, bool fixed,
                  const std::string& yrange, const std::string& xrange, int resolution,
                  bool error, int error_resolution, std::vector<double> levels,
                  const std::string& labels, bool csv, const std::string& output, bool quiet) {
  if (!axes.empty()) parse_axis(*model, axes, "--axes");  // its one axis, by index or name
  if (fixed) fail("--fix", "the model has one axis: nothing to hold fixed");
  if (!yrange.empty())
    fail("--y-range", "the model has one axis: its map is a line with rho on y");
  double lo = 0, hi = 0;
  {
    const double r = model->upper()[0] - model->lower()[0];
    lo = model->lower()[0] - 0.04 * r;
    hi = model->upper()[0] + 0.04 * r;
  }
  if (!xrange.empty()) {
    const Eigen::VectorXd v = parse_vector(xrange, "--x-range");
    if (v.size() != 2 || !(v[0] < v[1]))
      fail("--x-range", "needs LO,HI with LO < HI, got '" + xrange + "'");
    lo = v[0];
    hi = v[1];
  }
  auto along = [&](int n) {
    Eigen::MatrixXd c(n, 1);
    for (int k = 0; k < n; ++k) c(k, 0) = lo + (hi - lo) * k / (n - 1.0);
    return c;
  };
  const Eigen::MatrixXd c = along(resolution);
  Synthesizer syn(model);
  Eigen::VectorXd rho(c.rows());
  syn.reliabilities(c, rho);
  // The figure's line also passes through the samples inside the range (rho = 1 there), so that
  // a short-ranged kernel's peaks are not missed between two points.
  std::vector<double> lx(c.data(), c.data() + c.rows());
  for (int i = 0; i < model->samples(); ++i)
    if (model->controls()(i, 0) > lo && model->controls()(i, 0) < hi)
      lx.push_back(model->controls()(i, 0));
  std::sort(lx.begin(), lx.end());
  const Eigen::MatrixXd line_c = Eigen::Map<const Eigen::VectorXd>(lx.data(), static_cast<Eigen::Index>(lx.size()));
  Eigen::VectorXd line_rho(line_c.rows());
  syn.reliabilities(line_c, line_rho);
  Eigen::MatrixXd ce;
  Eigen::VectorXd err;
  if (error) {
    ce = along(error_resolution);
    TerminalProgress progress(quiet);
    err = control_accuracy(model, ce, Eigen::VectorXd::Zero(ce.rows()), {0.0}, progress).errors;
    if (levels.empty()) levels = eval::error_levels(err);
  }
  const std::string& name = model->axes()[0];
  if (csv) {
    std::printf("%s,rho\n", name.c_str());
    for (Eigen::Index k = 0; k < c.rows(); ++k) std::printf("%.9g,%.6f\n", c(k, 0), rho[k]);
    if (error) {
      std::printf("%s,error\n", name.c_str());
      for (Eigen::Index k = 0; k < ce.rows(); ++k) std::printf("%.9g,%.6g\n", ce(k, 0), err[k]);
    }
  }
  if (output.empty()) return;
  eval::MapFigureSettings fs;
  fs.label_samples = labels == "auto" ? -1 : (labels == "on" ? 1 : 0);
  if (error) {
    fs.overlay_levels = levels;
    fs.overlay_label = error_overlay_label(*model, levels, "dashed levels");
  }
  char what[160];
  std::snprintf(what, sizeof what, "%lld points along %s, rho from %.3f to %.3f",
                static_cast<long long>(c.rows()), name.c_str(), rho.minCoeff(), rho.maxCoeff());
  if (error) {
    const std::size_t n = std::strlen(what);
    std::snprintf(what + n, sizeof what - n, "; control error from %.3g to %.3g", err.minCoeff(),
                  err.maxCoeff());
  }
  save_figure(eval::map_line_figure(*model, line_c.col(0), line_rho,
                                    error ? Eigen::VectorXd(ce.col(0)) : Eigen::VectorXd(), err,
                                    fs),
              output, what);
}

void register_map(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "map",
      "Draw the reliability rho over a 2D slice of the control space (the paper's Fig. 8): where\n"
      "the model can be trusted (rho near 1, yellow) and where the samples say little (dark).\n"
      "The samples are the white dots; thin white lines are rho = 0.7, 0.8, 0.9. Axes beyond\n"
      "the two drawn are fixed (default: the middle of their bounds). rho is 1 at a sample and\n"
      "falls with the distance to the samples, as the model's per-pose variogram says.\n"
      "--error overlays dashed orange contours (thin to thick as the level rises) of the control\n"
      "error ||c - c_hat||: a motion is synthesized at each cell of a coarser grid\n"
      "(--error-resolution) and measured with the family's extractor (in the axes' units; a\n"
      "family with an explicit extractor has none).\n"
      "--expected-error draws the expected error instead of rho (docs/method.md \"Expected\n"
      "error\"): the control's with an extractor, else the pose's, in the clips' units; white\n"
      "lines at its 50th, 75th and 90th percentiles (two-axis maps). The control's is what gmi\n"
      "synth prints: each cell's motion is synthesized and its miss measured (a 200 x 200 map of\n"
      "the reaching family: about 6 s; --resolution 50 for a quick look).\n\n"
      "Examples:\n"
      "  gmi generate reach -q -o fam && gmi build fam/reach.toml -q -o reach.gmi\n"
      "  gmi map reach.gmi -o map.png\n"
      "  gmi map reach.gmi --expected-error -o expected.png\n"
      "  gmi map reach.gmi --error -o map-error.png\n"
      "  gmi map reach.gmi --error --error-levels 2,4,8 --error-resolution 40 -o map-error.png\n"
      "  gmi map reach.gmi --axes height,turn --resolution 100 -o map.svg\n"
      "  gmi map reach.gmi --resolution 50 --csv > map.csv\n"
      "  gmi map model3d.gmi --axes 0,1 --fix 2=0.5 -o slice.png\n"
      "A one-axis model's map is a line: rho along its axis (--resolution points), the samples\n"
      "on it, and with --error the control error along the axis in a panel below:\n"
      "  gmi map speed.gmi -o speed-map.png");
  auto model_path = std::make_shared<std::string>();
  auto axes = std::make_shared<std::string>("0,1");
  auto fix = std::make_shared<std::vector<std::string>>();
  auto resolution = std::make_shared<int>(200);
  auto output = std::make_shared<std::string>();
  auto csv = std::make_shared<bool>(false);
  auto xrange = std::make_shared<std::string>();
  auto yrange = std::make_shared<std::string>();
  auto labels = std::make_shared<std::string>("auto");
  auto error = std::make_shared<bool>(false);
  auto error_resolution = std::make_shared<int>(25);
  auto error_levels = std::make_shared<std::string>();
  auto quiet = std::make_shared<bool>(false);
  cmd->add_option("MODEL", *model_path, "model file from 'gmi build'")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_flag("--error", *error,
                "overlay contours of the control error (one synthesis per cell of a coarser grid)");
  cmd->add_option("--error-resolution", *error_resolution,
                  "cells along each axis of the --error grid")
      ->capture_default_str()
      ->check(CLI::Range(2, 200));
  cmd->add_option("--error-levels", *error_levels,
                  "contour levels of --error in the axes' units, e.g. 2,4,8 (default: the error's "
                  "50th, 75th and 90th percentiles, two significant digits)");
  cmd->add_flag("-q,--quiet", *quiet, "no progress output (--error)");
  auto expected = std::make_shared<bool>(false);
  cmd->add_flag("--expected-error", *expected,
                "draw the expected error (in the clips' units) instead of rho");
  auto* axes_option =
      cmd->add_option("--axes", *axes,
                      "the two axes drawn, x then y: indices or names (a one-axis model: its "
                      "axis, drawn as a line)")
          ->capture_default_str();
  cmd->add_option("--fix", *fix,
                  "AXIS=VALUE: hold another axis at VALUE (axes' units); repeat for each axis")
      ->take_all();
  cmd->add_option("--resolution", *resolution, "cells along each axis")
      ->capture_default_str()
      ->check(CLI::Range(2, 2000));
  cmd->add_option(
      "--x-range", *xrange,
      "LO,HI of the x axis (default: the samples' bounds and 4% of their range beyond)");
  cmd->add_option("--y-range", *yrange, "LO,HI of the y axis (default: as for x)");
  cmd->add_option("--labels", *labels,
                  "name the samples' dots: auto (up to 40 samples with short names), on, off")
      ->check(CLI::IsMember({"auto", "on", "off"}))
      ->capture_default_str();
  cmd->add_option("-o,--output", *output, "figure to write: .png or .svg (atomically)");
  cmd->add_flag("--csv", *csv,
                "print the grid as CSV on stdout: x,y,rho (one row per cell); with --error, the "
                "error grid after it: x,y,error");
  cmd->callback([=] {
    if (output->empty() && !*csv) fail("gmi map", "nothing to write", "pass -o MAP.png or --csv");
    if (!*error && !error_levels->empty())
      fail("--error-levels", "given without --error", "add --error");
    check_figure_path(*output, {*model_path});
    std::vector<double> levels;
    if (!error_levels->empty()) {
      const Eigen::VectorXd v = parse_vector(*error_levels, "--error-levels");
      for (Eigen::Index k = 0; k < v.size(); ++k) {
        if (!(v[k] > 0) || (k > 0 && !(v[k] > v[k - 1])))
          fail("--error-levels", "'" + *error_levels + "' is not ascending and positive",
               "e.g. --error-levels 2,4,8");
        levels.push_back(v[k]);
      }
    }
    std::shared_ptr<const Model> model = Model::load(*model_path);
    if (*error && model->extractor().kind == ExtractorKind::Explicit)
      fail("--error", "the model's extractor is explicit: no control error to measure",
           "give the family an extractor (docs/manifest-reference.toml), or drop --error");
    if (model->dimension() == 1 && *expected)
      fail("--expected-error", "draws two-axis maps; this model has one axis");
    if (model->dimension() == 1) {
      map_one_axis(model, axes_option->count() > 0 ? *axes : std::string(), !fix->empty(),
                   *yrange, *xrange, *resolution, *error, *error_resolution, levels, *labels,
                   *csv, *output, *quiet);
      return;
    }
    interp::GridSpec spec;
    const Eigen::VectorXd none;
    {
      const auto comma = axes->find(',');
      if (comma == std::string::npos)
        fail("--axes", "'" + *axes + "' names one axis", "give two, like --axes 0,1");
      spec.axis_x = parse_axis(*model, axes->substr(0, comma), "--axes");
      spec.axis_y = parse_axis(*model, axes->substr(comma + 1), "--axes");
    }
    if (!fix->empty()) {
      spec.fixed = 0.5 * (model->lower() + model->upper());
      for (const std::string& f : *fix) {
        const auto eq = f.find('=');
        if (eq == std::string::npos)
          fail("--fix", "'" + f + "' is not AXIS=VALUE", "e.g. --fix 2=0.5");
        const int a = parse_axis(*model, f.substr(0, eq), "--fix");
        if (a == spec.axis_x || a == spec.axis_y)
          fail("--fix", "axis '" + model->axes()[a] + "' is drawn; fix another axis");
        const Eigen::VectorXd v = parse_vector(f.substr(eq + 1), "--fix " + f.substr(0, eq));
        if (v.size() != 1) fail("--fix", "'" + f + "' needs one value");
        spec.fixed[a] = v[0];
      }
    }
    auto range = [](const std::string& text, const char* what, double& lo, double& hi) {
      if (text.empty()) return;
      const Eigen::VectorXd v = parse_vector(text, what);
      if (v.size() != 2 || !(v[0] < v[1]))
        fail(what, "needs LO,HI with LO < HI, got '" + text + "'");
      if (!std::isfinite(v[1] - v[0]))
        fail(what, "'" + text + "' is too wide: HI - LO overflows",
             "give a range narrower than 1.7e308");
      lo = v[0];
      hi = v[1];
    };
    // Default: the samples' bounds and 4% beyond, so the samples on the bounds show whole.
    auto pad = [&](int a, double& lo, double& hi) {
      const double r = model->upper()[a] - model->lower()[a];
      lo = model->lower()[a] - 0.04 * r;
      hi = model->upper()[a] + 0.04 * r;
    };
    pad(spec.axis_x, spec.x_min, spec.x_max);
    pad(spec.axis_y, spec.y_min, spec.y_max);
    range(*xrange, "--x-range", spec.x_min, spec.x_max);
    range(*yrange, "--y-range", spec.y_min, spec.y_max);
    spec.nx = spec.ny = *resolution;
    auto grid = interp::reliability_grid(*model, spec);
    eval::MapFigureSettings fs;
    const std::string value = *expected ? expected_error_map(model, grid, fs) : "rho";
    std::optional<eval::ErrorGrid> errors;
    if (*error) {
      interp::GridSpec es = grid.spec;
      es.nx = es.ny = *error_resolution;
      TerminalProgress progress(*quiet);
      errors = eval::control_error_grid(model, es, progress);
      if (levels.empty()) levels = eval::error_levels(errors->error);
    }
    if (*csv) {
      std::printf("%s,%s,%s\n", model->axes()[spec.axis_x].c_str(),
                  model->axes()[spec.axis_y].c_str(), value.c_str());
      for (int j = 0; j < spec.ny; ++j)
        for (int i = 0; i < spec.nx; ++i)
          std::printf("%.9g,%.9g,%.6f\n", grid.xs[i], grid.ys[j], grid.rho(j, i));
      if (errors) {
        std::printf("%s,%s,error\n", model->axes()[spec.axis_x].c_str(),
                    model->axes()[spec.axis_y].c_str());
        for (Eigen::Index j = 0; j < errors->ys.size(); ++j)
          for (Eigen::Index i = 0; i < errors->xs.size(); ++i)
            std::printf("%.9g,%.9g,%.6g\n", errors->xs[i], errors->ys[j], errors->error(j, i));
      }
    }
    fs.label_samples = *labels == "auto" ? -1 : (*labels == "on" ? 1 : 0);
    if (errors) {
      fs.overlay = errors->error;
      fs.overlay_levels = levels;
      fs.overlay_label = error_overlay_label(*model, levels, "orange, thin to thick");
    }
    if (!output->empty()) {
      char what[160];
      std::snprintf(what, sizeof what, "%d x %d cells, %s from %.3f to %.3f", spec.nx, spec.ny,
                    value.c_str(), grid.rho.minCoeff(), grid.rho.maxCoeff());
      if (errors) {
        const std::size_t n = std::strlen(what);
        std::snprintf(what + n, sizeof what - n, "; control error from %.3g to %.3g",
                      errors->error.minCoeff(), errors->error.maxCoeff());
      }
      save_figure(eval::map_figure(*model, grid, fs), *output, what);
    }
  });
}

// The manifest a model was built from: --manifest when given (compared with the embedded text: a
// warning when they differ), else the embedded text, whose relative clip paths resolve against
// the folder the manifest was in when the model was built (Model::manifest_path; messages name
// that file). A model of format 4 records no folder: its relative paths resolve against the
// current folder.
Manifest manifest_of(const Model& model, const std::string& manifest_path) {
  if (!manifest_path.empty()) {
    Manifest m = load_manifest(manifest_path);
    if (m.text != model.manifest_text())
      std::fprintf(stderr,
                   "warning: %s differs from the manifest embedded in the model; the pair cloud "
                   "is measured on its clips\n",
                   manifest_path.c_str());
    return m;
  }
  return parse_manifest(model.manifest_text(), model.manifest_path());
}

namespace variogram_cmd {

// gmi variogram's options.
struct Options {
  std::string model_path, manifest, output;
  int frame = -1;
  bool over_time = false, csv = false, as_json = false, quiet = false;
};

// --over-time's numbers: the fitted theta against the frame.
void print_series(const Model& model, const interp::KernelSeries& s, const Options& o) {
  if (o.csv) {
    std::printf("frame,theta0,theta1,theta2,p,sill\n");
    for (int t = 0; t < model.frames(); ++t)
      std::printf("%d,%.9g,%.9g,%.9g,%g,%.9g\n", t, s.theta0[t], s.theta1[t], s.theta2[t], s.p[t],
                  s.sill[t]);
  } else if (o.as_json) {
    json j;
    j["family"] = s.family;
    for (int t = 0; t < model.frames(); ++t)
      j["frames"].push_back({{"frame", t},
                             {"theta0", s.theta0[t]},
                             {"theta1", s.theta1[t]},
                             {"theta2", s.theta2[t]},
                             {"p", s.p[t]},
                             {"sill", s.sill[t]}});
    std::cout << j.dump(2) << "\n";
  }
}

// --frame's numbers: the pairs, the bins and what the kernel was fitted to.
void print_frame(const Model& model, const interp::FrameVariogram& v, const Options& o) {
  if (o.csv) {
    std::printf("kind,i,j,h,gamma,count\n");
    for (Eigen::Index k = 0; k < v.pair_h.size(); ++k)
      std::printf("pair,%s,%s,%.9g,%.9g,\n", model.sample_names()[v.pair_i[k]].c_str(),
                  model.sample_names()[v.pair_j[k]].c_str(), v.pair_h[k], v.pair_gamma[k]);
    for (Eigen::Index b = 0; b < v.bin_center.size(); ++b)
      std::printf("bin,,,%.9g,%.9g,%g\n", v.bin_center[b], v.bin_gamma[b], v.bin_count[b]);
    for (Eigen::Index b = 0; b < v.bin_center.size(); ++b)
      std::printf("fitted_to,,,%.9g,%.9g,%g\n", v.bin_center[b], v.fitted_to[b], v.bin_count[b]);
  } else if (o.as_json) {
    json j;
    j["frame"] = v.frame;
    j["pairwise"] = v.pairwise;
    j["h_max"] = v.h_max;
    j["model"] = {{"name", v.fitted.name()},
                  {"theta0", v.fitted.theta0},
                  {"theta1", v.fitted.theta1},
                  {"theta2", v.fitted.theta2}};
    for (Eigen::Index b = 0; b < v.bin_center.size(); ++b)
      j["bins"].push_back({{"h", v.bin_center[b]},
                           {"count", v.bin_count[b]},
                           {"gamma", v.bin_gamma[b]},
                           {"fitted_to", v.fitted_to[b]}});
    for (Eigen::Index k = 0; k < v.pair_h.size(); ++k)
      j["pairs"].push_back({{"i", model.sample_names()[v.pair_i[k]]},
                            {"j", model.sample_names()[v.pair_j[k]]},
                            {"h", v.pair_h[k]},
                            {"gamma", v.pair_gamma[k]}});
    std::cout << j.dump(2) << "\n";
  }
}

void run(const Options& o) {
  if (o.frame < 0 && !o.over_time)
    fail("gmi variogram", "choose what to draw", "pass --frame F or --over-time");
  if (o.output.empty() && !o.csv && !o.as_json)
    fail("gmi variogram", "nothing to write", "pass -o FIGURE.png, --csv or --json");
  if (o.csv && o.as_json) fail("gmi variogram", "--csv and --json: choose one");
  std::vector<std::filesystem::path> inputs{o.model_path};
  if (!o.manifest.empty()) inputs.push_back(o.manifest);
  check_figure_path(o.output, inputs);
  auto model = Model::load(o.model_path);
  if (o.over_time) {
    const auto s = interp::kernel_series(*model);
    print_series(*model, s, o);
    save_figure(eval::kernel_series_figure(*model, s), o.output,
                std::to_string(model->frames()) + " frames");
    return;
  }
  interp::check_frame(*model, o.frame);
  TerminalProgress progress(o.quiet);
  const Manifest m = manifest_of(*model, o.manifest);
  const SampleSet samples = prepare_samples(m, progress);
  const auto v = interp::frame_variogram(samples, *model, o.frame);
  print_frame(*model, v, o);
  save_figure(eval::variogram_figure(*model, v), o.output,
              std::to_string(v.pair_h.size()) + " pairs at frame " + std::to_string(v.frame));
}

}  // namespace variogram_cmd

void register_variogram(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "variogram",
      "Draw a model's reliability (per-pose) kernel. With --frame: one aligned frame's\n"
      "experimental variogram, every pair of samples as a grey dot (half the squared difference\n"
      "of their trend residuals against their distance in the control space), the bin estimates,\n"
      "and the fitted curve (the paper's Fig. 3); the pairs are measured again on the clips, so\n"
      "the manifest's clips must be readable (--manifest MANIFEST, or the paths embedded in the\n"
      "model: relative ones resolve against the manifest's folder when the model was built).\n"
      "With --over-time: the fitted theta (sill, nugget, range,\n"
      "exponent) against the frame (the paper's Fig. 10), from the model alone.\n\n"
      "Examples:\n"
      "  gmi generate reach -q -o fam && gmi build fam/reach.toml -q -o reach.gmi\n"
      "  gmi variogram reach.gmi --manifest fam/reach.toml --frame 40 -o v40.png\n"
      "  gmi variogram reach.gmi --frame 40 -o v40.png\n"
      "  gmi variogram reach.gmi --over-time -o theta.png\n"
      "  gmi variogram reach.gmi --over-time --csv > theta.csv\n"
      "  gmi variogram reach.gmi --manifest fam/reach.toml --frame 40 --json");
  auto v = std::make_shared<variogram_cmd::Options>();
  cmd->add_option("MODEL", v->model_path, "model file from 'gmi build'")
      ->required()
      ->check(CLI::ExistingFile);
  auto* f = cmd->add_option("--frame", v->frame, "aligned frame of the experimental variogram");
  auto* o = cmd->add_flag("--over-time", v->over_time, "theta against the frame instead");
  f->excludes(o);
  cmd->add_option("--manifest", v->manifest, "the model's manifest (its clips give the pairs)")
      ->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", v->output, "figure to write: .png or .svg (atomically)");
  cmd->add_flag("--csv", v->csv, "numbers as CSV on stdout");
  cmd->add_flag("--json", v->as_json, "numbers as JSON on stdout");
  cmd->add_flag("-q,--quiet", v->quiet, "no progress output");
  cmd->callback([v] { variogram_cmd::run(*v); });
}

// gmi reduce --max-error's extra column of a step ("" without --max-error).
std::string expected_column(const eval::ReductionStep& step, const eval::ReductionSettings& rs,
                            const char* format) {
  if (!(rs.max_error > 0)) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, format, step.expected_error);
  return buf;
}

void register_reduce(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "reduce",
      "Greedy sample reduction (the paper's section 4.4): leave each sample out in turn, measure\n"
      "the reliability rho at its own control vector with the others, drop the sample with the\n"
      "highest rho (the one the others predict best), and repeat until that highest rho falls\n"
      "below --tau; never fewer than D + 2 samples. Prints each step, writes the manifest of the\n"
      "kept clips, and compares the pose error at the removed samples of the full set (each\n"
      "left out alone) with the reduced set's (pose error: mean position error of the body\n"
      "joints against the captured clip, both in their facing frame, resampled to its length,\n"
      "body-root floor position removed; file units, as gmi eval and gmi demo --walk). Builds\n"
      "about N^2 / 2 models: minutes for 69.\n"
      "With --max-error E, in the clips' units instead: drop the sample whose expected pose error\n"
      "at its own control (of the model without it; docs/method.md \"Expected error\") is lowest,\n"
      "while that stays at or below E.\n\n"
      "Examples:\n"
      "  gmi generate reach -q --samples 16 -o fam\n"
      "  gmi reduce fam/reach.toml --tau 0.85 -o fam/reduced.toml\n"
      "  gmi reduce fam/reach.toml --max-error 5 -o fam/reduced.toml\n"
      "  gmi reduce fam/reach.toml --tau 0.8 -o fam/reduced.toml --csv");
  auto manifest = std::make_shared<std::string>();
  auto tau = std::make_shared<double>(0.85);
  auto output = std::make_shared<std::string>();
  auto csv = std::make_shared<bool>(false);
  auto quiet = std::make_shared<bool>(false);
  cmd->add_option("MANIFEST", *manifest, "manifest (TOML) of the family")
      ->required()
      ->check(CLI::ExistingFile);
  auto* tau_option =
      cmd->add_option("--tau", *tau, "stop when the best candidate's rho is below tau, in (0, 1]")
          ->capture_default_str();
  auto max_error = std::make_shared<double>(0);
  cmd->add_option("--max-error", *max_error,
                  "reduce by the expected pose error instead: stop when the best candidate's is "
                  "above E (file units, > 0)")
      ->check(finite_number())
      ->check(CLI::Validator(
          [](std::string& v) {
            return std::strtod(v.c_str(), nullptr) > 0
                       ? std::string()
                       : "expected an error > 0 in the clips' units, got '" + v + "'";
          },
          "E"))
      ->excludes(tau_option);
  cmd->add_option("-o,--output", *output, "reduced manifest to write (atomically)")->required();
  cmd->add_flag("--csv", *csv,
                "the steps as CSV on stdout: step,removed,rho,remaining,full_pose_error,"
                "reduced_pose_error");
  cmd->add_flag("-q,--quiet", *quiet, "no progress output");
  cmd->callback([=] {
    eval::ReductionSettings rs;
    rs.tau = *tau;
    rs.max_error = *max_error;
    rs.validate();
    Manifest m = load_manifest(*manifest);
    std::vector<std::filesystem::path> inputs{*manifest};
    for (const auto& c : m.clips) inputs.push_back(c.file);
    check_output_is_not_input(*output, inputs);
    TerminalProgress progress(*quiet);
    const SampleSet samples = prepare_samples(m, progress);
    const auto r = eval::greedy_reduction(samples, BuildSettings::from(m), rs, progress);
    if (*csv) {
      std::printf("step,removed,rho,remaining,full_pose_error,reduced_pose_error%s\n",
                  rs.max_error > 0 ? ",expected_pose_error" : "");
      for (std::size_t k = 0; k < r.steps.size(); ++k)
        std::printf("%zu,%s,%.6f,%d,%.6g,%.6g%s\n", k + 1, r.steps[k].name.c_str(), r.steps[k].rho,
                    r.steps[k].remaining, r.full_error[k], r.reduced_error[k],
                    expected_column(r.steps[k], rs, ",%.6g").c_str());
    } else {
      std::printf("%4s  %-36s %8s %9s %16s %18s%s\n", "step", "removed", "rho", "remaining",
                  "pose error full", "pose error reduced",
                  rs.max_error > 0 ? "   expected error" : "");
      for (std::size_t k = 0; k < r.steps.size(); ++k)
        std::printf("%4zu  %-36s %8.4f %9d %16.4g %18.4g%s\n", k + 1, r.steps[k].name.c_str(),
                    r.steps[k].rho, r.steps[k].remaining, r.full_error[k], r.reduced_error[k],
                    expected_column(r.steps[k], rs, " %16.4g").c_str());
      if (r.stopped_at_minimum)
        std::printf("stopped: D + 2 = %zu samples remain\n", r.kept.size());
      else if (rs.max_error > 0)
        std::printf("stopped: the best remaining candidate's expected pose error %.4g > %g\n",
                    r.stopped_at_error, rs.max_error);
      else
        std::printf("stopped: the best remaining candidate has rho = %.4f < tau = %g\n",
                    r.stopped_at_rho, *tau);
      std::printf("kept %zu of %d samples (p = %s)\n", r.kept.size(), samples.size(),
                  r.p.name().c_str());
      if (!r.steps.empty())
        std::printf(
            "pose error at the %zu removed samples (file units, mean): full set %.4g, reduced "
            "set %.4g (%.2fx)\n",
            r.steps.size(), r.mean_full_error, r.mean_reduced_error,
            r.mean_full_error > 0 ? r.mean_reduced_error / r.mean_full_error : 0.0);
    }
    // The reduced manifest: the same settings, only the kept clips, written beside -o.
    Manifest out = m;
    out.clips.clear();
    for (int k : r.kept)  // every take of a kept sample (repeated takes are one sample)
      for (const std::string& name : samples.takes[static_cast<std::size_t>(k)])
        for (const auto& c : m.clips)
          if (c.name == name) out.clips.push_back(c);
    out.path = std::filesystem::absolute(*output);
    char comment[200];
    std::snprintf(comment, sizeof comment, "%zu of the %zu clips of %s kept by gmi reduce --tau %g",
                  out.clips.size(), m.clips.size(),
                  std::filesystem::path(*manifest).filename().c_str(), *tau);
    write_manifest(out, comment);
    std::fprintf(stderr, "wrote %s: %zu clips\n", output->c_str(), out.clips.size());
  });
}

void register_suggest(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "suggest",
      "Where to capture next: control vectors near the samples, best first. Candidates lie in\n"
      "the samples' convex hull grown by the separation (every face pushed out by it: a corner of\n"
      "the bounds box that no sample came near is left out), each at least --separation from\n"
      "every sample and from the others (default: half the samples' mean nearest-neighbour\n"
      "distance, in normalized units). When the criterion gives several candidates the best\n"
      "score, a note says so and they come farthest from the samples first. Each candidate of a 24^D\n"
      "grid (1024 uniform points when larger) is scored by what one more sample there would do\n"
      "over a 20^D grid of the bounds (the same cap), with the model's kernels held fixed (the\n"
      "kriging variance's own drop, nu -> nu_after):\n"
      "  control-error (default): the lowest predicted RMS control error, the root of the mean\n"
      "    of e^2 nu_after / nu, e = |c - c_hat| of the motion synthesized at c, measured with the\n"
      "    family's extractor (the map of 'gmi map --error'); an explicit extractor cannot measure\n"
      "    e and uses expected-error;\n"
      "  expected-error: the variance weighted by the samples' standardized leave-one-out\n"
      "    kriging residuals (of their pose vectors, in closed form), spread by the kriging weights;\n"
      "  integrated-variance: the lowest mean nu after; min-after: the highest lowest rho after\n"
      "    (ties within 1e-3 to the higher mean); mean-after: the highest mean rho after;\n"
      "  maximin: the farthest from every sample; lowest: the lowest rho now (candidates:\n"
      "    --resolution per axis).\n"
      "On the demo's reaching family only control-error lowered the rebuilt model's control RMSE\n"
      "more than a capture at a random point (on 21 of seeds 1-24; its rebuilt lowest rho is\n"
      "within the noise of random's: docs/method.md 8). The columns are the predictions\n"
      "with the kernels held ('error after': the predicted RMS control error over the bounds,\n"
      "the axes' units, nan for an explicit extractor); a rebuilt model refits its variogram,\n"
      "so its rho will differ.\n\n"
      "Examples:\n"
      "  gmi generate reach -q -o fam && gmi build fam/reach.toml -q -o reach.gmi\n"
      "  gmi suggest reach.gmi --count 5\n"
      "  gmi suggest reach.gmi --count 3 --criterion min-after --json\n"
      "  gmi suggest reach.gmi --criterion lowest --resolution 100 --csv\n"
      "error-after ranks by the expected error in the clips' units (docs/method.md \"Expected\n"
      "error\"): the lowest mean expected error over the bounds once a sample is added there\n"
      "(the control's with an extractor, else the pose's; column 'expected after'):\n"
      "  gmi suggest reach.gmi --criterion error-after --count 3");
  auto model_path = std::make_shared<std::string>();
  auto count = std::make_shared<int>(5);
  auto separation = std::make_shared<double>(0);
  auto resolution = std::make_shared<int>(60);
  auto csv = std::make_shared<bool>(false);
  auto as_json = std::make_shared<bool>(false);
  auto criterion = std::make_shared<std::string>("control-error");
  cmd->add_option("MODEL", *model_path, "model file from 'gmi build'")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--count", *count, "suggestions, 1 to 1000")->capture_default_str();
  cmd->add_option("--criterion", *criterion,
                  "control-error, expected-error, integrated-variance, min-after, mean-after, "
                  "maximin, lowest or error-after (see above)")
      ->check(CLI::IsMember({"control-error", "expected-error", "integrated-variance", "min-after",
                             "mean-after", "maximin", "lowest", "error-after"}))
      ->capture_default_str();
  cmd->add_option("--separation", *separation,
                  "smallest distance between suggestions and samples, normalized control units "
                  "(0 = half the samples' mean nearest-neighbour distance)")
      ->capture_default_str();
  cmd->add_option("--resolution", *resolution,
                  "--criterion lowest: candidate grid points per axis (D <= 3)")
      ->capture_default_str();
  cmd->add_flag("--csv", *csv,
                "CSV on stdout: rank,<axes>,rho,min_after,mean_after,nu_after,error_after,loo_after,"
                "distance");
  cmd->add_flag("--json", *as_json, "JSON on stdout");
  cmd->callback([=] {
    auto model = Model::load(*model_path);
    eval::SuggestSettings ss;
    ss.count = *count;
    ss.separation = *separation;
    ss.resolution = *resolution;
    ss.criterion = eval::parse_criterion(*criterion);
    const bool after = ss.criterion != eval::SuggestCriterion::Lowest;
    const eval::SuggestResult result = eval::suggest(*model, ss);
    const auto& list = result.suggestions;
    const int D = model->dimension();
    // A ranking that cannot separate its candidates says so (stderr, so that --csv and --json
    // stay parseable; in JSON too).
    std::string tie_note;
    if (result.tied > 1) {
      char b[400];
      if (result.tied == result.candidates)
        std::snprintf(b, sizeof b,
                      "the criterion %s gives all %d candidates the same score: it cannot "
                      "separate them (the order is the farthest from the samples first)",
                      criterion->c_str(), result.candidates);
      else
        std::snprintf(b, sizeof b,
                      "%d of the %d candidates tie for the best %s score: the ranking cannot "
                      "separate them (among them, the farthest from the samples first)",
                      result.tied, result.candidates, criterion->c_str());
      tie_note = b;
      std::fprintf(stderr, "note: %s\n", tie_note.c_str());
    }
    if (result.min_after_flat && result.candidates > 1) {
      char b[300];
      std::snprintf(b, sizeof b,
                    "no candidate raises the lowest rho after above another's (%.4f for all %d): "
                    "min-after cannot separate them and ranks by the mean rho after",
                    list.empty() ? 0.0 : list[0].min_after, result.candidates);
      tie_note += (tie_note.empty() ? "" : "; ") + std::string(b);
      std::fprintf(stderr, "note: %s\n", b);
    }
    if (!result.hull)
      std::fprintf(stderr,
                   "note: the samples span fewer than %d dimensions: candidates cover the bounds\n",
                   D);
    if (*as_json) {
      json j = json::array();
      for (const auto& s : list) {
        json e;
        for (int d = 0; d < D; ++d) e["control"].push_back(s.control[d]);
        e["rho"] = s.rho;
        if (after) {
          e["min_after"] = s.min_after;
          e["mean_after"] = s.mean_after;
          e["nu_after"] = s.nu_after;
          if (std::isfinite(s.error_after)) e["error_after"] = s.error_after;
          e["loo_after"] = s.loo_after;
          if (std::isfinite(s.expected_after)) e["expected_after"] = s.expected_after;
          e["distance"] = s.distance;
        }
        j.push_back(e);
      }
      json top{{"axes", model->axes()}, {"criterion", *criterion}, {"suggestions", j}};
      top["candidates"] = result.candidates;
      top["outside_hull"] = result.outside_hull;
      top["tied"] = result.tied;
      if (!tie_note.empty()) top["note"] = tie_note;
      std::cout << top.dump(2) << "\n";
      return;
    }
    if (*csv) {
      std::printf("rank");
      for (int d = 0; d < D; ++d) std::printf(",%s", model->axes()[d].c_str());
      const bool by_expected = ss.criterion == eval::SuggestCriterion::ErrorAfter;
      std::printf(after ? ",rho,min_after,mean_after,nu_after,error_after,loo_after,distance%s\n"
                        : ",rho\n",
                  by_expected ? ",expected_after" : "");
      for (std::size_t k = 0; k < list.size(); ++k) {
        std::printf("%zu", k + 1);
        for (int d = 0; d < D; ++d) std::printf(",%.6g", list[k].control[d]);
        std::printf(",%.6f", list[k].rho);
        if (after)
          std::printf(",%.6f,%.6f,%.6g,%.6g,%.6g,%.6g", list[k].min_after, list[k].mean_after,
                      list[k].nu_after, list[k].error_after, list[k].loo_after, list[k].distance);
        if (by_expected) std::printf(",%.6g", list[k].expected_after);
        std::printf("\n");
      }
      return;
    }
    std::printf("%4s", "rank");
    for (int d = 0; d < D; ++d) std::printf(" %12s", eval::axis_label(*model, d).c_str());
    const bool by_expected = ss.criterion == eval::SuggestCriterion::ErrorAfter;
    std::printf(after ? " %8s %10s %10s %11s%s\n" : " %8s\n", "rho", "min after", "mean after",
                "error after", by_expected ? " expected after" : "");
    for (std::size_t k = 0; k < list.size(); ++k) {
      std::printf("%4zu", k + 1);
      for (int d = 0; d < D; ++d) std::printf(" %12.4g", list[k].control[d]);
      std::printf(" %8.4f", list[k].rho);
      if (after)
        std::printf(" %10.4f %10.4f %11.4g", list[k].min_after, list[k].mean_after,
                    list[k].error_after);
      if (by_expected) std::printf(" %14.4g", list[k].expected_after);
      std::printf("\n");
    }
    if (static_cast<int>(list.size()) < *count)
      std::printf("(only %zu candidates are far enough from the samples and each other)\n",
                  list.size());
    std::printf("(%d candidates near the samples' hull; %d grid points beyond it left out)\n",
                result.candidates, result.outside_hull);
  });
}

void register_eval(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "eval",
      "Evaluate a model on your own family. Control accuracy (the paper's Table 1): synthesize\n"
      "--samples random control vectors inside the bounds, measure what each motion achieves with\n"
      "the family's extractor, and tabulate MAX / RMSE of ||c - c_hat|| within rho >= 0.9, 0.8,\n"
      "0.7 and over all, with Pearson's correlation of the error with rho. Given a MANIFEST, also\n"
      "leave-one-out: each sample left out in turn, the model of the others synthesized at its\n"
      "control vector, and its pose error against the captured clip, mean and per frame (the\n"
      "paper's Fig. 6 curves; the numbers of gmi demo --walk).\n"
      "  pose error: mean position error of the body joints (the body root and below), both\n"
      "    motions in their own facing frame, the synthesized one resampled uniformly to the\n"
      "    captured length, each frame's body-root floor position removed (file units);\n"
      "  control error: ||c - c_hat||, c_hat measured with the family's extractor (axes' units).\n"
      "With a MANIFEST it also says how well the expected error (gmi synth's, docs/method.md\n"
      "\"Expected error\") of each left-out model predicts the errors measured: Spearman, and the\n"
      "share of them inside its 80% intervals, beside rho's Spearman.\n"
      "--plots DIR writes error-vs-rho.png (and loo.png).\n"
      "--compare builds every other mode and baseline (per-pose, per-element, rbf, trend,\n"
      "blend-space) from the same aligned samples and tabulates them at the same targets, rho\n"
      "from the first row's model (the manifest's mode): gmi demo's reaching table for your family.\n"
      "Given a MODEL, --compare rebuilds every mode from its embedded manifest (its clips must be\n"
      "readable: relative paths resolve against the manifest's folder when the model was built,\n"
      "recorded in the model). With --csv, --compare prints\n"
      "the table as CSV (mode,rho_min,n,max,rmse,build_ms_per_frame,synth_us_per_frame,\n"
      "pearson_error_rho,p) instead of the targets.\n\n"
      "Examples:\n"
      "  gmi generate reach -q -o fam && gmi build fam/reach.toml -q -o reach.gmi\n"
      "  gmi eval reach.gmi --samples 200\n"
      "  gmi eval fam/reach.toml --samples 200 --plots fam/eval\n"
      "  gmi eval fam/reach.toml --samples 200 --compare\n"
      "  gmi eval reach.gmi --samples 100 --csv > targets.csv");
  auto input = std::make_shared<std::string>();
  auto count = std::make_shared<int>(500);
  auto seed = std::make_shared<std::uint64_t>(1);
  auto plots = std::make_shared<std::string>();
  auto csv = std::make_shared<bool>(false);
  auto quiet = std::make_shared<bool>(false);
  auto compare = std::make_shared<bool>(false);
  cmd->add_flag("--compare", *compare,
                "also every other mode and baseline, built from the same manifest");
  cmd->add_option("INPUT", *input, "model file (.gmi) or manifest (.toml)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--samples", *count, "random control vectors S")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--seed", *seed, "seed of the random control vectors")
      ->check(seed_check())
      ->capture_default_str();
  cmd->add_option("--plots", *plots, "folder for the figures (created)");
  cmd->add_flag("--csv", *csv, "per target CSV on stdout: <axes>,<achieved axes>,error,rho");
  cmd->add_flag("-q,--quiet", *quiet, "no progress output");
  cmd->callback([=] {
    TerminalProgress progress(*quiet || *csv);
    const bool is_manifest = std::filesystem::path(*input).extension() == ".toml";
    std::shared_ptr<const Model> model;
    std::optional<SampleSet> samples;
    std::optional<Manifest> manifest;
    if (is_manifest) {
      manifest = load_manifest(*input);
      samples = prepare_samples(*manifest, progress);
      if (!*compare) model = build_model(*samples, BuildSettings::from(*manifest), progress);
    } else {
      model = Model::load(*input);
      if (*compare) {
        if (model->extractor().kind == ExtractorKind::Explicit)
          fail(*input, "its extractor is explicit: the modes cannot be compared",
               "give the family an extractor (docs/manifest-reference.toml)");
        manifest = manifest_of(*model, "");
        samples = prepare_samples(*manifest, progress);
      }
    }
    const std::vector<double> thresholds{0.9, 0.8, 0.7, 0.0};
    std::optional<eval::Comparison> cmp;
    if (*compare) {
      eval::CompareSettings cs;
      cs.evaluations = *count;
      cs.seed = *seed;
      cs.thresholds = thresholds;
      cmp = eval::compare_modes(*manifest, *samples, cs, progress);
      model = cmp->models[0];
      if (*csv) {
        std::printf("%s", eval::comparison_table_csv(cmp->rows).c_str());
      } else {
        std::printf(
            "control accuracy of every mode built from '%s' (N = %d) at %d random targets, rho "
            "from the %s model:\n%s\n%s",
            model->name().c_str(), model->samples(), *count,
            std::string(to_string(model->mode())).c_str(),
            eval::comparison_table_md(cmp->rows).c_str(),
            eval::comparison_notes_md(cmp->rows).c_str());
      }
    }
    const int D = model->dimension();
    if (cmp) {
      if (!plots->empty())
        save_figure(eval::error_vs_rho_figure(
                        cmp->rho, cmp->rows[0].accuracy.errors,
                        "Control error against reliability ('" + model->name() + "', " +
                            std::string(to_string(model->mode())) + ", " +
                            std::to_string(*count) + " targets)",
                        ""),
                    (std::filesystem::path(*plots) / "error-vs-rho.png").string(),
                    std::to_string(*count) + " targets");
    } else if (model->extractor().kind != ExtractorKind::Explicit) {
      const Eigen::MatrixXd c = uniform_controls(*model, *count, *seed);
      Eigen::VectorXd rho(c.rows());
      Synthesizer(model).reliabilities(c, rho);
      const auto acc = control_accuracy(model, c, rho, thresholds, progress);
      if (*csv) {
        for (int d = 0; d < D; ++d) std::printf("%s,", model->axes()[d].c_str());
        for (int d = 0; d < D; ++d) std::printf("%s_achieved,", model->axes()[d].c_str());
        std::printf("error,rho\n");
        for (Eigen::Index k = 0; k < c.rows(); ++k) {
          for (int d = 0; d < D; ++d) std::printf("%.6g,", c(k, d));
          for (int d = 0; d < D; ++d) std::printf("%.6g,", acc.achieved(k, d));
          std::printf("%.6g,%.6f\n", acc.errors[k], rho[k]);
        }
      } else {
        std::printf("control accuracy of '%s' (%s, N = %d) at %d random targets:\n",
                    model->name().c_str(), std::string(to_string(model->mode())).c_str(),
                    model->samples(), *count);
        std::printf("| region | targets | MAX | RMSE |\n|---|---|---|---|\n");
        for (const auto& r : acc.regions)
          std::printf("| %s | %d | %.2f | %.2f |\n",
                      r.threshold > 0
                          ? ("rho >= " + std::to_string(r.threshold).substr(0, 3)).c_str()
                          : "all",
                      r.count, r.max_error, r.rmse);
        std::printf("Pearson(error, rho) = %.2f; synthesis %.1f us per frame\n", acc.pearson,
                    1e6 * acc.synth_seconds_per_frame);
      }
      if (!plots->empty())
        save_figure(
            eval::error_vs_rho_figure(rho, acc.errors,
                                      "Control error against reliability ('" + model->name() +
                                          "', " + std::to_string(*count) + " targets)",
                                      ""),
            (std::filesystem::path(*plots) / "error-vs-rho.png").string(),
            std::to_string(*count) + " targets");
    } else if (!is_manifest) {
      fail(*input, "its extractor is explicit: nothing to measure on a synthesized motion",
           "give the manifest for leave-one-out instead");
    }
    if (is_manifest) {
      // The leave-one-out of gmi demo --walk (the same function, the same numbers), without the
      // foot sliding.
      const LooResult loo =
          leave_one_out(*samples, BuildSettings::from(*manifest), {}, {}, progress);
      if (!*csv) {
        std::printf("\nleave-one-out (p = %s): pose error, file units\n", loo.p.name().c_str());
        std::printf("| sample | pose error | max over frames | rho |\n|---|---|---|---|\n");
        for (const LooSample& r : loo.samples)
          std::printf("| %s | %.3f | %.3f | %.3f |\n", r.name.c_str(), r.pose_error,
                      *std::max_element(r.pose_errors.begin(), r.pose_errors.end()), r.rho);
        std::printf("mean over samples: %.3f\n", loo.mean_pose_error);
        std::printf("%s", loo_calibration_text(loo).c_str());
      }
      if (!plots->empty())
        save_figure(eval::loo_figure(loo, "Leave-one-out pose error per frame ('" + model->name() +
                                              "', N = " + std::to_string(samples->size()) + ")"),
                    (std::filesystem::path(*plots) / "loo.png").string(),
                    std::to_string(samples->size()) + " curves");
    }
  });
}

}  // namespace

void register_reliability(CLI::App& app) {
  register_map(app);
  register_variogram(app);
  register_eval(app);
  register_reduce(app);
  register_suggest(app);
}

}  // namespace gmi::cli
