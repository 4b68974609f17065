// One test per way an input can be degenerate or invalid: a defined outcome or a clear gmi::Error.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "error_of.hpp"
#include "gmi/core/error.hpp"
#include "gmi/geostat/cv.hpp"
#include "gmi/geostat/fit.hpp"
#include "gmi/geostat/kriging.hpp"
#include "gmi/geostat/trend.hpp"
#include "gmi/geostat/variogram.hpp"

namespace gg = gmi::geostat;
using gmi::test::error_of;
using ::testing::HasSubstr;

namespace {

Eigen::MatrixXd grid(int k) {  // k x k points in [0, 1]^2
  Eigen::MatrixXd p(k * k, 2);
  for (int i = 0; i < k; ++i)
    for (int j = 0; j < k; ++j) p.row(i * k + j) << i / (k - 1.0), j / (k - 1.0);
  return p;
}

const gg::VariogramModel kModel =
    gg::VariogramModel::from(gg::VariogramShape::stable(1), 0, 1, 0.5);

}  // namespace

TEST(GeostatDegenerate, DuplicatePointsAreNamed) {
  Eigen::MatrixXd p = grid(3);
  p.row(5) = p.row(2);
  const std::string m = error_of([&] { gg::KrigingSystem(p, kModel); });
  EXPECT_THAT(m, HasSubstr("duplicate points: rows 2 and 5"));
  EXPECT_THAT(m, HasSubstr("hint"));
  // The variogram skips the h = 0 pair and counts it.
  const gg::PairBinning bins(p);
  EXPECT_EQ(bins.duplicate_pairs(), 1);
  // Leave-one-out refuses too.
  EXPECT_THAT(error_of([&] { gg::leave_one_out(p, Eigen::VectorXd::Zero(9), kModel); }),
              HasSubstr("rows 2 and 5"));
}

TEST(GeostatDegenerate, TooFewSamplesForTheTrend) {
  const Eigen::MatrixXd p = Eigen::MatrixXd::Random(3, 2);  // N = 3 < D + 2 = 4
  EXPECT_THAT(error_of([&] { gg::TrendDesign{p}; }), HasSubstr("N = 3, need N >= D + 2 = 4"));
  gg::KrigingSettings uk;
  uk.form = gg::KrigingForm::universal;
  EXPECT_THAT(error_of([&] { gg::KrigingSystem(p, kModel, uk); }), HasSubstr("N >= D + 2 = 4"));
  const Eigen::MatrixXd q = grid(2);  // N = 4: trend fine, but a LOO fold keeps only 3
  EXPECT_THAT(error_of([&] { gg::leave_one_out(q, Eigen::VectorXd::Zero(4), kModel); }),
              HasSubstr("each fold keeps N - 1 = 3"));
}

TEST(GeostatDegenerate, PointsOnALineHaveARankDeficientDesign) {
  Eigen::MatrixXd p(5, 2);
  for (int i = 0; i < 5; ++i) p.row(i) << i, 2 * i;
  EXPECT_THAT(error_of([&] { gg::TrendDesign{p}; }), HasSubstr("has rank 2 < D + 1 = 3"));
}

TEST(GeostatDegenerate, AllEqualValuesGiveAFlatDefinedResult) {
  const Eigen::MatrixXd p = grid(4);
  const Eigen::VectorXd z = Eigen::VectorXd::Constant(16, 2.5);
  const gg::TrendDesign design(p);
  const Eigen::MatrixXd r = design.residuals(z);
  const auto v = gg::empirical_variogram(p, r.col(0));
  EXPECT_GE(v.nonempty_bins(), 2);
  EXPECT_LT(v.max_gamma(), 1e-20);
  // Exactly zero residuals: flat fit, unit scale, no NaN.
  const auto fit = gg::fit_variogram(gg::empirical_variogram(p, Eigen::VectorXd::Zero(16)),
                                     gg::VariogramShape::stable(1.5));
  EXPECT_TRUE(fit.flat);
  EXPECT_THAT(fit.warning, HasSubstr("trend is exact"));
  EXPECT_EQ(fit.model.theta1, 1.0);
  EXPECT_FALSE(fit.linear_fallback);
  // Round-off residuals (~1e-16) fit without NaN too.
  const auto fit2 = gg::fit_variogram(v, gg::VariogramShape::stable(1.5));
  EXPECT_TRUE(std::isfinite(fit2.objective));
  EXPECT_TRUE(std::isfinite(fit2.model.theta1));
  const gg::KrigingSystem sys(p, fit.model);
  const auto e = sys.estimate(Eigen::Vector2d(0.3, 0.7), Eigen::VectorXd::Zero(16));
  EXPECT_EQ(e.prediction, 0.0);
  EXPECT_TRUE(std::isfinite(e.variance));
  EXPECT_GE(e.reliability, 0);
  EXPECT_LE(e.reliability, 1);
  const auto sel = gg::select_p(p, z);
  for (const auto& l : sel.loo) {
    EXPECT_TRUE(std::isfinite(l.rmse));
    EXPECT_LT(l.rmse, 1e-12);
  }
}

