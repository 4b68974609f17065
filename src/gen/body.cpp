// The reaching body: skeleton, two-bone IK and the pose of a body state (body.hpp).

#include "body.hpp"

#include "gmi/motion/motion.hpp"

namespace gmi::gen::detail {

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

// Rotation whose columns are the images of the local axes.
Quat frame_quat(const Vec3& ex, const Vec3& ey, const Vec3& ez) {
  Mat3 m;
  m.col(0) = ex;
  m.col(1) = ey;
  m.col(2) = ez;
  return Quat(m).normalized();
}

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

Vec3 global_position(const Skeleton& sk, const Vec3* lt, const Quat* lr, int joint,
                     std::vector<Vec3>& gp) {
  forward_kinematics(sk, lt, lr, gp.data());
  return gp[joint];
}

}  // namespace gmi::gen::detail
