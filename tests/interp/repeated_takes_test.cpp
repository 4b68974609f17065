// Repeated takes (issue 24): two clips given the same control vector become one sample, their
// aligned mean (docs/method.md "Repeated takes"). Real takes: two straight Bandai walks
// (dataset-2_walk_normal_001 and _007) given one control, the mean of their measured ones, among
// five other walks.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "gmi/align/facing.hpp"
#include "gmi/align/root.hpp"
#include "gmi/core/progress.hpp"
#include "gmi/interp/builder.hpp"
#include "gmi/runtime/synthesizer.hpp"
#include "walk_family.hpp"

namespace {

const std::string kTakeA = "dataset-2_walk_normal_001";
const std::string kTakeB = "dataset-2_walk_normal_007";

gmi::Manifest takes_family() {
  gmi::Manifest m = gmi::test::bandai_walk_manifest(
      "repeated_takes", "walk7",
      {kTakeA, kTakeB, "dataset-2_walk_normal_022", "dataset-2_walk-turn-left_normal_001",
       "dataset-2_walk-turn-left_normal_018", "dataset-2_walk-turn-right_normal_001",
       "dataset-2_walk-turn-right_normal_021"});
  m.reference = "dataset-2_walk_normal_022";  // the same reference with and without the merge
  return m;
}

int take_index(const gmi::SampleSet& s, const std::string& name) {
  const auto it = std::find(s.names.begin(), s.names.end(), name);
  return it == s.names.end() ? -1 : static_cast<int>(it - s.names.begin());
}

// Mean distance of the body joints of a and b (each in its own window's control frame, a sampled
// at b's normalized times), file units.
double takes_body_distance(const gmi::Motion& a0, const gmi::Motion& b0, int body_root) {
  const gmi::Motion a = gmi::align::canonicalize_window(a0, body_root, 2);
  const gmi::Motion b = gmi::align::canonicalize_window(b0, body_root, 2);
  const auto& sk = *a.skeleton;
  const auto J = static_cast<std::size_t>(sk.size());
  std::vector<gmi::Vec3> lt(J), gp(J);
  std::vector<gmi::Quat> lr(J);
  const auto body = gmi::align::body_joints(sk, body_root);
  const Eigen::MatrixXd pb = gmi::joint_positions(b);
  double sum = 0;
  for (int f = 0; f < b.frames; ++f) {
    const double t = static_cast<double>(f) * (a.frames - 1) / (b.frames - 1);
    gmi::sample_pose(a, t, lt.data(), lr.data());
    gmi::forward_kinematics(sk, lt.data(), lr.data(), gp.data());
    for (int j : body)
      sum += (gp[static_cast<std::size_t>(j)] - pb.block<1, 3>(f, 3 * j).transpose()).norm();
  }
  return sum / static_cast<double>(b.frames * body.size());
}

TEST(RepeatedTakes, AreMergedIntoTheirAlignedMean) {
  gmi::SilentProgress quiet;
  const gmi::Manifest apart = takes_family();
  const gmi::SampleSet a = gmi::prepare_samples(apart, quiet);
  const int ia = take_index(a, kTakeA), ib = take_index(a, kTakeB);
  ASSERT_GE(ia, 0);
  ASSERT_GE(ib, 0);
  const Eigen::VectorXd same = 0.5 * (a.controls.row(ia) + a.controls.row(ib)).transpose();
  std::printf("measured controls %.2f,%.2f and %.2f,%.2f; both given %.2f,%.2f\n",
              a.controls(ia, 0), a.controls(ia, 1), a.controls(ib, 0), a.controls(ib, 1), same[0],
              same[1]);

  gmi::Manifest together = apart;
  for (auto& c : together.clips)
    if (c.name == kTakeA || c.name == kTakeB) c.control = std::vector<double>{same[0], same[1]};
  const gmi::SampleSet s = gmi::prepare_samples(together, quiet);  // main refused it
  ASSERT_EQ(s.size(), a.size() - 1);
  const int im = take_index(s, kTakeA + "+" + kTakeB);
  ASSERT_GE(im, 0);
  EXPECT_EQ(s.takes[static_cast<std::size_t>(im)], (std::vector<std::string>{kTakeA, kTakeB}));
  EXPECT_EQ(s.names[static_cast<std::size_t>(s.reference)], "dataset-2_walk_normal_022");
  EXPECT_EQ(s.controls.row(im), same.transpose());
  // Its pose vectors are the mean of the two takes' (aligned to the same reference) at every
  // aligned frame; the other samples' are untouched.
  double worst = 0, other = 0;
  for (int t = 0; t < s.frames(); ++t) {
    const Eigen::RowVectorXd mean = 0.5 * (a.values[t].row(ia) + a.values[t].row(ib));
    worst = std::max(worst, (s.values[t].row(im) - mean).cwiseAbs().maxCoeff());
    for (int k = 0; k < s.size(); ++k) {
      if (k == im) continue;
      const int ka = take_index(a, s.names[static_cast<std::size_t>(k)]);
      other = std::max(other, (s.values[t].row(k) - a.values[t].row(ka)).cwiseAbs().maxCoeff());
    }
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_EQ(other, 0.0);

  // The model interpolates the mean: at that control rho is 1 (it is a sample) and the motion
  // lies between the two takes, nearer each than they are to each other.
  const auto model = gmi::build_model(s, gmi::BuildSettings::from(together), quiet);
  gmi::Synthesizer synth(model);
  const gmi::Motion m = synth.synthesize(same);
  EXPECT_NEAR(synth.reliability(), 1.0, 1e-9);
  const int br = s.body_root;
  const double d_ab = takes_body_distance(a.clips[ia], a.clips[ib], br);
  const double d_a = takes_body_distance(m, a.clips[ia], br),
               d_b = takes_body_distance(m, a.clips[ib], br);
  std::printf("body joints: take to take %.2f cm, synthesis to take A %.2f, to take B %.2f\n", d_ab,
              d_a, d_b);
  EXPECT_LT(d_a, 0.6 * d_ab);
  EXPECT_LT(d_b, 0.6 * d_ab);
  // Its length is the mean of the takes' (the mean warp), to a frame.
  EXPECT_NEAR(m.frames, 0.5 * (a.clips[ia].frames + a.clips[ib].frames), 1.0);
}

TEST(RepeatedTakes, TheReferenceMayBeOneOfThem) {
  gmi::SilentProgress quiet;
  gmi::Manifest m = takes_family();
  const gmi::SampleSet a = gmi::prepare_samples(m, quiet);
  const int ia = take_index(a, kTakeA), ib = take_index(a, kTakeB);
  const Eigen::VectorXd same = 0.5 * (a.controls.row(ia) + a.controls.row(ib)).transpose();
  for (auto& c : m.clips)
    if (c.name == kTakeA || c.name == kTakeB) c.control = std::vector<double>{same[0], same[1]};
  m.reference = kTakeB;
  const gmi::SampleSet s = gmi::prepare_samples(m, quiet);
  ASSERT_EQ(s.size(), a.size() - 1);
  EXPECT_EQ(s.names[static_cast<std::size_t>(s.reference)], kTakeA + "+" + kTakeB);
  // The mean is the reference: its rotations relative to the reference are zero.
  const auto layout = s.layout();
  for (int t = 0; t < s.frames(); ++t)
    for (int k = 1; k < layout.rotation_joints(); ++k)
      ASSERT_LT(s.values[t].row(s.reference).segment<3>(layout.rotation(k)).norm(), 1e-9) << t;
  const auto model = gmi::build_model(s, gmi::BuildSettings::from(m), quiet);
  gmi::Synthesizer synth(model);
  const gmi::Motion out = synth.synthesize(same);
  EXPECT_NEAR(synth.reliability(), 1.0, 1e-9);
  const double d_ab = takes_body_distance(a.clips[ia], a.clips[ib], s.body_root);
  const double d_a = takes_body_distance(out, a.clips[ia], s.body_root);
  const double d_b = takes_body_distance(out, a.clips[ib], s.body_root);
  std::printf("merged reference: take to take %.2f cm, synthesis to take A %.2f, to take B %.2f\n",
              d_ab, d_a, d_b);
  EXPECT_LT(d_a, 0.6 * d_ab);
  EXPECT_LT(d_b, 0.6 * d_ab);
}

}  // namespace
