// Reliability tools on a small generated reaching family: the batched reliabilities against the
// one-query path, the reliability grid (rho = 1 at the samples, lower between, its spec resolved
// and checked), and the per-frame variogram views.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "error_of.hpp"
#include "gmi/align/root.hpp"
#include "gmi/core/limits.hpp"
#include "gmi/gen/family.hpp"
#include "gmi/geostat/kriging.hpp"
#include "gmi/interp/builder.hpp"
#include "gmi/interp/frame_variogram.hpp"
#include "gmi/runtime/kernel_series.hpp"
#include "gmi/runtime/reliability_grid.hpp"
#include "gmi/runtime/synthesizer.hpp"
#include "test_paths.hpp"

namespace fs = std::filesystem;
using gmi::test::error_of;
using ::testing::HasSubstr;

namespace {

// 7 scattered reaching clips of about 30 frames (fast reaches, a short hold), per-pose mode with
// the pairwise kernel, built once per test process.
struct ReliabilityFixture {
  gmi::Manifest manifest;
  gmi::SampleSet samples;
  std::shared_ptr<const gmi::Model> model;
};

const ReliabilityFixture& reliability_fixture() {
  static const ReliabilityFixture f = [] {
    ReliabilityFixture x;
    gmi::gen::ReachSettings rs;
    rs.samples = 7;
    rs.seed = 5;
    rs.base_frames = 12;
    rs.frames_per_cm = 0.08;
    rs.hold_frames = 3;
    const fs::path dir = gmi::test::scratch("reliability_tools_family");
    fs::remove_all(dir);
    auto fam = gmi::gen::write_reach_family(dir, rs);
    x.manifest = gmi::load_manifest(fam.manifest);
    gmi::SilentProgress quiet;
    x.samples = gmi::prepare_samples(x.manifest, quiet);
    x.model = gmi::build_model(x.samples, gmi::BuildSettings::from(x.manifest), quiet);
    return x;
  }();
  return f;
}

}  // namespace

TEST(Reliabilities, BatchMatchesOneQueryAtATime) {
  const auto& model = reliability_fixture().model;
  gmi::Synthesizer syn(model);
  // 300 queries (more than one batch): the samples themselves and points inside and beyond the
  // bounds.
  const int S = 300;
  Eigen::MatrixXd c(S, 2);
  for (int q = 0; q < S; ++q) {
    if (q < model->samples()) {
      c.row(q) = model->controls().row(q);
    } else {
      const double a = std::fmod(q * 0.618034, 1.0), b = std::fmod(q * 0.414214, 1.0);
      c.row(q) << -20 + 260 * a, -20 + 240 * b;
    }
  }
  Eigen::VectorXd batch(S);
  syn.set_control(Eigen::Vector2d(50, 60));
  syn.reliabilities(c, batch);
  EXPECT_EQ(syn.control(), Eigen::Vector2d(50, 60));  // the current control is left alone
  for (int q = 0; q < S; ++q) {
    syn.set_control(c.row(q).transpose());
    EXPECT_NEAR(batch[q], syn.reliability(), 1e-10) << q;
  }
  for (int i = 0; i < model->samples(); ++i) EXPECT_EQ(batch[i], 1.0) << "sample " << i;
  Eigen::VectorXd wrong(S - 1);
  EXPECT_THAT(error_of([&] { syn.reliabilities(c, wrong); }), HasSubstr("output has 299 entries"));
  Eigen::MatrixXd bad = c;
  bad(7, 1) = std::nan("");
  EXPECT_THAT(error_of([&] { syn.reliabilities(bad, batch); }),
              HasSubstr("control vector 7: axis 'height' is not finite"));
}

