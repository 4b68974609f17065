// geostat::FactoredKriging against analytic cases and a direct dense solve of the unscaled
// bordered system (weights, variances one at a time and in batches, both forms, ordinary and
// universal drift), and its variance after adding a sample against the system refitted with the
// sample added. tests/geostat/CMakeLists.txt runs these again with GMI_NO_AVX2 (the fallbacks).

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <random>

#include "gmi/core/error.hpp"
#include "gmi/geostat/factored_kriging.hpp"
#include "gmi/geostat/kriging.hpp"

namespace gg = gmi::geostat;

namespace {

Eigen::MatrixXd fk_points(Eigen::Index n, Eigen::Index d, unsigned seed, double lo = 0,
                              double hi = 1) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(lo, hi);
  Eigen::MatrixXd p(n, d);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index a = 0; a < d; ++a) p(i, a) = u(rng);
  return p;
}

// Distances of each query (rows of q) to each point (rows of p): N x Q, one column per query.
Eigen::MatrixXd fk_distances(const Eigen::MatrixXd& p, const Eigen::MatrixXd& q) {
  Eigen::MatrixXd h(p.rows(), q.rows());
  for (Eigen::Index k = 0; k < q.rows(); ++k)
    for (Eigen::Index i = 0; i < p.rows(); ++i) h(i, k) = (p.row(i) - q.row(k)).norm();
  return h;
}

// The direct answer: K = [[Gamma, F], [F^T, 0]] unscaled, solved densely (full pivoting) for
// [b; mu] at query q; variance b . gamma* + mu . f(q).
struct FkDense {
  Eigen::VectorXd weights, multipliers;
  double variance = 0;
};
FkDense fk_dense_solve(const Eigen::MatrixXd& p, const gg::VariogramModel& model, bool universal,
                  const Eigen::VectorXd& q) {
  const Eigen::Index n = p.rows(), d = p.cols(), np = universal ? d + 1 : 1, m = n + np;
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero(m, m);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) k(i, j) = model.evaluate((p.row(i) - p.row(j)).norm());
  k.block(0, n, n, 1).setOnes();
  k.block(n, 0, 1, n).setOnes();
  if (universal) {
    k.block(0, n + 1, n, d) = p;
    k.block(n + 1, 0, d, n) = p.transpose();
  }
  Eigen::VectorXd rhs(m);
  for (Eigen::Index i = 0; i < n; ++i) rhs[i] = model.evaluate((p.row(i).transpose() - q).norm());
  rhs[n] = 1;
  if (universal) rhs.tail(d) = q;
  const Eigen::VectorXd x = k.fullPivLu().solve(rhs);
  FkDense r;
  r.weights = x.head(n);
  r.multipliers = x.tail(np);
  r.variance = x.dot(rhs);
  return r;
}

gg::KrigingSettings fk_settings(bool universal) {
  gg::KrigingSettings s;
  s.form = universal ? gg::KrigingForm::universal : gg::KrigingForm::ordinary;
  return s;
}

// Bounded models with a sill other than 1 (the scaled paths), with and without a nugget.
std::vector<gg::VariogramModel> fk_models() {
  return {gg::VariogramModel::from(gg::VariogramShape::spherical(), 0, 7.0, 0.9),
          gg::VariogramModel::from(gg::VariogramShape::stable(1.5), 0.3, 2.5, 0.4),
          gg::VariogramModel::from(gg::VariogramShape::stable(1.0), 0, 1.0, 0.5),
          gg::VariogramModel::from(gg::VariogramShape::stable(0.5), 0.01, 0.08, 0.3)};
}

}  // namespace

