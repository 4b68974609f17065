// Experiment of issue 10 (not a timing benchmark): blending in global (chain-free) rotation space.
// gmi's pose vector holds each joint's LOCAL rotation relative to the reference's at the same
// aligned frame, v_k = log(R_ref,k(t)^-1 R_k), decoded R_k = R_ref,k exp(v_k) (pose_layout.hpp), so
// a blend of two reaches compounds down the chain (hips, spine, chest, shoulder, elbow, wrist) and
// is not a blend of their bone directions. Here the same blend is done on each joint's GLOBAL
// rotation in the body's canonical frame (the body root's tilt, heading removed, then down the
// chain: G_k = G_parent(k) R_k), relative to the reference's: g_k = log(G_ref,k(t)^-1 G_k), decoded
// G_k = G_ref,k exp(g_k), R_k = G_parent(k)^-1 G_k. (For the body root g = v; relative on the left,
// log(G_k G_ref,k^-1), is the same blend rotated by G_ref,k, so the side does not matter.)
//
// Every mode's prediction of the rotation channels is an affine combination of the samples' pose
// vectors with weights that do not depend on the values (per frame for per-pose; rbf, blend-space
// and trend likewise). For each target c and aligned frame t the effective weights beta_t(c) solve
// [V_t^T; 1^T] beta = [q_t(c); 1] on the rotation channels (V_t: the samples' pose vectors, q_t(c)
// the mode's prediction; least squares, minimum norm; the residual is printed). The global row
// blends the samples' global-relative vectors with beta, converts back to the local-relative
// pose vector (root state and timing channels: the mode's own prediction) and decodes through
// Synthesizer::synthesize_poses (warp, foot handling, placement: the modes' path). The local rows
// are eval::compare_modes' (the demo's, plain and aimed), so they match docs/method.md "Aiming".
// Aimed global rows: interp::aim's Broyden search in (turn, height) around the global
// synthesis (interp::aim_with; run on the local synthesis too as a check against interp::aim).
//
// Printed per seed: self-checks (round trip local -> global -> local; beta's residual; the global
// blend at each sample's control against the sample; the local prediction through
// synthesize_poses against synthesize; the re-judged local rows against compare_modes'); tables of
// MAX / RMSE (n) over all 500 targets and within rho >= 0.9 / 0.8 / 0.7 (rho of the demo's
// per-pose model) of the control error (turn deg, height cm) and of the right hand's 3D distance
// from the noise-free target at the last frame (cm), with Pearson(error, rho); ratios per region
// to rbf local and to rbf global (aimed rows to the aimed rbf); the worst region's ratio; aimed
// targets missing by more than 1e-3 of the ranges; per mode the plain synthesis's signed turn
// error (mean, RMS, RMS at heights 100-125 cm) and height error, local vs global; at the last
// frame, for per-pose and rbf, how far the effective weights put the blend of the samples' hands
// sum_i beta_i hand_i from the target and the decoded hands (local, global) from that blend. Then
// at the last aligned frame the RMS 3D error over targets (cm) of the right arm's joints and of
// all joints, canonical positions of the decoded pose against the aligned noise-free truth's
// (interp::align_clip), local vs global. About 14 s per seed (2 cores, shared).
// "walk": the walk demo's leave-one-out (26 Bandai walks, per-pose and rbf), local vs global:
// pose error, foot sliding, displacement error (about 6 s).
//   build/release/experiments/global_blend/gmi_experiment_global_blend [first seed, default 1] [seeds, default 5]
//   build/release/experiments/global_blend/gmi_experiment_global_blend walk
//       [Bandai folder, default ../shared/data/mocap/bandai-namco-research-motiondataset]

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "gmi/align/contacts.hpp"
#include "gmi/eval/compare.hpp"
#include "gmi/eval/demo.hpp"
#include "gmi/eval/evaluate.hpp"
#include "gmi/metrics/foot_sliding.hpp"
#include "gmi/metrics/motion_metrics.hpp"
#include "gmi/gen/family.hpp"
#include "gmi/gen/reach.hpp"
#include "gmi/runtime/aim.hpp"
#include "gmi/runtime/extract.hpp"
#include "gmi/runtime/synthesizer.hpp"
#include "gmi/math/rotation.hpp"
#include "reach_family.hpp"
#include "region_table.hpp"

