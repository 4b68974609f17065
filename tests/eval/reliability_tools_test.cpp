// Greedy sample reduction and capture suggestions on a small generated reaching family, and the
// reliability figures rendered from its model.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "error_of.hpp"
#include "gmi/eval/compare.hpp"
#include "gmi/eval/figures.hpp"
#include "gmi/eval/reliability_tools.hpp"
#include "gmi/eval/evaluate.hpp"
#include "gmi/gen/family.hpp"
#include "gmi/geostat/kriging.hpp"
#include "gmi/runtime/blend_space.hpp"
#include "gmi/interp/delaunay.hpp"
#include "gmi/runtime/synthesizer.hpp"
#include "test_paths.hpp"

namespace fs = std::filesystem;
using gmi::test::error_of;
using ::testing::HasSubstr;

namespace {

// 8 scattered reaching clips of about 30 frames, per-pose, p fixed (1.5) so that every reduction
// step builds without choosing p again; built once per test process.
struct Fixture {
  gmi::Manifest manifest;
  gmi::SampleSet samples;
  gmi::BuildSettings settings;
  std::shared_ptr<const gmi::Model> model;
};

const Fixture& fixture() {
  static const Fixture f = [] {
    Fixture x;
    gmi::gen::ReachSettings rs;
    rs.samples = 8;
    rs.seed = 4;
    rs.base_frames = 12;
    rs.frames_per_cm = 0.08;
    rs.hold_frames = 3;
    const fs::path dir = gmi::test::scratch("eval_reliability_family");
    auto fam = gmi::gen::write_reach_family(dir, rs);
    x.manifest = gmi::load_manifest(fam.manifest);
    gmi::SilentProgress quiet;
    x.samples = gmi::prepare_samples(x.manifest, quiet);
    x.settings = gmi::BuildSettings::from(x.manifest);
    x.settings.variogram.p.fixed = gmi::geostat::VariogramShape::stable(1.5);
    x.model = gmi::build_model(x.samples, x.settings, quiet);
    return x;
  }();
  return f;
}

}  // namespace

TEST(Reduction, GreedyStepsStopAtTauAndNeverBelowDPlus2) {
  const Fixture& f = fixture();
  gmi::SilentProgress quiet;
  // tau small enough that only the D + 2 floor stops it.
  gmi::eval::ReductionSettings all_the_way;
  all_the_way.tau = 1e-9;
  const auto r = gmi::eval::greedy_reduction(f.samples, f.settings, all_the_way, quiet);
  EXPECT_TRUE(r.stopped_at_minimum);
  ASSERT_EQ(r.kept.size(), 4u);  // D + 2
  ASSERT_EQ(r.steps.size(), 4u);
  for (std::size_t k = 0; k < r.steps.size(); ++k) EXPECT_EQ(r.steps[k].remaining, 7 - (int)k);
  // Step 1 is the sample whose leave-one-out rho is the highest of all: checked by brute force.
  double best = -1;
  int best_i = -1;
  for (int x = 0; x < 8; ++x) {
    gmi::BuildSettings b = f.settings;
    for (int i = 0; i < 8; ++i)
      if (i != x) b.subset.push_back(i);
    gmi::Synthesizer syn(gmi::build_model(f.samples, b, quiet));
    syn.set_control(f.samples.controls.row(x).transpose());
    if (syn.reliability() > best) best = syn.reliability(), best_i = x;
  }
  EXPECT_EQ(r.steps[0].removed, best_i);
  EXPECT_NEAR(r.steps[0].rho, best, 1e-12);
  ASSERT_EQ(r.full_error.size(), 4u);
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_GT(r.full_error[k], 0);
    EXPECT_GT(r.reduced_error[k], 0);
  }
  // A tau above the first step's rho removes nothing.
  gmi::eval::ReductionSettings strict;
  strict.tau = std::min(1.0, best + 1e-6);
  const auto none = gmi::eval::greedy_reduction(f.samples, f.settings, strict, quiet);
  EXPECT_TRUE(none.steps.empty());
  EXPECT_EQ(none.kept.size(), 8u);
  EXPECT_NEAR(none.stopped_at_rho, best, 1e-12);
  gmi::eval::ReductionSettings bad;
  bad.tau = 1.5;
  EXPECT_THAT(error_of([&] { gmi::eval::greedy_reduction(f.samples, f.settings, bad, quiet); }),
              HasSubstr("tau: 1.5"));
  bad.tau = 0;
  EXPECT_THAT(error_of([&] { bad.validate(); }), HasSubstr("outside (0, 1]"));
}

