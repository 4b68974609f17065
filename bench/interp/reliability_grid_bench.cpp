// Reliability map benchmark (issue 13): interp::reliability_grid of 200 x 200 cells over the
// generated reaching family at N = 69 (the demo's family with 69 samples, 101 aligned frames),
// wall time (the grid runs on every core) and the CPU time of all its threads (cpu_s), beside
// one whole synthesize() of the same model. Target: the 200 x 200 map in under 2 s.
//
// The family is generated and built once (about 30 s, in a temporary folder). Run:
// build/release/bench/interp/gmi_bench_reliability_grid

#include <benchmark/benchmark.h>

#include <ctime>
#include <filesystem>
#include <thread>

#include "gmi/gen/family.hpp"
#include "gmi/interp/builder.hpp"
#include "gmi/runtime/reliability_grid.hpp"
#include "gmi/runtime/synthesizer.hpp"
#include "reach_samples.hpp"

namespace {

std::shared_ptr<const gmi::Model> reach69() {
  static std::shared_ptr<const gmi::Model> model = [] {
    const auto dir = std::filesystem::temp_directory_path() / "gmi_bench_reach69";
    gmi::gen::ReachSettings rs;
    rs.samples = 69;
    const gmi::SampleSet samples = gmi::bench::reach_family_samples(dir, rs);
    gmi::SilentProgress quiet;
    auto m = gmi::build_model(samples, gmi::BuildSettings::from(samples.manifest), quiet);
    std::filesystem::remove_all(dir);
    return m;
  }();
  return model;
}

// CPU time of the whole process (every thread), seconds.
double process_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

void BM_ReliabilityGrid(benchmark::State& state) {
  auto model = reach69();
  gmi::interp::GridSpec spec;
  spec.nx = spec.ny = static_cast<int>(state.range(0));
  double cpu = 0;
  for (auto _ : state) {
    const double t0 = process_cpu_seconds();
    benchmark::DoNotOptimize(gmi::interp::reliability_grid(*model, spec));
    cpu += process_cpu_seconds() - t0;
  }
  // The map's CPU time over all its threads: on a loaded machine the wall time says more about
  // the other work; cpu_s / threads is what an idle machine's wall time would be.
  state.counters["cpu_s"] = cpu / static_cast<double>(state.iterations());
  state.counters["N"] = model->samples();
  state.counters["frames"] = model->frames();
  state.counters["threads"] = std::thread::hardware_concurrency();
  state.SetLabel("wall time, reach family");
}

void BM_SynthesizeOne(benchmark::State& state) {
  auto model = reach69();
  gmi::Synthesizer syn(model);
  const Eigen::VectorXd c = 0.5 * (model->lower() + model->upper());
  for (auto _ : state) benchmark::DoNotOptimize(syn.synthesize(c));
  state.counters["N"] = model->samples();
  state.counters["frames"] = model->frames();
  state.SetLabel("one whole motion, same model");
}

}  // namespace

BENCHMARK(BM_ReliabilityGrid)
    ->Arg(200)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);
BENCHMARK(BM_SynthesizeOne)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_MAIN();
