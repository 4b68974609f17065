// The expected error (runtime/expected_error.hpp, docs/method.md "Expected error"): the conformal
// quantile and Spearman's correlation on analytic cases, the leave-one-out kriging deviation
// against an explicit solve without the sample, and the calibration against the reaching
// family's ground truth.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <utility>
#include <vector>

#include "gmi/core/error.hpp"
#include "gmi/eval/calibration.hpp"
#include "gmi/eval/evaluate.hpp"
#include "gmi/eval/reliability_tools.hpp"
#include "gmi/gen/family.hpp"
#include "gmi/interp/builder.hpp"
#include "gmi/runtime/expected_error.hpp"
#include "gmi/runtime/extract.hpp"
#include "gmi/runtime/synthesizer.hpp"
#include "test_paths.hpp"

namespace {

std::shared_ptr<const gmi::Model> reach_model(const std::string& name) {
  namespace fs = std::filesystem;
  const fs::path dir = gmi::test::scratch(name);
  fs::remove_all(dir);
  gmi::gen::ReachSettings rs;  // the demo's family: 16 scattered samples, seed 1
  auto family = gmi::gen::write_reach_family(dir, rs);
  gmi::SilentProgress quiet;
  gmi::Manifest manifest = gmi::load_manifest(family.manifest);
  return gmi::build_model(gmi::prepare_samples(manifest, quiet),
                          gmi::BuildSettings::from(manifest), quiet);
}

// One reaching model shared by the tests that only read it (built once per process).
std::shared_ptr<const gmi::Model> shared_reach_model() {
  static const std::shared_ptr<const gmi::Model> model = reach_model("expected_error_shared");
  return model;
}

}  // namespace

TEST(ExpectedError, ConformalQuantileIsTheOrderStatistic) {
  const std::vector<double> v{5, 3, 9, 1, 7, 2, 8, 4, 6};  // 1..9, n = 9
  // k = ceil(level (n + 1)) at and above one half, floor below.
  EXPECT_EQ(gmi::conformal_quantile(v, 0.9), 9);
  EXPECT_EQ(gmi::conformal_quantile(v, 0.8), 8);
  EXPECT_EQ(gmi::conformal_quantile(v, 0.75), 8);  // 7.5 -> 8
  EXPECT_EQ(gmi::conformal_quantile(v, 0.5), 5);
  EXPECT_EQ(gmi::conformal_quantile(v, 0.1), 1);
  EXPECT_EQ(gmi::conformal_quantile(v, 0.25), 2);  // 2.5 -> 2
  // Beyond the sample: clamped to its extremes.
  EXPECT_EQ(gmi::conformal_quantile({4, 1, 3}, 0.9), 4);
  EXPECT_EQ(gmi::conformal_quantile({4, 1, 3}, 0.1), 1);
  EXPECT_THROW(gmi::conformal_quantile({}, 0.5), gmi::Error);
  EXPECT_THROW(gmi::conformal_quantile(v, 1.0), gmi::Error);
  EXPECT_THROW(gmi::conformal_quantile(v, 0.0), gmi::Error);
}

// The split-conformal interval of total coverage (the default intervals): ranks i and
// i + ceil(coverage (n + 1)), the ranks left out split with the odd one at the top.
TEST(ExpectedError, ConformalIntervalHasTheTotalCoverage) {
  std::vector<double> v16(16), v25(25);
  for (int k = 0; k < 16; ++k) v16[static_cast<std::size_t>(15 - k)] = k + 1;  // 16..1
  for (int k = 0; k < 25; ++k) v25[static_cast<std::size_t>(k)] = k + 1;
  // 16 at 80%: m = 14 ranks apart, 3 left out: 1 below, 2 above.
  EXPECT_EQ(gmi::conformal_interval(v16, 0.8), std::make_pair(1.0, 15.0));
  // 25 at 80%: m = 21, 5 left out: 2 below (ranks 1), 3 above.
  EXPECT_EQ(gmi::conformal_interval(v25, 0.8), std::make_pair(2.0, 23.0));
  const std::vector<double> v{5, 3, 9, 1, 7, 2, 8, 4, 6};  // 1..9
  EXPECT_EQ(gmi::conformal_interval(v, 0.5), std::make_pair(2.0, 7.0));  // m = 5, 5 left out
  EXPECT_EQ(gmi::conformal_interval(v, 0.8), std::make_pair(1.0, 9.0));  // m = 8
  EXPECT_EQ(gmi::conformal_interval({4, 1, 3}, 0.8), std::make_pair(1.0, 4.0));  // too few
  EXPECT_THROW(gmi::conformal_interval({}, 0.8), gmi::Error);
  EXPECT_THROW(gmi::conformal_interval(v, 1.0), gmi::Error);
}

