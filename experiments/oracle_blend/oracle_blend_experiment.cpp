// Experiment of issue 10 (not a timing benchmark): what can any blend of the samples reach? An
// oracle bound for the reach acceptance (per-pose MAX and RMSE <= 0.7x rbf over all targets and in
// every rho region).
//
// Every mode gmi has synthesizes, per aligned frame, an affine combination of the aligned samples'
// pose vectors (PoseLayout: root state, rotation vectors relative to the reference, timing), decoded
// by the Synthesizer. The oracle picks those weights knowing the truth: for each target c (the
// demo's: 16 clips, eval::uniform_controls(per-pose model, 500, seed)) the noise-free clip of the
// generator (gen::reach_motion without noise) is aligned to the samples' reference as the samples
// are (interp::align_clip: the same DTW and pose distance), and the weights w (sum 1, any sign)
// are fitted to its pose vectors, in two metrics:
//   pose:   linear least squares in the pose vector, the root's floor and height in cm, each
//           rotation vector (and the heading) in radians times a lever (cm): the largest distance
//           from the joint to a joint below it in the reference's pose at that frame (the root:
//           to any joint; at least 5 cm). The timing channel is not fitted (it gets the weights).
//   joints: nonlinear least squares of the canonical positions of every joint (cm) after
//           decoding (Gauss-Newton with Levenberg damping from the pose oracle's weights).
// each per aligned frame (one w per frame, like per-pose) and time-invariant (one w for all
// frames, least squares over all frames, like rbf and blend-space). The weighted pose vectors go
// through Synthesizer::synthesize_poses of the per-pose model (warp, decode, placement: the modes'
// path; the reach family has no foot locking), so only the weights differ from a mode's.
//
// Judged as gmi demo judges: the control error ||c - c_hat|| (the family's extractor, turn deg /
// height cm) and the right hand's 3D distance from the target at the last frame (cm), MAX / RMSE
// over all targets and within rho >= 0.9 / 0.8 / 0.7 (rho of the demo's per-pose model), beside
// per-pose and rbf plain and aimed from eval::compare_modes on the same targets (the demo's rows),
// and Pearson(error, rho) per row. Then where per-pose loses against the joints oracle: the RMS
// joint position error (cm) per tenth of the aligned timeline and per joint at the last frame.
// Also, at the last aligned frame, how the per-frame joints oracle's weights differ from per-pose's
// effective weights b(c) (the universal kriging weights of its prediction, recovered as the least
// squares solution of V^T b = per-pose's pose vector, whose residual is printed; Synthesizer::
// weights is the reliability kernel's ordinary kriging, not these): mean L1 distance, mean sum of
// negative weights, mean weight on the 4 samples nearest c (normalized control units of the
// per-pose model).
// Then how far the weights must move from per-pose's to buy accuracy: at the last frame (the only
// one both judges see) the joints oracle pulled towards b(c) by mu ||w - b||^2 (mu in cm^2, the
// other frames per-pose's), hand 3D per region, mean |w - b|_1 and negative mass, for mu from
// infinity (per-pose itself) down to 0.1.
// noise scale (default 1, gen::ReachSettings::noise_scale): 0 gives samples that are their own
// noise-free truths (what the blends lose to the samples' noise).
//   build/release/experiments/oracle_blend/gmi_experiment_oracle_blend [first seed, default 1] [seeds, default 1]
//       [noise scale, default 1]

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "gmi/eval/compare.hpp"
#include "gmi/eval/evaluate.hpp"
#include "gmi/gen/family.hpp"
#include "gmi/gen/reach.hpp"
#include "gmi/runtime/aim.hpp"
#include "gmi/runtime/extract.hpp"
#include "gmi/runtime/synthesizer.hpp"
#include "reach_family.hpp"
#include "region_table.hpp"
#include "weight_fit.hpp"

namespace fs = std::filesystem;

