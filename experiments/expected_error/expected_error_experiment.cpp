// Experiment of issue 31 (not a timing benchmark): which definition of the expected error
// (runtime/expected_error.hpp, ErrorMethod) ranks the errors and covers them with its 80% intervals,
// against rho as a predictor.
//
// Reaching: for each seed the demo's family (16 clips) and its per-pose model as gmi demo builds
// it (axis factors and p by the constraint's leave-one-out), 500 targets uniform in the bounds
// (eval::uniform_controls, the demo's); actual error: the right hand's 3D distance at the last frame
// from the noise-free target (the demo's judge); predicted: each method's expected effector error
// and its 80% interval, and 1 - rho.
// Walks: the 26 Bandai walks (gmi demo --walk's manifest), each left out in turn, the model built
// from the other 25 (p chosen once on the 26, as eval::leave_one_out does), its motion at the
// left-out control compared with the capture: pose error (gmi::pose_error) and displacement error;
// predicted: each method's expected pose and control error of the fold's model at that control.
//   build/release/experiments/expected_error/gmi_experiment_expected_error WALK_DATA [first seed] [seeds] [exponent, default 2] [total|conformal|empirical|interpolated]
// WALK_DATA: the folder of the Bandai clips (../shared/data/mocap/bandai-namco-research-motiondataset);
// "-" skips the walks.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "gmi/core/io.hpp"
#include "gmi/eval/calibration.hpp"
#include "gmi/eval/demo.hpp"
#include "gmi/eval/evaluate.hpp"
#include "gmi/gen/random.hpp"
#include "gmi/geostat/factored_kriging.hpp"
#include "gmi/geostat/fit.hpp"
#include "gmi/geostat/variogram.hpp"
#include "gmi/runtime/expected_error.hpp"
#include "gmi/interp/manifest.hpp"
#include "gmi/runtime/synthesizer.hpp"
#include "gmi/metrics/motion_metrics.hpp"
#include "reach_family.hpp"

namespace fs = std::filesystem;

