#pragma once
// Control-vector extractors (docs/method.md 1): the parameters a motion achieves, measured the same
// way for the samples and for synthesized motions. See docs/manifest-reference.toml for
// definitions.

#include <Eigen/Core>
#include <optional>

#include <string>

#include "gmi/runtime/extractor_settings.hpp"
#include "gmi/motion/motion.hpp"

namespace gmi {

// Measures `settings` on a motion whose body root is joint `body_root`. The motion need not be
// canonical: every extractor is expressed in the window's control frame (align/facing.hpp), which
// the extractor computes from the motion itself: the body root's frame-0 floor position, and its
// facing heading over the first stride for a gait window (settings.gait_strides >= 1 strides), its
// frame-0 heading for settings.gait_strides = 0. Root displacement is (forward, left) in that
// frame; the end effector's turn is measured from that frame's forward axis. Heading change is the
// body root's heading at the last frame minus at frame 0: for a gait window both ends are in the
// same phase, so the pelvis swing cancels and it is the change of the facing direction. Throws
// gmi::Error (naming `name`) for the explicit extractor, a missing joint or a frame out of range.
Eigen::VectorXd extract_control(const Motion& motion, const ExtractorSettings& settings,
                                int body_root, const std::string& name = "<motion>");

// An end-effector extractor's joint at the frame it measures (settings.frame; -1 the last), as a
// point in the motion's coordinates; nullopt for another extractor, a joint the motion's skeleton
// lacks or a frame outside the motion.
std::optional<Vec3> effector_position(const Motion& motion, const ExtractorSettings& settings);

// Where `control` asks the motion to go, as a point in the motion's coordinates (what the page of
// gmi serve marks), for the extractors that name a place: end-effector, the point at the control's
// turn and height at the horizontal distance from the body root's frame-0 position that the
// motion's joint reaches at the measured frame (extract_control of a motion whose joint is there
// gives `control` back); root-displacement, the floor point (forward, left) from the body root's
// frame-0 floor position in the window's control frame. nullopt for the other extractors.
std::optional<Vec3> control_target(const Motion& motion, const ExtractorSettings& settings,
                                   int body_root, const Eigen::VectorXd& control);

}  // namespace gmi
