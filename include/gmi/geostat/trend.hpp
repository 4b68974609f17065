#pragma once
// Linear trend (docs/method.md 5, [3.3]): the hyperplane m(c) = l_0 + l . c fitted by least
// squares. The design matrix X = [1 C] depends only on the points, so it is factored once and
// reused for any number of value channels (and, in the interpolator, for every frame).

#include <Eigen/Core>
#include <Eigen/QR>

namespace gmi::geostat {

// Factored design matrix of a fixed point set. Immutable after construction; const methods are
// thread-safe.
class TrendDesign {
 public:
  // points: N x D, one row per sample (D >= 1). Requires N >= D + 2 and a design of full rank
  // (points not all on one hyperplane); otherwise throws gmi::Error naming the problem.
  explicit TrendDesign(const Eigen::Ref<const Eigen::MatrixXd>& points);

  Eigen::Index size() const { return design_.rows(); }     // N
  Eigen::Index dim() const { return design_.cols() - 1; }  // D
  // X = [1 C], N x (D + 1).
  const Eigen::MatrixXd& design() const { return design_; }

  // values: N x M, one column per channel. Returns the coefficients, (D + 1) x M: row 0 is l_0,
  // rows 1..D are l (column m belongs to channel m).
  Eigen::MatrixXd fit(const Eigen::Ref<const Eigen::MatrixXd>& values) const;

  // Same, writing the coefficients ((D + 1) x M) and the residuals r = values - X * coefficients
  // (N x M) into caller-sized buffers.
  void fit(const Eigen::Ref<const Eigen::MatrixXd>& values,
           Eigen::Ref<Eigen::MatrixXd> coefficients, Eigen::Ref<Eigen::MatrixXd> residuals) const;

  // Residuals only (N x M).
  Eigen::MatrixXd residuals(const Eigen::Ref<const Eigen::MatrixXd>& values) const;

 private:
  Eigen::MatrixXd design_;
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr_;
};

// m(c) for M channels: coefficients (D + 1) x M as returned by TrendDesign::fit, query: D entries,
// out: M entries. No allocation.
void evaluate_trend(const Eigen::Ref<const Eigen::MatrixXd>& coefficients,
                    const Eigen::Ref<const Eigen::VectorXd>& query,
                    Eigen::Ref<Eigen::VectorXd> out);

}  // namespace gmi::geostat
