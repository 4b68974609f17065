// Pose error, jitter and displacement error (metrics/motion_metrics.hpp): analytic cases on a real
// Bandai walk, and the jitter of synthesized motions at the samples against the samples' own.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "gmi/align/contacts.hpp"
#include "gmi/align/facing.hpp"
#include "gmi/metrics/foot_sliding.hpp"
#include "gmi/metrics/motion_metrics.hpp"
#include "gmi/gen/family.hpp"
#include "gmi/gen/reach.hpp"
#include "gmi/interp/builder.hpp"
#include "gmi/runtime/synthesizer.hpp"
#include "gmi/motion/bvh_io.hpp"
#include "reach_family.hpp"
#include "test_paths.hpp"

namespace fs = std::filesystem;

namespace {

// Two strides of a straight Bandai walk from its first left touchdown.
const gmi::Motion& walk_window() {
  static gmi::Motion w = [] {
    gmi::Motion m = gmi::load_bvh(
        gmi::test::mocap("bandai-namco-research-motiondataset/dataset-2_walk_normal_007.bvh"));
    const int left = gmi::align::resolve_foot(*m.skeleton, "left");
    auto win = gmi::align::find_gait_window(m, left);
    return gmi::align::cut(m, win);
  }();
  return w;
}

int hips(const gmi::Motion& m) {
  return gmi::align::body_root(m);
}

}  // namespace

TEST(BodyJoints, BandaiBodyIsHipsAndBelowNotJointRoot) {
  const gmi::Motion& w = walk_window();
  const auto body = gmi::body_joints(*w.skeleton, hips(w));
  EXPECT_EQ(w.skeleton->joint(body.front()).name, "Hips");
  EXPECT_EQ(static_cast<int>(body.size()), w.skeleton->size() - 1);
  for (int j : body) EXPECT_NE(w.skeleton->joint(j).name, "joint_Root");
}

TEST(PoseError, ZeroAgainstItselfAndTheOffsetAgainstAnOffsetCopy) {
  const gmi::Motion& w = walk_window();
  const int b = hips(w);
  gmi::PoseErrorSettings gait;
  gait.gait_strides = 2;
  EXPECT_NEAR(gmi::pose_error(w, w, b, gait), 0.0, 1e-9);
  // Placed elsewhere on the floor and turned: the same pose, error 0 (each in its facing frame).
  gmi::align::FloorPlacement p;
  p.floor = Eigen::Vector2d(250, -120);
  p.heading = 1.1;
  EXPECT_NEAR(gmi::pose_error(gmi::align::place(w, p), w, b, gait), 0.0, 1e-9);
  // Every body joint 5 cm higher: error 5 cm.
  gmi::Motion up = w;
  for (int f = 0; f < up.frames; ++f) up.translation(f, b).y() += 5.0;
  EXPECT_NEAR(gmi::pose_error(up, w, b, gait), 5.0, 1e-9);
  // joint_Root moved far away (as in a synthesized clip): not part of the body, error 0.
  gmi::Motion far = w;
  ASSERT_LT(far.skeleton->parent(b), b);
  const int root = far.skeleton->parent(b);
  for (int f = 0; f < far.frames; ++f) {
    // Move joint_Root by 460 cm and the Hips back by as much: the body stays where it was.
    far.translation(f, root) += gmi::Vec3(460, 0, 0);
    far.translation(f, b) -= far.rotation(f, root).conjugate() * gmi::Vec3(460, 0, 0);
  }
  EXPECT_NEAR(gmi::pose_error(far, w, b, gait), 0.0, 1e-9);
}

TEST(PoseError, PerFrameErrorsAreTheFramesOfTheMean) {
  const gmi::Motion& w = walk_window();
  const int b = hips(w);
  gmi::PoseErrorSettings gait;
  gait.gait_strides = 2;
  // Every body joint 5 cm higher: 5 cm at every captured frame.
  gmi::Motion up = w;
  for (int f = 0; f < up.frames; ++f) up.translation(f, b).y() += 5.0;
  const std::vector<double> flat = gmi::pose_errors(up, w, b, gait);
  ASSERT_EQ(static_cast<int>(flat.size()), w.frames);
  for (double e : flat) EXPECT_NEAR(e, 5.0, 1e-9);
  // A motion of another length: one error per captured frame, whose mean is pose_error.
  const gmi::Motion longer = gmi::resample_frames(w, (w.frames - 1) * 3 / 2 + 1);
  const std::vector<double> e = gmi::pose_errors(longer, w, b, gait);
  ASSERT_EQ(static_cast<int>(e.size()), w.frames);
  double mean = 0;
  for (double v : e) mean += v / static_cast<double>(e.size());
  EXPECT_NEAR(mean, gmi::pose_error(longer, w, b, gait), 1e-12);
  // The resampling keeps the first and last frames: there only the facing heading measured on
  // the resampled motion differs (5e-4 cm measured), between them the interpolation (0.05 cm
  // mean).
  EXPECT_LT(e.front(), 0.002);
  EXPECT_LT(e.back(), 0.002);
  EXPECT_GT(*std::max_element(e.begin(), e.end()), 0.05);
}

