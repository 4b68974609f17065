// Experiment of issue 10 (not a timing benchmark): does rho predict the error once the systematic
// miss is corrected by aiming, and does one non-stationary term help?
//
// For each seed: the demo's reaching family (16 clips), its per-pose model as gmi demo builds it
// (axis factors and p chosen by the constraint's leave-one-out), and 500 targets uniform in the
// bounds (eval::uniform_controls, the demo's). Errors per target: the plain control error
// ||c - c_hat|| (the demo's), and the 3D distance of the right hand at the last frame from the
// noise-free truth (gen::reach_target), plain and aimed (interp::aim, default settings).
//
// rho: the model's (docs/method.md 10). rho_loo (the candidate non-stationary term, a
// "proportional effect" in geostatistical terms): the kriging standard error scaled by a local
// error level learned from the samples themselves,
//   rho_loo(c) = 1 - min(1, (1 - rho(c)) * s(c) / s_bar),
//   s(c)^2 = sum_i w_i(c) e_i^2 / sum_i w_i(c),  w_i = max(0, b_i(c)) at the last aligned frame,
// e_i = the error of the same kind at sample i of the model built without it (leave-one-out,
// axis factors and p held at the full model's), s_bar^2 = mean e_i^2. rho_loo is 1 at a sample
// (rho is) and continuous. Then the demo's per-pose kernel and rbf, both aimed: the hand's 3D
// error over all targets and within the rho regions (MAX/RMSE(count)). (The kernel chosen on
// aimed leave-one-out motions, BuildSettings::aim_loo, was measured here until it left the
// builder: experiments/aim_rho/README.md gives the commit.)
//   build/release/experiments/aim_rho/gmi_experiment_aim_rho [first seed, default 1] [seeds, default 5]

#include <cstdio>
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "gmi/eval/compare.hpp"
#include "gmi/eval/evaluate.hpp"
#include "gmi/gen/family.hpp"
#include "gmi/runtime/aim.hpp"
#include "gmi/runtime/extract.hpp"
#include "gmi/runtime/synthesizer.hpp"
#include "reach_family.hpp"

namespace fs = std::filesystem;

namespace {

struct Errors {
  double control = 0, hand = 0;
};

Errors judge(const gmi::Model& m, const gmi::Motion& motion, const Eigen::VectorXd& c,
             double radius) {
  const gmi::bench::ReachJudge j(m, radius);
  return {j.control(motion, c), j.hand_error(motion, c)};
}

// rho_loo of the docs above, for the current control of `syn`.
double rho_loo(gmi::Synthesizer& syn, const Eigen::VectorXd& e2, double rho) {
  Eigen::VectorXd b(syn.model().samples());
  syn.weights(syn.model().frames() - 1, b);
  const Eigen::VectorXd w = b.cwiseMax(0.0);
  const double s2 = w.dot(e2) / std::max(1e-300, w.sum());
  const double scale = std::sqrt(s2 / e2.mean());
  return 1 - std::min(1.0, (1 - rho) * scale);
}

}  // namespace