// The two other quantile forms the experiment measured (experiments/expected_error):
// type 7 at (n - 1) level and type 6 at the conformal position level (n + 1), both interpolated.
TEST(ExpectedError, InterpolatedQuantilesAreTypes7And6) {
  const std::vector<double> v{5, 3, 9, 1, 7, 2, 8, 4, 6};  // 1..9, n = 9
  EXPECT_DOUBLE_EQ(gmi::empirical_quantile(v, 0.9), 8.2);  // 1 + 8 * 0.9
  EXPECT_DOUBLE_EQ(gmi::empirical_quantile(v, 0.1), 1.8);
  EXPECT_DOUBLE_EQ(gmi::empirical_quantile(v, 0.5), 5);
  EXPECT_DOUBLE_EQ(gmi::empirical_quantile(v, 1.0), 9);
  EXPECT_DOUBLE_EQ(gmi::interpolated_quantile(v, 0.9), 9);    // position 9 of 9
  EXPECT_DOUBLE_EQ(gmi::interpolated_quantile(v, 0.75), 7.5);  // position 7.5
  EXPECT_DOUBLE_EQ(gmi::interpolated_quantile(v, 0.1), 1);     // position 1
  EXPECT_DOUBLE_EQ(gmi::interpolated_quantile(v, 0.05), 1);    // 0.5: clamped to 1
  // With 16 values the 90% one is 15.3 of 16: below the largest, which conformal takes.
  std::vector<double> w(16);
  for (int k = 0; k < 16; ++k) w[static_cast<std::size_t>(k)] = k + 1;
  EXPECT_NEAR(gmi::interpolated_quantile(w, 0.9), 15.3, 1e-12);
  EXPECT_EQ(gmi::conformal_quantile(w, 0.9), 16);
  EXPECT_THROW(gmi::empirical_quantile({}, 0.5), gmi::Error);
  EXPECT_THROW(gmi::interpolated_quantile(v, 1.5), gmi::Error);
}

TEST(ExpectedError, SpearmanRanksWithTies) {
  Eigen::VectorXd a(4), b(4), c(4);
  a << 1, 2, 2, 3;
  b << 1, 2, 3, 4;
  c << 10, 1, 0.5, 0.1;
  // Ranks of a: 1, 2.5, 2.5, 4; Pearson with 1..4 is 4.5 / sqrt(4.5 * 5).
  EXPECT_NEAR(gmi::eval::spearman(a, b), 4.5 / std::sqrt(22.5), 1e-12);
  EXPECT_NEAR(gmi::eval::spearman(b.array().exp().matrix(), b), 1.0, 1e-12);
  EXPECT_NEAR(gmi::eval::spearman(c, b), -1.0, 1e-12);
  Eigen::VectorXd lo = Eigen::VectorXd::Constant(4, 1.5), hi = Eigen::VectorXd::Constant(4, 3.5);
  const auto cal = gmi::eval::error_calibration(b, lo, hi, b);
  EXPECT_EQ(cal.count, 4);
  EXPECT_DOUBLE_EQ(cal.coverage, 0.5);  // 2 and 3 inside [1.5, 3.5]
  EXPECT_DOUBLE_EQ(cal.spearman, 1.0);
}

