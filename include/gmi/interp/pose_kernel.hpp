#pragma once
// Offline: the per-pose kernel of every aligned frame (docs/method.md, "The per-pose kernel").
//
// The paper fits the per-pose kernel's variogram to one scalar per sample, the pose distance of
// q_i(t) to one reference pose. gmi's default instead measures every pair of samples directly:
// the squared distance between their trend residuals in body joint positions,
//   D_ij(t)^2 = (1 / J) sum over body joints k of || r_ik(t) - r_jk(t) ||^2    (cm^2)
// where r_ik(t) is joint k's canonical position in sample i at aligned frame t minus its linear
// trend in c. gamma(h) = E[D^2] / 2 is the multivariate variogram of the residual pose (the sum of
// the per-coordinate variograms), whose fitted shape gives the weights that blend every channel.
// Experimental variograms of neighbouring frames are pooled (a triangular window), so the kernel
// changes smoothly over time, and the fitted shape has no nugget by default: a nugget makes kriging
// discontinuous at the samples (the prediction and the variance jump within a hair of a sample).

#include <Eigen/Core>
#include <vector>

#include "gmi/geostat/model.hpp"

namespace gmi {

struct PoseKernelSettings {
  // Frames on each side of t whose pair variograms are pooled into frame t's, with triangular
  // weights (1 at t, falling to 0 at half_width + 1). Default 4; 0 = frame t alone.
  int pool_half_width = 4;
  // Regularize the fitted ranges over time (a sill-weighted mean of log theta2 over +-2 (pool +
  // 1) frames). Default true.
  bool smooth_ranges = true;
  // Fit a nugget (theta0). Default false: the kernel is continuous at the samples.
  bool nugget = false;
  // Number of equal bins over (0, h_max / 2]. Default 10 (the paper's N_I).
  int bins = 10;
  // Remove the features' linear trend in u before the pair distances (default true); false: the
  // variogram of the features themselves (ordinary kriging, PoseTrend::Constant).
  bool detrend = true;
  // Weigh the fit's bins by n_u / gamma_u^2 (relative errors, default) or by n_u alone (false:
  // absolute errors, which let the long-distance bins with the largest semivariances dominate).
  bool relative_weights = true;
  // Experiments: > 0 forces the range theta2 (normalized control units) at every frame.
  double fixed_range = 0;
  // Upper bound of the range search, in multiples of h_max. Default 1 (the box of docs/method.md
  // 5).
  double range_cap = 1;
};

// One frame's fitted kernel: `model` scaled to unit sill, `sill` the fitted sill (cm^2).
struct PoseKernel {
  geostat::VariogramModel model;
  double sill = 0;
};

// u: N x D normalized control vectors. features[t]: N x F body joint positions at aligned frame t
// (F = 3 J, cm). shape: the model family and exponent. Returns one kernel per frame.
std::vector<PoseKernel> fit_pose_kernels(const Eigen::Ref<const Eigen::MatrixXd>& u,
                                         const std::vector<Eigen::MatrixXd>& features,
                                         const geostat::VariogramShape& shape,
                                         const PoseKernelSettings& settings);

// The part of fit_pose_kernels that does not depend on the shape: the pair bins and every frame's
// experimental variogram (settings' bins and detrend), so that several shapes are fitted to one
// computation (the choice of p). fit_pose_kernels(u, features, shape, settings) ==
// fit_pose_kernels(pose_variograms(u, features, settings), shape, settings).
struct PoseVariograms {
  Eigen::VectorXd centers, counts;  // bins
  Eigen::MatrixXd raw;              // bins x T: mean D^2 / 2 per bin and frame
  double h_max = 0, h_step = 0;
};
PoseVariograms pose_variograms(const Eigen::Ref<const Eigen::MatrixXd>& u,
                               const std::vector<Eigen::MatrixXd>& features,
                               const PoseKernelSettings& settings);
std::vector<PoseKernel> fit_pose_kernels(const PoseVariograms& variograms,
                                         const geostat::VariogramShape& shape,
                                         const PoseKernelSettings& settings);

// Weighted least-squares fit of gamma(h) = theta0 + theta1 f(h / theta2) to bin estimates gamma_u
// at centres h_u with weights n_u / gamma_u^2 (relative errors; n_u alone when !relative_weights,
// absolute errors, for comparison): theta2 by a log-spaced search
// refined by golden section inside [h_min, h_hi], theta0 and theta1 >= 0 in closed form for each
// theta2. theta0 is 0 unless `nugget`. Returns the model (not scaled).
geostat::VariogramModel fit_shape(const Eigen::Ref<const Eigen::VectorXd>& centers,
                                  const Eigen::Ref<const Eigen::VectorXd>& gamma,
                                  const Eigen::Ref<const Eigen::VectorXd>& counts,
                                  const geostat::VariogramShape& shape, double h_min, double h_hi,
                                  bool nugget, bool relative_weights = true);

// Leave-one-out error of the kernels on the features: for every frame t and sample i, the trend
// refitted on the N - 1 others, their residuals kriged with kernels[t] at u_i, against features[t]
// row i. Returns the mean over frames and samples of the root-mean-square joint error (cm).
// Only the samples with include[i] (all when empty) are left out and scored. Computed in closed
// form (one geostat::LooSystem per frame, exact: the kernels are fixed anyway), or fold by fold
// (one trend fit and kriging system per sample and frame) when fold_by_fold, for comparison.
double loo_feature_error(const Eigen::Ref<const Eigen::MatrixXd>& u,
                         const std::vector<Eigen::MatrixXd>& features,
                         const std::vector<PoseKernel>& kernels,
                         const std::vector<bool>& include = {}, bool fold_by_fold = false);

}  // namespace gmi
