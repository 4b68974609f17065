// Experiment of issue 10 (not a timing benchmark): how much of the acceptance's ratio to rbf is the
// rbf baseline's own choice of support?
//
// The paper's Table 1 (16 captured reaches, turn 0..220 deg, height 0..200 cm, 500 uniform targets,
// the same control error as gmi demo's) has RBF at 13.96 / 4.12, 36.64 / 10.56 and 50.13 / 14.15
// (MAX / RMSE in rho >= 0.9 / 0.8 / 0.7) against per-pose's 6.53 / 1.96, 14.99 / 3.31 and
// 24.80 / 5.63, and describes RBF's "large distortions near the samples and behind the body". The
// paper does not give its RBF's support. gmi's rbf (Rose et al.: the linear trend plus cubic
// B-splines on the residuals) gives sample j the support radius rbf_support times its distance to
// the nearest other sample (gmi's 2).
//
// For each seed: the demo's reaching family (16 clips), its per-pose model as gmi demo builds it
// (axis factors and p by the constraint's leave-one-out), rbf models with rbf_support 1, 1.5, 2, 3
// and 4, and 500 targets uniform in the bounds (eval::uniform_controls, the demo's). Per row: the
// control error ||c - c_hat|| (the demo's), MAX / RMSE (count) over all targets and within the
// per-pose model's rho >= 0.9 / 0.8 / 0.7; the RMSE of the targets turned 160 deg or more ("behind
// the body"); the hand's 3D RMSE against the noise-free truth (gen::reach_target); and per-pose's
// worst region ratio against that row.
//   build/release/experiments/rbf_support/gmi_experiment_rbf_support [first seed, default 1] [seeds, default 5]

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "gmi/eval/compare.hpp"
#include "gmi/eval/evaluate.hpp"
#include "gmi/gen/family.hpp"
#include "gmi/runtime/extract.hpp"
#include "gmi/runtime/synthesizer.hpp"
#include "reach_family.hpp"
#include "region_table.hpp"

namespace fs = std::filesystem;

namespace {

struct Row {
  Eigen::VectorXd control, hand;
};

Row judge_all(const std::shared_ptr<const gmi::Model>& m, const Eigen::MatrixXd& controls,
              double radius) {
  const int S = static_cast<int>(controls.rows());
  Row r{Eigen::VectorXd(S), Eigen::VectorXd(S)};
  gmi::Synthesizer syn(m);
  const gmi::bench::ReachJudge judge(*m, radius);
  for (int s = 0; s < S; ++s) {
    const Eigen::VectorXd c = controls.row(s).transpose();
    const gmi::Motion motion = syn.synthesize(c);
    r.control[s] = judge.control(motion, c);
    r.hand[s] = judge.hand_error(motion, c);
  }
  return r;
}

double rmse_where(const Eigen::VectorXd& e, const Eigen::MatrixXd& controls, double turn_min) {
  double sum = 0;
  int n = 0;
  for (int s = 0; s < e.size(); ++s)
    if (controls(s, 0) >= turn_min) sum += e[s] * e[s], ++n;
  return n ? std::sqrt(sum / n) : 0.0;
}

double rmse(const Eigen::VectorXd& e) { return std::sqrt(e.squaredNorm() / e.size()); }

}  // namespace

int main(int argc, char** argv) {
  const int first = argc > 1 ? std::atoi(argv[1]) : 1;
  const int seeds = argc > 2 ? std::atoi(argv[2]) : 5;
  const double supports[] = {1.0, 1.5, 2.0, 3.0, 4.0};
  for (int seed = first; seed < first + seeds; ++seed) {
    const gmi::bench::ReachFamily family =
        gmi::bench::demo_reach_family("gmi_experiment_rbf_support", seed);
    const fs::path& dir = family.dir;
    const gmi::gen::ReachSettings& rs = family.settings;
    const gmi::SampleSet& samples = family.samples;
    gmi::SilentProgress quiet;
    gmi::BuildSettings bs = gmi::BuildSettings::from(samples.manifest);
    bs.anisotropy = true;
    const auto model = gmi::build_model(samples, bs, quiet);
    const Eigen::MatrixXd controls = gmi::uniform_controls(*model, 500, rs.seed);
    const int S = static_cast<int>(controls.rows());
    Eigen::VectorXd rho(S);
    {
      gmi::Synthesizer syn(model);
      for (int s = 0; s < S; ++s) {
        syn.set_control(controls.row(s).transpose());
        rho[s] = syn.reliability();
      }
    }
    const Row pp = judge_all(model, controls, rs.radius);
    std::printf("seed %d: control error MAX / RMSE (n): all | rho >= 0.9 | 0.8 | 0.7 | RMSE turn "
                ">= 160 | hand 3D RMSE | Pearson(control, rho) | per-pose / row, worst region\n",
                seed);
    auto line = [&](const char* name, const Row& r) {
      double worst = gmi::bench::worst_region_ratio(pp.control, r.control, rho);
      std::printf("  %-16s%s | %5.2f | %5.2f | %5.2f | %.2f\n", name,
                  gmi::bench::region_cells(r.control, rho).c_str(),
                  rmse_where(r.control, controls, 160), rmse(r.hand),
                  gmi::pearson(r.control, rho), worst);
    };
    line("per-pose", pp);
    for (double f : supports) {
      gmi::BuildSettings rbf = gmi::BuildSettings::from(samples.manifest);
      rbf.mode = gmi::Mode::Rbf;
      rbf.rbf_support = f;
      char name[32];
      std::snprintf(name, sizeof name, "rbf support %.1f", f);
      line(name, judge_all(gmi::build_model(samples, rbf, quiet), controls, rs.radius));
    }
    std::fflush(stdout);
    fs::remove_all(dir);
  }
  return 0;
}
