#include "gmi/runtime/blend_space.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <string>

#include "gmi/core/error.hpp"

namespace gmi {

BlendSpaceWeights::BlendSpaceWeights(const Eigen::Ref<const Eigen::MatrixXd>& u,
                                     const std::vector<int>& simplices)
    : d_(static_cast<int>(u.cols())), u_(u), index_(simplices) {
  const int S = static_cast<int>(index_.size()) / (d_ + 1);
  inv_.resize(d_, static_cast<Eigen::Index>(S) * d_);
  Eigen::MatrixXd e(d_, d_);
  for (int s = 0; s < S; ++s) {
    const int* idx = &index_[static_cast<std::size_t>(s) * (d_ + 1)];
    for (int k = 0; k < d_; ++k) e.col(k) = (u_.row(idx[k + 1]) - u_.row(idx[0])).transpose();
    inv_.middleCols(static_cast<Eigen::Index>(s) * d_, d_) = e.inverse();
  }
  diff_.resize(d_);
  lambda_.resize(d_);
}

int BlendSpaceWeights::weights(const Eigen::Ref<const Eigen::VectorXd>& q,
                               Eigen::Ref<Eigen::VectorXd> w) {
  const int N = points();
  w.setZero();
  // On a sample: exactly that sample (its simplices would give 1 only up to rounding).
  int nearest = 0;
  double best = INFINITY;
  for (int i = 0; i < N; ++i) {
    double d2 = 0;
    for (int d = 0; d < d_; ++d) d2 += (q[d] - u_(i, d)) * (q[d] - u_(i, d));
    if (d2 < best) best = d2, nearest = i;
  }
  if (best == 0) {
    w[nearest] = 1;
    return -2;
  }
  const int S = simplices();
  constexpr double kInside = -1e-12;
  for (int s = 0; s < S; ++s) {
    const int* idx = &index_[static_cast<std::size_t>(s) * (d_ + 1)];
    for (int d = 0; d < d_; ++d) diff_[d] = q[d] - u_(idx[0], d);
    lambda_.noalias() = inv_.middleCols(static_cast<Eigen::Index>(s) * d_, d_) * diff_;
    const double l0 = 1.0 - lambda_.sum();
    if (l0 < kInside || lambda_.minCoeff() < kInside) continue;
    // Clamp the rounding-size negatives and renormalize: the weights sum to 1 exactly.
    double sum = std::max(0.0, l0);
    w[idx[0]] = std::max(0.0, l0);
    for (int k = 0; k < d_; ++k) {
      w[idx[k + 1]] = std::max(0.0, lambda_[k]);
      sum += w[idx[k + 1]];
    }
    w /= sum;
    return s;
  }
  w[nearest] = 1;
  return -1;
}

}  // namespace gmi