// Two samples on a line, the linear variogram gamma(h) = h: halfway the weights are 1/2 each and
// the variance 1/2; one unit beyond the second sample the weights are (0, 1), the multiplier 1
// and the variance 2 gamma(1) = 2.
TEST(FactoredKriging, TwoSamplesOnALineWithTheLinearVariogram) {
  gg::VariogramModel lin;
  lin.type = gg::ModelType::linear;
  lin.theta0 = 0;
  lin.theta1 = 1;
  lin.theta2 = 1;
  ASSERT_DOUBLE_EQ(lin.evaluate(0.5), 0.5);
  ASSERT_DOUBLE_EQ(lin.evaluate(2.0), 2.0);
  Eigen::MatrixXd p(2, 1);
  p << 0, 1;
  const gg::KrigingSystem sys(p, lin);
  const gg::FactoredKriging fk(sys);
  EXPECT_FALSE(gg::FactoredKriging::covariance(sys).has_value());  // no sill
  Eigen::VectorXd h(2), q = Eigen::VectorXd::Zero(1), k(3), sol(3), scratch(3);
  h << 0.5, 0.5;
  fk.kernel(h, q, k);
  fk.solve(k, sol);
  EXPECT_NEAR(sol[0], 0.5, 1e-15);
  EXPECT_NEAR(sol[1], 0.5, 1e-15);
  EXPECT_NEAR(sol[2], 0.0, 1e-15);
  EXPECT_NEAR(fk.variance(k, scratch), 0.5, 1e-15);
  h << 2, 1;
  fk.kernel(h, q, k);
  fk.solve(k, sol);
  EXPECT_NEAR(sol[0], 0.0, 1e-15);
  EXPECT_NEAR(sol[1], 1.0, 1e-15);
  EXPECT_NEAR(sol[2], 1.0, 1e-15);
  EXPECT_NEAR(fk.variance(k, scratch), 2.0, 1e-15);
  // With a third sample at 2 the query is that sample: variance 0.
  Eigen::MatrixXd hc(2, 1), hx(2, 1), hcx(1, 1), after(1, 1);
  hc << 2, 1;
  hx << 2, 1;
  hcx << 0;
  fk.variances_after(hc, hx, hcx, Eigen::MatrixXd(), Eigen::MatrixXd(), after);
  EXPECT_NEAR(after(0, 0), 0.0, 1e-15);
  // Halfway between 1 and an added sample at 2: as halfway between 0 and 1, 1/2 (the linear
  // variogram is Brownian motion with Var(Z(a) - Z(b)) = 2 |a - b|, bridged: 2 * 0.5 * 0.5 / 1).
  hc << 1.5, 0.5;
  hcx << 0.5;
  fk.variances_after(hc, hx, hcx, Eigen::MatrixXd(), Eigen::MatrixXd(), after);
  EXPECT_NEAR(after(0, 0), 0.5, 1e-14);
}

