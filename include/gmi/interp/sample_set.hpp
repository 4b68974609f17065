#pragma once
// SampleSet: the validated, time-aligned samples of one family, ready for the builder
// (builder.hpp). Preparing it (load, segment, canonicalize, measure controls, choose the reference,
// align, build pose vectors) is the expensive offline part; a SampleSet can then build many models
// (modes, subsets for leave-one-out and sample reduction) without aligning again.

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "gmi/align/dtw.hpp"
#include "gmi/core/progress.hpp"
#include "gmi/interp/manifest.hpp"
#include "gmi/runtime/pose_layout.hpp"
#include "gmi/motion/motion.hpp"

namespace gmi {

struct SampleSet {
  Manifest manifest;
  std::shared_ptr<const Skeleton> skeleton;
  std::vector<std::string> names;  // N
  // N: the manifest clips of each sample, one name, or the repeated takes (equal control vectors)
  // merged into it (prepare_samples; its name is theirs joined by '+').
  std::vector<std::vector<std::string>> takes;
  std::vector<Motion> clips;       // N: canonical, cut to their windows, own timing
  // N: the manifest's keyframes of each clip, frames of clips[i] (shifted by the window's first
  // frame), all of one length K >= 0; DTW maps sample i's k-th onto the reference's k-th.
  std::vector<std::vector<int>> keyframes;
  Eigen::MatrixXd controls;        // N x D, axes' units
  Eigen::VectorXd scales;          // D: divisor per axis (manifest, or sample std. dev.)
  int reference = 0;
  int body_root = 0;
  std::vector<int> rotation_joints;  // body root first, then every joint below it with rotations
  std::vector<align::Warp> warps;    // N: reference frame -> sample frame
  std::vector<Motion> aligned;       // N: resampled on the reference timeline (T frames)
  // Per aligned frame t (T entries): N x C pose vectors (layout()).
  std::vector<Eigen::MatrixXd> values;
  // Per aligned frame t: N pose distances d_p(q_i(t), q_ref(0)), the per-pose kernel's scalar.
  std::vector<Eigen::VectorXd> pose_scalar;

  int size() const { return static_cast<int>(names.size()); }
  int frames() const { return static_cast<int>(values.size()); }
  PoseLayout layout() const { return PoseLayout(static_cast<int>(rotation_joints.size())); }
  int channels() const { return layout().channels(); }
  // Mean pose distance per frame of the samples to the reference before (uniform time
  // normalisation) and after alignment, averaged over the samples other than the reference.
  double mean_distance_before = 0, mean_distance_after = 0;
};

// Prepares the samples of a manifest. Clips with equal control vectors (repeated takes) become one
// sample, their aligned mean (docs/method.md "Repeated takes"). Throws gmi::Error naming the
// manifest line or the clip for a missing or unreadable clip, mixed skeletons, wrong control sizes,
// too few distinct control vectors for the dimension, a constant control axis, a failed
// segmentation or alignment.
SampleSet prepare_samples(const Manifest& manifest, Progress& progress);

// One more clip aligned as prepare_samples aligns the samples (e.g. a ground truth to compare a
// synthesis with, pose vector by pose vector): canonicalized to its window's control frame
// (align::canonicalize_window with the manifest's gait strides), DTW-aligned to the reference
// with the manifest's alignment settings (no keyframes; gait contacts as for the samples),
// resampled on the reference timeline, and its pose vectors built exactly as SampleSet::values.
// The clip must already be cut to its window (no gait window is searched). Throws gmi::Error
// (naming `name`) for another skeleton or a failed alignment.
struct AlignedClip {
  Motion aligned;          // T frames, the reference's timeline
  align::Warp warp;        // reference frame -> clip frame
  Eigen::MatrixXd values;  // T x C: row t = the pose vector at aligned frame t (layout())
};
AlignedClip align_clip(const SampleSet& s, const Motion& clip, const std::string& name = "clip");

}  // namespace gmi