// rho with one more sample and the kernels held: against kriging systems built with the added
// point (geostat), frame by frame, and its properties (1 at the added point, never lower than
// now, unchanged when the point is a sample).
TEST(Reliabilities, AfterAddingASampleMatchesTheEnlargedKrigingSystem) {
  const auto& model = fixture().model;
  gmi::Synthesizer syn(model);
  // 40 queries spread over the bounds (a Kronecker sequence).
  Eigen::MatrixXd c(40, 2);
  for (int q = 0; q < 40; ++q)
    for (int d = 0; d < 2; ++d) {
      const double f = std::fmod(0.5 + q * (d ? 0.7548776662 : 0.5698402910), 1.0);
      c(q, d) = model->lower()[d] + f * (model->upper()[d] - model->lower()[d]);
    }
  Eigen::MatrixXd extras(3, 2);
  extras.row(0) = 0.5 * (model->lower() + model->upper()).transpose();
  extras.row(1) = c.row(5);                 // one of the queries itself
  extras.row(2) = model->controls().row(2);  // a sample
  Eigen::MatrixXd after(c.rows(), extras.rows());
  syn.reliabilities_after(c, extras, after);
  Eigen::VectorXd now(c.rows());
  syn.reliabilities(c, now);
  const int T = model->frames(), N = model->samples();
  for (int e = 0; e < 2; ++e) {
    Eigen::MatrixXd points(N + 1, 2);
    points.topRows(N) = model->points();
    points.row(N) = extras.row(e).cwiseQuotient(model->scales().transpose());
    Eigen::MatrixXd uq = c;
    for (int q = 0; q < c.rows(); ++q) uq.row(q) = c.row(q).cwiseQuotient(model->scales().transpose());
    Eigen::VectorXd var = Eigen::VectorXd::Zero(c.rows()), v(c.rows()), r(c.rows());
    double sill = 0;
    for (int t = 0; t < T; ++t) {
      const auto& fm = model->frame(t);
      gmi::geostat::KrigingSystem sys(points, fm.reliability_variogram);
      sys.variance_batch(uq, v, r);
      var += fm.reliability_sill * v.cwiseMax(0.0) / fm.reliability_variogram.sill();
      sill += fm.reliability_sill;
    }
    for (int q = 0; q < c.rows(); ++q)
      EXPECT_NEAR(after(q, e), gmi::geostat::reliability(var[q] / sill), 1e-7) << e << " " << q;
  }
  EXPECT_NEAR(after(5, 1), 1.0, 1e-6);  // the added point is known exactly
  for (int q = 0; q < c.rows(); ++q) {
    for (int e = 0; e < 3; ++e) EXPECT_GE(after(q, e), now[q] - 1e-12) << e << " " << q;
    EXPECT_NEAR(after(q, 2), now[q], 1e-10) << q;  // adding a sample again changes nothing
  }
  Eigen::MatrixXd wrong(c.rows(), 2);
  EXPECT_THAT(error_of([&] { syn.reliabilities_after(c, extras, wrong); }),
              HasSubstr("output is 40 x 2 for 40 control vectors and 3 added"));
  Eigen::MatrixXd bad = extras;
  bad(1, 0) = std::nan("");
  EXPECT_THAT(error_of([&] { syn.reliabilities_after(c, bad, after); }),
              HasSubstr("added control vector 1: axis 'turn' is not finite"));
}

