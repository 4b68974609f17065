// The end-effector measurement of a reach (reach.hpp): turning angle and height of a joint.

#include <cmath>
#include <string>
#include <vector>

#include "body.hpp"
#include "gmi/core/error.hpp"
#include "gmi/gen/reach.hpp"

namespace gmi::gen {
using detail::kDeg;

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

}  // namespace gmi::gen