// Weights, multipliers and variances of the bordered form against the dense solve, one query at a
// time and in a batch; the covariance form's batch variances and multipliers against the same.
TEST(FactoredKriging, AgreesWithADirectDenseSolve) {
  for (const bool universal : {false, true})
    for (Eigen::Index d = 1; d <= 3; ++d)
      for (const auto& model : fk_models()) {
        SCOPED_TRACE(model.name() + " sill " + std::to_string(model.sill()) + " D " +
                     std::to_string(d) + (universal ? " universal" : " ordinary"));
        const Eigen::MatrixXd p = fk_points(13, d, 7 + static_cast<unsigned>(d));
        // 37 queries (ragged against the batches of four), one of them on sample 4.
        Eigen::MatrixXd q = fk_points(37, d, 99, -0.2, 1.2);
        q.row(5) = p.row(4);
        const gg::KrigingSystem sys(p, model, fk_settings(universal));
        const gg::FactoredKriging fk(sys);
        const Eigen::Index n = p.rows(), m = n + sys.drift_terms();
        const Eigen::MatrixXd h = fk_distances(p, q);
        Eigen::VectorXd k(m), sol(m), scratch(m), batch(q.rows());
        gg::FactoredKrigingBlock block;
        fk.variances(h, q, batch, block);
        const auto cov = gg::FactoredKriging::covariance(sys);
        ASSERT_TRUE(cov.has_value());
        Eigen::VectorXd cov_batch(q.rows());
        gg::FactoredKrigingBlock cov_block;
        cov->variances(h, q, cov_batch, cov_block);
        Eigen::MatrixXd cov_mult(sys.drift_terms(), q.rows());
        cov->multipliers(cov_block, q.rows(), cov_mult);
        for (Eigen::Index j = 0; j < q.rows(); ++j) {
          const FkDense ref = fk_dense_solve(p, model, universal, q.row(j).transpose());
          fk.kernel(h.col(j), q.row(j).transpose(), k);
          fk.solve(k, sol);
          const double tol = 1e-10 * model.sill();
          EXPECT_LT((sol.head(n) - ref.weights).cwiseAbs().maxCoeff(), 1e-10) << "query " << j;
          EXPECT_NEAR(sol.head(n).sum(), 1.0, 1e-12);
          EXPECT_LT((sol.tail(m - n) - ref.multipliers).cwiseAbs().maxCoeff(), tol);
          const bool at = j == 5;
          const double expected = at ? 0.0 : ref.variance;
          EXPECT_NEAR(fk.variance(k, scratch, at), expected, tol) << "query " << j;
          EXPECT_NEAR(batch[j], expected, tol) << "query " << j;
          EXPECT_NEAR(cov_batch[j], expected, tol) << "query " << j;
          if (!at) {
            EXPECT_LT((cov_mult.col(j) - ref.multipliers).cwiseAbs().maxCoeff(), tol);
          }
        }
        EXPECT_EQ(batch[5], 0.0);
        EXPECT_EQ(block.on_sample[5], 4);
        EXPECT_EQ(block.on_sample[0], -1);
      }
}

// The variance after adding a sample at x equals the variance of the system refitted with x among
// its samples (the variogram held), in both forms; adding a sample changes nothing; a query at x
// has variance 0.
TEST(FactoredKriging, VarianceAfterAddingIsTheRefitWithTheSampleAdded) {
  for (const bool universal : {false, true})
    for (Eigen::Index d = 1; d <= 3; ++d)
      for (const auto& model : fk_models()) {
        SCOPED_TRACE(model.name() + " D " + std::to_string(d) +
                     (universal ? " universal" : " ordinary"));
        const Eigen::MatrixXd p = fk_points(11, d, 3 + static_cast<unsigned>(d));
        const Eigen::MatrixXd c = fk_points(9, d, 41, -0.2, 1.2);
        Eigen::MatrixXd x = fk_points(4, d, 43, -0.1, 1.1);
        x.row(1) = p.row(2);  // a sample already
        Eigen::MatrixXd cq = c;
        cq.row(3) = x.row(0);  // a query at the added point
        const gg::KrigingSystem sys(p, model, fk_settings(universal));
        const gg::FactoredKriging bordered(sys);
        const auto cov = gg::FactoredKriging::covariance(sys);
        ASSERT_TRUE(cov.has_value());
        const Eigen::MatrixXd hc = fk_distances(p, cq), hx = fk_distances(p, x);
        Eigen::MatrixXd hcx(cq.rows(), x.rows());
        for (Eigen::Index a = 0; a < cq.rows(); ++a)
          for (Eigen::Index e = 0; e < x.rows(); ++e) hcx(a, e) = (cq.row(a) - x.row(e)).norm();
        Eigen::MatrixXd after_b(cq.rows(), x.rows()), after_c(cq.rows(), x.rows());
        bordered.variances_after(hc, hx, hcx, cq, x, after_b);
        cov->variances_after(hc, hx, hcx, cq, x, after_c);
        Eigen::VectorXd now(cq.rows());
        gg::FactoredKrigingBlock block;
        bordered.variances(hc, cq, now, block);
        const double tol = 1e-10 * model.sill();
        for (Eigen::Index e = 0; e < x.rows(); ++e) {
          Eigen::MatrixXd p1 = p;
          if (e != 1) {
            p1.conservativeResize(p.rows() + 1, Eigen::NoChange);
            p1.row(p.rows()) = x.row(e);
          }
          for (Eigen::Index a = 0; a < cq.rows(); ++a) {
            const double refit =
                (a == 3 && e == 0) ? 0.0
                                   : fk_dense_solve(p1, model, universal, cq.row(a).transpose()).variance;
            EXPECT_NEAR(after_b(a, e), refit, tol) << "query " << a << ", added " << e;
            EXPECT_NEAR(after_c(a, e), refit, tol) << "query " << a << ", added " << e;
            EXPECT_LE(after_b(a, e), now[a] + tol);
          }
        }
        for (Eigen::Index a = 0; a < cq.rows(); ++a) EXPECT_NEAR(after_b(a, 1), now[a], tol);
      }
}