int main(int argc, char** argv) {
  const int first = argc > 1 ? std::atoi(argv[1]) : 1;
  const int seeds = argc > 2 ? std::atoi(argv[2]) : 5;
  std::printf(
      "seed | Pearson with rho: plain control, plain hand, aimed hand | with rho_loo: plain "
      "control, plain hand, aimed hand | regions rho >= 0.9/0.8/0.7 | rho_loo (aimed hand) "
      "regions\n");
  for (int seed = first; seed < first + seeds; ++seed) {
    const gmi::bench::ReachFamily family =
        gmi::bench::demo_reach_family("gmi_experiment_aim_rho", seed);
    const fs::path& dir = family.dir;
    const gmi::gen::ReachSettings& rs = family.settings;
    const gmi::SampleSet& samples = family.samples;
    gmi::SilentProgress quiet;
    gmi::BuildSettings bs = gmi::BuildSettings::from(samples.manifest);
    bs.anisotropy = true;
    gmi::BuildReport rep;
    const auto model = gmi::build_model(samples, bs, quiet, &rep);
    // Leave-one-out errors with the full model's choices held fixed.
    gmi::BuildSettings fixed = bs;
    fixed.anisotropy = false;
    fixed.axis_factors = rep.axis_factors;
    fixed.variogram.p.fixed = rep.shape;
    const int N = samples.size();
    Eigen::VectorXd e2_control(N), e2_hand(N), e2_aimed(N);
    for (int x = 0; x < N; ++x) {
      fixed.subset.clear();
      for (int i = 0; i < N; ++i)
        if (i != x) fixed.subset.push_back(i);
      gmi::Synthesizer loo(gmi::build_model(samples, fixed, quiet));
      const Eigen::VectorXd c = samples.controls.row(x).transpose();
      const Errors plain = judge(loo.model(), loo.synthesize(c), c, rs.radius);
      const Errors aimed = judge(loo.model(), gmi::interp::aim(loo, c).motion, c, rs.radius);
      e2_control[x] = plain.control * plain.control;
      e2_hand[x] = plain.hand * plain.hand;
      e2_aimed[x] = aimed.hand * aimed.hand;
    }
    const Eigen::MatrixXd controls = gmi::uniform_controls(*model, 500, rs.seed);
    const int S = static_cast<int>(controls.rows());
    Eigen::VectorXd rho(S), rl_control(S), rl_hand(S), rl_aimed(S), ec(S), eh(S), ea(S), eac(S);
    double radial_sum = 0, radial_abs = 0, radial_high = 0;
    int high = 0;
    gmi::Synthesizer syn(model);
    for (int s = 0; s < S; ++s) {
      const Eigen::VectorXd c = controls.row(s).transpose();
      const Errors plain = judge(*model, syn.synthesize(c), c, rs.radius);
      rho[s] = syn.reliability();
      rl_control[s] = rho_loo(syn, e2_control, rho[s]);
      rl_hand[s] = rho_loo(syn, e2_hand, rho[s]);
      rl_aimed[s] = rho_loo(syn, e2_aimed, rho[s]);
      gmi::interp::AimResult a = gmi::interp::aim(syn, c);
      const Errors aimed = judge(*model, a.motion, c, rs.radius);
      {
        // Signed radial miss of the aimed hand: its distance from the start root's vertical axis
        // less the radius (positive: farther out than the target).
        const int hand = model->skeleton()->index(std::string(gmi::gen::reach_hand_joint));
        const gmi::Vec3 h =
            gmi::joint_positions(a.motion, a.motion.frames - 1).row(hand).transpose();
        const double r = std::hypot(h.x(), h.z()) - rs.radius;
        radial_sum += r;
        radial_abs += std::abs(r);
        if (c[1] > 150) {
          radial_high += r;
          ++high;
        }
      }
      eac[s] = aimed.control;
      if (aimed.control > 0.1) {
        std::printf("  aim missed target %.2f,%.2f by %.3f: used %.2f,%.2f, achieved %.2f,%.2f, %d "
                    "motions, kept #%d, errors",
                    c[0], c[1], aimed.control, a.control[0], a.control[1], a.achieved[0],
                    a.achieved[1], a.syntheses, a.best);
        for (double e : a.errors) std::printf(" %.4f", e);
        std::printf("\n");
      }
      ec[s] = plain.control;
      eh[s] = plain.hand;
      ea[s] = aimed.hand;
    }
    auto regions = [&](const Eigen::VectorXd& r) {
      return std::to_string((r.array() >= 0.9).count()) + "/" +
             std::to_string((r.array() >= 0.8).count()) + "/" +
             std::to_string((r.array() >= 0.7).count());
    };
    std::printf("  per-pose aimed, signed radial miss of the hand: mean %.2f cm (mean |.| %.2f), "
                "targets above 150 cm %.2f cm (%d)\n",
                radial_sum / S, radial_abs / S, high ? radial_high / high : 0.0, high);
    std::printf("  aimed control error > 0.1 at %d of %d targets\n",
                static_cast<int>((eac.array() > 0.1).count()), S);
    std::printf("%d | %.2f, %.2f, %.2f | %.2f, %.2f, %.2f | %s | %s\n", seed,
                gmi::pearson(ec, rho), gmi::pearson(eh, rho), gmi::pearson(ea, rho),
                gmi::pearson(ec, rl_control), gmi::pearson(eh, rl_hand),
                gmi::pearson(ea, rl_aimed), regions(rho).c_str(), regions(rl_aimed).c_str());
    // The demo's per-pose kernel and rbf, both aimed: hand 3D MAX / RMSE over all targets and
    // within the rho regions (of the demo's per-pose model).
    gmi::BuildSettings rbf = gmi::BuildSettings::from(samples.manifest);
    rbf.mode = gmi::Mode::Rbf;
    const auto model_rbf = gmi::build_model(samples, rbf, quiet);
    Eigen::VectorXd e_rbf(S);
    gmi::Synthesizer syn_rbf(model_rbf);
    for (int s = 0; s < S; ++s) {
      const Eigen::VectorXd c = controls.row(s).transpose();
      e_rbf[s] = judge(*model_rbf, gmi::interp::aim(syn_rbf, c).motion, c, rs.radius).hand;
    }
    auto summary = [&](const Eigen::VectorXd& e) {
      std::string out;
      for (const gmi::AccuracyRegion& g :
           gmi::eval::accuracy_regions(e, rho, {0.0, 0.9, 0.8, 0.7})) {
        char buf[64];
        std::snprintf(buf, sizeof buf, " %.2f/%.2f(%d)", g.max_error, g.rmse, g.count);
        out += buf;
      }
      return out;
    };
    std::printf("  hand 3D aimed, all / rho >= 0.9 / 0.8 / 0.7: per-pose (p %s, factor %.2f)%s\n",
                rep.shape.name().c_str(), rep.axis_factors.empty() ? 1.0 : rep.axis_factors[0],
                summary(ea).c_str());
    std::printf("  rbf%s\n", summary(e_rbf).c_str());
    std::fflush(stdout);
    fs::remove_all(dir);
  }
  return 0;
}