namespace {

constexpr gmi::ErrorMethod kMethods[] = {gmi::ErrorMethod::Scaled, gmi::ErrorMethod::Conformal,
                                         gmi::ErrorMethod::Field, gmi::ErrorMethod::FieldConformal,
                                         gmi::ErrorMethod::FieldFitted, gmi::ErrorMethod::Auto};
double g_exponent = gmi::kDefaultErrorExponent;  // ErrorModel's exponent (the 4th argument)
// The intervals' quantiles (the 5th argument: conformal, the default, empirical or interpolated).
gmi::ErrorQuantiles g_quantiles = gmi::kDefaultErrorQuantiles;

struct Column {
  Eigen::VectorXd e, lo, hi;
  explicit Column(int n) : e(n), lo(n), hi(n) {}
  void set(int k, const gmi::ErrorInterval& i) {
    e[k] = i.expected;
    lo[k] = i.lower;
    hi[k] = i.upper;
  }
};

void print_row(const char* what, const std::vector<Column>& cols, const Eigen::VectorXd& actual,
               const Eigen::VectorXd& rho) {
  std::printf("%s | rho: Spearman %.2f", what,
              gmi::eval::error_calibration(cols[0].e, cols[0].lo, cols[0].hi, actual, rho)
                  .spearman_rho);
  for (std::size_t m = 0; m < cols.size(); ++m) {
    const auto c = gmi::eval::error_calibration(cols[m].e, cols[m].lo, cols[m].hi, actual);
    std::printf(" | %s: Spearman %.2f, coverage %.1f%%, mean %.2f (actual %.2f)",
                m < std::size(kMethods) ? gmi::error_method_name(kMethods[m]) : "auto measured",
                c.spearman, 100 * c.coverage, c.mean_expected, c.mean_actual);
  }
  std::printf("\n");
  std::fflush(stdout);
}

// The demo's reaching family for a seed (16 clips, written to a temporary folder the caller
// removes) and its per-pose model as gmi demo builds it (axis factors on).
struct ReachCase {
  gmi::bench::ReachFamily family;
  std::shared_ptr<const gmi::Model> model;
};
ReachCase reach_case(int seed) {
  ReachCase rc;
  rc.family = gmi::bench::demo_reach_family("gmi_experiment_expected_error", seed);
  gmi::SilentProgress quiet;
  gmi::BuildSettings bs = gmi::BuildSettings::from(rc.family.samples.manifest);
  bs.anisotropy = true;
  rc.model = gmi::build_model(rc.family.samples, bs, quiet);
  return rc;
}

void reach(int seed) {
  const ReachCase rc = reach_case(seed);
  const gmi::bench::ReachFamily& family = rc.family;
  const auto& model = rc.model;
  std::vector<gmi::ErrorModel> ems;
  for (gmi::ErrorMethod m : kMethods) ems.emplace_back(model, 0.8, m, g_exponent, g_quantiles);
  const Eigen::MatrixXd controls = gmi::uniform_controls(*model, 500, family.settings.seed);
  const int S = static_cast<int>(controls.rows());
  const gmi::bench::ReachJudge judge(*model, family.settings.radius);
  gmi::Synthesizer syn(model);
  Eigen::VectorXd actual(S), rho(S);
  // The methods' predictions from the weights, then (Round 4) auto with the motion measured.
  std::vector<Column> cols(std::size(kMethods) + 1, Column(S));
  for (int s = 0; s < S; ++s) {
    const Eigen::VectorXd c = controls.row(s).transpose();
    const gmi::Motion m = syn.synthesize(c);
    actual[s] = judge.hand_error(m, c);
    rho[s] = syn.reliability();
    for (std::size_t k = 0; k < ems.size(); ++k) cols[k].set(s, ems[k].estimate(syn).control);
    cols.back().set(s, ems.back().estimate(syn, m).control);
  }
  if (std::getenv("GMI_EXPERIMENT_DETAIL")) {
    const gmi::ErrorModel& em = ems.back();
    const auto& cs = em.control_samples();
    for (int i = 0; i < cs.error.size(); ++i)
      std::printf("  sample %d: loo error %.2f sd %.2f ratio %.2f field %.2f\n", i, cs.error[i],
                  cs.sd[i], cs.error[i] / cs.sd[i], cs.field[i]);
    std::vector<double> q;
    int below = 0, above = 0;
    for (int s = 0; s < S; ++s) {
      q.push_back(actual[s] / cols.back().e[s]);
      below += actual[s] < cols.back().lo[s];
      above += actual[s] > cols.back().hi[s];
    }
    std::sort(q.begin(), q.end());
    {
      // The log-log slope of the actual error on the kriging standard deviation s(c) at the
      // targets (a diagnostic against the ground truth: scaled's expected error is m s^k).
      gmi::Synthesizer d(model);
      double sx = 0, sy = 0, sxx = 0, sxy = 0, smin = 1e300, smax = 0;
      int n = 0;
      for (int s = 0; s < S; ++s) {
        const gmi::ExpectedError e = ems[0].at(d, controls.row(s).transpose());
        const double sd = e.control.expected;
        if (!(sd > 0) || !(actual[s] > 0)) continue;
        smin = std::min(smin, sd); smax = std::max(smax, sd);
        const double x = std::log(sd) / g_exponent, y = std::log(actual[s]);
        sx += x; sy += y; sxx += x * x; sxy += x * y; ++n;
      }
      std::printf("  targets: scaled expected %.2f..%.2f, log-log slope on s %.2f\n", smin, smax,
                  (n * sxy - sx * sy) / (n * sxx - sx * sx));
    }
    std::printf("  actual / expected: 10%% %.2f 50%% %.2f 90%%  %.2f; below %d above %d\n",
                q[S / 10], q[S / 2], q[9 * S / 10], below, above);
  }
  const std::string what = "reach seed " + std::to_string(seed) + " hand 3D";
  print_row(what.c_str(), cols, actual, rho);
  fs::remove_all(family.dir);
}

// The Bandai walks as both walk modes read them: written as a manifest into a scratch folder
// (removed by the caller), prepared once, p chosen on all of them.
struct Walks {
  fs::path dir;
  gmi::SampleSet samples;
  gmi::BuildSettings bs;
};

Walks read_walks(const fs::path& data, const char* scratch) {
  Walks w;
  w.dir = fs::temp_directory_path() / scratch;
  fs::create_directories(w.dir);
  const fs::path manifest_path = w.dir / "walk.toml";
  gmi::write_file_atomic(manifest_path, gmi::eval::walk_manifest_text(data));
  gmi::SilentProgress quiet;
  const gmi::Manifest manifest = gmi::load_manifest(manifest_path);
  w.samples = gmi::prepare_samples(manifest, quiet);
  w.bs = gmi::BuildSettings::from(manifest);
  w.bs.variogram.p.fixed = gmi::choose_p(w.samples, w.bs);
  return w;
}

// Walk x left out: the model of the others, its synthesizer set at x's control, and what the
// left-out capture measures of the motion synthesized there.
struct Fold {
  std::shared_ptr<const gmi::Model> model;
  std::unique_ptr<gmi::Synthesizer> syn;
  Eigen::VectorXd c;
  gmi::Motion motion;  // the fold's motion at c
  double pose = 0, control = 0, rho = 0;
};

Fold leave_out(const Walks& w, int x) {
  gmi::BuildSettings bs = w.bs;
  bs.subset.clear();
  for (int i = 0; i < w.samples.size(); ++i)
    if (i != x) bs.subset.push_back(i);
  gmi::SilentProgress quiet;
  Fold f;
  f.model = gmi::build_model(w.samples, bs, quiet);
  f.syn = std::make_unique<gmi::Synthesizer>(f.model);
  f.c = w.samples.controls.row(x).transpose();
  const gmi::Motion m = f.syn->synthesize(f.c);
  f.pose = gmi::sample_pose_error(w.samples, m, x);
  f.control =
      gmi::displacement_error(m, f.c, f.model->body_root(), f.model->extractor().gait_strides);
  f.syn->set_control(f.c);
  f.rho = f.syn->reliability();
  f.motion = m;
  return f;
}

void walks(const fs::path& data) {
  const Walks w = read_walks(data, "gmi_experiment_expected_error_walk");
  const gmi::SampleSet& samples = w.samples;
  const int N = samples.size();
  Eigen::VectorXd pose(N), control(N), rho(N);
  std::vector<Column> pcols(std::size(kMethods) + 1, Column(N)),
      ccols(std::size(kMethods) + 1, Column(N));
  for (int x = 0; x < N; ++x) {
    const Fold f = leave_out(w, x);
    const auto& model = f.model;
    gmi::Synthesizer& syn = *f.syn;
    pose[x] = f.pose;
    control[x] = f.control;
    rho[x] = f.rho;
    for (std::size_t k = 0; k < std::size(kMethods); ++k) {
      const gmi::ExpectedError e = gmi::ErrorModel(model, 0.8, kMethods[k], g_exponent, g_quantiles).estimate(syn);
      pcols[k].set(x, e.pose);
      ccols[k].set(x, e.control);
    }
    const gmi::ExpectedError e = model->error_model().estimate(syn, f.motion);
    pcols.back().set(x, e.pose);
    ccols.back().set(x, e.control);
  }
  print_row("walks LOO pose error", pcols, pose, rho);
  print_row("walks LOO displacement error", ccols, control, rho);
  {
    // Round 3, item 3: the pose error of the model of all 26 at each sample's own control
    // against that sample's capture (the reproduction floor: 0 on the aligned timeline, where the
    // calibration measures; not 0 through the time warp, foot lock and facing frames).
    gmi::SilentProgress quiet;
    const auto model = gmi::build_model(samples, w.bs, quiet);
    gmi::Synthesizer syn(model);
    double floor_sum = 0;
    for (int i = 0; i < N; ++i)
      floor_sum += gmi::sample_pose_error(samples, syn.synthesize(samples.controls.row(i).transpose()), i);
    std::printf("walks reproduction floor: mean pose error of the full model at its own samples %.3f "
                "(Round 4: the model's stored reproduction errors, mean %.3f)\n",
                floor_sum / N, model->reproduction_errors().mean());
  }
  fs::remove_all(w.dir);
}


// Round 3 candidates (item 2), computed here from the ErrorModel's own leave-one-out errors and
// deviations and the model's kriging data, so that each can be scored before one goes into the
// runtime. Per model: Calib; per target: At.
struct Calib {
  Eigen::VectorXd e, s;     // leave-one-out errors and deviations of the measure
  Eigen::MatrixXd sq, sqf;  // N x N: sum over frames of the squared loo weights (sqf: control frame)
  Eigen::MatrixXd ab;       // sum over frames of |loo weights|
  Eigen::MatrixXd dist;     // kernel-space distances between the samples
  Eigen::MatrixXd points;
};
struct At {
  double s = 0;  // s(c)
  Eigen::VectorXd sq, sqf, ab;
};

int control_frame_of(const gmi::Model& m) {
  const gmi::ExtractorSettings& ex = m.extractor();
  if (ex.kind == gmi::ExtractorKind::EndEffector && ex.gait_strides == 0 &&
      (ex.frame == 0 || ex.frame == -1))
    return ex.frame == 0 ? 0 : m.frames() - 1;
  return -1;
}

Calib make_calib(const gmi::Model& m, const gmi::ErrorSamples& es, int frame) {
  const int N = m.samples(), T = m.frames();
  Calib c;
  c.e = es.error;
  c.s = es.sd;
  c.sq = c.sqf = c.ab = Eigen::MatrixXd::Zero(N, N);
  for (int t = 0; t < T; ++t) {
    const Eigen::MatrixXd& kinv = m.frame(t).k_inverse;
    for (int i = 0; i < N; ++i)
      for (int j = 0; j < N; ++j) {
        if (j == i) continue;
        const double w = -kinv(i, j) / kinv(i, i);
        c.sq(i, j) += w * w;
        c.ab(i, j) += std::abs(w);
        if (t == frame) c.sqf(i, j) = w * w;
      }
  }
  c.points = m.points();
  c.dist.resize(N, N);
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) c.dist(i, j) = (c.points.row(i) - c.points.row(j)).norm();
  return c;
}

