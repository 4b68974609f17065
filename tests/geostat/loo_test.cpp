// Leave-one-out in closed form (one factorization) against the fold-by-fold brute force it
// replaced: N kriging systems and N trend fits, each without one sample.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "gmi/core/error.hpp"
#include "gmi/geostat/cv.hpp"
#include "gmi/geostat/kriging.hpp"
#include "gmi/geostat/trend.hpp"

namespace gg = gmi::geostat;
using ::testing::HasSubstr;

namespace {

// The model of the paper's exponent p (0 = spherical, else stable) with these parameters.
gg::VariogramModel model_p(double p, double theta0, double theta1, double theta2) {
  return gg::VariogramModel::from(
      p == 0 ? gg::VariogramShape::spherical() : gg::VariogramShape::stable(p), theta0, theta1,
      theta2);
}


// All rows but `skip`.
template <class M>
M without_row(const M& a, Eigen::Index skip) {
  M out(a.rows() - 1, a.cols());
  out.topRows(skip) = a.topRows(skip);
  out.bottomRows(a.rows() - 1 - skip) = a.bottomRows(a.rows() - 1 - skip);
  return out;
}

// The reference: one KrigingSystem (and for the refit variant one TrendDesign) per fold.
gg::LooResult brute_force(const Eigen::MatrixXd& pts, const Eigen::VectorXd& vals,
                          const gg::VariogramModel& model, gg::LooVariant variant) {
  const Eigen::Index n = pts.rows(), d = pts.cols();
  gg::LooResult res;
  res.prediction.resize(n);
  res.error.resize(n);
  res.variance.resize(n);
  Eigen::MatrixXd full_coef(d + 1, 1), full_resid(n, 1);
  gg::TrendDesign(pts).fit(vals, full_coef, full_resid);
  gg::KrigingSettings ks;
  ks.form =
      variant == gg::LooVariant::universal ? gg::KrigingForm::universal : gg::KrigingForm::ordinary;
  Eigen::VectorXd q(d), t(1);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::MatrixXd p_i = without_row(pts, i);
    q = pts.row(i).transpose();
    const gg::KrigingSystem system(p_i, model, ks);
    double pred = 0;
    gg::KrigingEstimate e;
    switch (variant) {
      case gg::LooVariant::two_step_refit: {
        const gg::TrendDesign design(p_i);
        Eigen::MatrixXd coef(d + 1, 1), r(n - 1, 1);
        design.fit(without_row(Eigen::MatrixXd(vals), i), coef, r);
        e = system.estimate(q, r.col(0));
        gg::evaluate_trend(coef, q, t);
        pred = t[0] + e.prediction;
        break;
      }
      case gg::LooVariant::two_step_fixed_trend: {
        const Eigen::MatrixXd r = without_row(full_resid, i);
        e = system.estimate(q, r.col(0));
        gg::evaluate_trend(full_coef, q, t);
        pred = t[0] + e.prediction;
        break;
      }
      case gg::LooVariant::universal:
      case gg::LooVariant::ordinary: {
        const Eigen::MatrixXd z = without_row(Eigen::MatrixXd(vals), i);
        e = system.estimate(q, z.col(0));
        pred = e.prediction;
        break;
      }
    }
    res.prediction[i] = pred;
    res.error[i] = vals[i] - pred;
    res.variance[i] = e.variance;
  }
  res.sse = res.error.squaredNorm();
  res.rmse = std::sqrt(res.sse / static_cast<double>(n));
  return res;
}

struct Case {
  std::string name;
  Eigen::MatrixXd points;
  Eigen::VectorXd values;
  gg::VariogramModel model;
};

Case random_case(const std::string& name, Eigen::Index n, Eigen::Index d,
                 const gg::VariogramModel& model, double offset = 0, unsigned seed = 3) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> noise(0, 0.05);
  Case c{name, Eigen::MatrixXd(n, d), Eigen::VectorXd(n), model};
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index a = 0; a < d; ++a) c.points(i, a) = offset + u(rng);
    const auto x = c.points.row(i).array() - offset;
    c.values[i] =
        2 + 0.7 * x(0) - 0.3 * x(d - 1) + std::sin(4 * x(0)) * std::cos(3 * x(d - 1)) + noise(rng);
  }
  return c;
}

std::vector<Case> cases() {
  return {
      random_case("stable1.5_nugget_2d", 40, 2, model_p(1.5, 0.002, 0.1, 0.4)),
      random_case("spherical_3d", 45, 3, model_p(0, 0.01, 0.2, 0.8)),
      random_case("exponential_1d", 25, 1, model_p(1, 0, 0.3, 0.3)),
      random_case("gaussian_nugget_2d", 35, 2, model_p(2, 0.01, 0.2, 0.3)),
      random_case("stable0.5_4d", 60, 4, model_p(0.5, 0, 1, 2)),
      // Large enough for the blocked triangular inverse to recurse.
      random_case("stable1_2d_n100", 100, 2, model_p(1, 0.005, 0.1, 0.3)),
      // A linear model has no sill: the LU form rather than the Cholesky one.
      random_case("linear_2d", 30, 2,
                  [] {
                    gg::VariogramModel m;
                    m.type = gg::ModelType::linear;
                    m.theta0 = 0.01;
                    m.theta1 = 0.5;
                    m.theta2 = 1.4;
                    return m;
                  }()),
      // Points far from the origin: the trend is fitted in a centred basis.
      random_case("shifted_2d", 30, 2, model_p(1.5, 0.002, 0.1, 0.4), 1e4),
  };
}

