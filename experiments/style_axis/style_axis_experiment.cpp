// Experiment of issue 30 (not a timing benchmark): the style axis's three misses, on the 74 walks
// of gmi demo --walk --style (24 exhausted, 26 normal, 24 active; the manifest the demo writes).
//
// 1. oracle: can ANY blend of the extremes (exhausted and active) be a normal walk? For each
//    normal walk, on the 74 walks' aligned timeline (one SampleSet, one reference), the blend
//    weights of the samples' pose vectors are fitted knowing the truth: non-negative, summing to
//    one, to the canonical positions of every joint after decoding (projected Gauss-Newton, the
//    convex joints oracle of experiments/oracle_blend), per aligned frame and time-invariant; the
//    blend goes through Synthesizer::synthesize_poses of the 74-walk per-pose model and is judged
//    by the demo's pose error (sample_pose_error) against the captured walk. The same oracle over
//    the other normal walks and over all 73 others, the captured walk's own pose vectors decoded
//    (the floor of the judge), and the leave-one-out with all three styles beside it. Then the best
//    single style label: the extremes-only per-pose model (the demo's: its own sample set and
//    choices) synthesized at every normal walk's (forward, left, e) for e = 0, 0.05, ..., 1. Then
//    what the normal walks share with each style: per style mean (sd) of speed, cadence, step
//    length, trunk inclination, duration; the style's linear fit of cadence and trunk on (forward,
//    left) at the normal walks' own displacements; the BVH rest offsets of every clip.
// 2. cadence: each style's cadence over its clips (mean, sd, bootstrap 95% interval of the mean,
//    2000 resamples), its linear fit on (forward, left) at the demo's displacement (210, 0) with a
//    bootstrap interval, each style's own per-pose model (a 2D manifest of its clips) at that
//    displacement, and the 74-walk model's energies 0..1 there with their jackknife standard error
//    (the 74 leave-one-out models, the full model's choices held).
// 3. ankle: foot contacts of the captured walks and of the leave-one-out per-pose motions (locked
//    and raw), per style: contact runs per motion, frames per run, the ankle's travel per run and
//    where in the run it travels; the window's length against the capture's; a figure of the left
//    ankle's height, speed and floor track in its contacts (OUT/ankle.png).
//
//   build/release/experiments/style_axis/gmi_experiment_style_axis [DATA [OUT]]
// DATA: the Bandai clips (default ../shared/data/mocap/bandai-namco-research-motiondataset, from
// the repository's root); OUT: the scratch folder (default a per-process folder in the system's
// temporary folder), where the manifest and the figure are written.

#include <unistd.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <numeric>
#include <string>
#include <vector>

#include "gmi/align/contacts.hpp"
#include "gmi/align/facing.hpp"
#include "gmi/align/foot_lock.hpp"
#include "gmi/align/root.hpp"
#include "gmi/core/io.hpp"
#include "gmi/eval/demo.hpp"
#include "gmi/eval/evaluate.hpp"
#include "gmi/gen/random.hpp"
#include "gmi/interp/builder.hpp"
#include "gmi/interp/manifest.hpp"
#include "gmi/interp/sample_set.hpp"
#include "gmi/metrics/foot_sliding.hpp"
#include "gmi/metrics/motion_metrics.hpp"
#include "gmi/motion/bvh_io.hpp"
#include "gmi/plot/plot.hpp"
#include "gmi/runtime/synthesizer.hpp"
#include "weight_fit.hpp"

namespace fs = std::filesystem;
using gmi::Motion;
using gmi::SampleSet;