At make_at(gmi::Synthesizer& syn, const gmi::Model& m, int frame) {
  const int N = m.samples(), T = m.frames();
  At a;
  a.sq = a.sqf = a.ab = Eigen::VectorXd::Zero(N);
  Eigen::VectorXd b(N);
  double var = 0;
  for (int t = 0; t < T; ++t) {
    const double v = syn.nu(t) * m.frame(t).reliability_sill;
    if (frame < 0) var += v / T;
    else if (t == frame) var = v;
    syn.weights(t, b);
    a.sq += b.cwiseAbs2();
    a.ab += b.cwiseAbs();
    if (t == frame) a.sqf = b.cwiseAbs2();
  }
  a.s = std::sqrt(std::max(0.0, var));
  return a;
}

// A candidate: calibrate(Calib) once, then estimate(At).
struct Candidate {
  std::string name;
  double k = 2;
  int weights = 0;       // 0: none (the plain mean), 1: squared, 2: squared at the control frame, 3: |b|, 4: kriged log ratio
  double lambda = 1;     // field blend exponent; < 0: chosen by the samples' leave-one-out
  bool fit_k = false;    // k: log-log slope of e_i on s_i, clamped to [1, 3]
  int narrow = 0;  // 0: the conformal quantiles; else the narrowest valid interval (below)
  // calibrated
  double k_used = 2, lam_used = 1, mean = 0, lo = 0, hi = 0;
  Eigen::VectorXd r, logr;
  Eigen::MatrixXd kinv;  // kriged log ratio: bordered inverse of its variogram
  gmi::geostat::VariogramModel vg;
  const Calib* cal = nullptr;