TEST(DisplacementError, TheFloorDisplacementInTheWalksOwnFacingFrame) {
  const gmi::Motion& w = walk_window();
  const int b = hips(w);
  const Eigen::Vector2d d = gmi::align::window_displacement(w, b, 2);
  std::printf("walk_normal_007, two strides: displacement (%.3f, %.3f) cm\n", d.x(), d.y());
  // Two strides of a straight walk: well over a metre forward, nearly nothing to the side.
  EXPECT_GT(d.x(), 100.0);
  EXPECT_LT(std::abs(d.y()), 0.05 * d.x());
  EXPECT_NEAR(gmi::displacement_error(w, d, b, 2), 0.0, 1e-12);
  EXPECT_NEAR(gmi::displacement_error(w, d + Eigen::Vector2d(3, -4), b, 2), 5.0, 1e-9);
  // Placed elsewhere and turned: the same displacement in its own facing frame.
  gmi::align::FloorPlacement p;
  p.floor = Eigen::Vector2d(250, -120);
  p.heading = 1.1;
  EXPECT_NEAR(gmi::displacement_error(gmi::align::place(w, p), d, b, 2), 0.0, 1e-9);
}

TEST(PoseError, SynthesizedLengthIsResampledToTheCapturedWindow) {
  const gmi::Motion& w = walk_window();
  const int b = hips(w);
  // The same motion with 1.5x the frames: resampled back, close to the original (slerp between
  // frames of a 30 fps capture; a few millimetres).
  const gmi::Motion longer = gmi::resample_frames(w, (w.frames - 1) * 3 / 2 + 1);
  EXPECT_EQ(longer.frames, (w.frames - 1) * 3 / 2 + 1);
  const double e = gmi::pose_error(longer, w, b, {2});
  std::printf("pose error after resampling 1.5x and back: %.4f cm\n", e);
  EXPECT_GT(e, 0.0);
  EXPECT_LT(e, 0.5);
}

TEST(Jitter, SecondDifferenceOfAConstantAccelerationAndOfAUniformMotion) {
  const gmi::Motion& w = walk_window();
  const int b = hips(w);
  // Every frame the pose of frame 0, the body root at x = a f^2 / 2: second difference a.
  gmi::Motion m = w;
  for (int f = 0; f < m.frames; ++f)
    for (int j = 0; j < m.joints(); ++j) {
      m.translation(f, j) = w.translation(0, j);
      m.rotation(f, j) = w.rotation(0, j);
    }
  gmi::Motion uniform = m, accelerating = m;
  for (int f = 0; f < m.frames; ++f) {
    uniform.translation(f, b) +=
        w.rotation(0, w.skeleton->parent(b)).conjugate() * gmi::Vec3(3.0 * f, 0, 0);
    accelerating.translation(f, b) +=
        w.rotation(0, w.skeleton->parent(b)).conjugate() * gmi::Vec3(0.7 * f * f / 2, 0, 0);
  }
  EXPECT_NEAR(gmi::jitter(m, b), 0.0, 1e-12);
  EXPECT_NEAR(gmi::jitter(uniform, b), 0.0, 1e-9);
  EXPECT_NEAR(gmi::jitter(accelerating, b), 0.7, 1e-9);
  EXPECT_GT(gmi::jitter(w, b), 0.0);
}

