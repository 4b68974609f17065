#include "gmi/eval/steer_eval.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "gmi/align/contacts.hpp"
#include "gmi/align/root.hpp"
#include "gmi/chain/chain.hpp"
#include "gmi/core/error.hpp"
#include "gmi/core/io.hpp"
#include "gmi/eval/demo.hpp"
#include "gmi/eval/evaluate.hpp"
#include "gmi/interp/builder.hpp"
#include "gmi/runtime/extract.hpp"
#include "gmi/interp/manifest.hpp"
#include "gmi/interp/sample_set.hpp"
#include "gmi/runtime/synthesizer.hpp"
#include "gmi/metrics/foot_sliding.hpp"
#include "gmi/metrics/motion_metrics.hpp"
#include "fmt.hpp"

namespace gmi::eval {

namespace steer_eval_detail {


double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  const auto k = static_cast<std::size_t>(std::clamp(q * (v.size() - 1), 0.0, v.size() - 1.0));
  std::nth_element(v.begin(), v.begin() + static_cast<long>(k), v.end());
  return v[k];
}

double wrap(double a) {
  a = std::fmod(a + M_PI, 2 * M_PI);
  if (a < 0) a += 2 * M_PI;
  return a - M_PI;
}

}  // namespace steer_eval_detail

using steer_eval_detail::percentile;

SteerRun run_steer(std::shared_ptr<const Model> model, const SteerSettings& settings,
                   const std::vector<SteerInput>& script, double seconds, double fps) {
  const Model& m = *model;
  const double dt = fps > 0 ? 1 / fps : m.frame_time();
  const int frames = static_cast<int>(std::round(seconds / dt)) + 1;
  SteerRun run;
  std::size_t next = 0;
  auto control_at = [&](double t) {
    while (next + 1 < script.size() && script[next + 1].time <= t + 1e-9) ++next;
    return script.empty() ? SteerControl::axes(0, 0) : script[next].control;
  };
  Steer steer(model, settings, control_at(0));
  // The declared axes of the row in force, set when they change (the first window again with
  // the first row's).
  std::size_t declared_row = 0;
  if (!script.empty() && !script[0].declared.empty()) {
    steer.set_declared(script[0].declared);
    steer.reset(settings.start, control_at(0));
  }
  const int J = m.skeleton()->size();
  run.motion = Motion::rest(m.skeleton(), frames, dt);
  long windows = 0;
  for (int f = 0; f < frames; ++f) {
    const SteerControl c = control_at(f * dt);
    if (f > 0 && next != declared_row && !script[next].declared.empty() &&
        script[next].declared != script[declared_row].declared)
      steer.set_declared(script[next].declared);
    declared_row = next;
    const SteerFrame& fr = f == 0 ? steer.frame() : steer.advance(dt, c);
    std::copy(fr.translations, fr.translations + J,
              run.motion.translations.begin() + static_cast<long>(f) * J);
    std::copy(fr.rotations, fr.rotations + J,
              run.motion.rotations.begin() + static_cast<long>(f) * J);
    if (fr.windows != windows) {
      run.switches.push_back(f);
      run.window_controls.push_back(steer.window_control());
      run.window_axes.push_back(steer.window_axes());
      run.window_rho.push_back(steer.window_rho());
      run.window_frames.push_back(steer.window_frame());
      run.window_clamped.push_back(fr.clamped);
      run.window_extrapolated.push_back(fr.extrapolated);
      windows = fr.windows;
    }
    run.rho.push_back(fr.rho);
    run.clamped.push_back(fr.clamped ? 1 : 0);
    run.warp.push_back(fr.warp);
  }
  return run;
}

