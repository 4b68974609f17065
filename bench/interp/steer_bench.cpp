// The live steering controller (gmi::Steer, issue 26): advance() per character per frame at 60 fps
// on the 26-walk model (N = 26, the walk model gmi demo --walk builds), its median and 99th
// percentile over every frame of the run (a window is synthesized once per stride, about one
// frame in 67, spread over the quarter stride before its boundary: SteerSettings::prepare), and a crowd of 1,000 characters advanced on one core (frames per second). The
// control swings every frame (a heading sweeping +-90 degrees, a target circling).
// Data: ../shared/data/mocap (the Bandai walks). Run: build/release/bench/interp/gmi_bench_steer

#include <benchmark/benchmark.h>
#include <time.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <vector>

#include "gmi/core/io.hpp"
#include "gmi/core/progress.hpp"
#include "gmi/eval/demo.hpp"
#include "gmi/interp/builder.hpp"
#include "gmi/interp/manifest.hpp"
#include "gmi/interp/sample_set.hpp"
#include "gmi/runtime/steer.hpp"

namespace {

// This thread's CPU time, microseconds: per-call figures that the machine's other load does not
// inflate (a wall clock would count the time the thread waited for a core).
double thread_cpu_us() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec * 1e6 + t.tv_nsec * 1e-3;
}

// The monotonic wall clock, microseconds: read without a system call (vDSO), so its own cost is
// about 0.03 us against the thread CPU clock's 1.2 us on this machine; on a quiet machine the
// figure of the advance itself. Under load it counts the time the thread waited for a core.
double wall_us() {
  timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return t.tv_sec * 1e6 + t.tv_nsec * 1e-3;
}

std::shared_ptr<const gmi::Model> walk_model() {
  static const std::shared_ptr<const gmi::Model> model = [] {
    const auto dir = std::filesystem::temp_directory_path() / "gmi_bench_steer";
    std::filesystem::create_directories(dir);
    const auto manifest = dir / "walk.toml";
    gmi::write_file_atomic(manifest,
                           gmi::eval::walk_manifest_text(std::filesystem::path(GMI_MOCAP_DIR) /
                                                         "bandai-namco-research-motiondataset"));
    gmi::SilentProgress quiet;
    const gmi::Manifest m = gmi::load_manifest(manifest);
    const gmi::SampleSet samples = gmi::prepare_samples(m, quiet);
    auto model = gmi::build_model(samples, gmi::BuildSettings::from(m), quiet);
    std::filesystem::remove_all(dir);
    return model;
  }();
  return model;
}

gmi::SteerControl swinging(int f, int who) {
  const double t = f / 60.0 + 0.37 * who;
  if (who % 2) return gmi::SteerControl::heading_speed(1.57 * std::sin(0.8 * t), 100);
  return gmi::SteerControl::target(500 * std::cos(0.3 * t), 500 * std::sin(0.3 * t));
}

double percentile(const std::vector<double>& sorted, double p) {
  return sorted[static_cast<std::size_t>(p * static_cast<double>(sorted.size() - 1))];
}