namespace rt_suggest {

// The regular n x n grid of the bounds the suggestions use (first axis fastest).
Eigen::MatrixXd bounds_grid(const gmi::Model& model, int n) {
  Eigen::MatrixXd g(n * n, 2);
  for (int k = 0; k < n * n; ++k)
    for (int d = 0; d < 2; ++d)
      g(k, d) = model.lower()[d] +
                (model.upper()[d] - model.lower()[d]) * (d ? k / n : k % n) / (n - 1.0);
  return g;
}

// Distance (normalized units) from c to the nearest sample, and the default separation from the
// samples: half their mean nearest-neighbour distance.
double nearest_sample(const gmi::Model& model, const Eigen::VectorXd& c) {
  double m = INFINITY;
  for (int i = 0; i < model.samples(); ++i)
    m = std::min(m, (c.cwiseQuotient(model.scales()).transpose() - model.points().row(i)).norm());
  return m;
}
double default_separation(const gmi::Model& model) {
  const Eigen::MatrixXd& u = model.points();
  double nn = 0;
  for (int i = 0; i < u.rows(); ++i) {
    double m = INFINITY;
    for (int j = 0; j < u.rows(); ++j)
      if (j != i) m = std::min(m, (u.row(i) - u.row(j)).norm());
    nn += m / static_cast<double>(u.rows());
  }
  return 0.5 * nn;
}

}  // namespace rt_suggest

TEST(Suggest, InsideTheBoundsLowestFirstAndApart) {
  const gmi::Model& model = *fixture().model;
  gmi::eval::SuggestSettings s;
  s.criterion = gmi::eval::SuggestCriterion::Lowest;
  s.count = 4;
  s.resolution = 40;
  const auto list = gmi::eval::suggest_captures(model, s);
  ASSERT_EQ(list.size(), 4u);
  gmi::Synthesizer syn(fixture().model);
  double last = -1;
  for (const auto& g : list) {
    for (int d = 0; d < 2; ++d) {
      EXPECT_GE(g.control[d], model.lower()[d]);
      EXPECT_LE(g.control[d], model.upper()[d]);
    }
    syn.set_control(g.control);
    EXPECT_NEAR(g.rho, syn.reliability(), 1e-10);
    EXPECT_GE(g.rho, last);
    last = g.rho;
  }
  // The first is the least reliable candidate far enough from the samples: nothing on the
  // candidate grid that is as far from every sample has a lower rho.
  // Brute force over the same 40 x 40 grid of the bounds, with the default separation from the
  // samples (half their mean nearest-neighbour distance, normalized units).
  const double separation = rt_suggest::default_separation(model);
  double lowest = INFINITY;
  for (int a = 0; a < 40; ++a)
    for (int b = 0; b < 40; ++b) {
      Eigen::Vector2d c;
      for (int d = 0; d < 2; ++d)
        c[d] = model.lower()[d] + (model.upper()[d] - model.lower()[d]) * (d ? b : a) / 39.0;
      if (rt_suggest::nearest_sample(model, c) < separation) continue;
      syn.set_control(c);
      lowest = std::min(lowest, syn.reliability());
    }
  EXPECT_NEAR(list[0].rho, lowest, 1e-10);
  // An explicit separation holds between every two suggestions.
  s.separation = 0.5;
  const auto apart = gmi::eval::suggest_captures(model, s);
  for (std::size_t a = 0; a < apart.size(); ++a)
    for (std::size_t b = a + 1; b < apart.size(); ++b)
      EXPECT_GE((apart[a].control - apart[b].control).cwiseQuotient(model.scales()).norm(), 0.5);
  s.count = 0;
  EXPECT_THAT(error_of([&] { gmi::eval::suggest_captures(model, s); }),
              HasSubstr("suggest count: 0"));
}