namespace {

constexpr const char* kStyle[] = {"exhausted", "normal", "active"};


// Every joint's position taken relative to joint floor_root's floor position (as the judge's
// pose error removes the body root's floor position); floor_root < 0: unchanged.
void remove_floor(Eigen::Ref<Eigen::VectorXd> pos, int floor_root, const gmi::Vec3& up) {
  if (floor_root < 0) return;
  gmi::Vec3 r = pos.segment<3>(3 * floor_root);
  r -= r.dot(up) * up;
  for (Eigen::Index j = 0; j < pos.size() / 3; ++j) pos.segment<3>(3 * j) -= r;
}

// Convex weights (>= 0, sum 1) over the rows `rows` of the pose vectors, fitted to the target
// joint positions of frames [t0, t1] (gmi::bench::fit_convex_weights, with this experiment's
// settings). floor_root >= 0: positions relative to that joint's floor position (remove_floor);
// the target must be too.
Eigen::VectorXd convex_fit(gmi::bench::AlignedPoser& poser, const SampleSet& s,
                           const std::vector<int>& rows,
                           const std::vector<Eigen::VectorXd>& target, int t0, int t1,
                           int floor_root = -1) {
  const gmi::Vec3 up = gmi::up_vector(s.skeleton->up());
  const int N = static_cast<int>(rows.size());
  const int F = static_cast<int>(target[0].size());
  const int R = F * (t1 - t0 + 1);
  std::vector<Eigen::MatrixXd> V(static_cast<std::size_t>(t1 - t0 + 1));
  for (int t = t0; t <= t1; ++t) {
    Eigen::MatrixXd& v = V[static_cast<std::size_t>(t - t0)];
    v.resize(N, s.channels());
    for (int i = 0; i < N; ++i) v.row(i) = s.values[t].row(rows[i]);
  }
  Eigen::VectorXd pos(F), q;
  auto residual = [&](const Eigen::VectorXd& ww, Eigen::VectorXd& out) {
    for (int t = t0; t <= t1; ++t) {
      q = V[static_cast<std::size_t>(t - t0)].transpose() * ww;
      poser.positions(t, q, pos);
      remove_floor(pos, floor_root, up);
      out.segment(F * (t - t0), F) = pos - target[t];
    }
  };
  gmi::bench::ConvexFitSettings fit;
  fit.steps = 25;
  fit.fista = 200;
  fit.tolerance = 1e-8;
  fit.power_iteration = false;
  return gmi::bench::fit_convex_weights(residual, R, Eigen::VectorXd::Constant(N, 1.0 / N), fit);
}

double mean(const std::vector<double>& v) {
  return v.empty() ? 0 : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}
double sd(const std::vector<double>& v) {
  const double m = mean(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return v.size() > 1 ? std::sqrt(s / static_cast<double>(v.size() - 1)) : 0;
}

// Bootstrap 95% interval (percentiles, 2000 resamples) of stat over resamples of n items.
template <class Stat>
std::pair<double, double> bootstrap(int n, Stat stat, std::uint64_t seed) {
  gmi::gen::SplitMix64 rng{seed};
  std::vector<double> out;
  std::vector<int> idx(static_cast<std::size_t>(n));
  for (int b = 0; b < 2000; ++b) {
    for (int& i : idx) i = static_cast<int>(rng.uniform() * n);
    out.push_back(stat(idx));
  }
  std::sort(out.begin(), out.end());
  return {out[50], out[1949]};
}

// Least squares y ~ 1 + forward + left over the items idx, evaluated at (f, l).
double linear_at(const std::vector<int>& idx, const Eigen::MatrixXd& ctl,
                 const std::vector<double>& y, double f, double l) {
  const int n = static_cast<int>(idx.size());
  Eigen::MatrixXd X(n, 3);
  Eigen::VectorXd b(n);
  for (int k = 0; k < n; ++k) {
    X.row(k) << 1, ctl(idx[k], 0), ctl(idx[k], 1);
    b[k] = y[static_cast<std::size_t>(idx[k])];
  }
  const Eigen::Vector3d beta = X.completeOrthogonalDecomposition().solve(b);
  return beta[0] + beta[1] * f + beta[2] * l;
}

// Contact runs of one joint (foot_sliding's rule: within `height` of its lowest height, slower
// than `speed` horizontally, runs of at least 2 frames).
struct Run {
  int first = 0, end = 0;
  double travel = 0;      // horizontal path length over the run
  double first_half = 0;  // of which over the run's first half
};
std::vector<Run> runs_of(const Motion& m, int j, std::vector<char>* flags = nullptr) {
  const Eigen::MatrixXd p = gmi::joint_positions(m);
  const gmi::Vec3 up = gmi::up_vector(m.skeleton->up());
  const double scale = gmi::align::body_scale(*m.skeleton);
  const int F = m.frames;
  auto pos = [&](int f) { return gmi::Vec3(p.block<1, 3>(f, 3 * j).transpose()); };
  auto hor = [&](const gmi::Vec3& v) { return gmi::Vec3(v - v.dot(up) * up); };
  double lowest = INFINITY;
  for (int f = 0; f < F; ++f) lowest = std::min(lowest, pos(f).dot(up));
  std::vector<char> c(static_cast<std::size_t>(F));
  for (int f = 0; f < F; ++f) {
    const int a = std::max(0, f - 1), b = std::min(F - 1, f + 1);
    const double speed = hor(pos(b) - pos(a)).norm() / ((b - a) * m.frame_time);
    c[static_cast<std::size_t>(f)] = pos(f).dot(up) <= lowest + 8 * scale && speed < 30 * scale;
  }
  if (flags) *flags = c;
  std::vector<Run> out;
  for (int f = 0; f < F;) {
    if (!c[static_cast<std::size_t>(f)]) {
      ++f;
      continue;
    }
    int e = f;
    while (e < F && c[static_cast<std::size_t>(e)]) ++e;
    if (e - f >= 2) {
      Run r{f, e, 0, 0};
      for (int g = f + 1; g < e; ++g) {
        const double d = hor(pos(g) - pos(g - 1)).norm();
        r.travel += d;
        if (2 * (g - f) <= e - f) r.first_half += d;
      }
      out.push_back(r);
    }
    f = e;
  }
  return out;
}

struct RunStats {
  int motions = 0, runs = 0, frames = 0, stances = 0, stance_frames = 0;
  double travel = 0, first_half = 0, length_ratio = 0, stance_travel = 0;
  void add(const Motion& m, const std::vector<int>& feet, double captured_frames) {
    ++motions;
    const Eigen::MatrixXd p = gmi::joint_positions(m);
    const gmi::Vec3 up = gmi::up_vector(m.skeleton->up());
    for (int j : feet) {
      std::vector<char> ankle, toe;
      for (const Run& r : runs_of(m, j, &ankle)) {
        ++runs;
        frames += r.end - r.first;
        travel += r.travel;
        first_half += r.first_half;
      }
      // The stance: frames where the ankle or the toe is in contact (foot_sliding's planted
      // runs), and the ankle's travel over it, heel strike to toe-off.
      runs_of(m, gmi::align::toe_of(*m.skeleton, j), &toe);
      for (int f = 0; f < m.frames;) {
        if (!(ankle[f] || toe[f])) {
          ++f;
          continue;
        }
        int e = f;
        while (e < m.frames && (ankle[e] || toe[e])) ++e;
        if (e - f >= 2) {
          ++stances;
          stance_frames += e - f;
          for (int g = f + 1; g < e; ++g) {
            gmi::Vec3 d = (p.block<1, 3>(g, 3 * j) - p.block<1, 3>(g - 1, 3 * j)).transpose();
            stance_travel += (d - d.dot(up) * up).norm();
          }
        }
        f = e;
      }
    }
    length_ratio += m.frames / captured_frames;
  }
  void print(const char* name) const {
    std::printf("  %-34s runs/motion %.2f | frames/run %.1f | ankle travel/run %.2f cm (first half "
                "%.2f) | length / capture's %.3f\n",
                name, static_cast<double>(runs) / motions, static_cast<double>(frames) / runs,
                travel / runs, first_half / runs, length_ratio / motions);
    std::printf("  %-34s stances/motion %.2f | frames/stance %.1f | ankle travel/stance %.2f cm | "
                "ankle travel in its runs per motion %.2f cm\n",
                "", static_cast<double>(stances) / motions,
                static_cast<double>(stance_frames) / stances, stance_travel / stances,
                travel / motions);
  }
};

}  // namespace

int main(int argc, char** argv) {
  const fs::path data =
      argc > 1 ? fs::path(argv[1]) : fs::path("../shared/data/mocap/bandai-namco-research-motiondataset");
  const fs::path out = argc > 2 ? fs::path(argv[2])
                                : fs::temp_directory_path() /
                                      ("gmi_experiment_style_axis_" + std::to_string(getpid()));
  fs::create_directories(out);
  gmi::SilentProgress quiet;
  const fs::path mpath = out / "walk-style.toml";
  gmi::write_file_atomic(mpath, gmi::eval::walk_style_manifest_text(data));
  const gmi::Manifest manifest = gmi::load_manifest(mpath);
  const SampleSet s = gmi::prepare_samples(manifest, quiet);
  const int N = s.size(), T = s.frames();
  const gmi::Skeleton& sk = *s.skeleton;
  const int root = s.body_root;
  const int left = gmi::align::resolve_foot(sk, "left"), right = gmi::align::resolve_foot(sk, "right");
  const std::vector<int> feet{left, right};
  const int neck = *sk.find("Neck");
  std::vector<int> style(static_cast<std::size_t>(N)), by[3], extremes, normal;
  for (int i = 0; i < N; ++i) {
    style[static_cast<std::size_t>(i)] = gmi::eval::style_index(s.controls(i, 2));
    by[style[static_cast<std::size_t>(i)]].push_back(i);
    (style[static_cast<std::size_t>(i)] == 1 ? normal : extremes).push_back(i);
  }
  std::printf("%d walks (%zu exhausted, %zu normal, %zu active), %d aligned frames, reference %s\n",
              N, by[0].size(), by[1].size(), by[2].size(), T, s.names[static_cast<std::size_t>(s.reference)].c_str());

  // The 74-walk per-pose model, its choices by leave-one-out as the demo's.
  gmi::BuildSettings full = gmi::BuildSettings::from(manifest);
  full.mode = gmi::Mode::PerPose;
  gmi::BuildReport rep;
  const auto model = gmi::build_model(s, full, quiet, &rep);
  std::printf("74-walk model: axis factors %g, %g, %g, p = %s\n", rep.axis_factors[0],
              rep.axis_factors[1], rep.axis_factors[2], rep.shape.name().c_str());
  gmi::BuildSettings held = full;
  held.anisotropy = false;
  held.axis_factors = rep.axis_factors;
  held.variogram.p.fixed = rep.shape;

  // Per-walk measures of the captured windows.
  std::vector<double> cadence(static_cast<std::size_t>(N)), step(static_cast<std::size_t>(N)),
      trunk(static_cast<std::size_t>(N)), speed(static_cast<std::size_t>(N)),
      duration(static_cast<std::size_t>(N));
  for (int i = 0; i < N; ++i) {
    const Motion& c = s.clips[static_cast<std::size_t>(i)];
    const gmi::eval::GaitMeasures g = gmi::eval::gait_measures(c, root, left, neck);
    cadence[static_cast<std::size_t>(i)] = g.cadence;
    step[static_cast<std::size_t>(i)] = g.step_length;
    trunk[static_cast<std::size_t>(i)] = g.trunk;
    duration[static_cast<std::size_t>(i)] = (c.frames - 1) * c.frame_time;
    speed[static_cast<std::size_t>(i)] =
        s.controls.row(i).head<2>().norm() / duration[static_cast<std::size_t>(i)];
  }

  // ---------------------------------------------------------------- 1. the oracle
  std::printf("\n## 1. the middle style from the extremes: what any blend can reach\n");
  {
    gmi::Synthesizer syn(model);
    gmi::bench::AlignedPoser poser(syn);
    const int F = 3 * sk.size();
    std::vector<Eigen::VectorXd> target(static_cast<std::size_t>(T), Eigen::VectorXd(F));
    enum { kSelf, kExtFrame, kExtFloor, kExtStatic, kExtAffine, kNormFrame, kAllFrame, kK };
    const char* names[kK] = {"the captured walk's own pose vectors decoded",
                             "convex oracle over the 48 extremes, per frame",
                             "the same, fitted with the body root's floor position removed",
                             "convex oracle over the 48 extremes, time-invariant",
                             "affine oracle (any sign) over the 48 extremes, per frame",
                             "convex oracle over the 25 other normal walks, per frame",
                             "convex oracle over all 73 others, per frame"};
    std::vector<std::vector<double>> err(kK);
    std::vector<double> active_mass, active_mass_static, normal_mass_all;
    Eigen::MatrixXd P(s.channels(), T);
    for (int x : normal) {
      for (int t = 0; t < T; ++t) poser.positions(t, s.values[t].row(x).transpose(), target[t]);
      auto judge = [&](auto weights_of, const std::vector<int>& rows) {
        for (int t = 0; t < T; ++t) {
          const Eigen::VectorXd& w = weights_of(t);
          P.col(t).setZero();
          for (std::size_t k = 0; k < rows.size(); ++k)
            P.col(t) += w[static_cast<Eigen::Index>(k)] * s.values[t].row(rows[k]).transpose();
        }
        return gmi::sample_pose_error(s, syn.synthesize_poses(P), x);
      };
      for (int t = 0; t < T; ++t) P.col(t) = s.values[t].row(x).transpose();
      err[kSelf].push_back(gmi::sample_pose_error(s, syn.synthesize_poses(P), x));
      std::vector<Eigen::VectorXd> wf(static_cast<std::size_t>(T));
      // wf: the per-frame convex oracle over `rows`; returns the mean weight it puts on the walks
      // of style `of_style` (-1: none).
      auto fit_frames = [&](const std::vector<int>& rows, int of_style) {
        double mass = 0;
        for (int t = 0; t < T; ++t) {
          wf[static_cast<std::size_t>(t)] = convex_fit(poser, s, rows, target, t, t);
          for (std::size_t k = 0; k < rows.size(); ++k)
            if (style[static_cast<std::size_t>(rows[k])] == of_style)
              mass += wf[static_cast<std::size_t>(t)][static_cast<Eigen::Index>(k)] / T;
        }
        return mass;
      };
      active_mass.push_back(fit_frames(extremes, 2));
      err[kExtFrame].push_back(judge([&](int t) -> const Eigen::VectorXd& { return wf[static_cast<std::size_t>(t)]; }, extremes));
      {
        // Any sign, sum 1 (extrapolation allowed): Gauss-Newton from the convex weights.
        std::vector<Eigen::VectorXd> wa(static_cast<std::size_t>(T));
        Eigen::VectorXd pos(F), q;
        for (int t = 0; t < T; ++t) {
          Eigen::MatrixXd V(extremes.size(), s.channels());
          for (std::size_t k = 0; k < extremes.size(); ++k) V.row(static_cast<Eigen::Index>(k)) = s.values[t].row(extremes[k]);
          auto residual = [&](const Eigen::VectorXd& ww, Eigen::VectorXd& o) {
            q = V.transpose() * ww;
            poser.positions(t, q, pos);
            o = pos - target[static_cast<std::size_t>(t)];
          };
          wa[static_cast<std::size_t>(t)] =
              gmi::bench::fit_blend_weights(residual, F, wf[static_cast<std::size_t>(t)]);
        }
        err[kExtAffine].push_back(judge([&](int t) -> const Eigen::VectorXd& { return wa[static_cast<std::size_t>(t)]; }, extremes));
      }
      {
        const gmi::Vec3 up = gmi::up_vector(sk.up());
        std::vector<Eigen::VectorXd> tf = target;
        for (Eigen::VectorXd& v : tf) remove_floor(v, root, up);
        std::vector<Eigen::VectorXd> wr(static_cast<std::size_t>(T));
        for (int t = 0; t < T; ++t)
          wr[static_cast<std::size_t>(t)] = convex_fit(poser, s, extremes, tf, t, t, root);
        err[kExtFloor].push_back(judge([&](int t) -> const Eigen::VectorXd& { return wr[static_cast<std::size_t>(t)]; }, extremes));
      }
      const Eigen::VectorXd ws = convex_fit(poser, s, extremes, target, 0, T - 1);
      double ams = 0;
      for (std::size_t k = 0; k < extremes.size(); ++k)
        if (style[static_cast<std::size_t>(extremes[k])] == 2) ams += ws[static_cast<Eigen::Index>(k)];
      active_mass_static.push_back(ams);
      err[kExtStatic].push_back(judge([&](int) -> const Eigen::VectorXd& { return ws; }, extremes));
      std::vector<int> others_normal, others;
      for (int i : normal)
        if (i != x) others_normal.push_back(i);
      for (int i = 0; i < N; ++i)
        if (i != x) others.push_back(i);
      fit_frames(others_normal, -1);
      err[kNormFrame].push_back(judge([&](int t) -> const Eigen::VectorXd& { return wf[static_cast<std::size_t>(t)]; }, others_normal));
      normal_mass_all.push_back(fit_frames(others, 1));
      err[kAllFrame].push_back(judge([&](int t) -> const Eigen::VectorXd& { return wf[static_cast<std::size_t>(t)]; }, others));
      std::fflush(stdout);
    }
    // The leave-one-out with all three styles (the demo's per-pose row for normal).
    const gmi::LooResult loo = gmi::leave_one_out(s, held, feet, {}, quiet, normal);
    std::printf("pose error (cm) of the 26 normal walks, mean (max):\n");
    for (int k = 0; k < kK; ++k)
      std::printf("  %-58s %.2f (%.2f)\n", names[k], mean(err[k]),
                  *std::max_element(err[k].begin(), err[k].end()));
    std::printf("  %-58s %.2f\n", "per-pose leave-one-out, all three styles present",
                loo.mean_pose_error);
    std::printf("  1.5 x that: %.2f; the extremes' best oracle (%.2f) is %.2f x it\n",
                1.5 * loo.mean_pose_error, std::min(mean(err[kExtFrame]), mean(err[kExtFloor])),
                std::min(mean(err[kExtFrame]), mean(err[kExtFloor])) / loo.mean_pose_error);
    std::printf("  the extremes' oracle weights: mass on the active walks %.2f per frame (min "
                "%.2f, max %.2f), %.2f time-invariant; all-73 oracle's mass on normal walks %.2f\n",
                mean(active_mass), *std::min_element(active_mass.begin(), active_mass.end()),
                *std::max_element(active_mass.begin(), active_mass.end()), mean(active_mass_static),
                mean(normal_mass_all));

    // The best single label: the demo's extremes-only model (its own sample set and choices).
    gmi::Manifest ext = manifest;
    ext.clips.clear();
    for (const auto& c : manifest.clips)
      if (gmi::eval::style_index(c.declared_values.at(0)) != 1) ext.clips.push_back(c);
    ext.groups.clear();
    const SampleSet es = gmi::prepare_samples(ext, quiet);
    gmi::BuildSettings eb = gmi::BuildSettings::from(ext);
    eb.mode = gmi::Mode::PerPose;
    gmi::BuildReport erep;
    gmi::Synthesizer esyn(gmi::build_model(es, eb, quiet, &erep));
    std::printf("extremes-only model (its own alignment): axis factors %g, %g, %g, p = %s\n",
                erep.axis_factors[0], erep.axis_factors[1], erep.axis_factors[2],
                erep.shape.name().c_str());
    std::printf("  label e | mean pose error of the normal walks at (forward, left, e) cm | "
                "cadence (captured normal mean %.1f) | trunk deg (captured %.1f)\n",
                mean([&] { std::vector<double> v; for (int i : normal) v.push_back(cadence[static_cast<std::size_t>(i)]); return v; }()),
                mean([&] { std::vector<double> v; for (int i : normal) v.push_back(trunk[static_cast<std::size_t>(i)]); return v; }()));
    std::vector<double> best(normal.size(), INFINITY);
    std::vector<double> best_e(normal.size(), 0);
    double best_mean = INFINITY, best_label = 0;
    for (int k = 0; k <= 20; ++k) {
      const double e = k / 20.0;
      std::vector<double> pe, cad, tr;
      for (std::size_t n = 0; n < normal.size(); ++n) {
        const int x = normal[n];
        Eigen::Vector3d c = s.controls.row(x).transpose();
        c[2] = e;
        const Motion m = esyn.synthesize(c);
        pe.push_back(gmi::sample_pose_error(s, m, x));
        const gmi::eval::GaitMeasures g = gmi::eval::gait_measures(m, root, left, neck);
        cad.push_back(g.cadence);
        tr.push_back(g.trunk);
        if (pe.back() < best[n]) best[n] = pe.back(), best_e[n] = e;
      }
      if (mean(pe) < best_mean) best_mean = mean(pe), best_label = e;
      std::printf("  %4.2f | %.2f | %.1f | %.1f\n", e, mean(pe), mean(cad), mean(tr));
    }
    std::printf("  best common label %.2f: %.2f cm (%.2f x the leave-one-out); each walk at its own "
                "best label: %.2f cm (labels %.2f-%.2f, mean %.2f)\n",
                best_label, best_mean, best_mean / loo.mean_pose_error, mean(best),
                *std::min_element(best_e.begin(), best_e.end()),
                *std::max_element(best_e.begin(), best_e.end()), mean(best_e));

    // What the normal walks share with each style.
    std::printf("\nper style, mean (sd) over its clips: speed cm/s | cadence steps/min | step length "
                "cm | trunk deg | window s | forward cm | left cm\n");
    for (int k = 0; k < 3; ++k) {
      auto col = [&](const std::vector<double>& v) {
        std::vector<double> o;
        for (int i : by[k]) o.push_back(v[static_cast<std::size_t>(i)]);
        return o;
      };
      std::vector<double> fw, lf;
      for (int i : by[k]) fw.push_back(s.controls(i, 0)), lf.push_back(s.controls(i, 1));
      std::printf("  %-9s | %.1f (%.1f) | %.1f (%.1f) | %.1f (%.1f) | %.2f (%.2f) | %.2f (%.2f) | "
                  "%.0f (%.0f) | %.0f (%.0f)\n",
                  kStyle[k], mean(col(speed)), sd(col(speed)), mean(col(cadence)), sd(col(cadence)),
                  mean(col(step)), sd(col(step)), mean(col(trunk)), sd(col(trunk)),
                  mean(col(duration)), sd(col(duration)), mean(fw), sd(fw), mean(lf), sd(lf));
    }
    std::printf("each style's linear fit on (forward, left) at the 26 normal walks' own "
                "displacements, mean over them: cadence | trunk deg | step length cm (normal "
                "captured: %.1f | %.2f | %.1f)\n",
                [&] { double a = 0; for (int i : normal) a += cadence[static_cast<std::size_t>(i)]; return a / normal.size(); }(),
                [&] { double a = 0; for (int i : normal) a += trunk[static_cast<std::size_t>(i)]; return a / normal.size(); }(),
                [&] { double a = 0; for (int i : normal) a += step[static_cast<std::size_t>(i)]; return a / normal.size(); }());
    for (int k : {0, 2}) {
      double c = 0, tr = 0, st = 0;
      for (int x : normal) {
        c += linear_at(by[k], s.controls, cadence, s.controls(x, 0), s.controls(x, 1)) / normal.size();
        tr += linear_at(by[k], s.controls, trunk, s.controls(x, 0), s.controls(x, 1)) / normal.size();
        st += linear_at(by[k], s.controls, step, s.controls(x, 0), s.controls(x, 1)) / normal.size();
      }
      std::printf("  %-9s | %.1f | %.2f | %.1f\n", kStyle[k], c, tr, st);
    }

    // The skeletons: every clip's BVH rest offsets against the first clip's.
    const Motion first = gmi::load_bvh(manifest.clips.front().file);
    double worst[3] = {0, 0, 0};
    for (std::size_t c = 0; c < manifest.clips.size(); ++c) {
      const Motion m = gmi::load_bvh(manifest.clips[c].file);
      const int k = gmi::eval::style_index(manifest.clips[c].declared_values.at(0));
      // Below the Hips (the Root's offset is 0, the Hips' is where the take starts: its channels
      // override it).
      for (int j = 2; j < m.skeleton->size(); ++j)
        worst[k] = std::max(worst[k], (m.skeleton->joint(j).offset - first.skeleton->joint(j).offset).norm());
    }
    std::printf("\nBVH rest offsets against %s's: largest |offset difference| over the joints below the Hips and "
                "the clips of each style: exhausted %.4g, normal %.4g, active %.4g cm (the left "
                "foot's offset from its parent in the first clip: %.2f cm)\n",
                manifest.clips.front().name.c_str(), worst[0], worst[1], worst[2],
                first.skeleton->joint(gmi::align::resolve_foot(*first.skeleton, "left")).offset.norm());
  }

  // ---------------------------------------------------------------- 2. cadence
  std::printf("\n## 2. cadence at the resolution of the styles\n");
  const Eigen::Vector2d at(210, 0);
  {
    std::printf("per style: cadence steps/min over its clips: mean, sd, bootstrap 95%% of the mean | "
                "linear fit on (forward, left) at (210, 0), bootstrap 95%% | 5 clips nearest (210, 0), mean\n");
    for (int k = 0; k < 3; ++k) {
      const std::vector<int>& I = by[k];
      const int n = static_cast<int>(I.size());
      std::vector<double> v;
      for (int i : I) v.push_back(cadence[static_cast<std::size_t>(i)]);
      const auto ci = bootstrap(n, [&](const std::vector<int>& idx) {
        double a = 0;
        for (int i : idx) a += v[static_cast<std::size_t>(i)];
        return a / n;
      }, 11 + k);
      const double fit = linear_at(I, s.controls, cadence, at[0], at[1]);
      const auto fci = bootstrap(n, [&](const std::vector<int>& idx) {
        std::vector<int> rows;
        for (int i : idx) rows.push_back(I[static_cast<std::size_t>(i)]);
        return linear_at(rows, s.controls, cadence, at[0], at[1]);
      }, 21 + k);
      std::vector<std::pair<double, int>> d;
      for (int i : I) d.emplace_back((s.controls.row(i).head<2>().transpose() - at).norm(), i);
      std::sort(d.begin(), d.end());
      double near = 0;
      for (int q = 0; q < 5; ++q) near += cadence[static_cast<std::size_t>(d[static_cast<std::size_t>(q)].second)] / 5;
      std::printf("  %-9s %.1f, sd %.1f, [%.1f, %.1f] | %.1f [%.1f, %.1f] | %.1f\n", kStyle[k],
                  mean(v), sd(v), ci.first, ci.second, fit, fci.first, fci.second, near);
    }
    // Each style's own per-pose model (a 2D manifest of its clips), at (210, 0).
    std::printf("each style's own per-pose model (forward, left; its own alignment and choices) at "
                "(210, 0): cadence of the window (whole frames) | step length | trunk | jackknife se of the "
                "cadence from the predicted length\n");
    for (int k = 0; k < 3; ++k) {
      const gmi::Manifest one = gmi::eval::one_style_manifest(manifest, k);
      const SampleSet os = gmi::prepare_samples(one, quiet);
      gmi::BuildSettings ob = gmi::BuildSettings::from(one);
      ob.mode = gmi::Mode::PerPose;
      gmi::BuildReport orep;
      const auto om = gmi::build_model(os, ob, quiet, &orep);
      gmi::Synthesizer osyn(om);
      const gmi::eval::GaitMeasures g =
          gmi::eval::gait_measures(osyn.synthesize(at), os.body_root, left, neck);
      const double continuous = 60.0 * 4 / (osyn.predicted_length() * om->frame_time());
      gmi::BuildSettings oh = ob;
      oh.anisotropy = false;
      oh.axis_factors = orep.axis_factors;
      oh.variogram.p.fixed = orep.shape;
      std::vector<double> jk;
      for (int i = 0; i < os.size(); ++i) {
        oh.subset.clear();
        for (int q = 0; q < os.size(); ++q)
          if (q != i) oh.subset.push_back(q);
        gmi::Synthesizer js(gmi::build_model(os, oh, quiet));
        js.synthesize(at);
        jk.push_back(60.0 * 4 / (js.predicted_length() * om->frame_time()));
      }
      const double n = jk.size();
      const double se = std::sqrt((n - 1) / n) * sd(jk) * std::sqrt((n - 1));
      std::printf("  %-9s %.1f (from the predicted length %.2f) | %.1f | %.2f | %.2f\n", kStyle[k],
                  g.cadence, continuous, g.step_length, g.trunk, se);
    }
  }

  // The 74-walk model's energies at (210, 0) with their jackknife standard error, and the
  // leave-one-out motions for part 3, from the same 74 fold models.
  std::vector<Motion> loo_locked(static_cast<std::size_t>(N)), loo_raw(static_cast<std::size_t>(N));
  {
    const std::vector<double> energies{0, 0.25, 0.5, 0.75, 1};
    std::vector<std::vector<double>> jk(energies.size());
    for (int x = 0; x < N; ++x) {
      gmi::BuildSettings b = held;
      for (int q = 0; q < N; ++q)
        if (q != x) b.subset.push_back(q);
      gmi::Synthesizer syn(gmi::build_model(s, b, quiet));
      for (std::size_t k = 0; k < energies.size(); ++k) {
        syn.synthesize(Eigen::Vector3d(at[0], at[1], energies[k]));
        jk[k].push_back(60.0 * 4 / (syn.predicted_length() * model->frame_time()));
      }
      loo_locked[static_cast<std::size_t>(x)] = syn.synthesize(s.controls.row(x).transpose());
      syn.set_foot_lock(false);
      loo_raw[static_cast<std::size_t>(x)] = syn.synthesize(s.controls.row(x).transpose());
    }
    gmi::Synthesizer syn(model);
    std::printf("the 74-walk model at (210, 0): energy | cadence of the window (whole frames; "
                "frames - 1) | cadence from the predicted length | its jackknife se (74 folds)\n");
    for (std::size_t k = 0; k < energies.size(); ++k) {
      const double n = N;
      const double se = std::sqrt((n - 1) / n) * sd(jk[k]) * std::sqrt(n - 1);
      const Motion m = syn.synthesize(Eigen::Vector3d(at[0], at[1], energies[k]));
      std::printf("  %.2f | %.1f (%d) | %.2f | %.2f\n", energies[k],
                  gmi::eval::gait_measures(m, root, left, neck).cadence, m.frames - 1,
                  60.0 * 4 / (syn.predicted_length() * model->frame_time()), se);
    }
  }

  // ---------------------------------------------------------------- 3. the ankle
  std::printf("\n## 3. the ankle's contacts, per style (both feet; foot_sliding's rule)\n");
  for (int k = 0; k < 3; ++k) {
    std::printf(" %s:\n", kStyle[k]);
    RunStats cap, lk, raw;
    gmi::FootSliding fc, fl, fr;
    for (int i : by[k]) {
      const Motion& c = s.clips[static_cast<std::size_t>(i)];
      cap.add(c, feet, c.frames);
      lk.add(loo_locked[static_cast<std::size_t>(i)], feet, c.frames);
      raw.add(loo_raw[static_cast<std::size_t>(i)], feet, c.frames);
      fc += gmi::foot_sliding(c, feet);
      fl += gmi::foot_sliding(loo_locked[static_cast<std::size_t>(i)], feet);
      fr += gmi::foot_sliding(loo_raw[static_cast<std::size_t>(i)], feet);
    }
    cap.print("captured");
    lk.print("leave-one-out per-pose, locked");
    raw.print("leave-one-out per-pose, raw");
    for (int bf : {0, 2, 4})
      for (bool toes : {true, false}) {
        RunStats v;
        gmi::FootSliding fv;
        for (int i : by[k]) {
          Motion m = loo_raw[static_cast<std::size_t>(i)];
          gmi::align::FootLockSettings ls;
          ls.blend_frames = bf;
          ls.toes = toes;
          gmi::align::lock_feet(m, feet, ls);
          v.add(m, feet, s.clips[static_cast<std::size_t>(i)].frames);
          fv += gmi::foot_sliding(m, feet);
        }
        char name[80];
        std::snprintf(name, sizeof name, "raw locked: blend %d, %s", bf, toes ? "toe" : "ankle only");
        v.print(name);
        std::printf("  %-34s planted %.2f cm per contact\n", "", fv.planted_per_contact());
      }
    std::printf("  foot_sliding planted / ankle cm per contact: captured %.2f / %.2f, locked %.2f / "
                "%.2f, raw %.2f / %.2f\n",
                fc.planted_per_contact(), fc.per_contact(), fl.planted_per_contact(),
                fl.per_contact(), fr.planted_per_contact(), fr.per_contact());
  }
  // The figure: the left ankle of three active walks, captured against the leave-one-out motion
  // (locked): height above its lowest, horizontal speed, and the floor track in its contacts.
  {
    gmi::plot::Figure fig(1800, 1200, 3, 3);
    fig.set_title("Active walks: the left ankle, captured (solid) and leave-one-out per-pose "
                  "locked and raw (dashed); contact frames marked");
    const gmi::Vec3 up = gmi::up_vector(sk.up());
    for (int col = 0; col < 3; ++col) {
      const int i = by[2][static_cast<std::size_t>(col * 8)];
      const Motion* ms[3] = {&s.clips[static_cast<std::size_t>(i)], &loo_locked[static_cast<std::size_t>(i)],
                             &loo_raw[static_cast<std::size_t>(i)]};
      gmi::plot::Axes& h = fig.axes(0, col);
      gmi::plot::Axes& v = fig.axes(1, col);
      gmi::plot::Axes& tr = fig.axes(2, col);
      for (int w = 0; w < 3; ++w) {
        const Motion& m = *ms[w];
        const Eigen::MatrixXd p = gmi::joint_positions(m);
        std::vector<char> flags;
        runs_of(m, left, &flags);
        std::vector<double> t, hh, sp, cx, cy, ct, ch, fx, fy;
        double lowest = INFINITY;
        for (int f = 0; f < m.frames; ++f)
          lowest = std::min(lowest, gmi::Vec3(p.block<1, 3>(f, 3 * left).transpose()).dot(up));
        for (int f = 0; f < m.frames; ++f) {
          const gmi::Vec3 q = p.block<1, 3>(f, 3 * left).transpose();
          const int a = std::max(0, f - 1), b = std::min(m.frames - 1, f + 1);
          gmi::Vec3 d = gmi::Vec3(p.block<1, 3>(b, 3 * left).transpose()) -
                        gmi::Vec3(p.block<1, 3>(a, 3 * left).transpose());
          d -= d.dot(up) * up;
          t.push_back(f / static_cast<double>(m.frames - 1));
          hh.push_back(q.dot(up) - lowest);
          sp.push_back(d.norm() / ((b - a) * m.frame_time));
          if (flags[static_cast<std::size_t>(f)]) {
            ct.push_back(t.back());
            ch.push_back(hh.back());
            cx.push_back(q[0]);
            cy.push_back(q[2]);
          }
          fx.push_back(q[0]);
          fy.push_back(q[2]);
        }
        gmi::plot::LineOptions lo;
        lo.dashed = w > 0;
        lo.label = w == 0 ? "captured" : w == 1 ? "leave-one-out, locked" : "leave-one-out, raw";
        h.line(t, hh, lo);
        gmi::plot::ScatterOptions so;
        so.radius = 3;
        h.scatter(ct, ch, so);
        v.line(t, sp, lo);
        tr.line(fx, fy, lo);
        tr.scatter(cx, cy, so);
      }
      h.set_title(s.names[static_cast<std::size_t>(i)] + ": ankle height above its lowest");
      h.set_ylim(0, 30);
      h.set_xlabel("normalized time");
      h.set_ylabel("cm");
      v.set_title("ankle horizontal speed (contact: < 30)");
      v.set_ylim(0, 120);
      v.set_xlabel("normalized time");
      v.set_ylabel("cm/s");
      tr.set_title("ankle floor track (dots: contact frames)");
      tr.set_equal_aspect();
      tr.set_xlabel("x cm");
      tr.set_ylabel("z cm");
    }
    fig.save(out / "ankle.png");
    std::printf("figure: %s\n", (out / "ankle.png").c_str());
  }
  return 0;
}
