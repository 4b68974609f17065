#pragma once
// The control frame of a window (docs/facing-frame.md): the floor position and heading every
// window-relative quantity is expressed in (canonicalization, the root-displacement extractor,
// `gmi synth --heading`, the pose error of gmi::eval).
//
// For a gait window (K strides from a touchdown, both ends in the same phase) the heading is the
// FACING heading: the direction of the body root's floor travel over the window's first stride,
// from frame 0 to frame (frames - 1) / K (the fractional end interpolated). Over exactly one gait
// period the lateral sway of the pelvis and its yaw swing cancel whatever phase the window starts
// in, so the facing heading is where the character goes, not where its pelvis points at frame 0
// (5-8 degrees apart at a left touchdown of a straight Bandai walk). Two guards: a gait whose
// travel over the stride is shorter than kMinTravel x the body root's frame-0 height (walking in
// place) gets the pelvis's mean heading over the stride instead (stride_mean_heading), and a
// travel more than 90 degrees from that mean (walking backwards) is turned by 180 degrees.
// Why not the pelvis's mean heading alone: it is phase-independent too, but on Bandai's
// walk_normal_007 it lies 3.4 degrees off the walking direction (the actor's pelvis yaw offset),
// so "forward" would not be where the character walks. docs/facing-frame.md has the measurements.
// For any other window (gait_strides = 0) the heading is the body root's heading at frame 0.

#include "gmi/align/root.hpp"
#include "gmi/motion/motion.hpp"

namespace gmi::align {

// Shortest travel over the first stride, relative to the body root's height, that defines the
// facing heading (below it the pelvis's mean heading is used).
inline constexpr double kMinTravel = 0.1;

// Mean of the body root's unwrapped heading (radians) over the first stride, frames
// [0, (frames - 1) / K] (trapezoid rule, the fractional end interpolated); gait_strides = 0 gives
// the frame-0 heading.
double stride_mean_heading(const Motion& motion, int joint, int gait_strides);

// Heading (radians) of the window's control frame for the body root `joint`. gait_strides: K >= 1
// for a gait window of K strides, 0 for the frame-0 heading. The value is on the branch of the
// frame-0 heading (root_states' unwrapping), so it may leave (-pi, pi] by the first stride's turn.
// A motion of fewer than 2 frames gives its frame-0 heading.
double window_heading(const Motion& motion, int joint, int gait_strides);

// The window's control frame: the body root's frame-0 floor position and window_heading().
FloorPlacement window_frame(const Motion& motion, int joint, int gait_strides);

// The body root's floor displacement from the first to the last frame in the window's control
// frame: (forward, left), file units (what the root-displacement extractor measures).
Eigen::Vector2d window_displacement(const Motion& motion, int joint, int gait_strides);

// The clip moved rigidly so that its control frame is the floor origin with heading 0: the body
// root starts over the origin (its frame-0 height kept) and, for a gait window, the character
// faces +forward on average over its first stride (its frame-0 heading is the pelvis swing then).
// The joints above the body root `joint` keep their local transforms (apply_placement with the
// body root). gait_strides = 0 is canonicalize(motion, joint).
Motion canonicalize_window(const Motion& motion, int joint, int gait_strides);

}  // namespace gmi::align
