#include "gmi/geostat/trend.hpp"

#include <string>

#include "gmi/core/error.hpp"

namespace gmi::geostat {

TrendDesign::TrendDesign(const Eigen::Ref<const Eigen::MatrixXd>& points) {
  const Eigen::Index n = points.rows(), d = points.cols();
  if (d < 1) fail("geostat trend", "points have no coordinates (D = 0)");
  if (n < d + 2)
    fail("geostat trend",
         "too few samples for a linear trend in " + std::to_string(d) + " dimensions: N = " +
             std::to_string(n) + ", need N >= D + 2 = " + std::to_string(d + 2),
         "add samples or use fewer control dimensions");
  if (!points.allFinite()) fail("geostat trend", "points contain a non-finite coordinate");
  design_.resize(n, d + 1);
  design_.col(0).setOnes();
  design_.rightCols(d) = points;
  qr_.compute(design_);
  if (qr_.rank() < d + 1)
    fail("geostat trend",
         "the design matrix [1 C] has rank " + std::to_string(qr_.rank()) + " < D + 1 = " +
             std::to_string(d + 1) + ": the points lie on a lower-dimensional plane",
         "drop a redundant control dimension");
}

Eigen::MatrixXd TrendDesign::fit(const Eigen::Ref<const Eigen::MatrixXd>& values) const {
  if (values.rows() != size())
    fail("geostat trend", "wrong number of value rows: expected " + std::to_string(size()) +
                              ", got " + std::to_string(values.rows()));
  return qr_.solve(values);
}

void TrendDesign::fit(const Eigen::Ref<const Eigen::MatrixXd>& values,
                      Eigen::Ref<Eigen::MatrixXd> coefficients,
                      Eigen::Ref<Eigen::MatrixXd> residuals) const {
  if (values.rows() != size() || coefficients.rows() != dim() + 1 ||
      coefficients.cols() != values.cols() || residuals.rows() != size() ||
      residuals.cols() != values.cols())
    fail("geostat trend",
         "wrong buffer sizes: values " + std::to_string(values.rows()) + "x" +
             std::to_string(values.cols()) + ", coefficients " +
             std::to_string(coefficients.rows()) + "x" + std::to_string(coefficients.cols()) +
             ", residuals " + std::to_string(residuals.rows()) + "x" +
             std::to_string(residuals.cols()) + " (expected N x M, (D+1) x M, N x M)");
  coefficients = qr_.solve(values);
  residuals = values;
  residuals.noalias() -= design_ * coefficients;
}

Eigen::MatrixXd TrendDesign::residuals(const Eigen::Ref<const Eigen::MatrixXd>& values) const {
  Eigen::MatrixXd coefficients(dim() + 1, values.cols()), r(size(), values.cols());
  fit(values, coefficients, r);
  return r;
}

void evaluate_trend(const Eigen::Ref<const Eigen::MatrixXd>& coefficients,
                    const Eigen::Ref<const Eigen::VectorXd>& query,
                    Eigen::Ref<Eigen::VectorXd> out) {
  const Eigen::Index d = coefficients.rows() - 1;
  out = coefficients.row(0).transpose();
  out.noalias() += coefficients.bottomRows(d).transpose() * query;
}

}  // namespace gmi::geostat
