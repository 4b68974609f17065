// Per-clip keyframes (manifest `keyframes = [...]`): DTW maps each sample's k-th keyframe onto the
// reference's k-th. On 10 clips of the carrying family (one timeline, pick at the same frame in
// every clip) one clip's keyframes claim a pick 8 frames later than it is: the warp must follow
// the keyframes there, which the pose distance alone does not do.

#include <gtest/gtest.h>

#include <cmath>

#include "error_of.hpp"
#include "gmi/core/progress.hpp"
#include "gmi/gen/carry.hpp"
#include "gmi/interp/builder.hpp"
#include "gmi/interp/manifest_writer.hpp"
#include "gmi/runtime/synthesizer.hpp"
#include "test_paths.hpp"

namespace {

struct KeyframeFamily {
  gmi::Manifest manifest;
  int pick = 0, put = 0;
};

const KeyframeFamily& keyframe_family() {
  static const KeyframeFamily f = [] {
    gmi::gen::CarrySettings s;
    s.samples = 10;  // the corners come first: 9 and more vary every axis
    const auto family = gmi::gen::write_carry_family(gmi::test::scratch("keyframes"), s);
    KeyframeFamily out;
    out.manifest = gmi::load_manifest(family.manifest);
    out.pick = family.pick_frames[0];
    out.put = family.put_frames[0];
    return out;
  }();
  return f;
}

int index_of(const gmi::SampleSet& s, const std::string& name) {
  for (int i = 0; i < s.size(); ++i)
    if (s.names[i] == name) return i;
  return -1;
}

}  // namespace

TEST(Keyframes, TheWarpGoesThroughThem) {
  const KeyframeFamily& f = keyframe_family();
  gmi::SilentProgress quiet;
  gmi::Manifest m = f.manifest;
  ASSERT_EQ(m.clips[0].keyframes, (std::vector<int>{f.pick, f.put}));
  const gmi::SampleSet plain = gmi::prepare_samples(m, quiet);
  const int ref = plain.reference;
  const int other = ref == 0 ? 1 : 0;
  // Every clip's true pick and put land on the reference's (one timeline for all).
  for (int i = 0; i < plain.size(); ++i) {
    EXPECT_NEAR(plain.warps[i].inverse(f.pick), f.pick, 0.5) << plain.names[i];
    EXPECT_NEAR(plain.warps[i].inverse(f.put), f.put, 0.5) << plain.names[i];
  }
  // One sample claims its pick 8 frames late: its warp takes the reference's pick there.
  const std::string moved = plain.names[other];
  for (auto& c : m.clips)
    if (c.name == moved) c.keyframes[0] = f.pick + 8;
  const gmi::SampleSet shifted = gmi::prepare_samples(m, quiet);
  const int i = index_of(shifted, moved);
  ASSERT_GE(i, 0);
  EXPECT_NEAR(shifted.warps[i](f.pick), f.pick + 8, 0.5);
  EXPECT_NEAR(shifted.warps[i](f.put), f.put, 0.5);
  // Without keyframes the pose distance keeps that clip's pick near the reference's.
  for (auto& c : m.clips) c.keyframes.clear();
  const gmi::SampleSet none = gmi::prepare_samples(m, quiet);
  EXPECT_LT(std::abs(none.warps[index_of(none, moved)](f.pick) - f.pick), 4.0);
}

TEST(Keyframes, BeyondTheClipIsAnError) {
  gmi::Manifest m = keyframe_family().manifest;
  m.clips[3].keyframes.back() = 5000;
  gmi::SilentProgress quiet;
  const std::string e = gmi::test::error_of([&] { gmi::prepare_samples(m, quiet); });
  EXPECT_NE(e.find("keyframe 5000 is beyond the clip's"), std::string::npos) << e;
}

