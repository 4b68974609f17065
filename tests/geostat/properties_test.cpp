// Properties of the geostatistics core that hold for any data: exact interpolation, unbiasedness,
// trend reproduction, model shape, derivatives, dual form = weight form.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "gmi/geostat/cv.hpp"
#include "gmi/geostat/fit.hpp"
#include "gmi/geostat/kriging.hpp"
#include "gmi/geostat/trend.hpp"
#include "gmi/geostat/variogram.hpp"

namespace gg = gmi::geostat;

namespace {

struct Data {
  Eigen::MatrixXd points;  // N x D
  Eigen::MatrixXd values;  // N x M
};

Data make_data(Eigen::Index n, Eigen::Index d, Eigen::Index m, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> noise(0, 0.05);
  Data x;
  x.points.resize(n, d);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index a = 0; a < d; ++a) x.points(i, a) = u(rng);
  x.values.resize(n, m);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index c = 0; c < m; ++c)
      x.values(i, c) = std::sin(3 * x.points(i, 0) + 0.7 * static_cast<double>(c)) +
                       0.5 * x.points.row(i).sum() + noise(rng);
  return x;
}

std::vector<gg::VariogramModel> models() {
  std::vector<gg::VariogramModel> out;
  for (const gg::VariogramShape& shape : gg::default_shape_candidates()) {
    out.push_back(gg::VariogramModel::from(shape, 0, 0.08, 0.6));
    out.push_back(gg::VariogramModel::from(shape, 0.01, 0.05, 0.3));
  }
  gg::VariogramModel lin;
  lin.type = gg::ModelType::linear;
  lin.theta0 = 0.002;
  lin.theta1 = 0.1;
  lin.theta2 = 1.0;
  out.push_back(lin);
  return out;
}

gg::KrigingSettings universal() {
  gg::KrigingSettings s;
  s.form = gg::KrigingForm::universal;
  return s;
}

}  // namespace

TEST(GeostatModel, ZeroAtZeroAndTendsToSill) {
  for (const auto& m : models()) {
    SCOPED_TRACE(m.name());
    EXPECT_EQ(m.evaluate(0), 0.0);
    EXPECT_EQ(m(0), 0.0);
    // Just above 0 the value is the nugget (plus a little): the nugget effect.
    EXPECT_NEAR(m.evaluate(1e-30), m.theta0, 1e-12);
    double prev = 0;
    for (double h = 0.01; h < 3; h += 0.01) {  // non-decreasing
      EXPECT_GE(m.evaluate(h), prev - 1e-15);
      prev = m.evaluate(h);
    }
    if (m.type == gg::ModelType::spherical) {
      EXPECT_DOUBLE_EQ(m.evaluate(m.theta2), m.sill());
      EXPECT_DOUBLE_EQ(m.evaluate(5 * m.theta2), m.sill());
    } else if (m.type == gg::ModelType::stable) {
      EXPECT_NEAR(m.evaluate(1e4 * m.theta2), m.sill(), 1e-12 * m.sill());
      EXPECT_LT(m.evaluate(m.theta2), m.sill());
      // At h = theta2 the stable model reaches 1 - 1/e of its partial sill, for every p.
      EXPECT_NEAR(m.evaluate(m.theta2), m.theta0 + m.theta1 * (1 - std::exp(-1.0)), 1e-15);
    } else {
      EXPECT_NEAR(m.evaluate(m.theta2), m.sill(), 1e-15);
    }
  }
}

TEST(GeostatModel, AnalyticDerivativesMatchFiniteDifferences) {
  for (const auto& m : models()) {
    SCOPED_TRACE(m.name());
    for (double h : {0.01, 0.1, 0.25, 0.29, 0.31, 0.5, 0.59, 0.61, 1.0, 2.5}) {
      const auto g = m.gradient(h);
      double theta[3] = {m.theta0, m.theta1, m.theta2};
      for (int k = 0; k < 3; ++k) {
        const double step = 1e-6 * std::max(1e-3, std::abs(theta[k]));
        auto moved = [&](double delta) {
          gg::VariogramModel x = m;
          double* t[3] = {&x.theta0, &x.theta1, &x.theta2};
          *t[k] += delta;
          return x.evaluate(h);
        };
        const double fd = (moved(step) - moved(-step)) / (2 * step);
        EXPECT_NEAR(g[k], fd, 1e-6 * std::max(1.0, std::abs(fd))) << "h " << h << " theta" << k;
      }
    }
    const auto g0 = m.gradient(0);
    EXPECT_EQ(g0[0], 0.0);
    EXPECT_EQ(g0[1], 0.0);
    EXPECT_EQ(g0[2], 0.0);
  }
}

