#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "align_test_util.hpp"
#include "gmi/align/root.hpp"

namespace gmi::align {
namespace {

using gmi::test::bandai;

Vec3 up_y() {
  return Vec3(0, 1, 0);
}

TEST(BodyRoot, BandaiIsHips) {
  const Motion& m = bandai("dataset-2_walk_normal_007.bvh");
  EXPECT_EQ(m.skeleton->joint(body_root(m)).name, "Hips");
}

TEST(BodyRoot, MovingRootFileIsTheRoot) {
  // dataset-1_walk_normal_002 carries its root motion on joint_Root (README, group D).
  const Motion& m = bandai("dataset-1_walk_normal_002.bvh");
  EXPECT_EQ(body_root(m), 0);
  EXPECT_EQ(m.skeleton->joint(0).name, "joint_Root");
}

TEST(Heading, SwingTwistRecomposes) {
  for (double h : {-3.0, -1.2, 0.0, 0.4, 2.9})
    for (double tilt_angle : {0.0, 0.3, 1.5707963, 2.5}) {
      const Quat tilt(Eigen::AngleAxisd(tilt_angle, Vec3(0.6, 0, 0.8)));
      const Quat q = Quat(Eigen::AngleAxisd(h, up_y())) * tilt;
      EXPECT_NEAR(heading_of(q, up_y()), h, 1e-12);
      const Quat t = tilt_of(q, up_y());
      EXPECT_NEAR(std::abs(t.dot(tilt)), 1.0, 1e-12);
      EXPECT_NEAR(heading_of(t, up_y()), 0.0, 1e-12);
    }
}

TEST(RootState, HeadingIsUnwrappedAndFollowsTheTurn) {
  // walk-turn-left_normal_031 keeps turning past 180 degrees: the heading must pass through pi
  // continuously. Oracle: the heading of the hip line, (UpperLeg_L - UpperLeg_R) x up on the floor
  // (the README's measure), unwrapped; the body root's twist heading follows its changes within 15
  // degrees at every frame (the pelvis rotates a little against the hip line during a stride).
  const Motion& m = bandai("dataset-2_walk-turn-left_normal_031.bvh");
  const Eigen::MatrixX4d s = root_states(m);
  ASSERT_EQ(s.rows(), m.frames);
  const Eigen::MatrixXd p = joint_positions(m);
  const int l = m.skeleton->index("UpperLeg_L"), r = m.skeleton->index("UpperLeg_R");
  double prev = 0, hip = 0, hip0 = 0;
  for (int f = 0; f < m.frames; ++f) {
    const Vec3 d(p(f, 3 * l) - p(f, 3 * r), 0, p(f, 3 * l + 2) - p(f, 3 * r + 2));
    const Vec3 fw = d.cross(up_y());
    const double h = std::atan2(fw.x(), fw.z());
    hip = f == 0 ? h : hip + std::remainder(h - prev, 2 * std::numbers::pi);
    if (f == 0) hip0 = hip;
    prev = h;
    if (f > 0) {
      EXPECT_LT(std::abs(s(f, 3) - s(f - 1, 3)), 0.2) << f;
    }
    EXPECT_NEAR((s(f, 3) - s(0, 3)) * 180 / std::numbers::pi, (hip - hip0) * 180 / std::numbers::pi,
                15.0)
        << f;
  }
  const double turn = (s(m.frames - 1, 3) - s(0, 3)) * 180 / std::numbers::pi;
  EXPECT_GT(turn, 200.0);  // past pi: the unwrapping works
}

TEST(Canonicalize, StartsAtOriginWithZeroHeading) {
  for (const char* f : {"dataset-2_walk-turn-right_normal_010.bvh", "dataset-2_walk_normal_001.bvh",
                        "dataset-1_walk_normal_002.bvh"}) {
    const Motion& m = bandai(f);
    const Motion c = canonicalize(m);
    const Eigen::MatrixX4d s0 = root_states(m), s = root_states(c);
    EXPECT_NEAR(s(0, 0), 0.0, 1e-9) << f;
    EXPECT_NEAR(s(0, 1), 0.0, 1e-9) << f;
    EXPECT_NEAR(s(0, 3), 0.0, 1e-9) << f;
    EXPECT_NEAR(s(0, 2), s0(0, 2), 1e-9) << f;  // height kept
    // Rigid: heading changes and heights are preserved at every frame.
    for (int t = 0; t < m.frames; ++t) {
      EXPECT_NEAR(s(t, 2), s0(t, 2), 1e-9);
      EXPECT_NEAR(s(t, 3) - s(0, 3), s0(t, 3) - s0(0, 3), 1e-9);
    }
  }
}

TEST(Canonicalize, PlaceUndoesIt) {
  const Motion& m = bandai("dataset-2_walk-turn-left_normal_020.bvh");
  const int root = body_root(m);
  // canonicalize moves the body root (the joints above it stay), so its inverse places the body
  // root too: every joint comes back, joint_Root included.
  const Motion back = place(canonicalize(m), placement_at(m, root, 0), root);
  const Eigen::MatrixXd a = joint_positions(m), b = joint_positions(back);
  EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-8);
}

TEST(Canonicalize, PlaceAtStartPositionAndHeading) {
  const Motion c = canonicalize(bandai("dataset-2_walk_normal_013.bvh"));
  FloorPlacement start;
  start.floor = Eigen::Vector2d(120.0, -35.0);
  start.heading = 2.0;
  const Eigen::MatrixX4d s = root_states(place(c, start));
  EXPECT_NEAR(s(0, 0), 120.0, 1e-9);
  EXPECT_NEAR(s(0, 1), -35.0, 1e-9);
  EXPECT_NEAR(s(0, 3), 2.0, 1e-9);
}

// Issue 24: the Bandai clips' joint_Root (above the body root, Hips) is static at zero. A placement
// with the body root moves the body and leaves the joints above it exactly as the file has them;
// the body lands where the joint-0 placement put it. Also with a static joint_Root that is not the
// identity (translated and turned, tilted), where the body root's local transform is solved
// against it.
TEST(Canonicalize, JointsAboveTheBodyRootKeepTheFilesValues) {
  const Motion& raw = bandai("dataset-2_walk_normal_013.bvh");
  Motion moved = raw;
  const Quat q0 =
      Quat(Eigen::AngleAxisd(0.7, up_y())) * Quat(Eigen::AngleAxisd(0.1, Vec3(1, 0, 0)));
  for (int f = 0; f < moved.frames; ++f) {
    moved.translation(f, 0) = Vec3(30, 5, -12);
    moved.rotation(f, 0) = q0;
  }
  FloorPlacement start;
  start.floor = Eigen::Vector2d(220.0, 30.0);
  start.heading = 2.5;
  for (const Motion* m : {&raw, static_cast<const Motion*>(&moved)}) {
    const int br = body_root(*m);
    ASSERT_EQ(m->skeleton->joint(br).name, "Hips");
    ASSERT_EQ(m->skeleton->parent(br), 0);
    const std::vector<int> body = body_joints(*m->skeleton, br);
    const Motion c = canonicalize(*m, br);
    for (const Motion& out : {c, place(c, start, br), apply_placement(*m, start, br)}) {
      for (int f = 0; f < m->frames; ++f) {
        EXPECT_EQ(out.translation(f, 0), m->translation(f, 0)) << f;
        EXPECT_EQ(out.rotation(f, 0).coeffs(), m->rotation(f, 0).coeffs()) << f;
      }
    }
    // The body where the rigid (joint 0) placement puts it.
    const Eigen::MatrixXd a = joint_positions(apply_placement(*m, start, br));
    const Eigen::MatrixXd b = joint_positions(apply_placement(*m, start, 0));
    double worst = 0;
    for (int j : body)
      worst =
          std::max(worst, (a.middleCols(3 * j, 3) - b.middleCols(3 * j, 3)).cwiseAbs().maxCoeff());
    EXPECT_LT(worst, 1e-9);
    const Eigen::MatrixX4d s = root_states(c, br), s0 = root_states(*m, br);
    EXPECT_NEAR(s(0, 0), 0.0, 1e-9);
    EXPECT_NEAR(s(0, 1), 0.0, 1e-9);
    EXPECT_NEAR(s(0, 3), 0.0, 1e-9);
    EXPECT_NEAR(s(0, 2), s0(0, 2), 1e-9);
  }
  // The joint-0 placement moves joint_Root: what the synthesized motions did before.
  EXPECT_GT(apply_placement(raw, start, 0).translation(0, 0).norm(), 200.0);
}

TEST(RootState, SetRootStateRebuildsTheClip) {
  // Rebuilding every frame's body root from its root state and tilt gives the same joint positions:
  // the four root variables and the tilt are a complete description of the body root.
  const Motion& m = bandai("dataset-2_walk-turn-left_normal_006.bvh");
  const int root = body_root(m);
  const Eigen::MatrixX4d s = root_states(m, root);
  const std::vector<Quat> tilt = root_tilts(m, root);
  Motion r = m;
  for (int f = 0; f < r.frames; ++f) {
    r.translation(f, root) = Vec3(1e3, -7, 3);  // garbage, overwritten
    r.rotation(f, root) = Quat(Eigen::AngleAxisd(1.0, Vec3(1, 0, 0)));
    set_root_state(r, f, root, root_state(s, f), tilt[f]);
  }
  EXPECT_LT((joint_positions(m) - joint_positions(r)).cwiseAbs().maxCoeff(), 1e-8);
}

}  // namespace
}  // namespace gmi::align
