#pragma once
// Time alignment of a sample clip to a reference clip (docs/method.md 4): pose distance cost
// matrix, constrained DTW, warp A(t), and resampling of the sample onto the reference timeline.
//
// Typical use by the interpolator, per sample i of a gait family:
//   auto w  = align::find_gait_window(clip, foot_left, seg, name);     // same phase at frame 0
//   auto mi = align::canonicalize(align::cut(clip, w));                // floor origin, zero
//   heading auto a  = align::align(reference, mi, settings, "ref", name);      // warp + distances
//   auto qi = align::resample_along(mi, a.warp);                       // reference timeline
//   auto rs = align::root_states(qi, root); auto tilt = align::root_tilts(qi, root);
//   auto dA = a.warp.increments();

#include <string>
#include <vector>

#include "gmi/align/contacts.hpp"
#include "gmi/align/dtw.hpp"
#include "gmi/align/pose_distance.hpp"
#include "gmi/motion/motion.hpp"

namespace gmi::align {

// Throws gmi::Error when the two clips do not share a skeleton (same joint names and parents),
// naming both clips and the first differing joint.
void check_same_skeleton(const Motion& reference, const Motion& sample,
                         const std::string& reference_name, const std::string& sample_name);

// The sample resampled on the reference timeline: warp.frames() frames, frame t = the sample's pose
// at fractional frame A(t) (slerp rotations, lerp translations; exact at integer A(t)). Keeps the
// sample's frame time. Precondition: A maps into [0, sample.frames-1] (asserted; true for warps
// from paths).
Motion resample_along(const Motion& sample, const Warp& warp);

struct AlignSettings {
  PoseDistanceSettings distance;  // d_p window and joint weights
  DtwSettings dtw;                // max_run and explicit keyframes (the warp keeps these exactly)
  // Add contact_keyframes() of these feet (joint indices) to dtw.keyframes; empty = none (default).
  // For gait families the interpolator passes both feet.
  std::vector<int> contact_feet;
  ContactSettings contacts;  // used when contact_feet is not empty
};

struct Alignment {
  WarpPath path;
  Warp warp;                        // reference frame -> sample frame
  std::vector<Keyframe> keyframes;  // the keyframes the path was forced through
  double length_ratio = 0;          // (sample frames - 1) / (reference frames - 1)
  // Mean pose distance per reference frame, d_p(ref t, sample at A(t)) averaged over t, for the
  // uniform time normalisation (before) and for the DTW warp (after). File units squared.
  double mean_distance_before = 0;
  double mean_distance_after = 0;
};

// Aligns `sample` to `reference`. Throws gmi::Error (naming the clips) for different skeletons,
// clips too short for the window, or no constrained path.
Alignment align(const Motion& reference, const Motion& sample, const AlignSettings& settings = {},
                const std::string& reference_name = "reference",
                const std::string& sample_name = "sample");
// Same, with the reference's features precomputed (to align many samples to one reference).
Alignment align(const PoseFeatures& reference_features, const Motion& reference,
                const Motion& sample, const AlignSettings& settings,
                const std::string& reference_name, const std::string& sample_name);

}  // namespace gmi::align
