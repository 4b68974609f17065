// The per-pose kernel (pose_kernel.hpp) and the reliability it gives (docs/method.md): the shape
// fit recovers an analytic variogram, the kernel has no jump at a sample, and rho is 1 at a sample
// and falls monotonically along a ray leaving it.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "gmi/gen/family.hpp"
#include "gmi/gen/reach.hpp"
#include "gmi/interp/builder.hpp"
#include "gmi/interp/pose_kernel.hpp"
#include "gmi/runtime/synthesizer.hpp"
#include "reach_family.hpp"
#include "test_paths.hpp"

namespace {

// The demo's family (16 scattered reaching clips, seed 1), prepared once per process, and a
// per-pose model with the default (pairwise) kernel and p fixed to 1.
struct Fixture {
  gmi::SampleSet samples;
  std::shared_ptr<const gmi::Model> model;
};

const Fixture& fixture() {
  static const Fixture f = [] {
    Fixture x;
    x.samples = gmi::test::reach_family_samples("kernel_family", gmi::gen::ReachSettings{});
    gmi::SilentProgress quiet;
    gmi::BuildSettings bs = gmi::BuildSettings::from(x.samples.manifest);
    bs.variogram.p.fixed = gmi::geostat::VariogramShape::stable(1.0);
    x.model = gmi::build_model(x.samples, bs, quiet);
    return x;
  }();
  return f;
}

TEST(PoseKernel, ShapeFitRecoversAnAnalyticVariogram) {
  for (double p : {0.0, 0.5, 1.0, 1.5, 2.0}) {
    const auto shape = p == 0 ? gmi::geostat::VariogramShape::spherical()
                              : gmi::geostat::VariogramShape::stable(p);
    const auto truth = gmi::geostat::VariogramModel::from(shape, 0, 3.0, 0.8);
    Eigen::VectorXd h(10), g(10), n = Eigen::VectorXd::Constant(10, 7.0);
    for (int u = 0; u < 10; ++u) {
      h[u] = 0.1 * (u + 0.5);
      g[u] = truth(h[u]);
    }
    const auto fit = gmi::fit_shape(h, g, n, shape, 0.01, 2.0, false);
    EXPECT_NEAR(fit.theta0, 0, 1e-12) << "p = " << p;
    EXPECT_NEAR(fit.theta1, 3.0, 3e-3) << "p = " << p;
    EXPECT_NEAR(fit.theta2, 0.8, 1e-3) << "p = " << p;
    // With a nugget allowed, a pure nugget-plus-sill curve gives its nugget back.
    const auto with_nugget = gmi::geostat::VariogramModel::from(shape, 0.5, 2.5, 0.8);
    for (int u = 0; u < 10; ++u) g[u] = with_nugget(h[u]);
    const auto fit2 = gmi::fit_shape(h, g, n, shape, 0.01, 2.0, true);
    EXPECT_NEAR(fit2.theta0, 0.5, 5e-3) << "p = " << p;
    EXPECT_NEAR(fit2.theta2, 0.8, 5e-3) << "p = " << p;
  }
}

TEST(PoseKernel, KernelsAreNuggetFreeAndChangeSmoothlyOverTime) {
  const gmi::Model& m = *fixture().model;
  std::vector<double> steps;
  for (int t = 0; t < m.frames(); ++t) {
    const auto& v = m.frame(t).reliability_variogram;
    EXPECT_EQ(v.theta0, 0) << "frame " << t;
    EXPECT_NEAR(v.sill(), 1, 1e-12) << "frame " << t;
    if (t > 0)
      steps.push_back(std::abs(std::log(v.theta2 / m.frame(t - 1).reliability_variogram.theta2)));
  }
  std::sort(steps.begin(), steps.end());
  std::printf("range change per frame: median %.4f, worst %.4f (log)\n", steps[steps.size() / 2],
              steps.back());
  // Pooled over +-4 frames and regularized over time: no frame doubles or halves the range of the
  // one before, and the typical change is under 5%. (The paper's per-frame scalar fits jumped
  // between a pure nugget and long ranges from one frame to the next.)
  EXPECT_LT(steps.back(), std::log(2.0));
  EXPECT_LT(steps[steps.size() / 2], 0.05);
}

TEST(Reliability, OneAtASampleAndNoJumpWithinAHair) {
  const auto& f = fixture();
  gmi::Synthesizer syn(f.model);
  Eigen::VectorXd q(f.model->channels()), q_hair(f.model->channels());
  for (int i = 0; i < f.model->samples(); ++i) {
    const Eigen::VectorXd c = f.model->controls().row(i).transpose();
    syn.set_control(c);
    EXPECT_EQ(syn.reliability(), 1.0);
    const int t = f.model->frames() - 1;
    syn.pose_vector(t, q);
    // The control vector as a user would type it: rounded to 6 decimals (at most 5e-7 away).
    Eigen::VectorXd hair = c;
    for (int d = 0; d < hair.size(); ++d) hair[d] = std::round(hair[d] * 1e6) / 1e6 + 4e-7;
    syn.set_control(hair);
    EXPECT_GT(syn.reliability(), 0.999) << f.model->sample_names()[i];
    syn.pose_vector(t, q_hair);
    EXPECT_LT((q - q_hair).cwiseAbs().maxCoeff(), 1e-4) << f.model->sample_names()[i];
  }
}

TEST(Reliability, FallsMonotonicallyAlongARayLeavingASample) {
  const auto& f = fixture();
  const gmi::Model& m = *f.model;
  gmi::Synthesizer syn(f.model);
  const Eigen::RowVectorXd centroid = m.controls().colwise().mean();
  int rays = 0;
  for (int i = 0; i < m.samples(); ++i) {
    // Outward from the centroid of the samples, up to half the way to the nearest other sample.
    const Eigen::RowVectorXd ci = m.controls().row(i);
    Eigen::RowVectorXd dir = (ci - centroid).array() / m.scales().transpose().array();
    if (dir.norm() < 1e-9) continue;
    dir.normalize();
    double nearest = INFINITY;
    for (int j = 0; j < m.samples(); ++j)
      if (j != i)
        nearest = std::min(
            nearest,
            ((m.controls().row(j) - ci).array() / m.scales().transpose().array()).matrix().norm());
    double previous = 1.0;
    for (int k = 1; k <= 20; ++k) {
      const double h = 0.5 * nearest * k / 20;
      const Eigen::VectorXd c =
          (ci.array() + h * dir.array() * m.scales().transpose().array()).transpose();
      syn.set_control(c);
      const double rho = syn.reliability();
      EXPECT_LT(rho, previous) << m.sample_names()[i] << " step " << k;
      previous = rho;
    }
    EXPECT_LT(previous, 0.999);
    ++rays;
  }
  EXPECT_GE(rays, 10);
}

}  // namespace

