#pragma once
// The blend-space baseline's triangulation (offline: the builder calls it once, the model stores
// the simplices, the runtime's BlendSpaceWeights (blend_space.hpp) reads them). The one user of
// qhull in gmi.

#include <Eigen/Core>
#include <vector>

namespace gmi {

// Delaunay simplices of N points in R^D (`u`: N x D, one row per point), D + 1 point indices per
// simplex, flattened (size S * (D + 1)). D >= 2: qhull (libqhull_r, options "d Qbb Qt Qz";
// simplices of zero volume, which Qt can leave on cospherical input such as a grid, are dropped).
// D = 1: consecutive points in sorted order. Throws gmi::Error when the points span less than D
// dimensions (qhull's message in the hint) or N < D + 1.
std::vector<int> delaunay_simplices(const Eigen::Ref<const Eigen::MatrixXd>& u);

}  // namespace gmi
