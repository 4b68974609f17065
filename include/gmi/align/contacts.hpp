#pragma once
// Foot contacts, gait segmentation and contact keyframes (docs/method.md 4 and 9).
//
// A frame is a contact frame of a foot joint when the joint is within `height` of its lowest height
// in the clip and moves slower than `speed` horizontally (central differences, one-sided at the
// clip ends). Hysteresis: a contact starts on a frame meeting both thresholds and continues while
// the looser thresholds height * (1 + hysteresis) and speed * (1 + hysteresis) hold; runs separated
// by at most `max_gap` frames are merged, runs shorter than `min_frames` dropped.
//
// Lengths: a threshold given is in file units; the defaults follow the body's size, so that they
// fit any file's units: 8 (height), 30 (speed per second) and 40 (segmentation's start speed per
// second) times body_scale(skeleton), the skeleton's leg length over the Bandai skeleton's (86.9,
// in its centimetres): 8 cm, 30 cm/s and 40 cm/s on the Bandai clips, 1.51, 5.65 and 7.53 units
// on the CMU clips (leg 16.4 units of 5.64 cm), 0.085 m, 0.32 m/s and 0.43 m/s on the CMU clip in
// metres (its leg is 92 cm).

#include <optional>
#include <string>
#include <vector>

#include "gmi/align/dtw.hpp"
#include "gmi/motion/motion.hpp"

