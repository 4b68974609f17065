// The reaching generator's cost: one clip (a noisy performance to a mid-range target) and a whole
// family of N clips in memory (layout, seeds, every motion; no files), N = 16 as in the demo.

#include <benchmark/benchmark.h>

#include "gmi/gen/family.hpp"

namespace {

void BM_ReachClip(benchmark::State& state) {
  const gmi::gen::ReachSettings s;
  int frames = 0;
  for (auto _ : state) {
    gmi::Motion m = gmi::gen::reach_motion(s, 110, 100, 7);
    frames = m.frames;
    benchmark::DoNotOptimize(m);
  }
  state.counters["frames"] = frames;
}
BENCHMARK(BM_ReachClip)->Unit(benchmark::kMicrosecond);

void BM_ReachFamily(benchmark::State& state) {
  gmi::gen::ReachSettings s;
  s.samples = static_cast<int>(state.range(0));
  long frames = 0;
  for (auto _ : state) {
    frames = 0;
    for (const auto& c : gmi::gen::reach_family_clips("mem", s)) {
      gmi::Motion m = gmi::gen::reach_motion(s, c.turn_deg, c.height, c.noise_seed);
      frames += m.frames;
      benchmark::DoNotOptimize(m);
    }
  }
  state.counters["frames"] = static_cast<double>(frames);
  // Seconds per generated frame (printed with a unit prefix, e.g. 5.2u).
  state.counters["per_frame"] =
      benchmark::Counter(static_cast<double>(frames) * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_ReachFamily)->Arg(16)->Arg(64)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
