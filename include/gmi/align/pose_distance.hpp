#pragma once
// Pose distance d_p of Kovar, Gleicher and Pighin 2002 (docs/method.md 3): joint positions of a
// short window of frames centred on each of two poses, compared after the rotation about the up
// axis and the floor translation that minimise their weighted squared distance (closed form).
//
// gmi choice for the scale: the joint weights are normalised so that they sum to 1 over the
// window's points (joints x window frames), so d_p is a weighted MEAN of squared distances in file
// units squared (cm^2 for Bandai) and sqrt(d_p) reads as an RMS joint distance, independent of the
// window length and the joint count.
//
// Windows are centred and clamped at clip ends: the window of frame f holds frames
// clamp(f - window/2 + k, 0, frames-1) for k = 0..window-1.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "gmi/motion/motion.hpp"

namespace gmi::align {

struct PoseDistanceSettings {
  int window = 5;  // frames per window, odd, >= 1 (default 5)
  // One weight >= 0 per joint (skeleton order), not all zero. Empty (default): 1 for the body root
  // (root.hpp) and every joint below it, 0 for the joints above it (a static ROOT like Bandai's
  // joint_Root stays at the capture origin and would measure where a clip was recorded).
  std::vector<double> joint_weights;
  // Throws gmi::Error naming the bad field ("window", "joint_weights") for a skeleton of `joints`
  // joints; `where` names the clip or option for the message.
  void validate(int joints, const std::string& where = "pose distance") const;
};

// Precomputed joint positions of one clip plus the per-window sums the closed form needs, so one
// pose pair costs O(window * joints). Immutable once built; cheap to share read-only across
// threads.
class PoseFeatures {
 public:
  PoseFeatures() = default;
  // `name` names the clip in errors. Throws gmi::Error when settings are invalid for the skeleton
  // or the clip has fewer frames than the window ("clip too short for the window").
  PoseFeatures(const Motion& motion, const PoseDistanceSettings& settings,
               const std::string& name = "<clip>");

  int frames() const { return frames_; }
  int joints() const { return joints_; }
  int window() const { return window_; }
  // Floor frame axes used internally: e1 x e2 = up (e1 = Z, e2 = X for Y-up; X, Y for Z-up).
  // Positions are stored as (e1, e2, up) coordinates, frames x joints x 3, frame-major.
  const std::vector<double>& positions() const { return positions_; }
  const std::vector<double>& weights() const { return weights_; }  // normalised, joints entries
  // Per window centre f (frames entries): sum over the window's points of w |p|^2 (all three
  // coordinates), of w p_e1 and of w p_e2.
  const std::vector<double>& window_sum_sq() const { return sum_sq_; }
  const std::vector<double>& window_sum_e1() const { return sum_e1_; }
  const std::vector<double>& window_sum_e2() const { return sum_e2_; }
  // Frame index of the k-th point of the window centred on f (clamped at the ends).
  int window_frame(int f, int k) const;
  UpAxis up() const { return up_; }

 private:
  int frames_ = 0, joints_ = 0, window_ = 0;
  UpAxis up_ = UpAxis::Y;
  std::vector<double> positions_;
  std::vector<double> weights_;
  // Per window centre f: sum of w |p|^2 (all three coordinates), sum of w p_e1, sum of w p_e2.
  std::vector<double> sum_sq_, sum_e1_, sum_e2_;
};

// d_p between frame fa of clip a and frame fb of clip b. Both features must come from the same
// skeleton and settings (same weights); otherwise gmi::Error.
double pose_distance(const PoseFeatures& a, int fa, const PoseFeatures& b, int fb);

// The optimal floor transform that maps clip b's window at fb onto clip a's window at fa:
// p_a ~ yaw(heading) * p_b + floor translation, and the distance it achieves (= pose_distance).
struct FloorFit {
  double heading = 0;           // radians about the up axis
  Eigen::Vector2d floor{0, 0};  // floor coordinates as in RootState: (x, z) for Y-up
  double distance = 0;
  static FloorFit compute(const PoseFeatures& a, int fa, const PoseFeatures& b, int fb);
};

// All pairs: a.frames() x b.frames() matrix, entry (i, j) = pose_distance(a, i, b, j).
Eigen::MatrixXd pose_distance_matrix(const PoseFeatures& a, const PoseFeatures& b);

// Convenience for one pair of frames of two motions (builds both features; slow for many pairs).
double pose_distance(const Motion& a, int fa, const Motion& b, int fb,
                     const PoseDistanceSettings& settings = {});

// Mean over t of pose_distance(a, t, b, t) for two clips of equal length (the "mean pose distance
// per frame" of two frame-aligned clips). Throws gmi::Error when the frame counts differ.
double mean_frame_distance(const PoseFeatures& a, const PoseFeatures& b);

}  // namespace gmi::align
