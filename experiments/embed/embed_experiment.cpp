// Experiment of issue 10 (not a timing benchmark): a circular turn axis. The reaching family's
// control is (turn deg, height cm), and its hand lies at (r sin turn, height, r cos turn): linear
// in (sin turn, cos turn, height), not in (turn, height). Does kriging with the control embedded as
//   e(c) = (R sin turn, R cos turn, height)   (R in cm, the turn's length scale)
// meet the reach acceptance (per-pose MAX and RMSE <= 0.7x rbf over all targets and in every rho
// region, Pearson(error, rho) <= -0.6)? The embedding gives (a) a linear drift in e, so that the
// two-step weights reproduce (sin, cos, height) exactly, and (b) chord distances for the kernels.
//
// For each seed: the demo's reaching family (16 clips) and its aligned samples; the demo's models
// (per-pose with the axis factors and p chosen by the constraint's leave-one-out, rbf, trend), and
// from the same aligned samples with the controls replaced by an embedding (one scale for every
// axis, the samples' height standard deviation, so that distances are Euclidean in e): per-pose
// (p chosen by the constraint's leave-one-out, the right hand's 3D position at the last frame, as
// the demo's; no anisotropy: R is the turn's scale), rbf and trend (the linear drift in e alone),
// for every embedding given (struct Embedding: "c40" is e above with R = 40 cm; "c40o" the same
// with ordinary kriging of the pose channels, i.e. the chord distances without the drift; "a30"
// adds the arc length A turn_rad (A = R = 30) so that the drift reproduces the angle too;
// "a35:1" A 35, R 1: the drift of (turn, sin, cos, height) with nearly the plain distances).
// The embedded models keep the end-effector extractor for the builder's leave-one-out (it compares
// 3D hand positions, which need no control); they are judged here with the demo's 2D extractor.
// 500 targets (eval::uniform_controls of the demo's per-pose model), mapped through e for the
// embedded models. Errors per target: the control error ||c - c_hat|| (the demo's; turn deg,
// height cm) and the right hand's 3D distance from the noise-free target at the last frame (cm),
// plain and aimed (interp::aim for the demo's models; for the embedded ones the same Broyden
// search in (turn, height) through interp::aim_with, each trial synthesized at e(u), embed_aim).
// Printed per seed: the leave-one-out scores; a self-check (every model exact at the samples);
// at the last aligned frame per-pose's effective weights b (V^T b = the predicted pose vector, V
// the samples' pose vectors): their negative mass and what they do to the samples' hand positions
// (|sum_i b_i hand_i - target|) against the decoded hand's error; tables of MAX / RMSE (count)
// over all targets and within rho >= 0.9 / 0.8 / 0.7, with rho of the demo's per-pose model
// (table A) and of each embedding's per-pose model (tables B), ratios to the demo's rbf and to the
// same embedding's rbf (aimed rows to the aimed rbf), Pearson(error, rho); a summary of the worst
// region's hand 3D ratio per row; where aiming does not converge.
// About 12 s per seed for 7 embeddings (2 cores, shared).
//   build/release/experiments/embed/gmi_experiment_embed [first seed, default 1] [seeds, default 5]
//       [embeddings, default c20,c40,c80] [aim trials, default 4]

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <numbers>
#include <sstream>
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

namespace fs = std::filesystem;