// Issue 24: candidates stay near the samples' hull (grown by the separation), and a criterion
// that gives many candidates the best score says so. Brute force over the same 40 x 40 grid of
// the bounds with criterion Lowest: the grid points beyond the grown hull, the candidates (near
// it and far enough from the samples), the lowest rho, how many tie with it and the farthest of
// those from the samples.
namespace rt_suggest {
struct Brute {
  int beyond = 0, near = 0, tied = 0;
  double lowest = INFINITY, farthest_tied = 0;
};
Brute lowest_by_brute_force(std::shared_ptr<const gmi::Model> m) {
  const gmi::Model& model = *m;
  const gmi::ConvexHull hull = gmi::convex_hull(model.points());
  const double sep = default_separation(model);
  gmi::Synthesizer syn(m);
  Brute out;
  std::vector<std::pair<double, double>> scored;  // (rho, distance)
  for (int b = 0; b < 40; ++b)
    for (int a = 0; a < 40; ++a) {
      Eigen::Vector2d c;
      for (int d = 0; d < 2; ++d)
        c[d] = model.lower()[d] + (model.upper()[d] - model.lower()[d]) * (d ? b : a) / 39.0;
      if (hull.outside(c.cwiseQuotient(model.scales())) > sep) {
        ++out.beyond;
        continue;
      }
      const double dist = nearest_sample(model, c);
      if (dist < sep) continue;
      ++out.near;
      syn.set_control(c);
      scored.push_back({syn.reliability(), dist});
      out.lowest = std::min(out.lowest, scored.back().first);
    }
  double big = 0;
  for (const auto& [rho, d] : scored) big = std::max(big, std::abs(rho));
  for (const auto& [rho, d] : scored)
    if (rho <= out.lowest + 1e-9 * big) ++out.tied, out.farthest_tied = std::max(out.farthest_tied, d);
  return out;
}
}  // namespace rt_suggest

TEST(Suggest, CandidatesStayNearTheHullAndTiesAreSaid) {
  gmi::eval::SuggestSettings s;
  s.criterion = gmi::eval::SuggestCriterion::Lowest;
  s.count = 3;
  s.resolution = 40;
  // The family without its sample nearest the bounds' (lower, lower) corner (the 8 samples reach
  // every corner of their box): corners of the new bounds that no sample came near.
  const Fixture& fx = fixture();
  int corner = 0;
  for (int i = 1; i < fx.samples.controls.rows(); ++i)
    if (fx.model->points().row(i).sum() < fx.model->points().row(corner).sum()) corner = i;
  gmi::BuildSettings bs = fx.settings;
  for (int i = 0; i < fx.samples.controls.rows(); ++i)
    if (i != corner) bs.subset.push_back(i);
  gmi::SilentProgress quiet;
  const std::shared_ptr<const gmi::Model> seven = gmi::build_model(fx.samples, bs, quiet);
  const gmi::eval::SuggestResult r7 = gmi::eval::suggest(*seven, s);
  const rt_suggest::Brute b7 = rt_suggest::lowest_by_brute_force(seven);
  EXPECT_TRUE(r7.hull);
  EXPECT_GT(b7.beyond, 0);
  EXPECT_EQ(r7.outside_hull, b7.beyond);
  EXPECT_EQ(r7.candidates, b7.near);
  ASSERT_FALSE(r7.suggestions.empty());
  EXPECT_NEAR(r7.suggestions[0].rho, b7.lowest, 1e-12);
  const gmi::ConvexHull hull = gmi::convex_hull(seven->points());
  const double sep = rt_suggest::default_separation(*seven);
  for (const auto& g : r7.suggestions)
    EXPECT_LE(hull.outside(g.control.cwiseQuotient(seven->scales())), sep);

  // The 8-sample model's rho is 0 (saturated) over part of the bounds: Lowest ties there.
  const gmi::eval::SuggestResult r = gmi::eval::suggest(*fx.model, s);
  const rt_suggest::Brute b = rt_suggest::lowest_by_brute_force(fx.model);
  ASSERT_EQ(r.suggestions.size(), 3u);
  EXPECT_EQ(r.candidates, b.near);
  EXPECT_EQ(r.tied, b.tied);
  EXPECT_GT(b.tied, 3);
  EXPECT_NEAR(b.lowest, 0, 1e-12);
  EXPECT_NEAR(r.suggestions[0].distance, b.farthest_tied, 1e-12);
  for (const auto& g : r.suggestions) EXPECT_NEAR(g.rho, 0, 1e-12);
  EXPECT_GE(r.suggestions[0].distance, r.suggestions[1].distance);
}

