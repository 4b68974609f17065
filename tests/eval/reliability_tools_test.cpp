// Greedy sample reduction and capture suggestions on a small generated reaching family, and the
// reliability figures rendered from its model.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "error_of.hpp"
#include "gmi/eval/figures.hpp"
#include "gmi/eval/reliability_tools.hpp"
#include "gmi/gen/family.hpp"
#include "gmi/interp/synthesizer.hpp"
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

TEST(Suggest, InsideTheBoundsLowestFirstAndApart) {
  const gmi::Model& model = *fixture().model;
  gmi::eval::SuggestSettings s;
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
  const Eigen::MatrixXd& u = model.points();
  double nn = 0;
  for (int i = 0; i < u.rows(); ++i) {
    double m = INFINITY;
    for (int j = 0; j < u.rows(); ++j)
      if (j != i) m = std::min(m, (u.row(i) - u.row(j)).norm());
    nn += m / u.rows();
  }
  double lowest = INFINITY;
  for (int a = 0; a < 40; ++a)
    for (int b = 0; b < 40; ++b) {
      Eigen::Vector2d c;
      for (int d = 0; d < 2; ++d)
        c[d] = model.lower()[d] + (model.upper()[d] - model.lower()[d]) * (d ? b : a) / 39.0;
      bool far = true;
      for (int i = 0; i < u.rows(); ++i)
        far = far && (c.cwiseQuotient(model.scales()).transpose() - u.row(i)).norm() >= 0.5 * nn;
      if (!far) continue;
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
