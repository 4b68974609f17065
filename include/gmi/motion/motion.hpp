#pragma once
// Motion: a skeleton's local joint transforms over time, and forward kinematics.
// Storage is frame-major: the value for frame f, joint j is at index f * joints + j.

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "gmi/math/rotation.hpp"
#include "gmi/motion/skeleton.hpp"

namespace gmi {

struct Motion {
  std::shared_ptr<const Skeleton> skeleton;
  double frame_time = 1.0 / 30.0;  // seconds per frame
  int frames = 0;
  // Local translation of every joint (its offset when it has no position channels), file units.
  std::vector<Vec3> translations;  // frames * joints
  // Local rotation of every joint (identity when it has no rotation channels), unit quaternions.
  std::vector<Quat> rotations;  // frames * joints

  int joints() const { return skeleton ? skeleton->size() : 0; }
  double fps() const { return 1.0 / frame_time; }
  Vec3& translation(int f, int j) {
    return translations[static_cast<std::size_t>(f) * joints() + j];
  }
  const Vec3& translation(int f, int j) const {
    return translations[static_cast<std::size_t>(f) * joints() + j];
  }
  Quat& rotation(int f, int j) { return rotations[static_cast<std::size_t>(f) * joints() + j]; }
  const Quat& rotation(int f, int j) const {
    return rotations[static_cast<std::size_t>(f) * joints() + j];
  }
  // A motion of `frames` frames in the rest pose (offsets, identity rotations).
  static Motion rest(std::shared_ptr<const Skeleton> skeleton, int frames, double frame_time);
};

// Throws gmi::Error (naming `where`) when a motion of `frames` x `joints` poses would exceed
// limits::kMaxFrames or limits::kMaxJointFrames; `frames` is a double so that a size computed from
// user numbers is checked before it is converted (NaN is refused too).
void check_motion_size(const std::string& where, double frames, int joints);

// Forward kinematics of one frame. Inputs: `local_t`, `local_r` of skeleton.size() entries.
// Outputs: global positions (and rotations, when global_r is not null) of every joint, same size.
// global = parent_global * (translate(local_t) * rotate(local_r)). Allocates nothing when
// global_r is given; without it a per-thread scratch buffer is grown on the first call for a
// skeleton of that size, and never again.
void forward_kinematics(const Skeleton& skeleton, const Vec3* local_t, const Quat* local_r,
                        Vec3* global_p, Quat* global_r = nullptr);

// Global joint positions of every frame: frames x (3 * joints), row f = [x0 y0 z0 x1 y1 z1 ...].
Eigen::MatrixXd joint_positions(const Motion& motion);
// Global positions of one frame, joints x 3.
Eigen::MatrixX3d joint_positions(const Motion& motion, int frame);

// Frames [first, last) of a motion (0 <= first < last <= frames, else gmi::Error). Shares the
// skeleton.
Motion slice(const Motion& motion, int first, int last);
// The pose at fractional frame `t` in [0, frames-1]: translations lerped, rotations slerped
// between floor(t) and ceil(t). Exact at integer t; t outside the range (or NaN) is clamped to
// the nearest end. Writes joints() entries to each output. Throws gmi::Error for 0 frames.
void sample_pose(const Motion& motion, double t, Vec3* local_t, Quat* local_r);
// Resamples to a new frame time (slerp), keeping the duration: frames' = round((frames-1) *
// old/new) + 1; output frame k is the pose at source frame k * new/old (clamped, so when rounding
// up the last frame holds the source's last pose). Throws gmi::Error for new_frame_time <= 0, 0
// frames, or a result larger than check_motion_size allows (e.g. --fps 1e7).
Motion resample(const Motion& motion, double new_frame_time);

}  // namespace gmi
