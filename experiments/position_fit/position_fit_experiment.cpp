// Experiment of issue 10 (not a timing benchmark): blend weights fitted through the decoder to joint
// positions PREDICTED in position space. The joints oracle (oracle_blend_experiment.cpp) fits the
// weights to the truth's joint positions and decodes to <= 0.37x rbf in every region, but needs
// the truth. Here the truth is replaced by a prediction: at aligned frame t,
//   P_hat_t(c) = sum_i b_i(c) P_i(t)
// with P_i(t) sample i's canonical joint positions (cm, all joints) at aligned frame t and b(c)
// the mode's effective weights (the least squares solution of V_t^T b = the mode's pose vector,
// V_t the samples' pose vectors; the residual is printed). When the mode's drift holds the turn's
// circle (the embedding a1:40 of embed_experiment.cpp: e = (1 turn_rad, 40 sin, 40 cos, height)),
// sum_i b_i hand_i is on the target. Then weights w_t (sum 1, any sign) are fitted so that the
// decoded pose's joint positions match P_hat_t: Gauss-Newton with Levenberg damping from b, cost
// ||positions(V_t^T w) - P_hat_t||^2 + mu ||w - b||^2 (mu in cm^2; as the oracle's pull), and the
// motion decoded by Synthesizer::synthesize_poses of the same model (the other frames keep the
// mode's pose vectors). Only the last aligned frames are fitted (default the last one: the only
// frame both judges see; the full per-frame fit costs T times as much); the rows "ALL frames" fit
// every aligned frame at one mu, so that the body error sees the fit (with the last frame alone it
// changes 1 frame in T).
// Models (seed's demo family, 16 clips): the demo's per-pose (axis factors, p by the constraint's
// leave-one-out) and rbf; per-pose and rbf built on the embedded control a1:40 (no anisotropy, as
// embed_experiment.cpp). Rows per model: the mode itself, then the fit for each mu; each plain and
// aimed (the demo models' own rows: interp::aim; every other row: the same search in (turn,
// height) around its synthesize-at-c, interp::aim_with, as embed_aim).
// Judged as gmi demo judges on 500 targets (eval::uniform_controls of the demo's per-pose model):
// control error (turn deg, height cm) and the right hand's 3D distance from the target at the last
// frame (cm), MAX / RMSE over all and within rho >= 0.9 / 0.8 / 0.7 (rho of the demo's per-pose
// model), ratio to the demo's rbf (aimed rows: rbf +aim), Pearson(error, rho); the body error
// (eval::pose_error against the noise-free truth, mean over targets, as body_truth_experiment.cpp)
// and the time per target of each row's synthesis (the fit's cost); in the summary also the worst
// ratio and Pearson in the regions of the embedded per-pose model's own rho. Self-check: at each
// sample's control every fit row reproduces the sample (hand against the sample's own).
// About 60-80 s per seed with the defaults (one core), 6 min for 5 seeds.
//   build/release/experiments/position_fit/gmi_experiment_position_fit [first seed, default 1] [seeds, default 5]
//       [mu list, default 1000,100,10,1,0.1] [fitted last frames, default 1; 0 = all]
//       [mu of the rows fitted at ALL frames, default 10]

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "gmi/eval/compare.hpp"
#include "gmi/eval/evaluate.hpp"
#include "gmi/metrics/motion_metrics.hpp"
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

// The embedding a1:40: e = (1 turn_rad, 40 sin turn, 40 cos turn, height).
Eigen::VectorXd pfit_embed(const Eigen::VectorXd& c) {
  const double a = c[0] * std::numbers::pi / 180;
  Eigen::VectorXd e(4);
  e << a, 40 * std::sin(a), 40 * std::cos(a), c[1];
  return e;
}

gmi::SampleSet pfit_embed_samples(const gmi::SampleSet& s) {
  gmi::SampleSet e = s;
  const int N = s.size();
  e.controls.resize(N, 4);
  for (int i = 0; i < N; ++i)
    e.controls.row(i) = pfit_embed(s.controls.row(i).transpose()).transpose();
  e.scales = Eigen::VectorXd::Constant(4, s.scales[1]);
  e.manifest.axes = {"turn_arc", "turn_sin", "turn_cos", "height"};
  e.manifest.units = {"cm", "cm", "cm", "cm"};
  e.manifest.scales.clear();
  return e;
}

