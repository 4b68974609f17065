#pragma once
// The reliability kernel of every aligned frame as the model stores it (runtime only: Model), for
// the paper's Fig. 10 (variogram parameters over time) and the fitted curve of Fig. 3. The
// reliability kernel is the per-pose kernel: its weights blend every channel in per-pose mode and
// give rho in every mode (docs/method.md 8 and 10).

#include <Eigen/Core>
#include <string>

#include "gmi/runtime/model.hpp"

namespace gmi::interp {

// T entries each (T = model.frames()), in the fitted variogram's own units: theta0 (nugget) and
// theta1 (partial sill) in the pose distance's units squared (cm^2 for the pairwise kernel of a cm
// skeleton), theta2 (range) in normalized control units (u = c / scales), p the stable exponent
// (0 for spherical), sill = theta0 + theta1.
struct KernelSeries {
  std::string family;  // "stable", "spherical" or "linear" (the model's one shape)
  Eigen::VectorXd theta0, theta1, theta2, p, sill;
};
KernelSeries kernel_series(const Model& model);

// gamma(h) of aligned frame t's reliability kernel in the same units (theta0 and theta1 scaled
// back by the frame's sill); h: distances in normalized control units. gamma(0) = 0. Throws
// gmi::Error naming the frame when t is outside [0, frames).
Eigen::VectorXd fitted_variogram(const Model& model, int frame,
                                 const Eigen::Ref<const Eigen::VectorXd>& h);

// Throws gmi::Error ("frame F: outside [0, T)") unless 0 <= frame < model.frames().
void check_frame(const Model& model, int frame);

}  // namespace gmi::interp