namespace {

struct OracleJudge {
  double control = 0, hand = 0;
};

// Per-channel weights of the pose metric at frame t (see the header).
Eigen::VectorXd oracle_channel_weights(const gmi::Model& m, int t) {
  const gmi::Skeleton& sk = *m.skeleton();
  const Eigen::MatrixX3d p = gmi::joint_positions(m.reference_motion(), t);
  const int J = sk.size();
  auto lever = [&](int j) {
    double L = 0;
    for (int d = 0; d < J; ++d) {
      bool below = j == m.body_root() && d != j;
      for (int a = sk.parent(d); a >= 0 && !below; a = sk.parent(a)) below = a == j;
      if (below) L = std::max(L, (p.row(d) - p.row(j)).norm());
    }
    return std::max(L, 5.0);
  };
  const gmi::PoseLayout layout = m.layout();
  Eigen::VectorXd w = Eigen::VectorXd::Zero(layout.channels());
  w[gmi::PoseLayout::kFloor0] = w[gmi::PoseLayout::kFloor1] = w[gmi::PoseLayout::kHeight] = 1;
  w[gmi::PoseLayout::kHeading] = lever(m.body_root());
  for (int k = 0; k < layout.rotation_joints(); ++k)
    w.segment<3>(layout.rotation(k)).setConstant(lever(m.rotation_joints()[k]));
  return w;  // timing: 0
}

// Affine least squares: w = e_0 + Z x (Z's columns e_i - e_0) minimizing ||A w - b||.
Eigen::VectorXd oracle_affine_lsq(const Eigen::MatrixXd& A, const Eigen::VectorXd& b) {
  const int N = static_cast<int>(A.cols());
  Eigen::MatrixXd AZ = A.rightCols(N - 1).colwise() - A.col(0);
  const Eigen::VectorXd x = AZ.completeOrthogonalDecomposition().solve(b - A.col(0));
  Eigen::VectorXd w(N);
  w.tail(N - 1) = x;
  w[0] = 1 - x.sum();
  return w;
}

// Gauss-Newton (Levenberg damping) on joint positions over frames [t0, t1] with one weight vector:
// residual r(w) = positions(sum_i w_i V_t row i) - target_t for each frame, stacked; with a prior,
// cost ||r||^2 + mu ||w - prior||^2 (mu in cm^2).
Eigen::VectorXd oracle_joint_fit(gmi::bench::AlignedPoser& poser,
                                 const std::vector<Eigen::MatrixXd>& V,
                                 const std::vector<Eigen::VectorXd>& target, int t0, int t1,
                                 Eigen::VectorXd w, const Eigen::VectorXd* prior = nullptr,
                                 double mu = 0) {
  const int F = static_cast<int>(target[0].size());
  Eigen::VectorXd pos(F), q;
  auto residual = [&](const Eigen::VectorXd& ww, Eigen::VectorXd& out) {
    for (int t = t0; t <= t1; ++t) {
      q = V[t].transpose() * ww;
      poser.positions(t, q, pos);
      out.segment(F * (t - t0), F) = pos - target[t];
    }
  };
  return gmi::bench::fit_blend_weights(residual, F * (t1 - t0 + 1), std::move(w), prior, mu);
}

// The convex joints oracle: as oracle_joint_fit with w >= 0 (a blend without extrapolation).
// Projected Gauss-Newton: each step solves the linearized problem on the simplex by accelerated
// projected gradient (FISTA), then halves the step until the cost falls.
Eigen::VectorXd oracle_convex_joint_fit(gmi::bench::AlignedPoser& poser,
                                        const std::vector<Eigen::MatrixXd>& V,
                                        const std::vector<Eigen::VectorXd>& target, int t0, int t1,
                                        Eigen::VectorXd w) {
  const int F = static_cast<int>(target[0].size());
  w = gmi::bench::simplex_projection(w);
  Eigen::VectorXd pos(F), q;
  auto residual = [&](const Eigen::VectorXd& ww, Eigen::VectorXd& out) {
    for (int t = t0; t <= t1; ++t) {
      q = V[t].transpose() * ww;
      poser.positions(t, q, pos);
      out.segment(F * (t - t0), F) = pos - target[t];
    }
  };
  return gmi::bench::fit_convex_weights(residual, F * (t1 - t0 + 1), std::move(w));
}

struct OracleRow {
  std::string name;
  Eigen::VectorXd control, hand;
};

}  // namespace