// Gauss-Newton with Levenberg damping at one aligned frame t: minimize
// ||positions(Vt w) - target||^2 + mu ||w - b||^2 over w with sum w = sum b, started at b
// (Vt: C x N, the samples' pose vectors as columns).
Eigen::VectorXd pfit_fit(gmi::bench::AlignedPoser& poser, int t, const Eigen::MatrixXd& Vt,
                         const Eigen::VectorXd& target, const Eigen::VectorXd& b, double mu) {
  Eigen::VectorXd q;
  auto residual = [&](const Eigen::VectorXd& ww, Eigen::VectorXd& out) {
    q = Vt * ww;
    poser.positions(t, q, out);
    out -= target;
  };
  return gmi::bench::fit_blend_weights(residual, target.size(), b, &b, mu);
}

// One model with what the fit needs: its synthesizer and poser, the samples' pose vectors and
// canonical joint positions at the fitted frames, and the decompositions that recover b.
struct PfitModel {
  std::string name;
  bool embedded = false;
  gmi::Synthesizer syn;
  gmi::bench::AlignedPoser poser;
  const gmi::SampleSet* samples = nullptr;
  std::vector<int> frames;                     // the fitted aligned frames
  std::vector<Eigen::MatrixXd> Vt, Pos;        // per fitted frame: C x N, F x N
  std::vector<Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd>> cod;
  double b_residual = 0, b_sum = 0;            // max |V^T b - q|, max |sum b - 1|
  PfitModel(const std::string& n, bool e, std::shared_ptr<const gmi::Model> m,
            const gmi::SampleSet& s, int fitted)
      : name(n), embedded(e), syn(std::move(m)), poser(syn), samples(&s) {
    const int T = s.frames(), N = s.size(), F = 3 * s.skeleton->size();
    const int first = fitted <= 0 ? 0 : std::max(0, T - fitted);
    for (int t = first; t < T; ++t) {
      frames.push_back(t);
      Vt.push_back(s.values[t].transpose());
      Eigen::MatrixXd P(F, N);
      for (int i = 0; i < N; ++i) poser.positions(t, Vt.back().col(i), P.col(i));
      Pos.push_back(P);
      cod.emplace_back(Vt.back());
    }
  }
  Eigen::VectorXd x_of(const Eigen::VectorXd& c) const { return embedded ? pfit_embed(c) : c; }
  // The mode's own synthesis at c (turn, height).
  gmi::Motion plain(const Eigen::VectorXd& c, const gmi::align::FloorPlacement& start = {}) {
    return syn.synthesize(x_of(c), start);
  }
  // The fit at c (turn, height) with pull mu: the mode's pose vectors, the fitted frames' replaced.
  gmi::Motion fit(const Eigen::VectorXd& c, double mu,
                  const gmi::align::FloorPlacement& start = {}) {
    const int T = samples->frames(), C = samples->channels();
    syn.set_control(x_of(c));
    Eigen::MatrixXd P(C, T);
    for (int t = 0; t < T; ++t) syn.pose_vector(t, P.col(t));
    for (std::size_t k = 0; k < frames.size(); ++k) {
      const int t = frames[k];
      const Eigen::VectorXd q = P.col(t);
      const Eigen::VectorXd b = cod[k].solve(q);
      b_residual = std::max(b_residual, (Vt[k] * b - q).cwiseAbs().maxCoeff());
      b_sum = std::max(b_sum, std::abs(b.sum() - 1));
      const Eigen::VectorXd target = Pos[k] * b;
      const Eigen::VectorXd w = pfit_fit(poser, t, Vt[k], target, b, mu);
      P.col(t) = Vt[k] * w;
    }
    return syn.synthesize_poses(P, start);
  }
};


// interp::aim's search around any synthesize-at-u in (turn, height) (interp::aim_with), measured
// with the demo's extractor, the bounds the demo per-pose model's.
gmi::Motion pfit_aim(const std::function<gmi::Motion(const Eigen::VectorXd&)>& synth,
                     const gmi::Model& plain, const Eigen::VectorXd& target,
                     const gmi::interp::AimSettings& settings) {
  return gmi::interp::aim_with(synth, plain.extractor(), plain.body_root(), plain.lower(),
                               plain.upper(), target, settings)
      .motion;
}

