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