// min-after: the candidate whose addition (kernels held) leaves the highest lowest rho over the
// evaluation grid, by brute force over the same candidates with reliabilities_after.
TEST(Suggest, MinAfterRaisesTheLowestRhoTheMost) {
  const gmi::Model& model = *fixture().model;
  gmi::eval::SuggestSettings s;
  s.criterion = gmi::eval::SuggestCriterion::MinAfter;
  s.count = 3;
  s.after_candidates = 12;
  s.after_points = 10;
  const auto list = gmi::eval::suggest_captures(model, s);
  ASSERT_EQ(list.size(), 3u);
  gmi::Synthesizer syn(fixture().model);
  const Eigen::MatrixXd cand = rt_suggest::bounds_grid(model, 12),
                        points = rt_suggest::bounds_grid(model, 10);
  Eigen::MatrixXd after(points.rows(), cand.rows());
  syn.reliabilities_after(points, cand, after);
  Eigen::VectorXd now(points.rows());
  syn.reliabilities(points, now);
  double best = -1;
  for (int e = 0; e < cand.rows(); ++e) best = std::max(best, after.col(e).minCoeff());
  // Within the 1e-3 band the mean decides; the first is at most a band below the best.
  EXPECT_GE(list[0].min_after, best - 1e-3);
  EXPECT_LE(list[0].min_after, best + 1e-12);
  // This small family's rho is 0 over part of the bounds (saturated), so no single capture can
  // raise its lowest rho; the mean decides and rises.
  EXPECT_GE(list[0].min_after, now.minCoeff());
  EXPECT_GT(list[0].mean_after, now.mean());
  for (const auto& g : list) {
    for (int d = 0; d < 2; ++d) {
      EXPECT_GE(g.control[d], model.lower()[d]);
      EXPECT_LE(g.control[d], model.upper()[d]);
    }
    EXPECT_GE(g.mean_after, g.min_after);
    syn.set_control(g.control);
    EXPECT_NEAR(g.rho, syn.reliability(), 1e-10);
  }
  s.criterion = gmi::eval::SuggestCriterion::MeanAfter;
  const auto mean = gmi::eval::suggest_captures(model, s);
  double best_mean = -1;
  for (int e = 0; e < cand.rows(); ++e) best_mean = std::max(best_mean, after.col(e).mean());
  ASSERT_FALSE(mean.empty());
  EXPECT_LE(mean[0].mean_after, best_mean + 1e-12);
  for (std::size_t k = 1; k < mean.size(); ++k) EXPECT_LE(mean[k].mean_after, mean[k - 1].mean_after);
  s.after_points = 1;
  EXPECT_THAT(error_of([&] { gmi::eval::suggest_captures(model, s); }),
              HasSubstr("suggest after_points: 1; need 2 to 1000"));
}

