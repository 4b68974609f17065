// BVH parse and write throughput (MB/s, SetBytesProcessed) on the largest BVH file under
// ../shared/data/mocap, found by size at run time; Motion load; forward kinematics per frame on a
// Bandai clip (22 joints) and a CMU clip (31 joints).

#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>
#include <vector>

#include "gmi/bvh/document.hpp"
#include "gmi/core/io.hpp"
#include "gmi/motion/bvh_io.hpp"

namespace fs = std::filesystem;

namespace {

const fs::path kMocap = GMI_MOCAP_DIR;
const char* kBandai = "bandai-namco-research-motiondataset/dataset-2_walk_normal_001.bvh";
const char* kCmu = "cmu-via-bvh11/131_01.bvh";

// The largest .bvh under the mocap folder; empty when the folder is missing.
fs::path largest_bvh() {
  fs::path best;
  std::uintmax_t best_size = 0;
  std::error_code ec;
  if (!fs::is_directory(kMocap, ec)) return best;
  for (const auto& e : fs::recursive_directory_iterator(kMocap)) {
    if (!e.is_regular_file() || e.path().extension() != ".bvh") continue;
    if (e.file_size() > best_size) {
      best_size = e.file_size();
      best = e.path();
    }
  }
  return best;
}

const std::string& largest_text(std::string* name) {
  static const fs::path path = largest_bvh();
  static const std::string text = path.empty() ? std::string() : gmi::read_file(path);
  *name = path.empty() ? std::string() : fs::relative(path, kMocap).generic_string();
  return text;
}

void BM_BvhParseLargest(benchmark::State& state) {
  std::string name;
  const std::string& text = largest_text(&name);
  if (text.empty()) {
    state.SkipWithError(("no BVH under " + kMocap.string()).c_str());
    return;
  }
  for (auto _ : state) {
    gmi::bvh::Document doc = gmi::bvh::parse(text, name);
    benchmark::DoNotOptimize(doc.frames.data());
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) *
                          static_cast<int64_t>(text.size()));
  state.SetLabel(name + " (" + std::to_string(text.size() / 1024) + " KiB)");
}
BENCHMARK(BM_BvhParseLargest)->Unit(benchmark::kMillisecond);

void BM_BvhWriteLargest(benchmark::State& state) {
  std::string name;
  const std::string& text = largest_text(&name);
  if (text.empty()) {
    state.SkipWithError(("no BVH under " + kMocap.string()).c_str());
    return;
  }
  const gmi::bvh::Document doc = gmi::bvh::parse(text, name);
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::string out = gmi::bvh::write(doc);
    bytes = out.size();
    benchmark::DoNotOptimize(out.data());
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(bytes));
  state.SetLabel(name);
}
BENCHMARK(BM_BvhWriteLargest)->Unit(benchmark::kMillisecond);

void BM_MotionFromBvhLargest(benchmark::State& state) {
  std::string name;
  const std::string& text = largest_text(&name);
  if (text.empty()) {
    state.SkipWithError(("no BVH under " + kMocap.string()).c_str());
    return;
  }
  const gmi::bvh::Document doc = gmi::bvh::parse(text, name);
  for (auto _ : state) {
    gmi::Motion m = gmi::motion_from_bvh(doc);
    benchmark::DoNotOptimize(m.rotations.data());
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * doc.frame_count());
  state.SetLabel(name + ", items = frames");
}
BENCHMARK(BM_MotionFromBvhLargest)->Unit(benchmark::kMillisecond);

// Forward kinematics of one frame (positions only), cycling over the clip's frames.
void fk_per_frame(benchmark::State& state, const char* rel) {
  const fs::path path = kMocap / rel;
  std::error_code ec;
  if (!fs::exists(path, ec)) {
    state.SkipWithError(("missing " + path.string()).c_str());
    return;
  }
  const gmi::Motion m = gmi::load_bvh(path);
  std::vector<gmi::Vec3> p(static_cast<std::size_t>(m.joints()));
  int f = 0;
  for (auto _ : state) {
    gmi::forward_kinematics(*m.skeleton, &m.translation(f, 0), &m.rotation(f, 0), p.data());
    benchmark::DoNotOptimize(p.data());
    benchmark::ClobberMemory();
    if (++f == m.frames) f = 0;
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()));
  state.counters["joints"] = m.joints();
  state.SetLabel(std::string(rel) + ", items = frames");
}
void BM_FkPerFrameBandai(benchmark::State& state) {
  fk_per_frame(state, kBandai);
}
void BM_FkPerFrameCmu(benchmark::State& state) {
  fk_per_frame(state, kCmu);
}
BENCHMARK(BM_FkPerFrameBandai);
BENCHMARK(BM_FkPerFrameCmu);

// joint_positions over a whole clip (frames x 3J matrix), reported per frame.
void joint_positions_clip(benchmark::State& state, const char* rel) {
  const fs::path path = kMocap / rel;
  std::error_code ec;
  if (!fs::exists(path, ec)) {
    state.SkipWithError(("missing " + path.string()).c_str());
    return;
  }
  const gmi::Motion m = gmi::load_bvh(path);
  for (auto _ : state) {
    Eigen::MatrixXd p = gmi::joint_positions(m);
    benchmark::DoNotOptimize(p.data());
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * m.frames);
  state.SetLabel(std::string(rel) + ", items = frames");
}
void BM_JointPositionsClipBandai(benchmark::State& state) {
  joint_positions_clip(state, kBandai);
}
void BM_JointPositionsClipCmu(benchmark::State& state) {
  joint_positions_clip(state, kCmu);
}
BENCHMARK(BM_JointPositionsClipBandai)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_JointPositionsClipCmu)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