// |a - b| <= rel * max(|b|, floor), floor the column's root mean square.
::testing::AssertionResult all_near(const Eigen::VectorXd& a, const Eigen::VectorXd& b,
                                    double rel) {
  const double floor = std::sqrt(b.squaredNorm() / static_cast<double>(b.size()));
  for (Eigen::Index i = 0; i < a.size(); ++i)
    if (!(std::abs(a[i] - b[i]) <= rel * std::max(std::abs(b[i]), floor)))
      return ::testing::AssertionFailure()
             << "entry " << i << ": " << a[i] << " vs " << b[i] << " (rel "
             << std::abs(a[i] - b[i]) / std::max(std::abs(b[i]), floor) << ")";
  return ::testing::AssertionSuccess();
}

const gg::LooVariant kVariants[] = {gg::LooVariant::two_step_refit,
                                    gg::LooVariant::two_step_fixed_trend,
                                    gg::LooVariant::universal, gg::LooVariant::ordinary};

}  // namespace

TEST(GeostatLoo, ClosedFormEqualsFoldByFold) {
  for (const auto& c : cases()) {
    SCOPED_TRACE(c.name);
    for (auto variant : kVariants) {
      SCOPED_TRACE(static_cast<int>(variant));
      const auto fast = gg::leave_one_out(c.points, c.values, c.model, variant);
      const auto ref = brute_force(c.points, c.values, c.model, variant);
      EXPECT_TRUE(all_near(fast.prediction, ref.prediction, 1e-10));
      EXPECT_TRUE(all_near(fast.error, ref.error, 1e-10));
      EXPECT_TRUE(all_near(fast.variance, ref.variance, 1e-10));
      EXPECT_NEAR(fast.rmse, ref.rmse, 1e-10 * ref.rmse);
      EXPECT_GT(ref.rmse, 1e-3);  // the comparison is between real, non-zero errors
    }
  }
}

TEST(GeostatLoo, TheLuFormEqualsTheCholeskyForm) {
  for (const auto& c : cases()) {
    SCOPED_TRACE(c.name);
    const gg::LooSystem chol(c.points, c.model);
    const gg::LooSystem lu(c.points, c.model, gg::LooFactorization::lu);
    for (auto variant : kVariants) {
      EXPECT_TRUE(all_near(lu.errors(c.values, variant).col(0),
                           chol.errors(c.values, variant).col(0), 1e-10));
      EXPECT_TRUE(all_near(lu.variance(variant), chol.variance(variant), 1e-10));
    }
  }
}

TEST(GeostatLoo, OneSystemServesManyChannelsAndVariants) {
  const Case c = cases()[0];
  Eigen::MatrixXd values(c.values.size(), 3);
  values.col(0) = c.values;
  values.col(1) = c.values.array().square();
  values.col(2) = -3 * c.values + c.points.col(1);
  const gg::LooSystem loo(c.points, c.model);
  for (auto variant : kVariants) {
    const Eigen::MatrixXd e = loo.errors(values, variant);
    for (Eigen::Index m = 0; m < 3; ++m) {
      const auto ref = brute_force(c.points, values.col(m), c.model, variant);
      EXPECT_TRUE(all_near(e.col(m), ref.error, 1e-10)) << "channel " << m;
    }
  }
}

TEST(GeostatLoo, ARankLosingFoldIsRefusedWhereTheBruteForceWouldBe) {
  // Eight points on the line y = 0 and one off it: without that one the trend design loses rank.
  Eigen::MatrixXd p(9, 2);
  for (int i = 0; i < 8; ++i) p.row(i) << i / 7.0, 0;
  p.row(8) << 0.5, 1;
  Eigen::VectorXd z = p.col(0) + p.col(1);
  z[3] += 0.1;
  const auto model = model_p(1, 0.01, 1, 0.5);
  try {
    gg::leave_one_out(p, z, model, gg::LooVariant::two_step_refit);
    ADD_FAILURE() << "no error";
  } catch (const gmi::Error& e) {
    EXPECT_THAT(e.what(),
                HasSubstr("without sample 9 the other points lie on a lower-dimensional"));
  }
  EXPECT_THROW(brute_force(p, z, model, gg::LooVariant::two_step_refit), gmi::Error);
  // The fixed-trend variant keeps the full-data trend and is defined.
  const auto fixed = gg::leave_one_out(p, z, model, gg::LooVariant::two_step_fixed_trend);
  const auto ref = brute_force(p, z, model, gg::LooVariant::two_step_fixed_trend);
  EXPECT_TRUE(all_near(fixed.error, ref.error, 1e-10));
}
