// Hostile sizes for motions: a resampling or a file that would need more memory than gmi allows is
// refused before anything is allocated, with the sizes named.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "gmi/core/error.hpp"
#include "gmi/core/limits.hpp"
#include "gmi/motion/bvh_io.hpp"
#include "gmi/motion/motion.hpp"

using ::testing::HasSubstr;

namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const gmi::Error& e) {
    return e.what();
  }
  return "no error";
}

gmi::Motion walk_like(int joints, int frames) {
  std::vector<gmi::SkeletonJoint> js(static_cast<std::size_t>(joints));
  for (int j = 0; j < joints; ++j) {
    js[static_cast<std::size_t>(j)].name = "j" + std::to_string(j);
    js[static_cast<std::size_t>(j)].parent = j - 1;
  }
  auto sk = std::make_shared<const gmi::Skeleton>(std::move(js));
  return gmi::Motion::rest(sk, frames, 1.0 / 30);
}

}  // namespace

TEST(HostileMotion, ResampleToAHugeFrameRateIsRefusedBeforeAllocating) {
  const gmi::Motion m = walk_like(31, 273);
  // --fps 1e7 asked for 48 GB; --fps 1e9 grew until killed. Both frame times are below 1e-5 s.
  for (double fps : {1e7, 1e9, 1e300})
    EXPECT_THAT(error_of([&] { gmi::resample(m, 1.0 / fps); }),
                HasSubstr("resample: new frame time"))
        << fps;
  // 1e5 fps is an allowed frame time, but 31 joints x 900,001 frames is more than memory allows.
  EXPECT_THAT(error_of([&] { gmi::resample(m, 1e-5); }),
              HasSubstr("resample: 906668 frames of 31 joints is more than gmi holds in memory"));
  // The cap counts joints: the same number of frames of one joint is fine.
  EXPECT_EQ(gmi::resample(walk_like(1, 273), 1e-5).frames, 906668);
}

TEST(HostileMotion, CheckMotionSizeRefusesNaNAndOverflow) {
  EXPECT_NO_THROW(gmi::check_motion_size("x", 1000, 31));
  EXPECT_THAT(error_of([] { gmi::check_motion_size("x", std::nan(""), 31); }),
              HasSubstr("x: nan frames"));
  EXPECT_THAT(error_of([] { gmi::check_motion_size("x", 1e300, 1); }), HasSubstr("x: 1e+300"));
  const double most = static_cast<double>(gmi::limits::kMaxJointFrames);
  EXPECT_NO_THROW(gmi::check_motion_size("x", most / 16, 16));
  EXPECT_THROW(gmi::check_motion_size("x", most / 16 + 1, 16), gmi::Error);
}
