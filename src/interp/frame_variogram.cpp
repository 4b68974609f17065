#include "gmi/interp/frame_variogram.hpp"

#include <algorithm>
#include <cmath>

#include "gmi/align/root.hpp"
#include "gmi/core/error.hpp"
#include "gmi/geostat/trend.hpp"
#include "gmi/geostat/variogram.hpp"
#include "gmi/runtime/kernel_series.hpp"

namespace gmi::interp {

namespace {

// The model's samples as rows of the sample set (by name).
std::vector<int> model_rows(const SampleSet& samples, const Model& model) {
  std::vector<int> rows;
  for (const std::string& name : model.sample_names()) {
    const auto it = std::find(samples.names.begin(), samples.names.end(), name);
    if (it == samples.names.end())
      fail("sample '" + name + "'", "is in the model but not in the prepared samples",
           "prepare the samples from the model's own manifest");
    rows.push_back(static_cast<int>(it - samples.names.begin()));
  }
  return rows;
}

// N x 3B body joint positions of the rows at aligned frame t (the pairwise kernel's features, as
// the builder measures them: canonical frame, file units).
Eigen::MatrixXd body_positions(const SampleSet& s, const std::vector<int>& rows, int t) {
  const std::vector<int> body = align::body_joints(*s.skeleton, s.body_root);
  Eigen::MatrixXd f(static_cast<Eigen::Index>(rows.size()),
                    3 * static_cast<Eigen::Index>(body.size()));
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const Eigen::MatrixX3d p = joint_positions(s.aligned[static_cast<std::size_t>(rows[k])], t);
    for (std::size_t b = 0; b < body.size(); ++b)
      f.block<1, 3>(static_cast<Eigen::Index>(k), 3 * static_cast<Eigen::Index>(b)) =
          p.row(body[b]);
  }
  return f;
}

// The sample pairs at a positive distance and their bins (the builder's rule: bin b =
// ceil(h / h_step), 1..nb; -1 outside); fills out's h_max, bin centres, bin counts and pairs.
struct Pairs {
  std::vector<int> i, j, bin;
};

Pairs pairs_and_bins(const Eigen::MatrixXd& u, int nb, FrameVariogram& out) {
  const Eigen::Index N = u.rows();
  for (Eigen::Index i = 0; i < N; ++i)
    for (Eigen::Index j = i + 1; j < N; ++j)
      out.h_max = std::max(out.h_max, (u.row(i) - u.row(j)).norm());
  const double h_step = out.h_max / (2.0 * nb);
  out.bin_center.resize(nb);
  out.bin_count = Eigen::VectorXd::Zero(nb);
  for (int b = 0; b < nb; ++b) out.bin_center[b] = (b + 0.5) * h_step;
  Pairs pairs;
  std::vector<double> ph;
  for (Eigen::Index i = 0; i < N; ++i)
    for (Eigen::Index j = i + 1; j < N; ++j) {
      const double h = (u.row(i) - u.row(j)).norm();
      if (h <= 0) continue;
      pairs.i.push_back(static_cast<int>(i));
      pairs.j.push_back(static_cast<int>(j));
      ph.push_back(h);
      const double b = std::ceil(h / h_step);
      pairs.bin.push_back(b >= 1 && b <= nb ? static_cast<int>(b) - 1 : -1);
      if (pairs.bin.back() >= 0) out.bin_count[pairs.bin.back()] += 1;
    }
  const Eigen::Index P = static_cast<Eigen::Index>(ph.size());
  out.pair_i = Eigen::Map<Eigen::VectorXi>(pairs.i.data(), P);
  out.pair_j = Eigen::Map<Eigen::VectorXi>(pairs.j.data(), P);
  out.pair_h = Eigen::Map<Eigen::VectorXd>(ph.data(), P);
  out.pair_gamma.resize(P);
  return pairs;
}

// The pairwise kernel's cloud: gamma_ij(t) = |r_i(t) - r_j(t)|^2 / (2 J) and the bin means, for
// the frame and, weighted, for its pool (what the kernel was fitted to).
void pairwise_cloud(const SampleSet& samples, const Model& model, const std::vector<int>& rows,
                    const Pairs& pairs, const geostat::TrendDesign& design, int frame,
                    FrameVariogram& out) {
  const std::vector<int>& pi = pairs.i;
  const std::vector<int>& pj = pairs.j;
  const std::vector<int>& pbin = pairs.bin;
  const Eigen::Index P = static_cast<Eigen::Index>(pi.size());
  const int nb = samples.manifest.variogram.bins;
  auto cloud = [&](int t, Eigen::VectorXd& gamma) {
    const Eigen::MatrixXd r = design.residuals(body_positions(samples, rows, t));
    const double joints = std::max<Eigen::Index>(1, r.cols() / 3);
    gamma.resize(P);
    for (Eigen::Index k = 0; k < P; ++k)
      gamma[k] = 0.5 * (r.row(pi[k]) - r.row(pj[k])).squaredNorm() / joints;
  };
  auto bins_of = [&](const Eigen::VectorXd& gamma) {
    Eigen::VectorXd g = Eigen::VectorXd::Zero(nb);
    for (Eigen::Index k = 0; k < P; ++k)
      if (pbin[k] >= 0) g[pbin[k]] += gamma[k];
    for (int b = 0; b < nb; ++b)
      if (out.bin_count[b] > 0) g[b] /= out.bin_count[b];
    return g;
  };
  cloud(frame, out.pair_gamma);
  out.bin_gamma = bins_of(out.pair_gamma);
  const int w = std::max(0, samples.manifest.variogram.pool);
  const int T = model.frames();
  out.fitted_to = Eigen::VectorXd::Zero(nb);
  double wsum = 0;
  Eigen::VectorXd gamma;
  for (int s = std::max(0, frame - w); s <= std::min(T - 1, frame + w); ++s) {
    const double ws = 1.0 - std::abs(s - frame) / (w + 1.0);
    if (s == frame) {
      out.fitted_to += ws * out.bin_gamma;
    } else {
      cloud(s, gamma);
      out.fitted_to += ws * bins_of(gamma);
    }
    wsum += ws;
  }
  out.fitted_to /= wsum;
}

// The scalar kernel's cloud of the pose scalar's trend residuals at the frame.
void scalar_cloud(const SampleSet& samples, const Model& model, const std::vector<int>& rows,
                  const Pairs& pairs, const geostat::TrendDesign& design, int frame,
                  FrameVariogram& out) {
  const Eigen::MatrixXd& u = model.points();
  const Eigen::Index N = u.rows(), P = static_cast<Eigen::Index>(pairs.i.size());
  Eigen::VectorXd scalar(N);
  for (Eigen::Index k = 0; k < N; ++k)
    scalar[k] = samples.pose_scalar[static_cast<std::size_t>(frame)][rows[k]];
  const Eigen::VectorXd r = design.residuals(scalar);
  for (Eigen::Index k = 0; k < P; ++k)
    out.pair_gamma[k] = 0.5 * std::pow(r[pairs.i[k]] - r[pairs.j[k]], 2);
  geostat::VariogramSettings vs;
  vs.bins = samples.manifest.variogram.bins;
  const geostat::EmpiricalVariogram ev = geostat::PairBinning(u, vs).compute(r);
  out.bin_gamma = ev.gamma;
  out.fitted_to = ev.gamma;
}

}  // namespace