// The leave-one-out kriging deviation s_i of the closed form equals the kriging variance at u_i of
// the N - 1 system without sample i, solved explicitly, frame by frame; at a sample the expected
// error and its interval are 0 (kriging is exact there).
TEST(ExpectedError, LeaveOneOutDeviationEqualsTheExplicitSolve) {
  const auto model = shared_reach_model();
  const gmi::ErrorModel em(model);
  ASSERT_TRUE(em.available());
  ASSERT_TRUE(em.has_control());
  EXPECT_EQ(em.control_measure(), "effector position");
  const int N = model->samples(), T = model->frames();
  const Eigen::MatrixXd& u = model->points();
  for (int i : {0, 5, 11}) {
    double var = 0;
    for (int t = 0; t < T; ++t) {
      const gmi::FrameModel& fm = model->frame(t);
      Eigen::MatrixXd k(N, N);  // the bordered system of the other N - 1
      Eigen::VectorXd rhs(N);
      int r = 0;
      for (int a = 0; a < N; ++a) {
        if (a == i) continue;
        int c = 0;
        for (int b = 0; b < N; ++b) {
          if (b == i) continue;
          k(r, c++) = fm.reliability_variogram.evaluate((u.row(a) - u.row(b)).norm());
        }
        k(r, N - 1) = 1;
        rhs[r] = fm.reliability_variogram.evaluate((u.row(a) - u.row(i)).norm());
        ++r;
      }
      k.row(N - 1).setOnes();
      k(N - 1, N - 1) = 0;
      rhs[N - 1] = 1;
      const Eigen::VectorXd w = k.partialPivLu().solve(rhs);
      const double nu = w.dot(rhs) / fm.reliability_variogram.sill();
      var += fm.reliability_sill * nu / T;
    }
    EXPECT_NEAR(em.pose_samples().sd[i], std::sqrt(var), 1e-7 * std::sqrt(var)) << "sample " << i;
  }
  gmi::Synthesizer syn(model);
  // At a sample the kriging variance is 0: the pose's expected error and its interval are the
  // model's measured reproduction error of that sample (its field is that sample's there).
  const gmi::ExpectedError at = em.at(syn, model->controls().row(3).transpose());
  ASSERT_EQ(model->reproduction_errors().size(), model->samples());
  EXPECT_NEAR(at.pose.expected, model->reproduction_errors()[3], 1e-12);
  EXPECT_NEAR(at.pose.upper, model->reproduction_errors()[3], 1e-12);
  EXPECT_NEAR(at.pose.lower, model->reproduction_errors()[3], 1e-12);
  EXPECT_EQ(at.control.expected, 0);
  // Between samples it is positive and inside its interval.
  const gmi::ExpectedError mid =
      em.at(syn, (0.5 * (model->controls().row(3) + model->controls().row(4))).transpose());
  EXPECT_GT(mid.pose.expected, 0);
  EXPECT_LE(mid.pose.lower, mid.pose.expected);
  EXPECT_GE(mid.pose.upper, mid.pose.expected);
  EXPECT_GT(mid.control.upper, mid.control.lower);
  EXPECT_THROW(gmi::ErrorModel(model, 1.0), gmi::Error);
}

