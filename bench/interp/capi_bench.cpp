// The C ABI (libgmi.so, include/gmi/gmi.h) against the C++ Synthesizer it wraps, per output frame
// of a whole motion, on the reaching family of `gmi demo` (16 samples, seed 1): cpp =
// Synthesizer::synthesize (a Motion); capi = gmi_synthesize into caller buffers (rotations and
// translations; capi_positions adds every joint's global position). What the C ABI adds is the
// copy into the caller's buffers, the bounds check and (for positions) forward kinematics.
// Controls cycle through 64 vectors uniform in the bounds.
//
// The family is generated and built once (a few seconds, in a temporary folder); the model goes to
// the C ABI as the file's bytes (gmi_model_load_memory). Run: build/release/bench/interp/gmi_bench_capi

#include <benchmark/benchmark.h>

#include <filesystem>
#include <memory>
#include <vector>

#include "gmi/gmi.h"
#include "gmi/interp/builder.hpp"
#include "gmi/runtime/synthesizer.hpp"
#include "reach_samples.hpp"

namespace {

std::shared_ptr<const gmi::Model> capi_bench_model() {
  static std::shared_ptr<const gmi::Model> model;
  if (model) return model;
  const auto dir = std::filesystem::temp_directory_path() / "gmi_bench_capi_reach16";
  gmi::gen::ReachSettings rs;
  rs.samples = 16;
  const gmi::SampleSet samples = gmi::bench::reach_family_samples(dir, rs);
  gmi::SilentProgress quiet;
  model = gmi::build_model(samples, gmi::BuildSettings::from(samples.manifest), quiet);
  std::filesystem::remove_all(dir);
  return model;
}

void per_frame_counter(benchmark::State& state, long frames) {
  state.counters["per_frame"] = benchmark::Counter(
      static_cast<double>(frames), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_MotionCpp(benchmark::State& state) {
  auto model = capi_bench_model();
  gmi::Synthesizer syn(model);
  const auto controls = gmi::bench::random_controls(*model);
  std::size_t k = 0;
  long frames = 0;
  for (auto _ : state) {
    const gmi::Motion m = syn.synthesize(controls[k]);
    benchmark::DoNotOptimize(m.rotations.data());
    frames += m.frames;
    k = (k + 1) % controls.size();
  }
  per_frame_counter(state, frames);
}

void BM_MotionCapi(benchmark::State& state, bool positions) {
  auto model = capi_bench_model();
  const std::string bytes = model->serialize();
  gmi_model* cm = nullptr;
  gmi_synth* cs = nullptr;
  if (gmi_model_load_memory(bytes.data(), bytes.size(), &cm) != GMI_OK ||
      gmi_synth_create(cm, &cs) != GMI_OK) {
    state.SkipWithError(gmi_last_error());
    return;
  }
  const auto controls = gmi::bench::random_controls(*model);
  const int J = gmi_model_joints(cm);
  int capacity = 0;
  for (const auto& c : controls) {
    int n = 0;
    gmi_synth_frame_count(cs, c.data(), &n);
    capacity = std::max(capacity, n);
  }
  const std::size_t poses = static_cast<std::size_t>(capacity) * J;
  std::vector<double> rot(4 * poses), tr(3 * poses), pos(3 * poses);
  std::size_t k = 0;
  long frames = 0;
  for (auto _ : state) {
    int n = 0;
    if (gmi_synthesize(cs, controls[k].data(), capacity, rot.data(), tr.data(),
                       positions ? pos.data() : nullptr, &n, nullptr) != GMI_OK) {
      state.SkipWithError(gmi_last_error());
      break;
    }
    benchmark::DoNotOptimize(rot.data());
    frames += n;
    k = (k + 1) % controls.size();
  }
  per_frame_counter(state, frames);
  gmi_synth_free(cs);
  gmi_model_free(cm);
}

}  // namespace

BENCHMARK(BM_MotionCpp)->Name("BM_Motion/cpp");
BENCHMARK_CAPTURE(BM_MotionCapi, capi, false)->Name("BM_Motion/capi");
BENCHMARK_CAPTURE(BM_MotionCapi, capi_positions, true)->Name("BM_Motion/capi_positions");
BENCHMARK_MAIN();