FrameVariogram frame_variogram(const SampleSet& samples, const Model& model, int frame) {
  check_frame(model, frame);
  if (samples.frames() != model.frames())
    fail("prepared samples",
         "have " + std::to_string(samples.frames()) + " aligned frames, the model " +
             std::to_string(model.frames()),
         "prepare the samples from the model's own manifest");
  const std::vector<int> rows = model_rows(samples, model);
  const Eigen::MatrixXd& u = model.points();
  FrameVariogram out;
  out.frame = frame;
  out.pairwise = model.mode() == Mode::PerPose && !samples.manifest.variogram.scalar_kernel &&
                 !samples.manifest.variogram.p_from_scalar &&
                 samples.aligned.size() == samples.names.size();
  out.fitted = model.frame(frame).reliability_variogram;
  out.fitted.theta0 *= model.frame(frame).reliability_sill;
  out.fitted.theta1 *= model.frame(frame).reliability_sill;
  const Pairs pairs = pairs_and_bins(u, samples.manifest.variogram.bins, out);
  const geostat::TrendDesign design(u);
  if (out.pairwise)
    pairwise_cloud(samples, model, rows, pairs, design, frame, out);
  else
    scalar_cloud(samples, model, rows, pairs, design, frame, out);
  return out;
}

}  // namespace gmi::interp
