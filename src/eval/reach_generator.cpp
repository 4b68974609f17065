#include "gmi/eval/reach_generator.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>

#include "gmi/core/error.hpp"
#include "gmi/core/io.hpp"
#include "gmi/motion/bvh_io.hpp"

namespace gmi::eval {
namespace {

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
constexpr double kAnkleHeight = 8.0;   // planted ankle above the floor
const Vec3 kToeOffset{0, -5.5, 13.5};  // ankle -> toe base
constexpr double kUpperArm = 30.0, kForeArm = 27.0;
constexpr double kTurnArm = 25.0;  // cm of hand travel per radian of body turn, for the duration

std::shared_ptr<const Skeleton> make_skeleton() {
  using bvh::ChannelType;
  const std::vector<ChannelType> rot{ChannelType::Zrotation, ChannelType::Xrotation,
                                     ChannelType::Yrotation};
  std::vector<SkeletonJoint> joints(kJointCount);
  auto set = [&](int i, const char* name, int parent, Vec3 offset) {
    SkeletonJoint& j = joints[i];
    j.name = name;
    j.parent = parent;
    j.offset = offset;
    j.channels = rot;
    j.has_rotation = true;
    j.rotation_order = EulerOrder::ZXY;
  };
  set(kHips, "Hips", -1, Vec3(0, kHipsHeight, 0));
  joints[kHips].channels = {ChannelType::Xposition, ChannelType::Yposition, ChannelType::Zposition,
                            ChannelType::Zrotation, ChannelType::Xrotation, ChannelType::Yrotation};
  joints[kHips].has_position = true;
  set(kSpine, "Spine", kHips, Vec3(0, 10, 0));
  set(kSpine1, "Spine1", kSpine, Vec3(0, 10, 0));
  set(kSpine2, "Spine2", kSpine1, Vec3(0, 12, 0));
  set(kNeck, "Neck", kSpine2, Vec3(0, 14, 0));
  set(kHead, "Head", kNeck, Vec3(0, 9, 0));
  joints[kHead].has_end_site = true;
  joints[kHead].end_site = Vec3(0, 20, 0);
  for (int side = 0; side < 2; ++side) {
    const double s = side == 0 ? 1.0 : -1.0;  // left is +X
    const int base = side == 0 ? kLShoulder : kRShoulder;
    const char* const names[4][2] = {{"LeftShoulder", "RightShoulder"},
                                     {"LeftArm", "RightArm"},
                                     {"LeftForeArm", "RightForeArm"},
                                     {"LeftHand", "RightHand"}};
    set(base, names[0][side], kSpine2, Vec3(3 * s, 12, 0));
    set(base + 1, names[1][side], base, Vec3(15 * s, 0, 0));
    set(base + 2, names[2][side], base + 1, Vec3(kUpperArm * s, 0, 0));
    set(base + 3, names[3][side], base + 2, Vec3(kForeArm * s, 0, 0));
    joints[base + 3].has_end_site = true;
    joints[base + 3].end_site = Vec3(15 * s, 0, 0);
    const int leg = side == 0 ? kLUpLeg : kRUpLeg;
    const char* const leg_names[4][2] = {{"LeftUpLeg", "RightUpLeg"},
                                         {"LeftLeg", "RightLeg"},
                                         {"LeftFoot", "RightFoot"},
                                         {"LeftToeBase", "RightToeBase"}};
    set(leg, leg_names[0][side], kHips, Vec3(kHipJointWidth * s, -kHipJointDrop, 0));
    set(leg + 1, leg_names[1][side], leg, Vec3(0, -kThigh, 0));
    set(leg + 2, leg_names[2][side], leg + 1, Vec3(0, -kShin, 0));
    set(leg + 3, leg_names[3][side], leg + 2, kToeOffset);
    joints[leg + 3].has_end_site = true;
    joints[leg + 3].end_site = Vec3(0, 0, 6);
  }
  return std::make_shared<const Skeleton>(std::move(joints), UpAxis::Y);
}

// ---------------------------------------------------------------------------------------------
// Small math

Quat axis_angle(double angle, const Vec3& axis) {
  return Quat(Eigen::AngleAxisd(angle, axis));
}
Quat rot_x(double a) {
  return axis_angle(a, Vec3::UnitX());
}
Quat rot_y(double a) {
  return axis_angle(a, Vec3::UnitY());
}
Quat rot_z(double a) {
  return axis_angle(a, Vec3::UnitZ());
}

double clamp01(double x) {
  return std::clamp(x, 0.0, 1.0);
}
double smoothstep(double x) {
  x = clamp01(x);
  return x * x * (3 - 2 * x);
}
// Minimum-jerk progress: 0 -> 1 over u in [0, 1], zero velocity and acceleration at both ends.
double min_jerk(double u) {
  u = clamp01(u);
  return u * u * u * (10 + u * (-15 + 6 * u));
}

// splitmix64: a portable, seedable generator (std distributions differ between libraries).
struct Rng {
  std::uint64_t state;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
  double symmetric() { return 2 * uniform() - 1; }                            // [-1, 1)
};

// Rotation whose columns are the images of the local axes.
Quat frame_quat(const Vec3& ex, const Vec3& ey, const Vec3& ez) {
  Mat3 m;
  m.col(0) = ex;
  m.col(1) = ey;
  m.col(2) = ez;
  return Quat(m).normalized();
}

// Analytic two-bone IK. From root S to target T with bone lengths l1, l2 and the middle joint
// pushed toward `pole`. Returns the middle joint position, the end position actually reached
// (T when reachable) and the hinge axis n = v x u (u: S->T, v: pole direction orthogonal to u).
struct TwoBone {
  Vec3 mid, end, hinge;
};
TwoBone two_bone(const Vec3& s, const Vec3& t, double l1, double l2, const Vec3& pole) {
  Vec3 st = t - s;
  const double dist = st.norm();
  const Vec3 u = st / dist;
  const double d = std::clamp(dist, std::abs(l1 - l2) + 1e-6, (l1 + l2) * 0.99995);
  Vec3 v = pole - pole.dot(u) * u;
  if (v.squaredNorm() < 1e-12) v = u.unitOrthogonal();
  v.normalize();
  const double cos_a = std::clamp((l1 * l1 + d * d - l2 * l2) / (2 * l1 * d), -1.0, 1.0);
  const double sin_a = std::sqrt(1 - cos_a * cos_a);
  TwoBone r;
  r.mid = s + l1 * (cos_a * u + sin_a * v);
  r.end = s + d * u;
  r.hinge = v.cross(u).normalized();
  return r;
}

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

BodyState lerp(const BodyState& a, const BodyState& b, double s) {
  auto mix = [s](double x, double y) { return x + s * (y - x); };
  BodyState r = b;
  r.hips = a.hips + s * (b.hips - a.hips);
  r.pelvis_yaw = mix(a.pelvis_yaw, b.pelvis_yaw);
  r.pelvis_bend = mix(a.pelvis_bend, b.pelvis_bend);
  r.pelvis_side = mix(a.pelvis_side, b.pelvis_side);
  r.spine_yaw = mix(a.spine_yaw, b.spine_yaw);
  r.spine_bend = mix(a.spine_bend, b.spine_bend);
  r.spine_side = mix(a.spine_side, b.spine_side);
  r.neck_yaw = mix(a.neck_yaw, b.neck_yaw);
  r.neck_pitch = mix(a.neck_pitch, b.neck_pitch);
  r.clav_elevation = mix(a.clav_elevation, b.clav_elevation);
  r.clav_protraction = mix(a.clav_protraction, b.clav_protraction);
  r.left_arm_down = mix(a.left_arm_down, b.left_arm_down);
  r.left_arm_forward = mix(a.left_arm_forward, b.left_arm_forward);
  r.left_elbow = mix(a.left_elbow, b.left_elbow);
  for (int k = 0; k < 2; ++k) r.feet[k].tiptoe = mix(a.feet[k].tiptoe, b.feet[k].tiptoe);
  return r;
}

// Standing start pose: the Hips at (0, 95, 0), feet under the hip joints, arms hanging.
BodyState standing_state() {
  BodyState b;
  for (int k = 0; k < 2; ++k) {
    const double side = k == 0 ? 1.0 : -1.0;
    b.feet[k].toe = Vec3(side * kHipJointWidth, kAnkleHeight + kToeOffset.y(), kToeOffset.z());
  }
  return b;
}
const Quat kRightArmHanging = rot_z(80 * kDeg);    // right upper arm, local, start pose
const Quat kRightElbowHanging = rot_y(10 * kDeg);  // right forearm, local, start pose

// Global rotation of the foot (yaw, then the heel raise) and the toe base position.
Quat foot_rotation(const FootState& f) {
  return rot_y(f.yaw) * rot_x(f.tiptoe);
}

// Writes the local rotations and the root translation of every joint except the right arm chain
// (RightArm, RightForeArm, RightHand; left as they are). Legs are solved so the feet are where
// `b.feet` says. `lt`, `lr`: skeleton-sized arrays, lt already holding the offsets.
void build_body(const Skeleton& sk, const BodyState& b, Vec3* lt, Quat* lr) {
  lt[kHips] = b.hips;
  const Vec3 side_axis = b.bend_axis.cross(Vec3::UnitY());  // horizontal, toward the target
  auto trunk = [&](double i) {
    return axis_angle(b.pelvis_bend + b.spine_bend * i / 3, b.bend_axis) *
           axis_angle(b.pelvis_side + b.spine_side * i / 3, side_axis) *
           rot_y(b.pelvis_yaw + b.spine_yaw * i / 3);
  };
  const Quat pelvis = trunk(0);
  lr[kHips] = pelvis;
  const int spine[3] = {kSpine, kSpine1, kSpine2};
  Quat parent = pelvis;
  for (int i = 0; i < 3; ++i) {
    const Quat g = trunk(i + 1);
    lr[spine[i]] = (parent.conjugate() * g).normalized();
    parent = g;
  }
  lr[kNeck] = rot_y(b.neck_yaw * 0.5) * rot_x(b.neck_pitch * 0.5);
  lr[kHead] = rot_y(b.neck_yaw * 0.5) * rot_x(b.neck_pitch * 0.5);
  lr[kRShoulder] = rot_y(b.clav_protraction) * rot_z(-b.clav_elevation);
  lr[kLShoulder] = Quat::Identity();
  lr[kLArm] = rot_x(-b.left_arm_forward) * rot_z(-b.left_arm_down);
  lr[kLForeArm] = rot_y(-b.left_elbow);
  lr[kLHand] = Quat::Identity();

  // Legs: hip joint -> ankle by two-bone IK, knee toward the foot's forward axis.
  for (int k = 0; k < 2; ++k) {
    const int up_leg = k == 0 ? kLUpLeg : kRUpLeg;
    const FootState& f = b.feet[k];
    const Vec3 hip = b.hips + pelvis * sk.joint(up_leg).offset;
    const Quat foot_r = foot_rotation(f);
    const Vec3 toe = f.toe + Vec3(0, f.lift, 0);
    const Vec3 ankle = toe - foot_r * kToeOffset;
    const Vec3 knee_dir = (rot_y(f.yaw) * Vec3::UnitZ() + pelvis * Vec3::UnitZ()).normalized();
    const TwoBone ik = two_bone(hip, ankle, kThigh, kShin, knee_dir);
    const Vec3 n = -ik.hinge;  // legs: the hinge is the local +X axis, n = u x v
    auto leg_frame = [&n](const Vec3& bone) {
      const Vec3 ey = -bone.normalized();
      const Vec3 ex = (n - n.dot(ey) * ey).normalized();
      return frame_quat(ex, ey, ex.cross(ey));
    };
    const Quat thigh_g = leg_frame(ik.mid - hip);
    const Quat shin_g = leg_frame(ik.end - ik.mid);
    lr[up_leg] = pelvis.conjugate() * thigh_g;
    lr[up_leg + 1] = thigh_g.conjugate() * shin_g;
    lr[up_leg + 2] = shin_g.conjugate() * foot_r;
    lr[up_leg + 3] = rot_x(-f.tiptoe);
  }
}

// ---------------------------------------------------------------------------------------------
// Noise: smooth wobble, zero at both ends of the move.

struct Wobble {
  double amplitude = 0, f1 = 1, f2 = 2, p1 = 0, p2 = 0;
  double operator()(double u) const {
    if (amplitude == 0 || u <= 0 || u >= 1) return 0;
    return amplitude * std::sin(pi * u) *
           (std::sin(2 * pi * f1 * u + p1) + 0.5 * std::sin(2 * pi * f2 * u + p2)) / 1.5;
  }
};
Wobble make_wobble(Rng& rng, double amplitude) {
  Wobble w;
  w.amplitude = amplitude;
  w.f1 = 0.5 + rng.uniform();
  w.f2 = 1.5 + 1.5 * rng.uniform();
  w.p1 = 2 * pi * rng.uniform();
  w.p2 = 2 * pi * rng.uniform();
  return w;
}

enum WobbleChannel {
  kWPelvisYaw,
  kWPelvisPitch,
  kWPelvisRoll,
  kWHipsX,
  kWHipsY,
  kWHipsZ,
  kWSpineYaw,
  kWSpinePitch,
  kWSpineRoll,
  kWNeckYaw,
  kWNeckPitch,
  kWClav,
  kWLeftDown,
  kWLeftForward,
  kWLeftElbow,
  kWArmX,
  kWArmY,
  kWArmZ,
  kWElbow,
  kWHandX,
  kWHandZ,
  kWobbleCount
};

// All random numbers of one performance, drawn in a fixed order.
struct Performance {
  // Static variation of the final posture.
  double chest_yaw = 0;     // rad
  double pelvis_share = 0;  // added to the pelvis share of the twist
  double spine_bend = 0;    // rad
  double hips_drop = 0;     // cm
  double tiptoe = 0;        // rad
  double clavicle = 0;      // rad
  double swivel = 0;        // rad, elbow swivel about the shoulder-wrist line
  double head_yaw = 0, head_pitch = 0;
  double left_arm = 0;
  // Timing.
  int move_frames = 0, hold_frames = 0;  // added frames
  double body_exponent = 1, arm_exponent = 1;
  std::array<Wobble, kWobbleCount> wobble{};
};

Performance draw_performance(std::uint64_t seed, double scale) {
  Rng rng{seed};
  Performance p;
  p.chest_yaw = scale * 4 * kDeg * rng.symmetric();
  p.pelvis_share = scale * 0.05 * rng.symmetric();
  p.spine_bend = scale * 4 * kDeg * rng.symmetric();
  p.hips_drop = scale * 1.5 * rng.symmetric();
  p.tiptoe = scale * 3 * kDeg * rng.symmetric();
  p.clavicle = scale * 3 * kDeg * rng.symmetric();
  p.swivel = scale * 10 * kDeg * rng.symmetric();
  p.head_yaw = scale * 5 * kDeg * rng.symmetric();
  p.head_pitch = scale * 5 * kDeg * rng.symmetric();
  p.left_arm = scale * 6 * kDeg * rng.symmetric();
  p.move_frames = static_cast<int>(std::lround(scale * 3 * rng.symmetric()));
  p.hold_frames = static_cast<int>(std::lround(scale * 2 * rng.symmetric()));
  p.body_exponent = 1 + scale * 0.1 * rng.symmetric();
  p.arm_exponent = 1 + scale * 0.1 * rng.symmetric();
  p.body_exponent = std::clamp(p.body_exponent, 0.6, 1.6);
  p.arm_exponent = std::clamp(p.arm_exponent, 0.6, 1.6);
  const double amp[kWobbleCount] = {
      1.5 * kDeg, 1.0 * kDeg, 1.0 * kDeg, 0.5,        0.4,        0.5,  // pelvis, hips (cm)
      2.0 * kDeg, 2.0 * kDeg, 1.5 * kDeg, 3.0 * kDeg, 3.0 * kDeg,       // spine, neck
      2.0 * kDeg, 4.0 * kDeg, 4.0 * kDeg, 4.0 * kDeg,                   // clavicle, left arm
      3.0 * kDeg, 3.0 * kDeg, 3.0 * kDeg, 3.0 * kDeg, 4.0 * kDeg, 4.0 * kDeg};  // right arm
  for (int i = 0; i < kWobbleCount; ++i) p.wobble[i] = make_wobble(rng, scale * amp[i]);
  return p;
}

// ---------------------------------------------------------------------------------------------
// The final posture for a target.

struct RightArmPose {
  Quat upper, fore, hand;  // local rotations of RightArm, RightForeArm, RightHand
};

// Turning split: the chest turns by `chest` (rad); the feet by the part beyond what pelvis and
// spine twist can take (a smooth ramp: about 0 below 40 degrees, chest - 70 degrees far beyond).
double feet_turn(double chest) {
  const double twist = 70 * kDeg;
  return chest - twist * std::tanh(chest / twist);
}

struct Plan {
  BodyState start, final;
  RightArmPose arm_start, arm_final;
};

Vec3 global_position(const Skeleton& sk, const Vec3* lt, const Quat* lr, int joint,
                     std::vector<Vec3>& gp) {
  forward_kinematics(sk, lt, lr, gp.data());
  return gp[joint];
}

Plan plan_reach(const Skeleton& sk, double radius, double turn_deg, double height,
                const Performance& perf) {
  Plan plan;
  plan.start = standing_state();
  plan.arm_start = {kRightArmHanging, kRightElbowHanging, Quat::Identity()};

  const Vec3 target = reach_target(radius, turn_deg, height);
  const double turn = turn_deg * kDeg;
  const double low = std::pow(clamp01((90 - height) / 90), 1.5);  // 1 at the floor, 0 above 90
  const double high = smoothstep((height - 130) / 70);            // 0 below 130, 1 at 200

  BodyState& b = plan.final;
  b = plan.start;
  // Where the target sits relative to the chest's forward axis: a little right of it for low
  // targets, on the right side (the right shoulder toward it) for high ones.
  const double relative = (-20 - 55 * high) * kDeg;
  const double chest = turn - relative + perf.chest_yaw;
  const double feet = feet_turn(chest);
  const double pelvis_share = std::clamp(0.4 + perf.pelvis_share, 0.2, 0.6);
  b.pelvis_yaw = feet + pelvis_share * (chest - feet);
  b.spine_yaw = chest - b.pelvis_yaw;
  // Feet: rotated about the vertical axis through the start root by `feet`.
  for (int k = 0; k < 2; ++k) {
    b.feet[k].toe = rot_y(feet) * plan.start.feet[k].toe;
    b.feet[k].yaw = feet;
    b.feet[k].tiptoe = std::max(0.0, 35 * kDeg * high + perf.tiptoe * high);
  }
  // Tiptoe raises the ankles; the hips follow (legs stay slightly bent).
  const double heel_rise = -kToeOffset.y() * (std::cos(b.feet[0].tiptoe) - 1) +
                           kToeOffset.z() * std::sin(b.feet[0].tiptoe);
  const Vec3 toward = Vec3(std::sin(turn), 0, std::cos(turn));
  b.hips.y() = kHipsHeight + 0.9 * heel_rise - (40 * low + perf.hips_drop * (0.3 + low));
  b.hips += (-6 * low + 3 * high) * toward;  // sit back for low targets, shift in for high ones
  b.bend_axis = Vec3::UnitY().cross(toward).normalized();
  b.pelvis_bend = 45 * kDeg * low;
  b.spine_bend = 50 * kDeg * low + perf.spine_bend;
  b.clav_elevation = 30 * kDeg * high + perf.clavicle;
  b.clav_protraction = 12 * kDeg * (1 - high);
  b.neck_yaw = 0.5 * relative + perf.head_yaw;
  b.left_arm_down = (80 - 25 * high - 10 * low) * kDeg + perf.left_arm;
  b.left_arm_forward = 20 * kDeg * low;
  b.left_elbow = (15 + 20 * low) * kDeg;

  std::vector<Vec3> lt(sk.size()), gp(sk.size());
  std::vector<Quat> lr(sk.size(), Quat::Identity()), gr(sk.size());
  for (int j = 0; j < sk.size(); ++j) lt[j] = sk.joint(j).offset;
  lr[kRArm] = kRightArmHanging;
  lr[kRForeArm] = kRightElbowHanging;

  // Lean of the spine toward the target (more bend about bend_axis) when the shoulder is too
  // far: the smallest extra bend that brings it within 97% of the arm's length.
  const double reach = 0.97 * (kUpperArm + kForeArm);
  const double designed_bend = b.spine_bend;
  auto shoulder_distance = [&](double lean) {
    b.spine_bend = designed_bend + lean;
    build_body(sk, b, lt.data(), lr.data());
    return (global_position(sk, lt.data(), lr.data(), kRArm, gp) - target).norm();
  };
  if (shoulder_distance(0) > reach) {
    const double step = 2 * kDeg, max_lean = 80 * kDeg;
    double lo = 0, hi = -1;
    for (double a = step; a <= max_lean + 1e-12; a += step) {
      if (shoulder_distance(a) <= reach) {
        hi = a;
        break;
      }
      lo = a;
    }
    if (hi < 0)
      fail("reach_motion",
           "target (turn " + std::to_string(turn_deg) + " deg, height " + std::to_string(height) +
               " cm) is out of the body's reach",
           "keep turn in [-60, 240], height in [0, 200] and radius in [30, 45]");
    for (int it = 0; it < 40; ++it) {
      const double mid = 0.5 * (lo + hi);
      (shoulder_distance(mid) <= reach ? hi : lo) = mid;
    }
    shoulder_distance(hi);
  } else {
    shoulder_distance(0);
  }
  // Head: look toward the target (the trunk's bend already tilts it).
  b.neck_pitch = std::atan2(155 - height, radius + 10) - (b.pelvis_bend + b.spine_bend) * 0.8 +
                 perf.head_pitch;
  b.neck_pitch = std::clamp(b.neck_pitch, -40 * kDeg, 50 * kDeg);
  build_body(sk, b, lt.data(), lr.data());

  // Right arm: two-bone IK from the shoulder to the target, the elbow down, out and back.
  forward_kinematics(sk, lt.data(), lr.data(), gp.data(), gr.data());
  const Quat chest_r = gr[kSpine2];
  const Vec3 right = chest_r * Vec3(-1, 0, 0), forward = chest_r * Vec3::UnitZ();
  const Vec3 shoulder = gp[kRArm];
  const Vec3 u = (target - shoulder).normalized();
  Vec3 pole = -Vec3::UnitY() + 0.6 * right - 0.4 * forward;
  pole = axis_angle(perf.swivel, u) * pole;
  const TwoBone ik = two_bone(shoulder, target, kUpperArm, kForeArm, pole);
  auto arm_frame = [&ik](const Vec3& bone) {
    const Vec3 ex = -bone.normalized();
    const Vec3 ey = (ik.hinge - ik.hinge.dot(ex) * ex).normalized();
    return frame_quat(ex, ey, ex.cross(ey));
  };
  const Quat upper_g = arm_frame(ik.mid - shoulder);
  const Quat fore_g = arm_frame(ik.end - ik.mid);
  plan.arm_final.upper = gr[kRShoulder].conjugate() * upper_g;
  plan.arm_final.fore = upper_g.conjugate() * fore_g;
  plan.arm_final.hand = rot_z(-15 * kDeg * low);
  return plan;
}

}  // namespace

// ---------------------------------------------------------------------------------------------

std::string_view to_string(ReachLayout layout) {
  switch (layout) {
    case ReachLayout::scattered:
      return "scattered";
    case ReachLayout::grid:
      return "grid";
    case ReachLayout::random:
      return "random";
  }
  return "?";
}

std::optional<ReachLayout> parse_reach_layout(std::string_view text) {
  for (ReachLayout l : {ReachLayout::scattered, ReachLayout::grid, ReachLayout::random})
    if (text == to_string(l)) return l;
  return std::nullopt;
}

void ReachSettings::validate() const {
  auto bad = [](const std::string& field, double value, const std::string& allowed) {
    std::ostringstream v;
    v << value;
    fail("reach settings", field + " = " + v.str() + " is out of range", "allowed: " + allowed);
  };
  if (samples < 1 || samples > 1000) bad("samples", samples, "1..1000");
  if (!(noise_scale >= 0 && noise_scale <= 10)) bad("noise_scale", noise_scale, "[0, 10]");
  if (!(radius >= 30 && radius <= 45)) bad("radius", radius, "[30, 45] cm");
  if (!(turn_min >= -60 && turn_min <= 240)) bad("turn_min", turn_min, "[-60, 240] deg");
  if (!(turn_max >= -60 && turn_max <= 240)) bad("turn_max", turn_max, "[-60, 240] deg");
  if (!(turn_min < turn_max)) bad("turn_max", turn_max, "greater than turn_min");
  if (!(height_min >= 0 && height_min <= 200)) bad("height_min", height_min, "[0, 200] cm");
  if (!(height_max >= 0 && height_max <= 200)) bad("height_max", height_max, "[0, 200] cm");
  if (!(height_min < height_max)) bad("height_max", height_max, "greater than height_min");
  if (!(frame_time > 0 && frame_time <= 0.1)) bad("frame_time", frame_time, "(0, 0.1] s");
  if (base_frames < 10 || base_frames > 1000) bad("base_frames", base_frames, "10..1000");
  if (!(frames_per_cm >= 0 && frames_per_cm <= 10)) bad("frames_per_cm", frames_per_cm, "[0, 10]");
  if (hold_frames < 3 || hold_frames > 1000) bad("hold_frames", hold_frames, "3..1000");
  const bool name_ok = !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  });
  if (!name_ok)
    fail("reach settings", "name = '" + name + "' is not a plain file stem",
         "use letters, digits, '_' or '-'");
}

