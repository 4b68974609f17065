// Experiment of issue 10 (not a timing benchmark): the reach demo's kernels judged on the whole
// body against the generator's noise-free truth, not on the right hand alone.
//
// For each seed: the demo's reaching family (16 clips) and its comparison (eval::compare_modes as
// gmi demo calls it: the five modes, per-pose with the constraint's leave-one-out axis scales,
// 500 targets uniform in the bounds, every mode plain and aimed with interp::AimSettings{}). For
// each target c the noise-free truth motion gen::reach_motion(settings, c, no noise) (the motion
// whose hand the demo's hand judge, gen::reach_target, measures), and per row and target:
//   body:  eval::pose_error(synthesized, truth, body_root): mean over the body joints and the
//          truth's frames of the joint position error (cm), both motions canonicalized to their
//          frame-0 heading, the synthesized one resampled uniformly to the truth's length, each
//          frame's body-root floor position removed (the walk table's measure);
//   last:  the same at the last frame only;
//   peak:  the MAX over frames of the per-frame mean joint error;
//   hand:  the demo's hand judge (3D distance of the right hand from the target, last frame).
// Tabulated MAX / RMSE over targets, all and within rho >= 0.9 / 0.8 / 0.7 (rho of the per-pose
// model, eval::accuracy_regions), the ratio to rbf (plain to rbf, +aim to rbf +aim), and
// Pearson(error, rho). Timing: synthesized frames against the truth's, mean |difference| and mean
// signed difference (synthesized - truth), frames.
// Floors: at each sample's own control the body error of the sample clip against its noise-free
// truth (the sample noise; mean and max over the samples), and each mode's body error there
// (plain): an interpolating mode reproduces the sample, so it should sit at the floor, not 0.
// Where the body error lives: RMSE over targets of the frame's mean error per tenth of the truth's
// timeline, and per body joint (its error averaged over the frames), every row.
// Self-check: the per-frame errors' mean equals eval::pose_error (max |difference| printed).
// noise scale (gen::ReachSettings::noise_scale, default 1): 0 gives samples that are their own
// noise-free truths (the body error is then the blend's alone, no noise floor).
// Closing summary: per seed, per-pose's MAX/RMSE ratios to rbf, trend and blend-space per region,
// on the body (mean over frames) and the hand, plain and aimed. 5 seeds x 500 targets: ~80 s.
//   build/release/experiments/body_truth/gmi_experiment_body_truth [first seed, default 1] [seeds, default 5]
//       [targets, default 500] [noise scale, default 1]

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "gmi/align/facing.hpp"
#include "gmi/eval/compare.hpp"
#include "gmi/eval/evaluate.hpp"
#include "gmi/metrics/motion_metrics.hpp"
#include "gmi/gen/family.hpp"
#include "gmi/gen/reach.hpp"
#include "gmi/runtime/synthesizer.hpp"
#include "reach_family.hpp"
#include "region_table.hpp"

namespace fs = std::filesystem;

namespace {

// Per-frame mean body joint error of `synthesized` against `truth` (truth.frames entries): the
// frames of eval::pose_error (whose value is the mean of these). With `joints` (skeleton size):
// each body joint's error averaged over the frames (0 for the others).
std::vector<double> body_truth_frame_errors(const gmi::Motion& synthesized,
                                            const gmi::Motion& truth, int body_root,
                                            std::vector<double>* joints = nullptr) {
  const gmi::Motion c = gmi::align::canonicalize_window(truth, body_root, 0);
  const gmi::Motion s =
      gmi::resample_frames(gmi::align::canonicalize_window(synthesized, body_root, 0), c.frames);
  const std::vector<int> body = gmi::body_joints(*truth.skeleton, body_root);
  const gmi::Vec3 up = gmi::up_vector(truth.skeleton->up());
  const auto J = static_cast<std::size_t>(truth.joints());
  std::vector<gmi::Vec3> gs(J), gc(J);
  std::vector<double> out(static_cast<std::size_t>(c.frames));
  if (joints) joints->assign(J, 0.0);
  for (int f = 0; f < c.frames; ++f) {
    gmi::forward_kinematics(*s.skeleton, &s.translations[f * J], &s.rotations[f * J], gs.data());
    gmi::forward_kinematics(*c.skeleton, &c.translations[f * J], &c.rotations[f * J], gc.data());
    const gmi::Vec3 rs = gs[static_cast<std::size_t>(body_root)];
    const gmi::Vec3 rc = gc[static_cast<std::size_t>(body_root)];
    const gmi::Vec3 fs_ = rs - rs.dot(up) * up, fc = rc - rc.dot(up) * up;
    double sum = 0;
    for (int j : body) {
      const double e =
          ((gs[static_cast<std::size_t>(j)] - fs_) - (gc[static_cast<std::size_t>(j)] - fc)).norm();
      sum += e;
      if (joints) (*joints)[static_cast<std::size_t>(j)] += e / c.frames;
    }
    out[static_cast<std::size_t>(f)] = sum / static_cast<double>(body.size());
  }
  return out;
}

struct BodyRow {
  std::string name;
  bool aimed = false;
  Eigen::VectorXd body, last, peak, hand, timing;  // S each; timing: synthesized - truth frames
};

}  // namespace