// nus_after is what reliabilities_after maps to rho, and adding a sample never raises nu.
TEST(Suggest, NusAfterAreTheVariancesBehindRhoAfter) {
  const gmi::Model& model = *fixture().model;
  gmi::Synthesizer syn(fixture().model);
  const Eigen::MatrixXd points = rt_suggest::bounds_grid(model, 7);
  const Eigen::MatrixXd extras = rt_suggest::bounds_grid(model, 3);
  Eigen::MatrixXd nu(points.rows(), extras.rows()), rho(points.rows(), extras.rows());
  syn.nus_after(points, extras, nu);
  syn.reliabilities_after(points, extras, rho);
  Eigen::MatrixXd now(points.rows(), 1);
  syn.nus_after(points, model.controls().row(3), now);  // a sample: nothing changes
  Eigen::VectorXd rho_now(points.rows());
  syn.reliabilities(points, rho_now);
  for (Eigen::Index q = 0; q < points.rows(); ++q) {
    EXPECT_NEAR(gmi::geostat::reliability(now(q, 0)), rho_now[q], 1e-9);
    for (Eigen::Index e = 0; e < extras.rows(); ++e) {
      EXPECT_NEAR(gmi::geostat::reliability(nu(q, e)), rho(q, e), 1e-12);
      EXPECT_LE(nu(q, e), now(q, 0) + 1e-12);
    }
  }
  // At the added point itself the variance is 0 (the corner of the bounds, points row 0).
  EXPECT_NEAR(nu(0, 0), 0.0, 1e-9);
}

// loo_error_factors against explicit leave-one-out: per frame and kriging group, solve the
// bordered system of the other N - 1 samples for sample i's residual (the residuals r solve
// M alpha = [r; 0]) and its kriging variance, square the error and divide.
TEST(Suggest, LooErrorFactorsAreTheExplicitLeaveOneOutErrors) {
  const gmi::Model& model = *fixture().model;
  const int N = model.samples();
  const Eigen::MatrixXd& u = model.points();
  Eigen::VectorXd z = Eigen::VectorXd::Zero(N);
  int frames = 0;
  for (int t = 0; t < model.frames(); ++t) {
    bool any = false;
    for (const gmi::KernelGroup& g : model.frame(t).groups) {
      if (g.kind != gmi::KernelGroup::Kind::Kriging || g.trend_exact || !(g.sill > 0)) continue;
      any = true;
      Eigen::MatrixXd m(N + 1, N + 1);
      for (int i = 0; i < N; ++i)
        for (int j = 0; j < N; ++j) m(i, j) = g.variogram.evaluate((u.row(i) - u.row(j)).norm());
      m.row(N).setOnes();
      m.col(N).setOnes();
      m(N, N) = 0;
      const Eigen::MatrixXd r = (m * g.alpha).topRows(N);  // N x channels
      for (int i = 0; i < N; ++i) {
        std::vector<int> keep;
        for (int j = 0; j <= N; ++j)
          if (j != i) keep.push_back(j);
        Eigen::MatrixXd sub(N, N);
        Eigen::VectorXd k(N);
        for (int a = 0; a < N; ++a) {
          k[a] = m(keep[static_cast<std::size_t>(a)], i);
          for (int b = 0; b < N; ++b)
            sub(a, b) = m(keep[static_cast<std::size_t>(a)], keep[static_cast<std::size_t>(b)]);
        }
        const Eigen::VectorXd w = sub.fullPivLu().solve(k);  // N - 1 weights and the multiplier
        Eigen::RowVectorXd predicted = Eigen::RowVectorXd::Zero(r.cols());
        for (int a = 0; a < N - 1; ++a) predicted += w[a] * r.row(keep[static_cast<std::size_t>(a)]);
        const double variance = g.sill * w.dot(k);
        ASSERT_GT(variance, 0);
        z[i] += (r.row(i) - predicted).squaredNorm() / variance;
      }
    }
    if (any) ++frames;
  }
  ASSERT_GT(frames, 0);
  z /= frames;
  const Eigen::VectorXd got = gmi::eval::loo_error_factors(model);
  ASSERT_EQ(got.size(), N);
  EXPECT_GT(z.minCoeff(), 0);
  for (int i = 0; i < N; ++i) EXPECT_NEAR(got[i], z[i], 1e-7 * z[i]) << "sample " << i;
  // Spread by the kriging weights: a sample's own weight is 1, so f is z_i there.
  gmi::Synthesizer syn(fixture().model);
  const Eigen::VectorXd f = gmi::eval::error_factor(syn, got, model.controls());
  for (int i = 0; i < N; ++i) EXPECT_NEAR(f[i], got[i], 1e-9 * got[i]);
}

