#include "gmi/motion/motion.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "gmi/core/error.hpp"
#include "gmi/core/limits.hpp"

namespace gmi {

void check_motion_size(const std::string& where, double frames, int joints) {
  const double poses = frames * std::max(joints, 1);
  if (!(frames <= static_cast<double>(limits::kMaxFrames)) ||
      !(poses <= static_cast<double>(limits::kMaxJointFrames))) {
    std::ostringstream what;
    what.precision(6);
    what << frames << " frames of " << joints << " joints";
    fail(where, what.str() + " is more than gmi holds in memory",
         "at most " + std::to_string(limits::kMaxJointFrames) + " joint poses (frames x joints)" +
             " and " + std::to_string(limits::kMaxFrames) + " frames");
  }
}

Motion Motion::rest(std::shared_ptr<const Skeleton> skeleton, int frames, double frame_time) {
  if (!skeleton) fail("Motion::rest", "no skeleton");
  if (frames < 0) fail("Motion::rest", "frames = " + std::to_string(frames), "frames >= 0");
  check_motion_size("Motion::rest", frames, skeleton->size());
  if (!(frame_time > 0) || !std::isfinite(frame_time))
    fail("Motion::rest", "frame_time = " + std::to_string(frame_time),
         "a positive number of seconds");
  Motion m;
  m.skeleton = std::move(skeleton);
  m.frame_time = frame_time;
  m.frames = frames;
  const int j = m.joints();
  m.translations.resize(static_cast<std::size_t>(frames) * j);
  m.rotations.resize(static_cast<std::size_t>(frames) * j, Quat::Identity());
  for (int f = 0; f < frames; ++f)
    for (int k = 0; k < j; ++k) m.translation(f, k) = m.skeleton->joint(k).offset;
  return m;
}

void forward_kinematics(const Skeleton& skeleton, const Vec3* local_t, const Quat* local_r,
                        Vec3* global_p, Quat* global_r) {
  const int n = skeleton.size();
  // Parents' global rotations are needed even when the caller does not want them: keep a
  // per-thread buffer that only grows.
  thread_local std::vector<Quat> scratch;
  Quat* g = global_r;
  if (!g) {
    if (scratch.size() < static_cast<std::size_t>(n)) scratch.resize(static_cast<std::size_t>(n));
    g = scratch.data();
  }
  for (int j = 0; j < n; ++j) {
    const int p = skeleton.parent(j);
    if (p < 0) {
      global_p[j] = local_t[j];
      g[j] = local_r[j];
    } else {
      global_p[j] = global_p[p] + g[p] * local_t[j];
      g[j] = g[p] * local_r[j];
    }
  }
}

Eigen::MatrixXd joint_positions(const Motion& motion) {
  const int n = motion.joints();
  Eigen::MatrixXd out(motion.frames, 3 * n);
  std::vector<Vec3> p(static_cast<std::size_t>(n));
  for (int f = 0; f < motion.frames; ++f) {
    forward_kinematics(*motion.skeleton, &motion.translation(f, 0), &motion.rotation(f, 0),
                       p.data());
    for (int j = 0; j < n; ++j)
      out.block<1, 3>(f, 3 * j) = p[static_cast<std::size_t>(j)].transpose();
  }
  return out;
}

Eigen::MatrixX3d joint_positions(const Motion& motion, int frame) {
  if (frame < 0 || frame >= motion.frames)
    fail("joint_positions", "frame " + std::to_string(frame),
         "0 <= frame < " + std::to_string(motion.frames));
  const int n = motion.joints();
  std::vector<Vec3> p(static_cast<std::size_t>(n));
  forward_kinematics(*motion.skeleton, &motion.translation(frame, 0), &motion.rotation(frame, 0),
                     p.data());
  Eigen::MatrixX3d out(n, 3);
  for (int j = 0; j < n; ++j) out.row(j) = p[static_cast<std::size_t>(j)].transpose();
  return out;
}

Motion slice(const Motion& motion, int first, int last) {
  if (first < 0 || last > motion.frames || first >= last)
    fail("slice", "frames [" + std::to_string(first) + ", " + std::to_string(last) + ")",
         "0 <= first < last <= " + std::to_string(motion.frames));
  Motion m;
  m.skeleton = motion.skeleton;
  m.frame_time = motion.frame_time;
  m.frames = last - first;
  const std::size_t j = static_cast<std::size_t>(motion.joints());
  m.translations.assign(motion.translations.begin() + static_cast<std::ptrdiff_t>(first * j),
                        motion.translations.begin() + static_cast<std::ptrdiff_t>(last * j));
  m.rotations.assign(motion.rotations.begin() + static_cast<std::ptrdiff_t>(first * j),
                     motion.rotations.begin() + static_cast<std::ptrdiff_t>(last * j));
  return m;
}

void sample_pose(const Motion& motion, double t, Vec3* local_t, Quat* local_r) {
  if (motion.frames <= 0) fail("sample_pose", "motion has no frames");
  const int n = motion.joints();
  const double last = motion.frames - 1;
  t = std::isnan(t) ? 0.0 : std::min(std::max(t, 0.0), last);
  const int f0 = static_cast<int>(std::floor(t));
  const double u = t - f0;
  if (u == 0.0 || f0 >= motion.frames - 1) {
    for (int j = 0; j < n; ++j) {
      local_t[j] = motion.translation(f0, j);
      local_r[j] = motion.rotation(f0, j);
    }
    return;
  }
  for (int j = 0; j < n; ++j) {
    local_t[j] = (1.0 - u) * motion.translation(f0, j) + u * motion.translation(f0 + 1, j);
    local_r[j] = slerp(motion.rotation(f0, j), motion.rotation(f0 + 1, j), u);
  }
}

Motion resample(const Motion& motion, double new_frame_time) {
  if (!(new_frame_time >= limits::kMinFrameTime && new_frame_time <= limits::kMaxFrameTime))
    fail("resample", "new frame time " + shortest(new_frame_time) + " s",
         "a positive number of seconds, 0.00001 to 60 (100000 fps to one frame a minute)");
  if (motion.frames <= 0) fail("resample", "motion has no frames");
  const double ratio = motion.frame_time / new_frame_time;
  // Checked as a double first: a huge ratio would overflow the integer conversion.
  const double wanted = std::round((motion.frames - 1) * ratio) + 1;
  check_motion_size("resample", wanted, motion.joints());
  const long frames = std::lround(wanted);
  Motion m;
  m.skeleton = motion.skeleton;
  m.frame_time = new_frame_time;
  m.frames = static_cast<int>(frames);
  const int n = motion.joints();
  m.translations.resize(static_cast<std::size_t>(m.frames) * n);
  m.rotations.resize(static_cast<std::size_t>(m.frames) * n);
  for (int f = 0; f < m.frames; ++f)
    sample_pose(motion, f / ratio, &m.translation(f, 0), &m.rotation(f, 0));
  return m;
}

}  // namespace gmi
