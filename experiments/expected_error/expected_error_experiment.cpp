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
//   build/release/experiments/expected_error/gmi_experiment_expected_error WALK_DATA [first seed] [seeds] [exponent, default 2] [conformal|empirical|interpolated]
// WALK_DATA: the folder of the Bandai clips (../shared/data/mocap/bandai-namco-research-motiondataset);
// "-" skips the walks.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "gmi/core/io.hpp"
#include "gmi/eval/calibration.hpp"
#include "gmi/eval/demo.hpp"
#include "gmi/eval/evaluate.hpp"
#include "gmi/gen/random.hpp"
#include "gmi/runtime/expected_error.hpp"
#include "gmi/interp/manifest.hpp"
#include "gmi/runtime/synthesizer.hpp"
#include "gmi/metrics/motion_metrics.hpp"
#include "reach_family.hpp"

namespace fs = std::filesystem;

namespace {

constexpr gmi::ErrorMethod kMethods[] = {gmi::ErrorMethod::Scaled, gmi::ErrorMethod::Conformal,
                                         gmi::ErrorMethod::Field, gmi::ErrorMethod::FieldConformal,
                                         gmi::ErrorMethod::Auto};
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
                gmi::error_method_name(kMethods[m]), c.spearman, 100 * c.coverage,
                c.mean_expected, c.mean_actual);
  }
  std::printf("\n");
  std::fflush(stdout);
}

void reach(int seed) {
  const gmi::bench::ReachFamily family =
      gmi::bench::demo_reach_family("gmi_experiment_expected_error", seed);
  gmi::SilentProgress quiet;
  gmi::BuildSettings bs = gmi::BuildSettings::from(family.samples.manifest);
  bs.anisotropy = true;
  const auto model = gmi::build_model(family.samples, bs, quiet);
  std::vector<gmi::ErrorModel> ems;
  for (gmi::ErrorMethod m : kMethods) ems.emplace_back(model, 0.8, m, g_exponent, g_quantiles);
  const Eigen::MatrixXd controls = gmi::uniform_controls(*model, 500, family.settings.seed);
  const int S = static_cast<int>(controls.rows());
  const gmi::bench::ReachJudge judge(*model, family.settings.radius);
  gmi::Synthesizer syn(model);
  Eigen::VectorXd actual(S), rho(S);
  std::vector<Column> cols(std::size(kMethods), Column(S));
  for (int s = 0; s < S; ++s) {
    const Eigen::VectorXd c = controls.row(s).transpose();
    const gmi::Motion m = syn.synthesize(c);
    actual[s] = judge.hand_error(m, c);
    rho[s] = syn.reliability();
    for (std::size_t k = 0; k < ems.size(); ++k) cols[k].set(s, ems[k].estimate(syn).control);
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

void walks(const fs::path& data) {
  const fs::path dir = fs::temp_directory_path() / "gmi_experiment_expected_error_walk";
  fs::create_directories(dir);
  const fs::path manifest_path = dir / "walk.toml";
  gmi::write_file_atomic(manifest_path, gmi::eval::walk_manifest_text(data));
  gmi::SilentProgress quiet;
  const gmi::Manifest manifest = gmi::load_manifest(manifest_path);
  const gmi::SampleSet samples = gmi::prepare_samples(manifest, quiet);
  gmi::BuildSettings bs = gmi::BuildSettings::from(manifest);
  bs.variogram.p.fixed = gmi::choose_p(samples, bs);
  const int N = samples.size();
  Eigen::VectorXd pose(N), control(N), rho(N);
  std::vector<Column> pcols(std::size(kMethods), Column(N)), ccols(std::size(kMethods), Column(N));
  for (int x = 0; x < N; ++x) {
    bs.subset.clear();
    for (int i = 0; i < N; ++i)
      if (i != x) bs.subset.push_back(i);
    const auto model = gmi::build_model(samples, bs, quiet);
    gmi::Synthesizer syn(model);
    const Eigen::VectorXd c = samples.controls.row(x).transpose();
    const gmi::Motion m = syn.synthesize(c);
    pose[x] = gmi::sample_pose_error(samples, m, x);
    control[x] = gmi::displacement_error(m, c, model->body_root(), model->extractor().gait_strides);
    syn.set_control(c);
    rho[x] = syn.reliability();
    for (std::size_t k = 0; k < std::size(kMethods); ++k) {
      const gmi::ExpectedError e = gmi::ErrorModel(model, 0.8, kMethods[k], g_exponent, g_quantiles).estimate(syn);
      pcols[k].set(x, e.pose);
      ccols[k].set(x, e.control);
    }
  }
  print_row("walks LOO pose error", pcols, pose, rho);
  print_row("walks LOO displacement error", ccols, control, rho);
  fs::remove_all(dir);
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
    std::fprintf(stderr, "usage: %s WALK_DATA|- [first seed] [seeds] [exponent] [conformal|empirical|interpolated]\n", argv[0]);
    return 2;
  }
  if (std::string(argv[1]) == "bound")
    return coverage_bound(argc > 2 ? std::atoi(argv[2]) : 16, argc > 3 ? std::atoi(argv[3]) : 26,
                          0.8, 0.7, 0.9);
  const int first = argc > 2 ? std::atoi(argv[2]) : 1;
  const int seeds = argc > 3 ? std::atoi(argv[3]) : 5;
  if (argc > 4) g_exponent = std::atof(argv[4]);
  if (argc > 5) {
    const std::string q = argv[5];
    if (q != "conformal" && q != "empirical" && q != "interpolated") {
      std::fprintf(stderr, "quantiles: conformal, empirical or interpolated, not '%s'\n", q.c_str());
      return 2;
    }
    g_quantiles = q == "empirical"      ? gmi::ErrorQuantiles::Empirical
                  : q == "interpolated" ? gmi::ErrorQuantiles::Interpolated
                                        : gmi::ErrorQuantiles::Conformal;
    std::printf("%s quantiles\n", q.c_str());
  }
  std::printf("exponent %.2f\n", g_exponent);
  for (int seed = first; seed < first + seeds; ++seed) reach(seed);
  if (std::string(argv[1]) != "-") walks(argv[1]);
  return 0;
}