// Calibration against the ground truth of the reaching family (seed 1, 16 clips): at 200 random
// targets the expected hand error ranks the hand's actual distance from the noise-free target
// better than rho does, and its 80% intervals cover about 80% of the targets. Measured: from the
// weights alone Spearman 0.462 (rho 0.252), coverage 0.740, mean expected 5.02 cm against 4.57
// actual (Round 2's definition: 0.470, 0.760, 4.28); with the motion (the turn and height
// measured on it, Round 4) Spearman 0.787, coverage 0.750, mean 5.22
// (experiments/expected_error measures the same on seeds 1-5 at 500 targets, demo kernels).
TEST(ExpectedError, IntervalsCoverTheGroundTruthOfTheReachingFamily) {
  const auto model = reach_model("expected_error_truth");
  const gmi::ErrorModel em(model);
  gmi::Synthesizer syn(model);
  const int hand = model->skeleton()->index(std::string(gmi::gen::reach_hand_joint));
  const Eigen::MatrixXd controls = gmi::uniform_controls(*model, 200, 1);
  const Eigen::Index S = controls.rows();
  Eigen::VectorXd e(S), lo(S), hi(S), actual(S), rho(S), me(S), mlo(S), mhi(S);
  const gmi::gen::ReachSettings rs;
  for (Eigen::Index s = 0; s < S; ++s) {
    const Eigen::VectorXd c = controls.row(s).transpose();
    const gmi::Motion m = syn.synthesize(c);
    actual[s] = (gmi::joint_positions(m, m.frames - 1).row(hand).transpose() -
                 gmi::gen::reach_target(rs.radius, c[0], c[1]))
                    .norm();
    rho[s] = syn.reliability();
    const gmi::ExpectedError x = em.estimate(syn);
    e[s] = x.control.expected;
    lo[s] = x.control.lower;
    hi[s] = x.control.upper;
    const gmi::ExpectedError y = em.estimate(syn, m);
    me[s] = y.control.expected;
    mlo[s] = y.control.lower;
    mhi[s] = y.control.upper;
  }
  const auto cal = gmi::eval::error_calibration(e, lo, hi, actual, rho);
  std::printf("seed 1, 200 targets: Spearman %.3f (rho %.3f), coverage %.3f, mean %.2f / %.2f\n",
              cal.spearman, cal.spearman_rho, cal.coverage, cal.mean_expected, cal.mean_actual);
  EXPECT_GT(cal.coverage, 0.7);
  EXPECT_LT(cal.coverage, 0.9);
  EXPECT_GT(cal.spearman, 0.4);
  EXPECT_GT(cal.spearman, cal.spearman_rho);
  // The scale is the error's: the mean expected error within a factor 1.5 of the mean actual one.
  EXPECT_LT(cal.mean_expected / cal.mean_actual, 1.5);
  EXPECT_GT(cal.mean_expected / cal.mean_actual, 1 / 1.5);
  // With the motion (what gmi synth prints): the turn and height measured on it, the reach
  // expected. It ranks as the issue asks (Spearman at least 0.6) and better than the prediction
  // from the weights alone, and still covers.
  const auto with_motion = gmi::eval::error_calibration(me, mlo, mhi, actual, rho);
  std::printf("with the motion: Spearman %.3f, coverage %.3f, mean %.2f / %.2f\n",
              with_motion.spearman, with_motion.coverage, with_motion.mean_expected,
              with_motion.mean_actual);
  EXPECT_GT(with_motion.spearman, 0.6);
  EXPECT_GT(with_motion.spearman, cal.spearman);
  EXPECT_GT(with_motion.coverage, 0.7);
  EXPECT_LT(with_motion.coverage, 0.9);
  EXPECT_LT(with_motion.mean_expected / with_motion.mean_actual, 1.5);
  EXPECT_GT(with_motion.mean_expected / with_motion.mean_actual, 1 / 1.5);
}