// The default criterion by brute force over the same candidates: the one with the lowest RMS of
// e^2 nu_after / nu, e the measured control error of the model's motion at each evaluation point;
// lower than the RMS control error now; the same list twice.
TEST(Suggest, ControlErrorLowersThePredictedControlErrorTheMost) {
  const gmi::Model& model = *fixture().model;
  gmi::eval::SuggestSettings s;
  ASSERT_EQ(s.criterion, gmi::eval::SuggestCriterion::ControlError);
  s.count = 3;
  s.after_candidates = 12;
  s.after_points = 10;
  const auto list = gmi::eval::suggest_captures(model, s);
  ASSERT_EQ(list.size(), 3u);
  const Eigen::MatrixXd cand = rt_suggest::bounds_grid(model, 12);
  const Eigen::MatrixXd points = rt_suggest::bounds_grid(model, 10);
  gmi::Synthesizer syn(fixture().model);
  Eigen::MatrixXd after(points.rows(), cand.rows()), now(points.rows(), 1);
  syn.nus_after(points, cand, after);
  syn.nus_after(points, model.controls().row(0), now);
  gmi::SilentProgress quiet;
  const Eigen::VectorXd e =
      gmi::control_accuracy(fixture().model, points, Eigen::VectorXd::Zero(points.rows()), {0.0},
                            quiet)
          .errors;
  const double sep = rt_suggest::default_separation(model);
  double best = INFINITY;
  for (Eigen::Index c = 0; c < cand.rows(); ++c) {
    if (rt_suggest::nearest_sample(model, cand.row(c).transpose()) < sep) continue;
    double sum = 0;
    for (Eigen::Index q = 0; q < points.rows(); ++q)
      if (now(q, 0) > 1e-12) sum += e[q] * e[q] * after(q, c) / now(q, 0);
    best = std::min(best, std::sqrt(sum / static_cast<double>(points.rows())));
  }
  EXPECT_NEAR(list[0].error_after, best, 1e-9 * best);
  EXPECT_LT(list[0].error_after, std::sqrt(e.squaredNorm() / static_cast<double>(e.size())));
  for (std::size_t k = 0; k < list.size(); ++k) {
    for (int d = 0; d < 2; ++d) {
      EXPECT_GE(list[k].control[d], model.lower()[d]);
      EXPECT_LE(list[k].control[d], model.upper()[d]);
    }
    EXPECT_GE(list[k].distance, sep);
    EXPECT_NEAR(list[k].distance, rt_suggest::nearest_sample(model, list[k].control), 1e-12);
    if (k > 0) {
      EXPECT_GE(list[k].error_after, list[k - 1].error_after);
    }
  }
  const auto again = gmi::eval::suggest_captures(model, s);
  ASSERT_EQ(again.size(), list.size());
  for (std::size_t k = 0; k < list.size(); ++k)
    EXPECT_EQ(again[k].control, list[k].control);

  // ExpectedError: the lowest mean of f nu_after, f = error_factor normalized to mean 1.
  s.criterion = gmi::eval::SuggestCriterion::ExpectedError;
  const auto loo = gmi::eval::suggest_captures(model, s);
  ASSERT_FALSE(loo.empty());
  Eigen::VectorXd f =
      gmi::eval::error_factor(syn, gmi::eval::loo_error_factors(model), points);
  f /= f.mean();
  double best_loo = INFINITY;
  for (Eigen::Index c = 0; c < cand.rows(); ++c)
    if (rt_suggest::nearest_sample(model, cand.row(c).transpose()) >= sep)
      best_loo = std::min(best_loo, after.col(c).dot(f) / static_cast<double>(points.rows()));
  EXPECT_NEAR(loo[0].loo_after, best_loo, 1e-9 * best_loo);

  // IntegratedVariance: the lowest mean nu after; Maximin: the farthest from every sample.
  s.criterion = gmi::eval::SuggestCriterion::IntegratedVariance;
  const auto imse = gmi::eval::suggest_captures(model, s);
  s.criterion = gmi::eval::SuggestCriterion::Maximin;
  const auto far = gmi::eval::suggest_captures(model, s);
  ASSERT_FALSE(imse.empty());
  ASSERT_FALSE(far.empty());
  double best_nu = INFINITY, farthest = 0;
  for (Eigen::Index c = 0; c < cand.rows(); ++c) {
    const double d = rt_suggest::nearest_sample(model, cand.row(c).transpose());
    farthest = std::max(farthest, d);
    if (d >= sep) best_nu = std::min(best_nu, after.col(c).mean());
  }
  EXPECT_NEAR(imse[0].nu_after, best_nu, 1e-12);
  EXPECT_NEAR(far[0].distance, farthest, 1e-12);

  for (auto c : {gmi::eval::SuggestCriterion::ControlError, gmi::eval::SuggestCriterion::ExpectedError,
                 gmi::eval::SuggestCriterion::IntegratedVariance,
                 gmi::eval::SuggestCriterion::MinAfter, gmi::eval::SuggestCriterion::MeanAfter,
                 gmi::eval::SuggestCriterion::Maximin, gmi::eval::SuggestCriterion::Lowest})
    EXPECT_EQ(gmi::eval::parse_criterion(gmi::eval::criterion_name(c)), c);
  EXPECT_THAT(error_of([] { gmi::eval::parse_criterion("best"); }),
              HasSubstr("suggest criterion 'best'"));
}

