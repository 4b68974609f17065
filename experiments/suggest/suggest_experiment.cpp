// Acceptance experiment of gmi suggest (issue 13): on the demo's reaching family (16 clips), does
// adding the generator's motion at the first suggested control vector help more than adding one
// at a random point? For each seed: the family, its per-pose model, the first suggestion of each
// criterion (control-error, the default; expected-error; integrated-variance; min-after;
// mean-after; maximin; lowest) and one uniform random point inside the bounds; each point gets a
// new noisy clip from the generator (it has ground truth for any target) and the model is rebuilt
// with 17 clips. The rebuilt models keep the base model's p, distance scales and reference clip (a
// capture adds a clip, it does not change the build settings; with p auto, the scales from the
// samples' standard deviations and the reference nearest the centroid, the extra clip changed all
// three and rho moved over the whole domain for reasons other than the capture). Each arm is
// scored by the minimum rho over a 100 x 100 grid of the original bounds (its rebuilt model;
// "held": the base model's kernels with the point added, Synthesizer::reliabilities_after) and by
// the control RMSE at 300 random targets, of the rebuilt model and of a model rebuilt with the
// base model's kernels (BuildSettings::pose_kernels: what the capture's place does without the
// variogram refit). Prints one row per seed (each arm's point and its rebuilt model's mean kernel
// range theta2 over the frames: a refit that lengthens the range raises rho everywhere), then per
// arm the mean gain over the base model with its standard error, the mean difference from the
// random arm's gain with its standard error, and on how many seeds the arm beat random. Not a
// timing benchmark. docs/method.md 8 quotes seeds 1-12 (chosen on), 13-24
// (held out) and 25-48.
//   build/release/experiments/suggest/gmi_experiment_suggest [seeds, default 4] [first seed, default 1]
// With KEEP set in the environment the families, the added clips and the arms' manifests stay in
// $TMPDIR/gmi_experiment_suggest/<seed>/ (e.g. for `gmi map --error` on an arm's model).

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "gmi/eval/evaluate.hpp"
#include "gmi/eval/reliability_tools.hpp"
#include "gmi/gen/family.hpp"
#include "gmi/interp/manifest_writer.hpp"
#include "gmi/runtime/kernel_series.hpp"
#include "gmi/runtime/reliability_grid.hpp"
#include "gmi/runtime/synthesizer.hpp"
#include "gmi/motion/bvh_io.hpp"

namespace fs = std::filesystem;