// The control's seen part measured on the motion (ErrorModel::measured_control_error): for the
// reaching family's end effector, the hand's distance from the control's turn and height at the
// reach it has. Analytic: 0 at the control the motion achieves, the height's offset when only
// the height moves, the chord 2 r sin(d / 2) of the reach r when only the turn moves by d. The
// estimate with the motion carries it and adds the unseen reach: sqrt(m^2 + x^2) >= m.
TEST(ExpectedError, MeasuredControlErrorIsTheMotionsMiss) {
  const auto model = shared_reach_model();
  const gmi::ErrorModel& em = model->error_model();
  ASSERT_TRUE(em.has_unseen_control());
  gmi::Synthesizer syn(model);
  const Eigen::Vector2d c(130, 70);
  const gmi::Motion m = syn.synthesize(c);
  const Eigen::VectorXd achieved =
      gmi::extract_control(m, model->extractor(), model->body_root());
  EXPECT_NEAR(em.measured_control_error(m, achieved), 0, 1e-9);
  const int hand = model->skeleton()->index(std::string(gmi::gen::reach_hand_joint));
  const gmi::Vec3 p = gmi::joint_positions(m, m.frames - 1).row(hand).transpose();
  const gmi::Vec3 root = gmi::joint_positions(m, 0).row(model->body_root()).transpose();
  const double r = std::hypot(p.x() - root.x(), p.z() - root.z());
  Eigen::VectorXd higher = achieved;
  higher[1] += 3;
  EXPECT_NEAR(em.measured_control_error(m, higher), 3, 1e-9);
  Eigen::VectorXd turned = achieved;
  turned[0] += 10;
  EXPECT_NEAR(em.measured_control_error(m, turned), 2 * r * std::sin(5 * M_PI / 180), 1e-9 * r);
  // The estimate with the motion at c: its miss, inside an interval that adds the reach.
  syn.set_control(c);
  const gmi::ExpectedError e = em.estimate(syn, m);
  const double miss = em.measured_control_error(m, c);
  EXPECT_GT(miss, 0.1);  // the plain blend misses its target by more than a millimetre
  EXPECT_EQ(e.control_measured, miss);
  EXPECT_GE(e.control.lower, miss);
  EXPECT_LE(e.control.lower, e.control.expected);
  EXPECT_LE(e.control.expected, e.control.upper);
  EXPECT_GT(e.control.upper, miss);
  // The pose is the prediction's, and without the motion nothing is measured.
  const gmi::ExpectedError w = em.estimate(syn);
  EXPECT_EQ(w.pose.expected, e.pose.expected);
  EXPECT_TRUE(std::isnan(w.control_measured));
  // At a sample: the motion reproduces it and nothing is expected; the miss is the resampled
  // last frame's (measured 1e-4 cm: a micrometre).
  const gmi::ExpectedError at = em.measured_at(syn, model->controls().row(3).transpose());
  EXPECT_NEAR(at.control_measured, 0, 1e-3);
  EXPECT_EQ(at.control.upper, at.control_measured);
}

// gmi suggest --criterion error-after: the suggestions come in the order of their mean expected
// error after, and a sample added anywhere lowers the mean expected error (the variance falls
// everywhere with one more sample, and the expected error with it).
TEST(ExpectedError, SuggestRanksByTheExpectedErrorAfter) {
  const auto model = reach_model("expected_error_suggest");
  gmi::eval::SuggestSettings ss;
  ss.criterion = gmi::eval::parse_criterion("error-after");
  ss.count = 3;
  ss.after_candidates = 12;
  ss.after_points = 12;
  const auto list = gmi::eval::suggest_captures(*model, ss);
  ASSERT_EQ(list.size(), 3u);
  // The mean expected error now over the same evaluation grid (12 x 12 of the bounds).
  const gmi::ErrorModel em(model);
  gmi::Synthesizer syn(model);
  double now = 0;
  for (int i = 0; i < 12; ++i)
    for (int j = 0; j < 12; ++j) {
      Eigen::Vector2d c;
      c[0] = model->lower()[0] + (model->upper()[0] - model->lower()[0]) * i / 11.0;
      c[1] = model->lower()[1] + (model->upper()[1] - model->lower()[1]) * j / 11.0;
      now += em.at(syn, c).control.expected / 144;
    }
  EXPECT_LE(list[0].expected_after, list[1].expected_after);
  EXPECT_LE(list[1].expected_after, list[2].expected_after);
  EXPECT_LT(list[2].expected_after, now);
  EXPECT_GT(list[0].expected_after, 0.5 * now);  // one sample of 17 does not halve it
  std::printf("mean expected error now %.3f, after the suggestions %.3f, %.3f, %.3f\n", now,
              list[0].expected_after, list[1].expected_after, list[2].expected_after);
}

