#pragma once
// The blend-space baseline (what Unity, Unreal and Godot blend spaces do): the samples' control
// vectors, scaled like the kriging's (u = c / scales), are triangulated once (Delaunay); a query
// inside the hull blends the D + 1 samples of the simplex containing it with their barycentric
// coordinates, a query outside the hull takes the nearest sample alone. The weights blend the
// samples' pose vectors directly and do not depend on time.

#include <Eigen/Core>
#include <vector>

namespace gmi {

// Delaunay simplices of N points in R^D (`u`: N x D, one row per point), D + 1 point indices per
// simplex, flattened (size S * (D + 1)). D >= 2: qhull (libqhull_r, options "d Qbb Qt Qz";
// simplices of zero volume, which Qt can leave on cospherical input such as a grid, are dropped).
// D = 1: consecutive points in sorted order. Throws gmi::Error when the points span less than D
// dimensions (qhull's message in the hint) or N < D + 1.
std::vector<int> delaunay_simplices(const Eigen::Ref<const Eigen::MatrixXd>& u);

// The convex hull of N points in R^D as half-spaces: row f of `normals` (unit length) and
// offsets[f] give the facet's plane, n . x + offset <= 0 inside. outside(q) is the largest signed
// distance of q to the planes: <= 0 inside the hull, and q lies in the hull grown by pushing
// every facet out by m exactly when outside(q) <= m. D >= 2: qhull's convex hull ("Qt"); D = 1:
// the two ends. Throws gmi::Error, as delaunay_simplices, when the points span less than D
// dimensions.
struct ConvexHull {
  Eigen::MatrixXd normals;  // F x D
  Eigen::VectorXd offsets;  // F
  double outside(const Eigen::Ref<const Eigen::VectorXd>& q) const;
};
ConvexHull convex_hull(const Eigen::Ref<const Eigen::MatrixXd>& u);

// Barycentric weights over fixed simplices; precomputes each simplex's inverse edge matrix, so a
// query costs no allocation.
class BlendSpaceWeights {
 public:
  BlendSpaceWeights() = default;
  // u: N x D points; simplices: as delaunay_simplices returns.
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