std::shared_ptr<const Skeleton> reach_skeleton() {
  static const std::shared_ptr<const Skeleton> skeleton = make_skeleton();
  return skeleton;
}

Vec3 reach_target(double radius, double turn_deg, double height_cm) {
  const double a = turn_deg * kDeg;
  return Vec3(radius * std::sin(a), height_cm, radius * std::cos(a));
}

Motion reach_motion(const ReachSettings& settings, double turn_deg, double height_cm,
                    std::optional<std::uint64_t> noise_seed) {
  settings.validate();
  if (!(turn_deg >= -60 && turn_deg <= 240 && height_cm >= 0 && height_cm <= 200))
    fail("reach_motion",
         "target (turn " + std::to_string(turn_deg) + " deg, height " + std::to_string(height_cm) +
             " cm) is outside the generator's range",
         "turn in [-60, 240] deg, height in [0, 200] cm");
  const std::shared_ptr<const Skeleton> skp = reach_skeleton();
  const Skeleton& sk = *skp;
  const Performance perf =
      noise_seed ? draw_performance(*noise_seed, settings.noise_scale) : Performance{};
  const Plan plan = plan_reach(sk, settings.radius, turn_deg, height_cm, perf);

  // Duration from the hand's travel.
  std::vector<Vec3> lt(sk.size()), gp(sk.size());
  std::vector<Quat> lr(sk.size(), Quat::Identity());
  for (int j = 0; j < sk.size(); ++j) lt[j] = sk.joint(j).offset;
  lr[kRArm] = plan.arm_start.upper;
  lr[kRForeArm] = plan.arm_start.fore;
  build_body(sk, plan.start, lt.data(), lr.data());
  const Vec3 hand_start = global_position(sk, lt.data(), lr.data(), kRHand, gp);
  const Vec3 target = reach_target(settings.radius, turn_deg, height_cm);
  // The hand's travel: the straight line to the target plus the arc the body's turn adds (the
  // chest's yaw times kTurnArm).
  const double chest_yaw = plan.final.pelvis_yaw + plan.final.spine_yaw;
  const double distance = (target - hand_start).norm() + kTurnArm * std::abs(chest_yaw);
  const int move = std::max(
      10, static_cast<int>(std::lround(settings.base_frames + settings.frames_per_cm * distance)) +
              perf.move_frames);
  const int hold = std::max(3, settings.hold_frames + perf.hold_frames);
  const int frames = move + 1 + hold;  // frame 0 is the start pose, frame `move` the arrival

  Motion m = Motion::rest(skp, frames, settings.frame_time);
  // Stepping turn of the feet: `pairs` steps of each foot, alternating (the leading foot first),
  // each turning the foot by feet / pairs about the start root's vertical axis, in [0.05, 0.95]
  // of the move.
  const double feet = plan.final.feet[0].yaw;
  const int pairs = std::max(1, static_cast<int>(std::ceil(std::abs(feet) / (80 * kDeg))));
  const double per_step = feet / pairs;
  const double step_width = 0.9 / (2 * pairs);
  const double lift_height = 4.0 * (1 - std::exp(-std::abs(per_step) / (15 * kDeg)));
  const int leading = feet >= 0 ? 0 : 1;  // turning left (toward +X): the left foot leads
  const auto& w = perf.wobble;
  for (int f = 0; f < frames; ++f) {
    const double u = std::min(1.0, static_cast<double>(f) / move);
    const double s_body = min_jerk(std::pow(u, perf.body_exponent));
    const double s_arm = min_jerk(std::pow(u, perf.arm_exponent));
    BodyState b = lerp(plan.start, plan.final, s_body);
    for (int k = 0; k < 2; ++k) {
      double turned = 0, lift = 0;
      for (int i = 0; i < pairs; ++i) {
        const int slot = 2 * i + (k == leading ? 0 : 1);
        const double us = (u - 0.05 - slot * step_width) / step_width;
        turned += per_step * min_jerk((us - 0.1) / 0.8);  // lifted first, set down last
        if (us > 0 && us < 1) lift = std::sin(pi * us);
      }
      b.feet[k].toe = rot_y(turned) * plan.start.feet[k].toe;
      b.feet[k].yaw = turned;
      b.feet[k].lift = lift_height * lift * lift;
    }
    // The pelvis follows the feet while they step (its twist over them is interpolated above).
    const double feet_mean = 0.5 * (b.feet[0].yaw + b.feet[1].yaw);
    const double twist_final = plan.final.pelvis_yaw - feet;
    b.pelvis_yaw = feet_mean + s_body * twist_final;
    b.spine_yaw = s_body * plan.final.spine_yaw;
    b.pelvis_yaw += w[kWPelvisYaw](u);
    b.pelvis_bend += w[kWPelvisPitch](u);
    b.pelvis_side += w[kWPelvisRoll](u);
    b.hips += Vec3(w[kWHipsX](u), w[kWHipsY](u), w[kWHipsZ](u));
    b.spine_yaw += w[kWSpineYaw](u);
    b.spine_bend += w[kWSpinePitch](u);
    b.spine_side += w[kWSpineRoll](u);
    b.neck_yaw += w[kWNeckYaw](u);
    b.neck_pitch += w[kWNeckPitch](u);
    b.clav_elevation += w[kWClav](u);
    b.left_arm_down += w[kWLeftDown](u);
    b.left_arm_forward += w[kWLeftForward](u);
    b.left_elbow += w[kWLeftElbow](u);

    Vec3* t = &m.translation(f, 0);
    Quat* r = &m.rotation(f, 0);
    build_body(sk, b, t, r);
    r[kRArm] = (slerp(plan.arm_start.upper, plan.arm_final.upper, s_arm) * rot_x(w[kWArmX](u)) *
                rot_y(w[kWArmY](u)) * rot_z(w[kWArmZ](u)))
                   .normalized();
    r[kRForeArm] = (slerp(plan.arm_start.fore, plan.arm_final.fore, s_arm) * rot_y(w[kWElbow](u)))
                       .normalized();
    r[kRHand] = (slerp(plan.arm_start.hand, plan.arm_final.hand, s_arm) * rot_x(w[kWHandX](u)) *
                 rot_z(w[kWHandZ](u)))
                    .normalized();
  }
  return m;
}

