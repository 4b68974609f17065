// Cost of aiming (runtime/aim.hpp) against one plain synthesis, per motion, on the generated
// reaching family of `gmi demo` (16 samples, seed 1): plain = synthesize + measure c_hat with the
// model's extractor (what a user who checks the result pays); aimed = interp::aim with the default
// settings (up to 4 corrections; the counter "motions" is the mean number synthesized). Targets
// cycle through 64 control vectors uniform in the bounds.
//
// The family is generated and built once per mode (a few seconds, in a temporary folder). Run:
// build/release/bench/interp/gmi_bench_aim

#include <benchmark/benchmark.h>

#include <filesystem>
#include <map>

#include "gmi/gen/family.hpp"
#include "gmi/runtime/aim.hpp"
#include "gmi/interp/builder.hpp"
#include "gmi/runtime/extract.hpp"
#include "gmi/runtime/synthesizer.hpp"
#include "reach_samples.hpp"

namespace {

std::shared_ptr<const gmi::Model> aim_bench_model(gmi::Mode mode) {
  static std::map<int, std::shared_ptr<const gmi::Model>> cache;
  if (auto it = cache.find(static_cast<int>(mode)); it != cache.end()) return it->second;
  const auto dir = std::filesystem::temp_directory_path() / "gmi_bench_aim_reach16";
  gmi::gen::ReachSettings rs;
  rs.samples = 16;
  const gmi::SampleSet samples = gmi::bench::reach_family_samples(dir, rs);
  gmi::SilentProgress quiet;
  gmi::BuildSettings bs = gmi::BuildSettings::from(samples.manifest);
  bs.mode = mode;
  bs.variogram.p.fixed = gmi::geostat::VariogramShape::stable(1.5);  // the build is not measured
  auto m = gmi::build_model(samples, bs, quiet);
  std::filesystem::remove_all(dir);
  cache[static_cast<int>(mode)] = m;
  return m;
}

void BM_PlainMotion(benchmark::State& state, gmi::Mode mode) {
  auto model = aim_bench_model(mode);
  gmi::Synthesizer syn(model);
  const auto targets = gmi::bench::random_controls(*model);
  std::size_t k = 0;
  for (auto _ : state) {
    const gmi::Motion m = syn.synthesize(targets[k]);
    benchmark::DoNotOptimize(gmi::extract_control(m, model->extractor(), model->body_root()));
    k = (k + 1) % targets.size();
  }
  state.counters["motions"] = 1;
  state.SetLabel(std::string(gmi::to_string(mode)) + " plain, reach 16");
}

void BM_AimedMotion(benchmark::State& state, gmi::Mode mode) {
  auto model = aim_bench_model(mode);
  gmi::Synthesizer syn(model);
  const auto targets = gmi::bench::random_controls(*model);
  std::size_t k = 0;
  double motions = 0, queries = 0;
  for (auto _ : state) {
    const gmi::interp::AimResult a = gmi::interp::aim(syn, targets[k]);
    benchmark::DoNotOptimize(a.motion.frames);
    motions += a.syntheses;
    ++queries;
    k = (k + 1) % targets.size();
  }
  state.counters["motions"] = queries > 0 ? motions / queries : 0;
  state.SetLabel(std::string(gmi::to_string(mode)) + " aimed, reach 16");
}

}  // namespace

BENCHMARK_CAPTURE(BM_PlainMotion, per_pose, gmi::Mode::PerPose)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_AimedMotion, per_pose, gmi::Mode::PerPose)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PlainMotion, rbf, gmi::Mode::Rbf)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_AimedMotion, rbf, gmi::Mode::Rbf)->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