namespace fs = std::filesystem;

namespace {

// The global-rotation view of one model's aligned samples (see the header).
class GlobalSpace {
 public:
  // subset: the model's samples (BuildSettings::subset; empty = all of s).
  GlobalSpace(gmi::Synthesizer& syn, const gmi::SampleSet& s, std::vector<int> subset = {})
      : syn_(&syn),
        model_(&syn.model()),
        skel_(model_->skeleton().get()),
        J_(skel_->size()),
        T_(s.frames()),
        N_(subset.empty() ? s.size() : static_cast<int>(subset.size())),
        R_(model_->layout().rotation_joints()) {
    if (subset.empty())
      for (int i = 0; i < s.size(); ++i) subset.push_back(i);
    const gmi::PoseLayout layout = model_->layout();
    rot_of_joint_.assign(static_cast<std::size_t>(J_), -1);
    for (int k = 0; k < R_; ++k)
      rot_of_joint_[static_cast<std::size_t>(model_->rotation_joints()[k])] = k;
    lt_.resize(J_);
    lr_.resize(J_);
    G_.resize(J_);
    gref_.resize(T_);
    lref_.resize(T_);
    gs_.resize(T_);
    pinv_.resize(T_);
    aff_.resize(T_);
    const int C = layout.channels();
    Eigen::VectorXd zero = Eigen::VectorXd::Zero(C), g(3 * R_);
    for (int t = 0; t < T_; ++t) {
      syn.aligned_pose(t, zero, lt_.data(), lr_.data());
      lref_[t] = lr_;
      globals_of(t, zero, gref_[t]);
      gs_[t].resize(N_, 3 * R_);
      Eigen::MatrixXd A(3 * R_ + 1, N_);
      for (int i = 0; i < N_; ++i) {
        const auto v = s.values[t].row(subset[static_cast<std::size_t>(i)]);
        to_global(t, v.transpose(), g);
        gs_[t].row(i) = g.transpose();
        A.col(i).head(3 * R_) = v.segment(layout.first_rotation(), 3 * R_).transpose();
      }
      A.row(3 * R_).setOnes();
      aff_[t] = A;
      pinv_[t] = A.completeOrthogonalDecomposition().pseudoInverse();
    }
  }

  // Global rotations (canonical frame, heading removed) of pose vector q at frame t.
  void globals_of(int t, const Eigen::Ref<const Eigen::VectorXd>& q, std::vector<gmi::Quat>& G) {
    qh_ = q;
    qh_[gmi::PoseLayout::kHeading] = 0;
    syn_->aligned_pose(t, qh_, lt_.data(), lr_.data());
    G.resize(J_);
    for (int j = 0; j < J_; ++j) {
      const int p = skel_->parent(j);
      G[j] = p >= 0 ? (G[p] * lr_[j]).normalized() : lr_[j];
    }
  }

  // Rotation channels of q (3R entries) -> global-relative vectors g (3R entries).
  void to_global(int t, const Eigen::Ref<const Eigen::VectorXd>& q, Eigen::Ref<Eigen::VectorXd> g) {
    globals_of(t, q, G_);
    for (int k = 0; k < R_; ++k) {
      const int j = model_->rotation_joints()[k];
      g.segment<3>(3 * k) = gmi::log_map(gref_[t][j].conjugate() * G_[j]);
    }
  }

  // Global-relative vectors g -> the rotation channels of q (the other channels untouched).
  void from_global(int t, const Eigen::Ref<const Eigen::VectorXd>& g, Eigen::Ref<Eigen::VectorXd> q) {
    const int first = model_->layout().first_rotation();
    const int root = model_->body_root();
    for (int j = 0; j < J_; ++j) {
      const int k = rot_of_joint_[static_cast<std::size_t>(j)];
      const int p = skel_->parent(j);
      if (k >= 0) {
        const gmi::Vec3 gk = g.segment<3>(3 * k);
        G_[j] = (gref_[t][j] * gmi::exp_map(gk)).normalized();
        if (j == root) {
          q.segment<3>(first + 3 * k) = gk;  // G_ref^-1 G = tilt_ref^-1 tilt for the body root
        } else {
          const gmi::Quat local = G_[p].conjugate() * G_[j];
          q.segment<3>(first + 3 * k) = gmi::log_map((lref_[t][j].conjugate() * local).normalized());
        }
      } else {
        // Not blended: the reference's local rotation (and above the body root, its chain).
        G_[j] = p >= 0 ? (G_[p] * lref_[t][j]).normalized() : gref_[t][j];
      }
    }
  }

