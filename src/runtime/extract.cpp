#include "gmi/runtime/extract.hpp"

#include <cmath>
#include <numbers>

#include "gmi/align/contacts.hpp"
#include "gmi/align/facing.hpp"
#include "gmi/align/root.hpp"
#include "gmi/core/error.hpp"

namespace gmi {

Eigen::VectorXd extract_control(const Motion& motion, const ExtractorSettings& settings,
                                int body_root, const std::string& name) {
  const int gait_strides = settings.gait_strides;
  const Skeleton& sk = *motion.skeleton;
  const Vec3 up = up_vector(sk.up());
  if (motion.frames < 1) fail(name, "motion has no frames");
  if (settings.kind == ExtractorKind::RootDisplacement)
    return align::window_displacement(motion, body_root, gait_strides);
  const auto states = align::root_states(motion, body_root);
  const double h0 = states(0, 3);
  // The control frame: forward axis turned by the window's heading, left = up x forward.
  const double frame_heading =
      gait_strides > 0 ? align::window_heading(motion, body_root, gait_strides) : h0;
  const Vec3 fwd = yaw_rotation(frame_heading, up) * forward_vector(sk.up());
  const Vec3 left = up.cross(fwd);
  auto floor3 = [&](int f) {
    // Floor coordinates back to 3D: (x, z) for Y-up, (x, y) for Z-up.
    return sk.up() == UpAxis::Y ? Vec3(states(f, 0), 0, states(f, 1))
                                : Vec3(states(f, 0), states(f, 1), 0);
  };
  Eigen::VectorXd out(settings.dimension());
  switch (settings.kind) {
    case ExtractorKind::Explicit:
      fail(name, "the explicit extractor measures nothing",
           "set [control] extractor to measure achieved parameters");
    case ExtractorKind::EndEffector: {
      auto j = sk.find(settings.joint);
      if (!j) fail(name, "end-effector joint '" + settings.joint + "' is not in the skeleton");
      int f = settings.frame < 0 ? motion.frames + settings.frame : settings.frame;
      if (f < 0 || f >= motion.frames)
        fail(name, "end-effector frame " + std::to_string(settings.frame) + " is outside the " +
                       std::to_string(motion.frames) + " frames");
      Eigen::MatrixX3d p = joint_positions(motion, f);
      Eigen::MatrixX3d p0 = joint_positions(motion, 0);
      Vec3 d = p.row(*j).transpose() - p0.row(body_root).transpose();
      double angle = std::atan2(d.dot(left), d.dot(fwd)) * 180.0 / std::numbers::pi;
      if (angle < -90) angle += 360;
      out << angle, p.row(*j).dot(up);
      return out;
    }
    case ExtractorKind::RootDisplacement:  // returned above (align::window_displacement)
      break;
    case ExtractorKind::HeadingChange:
      out << (states(motion.frames - 1, 3) - h0) * 180.0 / std::numbers::pi;
      return out;
    case ExtractorKind::Footprints: {
      // Where each foot lands in the window's last stride (the second of a two-stride window):
      // its first contact run starting later than a quarter stride into that stride (so not the
      // segment foot's touchdown that starts the stride), else the last frame (the window ends
      // on the segment foot's touchdown, whose run has not started in time to be detected).
      const auto feet = align::guess_feet(sk);
      if (!feet)
        fail(name, "the footprints extractor cannot name the feet of this skeleton",
             "name the foot joints like LeftFoot / RightFoot or Foot_L / Foot_R");
      if (gait_strides < 1)
        fail(name, "the footprints extractor needs gait windows", "set [alignment] gait = true");
      const double last = motion.frames - 1;
      const double stride = last / gait_strides;
      const double from = last - 0.75 * stride;
      const Eigen::MatrixXd p = joint_positions(motion);
      int k = 0;
      for (int foot : {feet->left, feet->right}) {
        int frame = motion.frames - 1;
        for (const auto& run : align::detect_contacts(motion, foot))
          if (run.start > from && run.start < frame) frame = run.start;
        const Vec3 q = p.block<1, 3>(frame, 3 * foot).transpose();
        const Vec3 d = (q - q.dot(up) * up) - floor3(0);
        out[k++] = d.dot(fwd);
        out[k++] = d.dot(left);
      }
      return out;
    }
    case ExtractorKind::MeanSpeed: {
      double length = 0;
      for (int f = 1; f < motion.frames; ++f) length += (floor3(f) - floor3(f - 1)).norm();
      double duration = std::max(1, motion.frames - 1) * motion.frame_time;
      out << length / duration;
      return out;
    }
  }
  return out;
}

std::optional<Vec3> effector_position(const Motion& motion, const ExtractorSettings& settings) {
  if (settings.kind != ExtractorKind::EndEffector || !motion.skeleton) return std::nullopt;
  const auto j = motion.skeleton->find(settings.joint);
  const int f = settings.frame < 0 ? motion.frames + settings.frame : settings.frame;
  if (!j || f < 0 || f >= motion.frames) return std::nullopt;
  return Vec3(joint_positions(motion, f).row(*j).transpose());
}

std::optional<Vec3> control_target(const Motion& motion, const ExtractorSettings& settings,
                                   int body_root, const Eigen::VectorXd& control) {
  const bool reach = settings.kind == ExtractorKind::EndEffector;
  if (!(reach || settings.kind == ExtractorKind::RootDisplacement) || motion.frames < 1 ||
      control.size() != 2)
    return std::nullopt;
  const Skeleton& sk = *motion.skeleton;
  const Vec3 up = up_vector(sk.up());
  const auto states = align::root_states(motion, body_root);
  const double heading = settings.gait_strides > 0
                             ? align::window_heading(motion, body_root, settings.gait_strides)
                             : states(0, 3);
  const Vec3 fwd = yaw_rotation(heading, up) * forward_vector(sk.up());
  const Vec3 left = up.cross(fwd);
  const Vec3 root0 = joint_positions(motion, 0).row(body_root).transpose();
  const Vec3 floor0 = root0 - root0.dot(up) * up;
  if (!reach) return floor0 + control[0] * fwd + control[1] * left;
  const std::optional<Vec3> hand = effector_position(motion, settings);
  if (!hand) return std::nullopt;
  const Vec3 d = *hand - root0;
  const double r = (d - d.dot(up) * up).norm();
  const double t = control[0] * std::numbers::pi / 180.0;
  return floor0 + r * (std::cos(t) * fwd + std::sin(t) * left) + control[1] * up;
}

}  // namespace gmi
