// KrigingBatch (the `gmi geostat krige` path: covariance form, explicit L^-1, AVX2 norms) against
// the bordered system's LU solve of every query (KrigingSystem::estimate), for every model shape,
// with and without a nugget, in both forms and D = 1..3; exact answers at samples; the linear
// model's LU path. tests/geostat/CMakeLists.txt runs these again with GMI_NO_AVX2 (the fallback).

#include <gtest/gtest.h>

#include <random>

#include "gmi/geostat/kriging.hpp"

namespace gg = gmi::geostat;

namespace {

struct BatchCase {
  Eigen::MatrixXd points, queries;
  Eigen::VectorXd values;
};

BatchCase batch_case(Eigen::Index n, Eigen::Index d, Eigen::Index nq, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  BatchCase c;
  c.points.resize(n, d);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index a = 0; a < d; ++a) c.points(i, a) = u(rng);
  c.values.resize(n);
  for (Eigen::Index i = 0; i < n; ++i)
    c.values[i] = std::sin(3 * c.points(i, 0)) + 0.4 * c.points.row(i).sum() + 0.05 * u(rng);
  c.queries.resize(nq, d);
  for (Eigen::Index k = 0; k < nq; ++k)
    for (Eigen::Index a = 0; a < d; ++a) c.queries(k, a) = -0.1 + 1.2 * u(rng);
  return c;
}

std::vector<gg::VariogramModel> batch_models() {
  std::vector<gg::VariogramModel> m;
  for (double nugget : {0.0, 0.01}) {
    m.push_back(gg::VariogramModel::from(gg::VariogramShape::spherical(), nugget, 0.08, 0.9));
    for (double p : {0.5, 1.0, 1.5, 2.0, 0.7}) {
      // The Gaussian without a nugget is numerically singular on random points (the system
      // refuses it): with a nugget only.
      if (p == 2.0 && nugget == 0) continue;
      m.push_back(gg::VariogramModel::from(gg::VariogramShape::stable(p), nugget, 0.08, 0.4));
    }
  }
  return m;
}

}  // namespace

TEST(KrigingBatch, AgreesWithTheLuSolveOfEveryQuery) {
  for (Eigen::Index d = 1; d <= 3; ++d)
    for (const auto form : {gg::KrigingForm::ordinary, gg::KrigingForm::universal})
      for (const auto& model : batch_models()) {
        SCOPED_TRACE("D = " + std::to_string(d) + ", " + model.name() + " theta0 " +
                     std::to_string(model.theta0) +
                     (form == gg::KrigingForm::universal ? ", universal" : ", ordinary"));
        // 70 queries: two blocks of 32 and a ragged one (not a multiple of 4).
        const BatchCase c = batch_case(23, d, 70, 5 + static_cast<unsigned>(d));
        gg::KrigingSettings ks;
        ks.form = form;
        const gg::KrigingSystem sys(c.points, model, ks);
        const gg::KrigingBatch batch(sys, c.values);
        EXPECT_TRUE(batch.covariance_form());
        const Eigen::Index nq = c.queries.rows(), p = sys.drift_terms();
        Eigen::VectorXd pred(nq), var(nq);
        Eigen::MatrixXd mult(p, nq);
        batch.run(c.queries, pred, var, mult);
        const double sill = model.sill();
        for (Eigen::Index k = 0; k < nq; ++k) {
          const auto e = sys.estimate(c.queries.row(k).transpose(), c.values);
          EXPECT_NEAR(pred[k], e.prediction, 1e-12) << "query " << k;
          EXPECT_NEAR(var[k], e.variance, 1e-12 * sill) << "query " << k;
          for (Eigen::Index a = 0; a < p; ++a)
            EXPECT_NEAR(mult(a, k), e.multipliers[a], 1e-10 * sill) << "query " << k;
        }
        // Without the multipliers: the same predictions and variances, bit for bit.
        Eigen::VectorXd pred2(nq), var2(nq);
        Eigen::MatrixXd none(0, 0);
        batch.run(c.queries, pred2, var2, none);
        EXPECT_EQ(pred2, pred);
        EXPECT_EQ(var2, var);
      }
}

TEST(KrigingBatch, IsExactAtTheSamples) {
  const BatchCase c = batch_case(30, 2, 0, 3);
  for (const auto form : {gg::KrigingForm::ordinary, gg::KrigingForm::universal})
    for (double nugget : {0.0, 0.01}) {
      gg::KrigingSettings ks;
      ks.form = form;
      const auto model =
          gg::VariogramModel::from(gg::VariogramShape::stable(1.5), nugget, 0.08, 0.4);
      const gg::KrigingSystem sys(c.points, model, ks);
      const gg::KrigingBatch batch(sys, c.values);
      const Eigen::Index n = c.points.rows();
      Eigen::VectorXd pred(n), var(n);
      Eigen::MatrixXd mult(sys.drift_terms(), n);
      batch.run(c.points, pred, var, mult);
      for (Eigen::Index i = 0; i < n; ++i) {
        EXPECT_EQ(pred[i], c.values[i]) << "sample " << i;
        EXPECT_EQ(var[i], 0.0) << "sample " << i;
        EXPECT_TRUE((mult.col(i).array() == 0).all()) << "sample " << i;
      }
      // A hair away from a sample the answer is the ordinary one: without a nugget, continuous
      // (close to the sample's, not exact); a nugget makes kriging jump at the samples
      // (docs/method.md).
      if (nugget > 0) continue;
      Eigen::MatrixXd near_sample = c.points.topRows(1);
      near_sample(0, 0) += 1e-9;
      Eigen::VectorXd p1(1), v1(1);
      Eigen::MatrixXd m1(0, 0);
      batch.run(near_sample, p1, v1, m1);
      EXPECT_GT(v1[0], 0.0);
      EXPECT_LT(v1[0], 1e-4 * model.sill());
      EXPECT_NEAR(p1[0], c.values[0], 1e-3);
    }
}

TEST(KrigingBatch, TheLinearModelTakesTheLuPath) {
  const BatchCase c = batch_case(20, 2, 41, 9);
  gg::VariogramModel linear;
  linear.type = gg::ModelType::linear;
  linear.theta0 = 0.001;
  linear.theta1 = 0.05;
  linear.theta2 = 1;
  const gg::KrigingSystem sys(c.points, linear);
  const gg::KrigingBatch batch(sys, c.values);
  EXPECT_FALSE(batch.covariance_form());
  Eigen::VectorXd pred(41), var(41);
  Eigen::MatrixXd mult(1, 41);
  batch.run(c.queries, pred, var, mult);
  for (Eigen::Index k = 0; k < 41; ++k) {
    const auto e = sys.estimate(c.queries.row(k).transpose(), c.values);
    EXPECT_NEAR(pred[k], e.prediction, 1e-13);
    EXPECT_NEAR(var[k], e.variance, 1e-15);
    EXPECT_NEAR(mult(0, k), e.multipliers[0], 1e-15);
  }
}

TEST(KrigingBatch, RefusesWrongSizes) {
  const BatchCase c = batch_case(10, 2, 5, 1);
  const auto model = gg::VariogramModel::from(gg::VariogramShape::stable(1), 0, 0.08, 0.4);
  const gg::KrigingSystem sys(c.points, model);
  EXPECT_THROW(gg::KrigingBatch(sys, Eigen::VectorXd::Zero(9)), gmi::Error);
  const gg::KrigingBatch batch(sys, c.values);
  Eigen::VectorXd pred(5), var(4);
  Eigen::MatrixXd none(0, 0);
  EXPECT_THROW(batch.run(c.queries, pred, var, none), gmi::Error);
}