SteerEvalResult run_steer_eval(const SteerEvalSettings& s, Progress& progress) {
  SteerEvalResult out;
  const auto manifest_path = s.out / "walk.toml";
  write_file_atomic(manifest_path, walk_manifest_text(s.data, false));
  const Manifest manifest = load_manifest(manifest_path);
  const SampleSet samples = prepare_samples(manifest, progress);
  BuildSettings bs = BuildSettings::from(manifest);
  const auto model = build_model(samples, bs, progress);
  bs.mode = Mode::BlendSpace;
  const auto blend = build_model(samples, bs, progress);
  const Model& m = *model;
  const int br = m.body_root();
  const std::vector<int> feet{align::resolve_foot(*m.skeleton(), "left"),
                              align::resolve_foot(*m.skeleton(), "right")};
  const FootSlidingSettings fss;
  const FootSliding cap = captured_sliding(samples, feet, fss);
  out.captured_planted = cap.planted_per_contact();
  out.captured_ankle = cap.per_contact();
  std::vector<double> cap_acc;
  for (const Motion& c : samples.clips) {
    const auto a = joint_accelerations(c, br);
    cap_acc.insert(cap_acc.end(), a.begin(), a.end());
  }
  out.captured_p99 = percentile(cap_acc, 0.99);
  out.captured_max = cap_acc.empty() ? 0 : *std::max_element(cap_acc.begin(), cap_acc.end());

  // The samples' mean speed and stride.
  const int K = m.extractor().gait_strides;
  double mean_d = 0, mean_f = 0, upper_left = m.upper()[1], lower_left = m.lower()[1];
  for (int i = 0; i < m.samples(); ++i) {
    mean_d += m.controls().row(i).norm() / m.samples();
    mean_f += m.controls()(i, 0) / m.samples();
  }
  const double window_s = (m.frames() - 1) * m.frame_time();
  const double speed = mean_d / window_s, stride_s = window_s / K, stride_len = mean_d / K;
  const double T = s.seconds;

  struct Script {
    std::string name;
    std::vector<SteerInput> inputs;
    enum class Response { None, Heading, Target, Follow } response = Response::None;
    double change = 0, heading = 0;
    Eigen::Vector2d target{0, 0};
  };
  std::vector<Script> scripts;
  {
    Script a{"straight ahead", {{0, SteerControl::heading_speed(0, speed)}}};
    scripts.push_back(a);
    Script b{"gentle curve (11.5 deg/s)", {}};
    for (double t = 0; t <= T; t += 0.1)
      b.inputs.push_back({t, SteerControl::heading_speed(0.2 * t, speed)});
    scripts.push_back(b);
    Script c{"sudden 90-degree turn",
             {{0, SteerControl::heading_speed(0, speed)},
              {6, SteerControl::heading_speed(M_PI / 2, speed)}}};
    c.response = Script::Response::Heading;
    c.change = 6;
    c.heading = M_PI / 2;
    scripts.push_back(c);
    Script d{"zig-zag, reversing every stride", {}};
    int k = 0;
    for (double t = 0; t <= T; t += stride_s, ++k)
      d.inputs.push_back(
          {t, SteerControl::axes(mean_f, (k % 2 ? 0.8 * lower_left : 0.8 * upper_left))});
    scripts.push_back(d);
    Script e{"target jumping every 0.5 s", {}};
    std::uint64_t x = 12345;
    auto rnd = [&]() {  // deterministic LCG in [0, 1)
      x = x * 6364136223846793005ull + 1442695040888963407ull;
      return static_cast<double>(x >> 11) / 9007199254740992.0;
    };
    for (double t = 0; t < T / 2; t += 0.5)
      e.inputs.push_back({t, SteerControl::target(300 + 300 * rnd(), -300 + 600 * rnd())});
    e.response = Script::Response::Target;
    e.change = e.inputs.back().time;
    e.target = Eigen::Vector2d(e.inputs.back().control.a, e.inputs.back().control.b);
    scripts.push_back(e);
    Script f{"pointer circling (r 250 cm, 10 s a turn)", {}};
    for (double t = 0; t <= T; t += m.frame_time())
      f.inputs.push_back({t, SteerControl::target(400 + 250 * std::cos(2 * M_PI * t / 10),
                                                  250 * std::sin(2 * M_PI * t / 10))});
    f.response = Script::Response::Follow;
    scripts.push_back(f);
  }

  auto measure = [&](const std::string& script, const std::string& method, const Motion& motion,
                     const std::vector<std::pair<int, int>>& switch_frames,
                     const std::vector<double>& rho, double clamped) {
    SteerRow r;
    r.script = script;
    r.method = method;
    const FootSliding fs = foot_sliding(motion, feet, fss);
    r.planted = fs.planted_per_contact();
    r.ankle = fs.per_contact();
    r.contacts = fs.planted_contacts;
    const auto acc = joint_accelerations(motion, br);
    r.p99 = percentile(acc, 0.99);
    const std::size_t nb = align::body_joints(*motion.skeleton, br).size();
    for (const auto& [a, b] : switch_frames)
      for (int f = std::max(1, a - 2); f <= std::min(motion.frames - 2, b + 2); ++f)
        for (std::size_t j = 0; j < nb; ++j)
          r.switch_max = std::max(r.switch_max, acc[static_cast<std::size_t>(f - 1) * nb + j]);
    r.overall_max = acc.empty() ? 0 : *std::max_element(acc.begin(), acc.end());
    double sum = 0;
    r.rho_min = 1;
    for (double v : rho) sum += v, r.rho_min = std::min(r.rho_min, v);
    r.rho_mean = rho.empty() ? 0 : sum / rho.size();
    r.clamped = clamped;
    return r;
  };
  auto response = [&](const Script& sc, const Motion& motion) {
    const auto st = align::root_states(motion, br);
    const double ft = motion.frame_time;
    const int P = static_cast<int>(std::round(stride_s / ft));
    if (sc.response == Script::Response::Heading) {
      const int f0 = static_cast<int>(std::round(sc.change / ft));
      for (int f = std::max(f0, P); f < motion.frames; ++f) {
        const Eigen::Vector2d d(st(f, 0) - st(f - P, 0), st(f, 1) - st(f - P, 1));
        // Travel heading over the last stride (Y-up: floor (x, z), heading from +z toward +x).
        const Vec3 v =
            motion.skeleton->up() == UpAxis::Y ? Vec3(d[0], 0, d[1]) : Vec3(d[0], d[1], 0);
        const Vec3 up = up_vector(motion.skeleton->up()),
                   fw = forward_vector(motion.skeleton->up());
        const double h = std::atan2(v.dot(up.cross(fw)), v.dot(fw));
        if (std::abs(steer_eval_detail::wrap(h - sc.heading)) < 10 * M_PI / 180)
          return (f - f0) * ft / stride_s;
      }
      return -1.0;
    }
    if (sc.response == Script::Response::Target) {
      double best = INFINITY;
      for (int f = static_cast<int>(sc.change / ft); f < motion.frames; ++f)
        best = std::min(best, std::hypot(st(f, 0) - sc.target[0], st(f, 1) - sc.target[1]));
      return best;
    }
    if (sc.response == Script::Response::Follow) {  // mean distance from the pointer, 2nd half
      double sum = 0;
      int n = 0;
      for (int f = motion.frames / 2; f < motion.frames; ++f, ++n) {
        const double t = f * ft;
        sum += std::hypot(st(f, 0) - (400 + 250 * std::cos(2 * M_PI * t / 10)),
                          st(f, 1) - 250 * std::sin(2 * M_PI * t / 10));
      }
      return n ? sum / n : -1.0;
    }
    return -1.0;
  };

  for (const Script& sc : scripts) {
    progress.stage("steer: " + sc.name, 0);
    struct Method {
      std::string name;
      std::shared_ptr<const Model> model;
      SteerSwitch policy;
      bool extrapolate = false;
      bool warp = true;  // the orientation warp (SteerSettings::warp, on by default)
    };
    std::vector<Method> methods = {{"steer (next stride)", model, SteerSwitch::NextStride},
                                   {"steer (re-synthesize)", model, SteerSwitch::Resynthesize},
                                   {"blend space (next stride)", blend, SteerSwitch::NextStride}};
    // The turn is bounded by the samples' chord (docs/steer.md): what extrapolating buys.
    if (sc.response == Script::Response::Heading) {
      methods.push_back({"steer (next stride, extrapolate)", model, SteerSwitch::NextStride, true});
      // ... and what the orientation warp buys (docs/steer.md, "Turning faster").
      methods.push_back(
          {"steer (next stride, no warp)", model, SteerSwitch::NextStride, false, false});
    }
    Motion walked;
    for (const Method& me : methods) {
      SteerSettings ss = s.steer;
      ss.policy = me.policy;
      ss.extrapolate = me.extrapolate;
      if (!me.warp) ss.warp = 0;
      const SteerRun run = run_steer(me.model, ss, sc.inputs, T);
      std::vector<std::pair<int, int>> sw;
      for (int f : run.switches) sw.emplace_back(f, f);
      double cl = 0;
      for (char c : run.clamped) cl += c;
      SteerRow row = measure(sc.name, me.name, run.motion, sw, run.rho, cl / run.clamped.size());
      row.response = response(sc, run.motion);
      row.warp = 0;
      for (std::size_t f = 1; f < run.warp.size(); ++f)
        row.warp += std::abs(run.warp[f] - run.warp[f - 1]) * 180 / M_PI;
      out.rows.push_back(row);
      if (walked.frames == 0) walked = run.motion;
    }
    // gmi chain on the path the controller walked (its body root's floor track).
    const auto st = align::root_states(walked, br);
    chain::Path path;
    path.kind = chain::Path::Kind::Polyline;
    for (int f = 0; f < walked.frames; f += 5) path.rows.emplace_back(st(f, 0), st(f, 1));
    try {
      const chain::ChainResult ch = chain::chain_walk(model, path);
      std::vector<double> rho;
      for (const auto& seg : ch.segments) rho.push_back(seg.rho);
      double cl = 0;
      for (const auto& seg : ch.segments) cl += seg.clamped || seg.extrapolated;
      SteerRow row = measure(sc.name, "gmi chain (same path)", ch.motion, ch.joins, rho,
                             cl / std::max<std::size_t>(1, ch.segments.size()));
      row.response = response(sc, ch.motion);
      out.rows.push_back(row);
    } catch (const Error& e) {
      SteerRow row;
      row.script = sc.name;
      row.method = std::string("gmi chain: ") + e.what();
      out.rows.push_back(row);
    }
    progress.finish();
  }

  std::ostringstream md;
  md << "| script | method | sliding cm/contact: planted / ankle | joint accel. p99 (/ captured) | "
        "largest at a switch (/ captured largest) | response | warp, deg | rho mean / min | "
        "clamped |\n"
        "|---|---|---|---|---|---|---|---|---|\n";
  md << "| captured windows (26) | - | " << detail::fmt("%.2f", out.captured_planted) << " / "
     << detail::fmt("%.2f", out.captured_ankle) << " | " << detail::fmt("%.3f", out.captured_p99) << " | "
     << detail::fmt("%.3f", out.captured_max) << " | - | - | 1 / 1 | - |\n";
  for (const SteerRow& r : out.rows) {
    std::string resp = "-";
    if (r.response >= 0) {
      if (r.script.find("90") != std::string::npos)
        resp = detail::fmt("%.2f strides", r.response);
      else if (r.script.find("jumping") != std::string::npos)
        resp = detail::fmt("%.1f cm closest", r.response);
      else if (r.script.find("circling") != std::string::npos)
        resp = detail::fmt("%.0f cm mean lag", r.response);
    } else if (r.script.find("90") != std::string::npos) {
      resp = "not reached";
    }
    md << "| " << r.script << " | " << r.method << " | " << detail::fmt("%.2f", r.planted) << " / "
       << detail::fmt("%.2f", r.ankle) << " (" << r.contacts << ") | " << detail::fmt("%.3f", r.p99) << " ("
       << detail::fmt("%.2f", r.p99 / out.captured_p99) << ") | " << detail::fmt("%.3f", r.switch_max) << " ("
       << detail::fmt("%.2f", r.switch_max / out.captured_max) << ") | " << resp << " | "
       << (r.warp >= 0 ? detail::fmt("%.0f", r.warp) : std::string("-")) << " | "
       << detail::fmt("%.3f", r.rho_mean) << " / " << detail::fmt("%.3f", r.rho_min) << " | "
       << detail::fmt("%.0f%%", 100 * r.clamped) << " |\n";
  }
  md << "\nStride " << detail::fmt("%.1f", stride_len) << " cm, " << detail::fmt("%.2f", stride_s) << " s; speed "
     << detail::fmt("%.1f", speed) << " cm/s (the samples' mean); " << detail::fmt("%.0f", T)
     << " s per script at the model's " << detail::fmt("%.0f", 1 / m.frame_time())
     << " fps; accelerations: |second difference| of every body joint's position (toes "
        "included), cm per frame^2; warp: the degrees the orientation warp turned the body over "
        "the script, both ways.\n";
  out.table = md.str();
  write_file_atomic(s.out / "steer.md", out.table);
  return out;
}