// An explicit family with keyframes has a constraint: its poses at the keyframes. With
// `pose_trend = "auto"` the builder scores two-step and constant trends by that leave-one-out
// and builds with the better one.
TEST(Keyframes, PoseTrendChosenByTheKeyframeLeaveOneOut) {
  const KeyframeFamily& f = keyframe_family();
  EXPECT_EQ(f.manifest.variogram.pose_trend, "auto");  // what the carrying family writes
  gmi::SilentProgress quiet;
  const gmi::SampleSet samples = gmi::prepare_samples(f.manifest, quiet);
  gmi::BuildSettings bs = gmi::BuildSettings::from(f.manifest);
  ASSERT_TRUE(bs.choose_pose_trend);
  bs.variogram.p.fixed = gmi::geostat::VariogramShape::stable(1.5);  // one shape: 2 x 10 builds
  gmi::BuildReport rep;
  const auto model = gmi::build_model(samples, bs, quiet, &rep);
  ASSERT_EQ(rep.trend_scores.size(), 2u);
  const auto& [t0, s0, e0] = rep.trend_scores[0];
  const auto& [t1, s1, e1] = rep.trend_scores[1];
  EXPECT_EQ(t0, gmi::PoseTrend::TwoStep);
  EXPECT_EQ(t1, gmi::PoseTrend::Constant);
  std::printf("keyframe leave-one-out: two-step %.2f cm, constant %.2f cm\n", e0, e1);
  EXPECT_GT(e0, 0.1);  // a real error of left-out poses, cm
  EXPECT_GT(e1, 0.1);
  EXPECT_EQ(rep.pose_trend, e1 < e0 ? gmi::PoseTrend::Constant : gmi::PoseTrend::TwoStep);
  EXPECT_EQ(rep.p_criterion, "constraint (with the pose trend)");
  // The model is the one built with that trend given.
  gmi::BuildSettings fixed = bs;
  fixed.choose_pose_trend = false;
  fixed.pose_trend = rep.pose_trend;
  const auto again = gmi::build_model(samples, fixed, quiet);
  gmi::Synthesizer a(model), b(again);
  const Eigen::Vector4d c(10, 80, -30, 110);
  const Eigen::MatrixXd pa = gmi::joint_positions(a.synthesize(c));
  const Eigen::MatrixXd pb = gmi::joint_positions(b.synthesize(c));
  ASSERT_EQ(pa.rows(), pb.rows());
  EXPECT_LT((pa - pb).cwiseAbs().maxCoeff(), 1e-9);
  // Without keyframes an explicit family has no constraint: nothing is chosen.
  gmi::Manifest plain = f.manifest;
  for (auto& clip : plain.clips) clip.keyframes.clear();
  const gmi::SampleSet ps = gmi::prepare_samples(plain, quiet);
  gmi::BuildReport none;
  gmi::build_model(ps, bs, quiet, &none);
  EXPECT_TRUE(none.trend_scores.empty());
  EXPECT_EQ(none.pose_trend, gmi::PoseTrend::TwoStep);
}

TEST(Keyframes, TheCarryingFamilyWritesThemUnlessAsked) {
  gmi::gen::CarrySettings s;
  s.samples = 7;  // the smallest family (p = auto's leave-one-out needs 7)
  const auto with = gmi::gen::write_carry_family(gmi::test::scratch("carry-with"), s);
  const gmi::Manifest a = gmi::load_manifest(with.manifest);
  for (std::size_t i = 0; i < a.clips.size(); ++i)
    EXPECT_EQ(a.clips[i].keyframes, (std::vector<int>{with.pick_frames[i], with.put_frames[i]}));
  EXPECT_EQ(a.alignment.max_run, 3);
  EXPECT_EQ(a.variogram.pose_trend, "auto");
  s.keyframes = false;
  const auto without = gmi::gen::write_carry_family(gmi::test::scratch("carry-without"), s);
  const gmi::Manifest b = gmi::load_manifest(without.manifest);
  for (const auto& c : b.clips) EXPECT_TRUE(c.keyframes.empty());
  EXPECT_EQ(b.alignment.max_run, 1);
  EXPECT_EQ(b.variogram.pose_trend, "");
}
