#pragma once
// Internal to gmi::gen: the reaching body. Joint indices and lengths of the 22-joint humanoid,
// small rotation helpers, analytic two-bone IK, and the body state a frame's pose is built from
// (every joint except the right arm chain, whose IK the planner solves). Angles in radians, lengths
// in cm, Y up, the body facing +Z at rest.

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

#include "gmi/motion/skeleton.hpp"

namespace gmi::gen::detail {

using std::numbers::pi;
constexpr double kDeg = pi / 180.0;

// ---------------------------------------------------------------------------------------------
// Skeleton

enum J : int {
  kHips,
  kSpine,
  kSpine1,
  kSpine2,
  kNeck,
  kHead,
  kLShoulder,
  kLArm,
  kLForeArm,
  kLHand,
  kRShoulder,
  kRArm,
  kRForeArm,
  kRHand,
  kLUpLeg,
  kLLeg,
  kLFoot,
  kLToe,
  kRUpLeg,
  kRLeg,
  kRFoot,
  kRToe,
  kJointCount
};

// Lengths (cm) of the rest skeleton.
constexpr double kHipsHeight = 95.0;    // Hips above the floor at frame 0
constexpr double kHipJointDrop = 7.0;   // hip joints below the Hips joint
constexpr double kHipJointWidth = 9.0;  // hip joints beside the Hips joint
constexpr double kThigh = 40.5, kShin = 40.0;
constexpr double kAnkleHeight = 8.0;          // planted ankle above the floor
inline const Vec3 kToeOffset{0, -5.5, 13.5};  // ankle -> toe base
constexpr double kUpperArm = 30.0, kForeArm = 27.0;
constexpr double kTurnArm = 25.0;  // cm of hand travel per radian of body turn, for the duration

// The skeleton (reach_skeleton() shares one).
std::shared_ptr<const Skeleton> make_skeleton();

// ---------------------------------------------------------------------------------------------
// Small math

inline Quat axis_angle(double angle, const Vec3& axis) {
  return Quat(Eigen::AngleAxisd(angle, axis));
}
inline Quat rot_x(double a) {
  return axis_angle(a, Vec3::UnitX());
}
inline Quat rot_y(double a) {
  return axis_angle(a, Vec3::UnitY());
}
inline Quat rot_z(double a) {
  return axis_angle(a, Vec3::UnitZ());
}

inline double clamp01(double x) {
  return std::clamp(x, 0.0, 1.0);
}
inline double smoothstep(double x) {
  x = clamp01(x);
  return x * x * (3 - 2 * x);
}
// Minimum-jerk progress: 0 -> 1 over u in [0, 1], zero velocity and acceleration at both ends.
inline double min_jerk(double u) {
  u = clamp01(u);
  return u * u * u * (10 + u * (-15 + 6 * u));
}

// Rotation whose columns are the images of the local axes.
Quat frame_quat(const Vec3& ex, const Vec3& ey, const Vec3& ez);

// Analytic two-bone IK. From root S to target T with bone lengths l1, l2 and the middle joint
// pushed toward `pole`. Returns the middle joint position, the end position actually reached
// (T when reachable) and the hinge axis n = v x u (u: S->T, v: pole direction orthogonal to u).
struct TwoBone {
  Vec3 mid, end, hinge;
};
TwoBone two_bone(const Vec3& s, const Vec3& t, double l1, double l2, const Vec3& pole);

// ---------------------------------------------------------------------------------------------
// Body state: the few numbers a frame's pose is built from (angles in radians, lengths in cm).

struct FootState {
  Vec3 toe{0, 0, 0};  // toe base position on the floor plan (y = its planted height)
  double yaw = 0;     // heading of the foot
  double tiptoe = 0;  // heel raise: pitch of the foot about the toe base
  double lift = 0;    // height of the whole foot above its planted position (stepping)
};

struct BodyState {
  Vec3 hips{0, kHipsHeight, 0};
  // Trunk, in world terms: the global rotation of the pelvis and of each spine joint is
  // bend(b about bend_axis) * side(s about the horizontal target direction) * yaw(y about up), with
  // b, s, y the pelvis values plus i/3 of the spine totals at the i-th spine joint.
  Vec3 bend_axis = Vec3::UnitX();  // horizontal, up x (direction toward the target)
  double pelvis_yaw = 0, pelvis_bend = 0, pelvis_side = 0;
  double spine_yaw = 0, spine_bend = 0, spine_side = 0;  // totals over Spine, Spine1, Spine2
  double neck_yaw = 0, neck_pitch = 0;
  double clav_elevation = 0, clav_protraction = 0;  // right clavicle
  double left_arm_down = 80 * kDeg, left_arm_forward = 0, left_elbow = 10 * kDeg;
  std::array<FootState, 2> feet;  // 0 left, 1 right
};

// The state at s in [0, 1] between a and b: every scalar and the hips lerped; feet (but their
// heel raise) and the bend axis taken from b.
BodyState lerp(const BodyState& a, const BodyState& b, double s);

// Standing start pose: the Hips at (0, 95, 0), feet under the hip joints, arms hanging.
BodyState standing_state();
inline const Quat kRightArmHanging = rot_z(80 * kDeg);    // right upper arm, local, start pose
inline const Quat kRightElbowHanging = rot_y(10 * kDeg);  // right forearm, local, start pose

// Global rotation of the foot (yaw, then the heel raise) and the toe base position.
Quat foot_rotation(const FootState& f);

// Writes the local rotations and the root translation of every joint except the right arm chain
// (RightArm, RightForeArm, RightHand; left as they are). Legs are solved so the feet are where
// `b.feet` says. `lt`, `lr`: skeleton-sized arrays, lt already holding the offsets.
void build_body(const Skeleton& sk, const BodyState& b, Vec3* lt, Quat* lr);

// Global position of `joint` for local translations `lt` and rotations `lr` (skeleton-sized);
// `gp` (skeleton-sized) receives every joint's global position.
Vec3 global_position(const Skeleton& sk, const Vec3* lt, const Quat* lr, int joint,
                     std::vector<Vec3>& gp);

}  // namespace gmi::gen::detail