int main(int argc, char** argv) {
  const int first = argc > 1 ? std::atoi(argv[1]) : 1;
  const int seeds = argc > 2 ? std::atoi(argv[2]) : 5;
  const int targets = argc > 3 ? std::atoi(argv[3]) : 500;
  const double noise_scale = argc > 4 ? std::atof(argv[4]) : 1.0;
  // The closing summary: per seed, kind (body mean, hand 3D) and plain/aimed, per-pose against
  // rbf, blend-space and trend.
  std::vector<std::string> summary;
  for (int seed = first; seed < first + seeds; ++seed) {
    const gmi::bench::ReachFamily family =
        gmi::bench::demo_reach_family("gmi_experiment_body_truth", seed, noise_scale);
    const fs::path& dir = family.dir;
    const gmi::gen::ReachSettings& rs = family.settings;
    const gmi::SampleSet& samples = family.samples;
    gmi::SilentProgress quiet;
    const int body_root = samples.body_root;
    const int hand = samples.skeleton->index(std::string(gmi::gen::reach_hand_joint));

    // The noise-free truth of each target, made once.
    std::map<std::pair<double, double>, gmi::Motion> truths;
    auto truth_of = [&](const Eigen::VectorXd& c) -> const gmi::Motion& {
      const auto key = std::make_pair(c[0], c[1]);
      auto it = truths.find(key);
      if (it == truths.end())
        it = truths.emplace(key, gmi::gen::reach_motion(rs, c[0], c[1], std::nullopt)).first;
      return it->second;
    };
    // Every motion compare_modes judges, in its order (rows, then targets): the body measures.
    std::vector<double> j_body, j_last, j_peak, j_timing;
    // Per row: squared frame-mean errors summed over targets per tenth of the truth's timeline,
    // and squared per-joint (over frames) errors summed over targets.
    const int rows_expected = 2 * static_cast<int>(gmi::eval::comparison_modes().size());
    const int J = samples.skeleton->size();
    Eigen::MatrixXd tenth_sq = Eigen::MatrixXd::Zero(10, rows_expected);
    Eigen::MatrixXd joint_sq = Eigen::MatrixXd::Zero(J, rows_expected);
    std::vector<double> per_joint;
    double check = 0;
    gmi::eval::CompareSettings cs;
    cs.modes = gmi::eval::comparison_modes();
    cs.evaluations = targets;
    cs.seed = rs.seed;
    cs.per_pose_anisotropy = true;
    cs.accuracy.truth = [&](const gmi::Motion& m, const Eigen::VectorXd& c) {
      const gmi::Motion& truth = truth_of(c);
      const std::vector<double> f = body_truth_frame_errors(m, truth, body_root, &per_joint);
      const int row = static_cast<int>(j_body.size()) / targets;
      for (int j = 0; j < J; ++j) joint_sq(j, row) += per_joint[j] * per_joint[j];
      const int F = static_cast<int>(f.size());
      for (int d = 0; d < 10; ++d) {
        const int a = d * F / 10, b = std::max(a + 1, (d + 1) * F / 10);
        double sq = 0;
        for (int t = a; t < b && t < F; ++t) sq += f[t] * f[t];
        tenth_sq(d, row) += sq / (b - a);
      }
      double mean = 0;
      for (double v : f) mean += v / static_cast<double>(f.size());
      check = std::max(check, std::abs(mean - gmi::pose_error(m, truth, body_root)));
      j_body.push_back(mean);
      j_last.push_back(f.back());
      j_peak.push_back(*std::max_element(f.begin(), f.end()));
      j_timing.push_back(m.frames - truth.frames);
      const Eigen::MatrixX3d p = gmi::joint_positions(m, m.frames - 1);
      return (p.row(hand).transpose() - gmi::gen::reach_target(rs.radius, c[0], c[1])).norm();
    };
    cs.aim = gmi::interp::AimSettings{};
    const gmi::eval::Comparison cmp = gmi::eval::compare_modes(samples.manifest, samples, cs, quiet);
    const Eigen::VectorXd& rho = cmp.rho;
    const int S = static_cast<int>(cmp.controls.rows());
    if (S != targets || j_body.size() != cmp.rows.size() * static_cast<std::size_t>(S) ||
        static_cast<int>(cmp.rows.size()) > rows_expected) {
      std::fprintf(stderr, "unexpected judge calls: %zu for %zu rows of %d targets\n",
                   j_body.size(), cmp.rows.size(), S);
      return 1;
    }
    std::vector<BodyRow> rows;
    for (std::size_t k = 0; k < cmp.rows.size(); ++k) {
      BodyRow r;
      r.name = std::string(gmi::to_string(cmp.rows[k].mode)) + (cmp.rows[k].aimed ? " +aim" : "");
      r.aimed = cmp.rows[k].aimed;
      auto take = [&](const std::vector<double>& v) {
        return Eigen::Map<const Eigen::VectorXd>(v.data() + k * S, S).eval();
      };
      r.body = take(j_body);
      r.last = take(j_last);
      r.peak = take(j_peak);
      r.timing = take(j_timing);
      r.hand = cmp.rows[k].accuracy.truth_errors;
      rows.push_back(r);
    }

    // Floors at the samples' own controls.
    const int N = samples.size();
    double floor_mean = 0, floor_max = 0, floor_timing = 0;
    for (int i = 0; i < N; ++i) {
      const gmi::Motion& clip = samples.clips[static_cast<std::size_t>(i)];
      const gmi::Motion& truth = truth_of(samples.controls.row(i).transpose());
      const double e = gmi::pose_error(clip, truth, body_root);
      floor_mean += e / N;
      floor_max = std::max(floor_max, e);
      floor_timing += std::abs(clip.frames - truth.frames) / static_cast<double>(N);
    }
    std::printf("## seed %d: %d samples, %d targets\n", seed, N, S);
    std::printf("self-check: per-frame mean vs eval::pose_error, max |difference| %.2e cm\n",
                check);
    std::printf("noise floor (a sample's clip against its own noise-free truth, body mean cm): "
                "mean %.2f, max %.2f over the %d samples; timing: mean |clip - truth| %.2f "
                "frames\n",
                floor_mean, floor_max, N, floor_timing);
    std::printf("each mode at the samples' own controls (plain), body mean cm, mean over the "
                "samples (mean |mode - floor|):");
    for (std::size_t k = 0; k < cmp.models.size(); ++k) {
      gmi::Synthesizer syn(cmp.models[k]);
      double mean = 0, dev = 0;
      for (int i = 0; i < N; ++i) {
        const Eigen::VectorXd c = samples.controls.row(i).transpose();
        const gmi::Motion& truth = truth_of(c);
        const double e = gmi::pose_error(syn.synthesize(c), truth, body_root);
        const double fl =
            gmi::pose_error(samples.clips[static_cast<std::size_t>(i)], truth, body_root);
        mean += e / N;
        dev += std::abs(e - fl) / N;
      }
      std::printf(" %s %.2f (%.3f);", std::string(gmi::to_string(cmp.models[k]->mode())).c_str(), mean, dev);
    }
    std::printf("\n");

    const Eigen::VectorXd* rbf_ref[2][4] = {};
    for (const auto& r : rows)
      if (r.name.rfind("rbf", 0) == 0) {
        const int a = r.aimed ? 1 : 0;
        rbf_ref[a][0] = &r.body;
        rbf_ref[a][1] = &r.last;
        rbf_ref[a][2] = &r.peak;
        rbf_ref[a][3] = &r.hand;
      }
    const char* kinds[4] = {"body vs truth, mean over frames (cm)", "body vs truth, last frame (cm)",
                            "body vs truth, MAX over frames of the frame's mean (cm)",
                            "hand 3D (the demo's judge, cm)"};
    for (int kind = 0; kind < 4; ++kind) {
      auto pick = [&](const BodyRow& r) -> const Eigen::VectorXd& {
        return kind == 0 ? r.body : kind == 1 ? r.last : kind == 2 ? r.peak : r.hand;
      };
      std::printf("\n%s, MAX / RMSE (n) | all | rho >= 0.9 | >= 0.8 | >= 0.7 | Pearson(., rho)\n",
                  kinds[kind]);
      for (const auto& r : rows)
        std::printf("%-18s%s | %5.2f\n", r.name.c_str(),
                    gmi::bench::region_cells(pick(r), rho).c_str(), gmi::pearson(pick(r), rho));
      std::printf("ratio to rbf (+aim rows to rbf +aim), MAX / RMSE | all | >= 0.9 | >= 0.8 | "
                  ">= 0.7\n");
      for (const auto& r : rows)
        std::printf(
            "%-18s%s\n", r.name.c_str(),
            gmi::bench::region_ratio_cells(pick(r), *rbf_ref[r.aimed ? 1 : 0][kind], rho).c_str());
    }
    for (int kind : {0, 3})
      for (int aimed = 0; aimed < 2; ++aimed) {
        const BodyRow* pp = nullptr;
        std::vector<const BodyRow*> others;
        for (const char* want : {"per-pose", "rbf", "trend", "blend-space"})
          for (const auto& r : rows)
            if (r.aimed == (aimed == 1) &&
                r.name.compare(0, r.name.find(' '), want) == 0)
              (std::string(want) == "per-pose" ? pp : others.emplace_back()) = &r;
        auto pick = [&](const BodyRow& r) -> const Eigen::VectorXd& {
          return kind == 0 ? r.body : r.hand;
        };
        std::string line = std::to_string(seed) + " | " + (kind == 0 ? "body" : "hand") +
                           (aimed ? " +aim" : "     ");
        for (const BodyRow* o : others) {
          bool ahead = true;
          line += " |";
          for (const gmi::bench::RegionRatio& v :
               gmi::bench::region_ratios(pick(*pp), pick(*o), rho)) {
            if (v.count == 0) {  // an empty region
              line += " -";
              continue;
            }
            char buf[32];
            std::snprintf(buf, sizeof buf, " %.2f/%.2f", v.max, v.rmse);
            line += buf;
            ahead = ahead && v.max < 1 && v.rmse < 1;
          }
          line += ahead ? " (ahead)" : "";
        }
        char buf[64];
        std::snprintf(buf, sizeof buf, " | %.2f, %.2f", gmi::pearson(pick(*pp), rho),
                      gmi::pearson(pick(*others[0]), rho));
        line += buf;
        summary.push_back(line);
      }
    std::printf("\nRMSE over targets of the frame's mean body error (cm) per tenth of the truth's "
                "timeline, then per body joint of its mean over frames:");
    for (const auto& r : rows) std::printf(" %s |", r.name.c_str());
    std::printf("\n");
    for (int d = 0; d < 10; ++d) {
      std::printf("  tenth %2d      ", d + 1);
      for (std::size_t k = 0; k < rows.size(); ++k)
        std::printf(" %6.2f", std::sqrt(tenth_sq(d, static_cast<int>(k)) / S));
      std::printf("\n");
    }
    for (int j : gmi::body_joints(*samples.skeleton, body_root)) {
      std::printf("  %-14s", samples.skeleton->joint(j).name.c_str());
      for (std::size_t k = 0; k < rows.size(); ++k)
        std::printf(" %6.2f", std::sqrt(joint_sq(j, static_cast<int>(k)) / S));
      std::printf("\n");
    }
    std::printf("\ntiming, synthesized - truth frames: mean |.| / mean / MAX |.|\n");
    for (const auto& r : rows)
      std::printf("%-18s %6.2f / %6.2f / %4.0f\n", r.name.c_str(), r.timing.cwiseAbs().mean(),
                  r.timing.mean(), r.timing.cwiseAbs().maxCoeff());
    std::fflush(stdout);
    fs::remove_all(dir);
  }
  std::printf("\n## summary: per-pose over rbf | over trend | over blend-space, MAX/RMSE ratio in "
              "all, rho >= 0.9, >= 0.8, >= 0.7 (-: an empty region; 'ahead': every ratio of a "
              "non-empty region < 1) | Pearson(., rho) of per-pose, rbf\nseed | judge");
  std::printf("\n");
  for (const auto& line : summary) std::printf("%s\n", line.c_str());
  return 0;
}
