// gmi demo --walk --style: the walks of three styles with a declared energy axis beside the
// measured root displacement (docs/results.md, "A style axis").

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>

#include "gmi/align/contacts.hpp"
#include "gmi/align/facing.hpp"
#include "gmi/align/root.hpp"
#include "gmi/core/error.hpp"
#include "gmi/core/io.hpp"
#include "gmi/eval/demo.hpp"
#include "gmi/gen/random.hpp"
#include "gmi/interp/manifest_writer.hpp"
#include "gmi/runtime/synthesizer.hpp"
#include "gmi/metrics/motion_metrics.hpp"
#include "gmi/motion/bvh_io.hpp"
#include "gmi/plot/plot.hpp"
#include "fmt.hpp"

namespace gmi::eval {
namespace fs = std::filesystem;

namespace {


constexpr const char* kStyles[] = {"exhausted", "normal", "active"};
constexpr double kEnergy[] = {0, 0.5, 1};

std::string take(int k) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "%03d", k);
  return buf;
}

// The clips of one style: the 26 normal walks of gmi demo --walk; for active and exhausted the 3
// straight walks, walk-turn-left 001-011 and walk-turn-right 001-010 (the mocap README's groups C
// and E).
std::vector<std::string> style_clips(const std::string& style) {
  if (style == "normal") return walk_normal_clips();
  std::vector<std::string> out;
  for (int k = 1; k <= 3; ++k) out.push_back("dataset-2_walk_" + style + "_" + take(k));
  for (int k = 1; k <= 11; ++k) out.push_back("dataset-2_walk-turn-left_" + style + "_" + take(k));
  for (int k = 1; k <= 10; ++k) out.push_back("dataset-2_walk-turn-right_" + style + "_" + take(k));
  return out;
}

// n of the list, spread evenly over it (all when n is 0 or not smaller).
std::vector<std::string> spread(const std::vector<std::string>& v, int n) {
  if (n <= 0 || n >= static_cast<int>(v.size())) return v;
  std::vector<std::string> out;
  for (int i = 0; i < n; ++i) out.push_back(v[static_cast<std::size_t>(i) * v.size() / n]);
  return out;
}

// Summary of a set of motions made for captured samples (one style's, or all).
struct Measured {
  double pose = 0, jitter_sum = 0, jitter_max = 0, disp_sum = 0, disp_max = 0;
  int n = 0;
  FootSliding sliding, captured;
  void add(double pose_error, double jitter_ratio, double displacement, const FootSliding& synth,
           const FootSliding& capture) {
    pose += pose_error;
    jitter_sum += jitter_ratio;
    jitter_max = std::max(jitter_max, jitter_ratio);
    disp_sum += displacement;
    disp_max = std::max(disp_max, displacement);
    sliding += synth;
    captured += capture;
    ++n;
  }
  StyleLooRow row(Mode mode, const std::string& style) const {
    StyleLooRow r;
    r.mode = mode;
    r.style = style;
    r.clips = n;
    if (n) {
      r.pose_error = pose / n;
      r.jitter_mean = jitter_sum / n;
      r.displacement_mean = disp_sum / n;
    }
    r.jitter_max = jitter_max;
    r.displacement_max = disp_max;
    r.sliding = sliding;
    r.captured = captured;
    return r;
  }
};

Vec3 joint_at(const Eigen::MatrixXd& p, int frame, int joint) {
  return p.block<1, 3>(frame, 3 * joint).transpose();
}

}  // namespace

int style_index(double energy) { return energy < 0.25 ? 0 : energy < 0.75 ? 1 : 2; }

Manifest one_style_manifest(const Manifest& styled, int style) {
  Manifest one = styled;
  one.name = std::string("walk-") + kStyles[style];
  one.clips.clear();
  for (const ManifestClip& c : styled.clips)
    if (style_index(c.declared_values.at(0)) == style) {
      one.clips.push_back(c);
      one.clips.back().declared.clear();
      one.clips.back().declared_values.clear();
    }
  one.groups.clear();
  one.declared.clear();
  one.axes = {"forward", "left"};
  one.units = {"cm", "cm"};
  return one;
}

