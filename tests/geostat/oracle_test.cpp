// gmi's geostatistics against R gstat 2.1.0 (../shared/oracle, see its README): every case folder.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "gmi/geostat/cv.hpp"
#include "gmi/geostat/fit.hpp"
#include "gmi/geostat/kriging.hpp"
#include "gmi/geostat/trend.hpp"
#include "gmi/geostat/variogram.hpp"
#include "oracle.hpp"

namespace gg = gmi::geostat;
using gmi::test::OracleCase;
using gmi::test::read_text_table;

namespace {

// |a - b| <= rel |b| + abs.
::testing::AssertionResult near(double a, double b, double rel, double abs = 0) {
  if (std::abs(a - b) <= rel * std::abs(b) + abs) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "got " << a << ", expected " << b << " (diff " << std::abs(a - b) << ", relative "
         << std::abs(a - b) / std::abs(b) << ")";
}

// 1e-8 relative, with an absolute floor of 1e-8 times the column's scale for values near zero.
constexpr double kTol = 1e-8;

struct Fitted {
  std::string name;
  gg::VariogramModel model;
  double q_oracle;
};

std::vector<Fitted> direct_fits(const OracleCase& c) {
  const auto fits = read_text_table(c.dir / "ref/fits.csv");
  std::vector<Fitted> out;
  for (std::size_t r : fits.where("method", "direct_cressie1985")) {
    Fitted f;
    f.name = fits.rows[r].at("model");
    // The oracle's "p" column: 0 for the spherical model, the stable exponent otherwise.
    const double p = fits.num(r, "p");
    const auto shape = p == 0 ? gg::VariogramShape::spherical() : gg::VariogramShape::stable(p);
    f.model = gg::VariogramModel::from(shape, fits.num(r, "theta0"), fits.num(r, "theta1"),
                                       fits.num(r, "theta2"));
    f.q_oracle = fits.num(r, "cressie_objective");
    out.push_back(f);
  }
  return out;
}

Eigen::MatrixXd residuals(const OracleCase& c) {
  return gg::TrendDesign(c.points.points).residuals(c.points.values);
}

}  // namespace

TEST(GeostatOracle, HasAllCases) {
  const auto cases = gmi::test::oracle_cases();
  EXPECT_GE(cases.size(), 3u);
  for (const auto& c : cases) {
    EXPECT_EQ(c.queries.rows(), 12) << c.name;
    EXPECT_EQ(direct_fits(c).size(), 5u) << c.name;
  }
}

TEST(GeostatOracle, VariogramBinsAndEstimators) {
  for (const auto& c : gmi::test::oracle_cases()) {
    SCOPED_TRACE(c.name);
    const auto ref = read_text_table(c.dir / "ref/variogram.csv");
    const Eigen::MatrixXd r = residuals(c);
    const gg::PairBinning bins(c.points.points);
    gg::VariogramSettings gstat_settings, matheron_settings;
    gstat_settings.estimator = gg::VariogramEstimator::cressie_hawkins_gstat;
    matheron_settings.estimator = gg::VariogramEstimator::matheron;
    const auto v3 = bins.compute(r.col(0));
    const auto vg = gg::PairBinning(c.points.points, gstat_settings).compute(r.col(0));
    const auto vm = gg::PairBinning(c.points.points, matheron_settings).compute(r.col(0));
    ASSERT_EQ(ref.rows.size(), 10u);
    std::ifstream js(c.dir / "ref/result.json");
    const auto result = nlohmann::json::parse(js);
    EXPECT_TRUE(near(v3.h_max, result["meta"]["hmax"].get<double>(), 1e-13));
    for (std::size_t u = 0; u < ref.rows.size(); ++u) {
      SCOPED_TRACE("bin " + std::to_string(u + 1));
      const auto b = static_cast<Eigen::Index>(u);
      EXPECT_EQ(v3.count[u], static_cast<std::int64_t>(ref.num(u, "np")));
      EXPECT_TRUE(near(v3.center[b], ref.num(u, "center"), 1e-13));
      EXPECT_TRUE(near(v3.h_step * static_cast<double>(u + 1), ref.num(u, "upper"), 1e-13));
      if (v3.count[u] == 0) {  // the oracle writes NA for an empty bin; ours holds 0
        EXPECT_EQ(ref.rows[u].at("gamma_ch3"), "NA");
        EXPECT_EQ(v3.gamma[b], 0.0);
        EXPECT_EQ(v3.mean_distance[b], 0.0);
        continue;
      }
      EXPECT_TRUE(near(v3.mean_distance[b], ref.num(u, "mean_dist"), 1e-12));
      EXPECT_TRUE(near(v3.gamma[b], ref.num(u, "gamma_ch3"), 1e-12));
      EXPECT_TRUE(near(vg.gamma[b], ref.num(u, "gamma_ch_gstat"), 1e-12));
      EXPECT_TRUE(near(vm.gamma[b], ref.num(u, "gamma_matheron"), 1e-12));
    }
  }
}

