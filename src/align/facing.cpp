#include "gmi/align/facing.hpp"

#include <algorithm>
#include <cmath>

#include "internal.hpp"

namespace gmi::align {

namespace {

constexpr double kFacingPi = 3.14159265358979323846;

// Linear interpolation of column `c` of the root states at fractional frame x in [0, frames-1].
double state_at(const Eigen::MatrixX4d& s, double x, int c) {
  const int last = static_cast<int>(s.rows()) - 1;
  const int f = std::clamp(static_cast<int>(std::floor(x)), 0, last);
  if (f >= last) return s(last, c);
  return s(f, c) + (x - f) * (s(f + 1, c) - s(f, c));
}

}  // namespace

double stride_mean_heading(const Motion& motion, int joint, int gait_strides) {
  const Eigen::MatrixX4d s = root_states(motion, joint);
  if (gait_strides <= 0 || motion.frames < 2) return s(0, 3);
  // Mean over [0, L] with L = (frames - 1) / K, trapezoid rule on the frame samples; the last
  // partial interval ends at the heading interpolated at L.
  const double L = static_cast<double>(motion.frames - 1) / gait_strides;
  const int whole = std::min(static_cast<int>(std::floor(L)), motion.frames - 1);
  double integral = 0;
  for (int f = 0; f < whole; ++f) integral += 0.5 * (s(f, 3) + s(f + 1, 3));
  const double rest = L - whole;
  if (rest > 0) integral += 0.5 * rest * (s(whole, 3) + state_at(s, L, 3));
  return integral / L;
}

double window_heading(const Motion& motion, int joint, int gait_strides) {
  const Eigen::MatrixX4d s = root_states(motion, joint);
  if (gait_strides <= 0 || motion.frames < 2) return s(0, 3);
  const double pelvis = stride_mean_heading(motion, joint, gait_strides);
  const double L = static_cast<double>(motion.frames - 1) / gait_strides;
  const Eigen::Vector2d travel(state_at(s, L, 0) - s(0, 0), state_at(s, L, 1) - s(0, 1));
  // Too little travel over a stride (walking in place): the pelvis's mean heading.
  if (travel.norm() < kMinTravel * std::max(s(0, 2), 1e-9)) return pelvis;
  // Heading of the travel: heading 0 is forward_vector(), positive counter-clockwise about up.
  const Vec3 up = up_vector(motion.skeleton->up());
  const Vec3 fwd = forward_vector(motion.skeleton->up());
  const Vec3 d = motion.skeleton->up() == UpAxis::Y ? Vec3(travel.x(), 0, travel.y())
                                                    : Vec3(travel.x(), travel.y(), 0);
  const Vec3 left = up.cross(fwd);
  double h = std::atan2(d.dot(left), d.dot(fwd));
  // On the branch of the pelvis heading; a gait that travels backwards faces against its travel.
  h = pelvis + std::remainder(h - pelvis, 2 * kFacingPi);
  if (std::abs(h - pelvis) > kFacingPi / 2) h += h > pelvis ? -kFacingPi : kFacingPi;
  return h;
}

FloorPlacement window_frame(const Motion& motion, int joint, int gait_strides) {
  FloorPlacement p = placement_at(motion, joint, 0);
  p.heading = window_heading(motion, joint, gait_strides);
  return p;
}

Eigen::Vector2d window_displacement(const Motion& motion, int joint, int gait_strides) {
  if (motion.frames < 2) return Eigen::Vector2d::Zero();
  const Eigen::MatrixX4d s = root_states(motion, joint);
  const double h = window_heading(motion, joint, gait_strides);
  const UpAxis upa = motion.skeleton->up();
  const Vec3 up = up_vector(upa);
  const Vec3 fwd = yaw_rotation(h, up) * forward_vector(upa);
  const Vec3 left = up.cross(fwd);
  const Eigen::Index T = s.rows() - 1;
  const Vec3 d = detail::from_floor(Eigen::Vector2d(s(T, 0) - s(0, 0), s(T, 1) - s(0, 1)), 0.0, upa);
  return {d.dot(fwd), d.dot(left)};
}

Motion canonicalize_window(const Motion& motion, int joint, int gait_strides) {
  if (motion.frames == 0) return motion;
  const UpAxis upa = motion.skeleton->up();
  const FloorPlacement p0 = window_frame(motion, joint, gait_strides);
  // Inverse of x -> yaw(h) x + T is x -> yaw(-h) x - yaw(-h) T.
  const Quat inv(Eigen::AngleAxisd(-p0.heading, up_vector(upa)));
  FloorPlacement undo;
  undo.heading = -p0.heading;
  undo.floor = detail::floor_of(-(inv * detail::from_floor(p0.floor, 0.0, upa)), upa);
  return apply_placement(motion, undo, joint);
}

}  // namespace gmi::align
