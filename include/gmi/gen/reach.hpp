#pragma once
// Procedural reaching family after the paper's section 5.1: a 22-joint humanoid (centimetres, Y up,
// facing +Z at rest) stands, turns its body and reaches with the RIGHT hand to a target given by a
// turning angle and a height. Every clip ends with the right hand joint ("RightHand", the wrist)
// exactly on its target, so the family has a known ground truth: reach_motion() with no noise seed
// is the noise-free motion of any control vector.
//
// Target of control c = (turn, height): the point at horizontal distance `radius` from the vertical
// axis through the body root (Hips) at frame 0, at angle `turn` about +Y from the initial forward
// axis +Z (positive toward +X, as docs/manifest-reference.toml defines the end-effector turning
// angle), `height` above the floor (y = 0). The end-effector extractor of the manifest measures the
// same numbers (reach_achieved() is that measurement).
//
// Motion (gmi choices): minimum-jerk progress over 40 + 0.35 * d frames (d in cm: the straight
// line from the start hand position to the target plus 25 cm per radian of body turn), then a
// hold at the target (10 frames). The chest turns by turn + 20 degrees (low targets: the target a
// little right of the chest's forward axis) up to turn + 75 degrees (high targets: the right
// shoulder toward the target); up to about 70 degrees of it is pelvis and spine twist, the rest
// is taken by stepping turns of the feet about the start root's vertical axis (alternating
// steps, the left foot first, each foot lifted before it moves: no sliding). Low targets lower
// the hips (knee bend; legs solved by two-bone IK with the feet on the floor) and bend pelvis and
// spine toward the target; high targets raise the heels (tiptoe) and the clavicle; a lean of the
// spine toward the target is added when the shoulder would otherwise be too far; the arm is
// solved by analytic two-bone IK with the elbow swung down, out and back.
// Noise (seeded): a static variation of the final posture (body yaw, bends, hips height, elbow
// swivel, head, left arm), smooth low-amplitude wobble of most joints during the move (zero at the
// first and last move frame), per-clip timing (duration +-3 frames, hold +-2, progress curve
// exponents). The arm IK is solved after the noise, so the final hand stays exactly on target.
//
// Module gmi::gen (below eval; uses motion): this header is the body and its motion; family.hpp
// lays out and writes whole families; random.hpp is the portable random stream every draw uses.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "gmi/motion/motion.hpp"
#include "gmi/motion/skeleton.hpp"

namespace gmi::gen {

// The right hand joint of reach_skeleton(): the end effector of the family (wrist position).
inline constexpr std::string_view reach_hand_joint = "RightHand";

// How the sample control vectors are placed in [turn_min, turn_max] x [height_min, height_max].
enum class ReachLayout {
  scattered,  // the four corners of the range, then seeded best-candidate (maximin) points: spread
              // over the range, not a grid (the paper's 16 samples are placed by hand likewise)
  grid,       // the nearest rectangular grid: rows = round(sqrt(n)), cols = round(n / rows)
  random,     // seeded uniform
};
std::string_view to_string(ReachLayout layout);
// "scattered", "grid", "random"; nullopt for anything else.
std::optional<ReachLayout> parse_reach_layout(std::string_view text);

struct ReachSettings {
  int samples = 16;  // number of clips wanted, 1..1000 (grid may round it)
  ReachLayout layout = ReachLayout::scattered;
  std::uint64_t seed = 1;    // layout (scattered, random) and per-clip noise seeds
  bool noise = true;         // false: every clip is its noise-free ground truth
  double noise_scale = 1.0;  // multiplies every noise amplitude, >= 0 (default 1)
  double radius = 40.0;      // cm, horizontal distance of the targets from the root's
                             // start vertical axis, in [30, 45]
  double turn_min = 0.0, turn_max = 220.0;      // deg, within [-60, 240], min < max
  double height_min = 0.0, height_max = 200.0;  // cm, within [0, 200], min < max
  double frame_time = 1.0 / 30.0;               // s per frame, in (0, 0.1]
  int base_frames = 40;                         // move frames at zero distance, >= 10
  double frames_per_cm = 0.35;                  // extra move frames per cm of hand travel, >= 0
  int hold_frames = 10;                         // frames held at the target after the move, >= 3
  std::string name = "reach";                   // family name: manifest "reach.toml", clips
                                                // "reach_00.bvh" ...; letters, digits, '_' or '-'
  // Throws gmi::Error naming the first bad field, its value and the allowed range.
  void validate() const;
};

// The humanoid: 22 joints, Hips root with channels Xposition Yposition Zposition Zrotation
// Xrotation Yrotation, every other joint Zrotation Xrotation Yrotation; End Sites on Head, hands
// and toes. Rest pose: T-pose facing +Z, left side +X, head top at 170 cm, Hips at 95 cm. Shared:
// every call returns the same object.
std::shared_ptr<const Skeleton> reach_skeleton();

// Target position (cm, world) of control (turn deg, height cm) for this radius.
Vec3 reach_target(double radius, double turn_deg, double height_cm);

// The reaching motion to (turn_deg, height_cm). noise_seed = nullopt gives the noise-free ground
// truth; a seed gives one noisy performance (deterministic for the seed). Starts at the standing
// pose with the Hips at (0, 95, 0) and zero heading; the last frame has the hand on the target
// (within IK precision, about 1e-9 cm). Throws gmi::Error for settings that fail validate() or a
// target the body cannot reach (outside the validated ranges).
Motion reach_motion(const ReachSettings& settings, double turn_deg, double height_cm,
                    std::optional<std::uint64_t> noise_seed);

// A measured end-effector control: the manifest's "end-effector" extractor.
struct ReachControl {
  double turn_deg = 0;  // turning angle, wrapped into [-90, 270)
  double height = 0;    // up coordinate of the joint, file units
};
// Turning angle and height of `joint` at `frame` (-1: the last frame) as
// docs/manifest-reference.toml defines them: angle about up from the initial forward axis (frame
// 0's root heading removed) to the floor projection of (joint - root position at frame 0),
// positive toward +X for Y up. Throws gmi::Error for a frame out of range or an empty motion.
ReachControl end_effector_control(const Motion& motion, int joint, int frame = -1);
// end_effector_control of the right hand at the last frame.
ReachControl reach_achieved(const Motion& motion);

}  // namespace gmi::gen