TEST(ReliabilityGrid, OneAtSamplesLowerBetweenAndTheSpecResolved) {
  const gmi::Model& model = *reliability_fixture().model;
  gmi::interp::GridSpec spec;
  spec.nx = 41;
  spec.ny = 37;
  const auto g = gmi::interp::reliability_grid(model, spec);
  // NaN ranges and the empty fixed vector resolved to the bounds and their midpoint.
  EXPECT_EQ(g.spec.x_min, model.lower()[0]);
  EXPECT_EQ(g.spec.x_max, model.upper()[0]);
  EXPECT_EQ(g.spec.y_min, model.lower()[1]);
  EXPECT_EQ(g.spec.y_max, model.upper()[1]);
  ASSERT_EQ(g.spec.fixed.size(), 2);
  EXPECT_DOUBLE_EQ(g.spec.fixed[0], 0.5 * (model.lower()[0] + model.upper()[0]));
  ASSERT_EQ(g.rho.rows(), 37);
  ASSERT_EQ(g.rho.cols(), 41);
  ASSERT_EQ(g.xs.size(), 41);
  ASSERT_EQ(g.ys.size(), 37);
  EXPECT_NEAR(g.xs[0], g.spec.x_min + 0.5 * (g.spec.x_max - g.spec.x_min) / 41, 1e-12);
  // Every cell is the library's rho at the cell centre; no cell centre is a sample, so all < 1,
  // and some cell is far enough from every sample to be clearly lower.
  gmi::Synthesizer syn(reliability_fixture().model);
  for (int j = 0; j < 37; j += 6)
    for (int i = 0; i < 41; i += 5) {
      syn.set_control(Eigen::Vector2d(g.xs[i], g.ys[j]));
      EXPECT_NEAR(g.rho(j, i), syn.reliability(), 1e-10) << i << "," << j;
    }
  EXPECT_LT(g.rho.maxCoeff(), 1.0);
  EXPECT_GE(g.rho.minCoeff(), 0.0);
  EXPECT_LT(g.rho.minCoeff(), 0.9);
  // A grid whose cell centre falls on a sample (a 2 x 2 grid centred on it, cells 2 units wide)
  // has rho = 1 exactly there.
  const Eigen::VectorXd s0 = model.controls().row(3).transpose();
  gmi::interp::GridSpec on;
  on.nx = on.ny = 2;
  on.x_min = s0[0] - 1;
  on.x_max = s0[0] + 3;
  on.y_min = s0[1] - 1;
  on.y_max = s0[1] + 3;
  const auto g2 = gmi::interp::reliability_grid(model, on);
  ASSERT_EQ(g2.xs[0], s0[0]);
  ASSERT_EQ(g2.ys[0], s0[1]);
  EXPECT_EQ(g2.rho(0, 0), 1.0);
  EXPECT_LT(g2.rho(1, 1), 1.0);
}

TEST(ReliabilityGrid, BadSpecsNameTheirField) {
  const gmi::Model& model = *reliability_fixture().model;
  auto err = [&](auto change) {
    gmi::interp::GridSpec s;
    s.nx = s.ny = 4;
    change(s);
    return error_of([&] { gmi::interp::reliability_grid(model, s); });
  };
  EXPECT_THAT(err([](auto& s) { s.axis_x = 2; }), HasSubstr("grid axis_x: axis 2 is not one of"));
  EXPECT_THAT(err([](auto& s) { s.axis_y = -1; }), HasSubstr("grid axis_y: axis -1"));
  EXPECT_THAT(err([](auto& s) { s.axis_y = 0; }), HasSubstr("both are axis 0"));
  EXPECT_THAT(err([](auto& s) { s.fixed = Eigen::Vector3d(1, 2, 3); }),
              HasSubstr("grid fixed: has 3 value(s), the model has 2 axes"));
  EXPECT_THAT(err([](auto& s) { s.x_min = 5, s.x_max = 5; }),
              HasSubstr("grid x_min, x_max: the range [5, 5] is empty"));
  EXPECT_THAT(err([](auto& s) { s.y_max = INFINITY; }), HasSubstr("grid y_max: is not finite"));
  EXPECT_THAT(err([](auto& s) { s.nx = 1; }), HasSubstr("grid nx: 1 cells; need at least 2"));
  EXPECT_THAT(err([](auto& s) { s.ny = 0; }), HasSubstr("grid ny"));
  EXPECT_THAT(
      err([](auto& s) { s.nx = s.ny = 2001; }),
      HasSubstr("2001 x 2001 cells; at most " + std::to_string(gmi::limits::kMaxGridCells)));
}

