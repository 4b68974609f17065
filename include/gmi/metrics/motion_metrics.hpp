#pragma once
// Motion-against-motion measures used by the evaluation tables, the chain report and the tests
// (issue 10): pose error, jitter, displacement error, body joints, uniform resampling to a window
// length. Pose error is THE error of a motion against a capture: every command that reports one
// (gmi eval, gmi demo --walk, gmi reduce) reports this (docs/method.md 9).
//
// Every measure here looks at the BODY only: the body root (align::body_root, Bandai's Hips) and
// its descendants. Joints above the body root (Bandai's static joint_Root) are not part of the
// body: they stay wherever the file put them (the world origin in a capture, the window start in a
// synthesized clip) and would otherwise dominate a position error by hundreds of centimetres.

#include <Eigen/Core>
#include <vector>

#include "gmi/align/root.hpp"
#include "gmi/motion/motion.hpp"

namespace gmi {

// The body joints: align::body_joints (align/root.hpp).
using align::body_joints;

// `motion` resampled uniformly to `frames` frames over the same span: output frame k shows source
// time k * (motion.frames - 1) / (frames - 1) (lerped translations, slerped rotations), so the
// first and last frames are kept exactly; the frame time is scaled so the duration is kept.
// frames = 1 gives frame 0. Throws gmi::Error for frames < 1 or an empty motion.
Motion resample_frames(const Motion& motion, int frames);

struct PoseErrorSettings {
  // K >= 1: both motions are gait windows of K strides, canonicalized to their facing heading
  // (align/facing.hpp); 0: canonicalized to the body root's frame-0 heading. Default 0.
  int gait_strides = 0;
};

// Mean joint position error (file units, cm for the project's data) of `synthesized` against
// `captured`, over the body joints and the captured clip's frames. Both motions are put in their
// own control frame (align::canonicalize_window, each measured from the motion itself), the
// synthesized one is resampled uniformly to the captured clip's length (resample_frames), and at
// every frame each pose's body-root floor position is subtracted from its joints (the height is
// kept), so the error is that of the pose's shape and facing, not of where it stands on the floor.
// Precondition: both motions share one skeleton topology and have >= 1 frame.
double pose_error(const Motion& synthesized, const Motion& captured, int body_root,
                  const PoseErrorSettings& settings = {});
// The same per captured frame (captured.frames entries: the mean over the body joints at that
// frame): the leave-one-out curves of gmi eval (the paper's Fig. 6). Their mean is pose_error to
// rounding.
std::vector<double> pose_errors(const Motion& synthesized, const Motion& captured, int body_root,
                                const PoseErrorSettings& settings = {});

// Mean |p_j(f + 1) - 2 p_j(f) + p_j(f - 1)| over the body joints j and frames f = 1..frames-2
// (global positions, file units per frame^2). The tables report the synthesized motion's jitter
// over the captured one's (1 = as smooth as the capture). 0 for fewer than 3 frames.
double jitter(const Motion& motion, int body_root);

// The terms jitter averages: |p_j(f + 1) - 2 p_j(f) + p_j(f - 1)| for f = 1..frames-2 (outer) and
// the body joints j (inner), toes included; empty for fewer than 3 frames. The steering
// evaluation takes their 99th percentile and largest value.
std::vector<double> joint_accelerations(const Motion& motion, int body_root);

// Displacement error: |d - target| (file units), d the body root's floor displacement from the
// first frame to the last in the motion's own control frame, (forward, left)
// (align::window_displacement, what the root-displacement extractor measures); gait_strides as
// in PoseErrorSettings.
double displacement_error(const Motion& motion, const Eigen::Vector2d& target, int body_root,
                          int gait_strides);

}  // namespace gmi