TEST(Jitter, SynthesizedAtASampleIsThatSamplesJitter) {
  // At a sample the per-pose and rbf kernels reproduce the sample's pose vectors (1e-6, see the
  // interp tests), so both modes give one and the same motion there: the same jitter to 1e-6,
  // whatever the kernel does elsewhere. Against the captured clip the synthesized motion differs
  // by the two resamplings (along the DTW warp onto the reference timeline, and back by lerp /
  // slerp between aligned frames, which puts small kinks in the joint paths): measured on this
  // family, the jitter ratio at the samples is 0.96 to 1.06 (worst 1.056); asserted within 0.08.
  gmi::gen::ReachSettings rs;
  rs.samples = 8;
  rs.seed = 3;
  const gmi::SampleSet s = gmi::test::reach_family_samples("metrics_family", rs);
  gmi::SilentProgress quiet;
  std::vector<std::vector<double>> ratios;
  for (gmi::Mode mode : {gmi::Mode::PerPose, gmi::Mode::Rbf}) {
    gmi::BuildSettings bs = gmi::BuildSettings::from(s.manifest);
    bs.mode = mode;
    auto model = gmi::build_model(s, bs, quiet);
    gmi::Synthesizer syn(model);
    ratios.emplace_back();
    for (int i = 0; i < s.size(); ++i) {
      const gmi::Motion m = syn.synthesize(s.controls.row(i).transpose());
      const double js = gmi::jitter(m, s.body_root), jc = gmi::jitter(s.clips[i], s.body_root);
      ASSERT_GT(jc, 0.0);
      ratios.back().push_back(js / jc);
      std::printf("%s %s: jitter ratio %.4f\n", std::string(gmi::to_string(mode)).c_str(),
                  s.names[i].c_str(), js / jc);
      EXPECT_NEAR(js / jc, 1.0, 0.08) << gmi::to_string(mode) << " " << s.names[i];
      EXPECT_LT(gmi::pose_error(m, s.clips[i], s.body_root), 0.1) << s.names[i];
    }
  }
  for (int i = 0; i < s.size(); ++i)
    EXPECT_NEAR(ratios[0][i], ratios[1][i], 1e-6) << "per-pose and rbf at " << s.names[i];
}

namespace {

// A leg standing on the floor for 20 frames: the ankle never moves; the toe is 20 cm up for
// frames 0-9 (the heel strike) and on the floor from frame 10, sliding 0.3 cm per frame forward.
gmi::Motion heel_then_toe() {
  std::vector<gmi::SkeletonJoint> j(5);
  const char* names[] = {"Hips", "UpLeg", "Knee", "Foot", "Toe"};
  const gmi::Vec3 offsets[] = {{0, 0, 0}, {10, 0, 0}, {0, -45, 0}, {0, -45, 0}, {0, -8, 12}};
  for (int i = 0; i < 5; ++i) j[i].name = names[i], j[i].parent = i - 1, j[i].offset = offsets[i];
  gmi::Motion m;
  m.skeleton = std::make_shared<const gmi::Skeleton>(j);
  m.frames = 20;
  m.translations.resize(100);
  m.rotations.assign(100, gmi::Quat::Identity());
  for (int f = 0; f < 20; ++f) {
    for (int i = 0; i < 5; ++i) m.translation(f, i) = offsets[i];
    m.translation(f, 0) = gmi::Vec3(0, 98, 0);
    m.translation(f, 4) = f < 10 ? gmi::Vec3(0, 12, 12) : gmi::Vec3(0, -8, 12 + 0.3 * (f - 10));
  }
  return m;
}

}  // namespace

TEST(FootSliding, ThePlantedPointIsTheToeWhileItIsDownElseTheAnkle) {
  const gmi::Motion m = heel_then_toe();
  const gmi::FootSliding foot = gmi::foot_sliding(m, {3});
  // The ankle: one contact run of all 20 frames, no travel.
  EXPECT_EQ(foot.contacts, 1);
  EXPECT_NEAR(foot.travel, 0.0, 1e-12);
  // Planted: the same run (the ankle or the toe down), the ankle's travel over frames 0-10 (0),
  // then the toe's: 9 steps of 0.3 cm.
  EXPECT_EQ(foot.planted_contacts, 1);
  EXPECT_NEAR(foot.planted_travel, 2.7, 1e-9);
  // The toe joint has no child: its planted figure is its own (contact frames 10-19, 2.7 cm).
  const gmi::FootSliding toe = gmi::foot_sliding(m, {4});
  EXPECT_EQ(toe.contacts, 1);
  EXPECT_NEAR(toe.travel, 2.7, 1e-9);
  EXPECT_EQ(toe.planted_contacts, 1);
  EXPECT_NEAR(toe.planted_travel, 2.7, 1e-9);
  // Counted only when the run overlaps a window.
  EXPECT_EQ(gmi::foot_sliding(m, {3}, {}, {{25, 30}}).planted_contacts, 0);
  EXPECT_EQ(gmi::foot_sliding(m, {3}, {}, {{5, 6}}).planted_contacts, 1);
}
