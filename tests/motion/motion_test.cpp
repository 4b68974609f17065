// Skeleton, Motion, forward kinematics against hand-computed positions, BVH <-> Motion channel
// semantics, sample_pose / slice / resample, and writing with another rotation order.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "gmi/core/error.hpp"
#include "gmi/motion/bvh_io.hpp"
#include "test_paths.hpp"

namespace fs = std::filesystem;

namespace {

using gmi::Quat;
using gmi::Vec3;

constexpr double kPi = std::numbers::pi;

double angle_between(const Quat& a, const Quat& b) {
  return 2.0 * std::asin(std::min(1.0, (a.conjugate() * b).vec().norm()));
}

gmi::Motion parse_motion(const std::string& text) {
  return gmi::motion_from_bvh(gmi::bvh::parse(text, "test.bvh"));
}

// Root with 6 channels, a child with 3 rotations, a grandchild without channels.
const char* kChain =
    "HIERARCHY\nROOT root\n{\n OFFSET 100 100 100\n CHANNELS 6 Xposition Yposition Zposition "
    "Zrotation Xrotation Yrotation\n"
    " JOINT a\n {\n  OFFSET 1 0 0\n  CHANNELS 3 Zrotation Xrotation Yrotation\n"
    "  JOINT b\n  {\n   OFFSET 0 2 0\n   End Site\n   {\n    OFFSET 0 0 3\n   }\n  }\n }\n}\n"
    "MOTION\nFrames: 3\nFrame Time: 0.5\n"
    "1 2 3 0 0 90 0 0 0\n"
    "1 2 3 0 0 90 90 0 0\n"
    "0 0 0 0 90 0 0 0 -90\n";

TEST(Motion, ChannelsReplaceOffsetsAndRotationsCompose) {
  const gmi::Motion m = parse_motion(kChain);
  ASSERT_EQ(m.frames, 3);
  ASSERT_EQ(m.joints(), 3);
  EXPECT_DOUBLE_EQ(m.frame_time, 0.5);
  EXPECT_DOUBLE_EQ(m.fps(), 2.0);
  // Position channels replace the OFFSET (100 100 100), they are not added to it.
  EXPECT_EQ(m.translation(0, 0), Vec3(1, 2, 3));
  EXPECT_EQ(m.translation(0, 1), Vec3(1, 0, 0));
  EXPECT_EQ(m.translation(2, 2), Vec3(0, 2, 0));
  EXPECT_LT(angle_between(m.rotation(0, 0), Quat(Eigen::AngleAxisd(kPi / 2, Vec3::UnitY()))),
            1e-15);
  EXPECT_LT(angle_between(m.rotation(0, 2), Quat::Identity()), 1e-15);
  const auto& sk = *m.skeleton;
  EXPECT_TRUE(sk.joint(0).has_position);
  EXPECT_TRUE(sk.joint(0).has_rotation);
  EXPECT_EQ(sk.joint(0).rotation_order, gmi::EulerOrder::ZXY);
  EXPECT_FALSE(sk.joint(1).has_position);
  EXPECT_FALSE(sk.joint(2).has_rotation);
  EXPECT_TRUE(sk.joint(2).has_end_site);
  EXPECT_EQ(sk.joint(2).end_site, Vec3(0, 0, 3));
}

TEST(Motion, ForwardKinematicsByHand) {
  const gmi::Motion m = parse_motion(kChain);
  // Frame 0: root at (1,2,3) turned +90 about Y (x -> -z, y -> y): a = (1,2,3) + (0,0,-1),
  // b = a + (0,2,0).
  auto p0 = gmi::joint_positions(m, 0);
  EXPECT_LT((p0.row(0).transpose() - Vec3(1, 2, 3)).norm(), 1e-14);
  EXPECT_LT((p0.row(1).transpose() - Vec3(1, 2, 2)).norm(), 1e-14);
  EXPECT_LT((p0.row(2).transpose() - Vec3(1, 4, 2)).norm(), 1e-14);
  // Frame 1: a also turned +90 about Z (its y -> -x), then the root's Y turn (-x -> +z):
  // b = a + Ry(90) Rz(90) (0,2,0) = a + Ry(90) (-2,0,0) = a + (0,0,2).
  auto p1 = gmi::joint_positions(m, 1);
  EXPECT_LT((p1.row(2).transpose() - Vec3(1, 2, 4)).norm(), 1e-14);
  // Frame 2: root rotated X 90 (y -> z, z -> -y) then Y -90 on a; a = (0,0,0) + Rx(90)(1,0,0)
  // = (1,0,0); b = a + Rx(90) Ry(-90) (0,2,0) = a + Rx(90)(0,2,0) = (1,0,2).
  auto p2 = gmi::joint_positions(m, 2);
  EXPECT_LT((p2.row(1).transpose() - Vec3(1, 0, 0)).norm(), 1e-14);
  EXPECT_LT((p2.row(2).transpose() - Vec3(1, 0, 2)).norm(), 1e-14);
  // All frames at once agree with the per-frame call, and global rotations come out too.
  const Eigen::MatrixXd all = gmi::joint_positions(m);
  ASSERT_EQ(all.rows(), 3);
  ASSERT_EQ(all.cols(), 9);
  EXPECT_LT((all.block<1, 3>(1, 6).transpose() - Vec3(1, 2, 4)).norm(), 1e-14);
  Vec3 gp[3];
  Quat gr[3];
  gmi::forward_kinematics(*m.skeleton, &m.translation(1, 0), &m.rotation(1, 0), gp, gr);
  EXPECT_LT(angle_between(gr[1], m.rotation(1, 0) * m.rotation(1, 1)), 1e-15);
  EXPECT_LT(angle_between(gr[2], gr[1]), 1e-15);
  EXPECT_THROW(gmi::joint_positions(m, 3), gmi::Error);
}

TEST(Motion, PartialChannelsRoundTrip) {
  // One position channel (others from the OFFSET) and two rotation channels, in odd order.
  const char* text =
      "HIERARCHY\nROOT r\n{\n OFFSET 5 6 7\n CHANNELS 3 Xrotation Yposition Zrotation\n}\n"
      "MOTION\nFrames: 2\nFrame Time: 0.1\n10 50 -20\n-30 60 40\n";
  const gmi::Motion m = parse_motion(text);
  EXPECT_EQ(m.translation(1, 0), Vec3(5, 60, 7));
  EXPECT_EQ(m.skeleton->joint(0).rotation_order, gmi::EulerOrder::XZY);
  const auto back = gmi::motion_to_bvh(m);
  ASSERT_EQ(back.frames.cols(), 3);
  EXPECT_NEAR(back.frames(0, 0), 10, 1e-12);
  EXPECT_NEAR(back.frames(0, 1), 50, 1e-12);
  EXPECT_NEAR(back.frames(0, 2), -20, 1e-12);
  EXPECT_NEAR(back.frames(1, 0), -30, 1e-12);
  EXPECT_NEAR(back.frames(1, 2), 40, 1e-12);
}

TEST(Motion, WriteWithAnotherRotationOrderKeepsThePoses) {
  const gmi::Motion m = parse_motion(kChain);
  for (const auto order : {gmi::EulerOrder::XYZ, gmi::EulerOrder::YZX, gmi::EulerOrder::ZYX}) {
    gmi::MotionWriteOptions opt;
    opt.rotation_order = order;
    const auto doc = gmi::motion_to_bvh(m, opt);
    const std::string name(gmi::to_string(order));
    // Root: positions first, then the three rotations in the new order; b has no channels.
    ASSERT_EQ(doc.joints[0].channels.size(), 6u);
    for (int i = 0; i < 3; ++i)
      EXPECT_EQ(gmi::bvh::to_string(doc.joints[0].channels[3 + i])[0], name[i]);
    EXPECT_EQ(doc.joints[0].channels[0], gmi::bvh::ChannelType::Xposition);
    EXPECT_TRUE(doc.joints[2].channels.empty());
    const gmi::Motion back = gmi::motion_from_bvh(gmi::bvh::parse(gmi::bvh::write(doc, {12})));
    EXPECT_LT((gmi::joint_positions(back) - gmi::joint_positions(m)).cwiseAbs().maxCoeff(), 1e-9)
        << name;
    EXPECT_EQ(back.skeleton->joint(1).rotation_order, order);
  }
}

TEST(Motion, EulerCurvesWrittenContinuously) {
  // A joint spinning about Y by 30 degrees per frame for two turns: the written angles must keep
  // increasing (no jump back by 360), which needs quat_to_euler_near.
  gmi::SkeletonJoint j;
  j.name = "spin";
  j.channels = {gmi::bvh::ChannelType::Zrotation, gmi::bvh::ChannelType::Xrotation,
                gmi::bvh::ChannelType::Yrotation};
  j.has_rotation = true;
  j.rotation_order = gmi::EulerOrder::ZXY;
  auto sk = std::make_shared<const gmi::Skeleton>(std::vector<gmi::SkeletonJoint>{j});
  gmi::Motion m = gmi::Motion::rest(sk, 25, 1.0 / 30);
  for (int f = 0; f < 25; ++f)
    m.rotation(f, 0) = Quat(Eigen::AngleAxisd(f * 30.0 * kPi / 180, Vec3::UnitY()));
  const auto doc = gmi::motion_to_bvh(m);
  for (int f = 0; f < 25; ++f) {
    EXPECT_NEAR(doc.frames(f, 2), 30.0 * f, 1e-9) << f;
    EXPECT_NEAR(doc.frames(f, 0), 0.0, 1e-9);
  }
}

TEST(Motion, SamplePoseSliceResample) {
  const gmi::Motion m = parse_motion(kChain);
  Vec3 t[3];
  Quat r[3];
  gmi::sample_pose(m, 1.0, t, r);
  EXPECT_EQ(t[0], m.translation(1, 0));
  EXPECT_EQ(r[1].coeffs(), m.rotation(1, 1).coeffs()) << "exact at integer t";
  gmi::sample_pose(m, 1.5, t, r);
  EXPECT_LT((t[0] - Vec3(0.5, 1, 1.5)).norm(), 1e-15);
  EXPECT_LT(angle_between(r[0], gmi::slerp(m.rotation(1, 0), m.rotation(2, 0), 0.5)), 1e-15);
  gmi::sample_pose(m, 0.5, t, r);
  EXPECT_LT(angle_between(r[1], Quat(Eigen::AngleAxisd(kPi / 4, Vec3::UnitZ()))), 1e-14);
  // Outside [0, frames-1]: clamped to the ends.
  gmi::sample_pose(m, 7.0, t, r);
  EXPECT_EQ(t[0], m.translation(2, 0));
  gmi::sample_pose(m, -2.0, t, r);
  EXPECT_EQ(t[0], m.translation(0, 0));

  const gmi::Motion s = gmi::slice(m, 1, 3);
  EXPECT_EQ(s.frames, 2);
  EXPECT_EQ(s.translation(1, 0), m.translation(2, 0));
  EXPECT_EQ(s.rotation(0, 1).coeffs(), m.rotation(1, 1).coeffs());
  EXPECT_EQ(s.skeleton, m.skeleton);
  try {
    gmi::slice(m, 2, 2);
    FAIL();
  } catch (const gmi::Error& e) {
    EXPECT_NE(std::string(e.what()).find("0 <= first < last <= 3"), std::string::npos) << e.what();
  }
  EXPECT_THROW(gmi::slice(m, -1, 2), gmi::Error);
  EXPECT_THROW(gmi::slice(m, 0, 4), gmi::Error);

  // Doubling the rate: (3-1)*2+1 = 5 frames, odd frames are midpoints.
  const gmi::Motion up = gmi::resample(m, 0.25);
  ASSERT_EQ(up.frames, 5);
  EXPECT_DOUBLE_EQ(up.frame_time, 0.25);
  EXPECT_EQ(up.translation(4, 0), m.translation(2, 0));
  EXPECT_LT(angle_between(up.rotation(1, 1), Quat(Eigen::AngleAxisd(kPi / 4, Vec3::UnitZ()))),
            1e-14);
  // Halving it: round((3-1)/2)+1 = 2 frames, the first and the last.
  const gmi::Motion down = gmi::resample(m, 1.0);
  ASSERT_EQ(down.frames, 2);
  EXPECT_EQ(down.translation(1, 0), m.translation(2, 0));
  EXPECT_THROW(gmi::resample(m, 0.0), gmi::Error);
  EXPECT_THROW(gmi::resample(m, -1.0), gmi::Error);
}

TEST(Skeleton, LookupTopologyAndValidation) {
  const gmi::Motion m = parse_motion(kChain);
  const auto& sk = *m.skeleton;
  EXPECT_EQ(sk.find("a"), 1);
  EXPECT_FALSE(sk.find("zz"));
  EXPECT_EQ(sk.index("b"), 2);
  try {
    sk.index("zz");
    FAIL();
  } catch (const gmi::Error& e) {
    EXPECT_NE(std::string(e.what()).find("no joint named 'zz'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("root, a, b"), std::string::npos) << e.what();
  }
  std::string why;
  EXPECT_TRUE(sk.same_topology(sk, &why));
  auto joints = sk.joints();
  joints[2].name = "c";
  EXPECT_FALSE(sk.same_topology(gmi::Skeleton(joints), &why));
  EXPECT_EQ(why, "joint 2: 'b' vs 'c'");
  joints = sk.joints();
  joints[2].parent = 0;
  EXPECT_FALSE(sk.same_topology(gmi::Skeleton(joints), &why));
  EXPECT_EQ(why, "joint 2 'b': parent 'a' vs 'root'");
  joints = sk.joints();
  joints.pop_back();
  EXPECT_FALSE(sk.same_topology(gmi::Skeleton(joints), &why));
  EXPECT_EQ(why, "joint 2: 'b' vs '(none)' (3 vs 2 joints)");
  joints = sk.joints();
  joints[2].offset = Vec3(9, 9, 9);
  EXPECT_TRUE(sk.same_topology(gmi::Skeleton(joints))) << "offsets may differ";
  joints = sk.joints();
  joints[1].parent = 2;
  EXPECT_THROW(gmi::Skeleton{joints}, gmi::Error);
  joints = sk.joints();
  joints[2].name = "a";
  EXPECT_THROW(gmi::Skeleton{joints}, gmi::Error);
  EXPECT_EQ(gmi::up_vector(gmi::UpAxis::Y), Vec3::UnitY());
  EXPECT_EQ(gmi::up_vector(gmi::UpAxis::Z), Vec3::UnitZ());
  EXPECT_EQ(gmi::forward_vector(gmi::UpAxis::Y), Vec3::UnitZ());
  EXPECT_EQ(gmi::forward_vector(gmi::UpAxis::Z), Vec3::UnitY());
}

TEST(Motion, RestPose) {
  const gmi::Motion m = parse_motion(kChain);
  const gmi::Motion rest = gmi::Motion::rest(m.skeleton, 4, 0.1);
  EXPECT_EQ(rest.frames, 4);
  EXPECT_EQ(rest.translation(3, 1), Vec3(1, 0, 0));
  EXPECT_EQ(rest.translation(0, 0), Vec3(100, 100, 100));
  EXPECT_EQ(rest.rotation(2, 2).coeffs(), Quat::Identity().coeffs());
  EXPECT_THROW(gmi::Motion::rest(m.skeleton, 2, 0.0), gmi::Error);
}

TEST(Motion, SaveIsAtomicAndLoadNamesTheFile) {
  const gmi::Motion m = parse_motion(kChain);
  const fs::path dir = gmi::test::ScratchRoot::path() / "gmi_motion_save_test";
  fs::remove_all(dir);
  gmi::save_bvh(m, dir / "m.bvh");
  const gmi::Motion back = gmi::load_bvh(dir / "m.bvh");
  EXPECT_LT((gmi::joint_positions(back) - gmi::joint_positions(m)).cwiseAbs().maxCoeff(), 1e-4);
  // A target that cannot be written (its folder is a file) fails and leaves nothing behind.
  EXPECT_THROW(gmi::save_bvh(m, dir / "m.bvh" / "x.bvh"), gmi::Error);
  int entries = 0;
  for ([[maybe_unused]] auto& e : fs::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 1);
  fs::remove_all(dir);
  try {
    gmi::load_bvh(gmi::test::fixture("bvh/err_too_few_numbers.bvh"));
    FAIL();
  } catch (const gmi::Error& e) {
    EXPECT_NE(std::string(e.what()).find("err_too_few_numbers.bvh:20: frame 1 has 8 numbers"),
              std::string::npos);
  }
}

}  // namespace
