// Interpolator benchmarks (issue 5): per-frame synthesis for each mode and N in {16, 69, 256, 1024}
// at dim(q) = 76 (a 24-joint skeleton: 4 root variables + 72 rotation channels, plus dA), build
// time per frame at N = 69, and the floor kernel measured in the same run: N distance evaluations
// plus an (N + 1) x 76 dense dot product, the least work any blend must do per frame.
//
// Data: random smooth values of the real sizes (no alignment is benchmarked here; bench/align does
// that on real clips). Run: build/release/bench/interp/gmi_bench_interp

#include <benchmark/benchmark.h>

#include <filesystem>
#include <map>
#include <random>
#include <tuple>
#include <vector>

#include "gmi/gen/family.hpp"
#include "gmi/interp/builder.hpp"
#include "gmi/interp/manifest.hpp"
#include "gmi/runtime/synthesizer.hpp"
#include "reach_samples.hpp"

namespace {

constexpr int kJoints = 24;
constexpr int kFrames = 8;  // aligned frames per model (per-frame costs do not depend on it)
// Aligned frames of the models of whole-motion synthesis (a two-stride walk has about 70): enough
// that set_control's per-query work is spread as in real use.
constexpr int kMotionFrames = 48;

// A sample set of N samples in D = 2 with smooth random pose vectors (values vary with c and t).
gmi::SampleSet random_samples(int n, int frames) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(0, 1);
  gmi::SampleSet s;
  s.manifest.name = "bench";
  s.manifest.axes = {"a", "b"};
  s.manifest.units = {"", ""};
  std::vector<gmi::SkeletonJoint> joints(kJoints);
  for (int j = 0; j < kJoints; ++j) {
    joints[j].name = "j" + std::to_string(j);
    joints[j].parent = j - 1;
    joints[j].offset = gmi::Vec3(0, j ? 5 : 0, 0);
    joints[j].has_rotation = true;
    joints[j].has_position = j == 0;
  }
  s.skeleton = std::make_shared<const gmi::Skeleton>(joints);
  s.controls.resize(n, 2);
  for (int i = 0; i < n; ++i) s.controls.row(i) << u(rng) * 200, u(rng) * 200;
  s.scales = Eigen::Vector2d(60, 60);
  for (int i = 0; i < n; ++i) s.names.push_back("s" + std::to_string(i));
  s.reference = 0;
  s.body_root = 0;
  for (int j = 0; j < kJoints; ++j) s.rotation_joints.push_back(j);
  s.clips.push_back(gmi::Motion::rest(s.skeleton, frames, 1.0 / 30));
  const gmi::PoseLayout layout = s.layout();
  const int C = layout.channels();
  Eigen::MatrixXd phase = Eigen::MatrixXd::Random(C, 3);
  for (int t = 0; t < frames; ++t) {
    Eigen::MatrixXd v(n, C);
    Eigen::VectorXd d(n);
    for (int i = 0; i < n; ++i) {
      const double a = s.controls(i, 0) / 60, b = s.controls(i, 1) / 60;
      for (int c = 0; c < C; ++c)
        v(i, c) =
            0.3 * std::sin(a * (1 + phase(c, 0)) + t * 0.1) * std::cos(b * (1 + phase(c, 1))) +
            0.05 * phase(c, 2) * a;
      v(i, layout.timing()) = 1.0 + 0.1 * std::sin(a + b + t * 0.2);
      d[i] = v.row(i).head(layout.timing()).squaredNorm();
    }
    s.values.push_back(v);
    s.pose_scalar.push_back(d);
  }
  return s;
}

std::shared_ptr<const gmi::Model> model_for(gmi::Mode mode, int n, int frames = kFrames) {
  static std::map<std::tuple<int, int, int>, std::shared_ptr<const gmi::Model>> cache;
  auto key = std::make_tuple(static_cast<int>(mode), n, frames);
  if (auto it = cache.find(key); it != cache.end()) return it->second;
  gmi::SilentProgress quiet;
  gmi::BuildSettings bs;
  bs.mode = mode;
  bs.variogram.p.fixed = gmi::geostat::VariogramShape::stable(
      1.0);  // fixed: p selection is benchmarked with the build
  // Random pose vectors have no motions to measure joint positions on: the scalar kernel. The
  // per-frame synthesis path is the same for either kernel.
  bs.pairwise_kernel = false;
  auto m = gmi::build_model(random_samples(n, frames), bs, quiet);
  cache[key] = m;
  return m;
}