namespace {

// A small, short reaching family (8 clips of about 13 frames) for the anisotropy search, which
// builds N x 30 models: prepared once per process.
const gmi::SampleSet& kernel_short_family() {
  static const gmi::SampleSet s = [] {
    gmi::gen::ReachSettings rs;
    rs.samples = 8;
    rs.base_frames = 10;
    rs.frames_per_cm = 0;
    rs.hold_frames = 3;
    return gmi::test::reach_family_samples("anisotropy_family", rs);
  }();
  return s;
}

}  // namespace

TEST(Anisotropy, ChosenScalesAreTheModelsAndNeverScoreWorseThanIsotropic) {
  const gmi::SampleSet& s = kernel_short_family();
  gmi::SilentProgress quiet;
  gmi::BuildSettings iso = gmi::BuildSettings::from(s.manifest);
  gmi::BuildReport iso_report;
  gmi::build_model(s, iso, quiet, &iso_report);
  ASSERT_EQ(iso_report.p_criterion, "constraint");
  double iso_best = INFINITY;
  for (const auto& [shape, score] : iso_report.p_scores) iso_best = std::min(iso_best, score);

  gmi::BuildSettings an = iso;
  an.anisotropy = true;
  gmi::BuildReport report;
  const auto model = gmi::build_model(s, an, quiet, &report);
  ASSERT_EQ(report.axis_factors.size(), 2u);
  EXPECT_EQ(report.axis_factors[1], 1.0);  // the last axis is never searched
  EXPECT_NE(std::find(an.anisotropy_candidates.begin(), an.anisotropy_candidates.end(),
                      report.axis_factors[0]),
            an.anisotropy_candidates.end());
  // Factor 1 with every shape is among the choices: the search can only do as well or better.
  EXPECT_GT(report.anisotropy_score, 0);
  EXPECT_LE(report.anisotropy_score, iso_best * (1 + 1e-12));
  for (int d = 0; d < 2; ++d)
    EXPECT_DOUBLE_EQ(model->scales()[d], s.scales[d] * report.axis_factors[d]);
  // Still exact at every sample.
  gmi::Synthesizer syn(model);
  const int t = model->frames() - 1;
  Eigen::VectorXd q(model->channels());
  for (int i = 0; i < s.size(); ++i) {
    syn.set_control(s.controls.row(i).transpose());
    syn.pose_vector(t, q);
    EXPECT_LT((q - s.values[t].row(i).transpose()).cwiseAbs().maxCoeff(), 1e-8) << s.names[i];
    EXPECT_EQ(syn.reliability(), 1.0);
  }
}