std::string walk_style_manifest_text(const fs::path& data, int per_style) {
  Manifest m;
  m.length_unit = "cm";  // the Bandai clips' centimetres: glTF outputs in metres without --scale
  m.name = "walk-style";
  m.mode = Mode::PerPose;
  m.axes = {"forward", "left", "energy"};
  m.units = {"cm", "cm", ""};
  m.declared = {"energy"};
  m.extractor.kind = ExtractorKind::RootDisplacement;
  m.alignment.gait = true;
  m.variogram.anisotropy = true;
  for (int k = 0; k < 3; ++k) {
    for (const std::string& c : spread(style_clips(kStyles[k]), per_style))
      m.clips.push_back(walk_clip(data, c));
    ManifestGroup g;
    g.clips = {std::string("*_") + kStyles[k] + "_*"};
    g.declared = {{"energy", kEnergy[k]}};
    m.groups.push_back(std::move(g));
  }
  return manifest_text(
      m,
      "Walks of three styles of the Bandai Namco Research Motion Dataset (CC BY-NC 4.0): two\n"
      "strides from a left-foot contact; control = forward, left (the root's floor displacement,\n"
      "measured) and energy (declared per group of clips: exhausted 0, normal 0.5, active 1).");
}

GaitMeasures gait_measures(const Motion& m, int body_root, int left, int neck, double duration) {
  const Skeleton& sk = *m.skeleton;
  const Vec3 up = up_vector(sk.up());
  const Eigen::MatrixXd p = joint_positions(m);
  const int last = m.frames - 1;
  auto flat = [&](const Vec3& v) { return Vec3(v - v.dot(up) * up); };
  GaitMeasures g;
  if (last < 2) return g;
  // The window is two strides of the left foot, touchdown to touchdown: 4 steps. Their mean
  // length is the left foot's travel from its first to its last touchdown along the body root's
  // travel, over 4 (contact detection on the fast walks misses touchdowns, so no step is timed).
  const Vec3 travel = flat(joint_at(p, last, body_root) - joint_at(p, 0, body_root));
  if (travel.norm() > 0)
    g.step_length =
        flat(joint_at(p, last, left) - joint_at(p, 0, left)).dot(travel.normalized()) / 4;
  g.cadence = 60.0 * 4.0 / (duration > 0 ? duration : last * m.frame_time);
  // Trunk: body root to neck, forward of vertical in the direction of travel (+-5 frames).
  std::vector<double> incl(static_cast<std::size_t>(m.frames));
  for (int f = 0; f <= last; ++f) {
    Vec3 dir = flat(joint_at(p, std::min(last, f + 5), body_root) -
                    joint_at(p, std::max(0, f - 5), body_root));
    if (dir.norm() > 0) dir.normalize();
    const Vec3 v = joint_at(p, f, neck) - joint_at(p, f, body_root);
    incl[static_cast<std::size_t>(f)] = std::atan2(v.dot(dir), v.dot(up)) * 180 / std::numbers::pi;
    g.trunk += incl[static_cast<std::size_t>(f)] / m.frames;
  }
  for (int k = 0; k < 50; ++k) {
    const double x = last * k / 49.0;
    const int a = std::min(last - 1, static_cast<int>(x));
    const double w = x - a;
    g.trunk_curve.push_back((1 - w) * incl[static_cast<std::size_t>(a)] +
                            w * incl[static_cast<std::size_t>(a + 1)]);
  }
  return g;
}

namespace {

// Side view of a walk: snapshots of the body at five phases of the window, forward along its
// displacement, height up.
void draw_walk(plot::Axes& ax, const Motion& m, int body_root, const plot::Color& color) {
  const Skeleton& sk = *m.skeleton;
  const Vec3 up = up_vector(sk.up());
  const Eigen::MatrixXd p = joint_positions(m);
  const int last = m.frames - 1;
  const Vec3 r0 = joint_at(p, 0, body_root);
  Vec3 fwd = joint_at(p, last, body_root) - r0;
  fwd -= fwd.dot(up) * up;
  if (fwd.norm() > 0) fwd.normalize();
  const std::vector<int> body = align::body_joints(sk, body_root);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int k = 0; k <= 4; ++k) {
    const int f = (last * k) / 4;
    std::vector<double> x, y;
    for (int j : body) {
      const int parent = sk.parent(j);
      if (std::find(body.begin(), body.end(), parent) == body.end()) continue;
      for (int q : {parent, j}) {
        const Vec3 v = joint_at(p, f, q) - r0;
        x.push_back(v.dot(fwd));
        y.push_back(joint_at(p, f, q).dot(up));
      }
      x.push_back(nan);
      y.push_back(nan);
    }
    plot::LineOptions lo;
    lo.color = color;
    lo.width = 1.6;
    ax.line(x, y, lo);
  }
  ax.set_xlim(-60, 300);
  ax.set_ylim(-10, 190);
  ax.set_equal_aspect();
  ax.set_xlabel("forward cm");
  ax.set_ylabel("height cm");
}

}  // namespace

