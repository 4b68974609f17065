#pragma once
// Helpers of the glTF tests: joint positions in glTF space (metres, Y up) and the largest joint
// distance between two motions relative to the body height.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "gmi/motion/motion.hpp"

namespace gmi::test {

// Joint positions of every frame (frames x 3 joints), times `scale`, turned Y up for a Z-up motion
// ((x, y, z) -> (x, z, -y)), as the glTF writer does.
inline Eigen::MatrixXd gltf_space_positions(const Motion& m, double scale) {
  Eigen::MatrixXd p = joint_positions(m) * scale;
  if (m.skeleton->up() == UpAxis::Z)
    for (int j = 0; j < m.joints(); ++j) {
      const Eigen::VectorXd y = p.col(3 * j + 1), z = p.col(3 * j + 2);
      p.col(3 * j + 1) = z;
      p.col(3 * j + 2) = -y;
    }
  return p;
}

// The body height: the extent of the first frame's joints along the up axis (1 = Y, 2 = Z).
inline double body_height(const Eigen::MatrixXd& p, int up = 1) {
  double lo = INFINITY, hi = -INFINITY;
  for (int j = 0; 3 * j < p.cols(); ++j) {
    lo = std::min(lo, p(0, 3 * j + up));
    hi = std::max(hi, p(0, 3 * j + up));
  }
  return hi - lo;
}

// Largest distance between the same joint of the same frame, over every joint and frame.
inline double max_joint_distance(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  EXPECT_EQ(a.rows(), b.rows());
  EXPECT_EQ(a.cols(), b.cols());
  if (a.rows() != b.rows() || a.cols() != b.cols()) return INFINITY;
  double worst = 0;
  for (int f = 0; f < a.rows(); ++f)
    for (int j = 0; 3 * j < a.cols(); ++j) {
      const double d = (a.block<1, 3>(f, 3 * j) - b.block<1, 3>(f, 3 * j)).norm();
      if (!(d <= worst)) worst = std::isnan(d) ? INFINITY : d;
    }
  return worst;
}

}  // namespace gmi::test
