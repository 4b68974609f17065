#pragma once
// Procedural carrying family (the paper's Fig. 11): the reaching family's body (reach.hpp: the
// 22-joint humanoid, its legs, trunk and two-bone IK) picks an object up with both hands at
// (pick turn, pick height) and puts it down at (put turn, put height): a 4D control with a known
// ground truth. The object's centre is at horizontal distance `radius` from the vertical axis
// through the start root, at angle `turn` about +Y from +Z (positive toward +X) and `height` above
// the floor (reach_target); the hands (the wrist joints LeftHand, RightHand) hold it at
// +-width / 2 along the horizontal axis perpendicular to that direction (the left hand on the
// character's left when it faces the object).
//
// Motion (gmi choices): from the standing pose, a minimum-jerk approach to the pick posture over
// `move_frames`, both arms blended from hanging to their grips; a grip hold of `hold_frames`; the
// transport, minimum-jerk over `move_frames`, the object's centre moving from pick to put (turn,
// height lerped) with both arms solved by two-bone IK on it at every frame (the lerped posture
// may leave a grip up to about a centimetre out of an arm's reach mid-transport; the arm is then
// stretched toward it); a final hold of `hold_frames` at the put. Every clip has this one timeline (no timing noise), so the pick and
// the put are at the same frames in all of them; but DTW on the pose distance alone (max_run = 1)
// left the samples' picks 6.4 frames on average, 20 at most, off the reference's pick on the
// aligned timeline (40 clips, seed 1). The manifest therefore gives every clip keyframes =
// [pick frame, put frame], which the alignment maps onto the reference's exactly
// (CarrySettings::keyframes; docs/method.md 4).
// The body posture for an object at (turn, height) is the reach planner's with the object in
// front of the chest: chest turned to the object (the feet stepping by the part beyond ~70 deg
// of pelvis and spine twist), hips lowered and trunk bent for low objects, a lean toward the object
// when a shoulder would be out of reach. Noise (seeded, reach's Performance): static posture
// variation, the progress curves' exponents, trunk wobble during the moves; the arms are solved
// after it, so the hands
// are exactly on the grips at the pick and put frames.

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "gmi/motion/motion.hpp"

namespace gmi::gen {

struct CarrySettings {
  int samples = 40;  // clips, 7..1000 (the 16 corners of the box first, then maximin points)
  std::uint64_t seed = 1;
  bool noise = true;
  double noise_scale = 1.0;  // >= 0
  double radius = 40.0;      // cm, object centre from the start root's vertical axis, [30, 50]
  double width = 30.0;       // cm, distance between the hands, [20, 40]
  double turn_min = -90, turn_max = 90;      // deg, pick and put, within [-120, 120]
  double height_min = 30, height_max = 150;  // cm, pick and put, within [20, 170]
  double frame_time = 1.0 / 30.0;            // s, (0, 0.1]
  int hold_frames = 12;                      // grip and final hold, 3..1000
  int move_frames = 45;                      // approach and transport, 10..1000
  // Write every clip's keyframes = [pick frame, put frame] into the manifest, so that DTW maps
  // each sample's pick and put onto the reference's (true, default); false: DTW on the pose
  // distance alone (the family's first version, [alignment] max_run = 1).
  bool keyframes = true;
  std::string name = "carry";                // letters, digits, '_' or '-'
  void validate() const;                     // throws gmi::Error naming the bad field
};

// Control c = (pick turn deg, pick height cm, put turn deg, put height cm).
struct CarryTargets {
  Vec3 pick_left, pick_right, put_left, put_right;  // wrist positions, world cm
};
CarryTargets carry_targets(const CarrySettings& settings, const Eigen::Vector4d& c);

struct CarryMotion {
  Motion motion;
  int pick_frame = 0;  // middle of the grip hold
  int put_frame = 0;   // the object arrives at the put (start of the final hold, held to the end)
};
// The carrying motion for c; noise_seed = nullopt: the noise-free ground truth. Throws gmi::Error
// for settings that fail validate() or a control outside the generator's ranges.
CarryMotion carry_motion(const CarrySettings& settings, const Eigen::Vector4d& c,
                         std::optional<std::uint64_t> noise_seed);

// Sample controls (samples x 4): the 16 corners of the box, then seeded best-candidate (maximin)
// points in the box scaled to unit ranges.
Eigen::MatrixXd carry_layout(const CarrySettings& settings);

struct CarryFamily {
  std::filesystem::path manifest;  // dir / "<name>.toml"
  std::vector<std::string> names;  // "carry_00", ...
  Eigen::MatrixXd controls;        // samples x 4
  std::vector<int> pick_frames;    // per clip
  std::vector<int> put_frames;     // per clip
};
// Writes one BVH per clip and the manifest (explicit controls, per-pose, axes pick_turn,
// pick_height, put_turn, put_height; with settings.keyframes per clip keyframes = [pick, put]
// and [variogram] pose_trend = "auto", else [alignment] max_run = 1) into `dir`.
CarryFamily write_carry_family(const std::filesystem::path& dir, const CarrySettings& settings);

}  // namespace gmi::gen
