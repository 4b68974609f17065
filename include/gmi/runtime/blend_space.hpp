#pragma once
// The blend-space baseline (what Unity, Unreal and Godot blend spaces do): the samples' control
// vectors, scaled like the kriging's (u = c / scales), are triangulated once (Delaunay); a query
// inside the hull blends the D + 1 samples of the simplex containing it with their barycentric
// coordinates, a query outside the hull takes the nearest sample alone. The weights blend the
// samples' pose vectors directly and do not depend on time.

#include <Eigen/Core>
#include <vector>

namespace gmi {

// Barycentric weights over fixed simplices; precomputes each simplex's inverse edge matrix, so a
// query costs no allocation.
class BlendSpaceWeights {
 public:
  BlendSpaceWeights() = default;
  // u: N x D points; simplices: as delaunay_simplices returns (interp/delaunay.hpp, offline).
  BlendSpaceWeights(const Eigen::Ref<const Eigen::MatrixXd>& u, const std::vector<int>& simplices);

  int points() const { return static_cast<int>(u_.rows()); }
  int simplices() const { return static_cast<int>(index_.size()) / (d_ + 1); }

  // Weights of the N points for query `q` (D entries) into w (N entries): the barycentric
  // coordinates in the first simplex containing q (coordinates >= -1e-12, renormalized to sum to
  // 1), 0 for the other points; e_i for the nearest point i (ties: the lower index) when no simplex
  // contains q. Exactly e_i at point i. Returns the simplex index, -1 outside the hull, -2 on a
  // point.
  int weights(const Eigen::Ref<const Eigen::VectorXd>& q, Eigen::Ref<Eigen::VectorXd> w);

 private:
  int d_ = 0;
  Eigen::MatrixXd u_;              // N x D
  std::vector<int> index_;         // S * (D + 1)
  Eigen::MatrixXd inv_;            // D x (S * D): inverse of [v1 - v0, ..., vD - v0] per simplex
  Eigen::VectorXd diff_, lambda_;  // scratch, D
};

}  // namespace gmi