// gmi map --error's grid: the control error of a synthesis at each cell centre, the same numbers
// control_accuracy gives for those targets; and its default contour levels.
TEST(ErrorGrid, ControlErrorAtTheCellCentres) {
  const auto& model = fixture().model;
  gmi::interp::GridSpec spec;
  spec.nx = 4;
  spec.ny = 3;
  const auto resolved = gmi::interp::reliability_grid(*model, spec).spec;
  gmi::SilentProgress quiet;
  const auto g = gmi::eval::control_error_grid(model, resolved, quiet);
  ASSERT_EQ(g.error.rows(), 3);
  ASSERT_EQ(g.error.cols(), 4);
  Eigen::MatrixXd c(1, 2);
  c << g.xs[2], g.ys[1];
  EXPECT_NEAR(g.xs[2], resolved.x_min + 2.5 * (resolved.x_max - resolved.x_min) / 4, 1e-12);
  const auto acc = gmi::control_accuracy(model, c, Eigen::VectorXd::Ones(1), {0.0}, quiet);
  EXPECT_DOUBLE_EQ(g.error(1, 2), acc.errors[0]);
  EXPECT_GT(g.error.minCoeff(), 0);
  Eigen::MatrixXd e(1, 10);
  e << 1, 2, 3, 4, 5, 6, 7, 8, 9, 10.04;
  // 50th, 75th, 90th percentiles by rank (round(q (n - 1))): 6, 8, 9 (entries 5, 7, 8).
  EXPECT_EQ(gmi::eval::error_levels(e), (std::vector<double>{6, 8, 9}));
  Eigen::MatrixXd f(1, 3);
  f << 0.012345, 0.012346, 0.012347;
  EXPECT_EQ(gmi::eval::error_levels(f).size(), 1u);  // equal after rounding: one level
  EXPECT_NEAR(gmi::eval::error_levels(f)[0], 0.012, 1e-15);
}

