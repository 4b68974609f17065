#pragma once
// Joint positions of aligned pose vectors, and the fit of affine blend weights to joint
// positions shared by the experiments of issue 10 (the oracle's joints fit, the position fit).

#include <Eigen/Dense>
#include <algorithm>
#include <functional>
#include <vector>

#include "gmi/runtime/synthesizer.hpp"
#include "gmi/motion/motion.hpp"

namespace gmi::bench {

// Canonical positions (3 per joint, skeleton order) of a pose vector at an aligned frame, decoded
// as the synthesizer decodes it (Synthesizer::aligned_pose, then forward kinematics).
struct AlignedPoser {
  const Synthesizer* syn = nullptr;
  const Skeleton* skel = nullptr;
  std::vector<Vec3> lt, gp;
  std::vector<Quat> lr;
  explicit AlignedPoser(const Synthesizer& s) : syn(&s), skel(s.model().skeleton().get()) {
    lt.resize(skel->size());
    gp.resize(skel->size());
    lr.resize(skel->size());
  }
  void positions(int t, const Eigen::Ref<const Eigen::VectorXd>& q,
                 Eigen::Ref<Eigen::VectorXd> out) {
    syn->aligned_pose(t, q, lt.data(), lr.data());
    forward_kinematics(*skel, lt.data(), lr.data(), gp.data());
    for (int j = 0; j < skel->size(); ++j) out.segment<3>(3 * j) = gp[j];
  }
};

// Gauss-Newton with Levenberg damping over weights w whose sum stays that of the start (w_0 takes
// the opposite of the others' steps): minimizes ||r(w)||^2, plus mu ||w - prior||^2 with a prior,
// where residual(w, r) fills r (R entries). The Jacobian by forward differences (h = 1e-6); at
// most 20 steps of up to 8 damping tries each; stops early when a step gains less than 1e-10 of
// the cost, or when no try lowers it.
inline Eigen::VectorXd fit_blend_weights(
    const std::function<void(const Eigen::VectorXd&, Eigen::VectorXd&)>& residual, Eigen::Index R,
    Eigen::VectorXd w, const Eigen::VectorXd* prior = nullptr, double mu = 0) {
  const auto N = w.size();
  Eigen::VectorXd r(R), r2(R);
  Eigen::MatrixXd Jm(R, N - 1);
  auto penalty = [&](const Eigen::VectorXd& ww) {
    return prior ? mu * (ww - *prior).squaredNorm() : 0.0;
  };
  residual(w, r);
  double cost = r.squaredNorm() + penalty(w), lambda = 1e-3;
  const double h = 1e-6;
  for (int it = 0; it < 20; ++it) {
    for (Eigen::Index i = 1; i < N; ++i) {
      Eigen::VectorXd wi = w;
      wi[i] += h;
      wi[0] -= h;
      residual(wi, r2);
      Jm.col(i - 1) = (r2 - r) / h;
    }
    Eigen::MatrixXd JtJ = Jm.transpose() * Jm;
    Eigen::VectorXd g = Jm.transpose() * r;
    if (prior) {
      const Eigen::VectorXd d = w - *prior;
      g += mu * (d.tail(N - 1).array() - d[0]).matrix();
      JtJ += mu * (Eigen::MatrixXd::Identity(N - 1, N - 1) + Eigen::MatrixXd::Ones(N - 1, N - 1));
    }
    bool improved = false;
    for (int tries = 0; tries < 8 && !improved; ++tries) {
      Eigen::MatrixXd Hm = JtJ;
      Hm.diagonal().array() += lambda * (JtJ.diagonal().array() + 1e-9);
      const Eigen::VectorXd dx = -Hm.ldlt().solve(g);
      Eigen::VectorXd wn = w;
      wn.tail(N - 1) += dx;
      wn[0] -= dx.sum();
      residual(wn, r2);
      const double c2 = r2.squaredNorm() + penalty(wn);
      if (c2 < cost) {
        improved = true;
        const bool small = cost - c2 < 1e-10 * cost;
        w = wn;
        r = r2;
        cost = c2;
        lambda = std::max(lambda / 10, 1e-9);
        if (small) return w;
      } else {
        lambda *= 10;
      }
    }
    if (!improved) break;
  }
  return w;
}

}  // namespace gmi::bench
