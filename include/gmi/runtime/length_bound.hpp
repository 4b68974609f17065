#pragma once
// The bound on a synthesized motion's length. Far outside the samples (extrapolation) the predicted
// time increments dA grow without limit with the control vector: at --at 1e7,1e7 a reaching model
// predicted 2.8 million frames, at 1e10 two frames. The length A(T-1) is therefore kept within
// [min_i L_i / kLengthFactor, kLengthFactor * max_i L_i], L_i the samples' own lengths, by a
// uniform rescaling of the warp (which keeps it strictly increasing and A(0) = 0). Inside the
// samples' range nothing changes: every sample's length is within the bound by construction.

#include <Eigen/Core>
#include <cmath>

namespace gmi {

// How far outside the samples' lengths a synthesized length may go.
inline constexpr double kLengthFactor = 3.0;

struct LengthBound {
  double lower = 0;         // smallest allowed A(T-1), sample frames
  double upper = INFINITY;  // largest allowed A(T-1), sample frames
};

// The bound for sample lengths L_i (A_i(T-1), sample frames, all > 0; N >= 1 entries).
LengthBound length_bound(const Eigen::Ref<const Eigen::VectorXd>& sample_lengths);

// Rescales the warp a (A(0) = 0, ..., A(T-1), strictly increasing, T >= 2) so that A(T-1) lies in
// `bound`; returns true when it had to.
bool clamp_length(Eigen::Ref<Eigen::VectorXd> a, const LengthBound& bound);

}  // namespace gmi