// One character at 60 fps: each iteration one advance, timed alone (thread CPU time, including
// the clock's own cost, clock_us; with wall:1 the monotonic wall clock instead), the next window
// prepared over prepare_pct percent of a stride (SteerSettings::prepare, default 25); median and
// p99 as counters, and the p99 of the frames that carry a share of the next window's synthesis
// (the last prepare strides before a boundary) and of the others.
void BM_SteerAdvance(benchmark::State& state) {
  const auto model = walk_model();
  gmi::SteerSettings s;
  s.policy = state.range(0) ? gmi::SteerSwitch::Resynthesize : gmi::SteerSwitch::NextStride;
  double (*const now)() = state.range(1) ? wall_us : thread_cpu_us;
  s.prepare = state.range(2) / 100.0;
  const double share_from = model->extractor().gait_strides - 1 - s.prepare;
  gmi::Steer steer(model, s);
  std::vector<double> us, share, plain;
  us.reserve(1 << 22);
  share.reserve(1 << 21);
  plain.reserve(1 << 22);
  int f = 0;
  for (auto _ : state) {
    const auto c = swinging(f, 1);
    const double a = now();
    const gmi::SteerFrame& fr = steer.advance(1.0 / 60, c);
    const double b = now();
    benchmark::DoNotOptimize(fr.rotations);
    if (us.size() < us.capacity()) {
      us.push_back(b - a);
      auto& kind = !fr.switched && fr.phase >= share_from ? share : plain;
      if (kind.size() < kind.capacity()) kind.push_back(b - a);
    }
    ++f;
  }
  for (auto* v : {&us, &share, &plain}) std::sort(v->begin(), v->end());
  if (!us.empty()) {
    state.counters["median_us"] = percentile(us, 0.5);
    state.counters["p90_us"] = percentile(us, 0.90);
    state.counters["p95_us"] = percentile(us, 0.95);
    state.counters["p99_us"] = percentile(us, 0.99);
    state.counters["max_us"] = us.back();
  }
  if (!share.empty() && s.policy == gmi::SteerSwitch::NextStride)
    state.counters["p99_us_share"] = percentile(share, 0.99);
  if (!plain.empty()) state.counters["p99_us_plain"] = percentile(plain, 0.99);
  state.counters["N"] = model->samples();
  // The clock's own cost (two reads with nothing between them, median of 10,000): part of every
  // figure above.
  std::vector<double> clock(10000);
  for (double& c : clock) {
    const double a = now();
    c = now() - a;
  }
  std::sort(clock.begin(), clock.end());
  state.counters["clock_us"] = clock[clock.size() / 2];
}
BENCHMARK(BM_SteerAdvance)
    ->Args({0, 0, 25})
    ->Args({0, 1, 25})
    ->Args({0, 1, 50})
    ->Args({1, 0, 25})
    ->ArgNames({"resynthesize", "wall", "prepare_pct"})
    ->Unit(benchmark::kMicrosecond)
    ->MinTime(2);

// 1,000 characters on one core: each iteration advances all of them by one 60 fps frame.
void BM_SteerCrowd(benchmark::State& state) {
  const auto model = walk_model();
  const int n = static_cast<int>(state.range(0));
  std::vector<std::unique_ptr<gmi::Steer>> crowd;
  for (int i = 0; i < n; ++i) {
    gmi::SteerSettings s;
    s.start.floor = Eigen::Vector2d(300.0 * (i % 40), 300.0 * (i / 40));
    crowd.push_back(std::make_unique<gmi::Steer>(model, s, swinging(0, i)));
    // Spread the characters' stride phases, as a crowd's would be.
    for (int k = 0; k < i % 67; ++k) crowd.back()->advance(1.0 / 60, swinging(k, i));
  }
  int f = 0;
  std::vector<double> frame_us;  // each crowd frame's thread CPU time
  frame_us.reserve(1 << 16);
  for (auto _ : state) {
    const double a = thread_cpu_us();
    for (int i = 0; i < n; ++i)
      benchmark::DoNotOptimize(
          crowd[static_cast<std::size_t>(i)]->advance(1.0 / 60, swinging(f, i)).rho);
    if (frame_us.size() < frame_us.capacity()) frame_us.push_back(thread_cpu_us() - a);
    ++f;
  }
  // A game's frame pays for all its characters at once: the crowd frame's median and p99, per
  // character (the clock's 1.2 us spread over the 1,000).
  std::sort(frame_us.begin(), frame_us.end());
  if (!frame_us.empty()) {
    state.counters["frame_median_us_per_character"] = frame_us[frame_us.size() / 2] / n;
    state.counters["frame_p99_us_per_character"] =
        frame_us[static_cast<std::size_t>(0.99 * (frame_us.size() - 1))] / n;
  }
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["us_per_character"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * n,
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert, benchmark::Counter::OneK::kIs1000);
}
BENCHMARK(BM_SteerCrowd)
    ->Arg(1000)
    ->ArgName("characters")
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2);

}  // namespace

BENCHMARK_MAIN();