ReachControl end_effector_control(const Motion& motion, int joint, int frame) {
  if (motion.frames <= 0 || !motion.skeleton)
    fail("end_effector_control", "the motion has no frames");
  if (frame < 0) frame += motion.frames;
  if (frame < 0 || frame >= motion.frames)
    fail("end_effector_control", "frame " + std::to_string(frame) + " out of range [0, " +
                                     std::to_string(motion.frames) + ")");
  if (joint < 0 || joint >= motion.joints())
    fail("end_effector_control", "joint index " + std::to_string(joint) + " out of range");
  const Skeleton& sk = *motion.skeleton;
  const Vec3 up = up_vector(sk.up()), forward = forward_vector(sk.up());
  std::vector<Vec3> gp(sk.size());
  std::vector<Quat> gr(sk.size());
  forward_kinematics(sk, &motion.translation(0, 0), &motion.rotation(0, 0), gp.data(), gr.data());
  const Vec3 root0 = gp[0];
  const double heading0 = heading_angle(gr[0], up, forward);
  forward_kinematics(sk, &motion.translation(frame, 0), &motion.rotation(frame, 0), gp.data());
  Vec3 d = yaw_rotation(-heading0, up) * (gp[joint] - root0);
  d -= d.dot(up) * up;
  // Angle about up from forward, positive toward up x forward (+X for Y up, forward +Z).
  const Vec3 side = up.cross(forward);
  double angle = std::atan2(d.dot(side), d.dot(forward)) / kDeg;
  if (angle < -90) angle += 360;
  if (angle >= 270) angle -= 360;
  ReachControl c;
  c.turn_deg = angle;
  c.height = gp[joint].dot(up);
  return c;
}

