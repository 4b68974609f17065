// Hostile numbers (issue 12): designs far from the origin or in extreme units are not degenerate,
// variograms of huge residuals are exact or refused, counts are bounded.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "error_of.hpp"
#include "gmi/core/error.hpp"
#include "gmi/geostat/cv.hpp"
#include "gmi/geostat/trend.hpp"
#include "gmi/geostat/variogram.hpp"

namespace gg = gmi::geostat;
using ::testing::HasSubstr;
using gmi::test::error_of;

namespace {

// k x k grid of the unit square, times `scale`, plus `offset`, jittered so no three are collinear.
Eigen::MatrixXd hostile_grid(int k, double scale = 1, double offset = 0) {
  Eigen::MatrixXd p(k * k, 2);
  for (int i = 0; i < k; ++i)
    for (int j = 0; j < k; ++j)
      p.row(i * k + j) << offset + scale * (i + 0.1 * ((j * 7) % 5)) / k,
          offset + scale * (j + 0.1 * ((i * 3) % 4)) / k;
  return p;
}

// The trend of m(c) = 3 + 2 c1 - 5 c2 plus a small non-planar part, fitted from points p and
// compared with the fit of the same values at the unshifted, unit-scale points.
void expect_same_fit_as_unit_square(const Eigen::MatrixXd& p, const Eigen::MatrixXd& unit) {
  const Eigen::VectorXd z =
      3 + 2 * unit.col(0).array() - 5 * unit.col(1).array() + 0.1 * (4 * unit.col(0).array()).sin();
  const gg::TrendDesign design(p);
  const gg::TrendDesign reference(unit);
  const Eigen::MatrixXd r = design.residuals(z), r_ref = reference.residuals(z);
  EXPECT_LT((r - r_ref).cwiseAbs().maxCoeff(), 1e-6 * r_ref.cwiseAbs().maxCoeff());
  EXPECT_GT(r_ref.cwiseAbs().maxCoeff(), 1e-3);
}

}  // namespace

TEST(GeostatHostile, UnitSquareShiftedBy1e8IsNotDegenerate) {
  expect_same_fit_as_unit_square(hostile_grid(5, 1, 1e8), hostile_grid(5));
}

TEST(GeostatHostile, ControlsOf1e15PlusIAreNotDegenerate) {
  // 1e15 + i: integer steps representable exactly near 1e15.
  Eigen::MatrixXd p(16, 2), unit(16, 2);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      p.row(i * 4 + j) << 1e15 + i, 1e15 + j + (i % 2);
      unit.row(i * 4 + j) << i, j + (i % 2);
    }
  expect_same_fit_as_unit_square(p, unit);
}

TEST(GeostatHostile, ExtremeUnitsAreNotDegenerate) {
  // Controls divided by scales of 1e308 (down to subnormal numbers), and multiplied by 1e300.
  expect_same_fit_as_unit_square(hostile_grid(5) / 1e308, hostile_grid(5));
  expect_same_fit_as_unit_square(hostile_grid(5) * 1e300, hostile_grid(5));
}

TEST(GeostatHostile, ATrulyCollinearDesignIsStillRefused) {
  Eigen::MatrixXd p(6, 2);
  for (int i = 0; i < 6; ++i) p.row(i) << 1e8 + i, 1e8 + 2 * i;
  EXPECT_THAT(error_of([&] { gg::TrendDesign{p}; }), HasSubstr("lower-dimensional plane"));
}

TEST(GeostatHostile, HugeResidualsGiveTheExactlyScaledVariogram) {
  const Eigen::MatrixXd p = hostile_grid(6);
  const Eigen::VectorXd r = (3 * p.col(0).array()).sin() * (2 * p.col(1).array()).cos();
  for (auto est : {gg::VariogramEstimator::cressie_hawkins, gg::VariogramEstimator::matheron}) {
    gg::VariogramSettings s;
    s.estimator = est;
    const gg::PairBinning bins(p, s);
    const auto v = bins.compute(r);
    // 2^500 ~ 3e150: the residuals' squares overflow, the semivariances (~1e300) do not.
    const auto big = bins.compute(std::ldexp(1.0, 500) * r);
    const auto tiny = bins.compute(std::ldexp(1.0, -600) * r);
    for (Eigen::Index b = 0; b < v.gamma.size(); ++b) {
      EXPECT_EQ(big.gamma[b], std::ldexp(v.gamma[b], 1000)) << b;
      EXPECT_EQ(tiny.gamma[b], std::ldexp(v.gamma[b], -1200)) << b;
    }
    EXPECT_GT(v.max_gamma(), 0);
    EXPECT_TRUE(std::isfinite(big.max_gamma()));
  }
}

TEST(GeostatHostile, ASemivarianceBeyondTheDoubleRangeIsRefused) {
  const Eigen::MatrixXd p = hostile_grid(6);
  const Eigen::VectorXd r = 1e200 * (3 * p.col(0).array()).sin();
  EXPECT_THAT(error_of([&] { gg::empirical_variogram(p, r); }),
              HasSubstr("overflows a double (residuals up to 1e+200)"));
}

TEST(GeostatHostile, BinsAreBounded) {
  gg::VariogramSettings s;
  s.bins = 100000000;
  EXPECT_THAT(error_of([&] { s.validate(); }), HasSubstr("must be between 1 and 10000"));
  EXPECT_THAT(error_of([&] { gg::PairBinning(hostile_grid(3), s); }), HasSubstr("bins"));
}

// Issue 24, item 9: coordinates near 1e300 made every squared distance inf, the bin index
// ceil(inf / inf) NaN, and its cast to an index wrote outside the bins (exit 139). The library
// refuses a distance that overflows; the CSV reader refuses such coordinates by file, line and
// column first (tests/geostat/CMakeLists.txt, geostat_cli_coordinates_1e300).
TEST(GeostatHostile, ADistanceBeyondTheDoubleRangeIsRefusedNotBinned) {
  const Eigen::MatrixXd p = 1e200 * hostile_grid(3);
  const Eigen::VectorXd r = (3 * hostile_grid(3).col(0).array()).sin();
  EXPECT_THAT(error_of([&] { gg::empirical_variogram(p, r); }),
              HasSubstr("variogram: the distance between points 1 and 2 overflows a double "
                        "(coordinates up to 8e+199)"));
  // 1e150 is fine: the same variogram as the unit grid's, the distances scaled by 1e150.
  const gg::EmpiricalVariogram unit = gg::empirical_variogram(hostile_grid(3), r);
  const gg::EmpiricalVariogram big = gg::empirical_variogram(1e150 * hostile_grid(3), r);
  EXPECT_NEAR(big.h_max / 1e150, unit.h_max, 1e-12 * unit.h_max);
  EXPECT_EQ(big.count, unit.count);
}
