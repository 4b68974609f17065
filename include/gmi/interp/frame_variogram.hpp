#pragma once
// Offline: one aligned frame's experimental variogram of the reliability (per-pose) kernel, as the
// builder measured it, beside the curve the model fitted (the paper's Fig. 3). The model does not
// store the samples' poses, so the pair cloud is measured again on the prepared samples
// (prepare_samples of the model's manifest: Model::manifest_text), with the builder's rules
// (pose_kernel.hpp for the pairwise kernel, geostat's binning for the paper's scalar).

#include <Eigen/Core>
#include <vector>

#include "gmi/geostat/model.hpp"
#include "gmi/runtime/model.hpp"
#include "gmi/interp/sample_set.hpp"

namespace gmi::interp {

struct FrameVariogram {
  int frame = 0;
  // true: the pairwise kernel (gamma_ij = D_ij^2 / 2 of the trend residuals of the body joint
  // positions, units^2); false: the paper's scalar (gamma_ij = (r_i - r_j)^2 / 2 of the pose
  // distance's trend residuals).
  bool pairwise = true;
  // The pair cloud: every pair i < j of the model's samples (indices into model.sample_names())
  // at distance h > 0, normalized control units.
  Eigen::VectorXi pair_i, pair_j;
  Eigen::VectorXd pair_h, pair_gamma;
  // Bins over (0, h_max / 2] (h_max: the largest pair distance), gstat's upper-inclusive rule.
  double h_max = 0;
  Eigen::VectorXd bin_center, bin_count;
  // This frame's own estimate per bin (pairwise: the mean of gamma_ij; scalar: the builder's
  // Cressie-Hawkins estimate); 0 where the bin is empty.
  Eigen::VectorXd bin_gamma;
  // The estimate the model was fitted to: pairwise, the bins of frames t +- pool pooled with
  // triangular weights (equal to bin_gamma when pool = 0); scalar, bin_gamma.
  Eigen::VectorXd fitted_to;
  // The model's kernel at this frame in the data's units (kernel_series.hpp).
  geostat::VariogramModel fitted;
};

// Throws gmi::Error when the frame is outside the model, when a sample of the model is missing
// from `samples` (names), or when the samples' frame count differs from the model's (samples
// prepared from another manifest).
FrameVariogram frame_variogram(const SampleSet& samples, const Model& model, int frame);

}  // namespace gmi::interp