// A stored K^-1 (as a gmi model keeps it) gives the system's own answers, bit for bit; wrong sizes
// are refused; the covariance-only calls refuse the bordered form and vice versa.
TEST(FactoredKriging, FromAStoredInverseAndRefusals) {
  const auto model = gg::VariogramModel::from(gg::VariogramShape::stable(1.5), 0.2, 3.0, 0.5);
  const Eigen::MatrixXd p = fk_points(10, 2, 5);
  const gg::KrigingSystem sys(p, model);
  const gg::FactoredKriging a(sys);
  const gg::FactoredKriging b(p, model, gg::KrigingForm::ordinary, sys.inverse());
  const Eigen::MatrixXd q = fk_points(6, 2, 6);
  const Eigen::MatrixXd h = fk_distances(p, q);
  Eigen::VectorXd va(6), vb(6);
  gg::FactoredKrigingBlock block;
  a.variances(h, q, va, block);
  b.variances(h, q, vb, block);
  EXPECT_EQ(va, vb);
  EXPECT_THROW(gg::FactoredKriging(p, model, gg::KrigingForm::universal, sys.inverse()),
               gmi::Error);
  const auto cov = gg::FactoredKriging::covariance(sys);
  ASSERT_TRUE(cov.has_value());
  Eigen::VectorXd k(11), sol(11);
  cov->kernel(h.col(0), q.row(0).transpose(), k);
  EXPECT_THROW(cov->solve(k, sol), gmi::Error);
  Eigen::MatrixXd mult(1, 6);
  EXPECT_THROW(a.multipliers(block, 6, mult), gmi::Error);
  EXPECT_THROW(a.variances(h.topRows(9), q, va, block), gmi::Error);
}

// The unscaled bordered inverse of two samples h apart under the linear variogram gamma(h) = h:
// K = [[0, h, 1], [h, 0, 1], [1, 1, 0]] has the inverse [[-1/2h, 1/2h, 1/2], [1/2h, -1/2h, 1/2],
// [1/2, 1/2, -h/2]] (checked by hand: K times it is the identity).
TEST(FactoredKriging, BorderedInverseOfTwoSamplesUnderTheLinearVariogram) {
  gg::VariogramModel lin;
  lin.type = gg::ModelType::linear;
  lin.theta0 = 0;
  lin.theta1 = 1;
  lin.theta2 = 1;
  const double h = 2.5;
  Eigen::MatrixXd d(2, 2);
  d << 0, h, h, 0;
  const Eigen::MatrixXd inv = gg::bordered_inverse(lin, d);
  Eigen::MatrixXd want(3, 3);
  want << -1 / (2 * h), 1 / (2 * h), 0.5, 1 / (2 * h), -1 / (2 * h), 0.5, 0.5, 0.5, -h / 2;
  ASSERT_EQ(inv.rows(), 3);
  EXPECT_LT((inv - want).cwiseAbs().maxCoeff(), 1e-14);
}