TEST(GeostatOracle, CressieObjectiveAtOracleTheta) {
  for (const auto& c : gmi::test::oracle_cases()) {
    SCOPED_TRACE(c.name);
    const auto v = gg::empirical_variogram(c.points.points, residuals(c).col(0));
    for (const auto& f : direct_fits(c)) {
      SCOPED_TRACE(f.name);
      EXPECT_EQ(f.model.name(), f.name);
      EXPECT_TRUE(near(gg::cressie_objective(v, f.model), f.q_oracle, 1e-12));
    }
  }
}

TEST(GeostatOracle, FitReachesOracleObjectiveInTheSameBox) {
  for (const auto& c : gmi::test::oracle_cases()) {
    SCOPED_TRACE(c.name);
    const auto v = gg::empirical_variogram(c.points.points, residuals(c).col(0));
    const auto box = gg::FitBox::for_variogram(v);
    for (const auto& f : direct_fits(c)) {
      SCOPED_TRACE(f.name);
      const auto fit = gg::fit_variogram(v, f.model.shape());
      EXPECT_FALSE(fit.linear_fallback);
      EXPECT_FALSE(fit.flat);
      EXPECT_LE(fit.objective, f.q_oracle * (1 + 1e-8))
          << "theta " << fit.model.theta0 << " " << fit.model.theta1 << " " << fit.model.theta2
          << " oracle " << f.model.theta0 << " " << f.model.theta1 << " " << f.model.theta2;
      EXPECT_DOUBLE_EQ(fit.objective, gg::cressie_objective(v, fit.model));
      const double th[3] = {fit.model.theta0, fit.model.theta1, fit.model.theta2};
      const double ref[3] = {f.model.theta0, f.model.theta1, f.model.theta2};
      for (int i = 0; i < 3; ++i) {
        // README: theta at about 1e-4 relative (Q is flat in some directions).
        EXPECT_TRUE(near(th[i], ref[i], 1e-4, 1e-9 * v.max_gamma())) << "theta" << i;
        EXPECT_GE(th[i], box.lower[i]);
        EXPECT_LE(th[i], box.upper[i]);
      }
    }
  }
}