  static double slope(const Calib& c) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    int n = 0;
    for (int i = 0; i < c.e.size(); ++i) {
      if (!(c.e[i] > 0) || !(c.s[i] > 0)) continue;
      const double x = std::log(c.s[i]), y = std::log(c.e[i]);
      sx += x, sy += y, sxx += x * x, sxy += x * y, ++n;
    }
    return (n * sxy - sx * sy) / (n * sxx - sx * sx);
  }
  const Eigen::MatrixXd& loo_matrix() const {
    return weights == 1 ? cal->sq : weights == 2 ? cal->sqf : cal->ab;
  }
  // g from weights v (over the samples) of the ratios, with the blend exponent.
  double field(const Eigen::VectorXd& v, double lam, double mean_r) const {
    const double s = v.sum();
    const double g = s > 0 ? v.dot(r) / s : mean_r;
    return std::pow(g, lam) * std::pow(mean_r, 1 - lam);
  }
  void calibrate(const Calib& c) {
    cal = &c;
    const int N = static_cast<int>(c.e.size());
    k_used = fit_k ? std::clamp(slope(c), 1.0, 3.0) : k;
    r.resize(N);
    for (int i = 0; i < N; ++i) r[i] = c.s[i] > 0 ? c.e[i] / std::pow(c.s[i], k_used) : 0;
    mean = r.mean();
    Eigen::VectorXd g_loo(N);
    if (weights == 0) {
      for (int i = 0; i < N; ++i) g_loo[i] = (mean * N - r[i]) / (N - 1);
    } else if (weights == 4) {
      logr = r.array().max(1e-12).log().matrix();
      gmi::geostat::VariogramSettings vs;
      const auto ev = gmi::geostat::empirical_variogram(c.points, logr, vs);
      vg = gmi::geostat::fit_variogram(ev, gmi::geostat::ModelType::stable, 1.5).model;
      kinv = gmi::geostat::bordered_inverse(vg, c.dist);
      // Closed-form leave-one-out of ordinary kriging: y_i - alpha_i / Kinv_ii.
      Eigen::VectorXd y(N + 1);
      y.head(N) = logr;
      y[N] = 0;
      const Eigen::VectorXd alpha = kinv * y;
      for (int i = 0; i < N; ++i) g_loo[i] = std::exp(logr[i] - alpha[i] / kinv(i, i));
    } else {
      const Eigen::MatrixXd& W = loo_matrix();
      auto loo_field = [&](double lam) {
        Eigen::VectorXd g(N);
        for (int i = 0; i < N; ++i) {
          const double mean_i = (mean * N - r[i]) / (N - 1);
          g[i] = field(W.row(i).transpose(), lam, mean_i);
        }
        return g;
      };
      lam_used = lambda;
      if (lambda < 0) {
        // The blend exponent minimizing the samples' leave-one-out log error.
        double best = 1e300;
        for (double l = 0; l <= 1.0001; l += 0.125) {
          const Eigen::VectorXd g = loo_field(l);
          double q = 0;
          for (int i = 0; i < N; ++i)
            if (r[i] > 0 && g[i] > 0) q += std::pow(std::log(r[i] / g[i]), 2);
          if (q < best) best = q, lam_used = l;
        }
      }
      g_loo = loo_field(lam_used);
    }
    std::vector<double> w;
    for (int i = 0; i < N; ++i)
      if (g_loo[i] > 0 && std::isfinite(r[i] / g_loo[i])) w.push_back(r[i] / g_loo[i]);
    lo = gmi::conformal_quantile(w, 0.1);
    hi = gmi::conformal_quantile(w, 0.9);
    if (narrow != 0) {
      // The narrowest valid split-conformal interval of total coverage >= 0.8: ranks i and
      // i + m, m = ceil(0.8 (n + 1)), the n + 1 - m excluded ranks split as evenly as they go
      // (narrow > 0: the odd one below, < 0: above).
      std::sort(w.begin(), w.end());
      const int n = static_cast<int>(w.size());
      const int m = static_cast<int>(std::ceil(0.8 * (n + 1) - 1e-9)), out = n + 1 - m;
      const int i = std::clamp(narrow > 0 ? (out + 1) / 2 : out / 2, 1, n);
      lo = w[static_cast<std::size_t>(i - 1)];
      hi = w[static_cast<std::size_t>(std::min(n, i + m) - 1)];
    }
  }
  gmi::ErrorInterval estimate(const At& a) const {
    double g = mean;
    if (weights == 4) {
      const int N = static_cast<int>(r.size());
      Eigen::VectorXd rhs(N + 1);
      // Not available at a target without its point: estimate_at must be given the point.
      (void)rhs;
      g = g_at;
    } else if (weights > 0) {
      g = field(weights == 1 ? a.sq : weights == 2 ? a.sqf : a.ab, lam_used, mean);
    }
    const double sk = std::pow(a.s, k_used);
    gmi::ErrorInterval out;
    out.expected = g * sk;
    out.lower = lo * g * sk;
    out.upper = hi * g * sk;
    return out;
  }
  // kriged log ratio at point u (kernel space)
  mutable double g_at = 0;
  void at_point(const Eigen::RowVectorXd& u) const {
    if (weights != 4) return;
    const int N = static_cast<int>(r.size());
    Eigen::VectorXd rhs(N + 1);
    for (int i = 0; i < N; ++i) rhs[i] = vg.evaluate((cal->points.row(i) - u).norm());
    rhs[N] = 1;
    const Eigen::VectorXd lam = kinv * rhs;
    g_at = std::exp(lam.head(N).dot(logr));
  }
};