  // The effective weights of q's rotation channels at frame t (N entries, sum 1); *residual =
  // max(*residual, the largest |[V^T; 1^T] beta - [q; 1]| entry).
  Eigen::VectorXd weights(int t, const Eigen::Ref<const Eigen::VectorXd>& q, double* residual) {
    rhs_.resize(3 * R_ + 1);
    rhs_.head(3 * R_) = q.segment(model_->layout().first_rotation(), 3 * R_);
    rhs_[3 * R_] = 1;
    Eigen::VectorXd beta = pinv_[t] * rhs_;
    if (residual) *residual = std::max(*residual, (aff_[t] * beta - rhs_).cwiseAbs().maxCoeff());
    return beta;
  }

  // The pose vector q (the mode's prediction) with its rotation channels re-blended globally.
  void globalize(int t, Eigen::Ref<Eigen::VectorXd> q, double* residual) {
    const Eigen::VectorXd beta = weights(t, q, residual);
    gb_ = gs_[t].transpose() * beta;
    from_global(t, gb_, q);
  }

  // The whole motion of the current mode at c: local (the mode's pose vectors, through
  // synthesize_poses) or global.
  gmi::Motion synthesize(const Eigen::VectorXd& c, bool global, double* residual) {
    syn_->set_control(c);
    P_.resize(model_->layout().channels(), T_);
    for (int t = 0; t < T_; ++t) {
      syn_->pose_vector(t, P_.col(t));
      if (global) globalize(t, P_.col(t), residual);
    }
    return syn_->synthesize_poses(P_);
  }

  const Eigen::MatrixXd& samples_global(int t) const { return gs_[t]; }

 private:
  gmi::Synthesizer* syn_;
  const gmi::Model* model_;
  const gmi::Skeleton* skel_;
  int J_, T_, N_, R_;
  std::vector<int> rot_of_joint_;
  std::vector<gmi::Vec3> lt_;
  std::vector<gmi::Quat> lr_, G_;
  std::vector<std::vector<gmi::Quat>> gref_, lref_;  // T x J
  std::vector<Eigen::MatrixXd> gs_, pinv_, aff_;      // T: N x 3R, N x (3R+1), (3R+1) x N
  Eigen::VectorXd qh_, rhs_, gb_;
  Eigen::MatrixXd P_;
};

struct GlobalAimOutcome {
  gmi::Motion motion;
  double error = 0;  // |e| in units of the ranges of the kept iterate
};

// interp::aim's search around any synthesis u -> motion (interp::aim_with), measured with the
// model's extractor in the model's bounds.
GlobalAimOutcome aim_generic(const gmi::Model& model,
                             const std::function<gmi::Motion(const Eigen::VectorXd&)>& synth,
                             const Eigen::VectorXd& target, const gmi::interp::AimSettings& settings) {
  gmi::interp::AimResult r = gmi::interp::aim_with(synth, model.extractor(), model.body_root(),
                                                   model.lower(), model.upper(), target, settings);
  return {std::move(r.motion), r.error};
}

struct GlobalRow {
  std::string name;
  Eigen::VectorXd control, hand;
  int ref_local = -1, ref_global = -1;  // the rbf rows (same aimedness) it is compared with
  int misses = -1;                      // aimed rows: targets with |e| > 1e-3 of the ranges
};

}  // namespace

