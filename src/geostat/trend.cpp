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
  // Centre each coordinate on its mid-range and divide by its half-range (computed as halves, so
  // that neither overflows near 1e308). A coordinate with zero range is left as it is: its column
  // is then a multiple of the ones column and the rank test below names it.
  centre_.resize(d);
  spread_.resize(d);
  for (Eigen::Index a = 0; a < d; ++a) {
    const double lo = points.col(a).minCoeff() / 2, hi = points.col(a).maxCoeff() / 2;
    centre_[a] = lo + hi;
    spread_[a] = hi - lo > 0 ? hi - lo : 1;
  }
  centred_.resize(n, d + 1);
  centred_.col(0).setOnes();
  for (Eigen::Index a = 0; a < d; ++a)
    centred_.col(a + 1) = (points.col(a).array() - centre_[a]) / spread_[a];
  qr_.compute(centred_);
  if (qr_.rank() < d + 1)
    fail("geostat trend",
         "the design matrix [1 C] has rank " + std::to_string(qr_.rank()) + " < D + 1 = " +
             std::to_string(d + 1) + " (after centring and scaling each coordinate)" +
             ": the points lie on a lower-dimensional plane",
         "drop a redundant control dimension");
}

void TrendDesign::to_original_units(Eigen::Ref<Eigen::MatrixXd> coefficients) const {
  // m(c) = b_0 + sum_a b_a (c_a - centre_a) / spread_a = l_0 + l . c.
  const Eigen::Index d = dim();
  for (Eigen::Index a = 0; a < d; ++a) coefficients.row(a + 1) /= spread_[a];
  for (Eigen::Index a = 0; a < d; ++a) coefficients.row(0) -= centre_[a] * coefficients.row(a + 1);
}

Eigen::MatrixXd TrendDesign::orthonormal_basis() const {
  return qr_.householderQ() * Eigen::MatrixXd::Identity(size(), dim() + 1);
}

Eigen::MatrixXd TrendDesign::fit(const Eigen::Ref<const Eigen::MatrixXd>& values) const {
  if (values.rows() != size())
    fail("geostat trend", "wrong number of value rows: expected " + std::to_string(size()) +
                              ", got " + std::to_string(values.rows()));
  Eigen::MatrixXd coefficients = qr_.solve(values);
  to_original_units(coefficients);
  return coefficients;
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
  residuals.noalias() -= centred_ * coefficients;  // in the centred basis: no cancellation
  to_original_units(coefficients);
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