std::vector<Candidate> candidates() {
  std::vector<Candidate> c;
  auto add = [&](std::string name, double k, int weights, double lambda, bool fit_k) {
    Candidate x;
    x.name = std::move(name);
    x.k = k, x.weights = weights, x.lambda = lambda, x.fit_k = fit_k;
    c.push_back(x);
  };
  add("plain k2 (conformal)", 2, 0, 1, false);
  add("field k2 (kept)", 2, 1, 1, false);
  add("plain fitted-k", 2, 0, 1, true);
  add("field fitted-k", 2, 1, 1, true);
  add("field k2 control frame", 2, 2, 1, false);
  add("field k2 |b|", 2, 3, 1, false);
  add("kriged log ratio k2", 2, 4, 1, false);
  add("field^lambda k2 (loo)", 2, 1, -1, false);
  add("field^lambda fitted-k", 2, 1, -1, true);
  add("field |b| fitted-k", 2, 3, 1, true);
  add("field |b| k3", 3, 3, 1, false);
  add("field^lambda |b| fitted-k", 2, 3, -1, true);
  add("field fitted-k, narrow up", 2, 1, 1, true);
  c.back().narrow = 1;
  add("field fitted-k, narrow down", 2, 1, 1, true);
  c.back().narrow = -1;
  add("plain k2, narrow up", 2, 0, 1, false);
  c.back().narrow = 1;
  add("plain k2, narrow down", 2, 0, 1, false);
  c.back().narrow = -1;
  add("field k3", 3, 1, 1, false);
  add("field k1.5", 1.5, 1, 1, false);
  return c;
}

void print_candidates(const char* what, const std::vector<Candidate>& cands,
                      const std::vector<Column>& cols, const Eigen::VectorXd& actual,
                      const Eigen::VectorXd& rho) {
  std::printf("%s | rho %.2f\n", what,
              gmi::eval::error_calibration(cols[0].e, cols[0].lo, cols[0].hi, actual, rho)
                  .spearman_rho);
  for (std::size_t m = 0; m < cols.size(); ++m) {
    const auto c = gmi::eval::error_calibration(cols[m].e, cols[m].lo, cols[m].hi, actual);
    std::printf("  %-26s Spearman %.2f coverage %5.1f%% mean %.2f (actual %.2f) k %.2f lambda %.3f\n",
                cands[m].name.c_str(), c.spearman, 100 * c.coverage, c.mean_expected,
                c.mean_actual, cands[m].k_used, cands[m].lam_used);
  }
  std::fflush(stdout);
}

void reach_candidates(int seed) {
  const ReachCase rc = reach_case(seed);
  const gmi::bench::ReachFamily& family = rc.family;
  const auto& model = rc.model;
  const gmi::ErrorModel em(model);
  const int frame = control_frame_of(*model);
  const Calib cal = make_calib(*model, em.control_samples(), frame);
  std::vector<Candidate> cands = candidates();
  for (Candidate& c : cands) c.calibrate(cal);
  const Eigen::MatrixXd controls = gmi::uniform_controls(*model, 500, family.settings.seed);
  const int S = static_cast<int>(controls.rows());
  const gmi::bench::ReachJudge judge(*model, family.settings.radius);
  gmi::Synthesizer syn(model);
  Eigen::VectorXd actual(S), rho(S);
  std::vector<Column> cols(cands.size(), Column(S));
  for (int s = 0; s < S; ++s) {
    const Eigen::VectorXd c = controls.row(s).transpose();
    const gmi::Motion m = syn.synthesize(c);
    actual[s] = judge.hand_error(m, c);
    rho[s] = syn.reliability();
    const At a = make_at(syn, *model, frame);
    const Eigen::RowVectorXd u = c.cwiseQuotient(model->scales()).transpose();
    for (std::size_t k = 0; k < cands.size(); ++k) {
      cands[k].at_point(u);
      cols[k].set(s, cands[k].estimate(a));
    }
  }
  const std::string what = "reach seed " + std::to_string(seed) + " hand 3D";
  print_candidates(what.c_str(), cands, cols, actual, rho);
  fs::remove_all(family.dir);
}

