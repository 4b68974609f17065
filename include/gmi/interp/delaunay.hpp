#pragma once
// The blend-space baseline's triangulation (offline: the builder calls it once, the model stores
// the simplices, the runtime's BlendSpaceWeights (blend_space.hpp) reads them) and the samples'
// convex hull (gmi suggest keeps its candidates near it). The one user of qhull in gmi.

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

}  // namespace gmi