ReachControl reach_achieved(const Motion& motion) {
  if (!motion.skeleton) fail("reach_achieved", "the motion has no skeleton");
  return end_effector_control(motion, motion.skeleton->index(std::string(reach_hand_joint)), -1);
}

Eigen::MatrixX2d reach_layout(const ReachSettings& settings) {
  settings.validate();
  const int n = settings.samples;
  Eigen::MatrixX2d unit;  // in [0, 1]^2
  Rng rng{settings.seed ^ 0x5EED1A7017ull};
  switch (settings.layout) {
    case ReachLayout::grid: {
      const int rows = std::max(1, static_cast<int>(std::lround(std::sqrt(n))));
      const int cols = std::max(1, static_cast<int>(std::lround(static_cast<double>(n) / rows)));
      unit.resize(rows * cols, 2);
      for (int r = 0; r < rows; ++r)
        for (int c = 0; c < cols; ++c) {
          unit(r * cols + c, 0) = cols == 1 ? 0.5 : static_cast<double>(c) / (cols - 1);
          unit(r * cols + c, 1) = rows == 1 ? 0.5 : static_cast<double>(r) / (rows - 1);
        }
      break;
    }
    case ReachLayout::random:
      unit.resize(n, 2);
      for (int i = 0; i < n; ++i) {
        unit(i, 0) = rng.uniform();
        unit(i, 1) = rng.uniform();
      }
      break;
    case ReachLayout::scattered: {
      unit.resize(n, 2);
      const double corners[4][2] = {{0, 0}, {1, 1}, {1, 0}, {0, 1}};
      const int fixed = n >= 4 ? 4 : 0;
      for (int i = 0; i < fixed; ++i) unit.row(i) << corners[i][0], corners[i][1];
      // Mitchell's best candidate: of 30 * n uniform candidates, the one farthest from the
      // points so far.
      for (int i = fixed; i < n; ++i) {
        double best = -1, bx = 0.5, by = 0.5;
        for (int k = 0; k < 30 * n; ++k) {
          const double x = rng.uniform(), y = rng.uniform();
          double nearest = 1e300;
          for (int j = 0; j < i; ++j)
            nearest = std::min(
                nearest, (unit(j, 0) - x) * (unit(j, 0) - x) + (unit(j, 1) - y) * (unit(j, 1) - y));
          if (nearest > best) {
            best = nearest;
            bx = x;
            by = y;
          }
        }
        unit.row(i) << bx, by;
      }
      break;
    }
  }
  Eigen::MatrixX2d c(unit.rows(), 2);
  for (Eigen::Index i = 0; i < unit.rows(); ++i) {
    c(i, 0) = settings.turn_min + unit(i, 0) * (settings.turn_max - settings.turn_min);
    c(i, 1) = settings.height_min + unit(i, 1) * (settings.height_max - settings.height_min);
  }
  return c;
}