// One frame's pose vector (every channel), the runtime kernel of each mode.
void BM_SynthFrame(benchmark::State& state, gmi::Mode mode) {
  const int n = static_cast<int>(state.range(0));
  gmi::Synthesizer syn(model_for(mode, n));
  Eigen::VectorXd q(syn.model().channels());
  syn.set_control(Eigen::Vector2d(77, 123));
  int t = 0;
  for (auto _ : state) {
    syn.pose_vector(t, q);
    benchmark::DoNotOptimize(q.data());
    t = (t + 1) % kFrames;
  }
  state.counters["N"] = n;
  state.counters["dim_q"] = syn.model().layout().timing();  // channels less the timing channel
  state.SetLabel(std::string(gmi::to_string(mode)));
}

// A whole motion: set_control (timing of every frame) and every output frame's pose, per frame:
// what a user pays per frame. The per-pose kernel of each frame is evaluated once per query (in
// set_control's timing predictions) and reused by the frame's pose, so BM_SynthFrame above, which
// calls pose_vector after one set_control, shows only the per-frame product; this is the figure
// to compare across modes.
void BM_SynthMotionPerFrame(benchmark::State& state, gmi::Mode mode) {
  const int n = static_cast<int>(state.range(0));
  auto model = model_for(mode, n, kMotionFrames);
  gmi::Synthesizer syn(model);
  const int J = model->skeleton()->size();
  std::vector<gmi::Vec3> lt(J);
  std::vector<gmi::Quat> lr(J);
  long frames = 0;
  for (auto _ : state) {
    syn.set_control(Eigen::Vector2d(77, 123));
    for (int s = 0; s < syn.output_frames(); ++s) syn.pose_at(s, lt.data(), lr.data());
    benchmark::DoNotOptimize(lr.data());
    frames += syn.output_frames();
  }
  state.counters["per_frame"] = benchmark::Counter(
      static_cast<double>(frames), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["N"] = n;
  state.SetLabel(std::string(gmi::to_string(mode)));
}

// The floor: N distances in D = 2 and an (N + 1) x 76 dot product.
void BM_FloorKernel(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const int m = 76;
  Eigen::MatrixXd pts = Eigen::MatrixXd::Random(n, 2);
  Eigen::MatrixXd alpha = Eigen::MatrixXd::Random(n + 1, m);
  Eigen::VectorXd k(n + 1), out(m);
  Eigen::Vector2d c(0.3, -0.2);
  for (auto _ : state) {
    for (int i = 0; i < n; ++i) k[i] = (pts.row(i).transpose() - c).norm();
    k[n] = 1;
    out.noalias() = alpha.transpose() * k;
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["N"] = n;
}

// The floor of a whole motion, per frame: N distances once per query, and per frame one
// (N + 1) x 77 product (pose and timing channels) and the rotations' conversion to quaternions
// (kJoints exp maps).
void BM_FloorMotionPerFrame(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const int m = 77;
  Eigen::MatrixXd pts = Eigen::MatrixXd::Random(n, 2);
  std::vector<Eigen::MatrixXd> alpha(kMotionFrames, Eigen::MatrixXd::Random(n + 1, m));
  Eigen::VectorXd k(n + 1), out(m);
  std::vector<gmi::Quat> lr(kJoints);
  Eigen::Vector2d c(0.3, -0.2);
  for (auto _ : state) {
    for (int i = 0; i < n; ++i) k[i] = (pts.row(i).transpose() - c).norm();
    k[n] = 1;
    for (int t = 0; t < kMotionFrames; ++t) {
      out.noalias() = alpha[t].transpose() * k;
      for (int j = 0; j < kJoints; ++j)
        lr[j] = gmi::exp_map(gmi::Vec3(out[4 + 3 * j], out[5 + 3 * j], out[6 + 3 * j]));
      benchmark::DoNotOptimize(lr.data());
    }
  }
  state.counters["per_frame"] = benchmark::Counter(
      static_cast<double>(kMotionFrames),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["N"] = n;
}

void BM_BuildPerFrame(benchmark::State& state, gmi::Mode mode) {
  const int n = static_cast<int>(state.range(0));
  gmi::SampleSet s = random_samples(n, kFrames);
  gmi::SilentProgress quiet;
  gmi::BuildSettings bs;
  bs.mode = mode;
  bs.variogram.p.fixed = gmi::geostat::VariogramShape::stable(1.0);
  bs.pairwise_kernel = false;  // random pose vectors: no motions for the pairwise kernel
  for (auto _ : state) benchmark::DoNotOptimize(gmi::build_model(s, bs, quiet));
  state.counters["per_frame"] = benchmark::Counter(
      static_cast<double>(kFrames),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.SetLabel(std::string(gmi::to_string(mode)) + ", p fixed");
}

void BM_BuildPerFrameAutoP(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  gmi::SampleSet s = random_samples(n, kFrames);
  gmi::SilentProgress quiet;
  gmi::BuildSettings bs;
  bs.pairwise_kernel = false;  // random pose vectors: no motions for the pairwise kernel
  bs.p_criterion = gmi::PCriterion::PoseChannels;
  for (auto _ : state) benchmark::DoNotOptimize(gmi::build_model(s, bs, quiet));
  state.counters["per_frame"] = benchmark::Counter(
      static_cast<double>(kFrames),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.SetLabel("per-pose (scalar kernel), p by leave-one-out");
}

// The default choice of p (pairwise kernel, the constraint's leave-one-out: the hand's 3D position
// at the last frame) on the reaching family of N generated clips (aligned once per binary), per
// aligned frame of the model: closed form (default) or fold by fold (N builds per candidate), and
// p fixed for reference.
const gmi::SampleSet& reach_samples(int n) {
  static std::map<int, gmi::SampleSet> cache;
  if (auto it = cache.find(n); it != cache.end()) return it->second;
  gmi::gen::ReachSettings rs;
  rs.samples = n;
  const auto dir = std::filesystem::temp_directory_path() / ("gmi-bench-reach-" + std::to_string(n));
  return cache[n] = gmi::bench::reach_family_samples(dir, rs);
}

void BM_BuildPerFrameReach(benchmark::State& state, int how) {
  const gmi::SampleSet& s = reach_samples(static_cast<int>(state.range(0)));
  gmi::SilentProgress quiet;
  gmi::BuildSettings bs = gmi::BuildSettings::from(s.manifest);
  if (how == 0) bs.variogram.p.fixed = gmi::geostat::VariogramShape::stable(1.5);
  bs.loo_method = how == 2 ? gmi::LooMethod::FoldByFold : gmi::LooMethod::ClosedForm;
  for (auto _ : state) benchmark::DoNotOptimize(gmi::build_model(s, bs, quiet));
  state.counters["per_frame"] = benchmark::Counter(
      static_cast<double>(s.frames()),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["T"] = s.frames();
  state.SetLabel(how == 0   ? "reach, pairwise kernel, p fixed"
                 : how == 1 ? "reach, p by the constraint's closed-form leave-one-out"
                            : "reach, p by the constraint's fold-by-fold leave-one-out");
}

}  // namespace

BENCHMARK_CAPTURE(BM_BuildPerFrameReach, p_fixed, 0)->Arg(69)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_BuildPerFrameReach, auto_p_closed_form, 1)
    ->Arg(69)
    ->Unit(benchmark::kMillisecond);
// About 30 s per iteration (5 x 69 builds): one.
BENCHMARK_CAPTURE(BM_BuildPerFrameReach, auto_p_fold_by_fold, 2)
    ->Arg(69)
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FloorKernel)->Arg(16)->Arg(69)->Arg(256)->Arg(1024);
BENCHMARK_CAPTURE(BM_SynthFrame, per_pose, gmi::Mode::PerPose)
    ->Arg(16)
    ->Arg(69)
    ->Arg(256)
    ->Arg(1024);
BENCHMARK_CAPTURE(BM_SynthFrame, rbf, gmi::Mode::Rbf)->Arg(16)->Arg(69)->Arg(256)->Arg(1024);
BENCHMARK_CAPTURE(BM_SynthFrame, per_element, gmi::Mode::PerElement)->Arg(16)->Arg(69)->Arg(256);
BENCHMARK_CAPTURE(BM_SynthMotionPerFrame, per_pose, gmi::Mode::PerPose)->Arg(16)->Arg(69)->Arg(256);
BENCHMARK_CAPTURE(BM_SynthMotionPerFrame, rbf, gmi::Mode::Rbf)->Arg(16)->Arg(69)->Arg(256);
BENCHMARK(BM_FloorMotionPerFrame)->Arg(16)->Arg(69)->Arg(256);
BENCHMARK_CAPTURE(BM_BuildPerFrame, per_pose, gmi::Mode::PerPose)
    ->Arg(69)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_BuildPerFrame, rbf, gmi::Mode::Rbf)->Arg(69)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BuildPerFrameAutoP)->Arg(69)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