TEST(GeostatModel, NamesAndShapes) {
  const auto sph = gg::VariogramShape::spherical();
  EXPECT_EQ(gg::VariogramModel::from(sph, 0, 1, 1).name(), "Sph");
  EXPECT_EQ(gg::VariogramModel::from(gg::VariogramShape::stable(1.5), 0, 1, 1).name(), "Stb1.5");
  EXPECT_EQ(gg::VariogramModel::from(gg::VariogramShape::stable(2), 0, 1, 1).name(), "Stb2");
  EXPECT_EQ(gg::VariogramModel::from(sph, 0, 1, 1).type, gg::ModelType::spherical);
  EXPECT_EQ(gg::VariogramModel::from(gg::VariogramShape::stable(0.5), 0, 1, 1).exponent(), 0.5);
  EXPECT_EQ(gg::VariogramModel::from(sph, 0, 1, 1).shape(), sph);
}

TEST(GeostatTrend, ReproducesAHyperplaneAndSharesTheFactorization) {
  const Data x = make_data(25, 3, 4, 1);
  Eigen::MatrixXd v(25, 2);
  v.col(0) = (x.points * Eigen::Vector3d(1, -2, 0.5)).array() + 0.3;
  v.col(1) = x.values.col(0);
  const gg::TrendDesign design(x.points);
  Eigen::MatrixXd coef(4, 2), r(25, 2);
  design.fit(v, coef, r);
  EXPECT_NEAR(coef(0, 0), 0.3, 1e-13);
  EXPECT_NEAR(coef(1, 0), 1, 1e-13);
  EXPECT_NEAR(coef(2, 0), -2, 1e-13);
  EXPECT_NEAR(coef(3, 0), 0.5, 1e-13);
  EXPECT_LT(r.col(0).cwiseAbs().maxCoeff(), 1e-13);
  // Channels are independent: fitting one column alone gives the same coefficients.
  const Eigen::MatrixXd alone = design.fit(v.col(1));
  EXPECT_LT((alone - coef.col(1)).cwiseAbs().maxCoeff(), 1e-14);
  // Residuals are orthogonal to the design.
  EXPECT_LT((design.design().transpose() * r.col(1)).cwiseAbs().maxCoeff(), 1e-12);
  Eigen::VectorXd t(2);
  gg::evaluate_trend(coef, Eigen::Vector3d(0.1, 0.2, 0.3), t);
  EXPECT_NEAR(t[0], 0.3 + 0.1 - 0.4 + 0.15, 1e-13);
}

TEST(GeostatVariogram, ReusedBinningEqualsFreshAndIgnoresConstantShift) {
  const Data x = make_data(40, 2, 2, 2);
  const gg::PairBinning bins(x.points);
  gg::EmpiricalVariogram v;
  bins.compute(x.values.col(0), v);
  const auto fresh = gg::empirical_variogram(x.points, x.values.col(0));
  EXPECT_EQ(v.count, fresh.count);
  EXPECT_EQ((v.gamma - fresh.gamma).cwiseAbs().maxCoeff(), 0.0);
  bins.compute(x.values.col(1), v);  // reuse with another channel
  const auto other = gg::empirical_variogram(x.points, x.values.col(1));
  EXPECT_EQ((v.gamma - other.gamma).cwiseAbs().maxCoeff(), 0.0);
  const Eigen::VectorXd shifted = x.values.col(1).array() + 3.0;
  const auto s = bins.compute(shifted);
  EXPECT_LT((s.gamma - other.gamma).cwiseAbs().maxCoeff(), 1e-12);
  // Every pair within h_max / 2 is binned exactly once.
  std::int64_t within = 0;
  for (Eigen::Index i = 0; i < 40; ++i)
    for (Eigen::Index j = i + 1; j < 40; ++j)
      within += gg::distance(x.points.row(i), x.points.row(j)) <= bins.h_max() / 2 ? 1 : 0;
  std::int64_t binned = 0;
  for (auto c : v.count) binned += c;
  EXPECT_EQ(binned, within);
}

