// The style demo's gait measures (issue 30, docs/results.md "A style axis"): the cadence of a
// window over a given duration. The style demo measures a synthesized window's cadence over its
// predicted length A(T-1) instead of its whole frames, which round it by up to half a frame at
// each end: at 210 cm (about 67 frames) one frame is 1.7 steps/min, more than five times the
// captured exhausted and normal walks' difference there.

#include <gtest/gtest.h>

#include "gmi/align/contacts.hpp"
#include "gmi/align/root.hpp"
#include "gmi/eval/demo.hpp"
#include "gmi/motion/bvh_io.hpp"
#include "test_paths.hpp"

namespace {

struct StyleClip {
  gmi::Motion m;
  int root = 0, left = 0, neck = 0;
};

StyleClip style_clip(const std::string& name) {
  StyleClip c;
  c.m = gmi::load_bvh(gmi::test::mocap("bandai-namco-research-motiondataset") / (name + ".bvh"));
  const gmi::Skeleton& sk = *c.m.skeleton;
  c.root = gmi::align::body_root(c.m);
  c.left = gmi::align::resolve_foot(sk, "left");
  c.neck = *sk.find("Neck");
  return c;
}

TEST(StyleGait, CadenceOverTheGivenDurationElseTheFrames) {
  // A real active walk cut to 57 frames (56 frame steps at 30 fps, 1.867 s).
  StyleClip c = style_clip("dataset-2_walk_active_001");
  ASSERT_NEAR(c.m.frame_time, 1.0 / 30, 1e-6);
  const double dt = c.m.frame_time;
  c.m = gmi::slice(c.m, 10, 67);
  ASSERT_EQ(c.m.frames, 57);
  const gmi::eval::GaitMeasures frames = gmi::eval::gait_measures(c.m, c.root, c.left, c.neck);
  EXPECT_NEAR(frames.cadence, 240.0 / (56 * dt), 1e-9);  // 128.57 steps/min
  // The same window over 56.4 frames' time (a predicted length): 127.66 steps/min, the rest as
  // measured on the frames.
  const gmi::eval::GaitMeasures given =
      gmi::eval::gait_measures(c.m, c.root, c.left, c.neck, 56.4 * dt);
  EXPECT_NEAR(given.cadence, 240.0 / (56.4 * dt), 1e-9);
  EXPECT_LT(given.cadence, frames.cadence - 0.9);
  EXPECT_EQ(given.step_length, frames.step_length);
  EXPECT_EQ(given.trunk, frames.trunk);
  // An active walk leans forward (docs/results.md: 5.5 degrees over the captured active walks).
  EXPECT_GT(frames.trunk, 2.0);
  EXPECT_LT(frames.trunk, 10.0);
}

}  // namespace