// The walk demo's leave-one-out (eval::leave_one_out: each clip dropped, the model rebuilt from
// the others, p chosen once on the full set, a motion synthesized at its control), local and
// global, for per-pose and rbf: pose error against the captured window (eval::pose_error), foot
// sliding (eval::foot_sliding, beside the captured clips'), displacement error.
int run_walk(const fs::path& data) {
  const fs::path dir = fs::temp_directory_path() / "gmi_experiment_global_blend_walk";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path manifest_path = dir / "walk.toml";
  {
    std::FILE* f = std::fopen(manifest_path.c_str(), "w");
    const std::string text = gmi::eval::walk_manifest_text(data, false);
    std::fwrite(text.data(), 1, text.size(), f);
    std::fclose(f);
  }
  gmi::SilentProgress quiet;
  const gmi::Manifest manifest = gmi::load_manifest(manifest_path);
  const gmi::SampleSet samples = gmi::prepare_samples(manifest, quiet);
  const int N = samples.size();
  const std::vector<int> feet{gmi::align::resolve_foot(*samples.skeleton, "left"),
                              gmi::align::resolve_foot(*samples.skeleton, "right")};
  const gmi::FootSlidingSettings fss;
  const gmi::FootSliding captured = gmi::captured_sliding(samples, feet, fss);
  gmi::PoseErrorSettings pes;
  pes.gait_strides = gmi::gait_strides_of(samples.manifest.alignment);
  std::printf("## walks: %d clips, %d aligned frames, %d rotation joints; captured foot sliding "
              "%.2f cm/contact\n",
              N, samples.frames(), samples.layout().rotation_joints(), captured.per_contact());
  for (gmi::Mode mode : {gmi::Mode::PerPose, gmi::Mode::Rbf}) {
    gmi::BuildSettings bs = gmi::BuildSettings::from(manifest);
    bs.mode = mode;
    if (bs.variogram.p.is_auto()) bs.variogram.p.fixed = gmi::choose_p(samples, bs);
    double pose[2] = {0, 0}, disp[2] = {0, 0}, disp_max[2] = {0, 0}, residual = 0, check = 0;
    gmi::FootSliding slide[2];
    int better = 0;
    for (int x = 0; x < N; ++x) {
      bs.subset.clear();
      for (int i = 0; i < N; ++i)
        if (i != x) bs.subset.push_back(i);
      auto model = gmi::build_model(samples, bs, quiet);
      gmi::Synthesizer syn(model);
      GlobalSpace gs(syn, samples, bs.subset);
      const Eigen::VectorXd c = samples.controls.row(x).transpose();
      const gmi::Motion& cap = samples.clips[static_cast<std::size_t>(x)];
      double e[2];
      for (int v = 0; v < 2; ++v) {
        const gmi::Motion m = v == 0 ? syn.synthesize(c) : gs.synthesize(c, true, &residual);
        if (v == 0) {
          const gmi::Motion m2 = gs.synthesize(c, false, nullptr);
          check = std::max(check, std::abs(gmi::pose_error(m2, cap, samples.body_root, pes) -
                                           gmi::pose_error(m, cap, samples.body_root, pes)));
        }
        e[v] = gmi::pose_error(m, cap, samples.body_root, pes);
        pose[v] += e[v] / N;
        const Eigen::VectorXd ch =
            gmi::extract_control(m, model->extractor(), model->body_root(), samples.names[x]);
        const double d = (ch - c).norm();
        disp[v] += d / N;
        disp_max[v] = std::max(disp_max[v], d);
        const gmi::FootSliding fs1 = gmi::foot_sliding(m, feet, fss);
        slide[v].contacts += fs1.contacts;
        slide[v].travel += fs1.travel;
      }
      if (e[1] < e[0]) ++better;
    }
    std::printf("%-9s p %s: pose error cm local %.3f | global %.3f (global lower on %d of %d "
                "clips); foot sliding cm/contact %.3f | %.3f; displacement error cm mean / max "
                "%.3f / %.3f | %.3f / %.3f; beta residual %.1e; local via synthesize_poses vs "
                "synthesize, pose error max |diff| %.1e\n",
                std::string(gmi::to_string(mode)).c_str(), bs.variogram.p.fixed->name().c_str(),
                pose[0], pose[1], better, N, slide[0].per_contact(), slide[1].per_contact(),
                disp[0], disp_max[0], disp[1], disp_max[1], residual, check);
    std::fflush(stdout);
  }
  fs::remove_all(dir);
  return 0;
}