// The fitted exponent of FieldFitted (Auto's control): the least-squares log-log slope of the
// leave-one-out errors on the deviations, exact on a power law, clamped to [1, 3], the fallback
// when there is no slope.
TEST(ExpectedError, FittedExponentIsTheLogLogSlope) {
  Eigen::VectorXd s(6), e(6);
  s << 0.5, 1, 2, 3, 5, 8;
  for (int i = 0; i < 6; ++i) e[i] = 0.7 * std::pow(s[i], 2.4);
  EXPECT_NEAR(gmi::fitted_error_exponent(e, s, 2), 2.4, 1e-12);
  for (int i = 0; i < 6; ++i) e[i] = 0.7 * std::pow(s[i], 5.0);
  EXPECT_EQ(gmi::fitted_error_exponent(e, s, 2), gmi::kMaxFittedErrorExponent);
  for (int i = 0; i < 6; ++i) e[i] = 0.7 * std::pow(s[i], 0.3);
  EXPECT_EQ(gmi::fitted_error_exponent(e, s, 2), gmi::kMinFittedErrorExponent);
  // Samples with a zero error or deviation do not count: two left is no slope.
  Eigen::VectorXd e2(4), s2(4);
  e2 << 1, 0, 2, 3;
  s2 << 1, 2, 0, 3;
  EXPECT_EQ(gmi::fitted_error_exponent(e2, s2, 1.5), 1.5);
  e2 << 1, 2, 3, 4;
  s2 << 2, 2, 2, 2;  // equal deviations
  EXPECT_EQ(gmi::fitted_error_exponent(e2, s2, 1.5), 1.5);
  EXPECT_THROW(gmi::fitted_error_exponent(e2, s, 2), gmi::Error);
}

// Auto is the conformal power law of exponent 2 for the pose and, for the control, the residual
// field with conformal intervals at the exponent fitted to the control's own leave-one-out: the
// same estimate as FieldConformal given that exponent.
TEST(ExpectedError, AutoFitsTheControlExponent) {
  const auto model = shared_reach_model();
  const gmi::ErrorModel em(model);
  const auto& cs = em.control_samples();
  const double k = gmi::fitted_error_exponent(cs.error, cs.sd, gmi::kDefaultErrorExponent);
  EXPECT_EQ(em.control_exponent(), k);
  EXPECT_EQ(em.pose_exponent(), gmi::kDefaultErrorExponent);
  EXPECT_GE(k, gmi::kMinFittedErrorExponent);
  EXPECT_LE(k, gmi::kMaxFittedErrorExponent);
  EXPECT_NE(k, gmi::kDefaultErrorExponent);  // the fit moves it on this family
  const gmi::ErrorModel field(model, 0.8, gmi::ErrorMethod::FieldConformal, k);
  const gmi::ErrorModel pose(model, 0.8, gmi::ErrorMethod::Conformal);
  gmi::Synthesizer syn(model);
  const Eigen::MatrixXd controls = gmi::uniform_controls(*model, 5, 3);
  for (Eigen::Index s = 0; s < controls.rows(); ++s) {
    const Eigen::VectorXd c = controls.row(s).transpose();
    const gmi::ExpectedError a = em.at(syn, c), f = field.at(syn, c), p = pose.at(syn, c);
    EXPECT_NEAR(a.control.expected, f.control.expected, 1e-12 * f.control.expected);
    EXPECT_NEAR(a.control.upper, f.control.upper, 1e-12 * f.control.upper);
    EXPECT_EQ(a.pose.expected, p.pose.expected);
    EXPECT_GT(a.control.expected, 0);
  }
  // The pose's interval is the total-coverage one of its ratios r_i = e_i / s_i^2, scaled as the
  // expected error mean(r) s^2 is.
  const auto& ps = em.pose_samples();
  std::vector<double> r;
  double mean = 0;
  for (Eigen::Index i = 0; i < ps.error.size(); ++i) {
    r.push_back(ps.error[i] / (ps.sd[i] * ps.sd[i]));
    mean += r.back() / static_cast<double>(ps.error.size());
  }
  const auto [lo, hi] = gmi::conformal_interval(r, 0.8);
  // The reproduction errors' field f(c) is added to all three (Model::reproduction_errors):
  // e = mean s^2 + f, so the ratios of the differences are the ratios' own.
  const gmi::ExpectedError a = em.at(syn, controls.row(0).transpose());
  const double width = a.pose.upper - a.pose.lower, above = a.pose.expected - a.pose.lower;
  EXPECT_NEAR(width / above, (hi - lo) / (mean - lo), 1e-9 * (hi - lo) / (mean - lo));
  EXPECT_GT(a.pose.lower, 0);
  std::printf("fitted control exponent %.3f\n", k);
}
