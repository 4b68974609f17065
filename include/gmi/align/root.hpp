#pragma once
// Root canonicalization (docs/method.md 2): the "body root" joint, its global transform per frame
// split into a heading (rotation about the up axis, unwrapped over time) and a tilt, the four
// root-state variables (floor position, height, heading) and the rigid floor transforms that move a
// clip to the floor origin with zero heading and back to a chosen start position and heading.
//
// Conventions. Floor coordinates are (x, z) for a Y-up skeleton and (x, y) for a Z-up one, in file
// units; height is the up coordinate. Heading is in radians, positive counter-clockwise seen from
// above (right-handed about the up axis). gmi choice: the heading of a rotation R is the angle of
// its twist about the up axis in the swing-twist decomposition R = yaw(heading) * tilt, where tilt
// is a rotation about a horizontal axis. It depends on no "forward" axis of the joint (Bandai's
// Hips has its local X along the spine, so a forward-axis projection would be ill-defined) and is
// singular only for a body root turned upside down (tilt of 180 degrees).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "gmi/math/rotation.hpp"
#include "gmi/motion/motion.hpp"

namespace gmi::align {

// Index of the body root: the first joint in hierarchy order whose local translation or rotation
// varies over the clip (by more than `tolerance`, file units for translations and quaternion
// components for rotations). Bandai files: `Hips` (their ROOT `joint_Root` is static); a file whose
// ROOT moves: the ROOT. A clip where nothing moves (or of one frame) gives joint 0.
int body_root(const Motion& motion, double tolerance = 1e-6);

// The body: `body_root` and every joint below it, in hierarchy order (what pose errors and the
// per-pose kernel measure; joints above the body root, such as Bandai's static joint_Root, are not
// the body).
std::vector<int> body_joints(const Skeleton& skeleton, int body_root);

// Global transform of one joint at one frame.
struct RootTransform {
  Vec3 position{0, 0, 0};
  Quat rotation = Quat::Identity();
};
// Global transform of joint `joint` at every frame (frames entries). Costs forward kinematics of
// the chain from the ROOT to `joint` only.
std::vector<RootTransform> global_transforms(const Motion& motion, int joint);

// Swing-twist split about `up`: heading (radians, in (-pi, pi]) and tilt with q = yaw(heading) *
// tilt.
double heading_of(const Quat& q, const Vec3& up);
Quat tilt_of(const Quat& q, const Vec3& up);

// The four root variables of one frame [3.4].
struct RootState {
  Eigen::Vector2d floor{0, 0};  // floor position: (x, z) for Y-up, (x, y) for Z-up; file units
  double height = 0;            // up coordinate, file units
  double heading = 0;           // radians, unwrapped over time (continuous, may leave (-pi, pi])
};

// Root states of the body root `joint` (default: body_root(motion)) at every frame: frames x 4
// matrix, row f = [floor0, floor1, height, heading]. The heading is unwrapped over the clip,
// starting in (-pi, pi] at frame 0.
Eigen::MatrixX4d root_states(const Motion& motion, int joint);
Eigen::MatrixX4d root_states(const Motion& motion);
RootState root_state(const Eigen::MatrixX4d& states, int frame);
// Tilt (rotation left after removing the heading) of the body root at every frame.
std::vector<Quat> root_tilts(const Motion& motion, int joint);
std::vector<Quat> root_tilts(const Motion& motion);

// Sets the body root `joint`'s GLOBAL transform at one frame from a root state and a tilt:
// position = floor + height * up, rotation = yaw(heading) * tilt. The joint's local transform is
// solved against its ancestors' global transform at that frame. This is how a synthesized pose gets
// its kriged root variables back. Precondition: 0 <= frame < motion.frames.
void set_root_state(Motion& motion, int frame, int joint, const RootState& state, const Quat& tilt);

// A rigid motion of the floor: rotate by `heading` (radians) about the up axis through the origin,
// then translate by `floor` (floor coordinates as in RootState).
struct FloorPlacement {
  Eigen::Vector2d floor{0, 0};
  double heading = 0;
};
// The body root's floor position and heading at frame `frame` (default 0): the placement that
// canonicalize() undoes.
FloorPlacement placement_at(const Motion& motion, int joint, int frame = 0);
// Applies a floor placement to the whole clip. With `joint` = 0 (the default) the ROOT joint's
// (joint 0's) local translation and rotation are premultiplied, so every joint moves rigidly.
// With `joint` the body root, its ancestors (the static joints above the body, such as the Bandai
// clips' joint_Root) keep their local transforms exactly, and every other joint hanging from
// them (the body root among them) has its global transform premultiplied instead, solved into its
// local one against the ancestors' global transform at that frame: the body moves, the joints
// above it stay as the file has them. Note: a BVH written from the result holds the change only
// where the moved joints have position and rotation channels (every BVH the project reads has a
// 6-channel body root).
Motion apply_placement(const Motion& motion, const FloorPlacement& placement, int joint = 0);
// The clip moved so that the body root `joint` (default body_root(motion)) starts over the floor
// origin with zero heading; its frame-0 height is kept. The joints above it are left as they are
// (apply_placement with the body root).
Motion canonicalize(const Motion& motion, int joint);
Motion canonicalize(const Motion& motion);
// The inverse placement for output: a canonical motion put at a start floor position and heading,
// the joints above the body root `joint` left as they are. Same as apply_placement; named for the
// use.
inline Motion place(const Motion& canonical, const FloorPlacement& start, int joint = 0) {
  return apply_placement(canonical, start, joint);
}

}  // namespace gmi::align