int main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "walk")
    return run_walk(argc > 2 ? fs::path(argv[2])
                             : fs::path("../shared/data/mocap/bandai-namco-research-motiondataset"));
  const int first = argc > 1 ? std::atoi(argv[1]) : 1;
  const int seeds = argc > 2 ? std::atoi(argv[2]) : 5;
  const gmi::interp::AimSettings aim_settings;
  for (int seed = first; seed < first + seeds; ++seed) {
    const gmi::bench::ReachFamily family =
        gmi::bench::demo_reach_family("gmi_experiment_global_blend", seed);
    const fs::path& dir = family.dir;
    const gmi::gen::ReachSettings& rs = family.settings;
    const gmi::SampleSet& samples = family.samples;
    gmi::SilentProgress quiet;
    const int hand = samples.skeleton->index(std::string(gmi::gen::reach_hand_joint));
    // The demo's comparison (eval::run_reach_demo's settings).
    gmi::eval::CompareSettings cs;
    cs.modes = {gmi::Mode::PerPose, gmi::Mode::Rbf, gmi::Mode::Trend, gmi::Mode::BlendSpace};
    cs.evaluations = 500;
    cs.seed = rs.seed;
    cs.per_pose_anisotropy = true;
    cs.accuracy.truth = [&rs, hand](const gmi::Motion& m, const Eigen::VectorXd& c) {
      const Eigen::MatrixX3d p = gmi::joint_positions(m, m.frames - 1);
      return (p.row(hand).transpose() - gmi::gen::reach_target(rs.radius, c[0], c[1])).norm();
    };
    cs.aim = aim_settings;
    const gmi::eval::Comparison cmp = gmi::eval::compare_modes(samples.manifest, samples, cs, quiet);
    const Eigen::VectorXd& rho = cmp.rho;
    const int S = static_cast<int>(cmp.controls.rows());
    const int N = samples.size(), T = samples.frames(), J = samples.skeleton->size();
    const int M = static_cast<int>(cs.modes.size());
    const gmi::Model& judge_model = *cmp.models[0];
    auto judge_control = [&](const gmi::Motion& m, const Eigen::VectorXd& c) {
      const Eigen::VectorXd ch =
          gmi::extract_control(m, judge_model.extractor(), judge_model.body_root());
      return gmi::interp::control_difference(judge_model.extractor(), ch, c).norm();
    };
    auto judge_hand = [&](const gmi::Motion& m, const Eigen::VectorXd& c) {
      const gmi::Vec3 p = gmi::joint_positions(m, m.frames - 1).row(hand).transpose();
      return (p - gmi::gen::reach_target(rs.radius, c[0], c[1])).norm();
    };
    std::printf("## seed %d: %d samples, %d aligned frames, %d rotation joints, %d targets\n", seed,
                N, T, samples.layout().rotation_joints(), S);

    // Rows: per mode local, global, local +aim, global +aim.
    std::vector<GlobalRow> rows;
    for (int k = 0; k < M; ++k) {
      const std::string mode(gmi::to_string(cs.modes[static_cast<std::size_t>(k)]));
      for (int v = 0; v < 4; ++v) {
        GlobalRow r;
        r.name = mode + (v % 2 ? " global" : " local") + (v >= 2 ? " +aim" : "");
        r.control.resize(S);
        r.hand.resize(S);
        // rbf is mode 1: rows 4..7.
        r.ref_local = 4 + (v >= 2 ? 2 : 0);
        r.ref_global = 5 + (v >= 2 ? 2 : 0);
        rows.push_back(r);
      }
    }
    for (const auto& r : cmp.rows) {
      int k = 0;
      while (cs.modes[static_cast<std::size_t>(k)] != r.mode) ++k;
      GlobalRow& row = rows[static_cast<std::size_t>(4 * k + (r.aimed ? 2 : 0))];
      row.control = r.accuracy.errors;
      row.hand = r.accuracy.truth_errors;
      if (r.aimed) row.misses = r.accuracy.aim_misses;
    }

    // Per joint squared error at the last aligned frame, summed over targets: per-pose local /
    // global, rbf local / global.
    Eigen::MatrixXd joint_sq = Eigen::MatrixXd::Zero(J, 4);
    std::vector<std::vector<gmi::Vec3>> truth_last(static_cast<std::size_t>(S));
    {
      gmi::Synthesizer syn(cmp.models[0]);
      std::vector<gmi::Vec3> lt(J), gp(J);
      std::vector<gmi::Quat> lr(J);
      for (int s = 0; s < S; ++s) {
        const Eigen::VectorXd c = cmp.controls.row(s).transpose();
        const gmi::Motion truth = gmi::gen::reach_motion(rs, c[0], c[1], std::nullopt);
        const gmi::AlignedClip a = gmi::align_clip(samples, truth, "truth");
        syn.aligned_pose(T - 1, a.values.row(T - 1).transpose(), lt.data(), lr.data());
        gmi::forward_kinematics(*samples.skeleton, lt.data(), lr.data(), gp.data());
        truth_last[static_cast<std::size_t>(s)] = gp;
      }
    }

    double round_trip = 0, residual = 0, at_samples = 0, poses_path = 0, rejudge = 0,
           aim_check = 0;
    // The samples' hands at their last frame (N x 3), placed as the syntheses are.
    Eigen::MatrixX3d sample_hands(N, 3);
    for (int i = 0; i < N; ++i) {
      const gmi::Motion& m = samples.clips[static_cast<std::size_t>(i)];
      sample_hands.row(i) = gmi::joint_positions(m, m.frames - 1).row(hand);
    }
    auto signed_error = [&](const gmi::Motion& m, const Eigen::VectorXd& c) {
      const Eigen::VectorXd ch =
          gmi::extract_control(m, judge_model.extractor(), judge_model.body_root());
      return Eigen::VectorXd(gmi::interp::control_difference(judge_model.extractor(), ch, c));
    };
    // Per mode, local (column 2k) and global (2k + 1): the plain synthesis's signed turn error
    // c_hat - c (deg) and height error (cm).
    Eigen::MatrixXd turn_err(S, 2 * M), height_err(S, 2 * M);
    // per-pose and rbf (rows), last frame, summed over targets: |sum_i beta_i hand_i - target|^2
    // (beta: the mode's effective weights), |local decoded hand - sum_i beta_i hand_i|^2, the same
    // for the global decoded hand.
    Eigen::MatrixXd lin_sq = Eigen::MatrixXd::Zero(2, 3);
    for (int k = 0; k < M; ++k) {
      gmi::Synthesizer syn(cmp.models[static_cast<std::size_t>(k)]);
      GlobalSpace gs(syn, samples);
      {
        // Round trip of the samples' own pose vectors.
        Eigen::VectorXd g(3 * samples.layout().rotation_joints());
        for (int t = 0; t < T; ++t)
          for (int i = 0; i < N; ++i) {
            Eigen::VectorXd q = samples.values[t].row(i).transpose();
            const Eigen::VectorXd q0 = q;
            gs.to_global(t, q, g);
            gs.from_global(t, g, q);
            round_trip = std::max(round_trip, (q - q0).cwiseAbs().maxCoeff());
          }
      }
      if (cs.modes[static_cast<std::size_t>(k)] != gmi::Mode::Trend) {
        // The global blend at each sample's control against the sample (exact modes only: the
        // trend does not interpolate).
        for (int i = 0; i < N; ++i) {
          const Eigen::VectorXd c = samples.controls.row(i).transpose();
          const gmi::Motion m = gs.synthesize(c, true, nullptr);
          const gmi::Motion& clip = samples.clips[static_cast<std::size_t>(i)];
          at_samples = std::max(
              at_samples, (gmi::joint_positions(m, m.frames - 1).row(hand) -
                           gmi::joint_positions(clip, clip.frames - 1).row(hand))
                              .norm());
        }
      }
      GlobalRow& loc = rows[static_cast<std::size_t>(4 * k)];
      GlobalRow& glo = rows[static_cast<std::size_t>(4 * k + 1)];
      GlobalRow& glo_aim = rows[static_cast<std::size_t>(4 * k + 3)];
      const GlobalRow& loc_aim = rows[static_cast<std::size_t>(4 * k + 2)];
      glo_aim.misses = 0;
      const bool arm_rows = k <= 1;  // per-pose and rbf
      std::vector<gmi::Vec3> lt(J), gp(J);
      std::vector<gmi::Quat> lr(J);
      Eigen::VectorXd q(samples.channels());
      for (int s = 0; s < S; ++s) {
        const Eigen::VectorXd c = cmp.controls.row(s).transpose();
        // Local through synthesize_poses against compare_modes' (synthesize), re-judged.
        const gmi::Motion ml = gs.synthesize(c, false, nullptr);
        poses_path = std::max(poses_path, std::abs(judge_hand(ml, c) - loc.hand[s]));
        rejudge = std::max(rejudge, std::abs(judge_control(ml, c) - loc.control[s]));
        Eigen::VectorXd el = signed_error(ml, c);
        turn_err(s, 2 * k) = el[0];
        height_err(s, 2 * k) = el[1];
        gmi::Vec3 blended(0, 0, 0);
        if (arm_rows) {
          syn.set_control(c);
          syn.pose_vector(T - 1, q);
          blended = sample_hands.transpose() * gs.weights(T - 1, q, &residual);
          lin_sq(k, 0) += (blended - gmi::gen::reach_target(rs.radius, c[0], c[1])).squaredNorm();
          lin_sq(k, 1) +=
              (gmi::Vec3(gmi::joint_positions(ml, ml.frames - 1).row(hand).transpose()) - blended)
                  .squaredNorm();
          for (int v = 0; v < 2; ++v) {
            syn.pose_vector(T - 1, q);
            if (v == 1) gs.globalize(T - 1, q, &residual);
            syn.aligned_pose(T - 1, q, lt.data(), lr.data());
            gmi::forward_kinematics(*samples.skeleton, lt.data(), lr.data(), gp.data());
            for (int j = 0; j < J; ++j)
              joint_sq(j, 2 * k + v) +=
                  (gp[j] - truth_last[static_cast<std::size_t>(s)][j]).squaredNorm();
          }
        }
        const gmi::Motion mg = gs.synthesize(c, true, &residual);
        glo.control[s] = judge_control(mg, c);
        glo.hand[s] = judge_hand(mg, c);
        el = signed_error(mg, c);
        turn_err(s, 2 * k + 1) = el[0];
        height_err(s, 2 * k + 1) = el[1];
        if (arm_rows)
          lin_sq(k, 2) +=
              (gmi::Vec3(gmi::joint_positions(mg, mg.frames - 1).row(hand).transpose()) - blended)
                  .squaredNorm();
        const GlobalAimOutcome a = aim_generic(
            syn.model(), [&](const Eigen::VectorXd& u) { return gs.synthesize(u, true, &residual); },
            c, aim_settings);
        glo_aim.control[s] = judge_control(a.motion, c);
        glo_aim.hand[s] = judge_hand(a.motion, c);
        if (a.error > 1e-3) ++glo_aim.misses;
        if (k == 0) {
          // The generic aim on the local synthesis against interp::aim (compare_modes' row).
          const GlobalAimOutcome b = aim_generic(
              syn.model(),
              [&](const Eigen::VectorXd& u) { return gs.synthesize(u, false, nullptr); }, c,
              aim_settings);
          aim_check = std::max(aim_check, std::abs(judge_hand(b.motion, c) - loc_aim.hand[s]));
        }
      }
    }
    std::printf("self-checks: round trip local -> global -> local max |dv| %.1e rad; beta residual "
                "%.1e; global blend at the samples' controls, hand 3D MAX against the sample %.1e "
                "cm; local through synthesize_poses vs compare_modes, hand max |diff| %.1e cm, "
                "control max |diff| %.1e; generic aim vs interp::aim (per-pose local) hand max "
                "|diff| %.1e cm\n",
                round_trip, residual, at_samples, poses_path, rejudge, aim_check);

    for (int kind = 0; kind < 2; ++kind) {
      std::printf("\n%s, MAX / RMSE (n) | all | rho >= 0.9 | >= 0.8 | >= 0.7 | Pearson(error, "
                  "rho) | aim misses\n",
                  kind == 0 ? "control error (turn deg, height cm)" : "hand 3D (cm)");
      for (const auto& r : rows) {
        const Eigen::VectorXd& e = kind == 0 ? r.control : r.hand;
        std::printf("%-26s%s | %5.2f | %s\n", r.name.c_str(),
                    gmi::bench::region_cells(e, rho).c_str(), gmi::pearson(e, rho),
                    r.misses >= 0 ? std::to_string(r.misses).c_str() : "-");
      }
      for (int to = 0; to < 2; ++to) {
        std::printf("ratio to %s, MAX / RMSE | all | >= 0.9 | >= 0.8 | >= 0.7 | worst "
                    "(acceptance <= 0.70)\n",
                    to == 0 ? "rbf local (aimed rows: rbf local +aim)"
                            : "rbf global (aimed rows: rbf global +aim)");
        for (const auto& r : rows) {
          const GlobalRow& b = rows[static_cast<std::size_t>(to == 0 ? r.ref_local : r.ref_global)];
          double worst = 0;
          const std::string txt = gmi::bench::region_ratio_cells(
              kind == 0 ? r.control : r.hand, kind == 0 ? b.control : b.hand, rho, &worst);
          std::printf("%-26s%s | %5.2f\n", r.name.c_str(), txt.c_str(), worst);
        }
      }
    }
    std::printf("\nplain synthesis, turn error c_hat - c (deg): mean / RMS, and RMS within heights "
                "100-125 cm (n %d); height error RMS (cm); local | global\n",
                static_cast<int>(((cmp.controls.col(1).array() >= 100) &&
                                  (cmp.controls.col(1).array() <= 125))
                                     .count()));
    for (int k = 0; k < M; ++k) {
      std::printf("  %-12s", std::string(gmi::to_string(cs.modes[static_cast<std::size_t>(k)])).c_str());
      for (int v = 0; v < 2; ++v) {
        const Eigen::VectorXd te = turn_err.col(2 * k + v), he = height_err.col(2 * k + v);
        double mid = 0;
        int n_mid = 0;
        for (int s = 0; s < S; ++s)
          if (cmp.controls(s, 1) >= 100 && cmp.controls(s, 1) <= 125) {
            mid += te[s] * te[s];
            ++n_mid;
          }
        std::printf(" %s %+5.2f / %4.2f, mid %4.2f, height %4.2f", v ? "| global" : "local",
                    te.mean(), std::sqrt(te.squaredNorm() / S),
                    n_mid ? std::sqrt(mid / n_mid) : 0.0, std::sqrt(he.squaredNorm() / S));
      }
      std::printf("\n");
    }
    std::printf("\nlast frame, RMS over targets (cm): |sum_i beta_i hand_i - target| (the mode's "
                "effective weights on the samples' hands) | decoded hand - that blend, local | "
                "global\n");
    for (int k = 0; k < 2; ++k)
      std::printf("  %-12s %5.2f | %5.2f | %5.2f\n",
                  std::string(gmi::to_string(cs.modes[static_cast<std::size_t>(k)])).c_str(),
                  std::sqrt(lin_sq(k, 0) / S), std::sqrt(lin_sq(k, 1) / S),
                  std::sqrt(lin_sq(k, 2) / S));
    std::printf("\nlast aligned frame, RMS 3D error over targets (cm), canonical positions against "
                "the aligned noise-free truth's: per-pose local | per-pose global | rbf local | "
                "rbf global\n");
    for (int j = 0; j < J; ++j) {
      const std::string& name = samples.skeleton->joint(j).name;
      if (name.rfind("Right", 0) != 0 || name.find("Arm") == std::string::npos) {
        if (name != "RightShoulder" && name != "RightHand") continue;
      }
      std::printf("  %-14s", name.c_str());
      for (int v = 0; v < 4; ++v) std::printf(" %6.2f", std::sqrt(joint_sq(j, v) / S));
      std::printf("\n");
    }
    std::printf("  %-14s", "all joints");
    for (int v = 0; v < 4; ++v) std::printf(" %6.2f", std::sqrt(joint_sq.col(v).sum() / (S * J)));
    std::printf("\n");
    std::fflush(stdout);
    fs::remove_all(dir);
  }
  return 0;
}
