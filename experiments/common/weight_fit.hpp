#pragma once
// Joint positions of aligned pose vectors, and the fits of blend weights to joint positions
// shared by the experiments: affine weights (issue 10: the oracle's joints fit, the position fit)
// and convex ones (the convex oracles of oracle_blend and style_axis).

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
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

// Euclidean projection onto the simplex {w >= 0, sum w = 1}.
inline Eigen::VectorXd simplex_projection(const Eigen::VectorXd& v) {
  std::vector<double> u(v.data(), v.data() + v.size());
  std::sort(u.begin(), u.end(), std::greater<double>());
  double cum = 0, theta = 0;
  for (std::size_t k = 0; k < u.size(); ++k) {
    cum += u[k];
    const double th = (cum - 1) / static_cast<double>(k + 1);
    if (u[k] - th > 0) theta = th;
  }
  return (v.array() - theta).cwiseMax(0.0).matrix();
}

// What the two convex oracles chose differently (oracle_blend: the defaults; style_axis: 25
// steps, 200 FISTA iterations, tolerance 1e-8, the exact largest eigenvalue).
struct ConvexFitSettings {
  int steps = 30;               // Gauss-Newton steps at most
  int fista = 300;              // FISTA iterations per step
  double tolerance = 1e-10;     // stop when a step gains less than this share of the cost
  bool power_iteration = true;  // H's largest eigenvalue by 30 power iterations from a random
                                // start (Eigen's Random), else by Eigen's eigensolver
};

// Convex weights w (>= 0, sum 1, from a start on the simplex) minimizing ||r(w)||^2, where
// residual(w, r) fills r (R entries): projected Gauss-Newton, the Jacobian by forward differences
// (h = 1e-6), each step's linearized problem m(x) = ||r + J (x - w)||^2 solved on the simplex by
// accelerated projected gradient (FISTA, step 1 / the largest eigenvalue of J'J), then the step
// halved (up to 10 times) until the cost falls; stops when no try lowers it.
inline Eigen::VectorXd fit_convex_weights(
    const std::function<void(const Eigen::VectorXd&, Eigen::VectorXd&)>& residual, Eigen::Index R,
    Eigen::VectorXd w, const ConvexFitSettings& settings = {}) {
  const auto N = w.size();
  Eigen::VectorXd r(R), r2(R);
  Eigen::MatrixXd Jm(R, N);
  residual(w, r);
  double cost = r.squaredNorm();
  const double h = 1e-6;
  for (int it = 0; it < settings.steps; ++it) {
    for (Eigen::Index i = 0; i < N; ++i) {
      Eigen::VectorXd wi = w;
      wi[i] += h;
      residual(wi, r2);
      Jm.col(i) = (r2 - r) / h;
    }
    const Eigen::MatrixXd H = Jm.transpose() * Jm;
    const Eigen::VectorXd g0 = Jm.transpose() * r;  // gradient of the model at w, halved
    double L = 0;
    if (settings.power_iteration) {
      Eigen::VectorXd z = Eigen::VectorXd::Random(N).cwiseAbs();
      for (int k = 0; k < 30; ++k) {
        z = H * z;
        L = z.norm();
        if (!(L > 0)) break;
        z /= L;
      }
    } else {
      L = H.selfadjointView<Eigen::Lower>().eigenvalues().maxCoeff();
    }
    if (!(L > 0)) break;
    Eigen::VectorXd x = w, y = w, xprev = w;
    double tk = 1;
    for (int k = 0; k < settings.fista; ++k) {
      xprev = x;
      x = simplex_projection(y - (H * (y - w) + g0) / L);
      const double tn = 0.5 * (1 + std::sqrt(1 + 4 * tk * tk));
      y = x + ((tk - 1) / tn) * (x - xprev);
      tk = tn;
    }
    double step = 1;
    bool improved = false;
    for (int tries = 0; tries < 10 && !improved; ++tries, step /= 2) {
      const Eigen::VectorXd wn = w + step * (x - w);
      residual(wn, r2);
      const double c2 = r2.squaredNorm();
      if (c2 < cost) {
        improved = true;
        const bool small = cost - c2 < settings.tolerance * cost;
        w = wn;
        r = r2;
        cost = c2;
        if (small) return w;
      }
    }
    if (!improved) break;
  }
  return w;
}

}  // namespace gmi::bench