TEST(GeostatFit, RecoversAModelFromItsOwnVariogram) {
  for (const gg::VariogramShape& shape : gg::default_shape_candidates()) {
    SCOPED_TRACE(shape.name());
    gg::EmpiricalVariogram v;
    v.h_max = 2;
    v.h_step = 0.1;
    v.center.resize(10);
    v.gamma.resize(10);
    v.mean_distance.resize(10);
    v.count.assign(10, 0);
    const auto truth = gg::VariogramModel::from(shape, 0.01, 0.2, 0.7);
    for (int u = 0; u < 10; ++u) {
      v.center[u] = 0.1 * (u + 0.5);
      v.mean_distance[u] = v.center[u];
      v.count[static_cast<std::size_t>(u)] = 5 + 3 * u;
      v.gamma[u] = truth.evaluate(v.center[u]);
    }
    const auto fit = gg::fit_variogram(v, shape);
    EXPECT_LT(fit.objective, 1e-14);
    EXPECT_NEAR(fit.model.theta0, truth.theta0, 1e-6);
    EXPECT_NEAR(fit.model.theta1, truth.theta1, 1e-6);
    EXPECT_NEAR(fit.model.theta2, truth.theta2, 1e-6);
  }
}

TEST(GeostatKriging, ExactAtSamples) {
  const Data x = make_data(30, 2, 1, 3);
  for (const auto& m : models()) {
    for (const auto& settings : {gg::KrigingSettings{}, universal()}) {
      SCOPED_TRACE(m.name() + (settings.form == gg::KrigingForm::universal ? " UK" : " OK"));
      const gg::KrigingSystem sys(x.points, m, settings);
      RecordProperty("rcond_" + m.name(), std::to_string(sys.rcond()));
      // A linear solve is exact to about eps * condition number (the Gaussian model without a
      // nugget is the badly conditioned one here).
      const double tol = std::max(1e-12, 1e-14 / sys.rcond());
      for (Eigen::Index j = 0; j < 30; ++j) {
        const auto e = sys.estimate(x.points.row(j).transpose(), x.values.col(0));
        EXPECT_NEAR(e.prediction, x.values(j, 0), tol);
        EXPECT_NEAR(e.variance, 0, tol * m.sill());
        EXPECT_NEAR(e.reliability, 1, tol);
        EXPECT_NEAR(e.weights[j], 1, tol);
        EXPECT_NEAR(e.weights.cwiseAbs().sum(), 1, 30 * tol);
      }
    }
  }
}

TEST(GeostatKriging, WeightsSumToOneAndUniversalReproducesTheTrend) {
  const Data x = make_data(35, 3, 1, 4);
  const Data q = make_data(20, 3, 1, 5);
  for (const auto& m : models()) {
    SCOPED_TRACE(m.name());
    const gg::KrigingSystem ok(x.points, m);
    const gg::KrigingSystem uk(x.points, m, universal());
    const Eigen::VectorXd linear = -0.2 + (x.points * Eigen::Vector3d(0.4, 1.1, -0.7)).array();
    for (Eigen::Index k = 0; k < q.points.rows(); ++k) {
      const Eigen::VectorXd c = q.points.row(k).transpose();
      const auto eo = ok.estimate(c, x.values.col(0));
      EXPECT_NEAR(eo.weights.sum(), 1, 1e-12);
      EXPECT_GE(eo.variance, 0);
      EXPECT_GE(eo.reliability, 0);
      EXPECT_LE(eo.reliability, 1);
      const auto eu = uk.estimate(c, linear);
      EXPECT_NEAR(eu.weights.sum(), 1, 1e-12);
      EXPECT_LT((x.points.transpose() * eu.weights - c).cwiseAbs().maxCoeff(), 1e-11);
      EXPECT_NEAR(eu.prediction, -0.2 + c.dot(Eigen::Vector3d(0.4, 1.1, -0.7)), 1e-11);
      EXPECT_EQ(eu.multipliers.size(), 4);
      // Universal kriging's variance includes the trend's estimation error.
      EXPECT_GE(eu.variance, eo.variance - 1e-12);
    }
  }
}