namespace {

// One embedding of the control: kind 'c' e(c) = (R sin turn, R cos turn, height); kind 'a' adds the
// arc length, e(c) = (A turn_rad, R sin turn, R cos turn, height), so that the drift reproduces
// the angle too (joint rotations about the vertical axis are linear in it). A column's scale does
// not change the least-squares drift, only the distances: "a35:1" (A 35, R 1) has the drift of
// (turn, sin, cos, height) and nearly the plain (turn, height) distances. trend: the pose
// channels' trend of the per-pose model (two-step, constant). Written "c40", "a40"
// (A = R), "a35:1", with a suffix "o" (constant: ordinary kriging).
struct Embedding {
  std::string label;
  char kind = 'c';
  double R = 40, A = 40;
  gmi::PoseTrend trend = gmi::PoseTrend::TwoStep;
  int dimension() const { return kind == 'a' ? 4 : 3; }
};

Embedding embed_parse(const std::string& text) {
  Embedding e;
  e.label = text;
  std::size_t k = 0;
  if (k < text.size() && (text[k] == 'c' || text[k] == 'a')) e.kind = text[k++];
  std::size_t used = 0;
  e.R = e.A = std::stod(text.substr(k), &used);
  k += used;
  if (k < text.size() && text[k] == ':') {
    e.R = std::stod(text.substr(k + 1), &used);
    k += 1 + used;
  }
  if (k < text.size() && text[k] == 'o') e.trend = gmi::PoseTrend::Constant;
  return e;
}

Eigen::VectorXd embed_control(const Eigen::VectorXd& c, const Embedding& m) {
  const double a = c[0] * std::numbers::pi / 180;
  Eigen::VectorXd e(m.dimension());
  if (m.kind == 'a') e << m.A * a, m.R * std::sin(a), m.R * std::cos(a), c[1];
  else e << m.R * std::sin(a), m.R * std::cos(a), c[1];
  return e;
}

// The same aligned samples with the controls replaced by e(c), one scale for every axis.
gmi::SampleSet embed_samples(const gmi::SampleSet& s, const Embedding& m) {
  gmi::SampleSet e = s;
  const int N = s.size();
  e.controls.resize(N, m.dimension());
  for (int i = 0; i < N; ++i)
    e.controls.row(i) = embed_control(s.controls.row(i).transpose(), m).transpose();
  e.scales = Eigen::VectorXd::Constant(m.dimension(), s.scales[1]);
  e.manifest.axes = {"turn_sin", "turn_cos", "height"};
  e.manifest.units = {"cm", "cm", "cm"};
  if (m.kind == 'a') {
    e.manifest.axes.insert(e.manifest.axes.begin(), "turn_arc");
    e.manifest.units.push_back("cm");
  }
  e.manifest.scales.clear();
  return e;
}


// interp::aim's search (interp::aim_with) for a model of the embedded control: u in
// (turn, height), each trial synthesized at e(u), c_hat measured with the demo's extractor, the
// bounds and ranges the demo model's. Returns the kept iterate's motion.
// judge: of the demo's per-pose model (its extractor, body root and bounds).
gmi::Motion embed_aim(gmi::Synthesizer& syn, const gmi::bench::ReachJudge& judge,
                      const Eigen::VectorXd& target, const Embedding& emb,
                      const gmi::interp::AimSettings& settings) {
  const gmi::Model& plain = *judge.model;
  return gmi::interp::aim_with(
             [&](const Eigen::VectorXd& u) {
               return syn.synthesize(embed_control(u, emb), settings.start);
             },
             plain.extractor(), plain.body_root(), plain.lower(), plain.upper(), target, settings)
      .motion;
}

// Per-pose's effective weights at the last aligned frame for syn's current control: b solving
// V^T b = the predicted pose vector (V: N x C, the samples' pose vectors).
Eigen::VectorXd embed_weights(gmi::Synthesizer& syn, const gmi::SampleSet& s, double* residual) {
  const int T = s.frames();
  Eigen::VectorXd q(s.channels());
  syn.pose_vector(T - 1, q);
  const Eigen::MatrixXd Vt = s.values[T - 1].transpose();
  const Eigen::VectorXd b = Vt.completeOrthogonalDecomposition().solve(q);
  *residual = std::max(*residual, (Vt * b - q).cwiseAbs().maxCoeff());
  return b;
}

// What the weights do to the samples' hands (N x 3, last frame) and what the decoded pose does:
// the negative mass of b, the squared distance of the blend of the samples' hand positions
// sum b_i hand_i from the target, accumulated (divided by the targets).
struct EmbedWeightStats {
  double negative = 0, blended_sq = 0;
  void add(const Eigen::VectorXd& b, const Eigen::MatrixX3d& hands, const gmi::Vec3& target,
           int S) {
    negative += b.cwiseMin(0.0).sum() / S;
    blended_sq += (hands.transpose() * b - target).squaredNorm() / S;
  }
};

struct EmbedRow {
  std::string name;
  Eigen::VectorXd control, hand;
  int ref_plain = -1;  // the demo's rbf row (plain or aimed) it is compared with
  int ref_embed = -1;  // the same R's embedded rbf row (or -1)
  int R_index = -1;    // which R (-1: the demo's models)
};

// Table of `rows` (those with keep(row)) in the regions of rho: values, then ratios to the demo's
// rbf and to the embedded rbf, with the worst region's ratio and Pearson(error, rho).
template <class Keep>
void embed_table(const char* title, const std::vector<EmbedRow>& rows, const Eigen::VectorXd& rho,
                 Keep keep) {
  for (int kind = 0; kind < 2; ++kind) {
    std::printf("\n%s, %s, MAX / RMSE (n) | all | rho >= 0.9 | >= 0.8 | >= 0.7 | Pearson(error, "
                "rho)\n",
                title, kind == 0 ? "control error (turn deg, height cm)" : "hand 3D (cm)");
    for (const auto& r : rows) {
      if (!keep(r)) continue;
      const Eigen::VectorXd& e = kind == 0 ? r.control : r.hand;
      std::printf("%-28s%s | %5.2f\n", r.name.c_str(), gmi::bench::region_cells(e, rho).c_str(),
                  gmi::pearson(e, rho));
    }
    for (int to = 0; to < 2; ++to) {
      std::printf("ratio to %s, MAX / RMSE | all | >= 0.9 | >= 0.8 | >= 0.7 | worst\n",
                  to == 0 ? "the demo's rbf (aimed rows: rbf +aim)"
                          : "the same R's embedded rbf (aimed rows: its +aim)");
      for (const auto& r : rows) {
        if (!keep(r)) continue;
        const int ref = to == 0 ? r.ref_plain : r.ref_embed;
        if (ref < 0) continue;
        const EmbedRow& b = rows[static_cast<std::size_t>(ref)];
        double worst = 0;
        const std::string s = gmi::bench::region_ratio_cells(
            kind == 0 ? r.control : r.hand, kind == 0 ? b.control : b.hand, rho, &worst);
        std::printf("%-28s%s | %5.2f\n", r.name.c_str(), s.c_str(), worst);
      }
    }
  }
}

std::vector<Embedding> embed_parse_list(const char* text) {
  std::vector<Embedding> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(embed_parse(item));
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  const int first = argc > 1 ? std::atoi(argv[1]) : 1;
  const int seeds = argc > 2 ? std::atoi(argv[2]) : 5;
  const std::vector<Embedding> emb = embed_parse_list(argc > 3 ? argv[3] : "c20,c40,c80");
  const int nR = static_cast<int>(emb.size());
  gmi::interp::AimSettings aim_settings;
  if (argc > 4) aim_settings.max_iterations = std::atoi(argv[4]);
  for (int seed = first; seed < first + seeds; ++seed) {
    const gmi::bench::ReachFamily family =
        gmi::bench::demo_reach_family("gmi_experiment_embed", seed);
    const fs::path& dir = family.dir;
    const gmi::gen::ReachSettings& rs = family.settings;
    const gmi::SampleSet& samples = family.samples;
    gmi::SilentProgress quiet;
    const int N = samples.size();

    // The demo's models (eval::compare_modes' settings).
    gmi::BuildSettings bs = gmi::BuildSettings::from(samples.manifest);
    bs.anisotropy = true;
    gmi::BuildReport rep;
    const auto plain_pp = gmi::build_model(samples, bs, quiet, &rep);
    gmi::BuildSettings rbs = gmi::BuildSettings::from(samples.manifest);
    rbs.mode = gmi::Mode::Rbf;
    const auto plain_rbf = gmi::build_model(samples, rbs, quiet);
    gmi::BuildSettings tbs = rbs;
    tbs.mode = gmi::Mode::Trend;
    const auto plain_trend = gmi::build_model(samples, tbs, quiet);
    std::printf("## seed %d: %d samples, %d aligned frames\n", seed, N, samples.frames());
    std::printf("demo per-pose: axis factors %.2f, %.2f, p %s, constraint leave-one-out %.2f cm\n",
                rep.axis_factors[0], rep.axis_factors[1], rep.shape.name().c_str(),
                rep.anisotropy_score);

    // The embedded models, one pair per R.
    std::vector<gmi::SampleSet> esamples;
    std::vector<std::shared_ptr<const gmi::Model>> epp, erbf, etrend;
    std::vector<double> eloo;
    for (int k = 0; k < nR; ++k) {
      esamples.push_back(embed_samples(samples, emb[k]));
      gmi::BuildSettings ebs = gmi::BuildSettings::from(samples.manifest);
      ebs.anisotropy = false;
      ebs.pose_trend = emb[k].trend;
      gmi::BuildReport erep;
      epp.push_back(gmi::build_model(esamples.back(), ebs, quiet, &erep));
      gmi::BuildSettings erb = ebs;
      erb.mode = gmi::Mode::Rbf;
      erbf.push_back(gmi::build_model(esamples.back(), erb, quiet));
      erb.mode = gmi::Mode::Trend;
      etrend.push_back(gmi::build_model(esamples.back(), erb, quiet));
      double best = INFINITY;
      std::string scores;
      for (const auto& [shape, score] : erep.p_scores) {
        best = std::min(best, score);
        char buf[48];
        std::snprintf(buf, sizeof buf, " %s %.2f", shape.name().c_str(), score);
        scores += buf;
      }
      eloo.push_back(erep.p_criterion == "constraint" ? best : INFINITY);
      std::printf("embedded %s: p %s by the %s leave-one-out (cm):%s\n", emb[k].label.c_str(),
                  erep.shape.name().c_str(), erep.p_criterion.c_str(), scores.c_str());
    }
    const int R_loo = static_cast<int>(std::min_element(eloo.begin(), eloo.end()) - eloo.begin());
    std::printf("embedding chosen by the constraint's leave-one-out among those given: %s\n",
                emb[R_loo].label.c_str());

    {
      // Self-check: every model exact at the samples (the right hand at the last frame of the
      // synthesis at a sample's control, against the sample's own).
      const int h = samples.skeleton->index(std::string(gmi::gen::reach_hand_joint));
      auto hand_at = [h](const gmi::Motion& m) {
        return gmi::Vec3(gmi::joint_positions(m, m.frames - 1).row(h).transpose());
      };
      double worst_plain = 0, worst_embed = 0;
      gmi::Synthesizer pp(plain_pp);
      std::vector<gmi::Synthesizer> ep;
      for (int k = 0; k < nR; ++k) ep.emplace_back(epp[k]);
      for (int i = 0; i < N; ++i) {
        const Eigen::VectorXd c = samples.controls.row(i).transpose();
        const gmi::Vec3 truth = hand_at(samples.clips[static_cast<std::size_t>(i)]);
        worst_plain = std::max(worst_plain, (hand_at(pp.synthesize(c)) - truth).norm());
        for (int k = 0; k < nR; ++k)
          worst_embed = std::max(
              worst_embed, (hand_at(ep[k].synthesize(embed_control(c, emb[k]))) - truth).norm());
      }
      std::printf("self-check, synthesis at the samples' controls: hand 3D MAX against the "
                  "sample's %.1e cm (demo per-pose), %.1e cm (embedded per-pose)\n",
                  worst_plain, worst_embed);
    }
    const Eigen::MatrixXd controls = gmi::uniform_controls(*plain_pp, 500, rs.seed);
    const int S = static_cast<int>(controls.rows());
    const gmi::bench::ReachJudge judge(*plain_pp, rs.radius);

    // Rows: 0 demo per-pose, 1 demo rbf, 2 per-pose +aim, 3 rbf +aim, 4 trend (the linear drift
    // alone), then the same five per embedding.
    std::vector<EmbedRow> rows;
    auto add = [&](const std::string& name, int ref_plain, int ref_embed, int Rk) {
      EmbedRow r;
      r.name = name;
      r.control.resize(S);
      r.hand.resize(S);
      r.ref_plain = ref_plain;
      r.ref_embed = ref_embed;
      r.R_index = Rk;
      rows.push_back(r);
      return static_cast<int>(rows.size()) - 1;
    };
    add("per-pose (demo)", 1, -1, -1);
    add("rbf (demo)", 1, -1, -1);
    add("per-pose +aim (demo)", 3, -1, -1);
    add("rbf +aim (demo)", 3, -1, -1);
    add("trend (demo)", 1, -1, -1);
    for (int k = 0; k < nR; ++k) {
      char name[64];
      const int base = static_cast<int>(rows.size());
      std::snprintf(name, sizeof name, "e per-pose %s", emb[k].label.c_str());
      add(name, 1, base + 1, k);
      std::snprintf(name, sizeof name, "e rbf %s", emb[k].label.c_str());
      add(name, 1, base + 1, k);
      std::snprintf(name, sizeof name, "e per-pose +aim %s", emb[k].label.c_str());
      add(name, 3, base + 3, k);
      std::snprintf(name, sizeof name, "e rbf +aim %s", emb[k].label.c_str());
      add(name, 3, base + 3, k);
      std::snprintf(name, sizeof name, "e trend %s", emb[k].label.c_str());
      add(name, 1, base + 1, k);
    }
    Eigen::VectorXd rho_plain(S);
    Eigen::MatrixXd rho_embed(S, nR);
    EmbedWeightStats w_plain;
    std::vector<EmbedWeightStats> w_embed(nR);
    double residual = 0;
    Eigen::MatrixX3d hands(N, 3);
    for (int i = 0; i < N; ++i) {
      const gmi::Motion& m = samples.clips[static_cast<std::size_t>(i)];
      hands.row(i) = gmi::joint_positions(m, m.frames - 1).row(judge.hand);
    }
    {
      gmi::Synthesizer pp(plain_pp), rb(plain_rbf), tr(plain_trend);
      for (int s = 0; s < S; ++s) {
        const Eigen::VectorXd c = controls.row(s).transpose();
        gmi::Motion m = pp.synthesize(c);
        rho_plain[s] = pp.reliability();
        w_plain.add(embed_weights(pp, samples, &residual), hands,
                    gmi::gen::reach_target(rs.radius, c[0], c[1]), S);
        rows[0].control[s] = judge.control(m, c);
        rows[0].hand[s] = judge.hand_error(m, c);
        m = rb.synthesize(c);
        rows[1].control[s] = judge.control(m, c);
        rows[1].hand[s] = judge.hand_error(m, c);
        m = gmi::interp::aim(pp, c, aim_settings).motion;
        rows[2].control[s] = judge.control(m, c);
        rows[2].hand[s] = judge.hand_error(m, c);
        m = gmi::interp::aim(rb, c, aim_settings).motion;
        rows[3].control[s] = judge.control(m, c);
        rows[3].hand[s] = judge.hand_error(m, c);
        m = tr.synthesize(c);
        rows[4].control[s] = judge.control(m, c);
        rows[4].hand[s] = judge.hand_error(m, c);
      }
    }
    for (int k = 0; k < nR; ++k) {
      gmi::Synthesizer pp(epp[k]), rb(erbf[k]), tr(etrend[k]);
      const int base = 5 + 5 * k;
      for (int s = 0; s < S; ++s) {
        const Eigen::VectorXd c = controls.row(s).transpose();
        const Eigen::VectorXd e = embed_control(c, emb[k]);
        gmi::Motion m = pp.synthesize(e);
        rho_embed(s, k) = pp.reliability();
        w_embed[k].add(embed_weights(pp, samples, &residual), hands,
                       gmi::gen::reach_target(rs.radius, c[0], c[1]), S);
        rows[base].control[s] = judge.control(m, c);
        rows[base].hand[s] = judge.hand_error(m, c);
        m = rb.synthesize(e);
        rows[base + 1].control[s] = judge.control(m, c);
        rows[base + 1].hand[s] = judge.hand_error(m, c);
        m = embed_aim(pp, judge, c, emb[k], aim_settings);
        rows[base + 2].control[s] = judge.control(m, c);
        rows[base + 2].hand[s] = judge.hand_error(m, c);
        m = embed_aim(rb, judge, c, emb[k], aim_settings);
        rows[base + 3].control[s] = judge.control(m, c);
        rows[base + 3].hand[s] = judge.hand_error(m, c);
        m = tr.synthesize(e);
        rows[base + 4].control[s] = judge.control(m, c);
        rows[base + 4].hand[s] = judge.hand_error(m, c);
      }
    }
    std::printf("last frame, per-pose's effective weights b (V^T b = its pose vector to %.1e): mean "
                "negative mass; RMS over targets of |sum_i b_i hand_i - target| (the same weights "
                "on the samples' hand positions), cm, against the decoded hand's RMSE:\n  demo "
                "%.3f, %.2f / %.2f\n",
                residual, w_plain.negative, std::sqrt(w_plain.blended_sq),
                std::sqrt(rows[0].hand.squaredNorm() / S));
    for (int k = 0; k < nR; ++k)
      std::printf("  %s %.3f, %.2f / %.2f\n", emb[k].label.c_str(), w_embed[k].negative,
                  std::sqrt(w_embed[k].blended_sq),
                  std::sqrt(rows[5 + 5 * k].hand.squaredNorm() / S));
    embed_table("A: rho of the demo's per-pose model", rows, rho_plain,
                [](const EmbedRow&) { return true; });
    for (int k = 0; k < nR; ++k) {
      char title[96];
      std::snprintf(title, sizeof title, "B: rho of the embedded per-pose model %s", emb[k].label.c_str());
      const Eigen::VectorXd rk = rho_embed.col(k);
      embed_table(title, rows, rk, [k](const EmbedRow& r) { return r.R_index < 0 || r.R_index == k; });
    }
    // Summary: per row, the worst region's hand 3D ratio (MAX or RMSE) to the demo's rbf and to
    // the same embedding's rbf, with rho of the demo's per-pose model and with the row's own
    // per-pose rho, and Pearson(hand 3D, own rho).
    std::printf("\nsummary, hand 3D: worst region ratio (MAX or RMSE, all and rho >= 0.9/0.8/0.7) "
                "| to demo rbf, demo rho | to demo rbf, own rho | to own rbf, own rho | "
                "Pearson(hand, own rho) | own regions | targets with control error > 0.1\n");
    for (const auto& r : rows) {
      const Eigen::VectorXd own =
          r.R_index < 0 ? rho_plain : Eigen::VectorXd(rho_embed.col(r.R_index));
      const Eigen::VectorXd& plain_ref = rows[static_cast<std::size_t>(r.ref_plain)].hand;
      const double w1 = gmi::bench::worst_region_ratio(r.hand, plain_ref, rho_plain);
      const double w2 = gmi::bench::worst_region_ratio(r.hand, plain_ref, own);
      const double w3 = r.ref_embed >= 0
                            ? gmi::bench::worst_region_ratio(
                                  r.hand, rows[static_cast<std::size_t>(r.ref_embed)].hand, own)
                            : -1;
      std::printf("%-28s | %5.2f | %5.2f | %5.2f | %5.2f | %d/%d/%d | %d\n", r.name.c_str(), w1, w2, w3,
                  gmi::pearson(r.hand, own), static_cast<int>((own.array() >= 0.9).count()),
                  static_cast<int>((own.array() >= 0.8).count()),
                  static_cast<int>((own.array() >= 0.7).count()),
                  static_cast<int>((r.control.array() > 0.1).count()));
    }
    // Where aiming does not converge (control error > 0.1 after aiming): the targets by fifths of
    // the turn's range and by height below / above the middle of its range.
    std::printf("\naimed rows with targets missed by more than 0.1: counts by fifth of the turn "
                "range | by height below / above the middle\n");
    for (const auto& r : rows) {
      if (r.name.find("+aim") == std::string::npos) continue;
      int turn_bins[5] = {0, 0, 0, 0, 0}, low = 0, high = 0, total = 0;
      const Eigen::VectorXd lo = plain_pp->lower(), hi = plain_pp->upper();
      for (int s = 0; s < S; ++s) {
        if (!(r.control[s] > 0.1)) continue;
        ++total;
        const double f = (controls(s, 0) - lo[0]) / (hi[0] - lo[0]);
        ++turn_bins[std::clamp(static_cast<int>(f * 5), 0, 4)];
        (controls(s, 1) < 0.5 * (lo[1] + hi[1]) ? low : high) += 1;
      }
      if (total == 0) continue;
      std::printf("%-28s | %d/%d/%d/%d/%d | %d / %d\n", r.name.c_str(), turn_bins[0],
                  turn_bins[1], turn_bins[2], turn_bins[3], turn_bins[4], low, high);
    }
    std::fflush(stdout);
    fs::remove_all(dir);
  }
  return 0;
}