// Round 4: the control's seen part measured on the motion (ErrorModel::measured_control_error:
// the hand's distance from the control's turn and height at the reach it has), the unseen part
// (the reach) expected by a candidate calibrated on the samples' own unseen part
// (ErrorModel::unseen_samples), combined as sqrt(miss^2 + x^2) (the interval the same way). Beside
// them: the miss alone, Round 3's prediction (no motion), the miss combined with Round 3's
// prediction of the whole error (the seen part counted twice), the runtime's kept definition
// (ErrorModel::estimate with the motion, which the "control's k" candidate must reproduce), and
// the distance from the target at the samples' kriged reach (exact when every sample reaches
// the same distance, as the generator's do).
void reach_measured(int seed) {
  const ReachCase rc = reach_case(seed);
  const gmi::bench::ReachFamily& family = rc.family;
  const auto& model = rc.model;
  const gmi::ErrorModel& em = model->error_model();
  const int frame = control_frame_of(*model);
  const Calib unseen = make_calib(*model, em.unseen_samples(), frame);
  std::vector<Candidate> cands;
  auto add = [&](std::string name, double k, int weights, bool fit_k) {
    Candidate x;
    x.name = std::move(name);
    x.k = k, x.weights = weights, x.fit_k = fit_k, x.narrow = -1;  // the runtime's Total rule
    cands.push_back(x);
  };
  add("field, the control's k", em.control_exponent(), 1, false);  // the kept one
  add("field, own fitted k", 2, 1, true);
  add("field k2", 2, 1, false);
  add("field k3", 3, 1, false);
  add("plain k2", 2, 0, false);
  for (Candidate& c : cands) c.calibrate(unseen);
  const char* fixed[] = {"miss alone", "Round 3 (no motion)", "miss + Round 3",
                         "kept (runtime)", "kriged reach"};
  const std::size_t F = std::size(fixed);
  const Eigen::MatrixXd controls = gmi::uniform_controls(*model, 500, family.settings.seed);
  const int S = static_cast<int>(controls.rows());
  const gmi::bench::ReachJudge judge(*model, family.settings.radius);
  gmi::Synthesizer syn(model);
  // The samples' reaches (their horizontal distance from the body root at the measured frame).
  const int N = model->samples();
  Eigen::VectorXd reach(N);
  for (int i = 0; i < N; ++i) {
    const Eigen::VectorXd ci = model->controls().row(i).transpose();
    const auto t = gmi::control_target(syn.synthesize(ci), model->extractor(), model->body_root(), ci);
    reach[i] = std::hypot((*t)[0], (*t)[2]);
  }
  Eigen::VectorXd actual(S), rho(S), b(N);
  std::vector<Column> cols(F + cands.size(), Column(S));
  double worst = 0;  // the kept candidate against the runtime
  for (int s = 0; s < S; ++s) {
    const Eigen::VectorXd c = controls.row(s).transpose();
    const gmi::Motion m = syn.synthesize(c);
    actual[s] = judge.hand_error(m, c);
    rho[s] = syn.reliability();
    const double miss = em.measured_control_error(m, c);
    auto with = [miss](double x) { return std::sqrt(miss * miss + x * x); };
    auto combined = [&](const gmi::ErrorInterval& x) {
      gmi::ErrorInterval o;
      o.expected = with(x.expected);
      o.lower = with(x.lower);
      o.upper = with(x.upper);
      return o;
    };
    gmi::ErrorInterval alone;
    alone.expected = alone.lower = alone.upper = miss;
    cols[0].set(s, alone);
    const gmi::ErrorInterval r3 = em.estimate(syn).control;
    cols[1].set(s, r3);
    cols[2].set(s, combined(r3));
    const gmi::ErrorInterval kept = em.estimate(syn, m).control;
    cols[3].set(s, kept);
    syn.weights(model->frames() - 1, b);
    const double r = b.dot(reach);
    const gmi::Vec3 p = gmi::joint_positions(m, m.frames - 1).row(judge.hand).transpose();
    gmi::Vec3 target = *gmi::control_target(m, model->extractor(), model->body_root(), c);
    const double h = std::hypot(target[0], target[2]);
    target[0] *= r / h;
    target[2] *= r / h;
    gmi::ErrorInterval kr;
    kr.expected = kr.lower = kr.upper = (p - target).norm();
    cols[4].set(s, kr);
    const At a = make_at(syn, *model, frame);
    for (std::size_t k = 0; k < cands.size(); ++k) {
      const gmi::ErrorInterval x = combined(cands[k].estimate(a));
      cols[F + k].set(s, x);
      if (k == 0) worst = std::max(worst, std::abs(x.upper - kept.upper) + std::abs(x.expected - kept.expected));
    }
  }
  std::printf("reach seed %d hand 3D | rho %.2f | unseen k: own fit %.2f, the control's %.2f | "
              "samples' reach %.2f..%.2f | kept candidate vs runtime %.1e\n",
              seed, gmi::eval::error_calibration(cols[0].e, cols[0].lo, cols[0].hi, actual, rho).spearman_rho,
              cands[1].k_used, em.control_exponent(), reach.minCoeff(), reach.maxCoeff(), worst);
  for (std::size_t m = 0; m < cols.size(); ++m) {
    const auto c = gmi::eval::error_calibration(cols[m].e, cols[m].lo, cols[m].hi, actual);
    std::printf("  %-34s Spearman %.2f coverage %5.1f%% mean %.2f (actual %.2f)\n",
                m < F ? fixed[m] : ("miss + unseen, " + cands[m - F].name).c_str(), c.spearman,
                100 * c.coverage, c.mean_expected, c.mean_actual);
  }
  std::fflush(stdout);
  fs::remove_all(family.dir);
}

