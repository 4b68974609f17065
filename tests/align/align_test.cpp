#include <gtest/gtest.h>

#include <gmock/gmock.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "align_test_util.hpp"
#include "gmi/align/align.hpp"
#include "gmi/align/root.hpp"
#include "gmi/core/error.hpp"

namespace gmi::align {
namespace {

using gmi::test::bandai;
using ::testing::AllOf;
using ::testing::HasSubstr;

TEST(Resample, ExactAtIntegerFrames) {
  const Motion& m = bandai("dataset-2_walk_normal_013.bvh");
  std::vector<double> a;
  for (int t = 0; t < 100; ++t) a.push_back(2.0 * t);
  const Motion r = resample_along(m, Warp(a));
  ASSERT_EQ(r.frames, 100);
  for (int t = 0; t < r.frames; t += 9)
    for (int j = 0; j < m.joints(); ++j) {
      EXPECT_EQ(r.translation(t, j), m.translation(2 * t, j));
      EXPECT_EQ(r.rotation(t, j).coeffs(), m.rotation(2 * t, j).coeffs());
    }
}

TEST(Resample, HalfwayIsSlerpAndLerp) {
  const Motion& m = bandai("dataset-2_walk_normal_013.bvh");
  const Motion r = resample_along(m, Warp({0.5, 1.0, 10.5}));
  const int hips = m.skeleton->index("Hips"), knee = m.skeleton->index("LowerLeg_L");
  EXPECT_LT(
      (r.translation(0, hips) - 0.5 * (m.translation(0, hips) + m.translation(1, hips))).norm(),
      1e-12);
  const Quat half = m.rotation(10, knee).slerp(0.5, m.rotation(11, knee));
  EXPECT_NEAR(std::abs(r.rotation(2, knee).dot(half)), 1.0, 1e-12);
}

TEST(Align, DifferentSkeletonsNameTheFirstDifferingJoint) {
  const Motion& a = bandai("dataset-2_walk_normal_013.bvh");
  Motion b = bandai("dataset-2_walk_normal_007.bvh");
  std::vector<SkeletonJoint> js = b.skeleton->joints();
  const int foot = b.skeleton->index("Foot_L");
  js[foot].name = "LeftFoot";
  b.skeleton = std::make_shared<const Skeleton>(js, b.skeleton->up());
  EXPECT_THAT([&] { align(a, b, {}, "ref.bvh", "renamed.bvh"); },
              ::testing::ThrowsMessage<Error>(AllOf(HasSubstr("renamed.bvh"), HasSubstr("ref.bvh"),
                                                    HasSubstr("'Foot_L' vs 'LeftFoot'"))));
  const Motion cmu = load_bvh(gmi::test::mocap("cmu-via-assimp/01_01.bvh"));
  EXPECT_THAT([&] { align(a, cmu, {}, "bandai.bvh", "01_01.bvh"); },
              ::testing::ThrowsMessage<Error>(AllOf(HasSubstr("01_01.bvh"), HasSubstr("joint 0"))));
}

TEST(Align, ClipTooShortForTheWindow) {
  const Motion& a = bandai("dataset-2_walk_normal_013.bvh");
  const Motion b = slice(bandai("dataset-2_walk_normal_007.bvh"), 0, 4);
  EXPECT_THAT(
      [&] { align(a, b, {}, "ref.bvh", "tiny.bvh"); },
      ::testing::ThrowsMessage<Error>(AllOf(HasSubstr("tiny.bvh"), HasSubstr("too short"))));
}

// Real data acceptance: the 26 `normal` walks of group A, each cut to two strides starting at a
// left-foot touchdown and aligned to one of them (dataset-2_walk_normal_013), with both feet's
// touchdowns as keyframes.
TEST(Align, GroupANormalWalksTwoStrides) {
  const std::string ref_name = "dataset-2_walk_normal_013.bvh";
  SegmentSettings seg;
  std::vector<Motion> cuts;
  std::vector<std::string> names = gmi::test::group_a();
  ASSERT_EQ(names.size(), 26u);
  for (const std::string& n : names) {
    const Motion& m = bandai(n);
    const int left = resolve_foot(*m.skeleton, "left");
    const GaitWindow w = find_gait_window(m, left, seg, n);
    // Independent check of the start: the left foot is within the contact thresholds (8 cm of its
    // lowest height, 30 cm/s) at a frame within 2 frames of the window start, and was not in the
    // frame 3 frames earlier.
    const auto g = global_transforms(m, left);
    double lowest = 1e300;
    for (const auto& x : g) lowest = std::min(lowest, x.position.y());
    auto in_contact = [&](int f) {
      const int a = std::max(f - 1, 0), b = std::min(f + 1, m.frames - 1);
      const Vec3 d = g[b].position - g[a].position;
      const double v = std::hypot(d.x(), d.z()) / ((b - a) * m.frame_time);
      return g[f].position.y() - lowest <= 8.0 && v <= 30.0;
    };
    bool near = false;
    for (int f = std::max(0, w.first - 2); f <= std::min(m.frames - 1, w.first + 2); ++f)
      near = near || in_contact(f);
    EXPECT_TRUE(near) << n << " window starts at " << w.first;
    EXPECT_FALSE(in_contact(std::max(0, w.first - 3))) << n;
    EXPECT_GE(w.frames(), 55) << n;
    EXPECT_LE(w.frames(), 80) << n;
    cuts.push_back(cut(m, w));
  }
  const std::size_t ref_index =
      static_cast<std::size_t>(std::find(names.begin(), names.end(), ref_name) - names.begin());
  const Motion& ref = cuts[ref_index];
  const auto feet = *guess_feet(*ref.skeleton);
  AlignSettings st;
  st.contact_feet = {feet.left, feet.right};
  const PoseFeatures rf(ref, st.distance, ref_name);
  double before = 0, after = 0, after_free = 0;
  std::printf("[ group A ] reference %s (%d frames); mean pose distance per frame, cm^2\n",
              ref_name.c_str(), ref.frames);
  AlignSettings free_settings;  // same, without the contact keyframes
  for (std::size_t i = 0; i < cuts.size(); ++i) {
    const Alignment a = align(rf, ref, cuts[i], st, ref_name, names[i]);
    const Alignment f = align(rf, ref, cuts[i], free_settings, ref_name, names[i]);
    std::printf(
        "[ group A ] %-42s %3d fr  slope %.2f..%.2f  keys %zu  before %6.1f  after %6.1f"
        "  (no keys %6.1f)\n",
        names[i].c_str(), cuts[i].frames, a.warp.min_slope(), a.warp.max_slope(),
        a.keyframes.size(), a.mean_distance_before, a.mean_distance_after, f.mean_distance_after);
    DtwSettings check;
    check.keyframes = a.keyframes;
    std::string why;
    EXPECT_TRUE(check_path(a.path, ref.frames, cuts[i].frames, check, &why)) << names[i] << why;
    EXPECT_GE(a.keyframes.size(), 2u)
        << names[i];  // at least a right and the middle left touchdown
    for (const Keyframe& k : a.keyframes) EXPECT_NEAR(a.warp(k.first), k.second, 1.0) << names[i];
    EXPECT_GT(a.warp.min_slope(), 0.0);
    // Forcing the touchdowns together may cost a little pose distance on a clip, never much.
    EXPECT_LE(a.mean_distance_after, 1.15 * a.mean_distance_before + 0.1) << names[i];
    EXPECT_LE(f.mean_distance_after, 1.15 * f.mean_distance_before + 0.1) << names[i];
    before += a.mean_distance_before;
    after += a.mean_distance_after;
    after_free += f.mean_distance_after;
    if (i == ref_index) {
      EXPECT_LT(a.mean_distance_after, 1e-6);
    }
  }
  before /= cuts.size();
  after /= cuts.size();
  after_free /= cuts.size();
  std::printf(
      "[ group A ] mean over 26 clips: before %.2f cm^2 (RMS %.2f cm), after %.2f cm^2 "
      "(RMS %.2f cm); without contact keyframes after %.2f cm^2 (RMS %.2f cm)\n",
      before, std::sqrt(before), after, std::sqrt(after), after_free, std::sqrt(after_free));
  EXPECT_LT(after, 0.85 * before);
  // The unconstrained path fits poses at least as well (its optimum is over path cells, not over
  // resampled frames, hence the small slack).
  EXPECT_LE(after_free, after + 0.05);
}

}  // namespace
}  // namespace gmi::align