TEST(KernelSeries, TheModelsKernelsInTheDataUnits) {
  const gmi::Model& model = *reliability_fixture().model;
  const auto s = gmi::interp::kernel_series(model);
  const int T = model.frames();
  ASSERT_EQ(s.theta2.size(), T);
  EXPECT_EQ(s.family, "stable");
  for (int t = 0; t < T; ++t) {
    EXPECT_NEAR(s.sill[t], model.frame(t).reliability_sill, 1e-9 * s.sill[t]) << t;
    EXPECT_EQ(s.theta2[t], model.frame(t).reliability_variogram.theta2);
    EXPECT_EQ(s.p[t], model.shape().p);
  }
  // gamma(0) = 0, rising to the sill far beyond the range.
  const int t = T / 2;
  const Eigen::VectorXd g =
      gmi::interp::fitted_variogram(model, t, Eigen::Vector3d(0, s.theta2[t], 1e6 * s.theta2[t]));
  EXPECT_EQ(g[0], 0.0);
  EXPECT_GT(g[1], 0.3 * s.sill[t]);
  EXPECT_NEAR(g[2], s.sill[t], 1e-9 * s.sill[t]);
  EXPECT_THAT(error_of([&] { gmi::interp::fitted_variogram(model, T, Eigen::Vector2d(0, 1)); }),
              HasSubstr("frame " + std::to_string(T) + ": outside the model's aligned frames [0, " +
                        std::to_string(T) + ")"));
  EXPECT_THAT(error_of([&] { gmi::interp::check_frame(model, -1); }), HasSubstr("frame -1"));
}

TEST(FrameVariogram, PairCloudOfTheTrendResidualsAndThePooledBins) {
  const ReliabilityFixture& f = reliability_fixture();
  const gmi::Model& model = *f.model;
  const int N = model.samples(), t = model.frames() / 2;
  const auto v = gmi::interp::frame_variogram(f.samples, model, t);
  ASSERT_TRUE(v.pairwise);
  ASSERT_EQ(v.pair_h.size(), N * (N - 1) / 2);
  // Independent residuals: least squares of the body joint positions on [1, u].
  const Eigen::MatrixXd& u = model.points();
  Eigen::MatrixXd X(N, 3);
  X << Eigen::VectorXd::Ones(N), u;
  const std::vector<int> body = gmi::align::body_joints(*f.samples.skeleton, f.samples.body_root);
  Eigen::MatrixXd F(N, 3 * body.size());
  for (int i = 0; i < N; ++i) {
    const Eigen::MatrixX3d p = gmi::joint_positions(f.samples.aligned[i], t);
    for (std::size_t b = 0; b < body.size(); ++b) F.block<1, 3>(i, 3 * b) = p.row(body[b]);
  }
  const Eigen::MatrixXd R = F - X * X.colPivHouseholderQr().solve(F);
  for (Eigen::Index k = 0; k < v.pair_h.size(); ++k) {
    const int i = v.pair_i[k], j = v.pair_j[k];
    EXPECT_NEAR(v.pair_h[k], (u.row(i) - u.row(j)).norm(), 1e-12);
    const double expect = 0.5 * (R.row(i) - R.row(j)).squaredNorm() / body.size();
    EXPECT_NEAR(v.pair_gamma[k], expect, 1e-8 * (1 + expect)) << i << "," << j;
  }
  // Bins: the pairs within (0, h_max / 2], and the fitted estimate pooled over t +- pool with
  // triangular weights.
  EXPECT_EQ(v.bin_count.sum(), (v.pair_h.array() <= v.h_max / 2 + 1e-12).count());
  const int w = f.manifest.variogram.pool;
  ASSERT_GT(w, 0);
  Eigen::VectorXd pooled = Eigen::VectorXd::Zero(v.bin_gamma.size());
  double wsum = 0;
  for (int s = t - w; s <= t + w; ++s) {
    const double ws = 1.0 - std::abs(s - t) / (w + 1.0);
    pooled += ws * gmi::interp::frame_variogram(f.samples, model, s).bin_gamma;
    wsum += ws;
  }
  EXPECT_TRUE(v.fitted_to.isApprox(pooled / wsum, 1e-10));
  EXPECT_NEAR(v.fitted.sill(), model.frame(t).reliability_sill, 1e-9 * v.fitted.sill());
  EXPECT_THAT(error_of([&] { gmi::interp::frame_variogram(f.samples, model, -3); }),
              HasSubstr("frame -3: outside"));
  gmi::SampleSet renamed = f.samples;
  renamed.names[2] = "someone_else";
  EXPECT_THAT(error_of([&] { gmi::interp::frame_variogram(renamed, model, t); }),
              HasSubstr("is in the model but not in the prepared samples"));
}