TEST(GeostatDegenerate, FewerThanTwoNonEmptyBinsFallsBackToLinear) {
  // Two tight clusters far apart: the only pairs within h_max / 2 are inside the clusters.
  Eigen::MatrixXd p(4, 1);
  p << 0, 1, 10, 11;
  const Eigen::VectorXd r = (Eigen::VectorXd(4) << 0.1, -0.2, 0.3, 0.0).finished();
  const auto v = gg::empirical_variogram(p, r);
  EXPECT_EQ(v.nonempty_bins(), 1);
  const auto fit = gg::fit_variogram(v, gg::VariogramShape::stable(1.0));
  EXPECT_TRUE(fit.linear_fallback);
  EXPECT_EQ(fit.model.type, gg::ModelType::linear);
  EXPECT_THAT(fit.warning, HasSubstr("fewer than 2: fell back to a linear variogram model"));
  EXPECT_GT(fit.model.theta1, 0);
  EXPECT_TRUE(std::isfinite(fit.model.theta1));
  const gg::KrigingSystem sys(p, fit.model);
  const auto e = sys.estimate(Eigen::VectorXd::Constant(1, 5.0), r);
  EXPECT_TRUE(std::isfinite(e.prediction));
  EXPECT_NEAR(e.weights.sum(), 1, 1e-12);
}

TEST(GeostatDegenerate, NumericallySingularSystemIsRefusedWithItsConditionNumber) {
  Eigen::MatrixXd p = grid(4);
  p(5, 0) += 1e-9;  // nearly coincident with nothing, but a Gaussian model with a long range
  const auto gau = gg::VariogramModel::from(gg::VariogramShape::stable(2), 0, 1, 50);
  const std::string m = error_of([&] { gg::KrigingSystem(p, gau); });
  EXPECT_THAT(m, HasSubstr("numerically singular (reciprocal condition number"));
  EXPECT_THAT(m, HasSubstr("Stb2"));
}

TEST(GeostatDegenerate, InvalidModelsNameTheField) {
  const Eigen::MatrixXd p = grid(3);
  auto bad = kModel;
  bad.theta0 = -1;
  EXPECT_THAT(error_of([&] { gg::KrigingSystem(p, bad); }),
              HasSubstr("theta0 (nugget) must be >= 0"));
  bad = kModel;
  bad.theta2 = 0;
  EXPECT_THAT(error_of([&] { bad.validate(); }), HasSubstr("theta2 (range) must be > 0"));
  bad = kModel;
  bad.p = 3;
  EXPECT_THAT(error_of([&] { bad.validate(); }), HasSubstr("p must be in (0, 2]"));
  bad = kModel;
  bad.theta1 = NAN;
  EXPECT_THAT(error_of([&] { bad.validate(); }), HasSubstr("non-finite parameter"));
}

TEST(GeostatDegenerate, BadSettingsAndSizesNameTheField) {
  gg::VariogramSettings vs;
  vs.bins = 0;
  EXPECT_THAT(error_of([&] { vs.validate(); }), HasSubstr("bins"));
  gg::FitSettings fs;
  fs.max_iterations = 0;
  EXPECT_THAT(error_of([&] { fs.validate(); }), HasSubstr("max_iterations"));
  gg::PSelectionSettings ps;
  ps.candidates = {};
  EXPECT_THAT(error_of([&] { gg::select_p(grid(3), Eigen::VectorXd::Zero(9), ps); }),
              HasSubstr("list of exponents is empty"));
  ps.candidates = {gg::VariogramShape::stable(2.5)};
  EXPECT_THAT(error_of([&] { gg::select_p(grid(3), Eigen::VectorXd::Zero(9), ps); }),
              HasSubstr("must be in (0, 2], got 2.5"));
  const gg::KrigingSystem sys(grid(3), kModel);
  Eigen::MatrixXd alpha(5, 1);
  EXPECT_THAT(error_of([&] { sys.dual(Eigen::MatrixXd::Zero(9, 1), alpha); }),
              HasSubstr("expected N x M and (N + P) x M with N = 9, P = 1"));
  EXPECT_THAT(error_of([&] { sys.estimate(Eigen::Vector3d::Zero(), Eigen::VectorXd::Zero(9)); }),
              HasSubstr("query has 3 coordinates, expected 2"));
  EXPECT_THAT(error_of([&] { gg::PairBinning(Eigen::MatrixXd::Zero(1, 2)); }),
              HasSubstr("need at least 2 points"));
}

// The one vocabulary of the exponent: "sph" or a stable p in (0, 2]; name() reads back; "auto"
// only as a choice.
TEST(GeostatModel, ShapeParsing) {
  EXPECT_EQ(gg::VariogramShape::parse("sph", "--p"), gg::VariogramShape::spherical());
  EXPECT_EQ(gg::VariogramShape::parse("1.5", "--p"), gg::VariogramShape::stable(1.5));
  EXPECT_EQ(gg::VariogramShape::parse("2", "--p"), gg::VariogramShape::stable(2));
  for (const auto& s : gg::default_shape_candidates())
    EXPECT_EQ(gg::VariogramShape::parse(s.name(), "x"), s);
  EXPECT_TRUE(gg::ShapeChoice::parse("auto", "--p").is_auto());
  EXPECT_EQ(*gg::ShapeChoice::parse("0.5", "--p").fixed, gg::VariogramShape::stable(0.5));
  EXPECT_EQ(gg::ShapeChoice::parse("sph", "--p").name(), "sph");
  EXPECT_THAT(error_of([] { gg::VariogramShape::parse("0", "--p"); }),
              HasSubstr("--p: the stable exponent p must be in (0, 2], got 0"));
  EXPECT_THAT(error_of([] { gg::VariogramShape::parse("2.5", "--p"); }),
              HasSubstr("must be in (0, 2], got 2.5"));
  EXPECT_THAT(error_of([] { gg::VariogramShape::parse("1,2", "--p"); }),
              HasSubstr("'1,2' is not a variogram exponent"));
  EXPECT_THAT(error_of([] { gg::VariogramShape::parse("auto", "--p"); }),
              HasSubstr("'auto' is not a variogram exponent"));
  EXPECT_THAT(error_of([] { gg::ShapeChoice::parse("gaussian", "k"); }),
              HasSubstr("'gaussian' is not a variogram exponent"));
}