namespace {

struct Score {
  double min_rho = 0, held_min_rho = 0, rmse = 0;
  double range = 0;  // mean over frames of the reliability kernel's range theta2 (normalized units)
};

double rmse_of(const std::shared_ptr<const gmi::Model>& m, const gmi::Model& base,
               std::uint64_t seed) {
  const Eigen::MatrixXd c = gmi::uniform_controls(base, 300, seed + 1000);
  Eigen::VectorXd rho(c.rows());
  gmi::Synthesizer(m).reliabilities(c, rho);
  gmi::SilentProgress quiet;
  return gmi::control_accuracy(m, c, rho, {0.0}, quiet).regions[0].rmse;
}

gmi::interp::GridSpec grid_of(const gmi::Model& base) {
  gmi::interp::GridSpec g;
  g.nx = g.ny = 100;
  g.x_min = base.lower()[0], g.x_max = base.upper()[0];
  g.y_min = base.lower()[1], g.y_max = base.upper()[1];
  return g;
}

Score score(const std::shared_ptr<const gmi::Model>& m, const std::shared_ptr<const gmi::Model>& base,
            const Eigen::VectorXd* added, std::uint64_t seed) {
  Score s;
  s.range = gmi::interp::kernel_series(*m).theta2.mean();
  const auto grid = gmi::interp::reliability_grid(*m, grid_of(*base));
  s.min_rho = grid.rho.minCoeff();
  if (added) {
    // The same grid, the base model's kernels, the point added.
    Eigen::MatrixXd cells(grid.xs.size() * grid.ys.size(), 2);
    for (Eigen::Index j = 0; j < grid.ys.size(); ++j)
      for (Eigen::Index i = 0; i < grid.xs.size(); ++i)
        cells.row(j * grid.xs.size() + i) << grid.xs[i], grid.ys[j];
    Eigen::MatrixXd r(cells.rows(), 1);
    gmi::Synthesizer(base).reliabilities_after(cells, added->transpose(), r);
    s.held_min_rho = r.minCoeff();
  } else {
    s.held_min_rho = s.min_rho;
  }
  s.rmse = rmse_of(m, *base, seed);
  return s;
}

// The family's manifest with one more clip (the generator's noisy reach to c), built with the
// base model's p, scales and reference; with `held`, also with the base model's kernels (no
// variogram refit: what the capture's place alone does).
std::shared_ptr<const gmi::Model> with_clip(gmi::Manifest m, const fs::path& dir, const gmi::gen::ReachSettings& rs,
                                            const Eigen::VectorXd& c, const std::string& name,
                                            const gmi::Model* held = nullptr) {
  const fs::path file = dir / (name + ".bvh");
  gmi::save_bvh(gmi::gen::reach_motion(rs, c[0], c[1], gmi::gen::reach_clip_seed(rs.seed, 999)),
                file);
  gmi::ManifestClip clip;
  clip.name = name;
  clip.file = fs::absolute(file);
  m.clips.push_back(clip);
  m.path = dir / (name + ".toml");
  gmi::write_manifest(m);
  const gmi::Manifest loaded = gmi::load_manifest(m.path);
  gmi::SilentProgress quiet;
  gmi::BuildSettings bs = gmi::BuildSettings::from(loaded);
  if (held) {
    bs.pose_kernels.resize(static_cast<std::size_t>(held->frames()));
    for (int t = 0; t < held->frames(); ++t)
      bs.pose_kernels[static_cast<std::size_t>(t)] = {held->frame(t).reliability_variogram,
                                                      held->frame(t).reliability_sill};
  }
  return gmi::build_model(gmi::prepare_samples(loaded, quiet), bs, quiet);
}

struct Stat {
  std::vector<double> v;
  double mean() const {
    double s = 0;
    for (double x : v) s += x;
    return v.empty() ? 0 : s / static_cast<double>(v.size());
  }
  double se() const {
    if (v.size() < 2) return 0;
    const double m = mean();
    double s = 0;
    for (double x : v) s += (x - m) * (x - m);
    return std::sqrt(s / static_cast<double>(v.size() - 1) / static_cast<double>(v.size()));
  }
};

}  // namespace

