// Acceptance experiment of gmi suggest (issue 13): on the demo's reaching family (16 clips), does
// adding the generator's motion at the first suggested control vector help more than adding one
// at a random point? For each seed: the family, its per-pose model, the first suggestion and one
// uniform random point inside the bounds; each point gets a new noisy clip from the generator (it
// has ground truth for any target), the model is rebuilt with 17 clips, and both are scored by
// the minimum rho over a 100 x 100 grid of the original bounds and by the control RMSE at 300
// random targets. Prints one row per seed and the means. Not a timing benchmark (run.sh skips it).
//   build/release/bench/eval/gmi_experiment_suggest [seeds, default 4]

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "gmi/eval/evaluate.hpp"
#include "gmi/eval/reliability_tools.hpp"
#include "gmi/gen/family.hpp"
#include "gmi/interp/manifest_writer.hpp"
#include "gmi/interp/reliability_grid.hpp"
#include "gmi/interp/synthesizer.hpp"
#include "gmi/motion/bvh_io.hpp"

namespace fs = std::filesystem;

namespace {

struct Score {
  double min_rho = 0, rmse = 0;
};

Score score(const std::shared_ptr<const gmi::Model>& m, const gmi::Model& base,
            std::uint64_t seed) {
  gmi::interp::GridSpec g;
  g.nx = g.ny = 100;
  g.x_min = base.lower()[0], g.x_max = base.upper()[0];
  g.y_min = base.lower()[1], g.y_max = base.upper()[1];
  Score s;
  s.min_rho = gmi::interp::reliability_grid(*m, g).rho.minCoeff();
  const Eigen::MatrixXd c = gmi::uniform_controls(base, 300, seed + 1000);
  Eigen::VectorXd rho(c.rows());
  gmi::Synthesizer(m).reliabilities(c, rho);
  gmi::SilentProgress quiet;
  s.rmse = gmi::control_accuracy(m, c, rho, {0.0}, quiet).regions[0].rmse;
  return s;
}

// The family's manifest with one more clip: the generator's noisy reach to c.
std::shared_ptr<const gmi::Model> with_clip(const gmi::Manifest& m, const fs::path& dir,
                                            const gmi::gen::ReachSettings& rs,
                                            const Eigen::VectorXd& c, const std::string& name) {
  const fs::path file = dir / (name + ".bvh");
  gmi::save_bvh(gmi::gen::reach_motion(rs, c[0], c[1], gmi::gen::reach_clip_seed(rs.seed, 999)),
                file);
  gmi::Manifest plus = m;
  gmi::ManifestClip clip;
  clip.name = name;
  clip.file = fs::absolute(file);
  plus.clips.push_back(clip);
  plus.path = dir / (name + ".toml");
  gmi::write_manifest(plus);
  const gmi::Manifest loaded = gmi::load_manifest(plus.path);
  gmi::SilentProgress quiet;
  return gmi::build_model(gmi::prepare_samples(loaded, quiet), gmi::BuildSettings::from(loaded),
                          quiet);
}

}  // namespace

int main(int argc, char** argv) {
  const int seeds = argc > 1 ? std::atoi(argv[1]) : 4;
  const fs::path root = fs::temp_directory_path() / "gmi_experiment_suggest";
  double sum[6] = {0, 0, 0, 0, 0, 0};
  std::printf(
      "seed | base: min rho, RMSE | + suggested: min rho, RMSE | + random: min rho, RMSE\n");
  for (int k = 1; k <= seeds; ++k) {
    gmi::gen::ReachSettings rs;
    rs.seed = static_cast<std::uint64_t>(k);
    const fs::path dir = root / std::to_string(k);
    fs::remove_all(dir);
    const auto fam = gmi::gen::write_reach_family(dir, rs);
    const gmi::Manifest m = gmi::load_manifest(fam.manifest);
    gmi::SilentProgress quiet;
    auto base =
        gmi::build_model(gmi::prepare_samples(m, quiet), gmi::BuildSettings::from(m), quiet);
    gmi::eval::SuggestSettings ss;
    ss.count = 1;
    const Eigen::VectorXd sug = gmi::eval::suggest_captures(*base, ss).at(0).control;
    const Eigen::VectorXd rnd =
        gmi::uniform_controls(*base, 1, 7919 * rs.seed + 13).row(0).transpose();
    const Score b = score(base, *base, rs.seed);
    const Score s = score(with_clip(m, dir, rs, sug, "suggested"), *base, rs.seed);
    const Score r = score(with_clip(m, dir, rs, rnd, "random"), *base, rs.seed);
    std::printf("%4d | %.3f, %.2f | %.3f, %.2f at (%.1f, %.1f) | %.3f, %.2f at (%.1f, %.1f)\n", k,
                b.min_rho, b.rmse, s.min_rho, s.rmse, sug[0], sug[1], r.min_rho, r.rmse, rnd[0],
                rnd[1]);
    const double v[6] = {b.min_rho, b.rmse, s.min_rho, s.rmse, r.min_rho, r.rmse};
    for (int i = 0; i < 6; ++i) sum[i] += v[i] / seeds;
    fs::remove_all(dir);
  }
  std::printf("mean | %.3f, %.2f | %.3f, %.2f | %.3f, %.2f\n", sum[0], sum[1], sum[2], sum[3],
              sum[4], sum[5]);
  std::printf("min rho raised by %.3f (suggested) vs %.3f (random); RMSE lowered by %.2f vs %.2f\n",
              sum[2] - sum[0], sum[4] - sum[0], sum[1] - sum[3], sum[1] - sum[5]);
  return 0;
}
