// The Synthesizer's per-frame path allocates nothing (its header's promise): this executable
// counts every heap allocation of the process (tests/common/alloc_counter.hpp: Eigen's, the
// standard library's, gmi's) inside the guarded region, and the count must be zero. The model is built (allocating) from a small in-memory
// sample set; the answers inside the guard are checked too (exactness at a sample, weights summing
// to one, reliability in [0, 1]).

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "alloc_counter.hpp"
#include "gmi/interp/builder.hpp"
#include "gmi/runtime/expected_error.hpp"
#include "gmi/runtime/synthesizer.hpp"

namespace {

// N = 9 samples on a jittered 3 x 3 grid in D = 2, a chain of 5 rotating joints, 6 aligned frames,
// smooth pose vectors that vary with the control vector and the frame.
gmi::SampleSet small_samples() {
  const int n = 9, joints = 5, frames = 6;
  gmi::SampleSet s;
  s.manifest.name = "alloc";
  s.manifest.axes = {"a", "b"};
  s.manifest.units = {"", ""};
  std::vector<gmi::SkeletonJoint> js(joints);
  for (int j = 0; j < joints; ++j) {
    js[j].name = "j" + std::to_string(j);
    js[j].parent = j - 1;
    js[j].offset = gmi::Vec3(0, j ? 5 : 0, 0);
    js[j].has_rotation = true;
    js[j].has_position = j == 0;
  }
  s.skeleton = std::make_shared<const gmi::Skeleton>(js);
  s.controls.resize(n, 2);
  for (int i = 0; i < n; ++i)
    s.controls.row(i) << 50.0 * (i % 3) + 3.0 * std::sin(i), 40.0 * (i / 3) + 2.0 * std::cos(i);
  s.scales = Eigen::Vector2d(40, 40);
  for (int i = 0; i < n; ++i) s.names.push_back("s" + std::to_string(i));
  s.reference = 0;
  s.body_root = 0;
  for (int j = 0; j < joints; ++j) s.rotation_joints.push_back(j);
  s.clips.push_back(gmi::Motion::rest(s.skeleton, frames, 1.0 / 30));
  const gmi::PoseLayout layout = s.layout();
  const int C = layout.channels();
  for (int t = 0; t < frames; ++t) {
    Eigen::MatrixXd v(n, C);
    Eigen::VectorXd d(n);
    for (int i = 0; i < n; ++i) {
      const double a = s.controls(i, 0) / 40, b = s.controls(i, 1) / 40;
      for (int c = 0; c < C; ++c)
        v(i, c) = 0.2 * std::sin(a * (1 + 0.1 * c) + 0.1 * t) * std::cos(b * (1 + 0.05 * c)) +
                  0.03 * c * a * b;
      v(i, layout.timing()) = 1.0 + 0.1 * std::sin(a + b + 0.2 * t);
      // The pose-distance scalar: smooth and curved, so its residuals are spatially correlated.
      d[i] = (a - 1.2) * (a - 1.2) + (b - 1.0) * (b - 1.0) + 0.05 * t * a;
    }
    s.values.push_back(v);
    s.pose_scalar.push_back(d);
  }
  return s;
}

}  // namespace

// Outside the anonymous namespace: TEST_P derives from it (and the binary is a unity build).
class SynthesizerNoAlloc : public ::testing::TestWithParam<gmi::Mode> {};

TEST(SynthesizerNoAllocGuard, CountsEveryKindOfAllocation) {
  // The counter itself: Eigen's, std::vector's and std::string's allocations are all seen.
  long eigen = 0, vec = 0, str = 0;
  {
    gmi::test::CountAllocations guard;
    Eigen::MatrixXd m(40, 40);
    m.setZero();
    eigen = guard.count();
    std::vector<double> v(1000, 1.0);
    vec = guard.count() - eigen;
    std::string text(500, 'x');
    str = guard.count() - eigen - vec;
    EXPECT_EQ(m.sum() + v[999] + text.size(), 501.0);
  }
  EXPECT_GE(eigen, 1);
  EXPECT_GE(vec, 1);
  EXPECT_GE(str, 1);
}