int main(int argc, char** argv) {
  const int seeds = argc > 1 ? std::atoi(argv[1]) : 4;
  const int first = argc > 2 ? std::atoi(argv[2]) : 1;
  const fs::path root = fs::temp_directory_path() / "gmi_experiment_suggest";
  using gmi::eval::SuggestCriterion;
  const std::vector<SuggestCriterion> criteria = {
      SuggestCriterion::ExpectedError, SuggestCriterion::ControlError,
      SuggestCriterion::IntegratedVariance,
      SuggestCriterion::MinAfter,      SuggestCriterion::MeanAfter,
      SuggestCriterion::Maximin,       SuggestCriterion::Lowest};
  std::vector<std::string> arm_names;
  for (auto c : criteria) arm_names.push_back(gmi::eval::criterion_name(c));
  arm_names.push_back("random");
  const std::size_t kArms = arm_names.size();
  // Per arm, per seed: gains over the base (min rho rebuilt, min rho held, RMSE lowered rebuilt,
  // RMSE lowered with the kernels held) and the same minus the random arm's.
  std::vector<std::array<Stat, 4>> gain(kArms), vs_random(kArms);
  std::vector<std::array<int, 4>> wins(kArms, {0, 0, 0, 0});
  std::printf(
      "seed | base: min rho, RMSE | per arm: min rho (rebuilt), min rho (held), RMSE (rebuilt), "
      "RMSE (kernels held) at (turn, height), rebuilt range\n");
  for (int k = first; k < first + seeds; ++k) {
    gmi::gen::ReachSettings rs;
    rs.seed = static_cast<std::uint64_t>(k);
    const fs::path dir = root / std::to_string(k);
    fs::remove_all(dir);
    const auto fam = gmi::gen::write_reach_family(dir, rs);
    gmi::Manifest m = gmi::load_manifest(fam.manifest);
    gmi::SilentProgress quiet;
    gmi::BuildReport rep;
    auto base = gmi::build_model(gmi::prepare_samples(m, quiet), gmi::BuildSettings::from(m),
                                 quiet, &rep);
    // The capture keeps the base model's build settings.
    m.variogram.p.fixed = rep.shape;
    m.scales.assign(base->scales().data(), base->scales().data() + base->scales().size());
    m.reference = base->sample_names()[static_cast<std::size_t>(base->reference())];
    std::vector<Eigen::VectorXd> points;
    for (auto crit : criteria) {
      gmi::eval::SuggestSettings ss;
      ss.count = 1;
      ss.criterion = crit;
      points.push_back(gmi::eval::suggest_captures(*base, ss).at(0).control);
    }
    points.push_back(gmi::uniform_controls(*base, 1, 7919 * rs.seed + 13).row(0).transpose());
    const Score b = score(base, base, nullptr, rs.seed);
    std::printf("%4d | %.3f, %.2f (p = %s, range %.2f) |", k, b.min_rho, b.rmse,
                rep.shape.name().c_str(), b.range);
    std::vector<std::array<double, 4>> g(kArms);
    for (std::size_t a = 0; a < kArms; ++a) {
      const Score s = score(with_clip(m, dir, rs, points[a], arm_names[a]), base, &points[a],
                            rs.seed);
      const double held_rmse =
          rmse_of(with_clip(m, dir, rs, points[a], arm_names[a] + "_held", base.get()), *base,
                  rs.seed);
      std::printf(" %s %.3f, %.3f, %.2f, %.2f at (%.0f, %.0f) %.2f |", arm_names[a].c_str(),
                  s.min_rho, s.held_min_rho, s.rmse, held_rmse, points[a][0], points[a][1],
                  s.range);
      g[a] = {s.min_rho - b.min_rho, s.held_min_rho - b.min_rho, b.rmse - s.rmse,
              b.rmse - held_rmse};
    }
    for (std::size_t a = 0; a < kArms; ++a)
      for (int q = 0; q < 4; ++q) {
        gain[a][q].v.push_back(g[a][q]);
        vs_random[a][q].v.push_back(g[a][q] - g[kArms - 1][q]);
        if (g[a][q] > g[kArms - 1][q]) ++wins[a][q];
      }
    std::printf("\n");
    std::fflush(stdout);
    if (!std::getenv("KEEP")) fs::remove_all(dir);
  }
  std::printf(
      "\nmean (standard error) over %d seeds from %d: gain over the base model; [minus random's "
      "gain, seeds better than random]\n",
      seeds, first);
  std::printf("%-20s %-36s %-36s %-36s %-36s\n", "arm", "min rho raised (rebuilt)",
              "min rho raised (held)", "RMSE lowered (rebuilt)", "RMSE lowered (kernels held)");
  for (std::size_t a = 0; a < kArms; ++a) {
    std::printf("%-20s", arm_names[a].c_str());
    for (int q = 0; q < 4; ++q) {
      char cell[96];
      std::snprintf(cell, sizeof cell, "%+.3f (%.3f) [%+.3f (%.3f), %d]", gain[a][q].mean(),
                    gain[a][q].se(), vs_random[a][q].mean(), vs_random[a][q].se(), wins[a][q]);
      std::printf(" %-36s", cell);
    }
    std::printf("\n");
  }
  return 0;
}
