// The carrying family (gen/carry.hpp): both hands exactly on the grips at the pick and the put,
// one timeline for every clip, the object carried (the hands keep its width during transport),
// feet on the floor, and the generator's range errors.

#include <gtest/gtest.h>

#include "gmi/core/error.hpp"
#include "gmi/gen/carry.hpp"
#include "gmi/gen/reach.hpp"

namespace {

TEST(Carry, HandsOnTheGripsAtPickAndPut) {
  gmi::gen::CarrySettings s;
  const auto& sk = *gmi::gen::reach_skeleton();
  const int left = sk.index("LeftHand"), right = sk.index("RightHand");
  const int lfoot = sk.index("LeftFoot");
  int frames = -1, pick = -1;
  for (const Eigen::Vector4d& c :
       {Eigen::Vector4d(-80, 40, 70, 140), Eigen::Vector4d(30, 120, -60, 35),
        Eigen::Vector4d(0, 90, 0, 90)}) {
    for (std::optional<std::uint64_t> seed :
         {std::optional<std::uint64_t>(), std::optional<std::uint64_t>(7)}) {
      const auto m = gmi::gen::carry_motion(s, c, seed);
      const auto g = gmi::gen::carry_targets(s, c);
      const Eigen::MatrixX3d at_pick = gmi::joint_positions(m.motion, m.pick_frame);
      const Eigen::MatrixX3d at_put = gmi::joint_positions(m.motion, m.motion.frames - 1);
      EXPECT_LT((at_pick.row(left).transpose() - g.pick_left).norm(), 1e-6);
      EXPECT_LT((at_pick.row(right).transpose() - g.pick_right).norm(), 1e-6);
      EXPECT_LT((at_put.row(left).transpose() - g.put_left).norm(), 1e-6);
      EXPECT_LT((at_put.row(right).transpose() - g.put_right).norm(), 1e-6);
      // The grips are `width` apart, the left one on the character's left of the object.
      EXPECT_NEAR((g.pick_left - g.pick_right).norm(), s.width, 1e-9);
      // Halfway through the transport the hands still hold the object's width (within 1 cm: the
      // lerped posture may leave a grip just out of the arm's reach there, carry.hpp).
      const int mid = m.pick_frame + (m.motion.frames - 1 - m.pick_frame) / 2;
      const Eigen::MatrixX3d during = gmi::joint_positions(m.motion, mid);
      EXPECT_NEAR((during.row(left) - during.row(right)).norm(), s.width, 1.0);
      // Planted ankles stay at their height at the start and the end.
      EXPECT_NEAR(gmi::joint_positions(m.motion, 0)(lfoot, 1), 8.0, 1e-6);
      if (frames < 0) frames = m.motion.frames, pick = m.pick_frame;
      EXPECT_EQ(m.motion.frames, frames) << "one timeline for every clip";
      EXPECT_EQ(m.pick_frame, pick);
    }
  }
  EXPECT_EQ(frames, 2 * s.move_frames + 2 * s.hold_frames + 1);
}

TEST(Carry, LayoutAndRanges) {
  gmi::gen::CarrySettings s;
  s.samples = 20;
  const Eigen::MatrixXd c = gmi::gen::carry_layout(s);
  ASSERT_EQ(c.rows(), 20);
  EXPECT_EQ(c.row(0), Eigen::RowVector4d(-90, 30, -90, 30));
  EXPECT_EQ(c.row(15), Eigen::RowVector4d(90, 150, 90, 150));
  EXPECT_GE(c.minCoeff(), -90);
  EXPECT_LE(c.maxCoeff(), 150);
  EXPECT_THROW(gmi::gen::carry_motion(s, Eigen::Vector4d(0, 10, 0, 90), std::nullopt), gmi::Error);
  s.samples = 3;
  try {
    s.validate();
    ADD_FAILURE() << "no error";
  } catch (const gmi::Error& e) {
    EXPECT_NE(std::string(e.what()).find("samples = 3 is out of range"), std::string::npos);
  }
}

}  // namespace