void walk_candidates(const fs::path& data) {
  const Walks w = read_walks(data, "gmi_experiment_expected_error_walk_candidates");
  const int N = w.samples.size();
  const std::vector<Candidate> proto = candidates();
  Eigen::VectorXd pose(N), control(N), rho(N);
  std::vector<Column> pcols(proto.size(), Column(N)), ccols(proto.size(), Column(N));
  std::vector<Candidate> pk = proto, ck = proto;
  for (int x = 0; x < N; ++x) {
    const Fold f = leave_out(w, x);
    const auto& model = f.model;
    gmi::Synthesizer& syn = *f.syn;
    const Eigen::VectorXd& c = f.c;
    pose[x] = f.pose;
    control[x] = f.control;
    rho[x] = f.rho;
    const gmi::ErrorModel em(model);
    const int frame = control_frame_of(*model);
    const Calib pcal = make_calib(*model, em.pose_samples(), -1);
    const Calib ccal = make_calib(*model, em.control_samples(), frame);
    const At pa = make_at(syn, *model, -1), ca = make_at(syn, *model, frame);
    const Eigen::RowVectorXd u = c.cwiseQuotient(model->scales()).transpose();
    for (std::size_t k = 0; k < proto.size(); ++k) {
      Candidate p = proto[k], q = proto[k];
      p.calibrate(pcal);
      q.calibrate(ccal);
      p.at_point(u);
      q.at_point(u);
      pcols[k].set(x, p.estimate(pa));
      ccols[k].set(x, q.estimate(ca));
      pk[k].k_used += (p.k_used - pk[k].k_used) / (x + 1);  // running means for the print
      ck[k].k_used += (q.k_used - ck[k].k_used) / (x + 1);
      pk[k].lam_used += (p.lam_used - pk[k].lam_used) / (x + 1);
      ck[k].lam_used += (q.lam_used - ck[k].lam_used) / (x + 1);
    }
  }
  print_candidates("walks LOO pose error", pk, pcols, pose, rho);
  print_candidates("walks LOO displacement error", ck, ccols, control, rho);
  fs::remove_all(w.dir);
}

// The statistical bound on the coverage target (Round 3, item 1): with n exchangeable ratios
// (the left-out samples' and a target's), the coverage of an interval [q_lo, q_hi] built from the
// n, conditional on them, is the probability mass between q_lo and q_hi, random through the n.
// For order statistics of ranks i < j it is U_(j) - U_(i) ~ Beta(j - i, n + 1 - j + i) exactly
// (distribution-free); the interpolated rules are simulated (uniform and exponential ratios).
// Printed per rule: the mean coverage, the 5% and 95% quantiles, P(one seed's coverage in
// [lo, hi]) without and with the binomial noise of 500 targets, P(all five seeds), and P(the
// coverage pooled over 5 and over 10 seeds in [lo, hi]).

// P(X <= x) for X ~ Beta(a, b), a and b positive integers: P(Binomial(a + b - 1, x) >= a).
double beta_cdf(int a, int b, double x) {
  const int m = a + b - 1;
  double sum = 0;
  for (int k = a; k <= m; ++k) {
    double logc = std::lgamma(m + 1.0) - std::lgamma(k + 1.0) - std::lgamma(m - k + 1.0);
    sum += std::exp(logc + k * std::log(x) + (m - k) * std::log1p(-x));
  }
  return sum;
}