TEST_P(SynthesizerNoAlloc, PerFramePathAllocatesNothing) {
  const gmi::SampleSet s = small_samples();
  gmi::SilentProgress quiet;
  gmi::BuildSettings bs;
  bs.mode = GetParam();
  bs.variogram.p.fixed = gmi::geostat::VariogramShape::stable(1.5);
  bs.pairwise_kernel = false;  // these samples have no aligned motions to measure poses on
  const auto model = gmi::build_model(s, bs, quiet);
  gmi::Synthesizer syn(model);
  const int N = model->samples(), T = model->frames(), C = model->channels();
  const int J = model->skeleton()->size();
  const Eigen::VectorXd on_sample = model->controls().row(4).transpose();
  const Eigen::VectorXd between = on_sample + Eigen::Vector2d(4, -3);  // near sample 4
  Eigen::VectorXd q(C), q_on(C), b(N), b_on(N), rho_t(T), nu_t(T);
  std::vector<gmi::Vec3> lt(J);
  std::vector<gmi::Quat> lr(J);
  double rho = -1, rho_on = -1, nu = -1, var = -1;
  int frames_between = 0;
  long allocations = -1;
  // The expected error (calibrated before the guard): the model's, and the residual field's
  // (which asks the weights of every frame).
  const gmi::ErrorModel& em = model->error_model();
  const gmi::ErrorModel field(model, 0.8, gmi::ErrorMethod::Field);
  gmi::ExpectedError e_model, e_field;
  {
    gmi::test::CountAllocations guard;
    syn.set_control(between);
    frames_between = syn.output_frames();
    for (int t = 0; t < T; ++t) syn.pose_vector(t, q);
    for (int f = 0; f < syn.output_frames(); ++f) syn.pose_at(f, lt.data(), lr.data());
    syn.weights(T / 2, b);
    nu = syn.nu(T / 2);
    var = syn.variance(T / 2);
    rho = syn.reliability();
    syn.reliability_per_frame(rho_t);
    for (int t = 0; t < T; ++t) nu_t[t] = syn.nu(t);
    e_model = em.estimate(syn);
    e_field = field.estimate(syn);
    // Exactly on a sample: gamma(0) = 0 there, the prediction is the sample's own pose vector.
    syn.set_control(on_sample);
    syn.pose_vector(T / 2, q_on);
    syn.weights(T / 2, b_on);
    rho_on = syn.reliability();
    allocations = guard.count();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_GT(frames_between, 1);
  // Between samples a kriging model expects an error > 0 inside its interval (rbf: none).
  if (em.available()) {
    EXPECT_GT(e_model.pose.expected, 0);
    EXPECT_LE(e_model.pose.lower, e_model.pose.expected);
    EXPECT_GE(e_model.pose.upper, e_model.pose.expected);
    EXPECT_GT(e_field.pose.expected, 0);
  } else {
    EXPECT_TRUE(std::isnan(e_model.pose.expected));
  }
  EXPECT_NEAR(b.sum(), 1.0, 1e-12);
  EXPECT_GT(nu, 0);
  EXPECT_NEAR(var, nu * model->frame(T / 2).reliability_sill, 1e-12 * var);
  EXPECT_GT(rho, 0);
  EXPECT_LT(rho, 1);
  // rho_t = 1 - min(1, sqrt(nu_t)) and rho = 1 - min(1, sqrt(sum_t sill_t nu_t / sum_t sill_t))
  // (docs/method.md, "Reliability"), nu_t > 0 between samples.
  double var_sum = 0, sill_sum = 0;
  for (int t = 0; t < T; ++t) {
    EXPECT_GT(nu_t[t], 0);
    EXPECT_DOUBLE_EQ(rho_t[t], 1 - std::min(1.0, std::sqrt(nu_t[t])));
    var_sum += model->frame(t).reliability_sill * nu_t[t];
    sill_sum += model->frame(t).reliability_sill;
  }
  EXPECT_NEAR(rho, 1 - std::min(1.0, std::sqrt(var_sum / sill_sum)), 1e-12);
  EXPECT_NEAR(rho_on, 1.0, 1e-9);
  for (int i = 0; i < N; ++i) EXPECT_NEAR(b_on[i], i == 4 ? 1.0 : 0.0, 1e-9);
  EXPECT_LT((q_on - s.values[T / 2].row(4).transpose()).cwiseAbs().maxCoeff(), 1e-9);
}

INSTANTIATE_TEST_SUITE_P(Modes, SynthesizerNoAlloc,
                         ::testing::Values(gmi::Mode::PerPose, gmi::Mode::PerElement,
                                           gmi::Mode::Rbf),
                         [](const auto& info) {
                           std::string name(gmi::to_string(info.param));
                           for (auto& ch : name)
                             if (ch == '-') ch = '_';
                           return name;
                         });