// gmi eval --compare and gmi demo's table: every mode from the same samples at the same targets;
// each row's numbers are those of that mode's own model evaluated alone at those targets.
TEST(Compare, RowsAreTheSingleModeRuns) {
  const Fixture& f = fixture();
  gmi::SilentProgress quiet;
  gmi::eval::CompareSettings cs;
  cs.evaluations = 25;
  cs.seed = 9;
  // per-element (a kernel per channel) is the slow one to build; the CLI test has all five.
  cs.modes = {gmi::Mode::PerPose, gmi::Mode::Rbf, gmi::Mode::Trend, gmi::Mode::BlendSpace};
  cs.p.fixed = *f.settings.variogram.p.fixed;
  int built = 0;
  cs.on_model = [&](const gmi::Model&) { ++built; };
  const auto cmp = gmi::eval::compare_modes(f.manifest, f.samples, cs, quiet);
  ASSERT_EQ(cmp.rows.size(), 4u);
  EXPECT_EQ(built, 4);
  const Eigen::MatrixXd c = gmi::uniform_controls(*f.model, 25, 9);
  EXPECT_EQ(cmp.controls, c);
  for (std::size_t k = 0; k < cmp.rows.size(); ++k) {
    gmi::BuildSettings b = f.settings;
    b.mode = cmp.rows[k].mode;
    auto alone = gmi::build_model(f.samples, b, quiet);
    if (k == 0) {
      EXPECT_EQ(cmp.rho, gmi::reliabilities(alone, c));
    }
    const auto acc = gmi::control_accuracy(alone, c, cmp.rho, cs.thresholds, quiet);
    ASSERT_EQ(cmp.rows[k].accuracy.regions.size(), 4u);
    EXPECT_EQ(cmp.rows[k].accuracy.errors, acc.errors) << k;
    for (std::size_t r = 0; r < 4; ++r) {
      EXPECT_EQ(cmp.rows[k].accuracy.regions[r].count, acc.regions[r].count);
      EXPECT_EQ(cmp.rows[k].accuracy.regions[r].rmse, acc.regions[r].rmse);
      EXPECT_EQ(cmp.rows[k].accuracy.regions[r].max_error, acc.regions[r].max_error);
    }
    EXPECT_EQ(cmp.rows[k].accuracy.regions[3].count, 25);  // "all"
  }
  const std::string md = gmi::eval::comparison_table_md(cmp.rows);
  for (const char* m : {"per-pose", "rbf", "trend", "blend-space"})
    EXPECT_THAT(md, HasSubstr(std::string("| ") + m + " | all | 25 | ")) << m;
  const std::string csv = gmi::eval::comparison_table_csv(cmp.rows);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 4 * 4);
  // The regions alone: rho >= threshold, MAX and RMSE of the errors inside.
  const Eigen::Vector4d e(1, 2, 3, 4), rho(0.95, 0.5, 0.85, 0.1);
  const auto g = gmi::eval::accuracy_regions(e, rho, {0.9, 0.8, 0.0});
  EXPECT_EQ(g[0].count, 1);
  EXPECT_EQ(g[0].max_error, 1);
  EXPECT_EQ(g[1].count, 2);
  EXPECT_DOUBLE_EQ(g[1].rmse, std::sqrt((1 + 9) / 2.0));
  EXPECT_EQ(g[2].count, 4);
  EXPECT_EQ(g[2].max_error, 4);
  gmi::Manifest explicit_family = f.manifest;
  explicit_family.extractor.kind = gmi::ExtractorKind::Explicit;
  EXPECT_THAT(error_of([&] { gmi::eval::compare_modes(explicit_family, f.samples, cs, quiet); }),
              HasSubstr("its extractor is explicit"));
}

TEST(Figures, MapVariogramAndKernelSeriesRender) {
  const Fixture& f = fixture();
  gmi::interp::GridSpec spec;
  spec.nx = spec.ny = 30;
  const auto grid = gmi::interp::reliability_grid(*f.model, spec);
  const std::string map = gmi::eval::map_figure(*f.model, grid).svg();
  EXPECT_THAT(map, HasSubstr("<title>Reliability of 'reach' (per-pose, N = 8)</title>"));
  const auto v = gmi::interp::frame_variogram(f.samples, *f.model, 10);
  EXPECT_THAT(gmi::eval::variogram_figure(*f.model, v).svg(),
              HasSubstr("<title>Variogram of 'reach' at aligned frame 10"));
  const std::string png =
      gmi::eval::kernel_series_figure(*f.model, gmi::interp::kernel_series(*f.model)).png();
  EXPECT_EQ(png.substr(1, 3), "PNG");
  EXPECT_EQ(gmi::eval::axis_label(*f.model, 0), "turn [deg]");
}