// The quantile at a 1-based fractional rank h (clamped to 1..n) of sorted values, linearly
// interpolated.
double at_rank(const std::vector<double>& v, double h) {
  h = std::clamp(h, 1.0, static_cast<double>(v.size())) - 1;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (h - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

int coverage_bound(int n, int folds, double level, double lo_target, double hi_target) {
  const double tail = (1 - level) / 2;
  struct Rule {
    std::string name;
    double lo_rank, hi_rank;  // 1-based fractional ranks among n
  };
  const double N = n;
  std::vector<Rule> rules = {
      {"conformal (kept): ranks floor/ceil of level (n+1)", std::max(1.0, std::floor(tail * (N + 1) + 1e-9)),
       std::min(N, std::ceil((1 - tail) * (N + 1) - 1e-9))},
      {"interpolated (type 6)", tail * (N + 1), (1 - tail) * (N + 1)},
      {"empirical (type 7)", 1 + tail * (N - 1), 1 + (1 - tail) * (N - 1)},
  };
  // The valid conformal intervals of total miscoverage <= 1 - level: j - i >= level (n + 1).
  const int width = static_cast<int>(std::ceil(level * (N + 1) - 1e-9));
  for (int i = 1; i + width <= n; ++i)
    rules.push_back({"ranks " + std::to_string(i) + ".." + std::to_string(i + width), double(i),
                     double(i + width)});
  std::printf("coverage bound: n = %d exchangeable ratios, %.0f%% interval, target %.0f-%.0f%%\n",
              n, 100 * level, 100 * lo_target, 100 * hi_target);
  std::printf("rule | law | mean | 5%%..95%% | P(one seed) | P(one seed, 500 targets) | P(5 of 5) | "
              "P(pooled 5) | P(pooled 10) | P(%d folds of one target each)\n", folds);
  constexpr int kDraws = 200000, kTargets = 500;
  for (const Rule& r : rules) {
    const bool integral = r.lo_rank == std::floor(r.lo_rank) && r.hi_rank == std::floor(r.hi_rank);
    for (int law = 0; law < (integral ? 1 : 2); ++law) {
      gmi::gen::SplitMix64 rng{20261224};
      std::vector<double> cov(kDraws), v(static_cast<std::size_t>(n));
      for (int d = 0; d < kDraws; ++d) {
        for (double& x : v) x = law == 0 ? rng.uniform() : -std::log1p(-rng.uniform());
        std::sort(v.begin(), v.end());
        const double a = at_rank(v, r.lo_rank), b = at_rank(v, r.hi_rank);
        cov[static_cast<std::size_t>(d)] = law == 0 ? b - a : std::exp(-a) - std::exp(-b);
      }
      // With the 500 targets' own binomial noise (the first 20000 draws).
      int in_binomial = 0;
      const int kNoisy = 20000;
      for (int d = 0; d < kNoisy; ++d) {
        int k = 0;
        for (int t = 0; t < kTargets; ++t) k += rng.uniform() < cov[static_cast<std::size_t>(d)];
        const double c = static_cast<double>(k) / kTargets;
        in_binomial += c >= lo_target && c <= hi_target;
      }
      auto inside = [&](double c) { return c >= lo_target && c <= hi_target; };
      double one, mean = 0;
      if (integral) {
        const int a = static_cast<int>(r.hi_rank - r.lo_rank), b = n + 1 - a;
        one = beta_cdf(a, b, hi_target) - beta_cdf(a, b, lo_target);
        mean = static_cast<double>(a) / (n + 1);
      } else {
        int k = 0;
        for (double c : cov) k += inside(c), mean += c / kDraws;
        one = static_cast<double>(k) / kDraws;
      }
      auto pooled = [&](int seeds) {
        int k = 0, groups = kDraws / seeds;
        for (int g = 0; g < groups; ++g) {
          double m = 0;
          for (int s = 0; s < seeds; ++s) m += cov[static_cast<std::size_t>(g * seeds + s)] / seeds;
          k += inside(m);
        }
        return static_cast<double>(k) / groups;
      };
      // Leave-one-out folds (the walks): each fold its own n ratios and one target, the
      // coverage the share of the folds' targets inside their intervals.
      auto fold_share = [&]() {
        int k = 0, groups = kDraws / folds;
        for (int g = 0; g < groups; ++g) {
          int hits = 0;
          for (int f = 0; f < folds; ++f)
            hits += rng.uniform() < cov[static_cast<std::size_t>(g * folds + f)];
          k += inside(static_cast<double>(hits) / folds);
        }
        return static_cast<double>(k) / groups;
      };
      std::vector<double> sorted = cov;
      std::sort(sorted.begin(), sorted.end());
      std::printf("%s (ranks %.1f..%.1f) | %s | %.1f%% | %.1f..%.1f%% | %.3f | %.3f | %.3f | %.3f | "
                  "%.3f | %.3f\n",
                  r.name.c_str(), r.lo_rank, r.hi_rank,
                  integral ? "exact Beta" : law == 0 ? "uniform" : "exponential", 100 * mean,
                  100 * sorted[kDraws / 20], 100 * sorted[kDraws - kDraws / 20], one,
                  static_cast<double>(in_binomial) / kNoisy, std::pow(one, 5), pooled(5),
                  pooled(10), fold_share());
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s WALK_DATA|- [first seed] [seeds] [exponent] [total|conformal|empirical|interpolated]\n"
                 "       %s bound [n] [folds]\n       %s candidates WALK_DATA|- [first seed] [seeds]\n"
                 "       %s measured [first seed] [seeds]\n", argv[0], argv[0], argv[0], argv[0]);
    return 2;
  }
  if (std::string(argv[1]) == "bound")
    return coverage_bound(argc > 2 ? std::atoi(argv[2]) : 16, argc > 3 ? std::atoi(argv[3]) : 26,
                          0.8, 0.7, 0.9);
  if (std::string(argv[1]) == "measured") {
    const int first = argc > 2 ? std::atoi(argv[2]) : 1, seeds = argc > 3 ? std::atoi(argv[3]) : 10;
    for (int seed = first; seed < first + seeds; ++seed) reach_measured(seed);
    return 0;
  }
  if (std::string(argv[1]) == "candidates") {
    const int first = argc > 3 ? std::atoi(argv[3]) : 1, seeds = argc > 4 ? std::atoi(argv[4]) : 5;
    for (int seed = first; seed < first + seeds; ++seed) reach_candidates(seed);
    if (argc > 2 && std::string(argv[2]) != "-") walk_candidates(argv[2]);
    return 0;
  }
  const int first = argc > 2 ? std::atoi(argv[2]) : 1;
  const int seeds = argc > 3 ? std::atoi(argv[3]) : 5;
  if (argc > 4) g_exponent = std::atof(argv[4]);
  if (argc > 5) {
    const std::string q = argv[5];
    if (q != "conformal" && q != "empirical" && q != "interpolated" && q != "total") {
      std::fprintf(stderr, "quantiles: total, conformal, empirical or interpolated, not '%s'\n",
                   q.c_str());
      return 2;
    }
    g_quantiles = q == "empirical"      ? gmi::ErrorQuantiles::Empirical
                  : q == "interpolated" ? gmi::ErrorQuantiles::Interpolated
                  : q == "total"        ? gmi::ErrorQuantiles::Total
                                        : gmi::ErrorQuantiles::Conformal;
    std::printf("%s quantiles\n", q.c_str());
  }
  std::printf("exponent %.2f\n", g_exponent);
  for (int seed = first; seed < first + seeds; ++seed) reach(seed);
  if (std::string(argv[1]) != "-") walks(argv[1]);
  return 0;
}
