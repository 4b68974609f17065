// Motion planning of one reach: the final posture for a target (plan.hpp).

#include "plan.hpp"

#include "gmi/core/error.hpp"
#include "gmi/gen/reach.hpp"
#include "gmi/motion/motion.hpp"

namespace gmi::gen::detail {
namespace {

// Turning split: the chest turns by `chest` (rad); the feet by the part beyond what pelvis and
// spine twist can take (a smooth ramp: about 0 below 40 degrees, chest - 70 degrees far beyond).
double feet_turn(double chest) {
  const double twist = 70 * kDeg;
  return chest - twist * std::tanh(chest / twist);
}

// The final posture's turn, bend, tiptoe, hips and free arm for the target (the lean and the
// head come after): `low` 1 at the floor, 0 above 90 cm; `high` 0 below 130 cm, 1 at 200.
void final_posture(BodyState& b, const BodyState& start, double turn, double low, double high,
                   const Performance& perf) {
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
    b.feet[k].toe = rot_y(feet) * start.feet[k].toe;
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
}

// Lean of the spine toward the target (more bend about bend_axis) when the shoulder is too far:
// the smallest extra bend that brings it within 97% of the arm's length. Leaves lt, lr built for
// the leaning body.
void lean_toward(const Skeleton& sk, BodyState& b, const Vec3& target, std::vector<Vec3>& lt,
                 std::vector<Quat>& lr, std::vector<Vec3>& gp, double turn_deg, double height) {
  const double reach = 0.97 * (kUpperArm + kForeArm);
  const double designed_bend = b.spine_bend;
  auto shoulder_distance = [&](double lean) {
    b.spine_bend = designed_bend + lean;
    build_body(sk, b, lt.data(), lr.data());
    return (global_position(sk, lt.data(), lr.data(), kRArm, gp) - target).norm();
  };
  if (shoulder_distance(0) <= reach) {
    shoulder_distance(0);
    return;
  }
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
         "target (turn " + shortest(turn_deg) + " deg, height " + shortest(height) +
             " cm) is out of the body's reach",
         "keep turn in [-60, 240], height in [0, 200] and radius in [30, 45]");
  for (int it = 0; it < 40; ++it) {
    const double mid = 0.5 * (lo + hi);
    (shoulder_distance(mid) <= reach ? hi : lo) = mid;
  }
  shoulder_distance(hi);
}

// Right arm: two-bone IK from the shoulder to the target, the elbow down, out and back.
RightArmPose reaching_arm(const Skeleton& sk, const std::vector<Vec3>& lt, const std::vector<Quat>& lr,
                     const Vec3& target, double low, const Performance& perf) {
  std::vector<Vec3> gp(sk.size());
  std::vector<Quat> gr(sk.size());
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
  RightArmPose arm;
  arm.upper = gr[kRShoulder].conjugate() * upper_g;
  arm.fore = upper_g.conjugate() * fore_g;
  arm.hand = rot_z(-15 * kDeg * low);
  return arm;
}

}  // namespace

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
  final_posture(b, plan.start, turn, low, high, perf);

  std::vector<Vec3> lt(sk.size()), gp(sk.size());
  std::vector<Quat> lr(sk.size(), Quat::Identity());
  for (int j = 0; j < sk.size(); ++j) lt[j] = sk.joint(j).offset;
  lr[kRArm] = kRightArmHanging;
  lr[kRForeArm] = kRightElbowHanging;
  lean_toward(sk, b, target, lt, lr, gp, turn_deg, height);
  // Head: look toward the target (the trunk's bend already tilts it).
  b.neck_pitch = std::atan2(155 - height, radius + 10) - (b.pelvis_bend + b.spine_bend) * 0.8 +
                 perf.head_pitch;
  b.neck_pitch = std::clamp(b.neck_pitch, -40 * kDeg, 50 * kDeg);
  build_body(sk, b, lt.data(), lr.data());
  plan.arm_final = reaching_arm(sk, lt, lr, target, low, perf);
  return plan;
}

}  // namespace gmi::gen::detail