// Solve per query, dual form and the batch path of gmi geostat krige, on gstat's answers.
TEST(GeostatOracle, TwoStepAndUniversalKrigingAtQueries) {
  for (const auto& c : gmi::test::oracle_cases()) {
    SCOPED_TRACE(c.name);
    const gg::TrendDesign design(c.points.points);
    Eigen::MatrixXd coef(design.dim() + 1, 1), r(design.size(), 1);
    design.fit(c.points.values, coef, r);
    for (const auto& f : direct_fits(c)) {
      SCOPED_TRACE(f.name);
      const auto q = read_text_table(c.dir / ("ref/query_" + f.name + ".csv"));
      const auto w = read_text_table(c.dir / ("ref/weights_" + f.name + ".csv"));
      const gg::KrigingSystem ok(c.points.points, f.model);
      gg::KrigingSettings uk_settings;
      uk_settings.form = gg::KrigingForm::universal;
      const gg::KrigingSystem uk(c.points.points, f.model, uk_settings);
      const Eigen::MatrixXd alpha = ok.dual(r);
      gg::KrigingWorkspace ws(ok), wsu(uk);
      // The krige command's batch path (covariance form), every query at once.
      const Eigen::Index nq = c.queries.rows();
      Eigen::VectorXd bpred(nq), bvar(nq), bupred(nq), buvar(nq);
      Eigen::MatrixXd bmult(1, nq), none(0, 0);
      const gg::KrigingBatch okb(ok, r.col(0)), ukb(uk, c.points.values);
      EXPECT_TRUE(okb.covariance_form());
      okb.run(c.queries, bpred, bvar, bmult);
      ukb.run(c.queries, bupred, buvar, none);
      Eigen::VectorXd g(ok.size()), t(1), out(1);
      ASSERT_EQ(q.rows.size(), static_cast<std::size_t>(c.queries.rows()));
      ASSERT_EQ(w.rows.size(), static_cast<std::size_t>(c.queries.rows() * ok.size()));
      for (Eigen::Index k = 0; k < c.queries.rows(); ++k) {
        SCOPED_TRACE("query " + std::to_string(k + 1));
        const auto row = static_cast<std::size_t>(k);
        const Eigen::VectorXd x = c.queries.row(k).transpose();
        ok.gamma_star(x, g);
        ok.solve(x, g, ws);
        gg::evaluate_trend(coef, x, t);
        const double resid_pred = ws.weights().dot(r.col(0));
        const double var = ok.variance(x, ws);
        EXPECT_TRUE(near(t[0], q.num(row, "trend"), kTol, 1e-12));
        EXPECT_TRUE(near(resid_pred, q.num(row, "resid_pred"), kTol, 1e-12));
        EXPECT_TRUE(near(t[0] + resid_pred, q.num(row, "twostep_pred"), kTol, 1e-12));
        EXPECT_TRUE(near(var, q.num(row, "twostep_var"), kTol, 1e-14));
        EXPECT_TRUE(near(ws.multipliers()[0], q.num(row, "lagrange_mu"), kTol, 1e-14));
        EXPECT_TRUE(near(ws.weights().sum(), q.num(row, "sum_w"), 1e-12));
        // The oracle's rho_proposal is METHOD 10's variance form 1 - var / sill; gmi's rho is its
        // standard-deviation form 1 - sqrt(var / sill) (docs/method.md, "Reliability").
        EXPECT_TRUE(near(gg::reliability(var, f.model),
                         1 - std::sqrt(std::max(0.0, 1 - q.num(row, "rho_proposal"))), kTol, 1e-12));
        // Dual form gives the same two-step prediction.
        ok.predict_dual(x, g, alpha, coef, out);
        EXPECT_TRUE(near(out[0], q.num(row, "twostep_pred"), kTol, 1e-12));
        for (Eigen::Index i = 0; i < ok.size(); ++i) {
          const auto wr = static_cast<std::size_t>(k * ok.size() + i);
          ASSERT_EQ(static_cast<Eigen::Index>(w.num(wr, "k")), k + 1);
          ASSERT_EQ(static_cast<Eigen::Index>(w.num(wr, "i")), i + 1);
          EXPECT_TRUE(near(ws.weights()[i], w.num(wr, "w"), kTol, 1e-12)) << "weight " << i + 1;
        }
        // Universal kriging (drift in the system).
        uk.gamma_star(x, g);
        uk.solve(x, g, wsu);
        EXPECT_TRUE(near(wsu.weights().dot(c.points.values), q.num(row, "uk_pred"), kTol, 1e-12));
        EXPECT_TRUE(near(uk.variance(x, wsu), q.num(row, "uk_var"), kTol, 1e-14));
        EXPECT_TRUE(near(bpred[k], q.num(row, "resid_pred"), kTol, 1e-12)) << "batch";
        EXPECT_TRUE(near(bvar[k], q.num(row, "twostep_var"), kTol, 1e-14)) << "batch";
        EXPECT_TRUE(near(bmult(0, k), q.num(row, "lagrange_mu"), kTol, 1e-14)) << "batch";
        EXPECT_TRUE(near(bupred[k], q.num(row, "uk_pred"), kTol, 1e-12)) << "batch";
        EXPECT_TRUE(near(buvar[k], q.num(row, "uk_var"), kTol, 1e-14)) << "batch";
      }
    }
  }
}