std::uint64_t reach_clip_seed(std::uint64_t family_seed, int index) {
  Rng rng{family_seed * 0x2545F4914F6CDD1Dull + static_cast<std::uint64_t>(index) + 1};
  rng.next();
  return rng.next();
}

std::vector<ReachClip> reach_family_clips(const std::filesystem::path& dir,
                                          const ReachSettings& settings) {
  const Eigen::MatrixX2d c = reach_layout(settings);
  const int width = c.rows() > 100 ? 3 : 2;
  std::vector<ReachClip> clips;
  clips.reserve(static_cast<std::size_t>(c.rows()));
  for (int i = 0; i < c.rows(); ++i) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "_%0*d", width, i);
    ReachClip clip;
    clip.name = settings.name + buf;
    clip.file = dir / (clip.name + ".bvh");
    clip.turn_deg = c(i, 0);
    clip.height = c(i, 1);
    if (settings.noise) clip.noise_seed = reach_clip_seed(settings.seed, i);
    clips.push_back(std::move(clip));
  }
  return clips;
}

std::string reach_manifest_text(const ReachSettings& settings,
                                const std::vector<ReachClip>& clips) {
  std::ostringstream o;
  char buf[256];
  o << "# Procedural reaching family (gmi generate reach): the right hand reaches a target at\n";
  std::snprintf(buf, sizeof buf,
                "# %.1f cm from the start root's vertical axis; turn in [%.1f, %.1f] deg, height in"
                " [%.1f, %.1f] cm.\n",
                settings.radius, settings.turn_min, settings.turn_max, settings.height_min,
                settings.height_max);
  o << buf;
  o << "# layout = " << to_string(settings.layout) << ", seed = " << settings.seed
    << ", noise = " << (settings.noise ? "true" : "false")
    << ", noise_scale = " << settings.noise_scale << "\n\n";
  o << "name = \"" << settings.name << "\"\n";
  o << "up = \"Y\"\n";
  o << "mode = \"per-pose\"\n\n";
  o << "[control]\n";
  o << "axes = [\"turn\", \"height\"]\n";
  o << "units = [\"deg\", \"cm\"]\n";
  o << "extractor = \"end-effector\"\n";
  o << "joint = \"" << reach_hand_joint << "\"\n";
  o << "frame = -1\n\n";
  o << "[alignment]\n";
  o << "gait = false\n";
  for (const ReachClip& c : clips) {
    o << "\n[[clip]]\n";
    o << "name = \"" << c.name << "\"\n";
    o << "file = \"" << c.file.filename().string() << "\"\n";
    std::snprintf(buf, sizeof buf, "control = [%.6f, %.6f]\n", c.turn_deg, c.height);
    o << buf;
  }
  return o.str();
}

ReachFamily write_reach_family(const std::filesystem::path& dir, const ReachSettings& settings) {
  settings.validate();
  ReachFamily family;
  family.clips = reach_family_clips(dir, settings);
  for (ReachClip& c : family.clips) {
    const Motion m = reach_motion(settings, c.turn_deg, c.height, c.noise_seed);
    c.frames = m.frames;
    save_bvh(m, c.file);
  }
  family.manifest = dir / (settings.name + ".toml");
  write_file_atomic(family.manifest, reach_manifest_text(settings, family.clips));
  return family;
}

}  // namespace gmi::eval
