#pragma once
// Linear trend (docs/method.md 5, [3.3]): the hyperplane m(c) = l_0 + l . c fitted by least squares.
// The design matrix X = [1 C] depends only on the points, so it is factored once and reused for any
// number of value channels (and, in the interpolator, for every frame). The factored matrix is the
// centred and scaled design [1 (C - centre) / spread] (same column space, same least-squares fit),
// so that points far from the origin (a unit square shifted by 1e8), nearly equal controls (1e15 +
// i) or tiny or huge units (1e-308, 1e308) are not mistaken for a rank-deficient design.

#include <Eigen/Core>
#include <Eigen/QR>

namespace gmi::geostat {

// Factored design matrix of a fixed point set. Immutable after construction; const methods are
// thread-safe.
class TrendDesign {
 public:
  // points: N x D, one row per sample (D >= 1), finite. Requires N >= D + 2 and a design of full
  // rank (points not all on one hyperplane, judged after centring and scaling each coordinate);
  // otherwise throws gmi::Error naming the problem.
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

  // An orthonormal basis of the column space of X, N x (D + 1) (Q of the factored design). Its
  // row norms squared are the leverages h_ii of the samples.
  Eigen::MatrixXd orthonormal_basis() const;

 private:
  // Coefficients of the centred basis ((D + 1) x M, in place) -> of [1 C].
  void to_original_units(Eigen::Ref<Eigen::MatrixXd> coefficients) const;

  Eigen::MatrixXd design_;                          // [1 C]
  Eigen::RowVectorXd centre_, spread_;              // per coordinate: mid-range and half-range
  Eigen::MatrixXd centred_;                         // [1 (C - centre) / spread], N x (D + 1)
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr_;  // of centred_
};

// m(c) for M channels: coefficients (D + 1) x M as returned by TrendDesign::fit, query: D entries,
// out: M entries. No allocation.
void evaluate_trend(const Eigen::Ref<const Eigen::MatrixXd>& coefficients,
                    const Eigen::Ref<const Eigen::VectorXd>& query,
                    Eigen::Ref<Eigen::VectorXd> out);

}  // namespace gmi::geostat