namespace gmi::align {

// The Bandai skeleton's leg length (its file units, cm): body_scale's reference.
inline constexpr double kReferenceLegLength = 86.897373287840708;

// A leg's length from the skeleton's bones alone (no frame): the summed OFFSET lengths of the foot
// joint and its ancestors up to the joint the leg branches from (the first ancestor with more than
// one child joint: Hips, pelvis), i.e. hip to ankle; the mean over the left and right feet guessed
// from the joint names (guess_feet). 0 when the feet cannot be guessed.
double leg_length(const Skeleton& skeleton);
// leg_length / kReferenceLegLength: 1 on the Bandai skeleton (exactly), about 0.19 on the CMU
// skeletons in their own units; 1 when the feet cannot be guessed (the defaults in file units).
double body_scale(const Skeleton& skeleton);

struct ContactSettings {
  // Thresholds in file units; unset (the default): 8 and 30 times body_scale(skeleton) (8 cm and
  // 30 cm/s on the Bandai skeleton).
  std::optional<double> height;  // above the joint's lowest height in the clip
  std::optional<double> speed;   // horizontal speed, per second
  double hysteresis =
      0.25;            // relative loosening of both thresholds inside a contact (default 0.25)
  int max_gap = 2;     // frames: shorter gaps between two runs are closed (default 2)
  int min_frames = 3;  // frames: shorter runs are dropped (default 3)
  void validate(const std::string& where = "contacts") const;  // names the bad field
  // The same settings with height and speed in the skeleton's file units (defaults filled in).
  ContactSettings resolved(const Skeleton& skeleton) const;
};

// A contact run: frames [start, end).
struct ContactRun {
  int start = 0;
  int end = 0;
  int length() const { return end - start; }
};

// A foot joint's toe: its only child joint; -1 when it has none or several.
int toe_of(const Skeleton& skeleton, int foot);

// Contact runs of joint `foot` in time order. May be empty.
std::vector<ContactRun> detect_contacts(const Motion& motion, int foot,
                                        const ContactSettings& settings = {});
// The frames where a real touchdown happens: starts of runs that begin after frame 0 (a run already
// in progress at frame 0 has no observed start).
std::vector<int> contact_starts(const std::vector<ContactRun>& runs);

// Left and right foot joints guessed from names: Foot_L / Foot_R, LeftFoot / RightFoot, LeftAnkle,
// lfoot / rfoot, L_Foot, ... (case-insensitive; "foot" preferred over "ankle", then "toe").
struct FootJoints {
  int left = -1;
  int right = -1;
};
std::optional<FootJoints> guess_feet(const Skeleton& skeleton);
// "left"/"right"/"l"/"r" -> the guessed foot, or else a joint name; throws gmi::Error naming the
// skeleton's candidate joints when nothing matches, and `how_to_name` (where the caller's user
// names a foot joint: a CLI option or manifest keys) in the hint.
int resolve_foot(const Skeleton& skeleton, const std::string& foot_or_joint,
                 const std::string& how_to_name = "--foot-joint");

// Stride plausibility (docs/method.md 9, "Implausible strides"): a stride of the segment foot (one
// touchdown to the next) is judged against the median m of the clip's own strides (when the clip
// has at least 3). Shorter than kShortStride x m: a contact run split by a gap the contact
// detection did not close, so one of its two touchdowns is a fragment; the touchdown whose removal
// leaves the stride nearer m goes (a fragment after a contact is joined to it, one before a
// contact is dropped). Longer than kLongStride x m: a missed contact or a pause; no window spans
// it. Each is a note naming the clip (GaitWindow::notes).
inline constexpr double kShortStride = 0.6;
inline constexpr double kLongStride = 1.6;

struct SegmentSettings {
  int strides = 2;  // K: gait cycles in the window (default 2)
  // Body-root horizontal speed that marks "moving", file units per second; unset (the default):
  // 40 times body_scale(skeleton) (40 cm/s on the Bandai skeleton).
  std::optional<double> start_speed;
  ContactSettings contacts;  // contact detection for the chosen foot
  // Where the caller's user sets the foot joint and the thresholds, for the hints of errors: the
  // CLI's options (default) or a manifest's keys.
  std::string foot_hint = "--foot-joint";
  std::string thresholds_hint = "--contact-height, --contact-speed";
  void validate(const std::string& where = "segment") const;
};

// A gait window [first, last] (inclusive: the last frame is the K-th following touchdown of the
// same foot, so both ends are in the same phase; slice(motion, first, last + 1) cuts it).
struct GaitWindow {
  int first = 0;
  int last = 0;
  int moving_frame = 0;              // first frame with body-root speed > start_speed
  std::vector<ContactRun> contacts;  // of the chosen foot, whole clip, fragments merged
  std::vector<int> strides;          // the window's stride lengths, frames (K of them)
  int median_stride = 0;             // of the clip's own strides (0: fewer than 3 strides)
  // What segmentation changed or skipped, one sentence each naming the clip (merged fragments,
  // implausibly long strides the window avoided); empty for a regular gait.
  std::vector<std::string> notes;
  int frames() const { return last - first + 1; }
};

// The window starting at the first touchdown of `foot` at or after the body starts moving and
// ending at the strides-th following touchdown, after the implausible strides (above) are merged,
// and starting later when a long stride would fall inside. Throws gmi::Error naming the clip, the
// foot joint and the thresholds when the foot has no contact, when the body never reaches
// start_speed, or when fewer than strides + 1 touchdowns follow (or no K plausible strides do).
GaitWindow find_gait_window(const Motion& motion, int foot, const SegmentSettings& settings = {},
                            const std::string& name = "<clip>");
// slice(motion, window.first, window.last + 1).
Motion cut(const Motion& motion, const GaitWindow& window);

// Keyframe correspondences for DTW from two clips' touchdowns: for each foot (the same joint index
// in both clips), every reference touchdown r is matched to the sample touchdown nearest its
// uniformly scaled time r (Ts-1)/(Tr-1), at most `tolerance` of the sample length away (default
// 0.15), one to one and in order. The pairs of all feet are merged, sorted, and those that would
// break strict increase (in both frames) or need a slope outside [1/(max_run+1), max_run+1] from
// the previous kept pair are dropped. End cells are not included.
std::vector<Keyframe> contact_keyframes(const Motion& reference, const Motion& sample,
                                        const std::vector<int>& feet,
                                        const ContactSettings& settings = {}, int max_run = 3,
                                        double tolerance = 0.15);

}  // namespace gmi::align
