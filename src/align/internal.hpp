#pragma once
// Helpers shared by the align sources; not installed.

#include <Eigen/Core>

#include "gmi/math/rotation.hpp"
#include "gmi/motion/skeleton.hpp"

namespace gmi::align::detail {

// Floor coordinates: (x, z) for Y-up, (x, y) for Z-up.
inline Eigen::Vector2d floor_of(const Vec3& p, UpAxis up) {
  return up == UpAxis::Y ? Eigen::Vector2d(p.x(), p.z()) : Eigen::Vector2d(p.x(), p.y());
}
inline Vec3 from_floor(const Eigen::Vector2d& floor, double height, UpAxis up) {
  return up == UpAxis::Y ? Vec3(floor.x(), height, floor.y()) : Vec3(floor.x(), floor.y(), height);
}
inline double height_of(const Vec3& p, UpAxis up) {
  return up == UpAxis::Y ? p.y() : p.z();
}

}  // namespace gmi::align::detail