WalkStyleResult run_walk_style_demo(const WalkStyleSettings& s, Progress& progress) {
  WalkStyleResult out;
  out.manifest = s.out / "walk-style.toml";
  write_file_atomic(out.manifest, walk_style_manifest_text(s.data, s.per_style));
  const Manifest manifest = load_manifest(out.manifest);
  for (const std::string& w : manifest.warnings) progress.warn(w);
  const SampleSet samples = prepare_samples(manifest, progress);
  const int N = samples.size();
  const Skeleton& sk = *samples.skeleton;
  const int left = align::resolve_foot(sk, "left");
  const int right = align::resolve_foot(sk, "right");
  const std::vector<int> feet{left, right};
  const auto neck = sk.find("Neck");
  if (!neck) fail(out.manifest.string(), "the clips' skeleton has no joint 'Neck'");
  const int root = samples.body_root;
  FootSlidingSettings fss;
  std::vector<int> style(static_cast<std::size_t>(N));
  std::vector<int> by_style[3];
  for (int i = 0; i < N; ++i) {
    style[static_cast<std::size_t>(i)] = style_index(samples.controls(i, 2));
    by_style[style[static_cast<std::size_t>(i)]].push_back(i);
  }
  for (int k = 0; k < 3; ++k)
    if (by_style[k].size() < 2)
      fail(out.manifest.string(), std::string("fewer than 2 clips of style ") + kStyles[k]);
  std::vector<FootSliding> captured(static_cast<std::size_t>(N));
  for (int i = 0; i < N; ++i)
    captured[static_cast<std::size_t>(i)] =
        foot_sliding(samples.clips[static_cast<std::size_t>(i)], feet, fss);

  // The per-pose model of every sample: its axis scales and p chosen by leave-one-out
  // ([variogram] anisotropy = true in the manifest), then held for the folds as p is.
  BuildSettings full = BuildSettings::from(manifest);
  full.mode = Mode::PerPose;
  BuildReport report;
  const std::shared_ptr<const Model> model = build_model(samples, full, progress, &report);
  model->save(s.out / "walk-style.gmi");
  out.axis_factors = report.axis_factors;
  out.p = report.shape;
  out.factor_criterion = report.p_criterion;
  // The search's scores at the chosen p: each axis's factors with the others at their choice
  // (forward first, then energy; left keeps 1).
  for (int axis : {0, 2}) {
    std::string text;
    std::vector<double> listed;
    for (const auto& [f, shape, score] : report.anisotropy_scores) {
      if (shape.name() != report.shape.name()) continue;
      const double factor = f[static_cast<std::size_t>(axis)];
      if (std::find(listed.begin(), listed.end(), factor) != listed.end()) continue;
      bool others = true;
      for (int d = 0; d < 3; ++d)
        if (d != axis)
          others = others && f[static_cast<std::size_t>(d)] ==
                                 (axis == 0 && d == 2 ? 1.0 : report.axis_factors[d]);
      if (!others) continue;
      listed.push_back(factor);
      text += (text.empty() ? "" : ", ") + detail::fmt("x%g", factor) + " " + detail::fmt("%.3f", score);
    }
    out.factor_scores += std::string(out.factor_scores.empty() ? "" : "; ") +
                         (axis == 0 ? "forward " : "energy ") + text;
  }

  // The extremes alone: a sample set of the exhausted and active clips (aligned among
  // themselves), for the middle style's prediction.
  Manifest extremes = manifest;
  extremes.clips.clear();
  for (std::size_t c = 0; c < manifest.clips.size(); ++c)
    if (style_index(manifest.clips[c].declared_values.at(0)) != 1)
      extremes.clips.push_back(manifest.clips[c]);
  extremes.groups.clear();
  const SampleSet ext_samples = prepare_samples(extremes, progress);

  // By default every mode but per-element, whose 74 leave-one-out models take about 20 minutes of
  // one core (docs/results.md); --modes per-element asks for it.
  const std::vector<Mode> modes =
      s.modes.empty()
          ? std::vector<Mode>{Mode::PerPose, Mode::Rbf, Mode::Trend, Mode::BlendSpace}
          : s.modes;
  for (Mode mode : modes) {
    BuildSettings bs = BuildSettings::from(manifest);
    bs.mode = mode;
    bs.anisotropy = false;  // the baselines keep the samples' standard deviations
    if (mode == Mode::PerPose) {
      bs.axis_factors = report.axis_factors;
      bs.variogram.p.fixed = report.shape;
    }
    const LooResult loo = leave_one_out(samples, bs, feet, fss, progress);
    Measured all, per[3];
    for (int i = 0; i < N; ++i) {
      const LooSample& r = loo.samples[static_cast<std::size_t>(i)];
      for (Measured* m : {&all, &per[style[static_cast<std::size_t>(i)]]})
        m->add(r.pose_error, r.jitter, r.control_error, r.sliding,
               captured[static_cast<std::size_t>(i)]);
    }
    out.loo.push_back(all.row(mode, "all"));
    for (int k = 0; k < 3; ++k) out.loo.push_back(per[k].row(mode, kStyles[k]));

    // The normal clips from a model of the other two styles only (its own choices by
    // leave-one-out on them, as a user building that manifest would get).
    BuildSettings es = BuildSettings::from(extremes);
    es.mode = mode;
    if (mode != Mode::PerPose) es.anisotropy = false;
    progress.stage(std::string("normal from exhausted and active, ") + std::string(to_string(mode)),
                   0);
    SilentProgress quiet;
    Synthesizer syn(build_model(ext_samples, es, quiet));
    Measured middle;
    for (int x : by_style[1]) {
      const Eigen::VectorXd c = samples.controls.row(x).transpose();
      const Motion m = syn.synthesize(c);
      const Motion& truth = samples.clips[static_cast<std::size_t>(x)];
      const double cj = jitter(truth, root);
      middle.add(sample_pose_error(samples, m, x), cj > 0 ? jitter(m, root) / cj : 0,
                 displacement_error(m, c.head<2>(), root, samples.manifest.extractor.gait_strides),
                 foot_sliding(m, feet, fss), captured[static_cast<std::size_t>(x)]);
    }
    out.middle.push_back(middle.row(mode, "normal"));
    progress.finish("pose error " + detail::fmt("%.2f", out.middle.back().pose_error));
  }

  // In-between styles at one displacement, beside each captured style at that displacement (its
  // own model) and the captured styles' clips nearest to it. The synthesized cadence comes from
  // the predicted length A(T-1), which the window's whole frames round: one frame is about 1.6
  // steps/min at 210 cm, five times the captured exhausted and normal walks' difference there.
  auto synthesized_gait = [&](Synthesizer& sy, const Motion& m) {
    return gait_measures(m, root, left, *neck,
                         sy.length_clamped() ? 0.0 : sy.predicted_length() * m.frame_time);
  };
  Synthesizer syn(model);
  std::vector<Motion> shown;
  for (double e : s.energies) {
    Eigen::Vector3d c(s.at[0], s.at[1], e);
    Motion m = syn.synthesize(c);
    StyleLevel l;
    l.name = "energy " + detail::fmt("%g", e);
    l.energy = e;
    l.gait = synthesized_gait(syn, m);
    l.displacement = align::window_displacement(m, root, samples.manifest.extractor.gait_strides);
    out.levels.push_back(l);
    save_bvh(m, s.out / "styles" / ("energy-" + detail::fmt("%g", e) + ".bvh"));
    shown.push_back(std::move(m));
  }
  if (!shown.empty()) {
    const Motion& mid = shown[shown.size() / 2];
    const double n = mid.frames - 1;
    out.cadence_per_frame = n > 1 ? 240.0 / mid.frame_time * (1 / (n - 1) - 1 / n) : 0;
  }
  // Each style's own model: a manifest of its clips alone, forward and left (its own alignment
  // and choices by leave-one-out, as a user building it would get), at the same displacement;
  // from kOwnModelClips clips of the style (a reduced run's styles may give fewer distinct
  // samples than a 2D model needs).
  constexpr int kOwnModelClips = 6;
  for (int k = 0; k < 3; ++k) {
    if (static_cast<int>(by_style[k].size()) < kOwnModelClips) continue;
    const Manifest one = one_style_manifest(manifest, k);
    progress.stage(std::string(kStyles[k]) + "'s own model at the displacement", 0);
    SilentProgress quiet;
    const SampleSet os = prepare_samples(one, quiet);
    BuildSettings ob = BuildSettings::from(one);
    ob.mode = Mode::PerPose;
    Synthesizer osyn(build_model(os, ob, quiet));
    const Motion m = osyn.synthesize(s.at);
    StyleLevel l;
    l.name = std::string(kStyles[k]) + "'s own model";
    l.energy = kEnergy[k];
    l.own_model = true;
    l.clips = os.size();
    l.gait = synthesized_gait(osyn, m);
    l.displacement = align::window_displacement(m, root, samples.manifest.extractor.gait_strides);
    out.levels.push_back(l);
    progress.finish("cadence " + detail::fmt("%.1f", l.gait.cadence));
  }
  // Each style's cadence over all its clips: mean, sd, a bootstrap interval of the mean.
  for (int k = 0; k < 3; ++k) {
    std::vector<double> v;
    for (int i : by_style[k])
      v.push_back(gait_measures(samples.clips[static_cast<std::size_t>(i)], root, left, *neck).cadence);
    CadenceSpread c;
    c.style = kStyles[k];
    c.clips = static_cast<int>(v.size());
    for (double x : v) c.mean += x / c.clips;
    for (double x : v) c.sd += (x - c.mean) * (x - c.mean);
    c.sd = c.clips > 1 ? std::sqrt(c.sd / (c.clips - 1)) : 0;
    gen::SplitMix64 rng{static_cast<std::uint64_t>(30 + k)};
    std::vector<double> means;
    for (int b = 0; b < 2000; ++b) {
      double sum = 0;
      for (int q = 0; q < c.clips; ++q)
        sum += v[static_cast<std::size_t>(rng.uniform() * c.clips)];
      means.push_back(sum / c.clips);
    }
    std::sort(means.begin(), means.end());
    c.lo = means[50];
    c.hi = means[1949];
    out.cadence.push_back(c);
  }
  constexpr int kNearest = 5;
  std::vector<int> nearest_clip(3);
  for (int k = 0; k < 3; ++k) {
    std::vector<std::pair<double, int>> d;
    for (int i : by_style[k])
      d.emplace_back((samples.controls.row(i).head<2>().transpose() - s.at).norm(), i);
    std::sort(d.begin(), d.end());
    d.resize(std::min<std::size_t>(d.size(), kNearest));
    nearest_clip[static_cast<std::size_t>(k)] = d.front().second;
    StyleLevel l;
    l.name = std::string("captured ") + kStyles[k];
    l.energy = kEnergy[k];
    l.captured = true;
    l.clips = static_cast<int>(d.size());
    l.gait.trunk_curve.assign(50, 0.0);
    for (const auto& [dist, i] : d) {
      const GaitMeasures g =
          gait_measures(samples.clips[static_cast<std::size_t>(i)], root, left, *neck);
      const double w = 1.0 / l.clips;
      l.gait.step_length += w * g.step_length;
      l.gait.cadence += w * g.cadence;
      l.gait.trunk += w * g.trunk;
      for (int t = 0; t < 50; ++t) l.gait.trunk_curve[t] += w * g.trunk_curve[t];
      l.displacement += w * samples.controls.row(i).head<2>().transpose();
    }
    out.levels.push_back(l);
  }

  // The figure: the synthesized energies (top row) and the captured clip of each style nearest
  // the displacement (bottom row), with the measures against the energy.
  out.figure = s.figure.empty() ? s.out / "styles.png" : s.figure;
  {
    plot::Figure fig(2100, 760, 2, 6);
    fig.set_title("In-between styles: the 3D walk model (forward, left, energy) at forward " +
                  detail::fmt("%g", s.at[0]) + " cm, left " + detail::fmt("%g", s.at[1]) +
                  " cm; captured clips below");
    const std::size_t E = s.energies.size();
    for (std::size_t k = 0; k < std::min<std::size_t>(E, 5); ++k) {
      plot::Axes& ax = fig.axes(0, static_cast<int>(k));
      draw_walk(ax, shown[k], root, plot::viridis(0.85 * s.energies[k]));
      ax.set_title("synthesized, energy " + detail::fmt("%g", s.energies[k]));
    }
    plot::Axes& tc = fig.axes(0, 5);
    std::vector<double> t(50);
    for (int k = 0; k < 50; ++k) t[static_cast<std::size_t>(k)] = k / 49.0;
    for (const StyleLevel& l : out.levels) {
      if (l.own_model) continue;
      plot::LineOptions lo;
      lo.color = plot::viridis(0.85 * l.energy);
      lo.dashed = l.captured;
      tc.line(t, l.gait.trunk_curve, lo);
    }
    tc.set_title("trunk inclination (dashed: captured)");
    tc.set_xlabel("normalized time");
    tc.set_ylabel("deg forward");
    for (int k = 0; k < 3; ++k) {
      plot::Axes& ax = fig.axes(1, k);
      const int i = nearest_clip[static_cast<std::size_t>(k)];
      draw_walk(ax, samples.clips[static_cast<std::size_t>(i)], root,
                plot::viridis(0.85 * kEnergy[k]));
      ax.set_title(std::string("captured ") + kStyles[k] + ": " +
                   detail::fmt("%.0f", samples.controls(i, 0)) + ", " +
                   detail::fmt("%.0f", samples.controls(i, 1)) + " cm");
    }
    struct Panel {
      const char* title;
      const char* unit;
      double GaitMeasures::*field;
    };
    const Panel panels[] = {{"step length", "cm", &GaitMeasures::step_length},
                            {"cadence", "steps/min", &GaitMeasures::cadence},
                            {"mean trunk inclination", "deg forward", &GaitMeasures::trunk}};
    for (int k = 0; k < 3; ++k) {
      plot::Axes& ax = fig.axes(1, 3 + k);
      std::vector<double> xe, ye, xc, yc, xo, yo;
      for (const StyleLevel& l : out.levels) {
        auto& x = l.own_model ? xo : l.captured ? xc : xe;
        auto& y = l.own_model ? yo : l.captured ? yc : ye;
        x.push_back(l.energy);
        y.push_back(l.gait.*panels[k].field);
      }
      plot::LineOptions lo;
      lo.label = "synthesized";
      lo.markers = true;
      ax.line(xe, ye, lo);
      plot::ScatterOptions oo;
      oo.label = "each style's own model";
      oo.radius = 5;
      ax.scatter(xo, yo, oo);
      plot::ScatterOptions so;
      so.label = "captured (5 nearest clips)";
      so.radius = 5;
      ax.scatter(xc, yc, so);
      ax.set_title(panels[k].title);
      ax.set_xlabel("energy");
      ax.set_ylabel(panels[k].unit);
    }
    fig.save(out.figure);
  }

  // The tables.
  std::ostringstream md;
  md << "| mode | style | clips | pose error cm | jitter / capture's (mean / max) | displacement "
        "error cm (mean / max) | foot sliding cm/contact: planted / ankle | captured clips: "
        "planted / ankle |\n|---|---|---|---|---|---|---|---|\n";
  auto row_md = [&](const StyleLooRow& r) {
    md << "| " << to_string(r.mode) << " | " << r.style << " | " << r.clips << " | "
       << detail::fmt("%.2f", r.pose_error) << " | " << detail::fmt("%.2f", r.jitter_mean) << " / "
       << detail::fmt("%.2f", r.jitter_max) << " | " << detail::fmt("%.2f", r.displacement_mean) << " / "
       << detail::fmt("%.2f", r.displacement_max) << " | " << detail::fmt("%.2f", r.sliding.planted_per_contact())
       << " / " << detail::fmt("%.2f", r.sliding.per_contact()) << " | "
       << detail::fmt("%.2f", r.captured.planted_per_contact()) << " / "
       << detail::fmt("%.2f", r.captured.per_contact()) << " |\n";
  };
  for (const StyleLooRow& r : out.loo) row_md(r);
  std::string factors;
  for (double f : out.axis_factors) factors += (factors.empty() ? "" : ", ") + detail::fmt("%g", f);
  md << "\nLeave-one-out over " << N << " clips (" << by_style[0].size() << " exhausted, "
     << by_style[1].size() << " normal, " << by_style[2].size()
     << " active), control (forward, left, energy): each clip dropped, the model rebuilt from the "
        "others, synthesized at its control and compared with the captured window (columns as "
        "in gmi demo --walk). Per-pose axis factors (forward, left, energy) "
     << factors << " times the samples' standard deviations (" << detail::fmt("%.3g", samples.scales[0])
     << " cm, " << detail::fmt("%.3g", samples.scales[1]) << " cm, " << detail::fmt("%.3g", samples.scales[2])
     << "), p = " << out.p.name() << ", chosen on all clips by " << out.factor_criterion
     << " (leave-one-out "
     << (out.factor_criterion.starts_with("constraint") ? "displacement" : "body joint positions'")
     << " error, cm, at p = " << out.p.name() << ": " << out.factor_scores
     << "); the baselines keep the standard deviations.\n\n";
  md << "The normal clips from the exhausted and active clips only (a model of those "
     << ext_samples.size() << ", its own choices by leave-one-out):\n\n"
     << "| mode | normal from the extremes: pose error cm | leave-one-out with all three styles "
        "cm | ratio | jitter (mean / max) | displacement cm (mean / max) | sliding planted / ankle "
        "|\n|---|---|---|---|---|---|---|\n";
  for (std::size_t k = 0; k < out.middle.size(); ++k) {
    const StyleLooRow& m = out.middle[k];
    const StyleLooRow& l = out.loo[4 * k + 2];  // the normal row of the same mode
    md << "| " << to_string(m.mode) << " | " << detail::fmt("%.2f", m.pose_error) << " | "
       << detail::fmt("%.2f", l.pose_error) << " | " << detail::fmt("%.2f", m.pose_error / l.pose_error) << " | "
       << detail::fmt("%.2f", m.jitter_mean) << " / " << detail::fmt("%.2f", m.jitter_max) << " | "
       << detail::fmt("%.2f", m.displacement_mean) << " / " << detail::fmt("%.2f", m.displacement_max) << " | "
       << detail::fmt("%.2f", m.sliding.planted_per_contact()) << " / "
       << detail::fmt("%.2f", m.sliding.per_contact()) << " |\n";
  }
  md << "\nIn-between styles (per-pose, at forward " << detail::fmt("%g", s.at[0]) << ", left "
     << detail::fmt("%g", s.at[1]) << " cm), beside each captured style at that displacement (a "
        "model of its clips alone) and each style's "
     << kNearest << " clips nearest that displacement:\n\n"
     << "| motion | displacement cm | step length cm | cadence steps/min | trunk inclination deg "
        "|\n|---|---|---|---|---|\n";
  for (const StyleLevel& l : out.levels)
    md << "| " << l.name
       << (l.own_model  ? " (" + std::to_string(l.clips) + " clips)"
           : l.captured ? " (" + std::to_string(l.clips) + " clips, mean)"
                        : "")
       << " | " << detail::fmt("%.1f", l.displacement[0]) << ", " << detail::fmt("%.1f", l.displacement[1])
       << " | " << detail::fmt("%.1f", l.gait.step_length) << " | " << detail::fmt("%.1f", l.gait.cadence)
       << " | " << detail::fmt("%.1f", l.gait.trunk) << " |\n";
  md << "\nCadence over all the clips of each style, mean (sd) [bootstrap 95% interval of the "
        "mean]:";
  for (const CadenceSpread& c : out.cadence)
    md << " " << c.style << " " << detail::fmt("%.1f", c.mean) << " (" << detail::fmt("%.1f", c.sd)
       << ") [" << detail::fmt("%.1f", c.lo) << ", " << detail::fmt("%.1f", c.hi) << "]"
       << (&c == &out.cadence.back() ? "." : ";");
  if (std::none_of(out.levels.begin(), out.levels.end(), [](const StyleLevel& l) { return l.own_model; }))
    md << " (No style's own model: they need " << kOwnModelClips << " clips of a style.)";
  md << " One frame more or less of a window this long changes its cadence by "
     << detail::fmt("%.1f", out.cadence_per_frame)
     << " steps/min; the synthesized rows' cadence is the 4 steps over the predicted length "
        "A(T-1), which the window's whole frames round.\n";
  md << "\nStep length: the mean of the window's 4 steps (two strides from a left touchdown to "
        "the left touchdown that ends it): the left foot's travel along the body root's over 4, "
        "so at one displacement it is about a quarter of it whatever the energy; cadence: the 4 "
        "steps over the window's duration; trunk inclination: body "
        "root to Neck, forward of vertical in the direction of travel, mean over the window. "
        "Figure: "
     << out.figure.string() << ".\n";
  out.table = md.str();
  out.table_md = s.out / "table.md";
  write_file_atomic(out.table_md, out.table);
  return out;
}

}  // namespace gmi::eval
