#pragma once
// Dynamic time warping with the registration-curve constraints of Kovar and Gleicher 2003
// (docs/method.md 4), and the warp curve A(t) built from its path.
//
// A path is a list of cells (i, j): i a frame of the reference, j a frame of the sample. It starts
// at (0, 0), ends at (ref_frames-1, sample_frames-1) and moves by steps (1, 1) (diagonal), (1, 0)
// ("horizontal": the reference advances, the sample holds) or (0, 1) ("vertical"). At most
// `max_run` consecutive steps go in one non-diagonal direction. Its cost is the sum of the cost
// matrix over its cells.

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

namespace gmi::align {

// A correspondence the path must pass through: (reference frame, sample frame).
using Keyframe = std::pair<int, int>;

struct DtwSettings {
  int max_run = 3;  // L: most consecutive horizontal or vertical steps, 1..limits::kMaxRun (63)
  // Hard constraints, strictly increasing in both frames; (0,0) and the end cell are implied and
  // may be listed. Default none.
  std::vector<Keyframe> keyframes;
  // Throws gmi::Error naming the field for a problem of the given size.
  void validate(int ref_frames, int sample_frames) const;
};

struct WarpPath {
  std::vector<Keyframe> cells;  // (ref frame, sample frame), from (0,0) to the end cell
  double cost = 0;              // sum of the cost matrix over the cells
};

// Optimal constrained path through `cost` (ref_frames x sample_frames, entries >= 0, finite).
// Throws gmi::Error when no path satisfies the constraints (lengths too different for max_run, or
// keyframes too close for the slopes allowed), naming the keyframe or the lengths. `where` names
// the clip pair in errors.
WarpPath dtw(const Eigen::Ref<const Eigen::MatrixXd>& cost, const DtwSettings& settings = {},
             const std::string& where = "dtw");

// True when `path` satisfies every constraint of `settings` for a ref_frames x sample_frames
// problem; `why` receives the first violation. (For tests and for checking paths read from files.)
bool check_path(const WarpPath& path, int ref_frames, int sample_frames,
                const DtwSettings& settings, std::string* why = nullptr);

// A continuous, strictly increasing warp A: reference frame t in [0, T-1] -> fractional frame of
// the sample, piecewise linear between its values at integer t. A(0) = 0 and A(T-1) = sample_frames
// - 1 for warps built from a path.
class Warp {
 public:
  Warp() = default;
  // values[t] = A(t), t = 0..T-1, T >= 2, strictly increasing. Throws gmi::Error otherwise.
  explicit Warp(std::vector<double> values);
  // From a DTW path: the path's cells are smoothed by a centred 5-cell moving average along the
  // path (shrinking at the ends, so the corners stay fixed and monotonicity is kept; a run of
  // horizontal steps becomes a shallow slope instead of a stall); A(t) is that polyline at
  // reference frame t (the mean of its points at t where it is vertical), pinned to 0 and
  // sample_frames-1 at the ends, then made strictly increasing with a minimum increment of min(0.1,
  // slope/4) frames (slope = (sample_frames-1)/(ref_frames-1)) by a forward-backward pass. Throws
  // gmi::Error for a path that does not run from (0, 0) to the end cell.
  // `pinned`: cells of the path (keyframes) the warp keeps exactly, as it keeps the corners: the
  // moving average shrinks symmetrically at them (it never averages across one), and A(r) = s
  // for each pinned cell (r, s) (up to the minimum increment). A pinned cell not on the path is
  // a gmi::Error.
  static Warp from_path(const WarpPath& path, int ref_frames, int sample_frames,
                        const std::vector<Keyframe>& pinned = {});
  // The uniform time normalisation A(t) = t (sample_frames-1)/(ref_frames-1).
  static Warp uniform(int ref_frames, int sample_frames);

  int frames() const { return static_cast<int>(values_.size()); }  // T, reference frames
  const std::vector<double>& values() const { return values_; }
  // A(t) for fractional t, clamped to [0, T-1].
  double operator()(double t) const;
  // A^{-1}(s): the reference time mapped to sample time s, clamped to [A(0), A(T-1)].
  double inverse(double s) const;
  // dA(t) = A(t) - A(t-1) for t = 1..T-1: T-1 values, all > 0; element k is dA(k+1).
  std::vector<double> increments() const;
  double min_slope() const;
  double max_slope() const;

 private:
  std::vector<double> values_;
};

}  // namespace gmi::align