TEST(GeostatOracle, LeaveOneOutAllThreeVariants) {
  for (const auto& c : gmi::test::oracle_cases()) {
    SCOPED_TRACE(c.name);
    std::ifstream js(c.dir / "ref/result.json");
    const auto result = nlohmann::json::parse(js);
    for (const auto& f : direct_fits(c)) {
      SCOPED_TRACE(f.name);
      const auto ref = read_text_table(c.dir / ("ref/loo_" + f.name + ".csv"));
      const auto refit = gg::leave_one_out(c.points.points, c.points.values, f.model,
                                           gg::LooVariant::two_step_refit);
      const auto fixed = gg::leave_one_out(c.points.points, c.points.values, f.model,
                                           gg::LooVariant::two_step_fixed_trend);
      const auto uk =
          gg::leave_one_out(c.points.points, c.points.values, f.model, gg::LooVariant::universal);
      ASSERT_EQ(ref.rows.size(), static_cast<std::size_t>(c.points.points.rows()));
      for (std::size_t i = 0; i < ref.rows.size(); ++i) {
        SCOPED_TRACE("sample " + std::to_string(i + 1));
        const auto e = static_cast<Eigen::Index>(i);
        EXPECT_TRUE(near(refit.prediction[e], ref.num(i, "twostep_refit_pred"), kTol, 1e-12));
        EXPECT_TRUE(near(refit.error[e], ref.num(i, "twostep_refit_err"), kTol, 1e-12));
        EXPECT_TRUE(near(refit.variance[e], ref.num(i, "twostep_var"), kTol, 1e-14));
        EXPECT_TRUE(near(fixed.prediction[e], ref.num(i, "twostep_fixedtrend_pred"), kTol, 1e-12));
        EXPECT_TRUE(near(fixed.error[e], ref.num(i, "twostep_fixedtrend_err"), kTol, 1e-12));
        EXPECT_TRUE(near(fixed.variance[e], ref.num(i, "twostep_var"), kTol, 1e-14));
        EXPECT_TRUE(near(uk.prediction[e], ref.num(i, "uk_pred"), kTol, 1e-12));
        EXPECT_TRUE(near(uk.error[e], ref.num(i, "uk_err"), kTol, 1e-12));
        EXPECT_TRUE(near(uk.variance[e], ref.num(i, "uk_var"), kTol, 1e-14));
      }
      // RMSEs against the summary (JSON, about 15 digits).
      for (const auto& s : result["loo_summary"]) {
        if (s["model"].get<std::string>() != f.name) continue;
        EXPECT_TRUE(near(refit.rmse, s["loo_rmse_twostep_refit"].get<double>(), 1e-12));
        EXPECT_TRUE(near(fixed.rmse, s["loo_rmse_twostep_fixedtrend"].get<double>(), 1e-12));
        EXPECT_TRUE(near(uk.rmse, s["loo_rmse_uk"].get<double>(), 1e-12));
      }
    }
  }
}

TEST(GeostatOracle, ConditionNumbersAreOfTheOraclesOrder) {
  // R's rcond and Eigen's are both 1-norm estimates; they need not agree digit for digit.
  for (const auto& c : gmi::test::oracle_cases()) {
    SCOPED_TRACE(c.name);
    std::ifstream js(c.dir / "ref/result.json");
    const auto result = nlohmann::json::parse(js);
    for (const auto& f : direct_fits(c)) {
      for (const auto& s : result["loo_summary"]) {
        if (s["model"].get<std::string>() != f.name) continue;
        const gg::KrigingSystem ok(c.points.points, f.model);
        // The oracle's matrix is unscaled; ours holds Gamma / sill. Undo that to compare.
        Eigen::MatrixXd k = ok.matrix();
        const Eigen::Index n = ok.size();
        k.topLeftCorner(n, n) *= ok.sill_scale();
        const double unscaled = Eigen::PartialPivLU<Eigen::MatrixXd>(k).rcond();
        const double ref = s["rcond_ok"].get<double>();
        EXPECT_GT(unscaled, ref / 10) << f.name;
        EXPECT_LT(unscaled, ref * 10) << f.name;
        // The scaled condition number does not depend on the unit of the values.
        auto big = f.model;
        big.theta0 *= 1e7;
        big.theta1 *= 1e7;
        EXPECT_NEAR(gg::KrigingSystem(c.points.points, big).rcond(), ok.rcond(),
                    1e-12 * ok.rcond());
      }
    }
  }
}

TEST(GeostatOracle, SelectedExponentMatches) {
  for (const auto& c : gmi::test::oracle_cases()) {
    SCOPED_TRACE(c.name);
    std::ifstream js(c.dir / "ref/result.json");
    const auto result = nlohmann::json::parse(js);
    const auto sel = gg::select_p(c.points.points, c.points.values);
    ASSERT_EQ(sel.fits.size(), 5u);
    EXPECT_EQ(sel.best_fit().model.name(),
              result["selected_by_loo_twostep_refit"].get<std::string>());
  }
}