std::vector<SteerInput> parse_steer_script(const std::string& text, const std::string& source,
                                           const std::vector<std::string>& declared_axes) {
  std::vector<SteerInput> out;
  auto trim = [](std::string t) {
    const auto a = t.find_first_not_of(" \t\r");
    if (a == std::string::npos) return std::string();
    return t.substr(a, t.find_last_not_of(" \t\r") - a + 1);
  };
  std::istringstream in(text.starts_with("\xEF\xBB\xBF") ? text.substr(3) : text);
  std::string line;
  int number = 0;
  bool header = false;
  SteerControl::Kind kind = SteerControl::Kind::Axes;
  std::vector<std::string> names;
  std::string declared_list;
  for (const std::string& a : declared_axes) declared_list += (declared_list.empty() ? "" : ",") + a;
  const std::size_t width = 3 + declared_axes.size();
  const std::string rows_are =
      "rows are 'time,forward,left', 'time,heading,speed' or 'time,x,z'" +
      (declared_list.empty() ? std::string() : ", optionally followed by " + declared_list);
  while (std::getline(in, line)) {
    ++number;
    const std::string where = source + ":" + std::to_string(number);
    line = trim(line);
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> f;
    for (std::size_t at = 0;;) {
      const auto comma = line.find(',', at);
      f.push_back(trim(line.substr(at, comma == std::string::npos ? comma : comma - at)));
      if (comma == std::string::npos || f.size() > width) break;
      at = comma + 1;
    }
    if (!header) {
      if (f.size() >= 3 && f[0] == "time" && f[1] == "forward" && f[2] == "left")
        kind = SteerControl::Kind::Axes;
      else if (f.size() >= 3 && f[0] == "time" && f[1] == "heading" && f[2] == "speed")
        kind = SteerControl::Kind::HeadingSpeed;
      else if (f.size() >= 3 && f[0] == "time" && f[1] == "x" && (f[2] == "z" || f[2] == "y"))
        kind = SteerControl::Kind::Target;
      else
        fail(where, "unknown header '" + printable(line) + "'",
             "the first line is 'time,forward,left' (the model's axes), 'time,heading,speed' "
             "(degrees, units per second) or 'time,x,z' / 'time,x,y' (a floor target)" +
                 (declared_list.empty() ? std::string()
                                        : ", then the declared axes " + declared_list));
      if (f.size() > 3) {
        const std::vector<std::string> extra(f.begin() + 3, f.end());
        if (extra != declared_axes)
          fail(where,
               "columns after the first three must be the model's declared axes" +
                   (declared_list.empty() ? std::string(" (it declares none)")
                                          : " (" + declared_list + ")") +
                   ", got '" + printable(line) + "'",
               "name every declared axis, in the model's order, or none");
      }
      names = f;
      header = true;
      continue;
    }
    if (f.size() != names.size())
      fail(where,
           "expected " + std::to_string(names.size()) + " comma-separated fields, got '" +
               printable(line) + "'",
           rows_are);
    std::vector<double> v(f.size());
    for (std::size_t k = 0; k < f.size(); ++k) {
      const auto r = std::from_chars(f[k].data(), f[k].data() + f[k].size(), v[k]);
      if (f[k].empty() || r.ec != std::errc() || r.ptr != f[k].data() + f[k].size() ||
          !std::isfinite(v[k]))
        fail(where, "'" + names[k] + "' is not a finite number: '" + printable(f[k]) + "'");
      if (std::abs(v[k]) > 1e9)
        fail(where, "'" + names[k] + "' = " + shortest(v[k]) + " is beyond +-1e9");
    }
    if (v[0] < 0) fail(where, "time " + shortest(v[0]) + " is negative");
    if (!out.empty() && v[0] < out.back().time)
      fail(where,
           "time " + shortest(v[0]) + " is before the previous row's " + shortest(out.back().time),
           "rows are in time order");
    SteerInput row;
    row.time = v[0];
    row.control.kind = kind;
    row.control.a = kind == SteerControl::Kind::HeadingSpeed ? v[1] * M_PI / 180 : v[1];
    row.control.b = v[2];
    row.declared.assign(v.begin() + 3, v.end());
    out.push_back(row);
  }
  if (!header)
    fail(source, "no header line",
         "start with 'time,forward,left', 'time,heading,speed' or 'time,x,z'");
  if (out.empty()) fail(source, "the script has no rows");
  return out;
}

