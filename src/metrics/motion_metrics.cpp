#include "gmi/metrics/motion_metrics.hpp"

#include <cmath>

#include "gmi/align/facing.hpp"
#include "gmi/core/error.hpp"

namespace gmi {

Motion resample_frames(const Motion& motion, int frames) {
  if (motion.frames < 1) fail("resample_frames", "the motion has no frames");
  if (frames < 1)
    fail("resample_frames", "needs at least 1 output frame, got " + std::to_string(frames));
  const double step = frames > 1 ? static_cast<double>(motion.frames - 1) / (frames - 1) : 0.0;
  Motion out = Motion::rest(motion.skeleton, frames, motion.frame_time * (frames > 1 ? step : 1.0));
  const auto J = static_cast<std::size_t>(motion.joints());
  for (int k = 0; k < frames; ++k)
    sample_pose(motion, k == frames - 1 ? motion.frames - 1 : k * step, &out.translations[k * J],
                &out.rotations[k * J]);
  return out;
}

namespace {

// Global positions of the body joints per frame, each frame's body-root floor position removed.
std::vector<Vec3> floor_relative_positions(const Motion& m, int body_root,
                                           const std::vector<int>& body) {
  const auto J = static_cast<std::size_t>(m.joints());
  const Vec3 up = up_vector(m.skeleton->up());
  std::vector<Vec3> g(J), out;
  out.reserve(static_cast<std::size_t>(m.frames) * body.size());
  for (int f = 0; f < m.frames; ++f) {
    forward_kinematics(*m.skeleton, &m.translations[f * J], &m.rotations[f * J], g.data());
    const Vec3 root = g[static_cast<std::size_t>(body_root)];
    const Vec3 floor = root - root.dot(up) * up;
    for (int j : body) out.push_back(g[static_cast<std::size_t>(j)] - floor);
  }
  return out;
}

// Per body joint and captured frame, |synthesized - captured| of pose_error's positions.
std::vector<double> joint_distances(const Motion& synthesized, const Motion& captured,
                                    int body_root, const PoseErrorSettings& settings) {
  if (synthesized.frames < 1 || captured.frames < 1)
    fail("pose_error", "both motions need at least one frame");
  const Motion c = align::canonicalize_window(captured, body_root, settings.gait_strides);
  const Motion s = resample_frames(
      align::canonicalize_window(synthesized, body_root, settings.gait_strides), captured.frames);
  const std::vector<int> body = body_joints(*captured.skeleton, body_root);
  const auto ps = floor_relative_positions(s, body_root, body);
  const auto pc = floor_relative_positions(c, body_root, body);
  std::vector<double> d(pc.size());
  for (std::size_t k = 0; k < pc.size(); ++k) d[k] = (ps[k] - pc[k]).norm();
  return d;
}

}  // namespace

double pose_error(const Motion& synthesized, const Motion& captured, int body_root,
                  const PoseErrorSettings& settings) {
  const std::vector<double> d = joint_distances(synthesized, captured, body_root, settings);
  double sum = 0;
  for (double v : d) sum += v;
  return sum / static_cast<double>(d.size());
}

std::vector<double> pose_errors(const Motion& synthesized, const Motion& captured, int body_root,
                                const PoseErrorSettings& settings) {
  const std::vector<double> d = joint_distances(synthesized, captured, body_root, settings);
  const std::size_t B = d.size() / static_cast<std::size_t>(captured.frames);
  std::vector<double> out(static_cast<std::size_t>(captured.frames), 0.0);
  for (std::size_t k = 0; k < d.size(); ++k) out[k / B] += d[k];
  for (double& v : out) v /= static_cast<double>(B);
  return out;
}

double displacement_error(const Motion& motion, const Eigen::Vector2d& target, int body_root,
                          int gait_strides) {
  if (motion.frames < 1) fail("displacement_error", "the motion has no frames");
  return (align::window_displacement(motion, body_root, gait_strides) - target).norm();
}

std::vector<double> joint_accelerations(const Motion& motion, int body_root) {
  std::vector<double> out;
  if (motion.frames < 3) return out;
  const std::vector<int> body = body_joints(*motion.skeleton, body_root);
  const auto J = static_cast<std::size_t>(motion.joints());
  std::vector<Vec3> g(J);
  std::vector<Vec3> p(static_cast<std::size_t>(motion.frames) * body.size());
  for (int f = 0; f < motion.frames; ++f) {
    forward_kinematics(*motion.skeleton, &motion.translations[f * J], &motion.rotations[f * J],
                       g.data());
    for (std::size_t k = 0; k < body.size(); ++k)
      p[f * body.size() + k] = g[static_cast<std::size_t>(body[k])];
  }
  const std::size_t B = body.size();
  out.reserve(static_cast<std::size_t>(motion.frames - 2) * B);
  for (int f = 1; f + 1 < motion.frames; ++f)
    for (std::size_t k = 0; k < B; ++k)
      out.push_back((p[(f + 1) * B + k] - 2 * p[f * B + k] + p[(f - 1) * B + k]).norm());
  return out;
}

double jitter(const Motion& motion, int body_root) {
  if (motion.frames < 3) return 0;
  double sum = 0;
  for (const double a : joint_accelerations(motion, body_root)) sum += a;
  return sum / (static_cast<double>(motion.frames - 2) *
                static_cast<double>(body_joints(*motion.skeleton, body_root).size()));
}

}  // namespace gmi