int main(int argc, char** argv) {
  const int first = argc > 1 ? std::atoi(argv[1]) : 1;
  const int seeds = argc > 2 ? std::atoi(argv[2]) : 1;
  const double noise_scale = argc > 3 ? std::atof(argv[3]) : 1.0;
  for (int seed = first; seed < first + seeds; ++seed) {
    const gmi::bench::ReachFamily family =
        gmi::bench::demo_reach_family("gmi_experiment_oracle_blend", seed, noise_scale);
    const fs::path& dir = family.dir;
    const gmi::gen::ReachSettings& rs = family.settings;
    const gmi::SampleSet& samples = family.samples;
    gmi::SilentProgress quiet;
    // The demo's comparison (eval::compare_modes as gmi demo calls it), per-pose and rbf only.
    gmi::eval::CompareSettings cs;
    cs.modes = {gmi::Mode::PerPose, gmi::Mode::Rbf};
    cs.evaluations = 500;
    cs.seed = rs.seed;
    cs.per_pose_anisotropy = true;
    const int hand = samples.skeleton->index(std::string(gmi::gen::reach_hand_joint));
    cs.accuracy.truth = [&rs, hand](const gmi::Motion& m, const Eigen::VectorXd& c) {
      const Eigen::MatrixX3d p = gmi::joint_positions(m, m.frames - 1);
      return (p.row(hand).transpose() - gmi::gen::reach_target(rs.radius, c[0], c[1])).norm();
    };
    cs.aim = gmi::interp::AimSettings{};
    const gmi::eval::Comparison cmp = gmi::eval::compare_modes(samples.manifest, samples, cs, quiet);
    const auto& model = cmp.models[0];
    const Eigen::VectorXd& rho = cmp.rho;
    const int S = static_cast<int>(cmp.controls.rows());
    const int N = samples.size(), T = samples.frames();
    const int J = samples.skeleton->size(), F = 3 * J;

    gmi::Synthesizer syn(model);
    gmi::Synthesizer syn_rbf(cmp.models[1]);
    gmi::bench::AlignedPoser poser(syn);
    std::vector<Eigen::VectorXd> cw(T);
    for (int t = 0; t < T; ++t) cw[t] = oracle_channel_weights(*model, t);
    auto judge = [&](const gmi::Motion& m, const Eigen::VectorXd& c) {
      OracleJudge e;
      const Eigen::VectorXd ch = gmi::extract_control(m, model->extractor(), model->body_root());
      e.control = gmi::interp::control_difference(model->extractor(), ch, c).norm();
      const gmi::Vec3 p = gmi::joint_positions(m, m.frames - 1).row(hand).transpose();
      e.hand = (p - gmi::gen::reach_target(rs.radius, c[0], c[1])).norm();
      return e;
    };

    enum { kPoseFrame, kPoseStatic, kJointFrame, kJointStatic, kConvexFrame, kConvexStatic,
           kOracles };
    const char* names[kOracles] = {"oracle pose, per frame", "oracle pose, time-invariant",
                                   "oracle joints, per frame", "oracle joints, time-invariant",
                                   "convex joints, per frame", "convex joints, time-invar."};
    std::vector<OracleRow> orows(kOracles);
    for (int k = 0; k < kOracles; ++k) {
      orows[k].name = names[k];
      orows[k].control.resize(S);
      orows[k].hand.resize(S);
    }
    Eigen::VectorXd truth_check(S), pp_check(S);
    const std::vector<double> kMu = {INFINITY, 1e5, 1e4, 1e3, 1e2, 10, 1, 0.1};
    std::vector<OracleRow> mu_rows(kMu.size());
    std::vector<double> mu_l1(kMu.size(), 0.0), mu_neg(kMu.size(), 0.0);
    for (std::size_t k = 0; k < kMu.size(); ++k) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "mu %g cm^2", kMu[k]);
      mu_rows[k].name = std::isinf(kMu[k]) ? std::string("mu inf (per-pose)") : std::string(buf);
      mu_rows[k].control.resize(S);
      mu_rows[k].hand.resize(S);
    }
    // Squared joint errors per frame (all joints) and per joint at the last frame, summed over
    // targets: per-pose, the per-frame oracles (pose, joints), rbf, the time-invariant oracles.
    constexpr int kV = 8;
    const char* vnames[kV] = {"per-pose", "oracle pose, per frame", "oracle joints, per frame",
                              "rbf", "oracle pose, time-invariant",
                              "oracle joints, time-invariant", "convex joints, per frame",
                              "convex joints, time-invariant"};
    Eigen::MatrixXd frame_sq = Eigen::MatrixXd::Zero(T, kV), joint_sq = Eigen::MatrixXd::Zero(J, kV);
    // Weights at the last frame: per-pose's b(c) against the joints oracle's.
    double b_check = 0, l1 = 0, neg_b = 0, neg_w = 0, near_b = 0, near_w = 0;
    Eigen::VectorXd b(N);
    // The frames' weights' spread: mean over targets of max |w_i| at the last frame.
    double wmax_pose = 0, wmax_joint = 0;
    std::vector<Eigen::VectorXd> target(T, Eigen::VectorXd(F));
    Eigen::MatrixXd P(samples.channels(), T);
    Eigen::VectorXd pos(F), q(samples.channels());
    for (int s = 0; s < S; ++s) {
      const Eigen::VectorXd c = cmp.controls.row(s).transpose();
      const gmi::Motion truth = gmi::gen::reach_motion(rs, c[0], c[1], std::nullopt);
      const gmi::AlignedClip a = gmi::align_clip(samples, truth, "truth");
      for (int t = 0; t < T; ++t) poser.positions(t, a.values.row(t).transpose(), target[t]);
      truth_check[s] = judge(syn.synthesize_poses(a.values.transpose()), c).hand;
      // Pose metric, per frame and time-invariant.
      std::vector<Eigen::VectorXd> wf(T);
      Eigen::MatrixXd Abig(T * samples.channels(), N);
      Eigen::VectorXd bbig(T * samples.channels());
      for (int t = 0; t < T; ++t) {
        const Eigen::MatrixXd A = cw[t].asDiagonal() * samples.values[t].transpose();
        const Eigen::VectorXd b = cw[t].asDiagonal() * a.values.row(t).transpose();
        wf[t] = oracle_affine_lsq(A, b);
        Abig.middleRows(t * samples.channels(), samples.channels()) = A;
        bbig.segment(t * samples.channels(), samples.channels()) = b;
      }
      const Eigen::VectorXd ws = oracle_affine_lsq(Abig, bbig);
      // Joints metric from the pose oracle's weights.
      std::vector<Eigen::VectorXd> wj(T);
      for (int t = 0; t < T; ++t) wj[t] = oracle_joint_fit(poser, samples.values, target, t, t, wf[t]);
      const Eigen::VectorXd wjs = oracle_joint_fit(poser, samples.values, target, 0, T - 1, ws);
      std::vector<Eigen::VectorXd> wc(T);
      for (int t = 0; t < T; ++t)
        wc[t] = oracle_convex_joint_fit(poser, samples.values, target, t, t, wf[t]);
      const Eigen::VectorXd wcs =
          oracle_convex_joint_fit(poser, samples.values, target, 0, T - 1, ws);
      wmax_pose += wf[T - 1].cwiseAbs().maxCoeff() / S;
      wmax_joint += wj[T - 1].cwiseAbs().maxCoeff() / S;
      auto run = [&](int k, auto weight_of) {
        for (int t = 0; t < T; ++t) P.col(t) = samples.values[t].transpose() * weight_of(t);
        const OracleJudge e = judge(syn.synthesize_poses(P), c);
        orows[k].control[s] = e.control;
        orows[k].hand[s] = e.hand;
      };
      run(kPoseFrame, [&](int t) { return wf[t]; });
      run(kPoseStatic, [&](int) { return ws; });
      run(kJointFrame, [&](int t) { return wj[t]; });
      run(kJointStatic, [&](int) { return wjs; });
      run(kConvexFrame, [&](int t) { return wc[t]; });
      run(kConvexStatic, [&](int) { return wcs; });
      // Per-pose's own aligned poses against the truth's, and the per-frame oracles'.
      syn.set_control(c);
      syn_rbf.set_control(c);
      for (int t = 0; t < T; ++t) {
        for (int v = 0; v < kV; ++v) {
          if (v == 0) syn.pose_vector(t, q);
          else if (v == 3) syn_rbf.pose_vector(t, q);
          else
            q = samples.values[t].transpose() *
                (v == 1   ? wf[t]
                 : v == 2 ? wj[t]
                 : v == 4 ? ws
                 : v == 5 ? wjs
                 : v == 6 ? wc[t]
                          : wcs);
          poser.positions(t, q, pos);
          const Eigen::VectorXd d = pos - target[t];
          frame_sq(t, v) += d.squaredNorm() / J;
          if (t == T - 1)
            for (int j = 0; j < J; ++j) joint_sq(j, v) += d.segment<3>(3 * j).squaredNorm();
        }
      }
      {
        syn.pose_vector(T - 1, q);
        const Eigen::MatrixXd Vt = samples.values[T - 1].transpose();
        b = Vt.completeOrthogonalDecomposition().solve(q);
        b_check = std::max(b_check, (Vt * b - q).cwiseAbs().maxCoeff());
        const Eigen::VectorXd& w = wj[T - 1];
        l1 += (w - b).cwiseAbs().sum() / S;
        neg_b += b.cwiseMin(0.0).sum() / S;
        neg_w += w.cwiseMin(0.0).sum() / S;
        Eigen::VectorXd dist(N);
        for (int i = 0; i < N; ++i)
          dist[i] = (c.cwiseQuotient(model->scales()) - model->points().row(i).transpose()).norm();
        std::vector<int> order(N);
        for (int i = 0; i < N; ++i) order[i] = i;
        std::sort(order.begin(), order.end(), [&](int x, int y) { return dist[x] < dist[y]; });
        for (int k = 0; k < 4; ++k) {
          near_b += b[order[k]] / S;
          near_w += w[order[k]] / S;
        }
      }
      {
        // How far the weights must move from per-pose's: at the last frame (the only one the
        // judges see), the joints oracle with a pull mu ||w - b||^2 towards per-pose's b(c); the
        // other frames per-pose's.
        Eigen::MatrixXd Ppp(samples.channels(), T);
        for (int t = 0; t < T; ++t) syn.pose_vector(t, Ppp.col(t));
        for (std::size_t k = 0; k < kMu.size(); ++k) {
          const Eigen::VectorXd w = std::isinf(kMu[k]) ? b
                                    : oracle_joint_fit(poser, samples.values, target, T - 1,
                                                       T - 1, b, &b, kMu[k]);
          Ppp.col(T - 1) = samples.values[T - 1].transpose() * w;
          const OracleJudge e = judge(syn.synthesize_poses(Ppp), c);
          mu_rows[k].control[s] = e.control;
          mu_rows[k].hand[s] = e.hand;
          mu_l1[k] += (w - b).cwiseAbs().sum() / S;
          mu_neg[k] += w.cwiseMin(0.0).sum() / S;
        }
      }
      pp_check[s] = judge(syn.synthesize(c), c).hand;
    }

    std::printf("## seed %d: %d samples, %d aligned frames, %d targets\n", seed, N, T, S);
    std::printf("self-checks: the aligned truth decoded, hand 3D MAX %.2e cm; per-pose re-judged "
                "here vs compare_modes, max |difference| %.2e cm\n",
                truth_check.maxCoeff(), [&] {
                  for (const auto& r : cmp.rows)
                    if (r.mode == gmi::Mode::PerPose && !r.aimed)
                      return (pp_check - r.accuracy.truth_errors).cwiseAbs().maxCoeff();
                  return -1.0;
                }());
    std::printf("mean over targets of max |w_i| at the last frame: pose oracle %.2f, joints "
                "oracle %.2f\n",
                wmax_pose, wmax_joint);
    std::printf("last frame, per-pose b(c) against the joints oracle's w (V^T b = per-pose's pose "
                "vector to %.1e): mean |w - b|_1 %.2f; mean negative mass: b %.3f, w %.3f; mean "
                "weight on the 4 nearest samples: b %.2f, w %.2f\n",
                b_check, l1, neg_b, neg_w, near_b, near_w);
    std::vector<OracleRow> rows;
    const Eigen::VectorXd* rbf_control = nullptr;
    const Eigen::VectorXd* rbf_hand = nullptr;
    const Eigen::VectorXd* rbf_control_aim = nullptr;
    const Eigen::VectorXd* rbf_hand_aim = nullptr;
    for (const auto& r : cmp.rows) {
      rows.push_back({std::string(gmi::to_string(r.mode)) + (r.aimed ? " +aim" : ""),
                      r.accuracy.errors, r.accuracy.truth_errors});
      if (r.mode == gmi::Mode::Rbf) {
        (r.aimed ? rbf_control_aim : rbf_control) = &r.accuracy.errors;
        (r.aimed ? rbf_hand_aim : rbf_hand) = &r.accuracy.truth_errors;
      }
    }
    for (const auto& r : orows) rows.push_back(r);
    for (int kind = 0; kind < 2; ++kind) {
      std::printf("\n%s, MAX / RMSE (n) | all | rho >= 0.9 | >= 0.8 | >= 0.7 | Pearson(error, rho)\n",
                  kind == 0 ? "control error (turn deg, height cm)" : "hand 3D (cm)");
      for (const auto& r : rows) {
        const Eigen::VectorXd& e = kind == 0 ? r.control : r.hand;
        std::printf("%-30s%s | %5.2f\n", r.name.c_str(), gmi::bench::region_cells(e, rho).c_str(),
                    gmi::pearson(e, rho));
      }
      std::printf("ratio to rbf (plain; +aim rows to rbf +aim), MAX / RMSE | all | >= 0.9 | "
                  ">= 0.8 | >= 0.7 (acceptance: <= 0.70)\n");
      for (const auto& r : rows) {
        const bool aimed = r.name.find("+aim") != std::string::npos;
        const Eigen::VectorXd& ref = kind == 0 ? *(aimed ? rbf_control_aim : rbf_control)
                                               : *(aimed ? rbf_hand_aim : rbf_hand);
        std::printf(
            "%-30s%s\n", r.name.c_str(),
            gmi::bench::region_ratio_cells(kind == 0 ? r.control : r.hand, ref, rho).c_str());
      }
    }
    std::printf("\nThe joints oracle at the last frame pulled towards per-pose's b(c) by mu ||w - "
                "b||^2 (other frames per-pose's). hand 3D MAX / RMSE (n) | all | rho >= 0.9 | "
                ">= 0.8 | >= 0.7 | Pearson | mean |w - b|_1 | mean negative mass; then the ratio "
                "to rbf\n");
    for (std::size_t k = 0; k < kMu.size(); ++k)
      std::printf("%-20s%s | %5.2f | %5.2f | %6.3f\n", mu_rows[k].name.c_str(),
                  gmi::bench::region_cells(mu_rows[k].hand, rho).c_str(),
                  gmi::pearson(mu_rows[k].hand, rho), mu_l1[k], mu_neg[k]);
    for (std::size_t k = 0; k < kMu.size(); ++k)
      std::printf("%-20s%s\n", mu_rows[k].name.c_str(),
                  gmi::bench::region_ratio_cells(mu_rows[k].hand, *rbf_hand, rho).c_str());
    std::printf("\nRMS joint position error (cm, all joints, aligned poses against the aligned "
                "truth's) over targets, per tenth of the aligned timeline and over all frames:");
    for (int v = 0; v < kV; ++v) std::printf("%s %s", v ? " |" : "", vnames[v]);
    std::printf("\n");
    for (int d = 0; d <= 10; ++d) {
      const int a = d < 10 ? d * T / 10 : 0, e = d < 10 ? (d + 1) * T / 10 : T;
      Eigen::VectorXd sum = Eigen::VectorXd::Zero(kV);
      for (int t = a; t < e; ++t) sum += frame_sq.row(t).transpose();
      sum /= static_cast<double>(S) * (e - a);
      if (d < 10) std::printf("  frames %3d-%3d:", a, e - 1);
      else std::printf("  all frames:    ");
      for (int v = 0; v < kV; ++v) std::printf(" %6.2f%s", std::sqrt(sum[v]), v + 1 < kV ? " |" : "\n");
    }
    std::printf("RMS position error (cm) per joint at the last frame:");
    for (int v = 0; v < kV; ++v) std::printf("%s %s", v ? " |" : "", vnames[v]);
    std::printf("\n");
    for (int j = 0; j < J; ++j) {
      std::printf("  %-14s", samples.skeleton->joint(j).name.c_str());
      for (int v = 0; v < kV; ++v)
        std::printf(" %6.2f%s", std::sqrt(joint_sq(j, v) / S), v + 1 < kV ? " |" : "\n");
    }
    std::fflush(stdout);
    fs::remove_all(dir);
  }
  return 0;
}
