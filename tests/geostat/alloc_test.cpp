// The query path allocates nothing: this executable counts every heap allocation of the process
// (tests/common/alloc_counter.hpp) inside the guarded region, and the count must be zero.

#include <gtest/gtest.h>

#include <random>

#include "alloc_counter.hpp"
#include "gmi/geostat/kriging.hpp"
#include "gmi/geostat/trend.hpp"
#include "gmi/geostat/variogram.hpp"

namespace gg = gmi::geostat;

TEST(GeostatNoAlloc, CounterSeesEigenAllocations) {
  // Checks the counter itself: a dynamic Eigen matrix and a kriging solve outside the workspace
  // API allocate, and the guard counts them.
  long counted = 0;
  {
    gmi::test::CountAllocations guard;
    Eigen::MatrixXd a = Eigen::MatrixXd::Identity(30, 30) * 2.0;
    Eigen::VectorXd x = a.ldlt().solve(Eigen::VectorXd::Ones(30));
    counted = guard.count();
    EXPECT_DOUBLE_EQ(x[7], 0.5);
  }
  EXPECT_GE(counted, 2);
}

TEST(GeostatNoAlloc, QueryPathAllocatesNothing) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  const Eigen::Index n = 40, d = 3, m = 75;
  Eigen::MatrixXd pts(n, d), vals(n, m);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index a = 0; a < d; ++a) pts(i, a) = u(rng);
    for (Eigen::Index c = 0; c < m; ++c) vals(i, c) = u(rng);
  }
  const gg::TrendDesign design(pts);
  Eigen::MatrixXd coef(d + 1, m), r(n, m);
  design.fit(vals, coef, r);
  const gg::PairBinning bins(pts);
  gg::EmpiricalVariogram v = bins.compute(r.col(0));
  for (const auto form : {gg::KrigingForm::ordinary, gg::KrigingForm::universal}) {
    gg::KrigingSettings s;
    s.form = form;
    const gg::KrigingSystem sys(
        pts, gg::VariogramModel::from(gg::VariogramShape::stable(1.5), 0.001, 0.05, 0.5), s);
    const bool uk = form == gg::KrigingForm::universal;
    const Eigen::MatrixXd& channel_values = uk ? vals : r;
    const Eigen::MatrixXd no_trend(0, 0);
    const Eigen::MatrixXd& tc = uk ? no_trend : coef;
    const Eigen::MatrixXd alpha = sys.dual(channel_values);
    gg::KrigingWorkspace ws(sys);
    Eigen::VectorXd g(n), out(m), out2(m), t(m), q(d);
    q << 0.3, 0.6, 0.2;
    double var = 0, rho = 0;
    long allocations = -1;
    {
      gmi::test::CountAllocations guard;
      sys.gamma_star(q, g);
      sys.predict_dual(q, g, alpha, tc, out);
      sys.solve(q, g, ws);
      var = sys.variance(q, ws);
      rho = gg::reliability(var, sys.model());
      sys.predict_weights(q, ws, channel_values, tc, out2);
      gg::evaluate_trend(coef, q, t);
      bins.compute(r.col(1), v);
      allocations = guard.count();
    }
    EXPECT_EQ(allocations, 0) << (uk ? "universal" : "ordinary");
    EXPECT_LT((out - out2).cwiseAbs().maxCoeff(), 1e-10);
    EXPECT_GT(var, 0);
    EXPECT_LT(rho, 1);
  }
}
