#include "gmi/geostat/cv.hpp"

#include <cmath>
#include <string>

#include "gmi/core/error.hpp"
#include "gmi/geostat/kriging.hpp"
#include "gmi/geostat/trend.hpp"

namespace gmi::geostat {

namespace {

// All rows but `skip`.
template <class M>
M without_row(const M& a, Eigen::Index skip) {
  M out(a.rows() - 1, a.cols());
  out.topRows(skip) = a.topRows(skip);
  out.bottomRows(a.rows() - 1 - skip) = a.bottomRows(a.rows() - 1 - skip);
  return out;
}

}  // namespace

LooResult leave_one_out(const Eigen::Ref<const Eigen::MatrixXd>& points,
                        const Eigen::Ref<const Eigen::VectorXd>& values,
                        const VariogramModel& model, LooVariant variant) {
  const Eigen::Index n = points.rows(), d = points.cols();
  if (values.size() != n)
    fail("leave-one-out",
         "expected " + std::to_string(n) + " values, got " + std::to_string(values.size()));
  if (variant != LooVariant::two_step_fixed_trend && n < d + 3)
    fail("leave-one-out", "too few samples: each fold keeps N - 1 = " + std::to_string(n - 1) +
                              " points, a linear trend in " + std::to_string(d) +
                              " dimensions needs " + std::to_string(d + 2));
  check_distinct(points, "leave-one-out");
  const Eigen::MatrixXd pts = points;
  const Eigen::MatrixXd vals = values;
  LooResult res;
  res.prediction.resize(n);
  res.error.resize(n);
  res.variance.resize(n);
  // Full-data trend, for the fixed-trend variant.
  Eigen::MatrixXd full_coef, full_resid;
  if (variant == LooVariant::two_step_fixed_trend) {
    const TrendDesign design(pts);
    full_coef.resize(d + 1, 1);
    full_resid.resize(n, 1);
    design.fit(vals, full_coef, full_resid);
  }
  KrigingSettings ks;
  ks.form = variant == LooVariant::universal ? KrigingForm::universal : KrigingForm::ordinary;
  Eigen::VectorXd q(d), t(1);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::MatrixXd p_i = without_row(pts, i);
    q = pts.row(i).transpose();
    const KrigingSystem system(p_i, model, ks);
    double pred = 0;
    KrigingEstimate e;
    switch (variant) {
      case LooVariant::two_step_refit: {
        const TrendDesign design(p_i);
        Eigen::MatrixXd coef(d + 1, 1), r(n - 1, 1);
        design.fit(without_row(vals, i), coef, r);
        e = system.estimate(q, r.col(0));
        evaluate_trend(coef, q, t);
        pred = t[0] + e.prediction;
        break;
      }
      case LooVariant::two_step_fixed_trend: {
        const Eigen::MatrixXd r = without_row(full_resid, i);
        e = system.estimate(q, r.col(0));
        evaluate_trend(full_coef, q, t);
        pred = t[0] + e.prediction;
        break;
      }
      case LooVariant::universal: {
        const Eigen::MatrixXd z = without_row(vals, i);
        e = system.estimate(q, z.col(0));
        pred = e.prediction;
        break;
      }
    }
    res.prediction[i] = pred;
    res.error[i] = values[i] - pred;
    res.variance[i] = e.variance;
  }
  res.sse = res.error.squaredNorm();
  res.rmse = std::sqrt(res.sse / static_cast<double>(n));
  return res;
}

PSelection select_p(const Eigen::Ref<const Eigen::MatrixXd>& points,
                    const Eigen::Ref<const Eigen::VectorXd>& values,
                    const PSelectionSettings& settings) {
  if (settings.candidates.empty())
    fail("p selection: candidates", "the list of exponents is empty");
  for (const VariogramShape& shape : settings.candidates) shape.validate("p selection: candidates");
  const TrendDesign design(points);
  const Eigen::MatrixXd r = design.residuals(values);
  PSelection sel;
  sel.candidates = settings.candidates;
  sel.variogram = PairBinning(points, settings.variogram).compute(r.col(0));
  for (const VariogramShape& shape : settings.candidates) {
    sel.fits.push_back(fit_variogram(sel.variogram, shape, settings.fit));
    sel.loo.push_back(leave_one_out(points, values, sel.fits.back().model, settings.variant));
    if (sel.loo.back().sse < sel.loo[sel.best].sse) sel.best = sel.loo.size() - 1;
  }
  return sel;
}

}  // namespace gmi::geostat