SteerReport steer_script(std::shared_ptr<const Model> model, const SteerSettings& settings,
                         const std::vector<SteerInput>& script, double seconds, double fps) {
  const Model& m = *model;
  SteerReport r;
  r.run = run_steer(model, settings, script, seconds, fps);
  const Motion& mo = r.run.motion;
  const int br = m.body_root();
  const double dt = mo.frame_time;
  Synthesizer synth(model);
  std::size_t next = 0;
  for (std::size_t w = 0; w < r.run.switches.size(); ++w) {
    SteerWindowReport wr;
    wr.time = r.run.switches[w] * dt;
    while (next + 1 < script.size() && script[next + 1].time <= wr.time + 1e-9) ++next;
    wr.input = script[next].control;
    wr.requested = r.run.window_controls[w];
    wr.rho = r.run.window_rho[w];
    wr.clamped = r.run.window_clamped[w];
    wr.extrapolated = r.run.window_extrapolated[w];
    const Motion seg = synth.synthesize(r.run.window_axes[w], r.run.window_frames[w]);
    wr.declared = r.run.window_axes[w].tail(m.dimension() - 2);
    wr.frames = seg.frames;
    wr.achieved = extract_control(seg, m.extractor(), br, "window");
    if (wr.input.kind == SteerControl::Kind::Target) {
      const auto st = align::root_states(seg, br);
      wr.target_distance =
          std::hypot(st(seg.frames - 1, 0) - wr.input.a, st(seg.frames - 1, 1) - wr.input.b);
    }
    r.windows.push_back(wr);
  }
  if (auto feet = align::guess_feet(*m.skeleton())) {
    const FootSliding fs = foot_sliding(mo, {feet->left, feet->right});
    r.planted = fs.planted_per_contact();
    r.ankle = fs.per_contact();
    r.contacts = fs.planted_contacts;
  }
  r.jitter = jitter(mo, br);
  double frames = 0, jsum = 0;
  for (int f : r.run.switches) {
    const int lo = std::max(0, f - 2), hi = std::min(mo.frames, f + 3);
    if (hi - lo < 3) continue;
    jsum += (hi - lo - 2) * jitter(slice(mo, lo, hi), br);
    frames += hi - lo - 2;
  }
  r.switch_jitter = frames > 0 ? jsum / frames : 0;
  r.reference_jitter = jitter(m.reference_motion(), br);
  const auto acc = joint_accelerations(mo, br);
  r.p99 = percentile(acc, 0.99);
  r.largest = acc.empty() ? 0 : *std::max_element(acc.begin(), acc.end());
  double sum = 0;
  for (double v : r.run.rho) sum += v, r.rho_min = std::min(r.rho_min, v);
  r.rho_mean = r.run.rho.empty() ? 0 : sum / r.run.rho.size();
  double cl = 0;
  for (char c : r.run.clamped) cl += c;
  r.clamped = r.run.clamped.empty() ? 0 : cl / r.run.clamped.size();
  // The requested path: the targets in turn, or the headings walked at their speeds.
  const UpAxis up = m.skeleton()->up();
  const Vec3 upv = up_vector(up), fw = forward_vector(up), left = upv.cross(fw);
  Eigen::Vector2d p = settings.start.floor;
  r.requested.push_back(p);
  for (std::size_t k = 0; k < script.size(); ++k) {
    const SteerControl& c = script[k].control;
    const double t1 = k + 1 < script.size() ? script[k + 1].time : seconds;
    if (c.kind == SteerControl::Kind::Target) {
      r.requested.emplace_back(c.a, c.b);
    } else if (c.kind == SteerControl::Kind::HeadingSpeed) {
      const Vec3 d = yaw_rotation(c.a, upv) * fw;
      const Eigen::Vector2d d2 =
          up == UpAxis::Y ? Eigen::Vector2d(d.x(), d.z()) : Eigen::Vector2d(d.x(), d.y());
      p += std::max(0.0, std::min(t1, seconds) - script[k].time) * std::abs(c.b) * d2;
      r.requested.push_back(p);
    }
  }
  (void)left;
  if (r.requested.size() < 2) {  // axes: the body root's own track
    r.requested.clear();
    const auto st = align::root_states(mo, br);
    for (int f = 0; f < mo.frames; f += 5) r.requested.emplace_back(st(f, 0), st(f, 1));
  }
  return r;
}

void save_steer_plot(const SteerReport& report, const Model& model,
                     const std::filesystem::path& file, const std::string& title) {
  chain::ChainResult c;
  c.motion = report.run.motion;
  c.requested = report.requested;
  // Each blend spans the stride after its window starts (the marker is its middle).
  const double stride = (model.frames() - 1.0) / model.extractor().gait_strides *
                        model.frame_time() / report.run.motion.frame_time;
  for (int f : report.run.switches) c.joins.emplace_back(f, f + static_cast<int>(stride));
  chain::save_plot(c, model, file, title);
}

}  // namespace gmi::eval
