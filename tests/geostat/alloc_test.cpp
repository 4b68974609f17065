// The query path allocates nothing: this executable compiles the kriging sources itself with
// EIGEN_RUNTIME_NO_MALLOC (and assertions on), so any heap allocation by Eigen inside the guarded
// region aborts the test.

#include <gtest/gtest.h>

#include <random>

#include "gmi/geostat/kriging.hpp"
#include "gmi/geostat/trend.hpp"
#include "gmi/geostat/variogram.hpp"

namespace gg = gmi::geostat;

namespace {

struct NoMalloc {
  NoMalloc() { Eigen::internal::set_is_malloc_allowed(false); }
  ~NoMalloc() { Eigen::internal::set_is_malloc_allowed(true); }
};

}  // namespace

TEST(GeostatNoAlloc, MallocGuardIsActive) {
  // Checks the guard itself: Eigen reports that allocation is currently forbidden.
  NoMalloc guard;
  EXPECT_FALSE(Eigen::internal::is_malloc_allowed());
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
    {
      NoMalloc guard;
      sys.gamma_star(q, g);
      sys.predict_dual(q, g, alpha, tc, out);
      sys.solve(q, g, ws);
      var = sys.variance(q, ws);
      rho = gg::reliability(var, sys.model());
      sys.predict_weights(q, ws, channel_values, tc, out2);
      gg::evaluate_trend(coef, q, t);
      bins.compute(r.col(1), v);
    }
    EXPECT_LT((out - out2).cwiseAbs().maxCoeff(), 1e-10);
    EXPECT_GT(var, 0);
    EXPECT_LT(rho, 1);
  }
}