struct PfitRow {
  std::string name;
  int model = 0;
  double mu = -1;  // < 0: the mode itself
  bool aimed = false;
  bool all_frames = false;  // the fit at every aligned frame (models_all)
  Eigen::VectorXd control, hand, body;
  double seconds = 0;  // plain synthesis time summed over the targets
};

std::vector<double> pfit_parse_list(const char* text) {
  std::vector<double> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(std::stod(item));
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  const int first = argc > 1 ? std::atoi(argv[1]) : 1;
  const int seeds = argc > 2 ? std::atoi(argv[2]) : 5;
  const std::vector<double> mus = pfit_parse_list(argc > 3 ? argv[3] : "1000,100,10,1,0.1");
  const int fitted = argc > 4 ? std::atoi(argv[4]) : 1;
  const double body_mu = argc > 5 ? std::atof(argv[5]) : 10;
  const gmi::interp::AimSettings aim_settings;
  using Clock = std::chrono::steady_clock;
  for (int seed = first; seed < first + seeds; ++seed) {
    const auto seed_start = Clock::now();
    const gmi::bench::ReachFamily family =
        gmi::bench::demo_reach_family("gmi_experiment_position_fit", seed);
    const fs::path& dir = family.dir;
    const gmi::gen::ReachSettings& rs = family.settings;
    const gmi::SampleSet& samples = family.samples;
    gmi::SilentProgress quiet;
    const int N = samples.size(), T = samples.frames();

    gmi::BuildSettings bs = gmi::BuildSettings::from(samples.manifest);
    bs.anisotropy = true;
    const auto plain_pp = gmi::build_model(samples, bs, quiet);
    gmi::BuildSettings rbs = gmi::BuildSettings::from(samples.manifest);
    rbs.mode = gmi::Mode::Rbf;
    const auto plain_rbf = gmi::build_model(samples, rbs, quiet);
    const gmi::SampleSet esamples = pfit_embed_samples(samples);
    gmi::BuildSettings ebs = gmi::BuildSettings::from(samples.manifest);
    ebs.anisotropy = false;
    ebs.pose_trend = gmi::PoseTrend::TwoStep;
    const auto e_pp = gmi::build_model(esamples, ebs, quiet);
    ebs.mode = gmi::Mode::Rbf;
    const auto e_rbf = gmi::build_model(esamples, ebs, quiet);

    std::vector<std::unique_ptr<PfitModel>> models;
    models.push_back(std::make_unique<PfitModel>("per-pose", false, plain_pp, samples, fitted));
    models.push_back(std::make_unique<PfitModel>("rbf", false, plain_rbf, samples, fitted));
    models.push_back(std::make_unique<PfitModel>("e per-pose a1:40", true, e_pp, esamples, fitted));
    models.push_back(std::make_unique<PfitModel>("e rbf a1:40", true, e_rbf, esamples, fitted));
    const int M = static_cast<int>(models.size());
    // The same models with the fit at every aligned frame (plain rows at body_mu only: the body
    // error sees every frame; the hand and control errors are printed for them too).
    std::vector<std::unique_ptr<PfitModel>> models_all;
    models_all.push_back(std::make_unique<PfitModel>("per-pose", false, plain_pp, samples, 0));
    models_all.push_back(std::make_unique<PfitModel>("rbf", false, plain_rbf, samples, 0));
    models_all.push_back(std::make_unique<PfitModel>("e per-pose a1:40", true, e_pp, esamples, 0));
    models_all.push_back(std::make_unique<PfitModel>("e rbf a1:40", true, e_rbf, esamples, 0));

    const gmi::bench::ReachJudge judge(*plain_pp, rs.radius);
    const int body_root = samples.body_root;
    std::printf("## seed %d: %d samples, %d aligned frames, fitted frames %d..%d, mu (cm^2):", seed,
                N, T, models[0]->frames.front(), T - 1);
    for (double mu : mus) std::printf(" %g", mu);
    std::printf("\n");

    // Self-check: at each sample's control every fit row reproduces the sample.
    {
      auto hand_at = [&](const gmi::Motion& m) {
        return gmi::Vec3(gmi::joint_positions(m, m.frames - 1).row(judge.hand).transpose());
      };
      std::printf("self-check at the samples' controls, hand 3D MAX against the sample's own (cm):");
      for (auto& pm : models) {
        double worst_plain = 0, worst_fit = 0;
        for (int i = 0; i < N; ++i) {
          const Eigen::VectorXd c = samples.controls.row(i).transpose();
          const gmi::Vec3 truth = hand_at(samples.clips[static_cast<std::size_t>(i)]);
          worst_plain = std::max(worst_plain, (hand_at(pm->plain(c)) - truth).norm());
          for (double mu : mus)
            worst_fit = std::max(worst_fit, (hand_at(pm->fit(c, mu)) - truth).norm());
        }
        std::printf(" %s: mode %.1e, fit %.1e;", pm->name.c_str(), worst_plain, worst_fit);
      }
      std::printf("\n");
    }

    const Eigen::MatrixXd controls = gmi::uniform_controls(*plain_pp, 500, rs.seed);
    const int S = static_cast<int>(controls.rows());
    std::vector<PfitRow> rows;
    for (int aimed = 0; aimed < 2; ++aimed)
      for (int m = 0; m < M; ++m)
        for (int k = -1; k < static_cast<int>(mus.size()); ++k) {
          PfitRow r;
          char buf[96];
          if (k < 0) std::snprintf(buf, sizeof buf, "%s%s", models[m]->name.c_str(), aimed ? " +aim" : "");
          else
            std::snprintf(buf, sizeof buf, "%s fit mu %g%s", models[m]->name.c_str(), mus[k],
                          aimed ? " +aim" : "");
          r.name = buf;
          r.model = m;
          r.mu = k < 0 ? -1 : mus[k];
          r.aimed = aimed != 0;
          r.control.resize(S);
          r.hand.resize(S);
          r.body.resize(S);
          rows.push_back(r);
        }
    for (int m = 0; m < M; ++m) {
      PfitRow r;
      char buf[96];
      std::snprintf(buf, sizeof buf, "%s fit mu %g ALL frames", models[m]->name.c_str(), body_mu);
      r.name = buf;
      r.model = m;
      r.mu = body_mu;
      r.all_frames = true;
      r.control.resize(S);
      r.hand.resize(S);
      r.body.resize(S);
      rows.push_back(r);
    }
    const int rbf_row = 1 + static_cast<int>(mus.size());  // plain rbf (model 1, k = -1)
    std::vector<gmi::Motion> truths;
    for (int s = 0; s < S; ++s)
      truths.push_back(gmi::gen::reach_motion(rs, controls(s, 0), controls(s, 1), std::nullopt));
    const int rbf_aim_row = rbf_row + M * (1 + static_cast<int>(mus.size()));
    Eigen::VectorXd rho(S), rho_e(S);  // the demo per-pose model's; the embedded per-pose's
    // |sum_i b_i hand_i - target| at the last frame (world hands of the samples' clips), per model.
    Eigen::MatrixX3d hands(N, 3);
    for (int i = 0; i < N; ++i) {
      const gmi::Motion& m = samples.clips[static_cast<std::size_t>(i)];
      hands.row(i) = gmi::joint_positions(m, m.frames - 1).row(judge.hand);
    }
    std::vector<double> blended_sq(M, 0.0);
    {
      gmi::Synthesizer rel(plain_pp);
      for (int s = 0; s < S; ++s) {
        const Eigen::VectorXd c = controls.row(s).transpose();
        rel.set_control(c);
        rho[s] = rel.reliability();
        models[2]->syn.set_control(pfit_embed(c));
        rho_e[s] = models[2]->syn.reliability();
        const gmi::Vec3 tgt = gmi::gen::reach_target(rs.radius, c[0], c[1]);
        for (int m = 0; m < M; ++m) {
          PfitModel& pm = *models[m];
          pm.syn.set_control(pm.x_of(c));
          Eigen::VectorXd q(samples.channels());
          pm.syn.pose_vector(T - 1, q);
          const Eigen::VectorXd b = pm.cod.back().solve(q);
          blended_sq[m] += (hands.transpose() * b - tgt).squaredNorm() / S;
        }
      }
    }
    for (std::size_t ri = 0; ri < rows.size(); ++ri) {
      PfitRow& r = rows[ri];
      PfitModel& pm = *(r.all_frames ? models_all : models)[static_cast<std::size_t>(r.model)];
      Clock::duration spent{};
      for (int s = 0; s < S; ++s) {
        const Eigen::VectorXd c = controls.row(s).transpose();
        gmi::Motion m;
        const auto t0 = Clock::now();
        if (!r.aimed) {
          m = r.mu < 0 ? pm.plain(c) : pm.fit(c, r.mu);
        } else if (r.mu < 0 && !pm.embedded) {
          m = gmi::interp::aim(pm.syn, c, aim_settings).motion;
        } else {
          const double mu = r.mu;
          m = pfit_aim(
              [&](const Eigen::VectorXd& u) {
                return mu < 0 ? pm.plain(u, aim_settings.start) : pm.fit(u, mu, aim_settings.start);
              },
              *plain_pp, c, aim_settings);
        }
        spent += Clock::now() - t0;
        r.control[s] = judge.control(m, c);
        r.hand[s] = judge.hand_error(m, c);
        r.body[s] = r.aimed ? -1 : gmi::pose_error(m, truths[static_cast<std::size_t>(s)], body_root);
      }
      r.seconds = std::chrono::duration<double>(spent).count();
    }
    std::printf("effective weights b (V^T b = the mode's pose vector): max residual");
    for (auto& pm : models) std::printf(" %s %.1e (|sum b - 1| %.1e)", pm->name.c_str(), pm->b_residual, pm->b_sum);
    std::printf("\nRMS over targets of |sum_i b_i hand_i - target| at the last frame (cm):");
    for (int m = 0; m < M; ++m) std::printf(" %s %.2f", models[m]->name.c_str(), std::sqrt(blended_sq[m]));
    std::printf("\n");
    for (int kind = 0; kind < 2; ++kind) {
      std::printf("\n%s, MAX / RMSE (n) | all | rho >= 0.9 | >= 0.8 | >= 0.7 | Pearson(error, rho)\n",
                  kind == 0 ? "control error (turn deg, height cm)" : "hand 3D (cm)");
      for (const auto& r : rows) {
        const Eigen::VectorXd& e = kind == 0 ? r.control : r.hand;
        std::printf("%-34s%s | %5.2f\n", r.name.c_str(), gmi::bench::region_cells(e, rho).c_str(),
                    gmi::pearson(e, rho));
      }
      std::printf("ratio to the demo's rbf (aimed rows: rbf +aim), MAX / RMSE | all | >= 0.9 | "
                  ">= 0.8 | >= 0.7 | worst (acceptance: <= 0.70 and Pearson(hand, rho) <= -0.60)\n");
      for (const auto& r : rows) {
        const PfitRow& ref = rows[static_cast<std::size_t>(r.aimed ? rbf_aim_row : rbf_row)];
        double worst = 0;
        const std::string txt = gmi::bench::region_ratio_cells(
            kind == 0 ? r.control : r.hand, kind == 0 ? ref.control : ref.hand, rho, &worst);
        std::printf("%-34s%s | %5.2f\n", r.name.c_str(), txt.c_str(), worst);
      }
    }
    std::printf("\nsummary | hand 3D worst ratio | Pearson(hand, rho) | accepted | body error "
                "against the noise-free truth, mean / max (cm), ratio of mean to rbf's | ms per "
                "target (synthesis incl. the fit; aimed: incl. the aim) | with rho of the embedded "
                "per-pose model: worst ratio, Pearson\n");
    for (const auto& r : rows) {
      const PfitRow& ref = rows[static_cast<std::size_t>(r.aimed ? rbf_aim_row : rbf_row)];
      const double worst = gmi::bench::worst_region_ratio(r.hand, ref.hand, rho);
      const double p = gmi::pearson(r.hand, rho);
      const bool ok = worst <= 0.7 && p <= -0.6;
      std::printf("%-34s | %5.2f | %5.2f | %-3s", r.name.c_str(), worst, p, ok ? "yes" : "no");
      if (!r.aimed)
        std::printf(" | %5.2f / %5.2f, %4.2f", r.body.mean(), r.body.maxCoeff(),
                    r.body.mean() / rows[static_cast<std::size_t>(rbf_row)].body.mean());
      else
        std::printf(" |        -         ");
      const double worst_e = gmi::bench::worst_region_ratio(r.hand, ref.hand, rho_e);
      std::printf(" | %7.2f | %5.2f, %5.2f\n", 1e3 * r.seconds / S, worst_e,
                  gmi::pearson(r.hand, rho_e));
    }
    std::printf("seed %d took %.0f s\n", seed,
                std::chrono::duration<double>(Clock::now() - seed_start).count());
    std::fflush(stdout);
    fs::remove_all(dir);
  }
  return 0;
}