TEST(GeostatKriging, DualFormEqualsWeightFormForManyChannels) {
  const Data x = make_data(30, 2, 7, 6);
  const Data q = make_data(15, 2, 1, 7);
  const gg::TrendDesign design(x.points);
  Eigen::MatrixXd coef(3, 7), r(30, 7);
  design.fit(x.values, coef, r);
  for (const auto& m : models()) {
    for (const auto& settings : {gg::KrigingSettings{}, universal()}) {
      const bool u = settings.form == gg::KrigingForm::universal;
      SCOPED_TRACE(m.name() + (u ? " UK" : " OK"));
      const gg::KrigingSystem sys(x.points, m, settings);
      const Eigen::MatrixXd& v = u ? x.values : r;
      const Eigen::MatrixXd no_trend(0, 0);
      const Eigen::MatrixXd& tc = u ? no_trend : coef;
      const Eigen::MatrixXd alpha = sys.dual(v);
      ASSERT_EQ(alpha.rows(), 30 + sys.drift_terms());
      gg::KrigingWorkspace ws(sys);
      Eigen::VectorXd g(30), a(7), b(7);
      const double tol = std::max(1e-12, 1e-14 / sys.rcond());
      Eigen::MatrixXd batch(15, 7);
      sys.predict_batch(q.points, alpha, tc, batch);
      Eigen::VectorXd var(15), rho(15);
      sys.variance_batch(q.points, var, rho);
      for (Eigen::Index k = 0; k < 15; ++k) {
        const Eigen::VectorXd c = q.points.row(k).transpose();
        sys.gamma_star(c, g);
        sys.predict_dual(c, g, alpha, tc, a);
        sys.solve(c, g, ws);
        sys.predict_weights(c, ws, v, tc, b);
        EXPECT_LT((a - b).cwiseAbs().maxCoeff(), tol);
        EXPECT_LT((batch.row(k).transpose() - a).cwiseAbs().maxCoeff(), 1e-14);
        EXPECT_NEAR(var[k], sys.variance(c, ws), 1e-15);
        EXPECT_NEAR(rho[k], gg::reliability(var[k], m), 1e-15);
      }
    }
  }
}

TEST(GeostatKriging, ReliabilityDefinition) {
  const auto m = gg::VariogramModel::from(gg::VariogramShape::stable(1), 0.1, 0.3, 1);
  EXPECT_EQ(gg::reliability(0, m), 1.0);
  EXPECT_EQ(gg::reliability(-1e-32, m), 1.0);
  EXPECT_DOUBLE_EQ(gg::reliability(0.1, m), 0.5);     // 1 - sqrt(0.1 / 0.4)
  EXPECT_DOUBLE_EQ(gg::reliability(0.004, m), 0.9);   // 1 - sqrt(0.01)
  EXPECT_EQ(gg::reliability(1e-14, m), 1.0);          // rounding of a zero variance
  EXPECT_EQ(gg::reliability(0.4, m), 0.0);
  EXPECT_EQ(gg::reliability(5, m), 0.0);
}

TEST(GeostatCv, SelectPHonoursAUserList) {
  const Data x = make_data(30, 2, 1, 8);
  gg::PSelectionSettings s;
  s.candidates = {gg::VariogramShape::stable(1), gg::VariogramShape::stable(2)};
  const auto sel = gg::select_p(x.points, x.values.col(0), s);
  ASSERT_EQ(sel.fits.size(), 2u);
  ASSERT_EQ(sel.loo.size(), 2u);
  const std::size_t expect = sel.loo[1].sse < sel.loo[0].sse ? 1 : 0;
  EXPECT_EQ(sel.best, expect);
  for (const auto& l : sel.loo) {
    EXPECT_TRUE(std::isfinite(l.rmse));
    EXPECT_NEAR(l.rmse, std::sqrt(l.error.squaredNorm() / 30), 1e-15);
  }
}

// A variogram value depends on its lag alone, not on where the lag sits in the array evaluated nor
// on the array's length (the vectorized exp takes every entry, the tail padded): a kriging
// matrix row and the gamma* of a query on that sample then agree bit for bit, so the variance
// there is exactly 0.
TEST(VariogramEvaluate, AValueDependsOnItsLagAloneNotItsPlace) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 2.0);
  for (const double p : {0.5, 1.0, 1.5, 2.0, 1.3}) {
    const auto model = gg::VariogramModel::from(gg::VariogramShape::stable(p), 0.01, 0.7, 0.4);
    for (int n = 1; n <= 11; ++n) {
      Eigen::ArrayXd h(n), out(n);
      for (int i = 0; i < n; ++i) h[i] = u(rng);
      h[n / 2] = 0.0;  // a sample: exactly 0
      model.evaluate(h, out);
      for (int i = 0; i < n; ++i) {
        Eigen::ArrayXd one(1), one_out(1);
        one[0] = h[i];
        model.evaluate(one, one_out);
        EXPECT_EQ(out[i], one_out[0]) << "p " << p << ", n " << n << ", entry " << i;
      }
      EXPECT_EQ(out[n / 2], 0.0);
    }
  }
}
