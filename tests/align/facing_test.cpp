// The facing heading of a gait window (align/facing.hpp) on real Bandai walks: phase-independent,
// where the character walks, unlike the pelvis heading at the window's first frame.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "align_test_util.hpp"
#include "gmi/align/contacts.hpp"
#include "gmi/align/facing.hpp"

namespace gmi::align {
namespace {

using gmi::test::bandai;

constexpr double kDeg = 180.0 / std::numbers::pi;

// Direction of the body root's floor displacement from the first to the last frame of a window
// whose ends are in the same gait phase (the heading convention of root.hpp: atan2(x, z), Y up).
double walking_direction(const Motion& w, int root) {
  const Eigen::MatrixX4d s = root_states(w, root);
  const double dx = s(w.frames - 1, 0) - s(0, 0), dz = s(w.frames - 1, 1) - s(0, 1);
  return std::atan2(dx, dz);
}

double angle_diff(double a, double b) {
  return std::abs(std::remainder(a - b, 2 * std::numbers::pi));
}

TEST(Facing, SameWalkCutAtTwoLeftContactsFacesTheWalkingDirection) {
  // A straight walk, windows of two strides starting at two different left touchdowns. The facing
  // heading of both is within 1 degree of the walking direction; the pelvis heading at the first
  // frame (the old control frame) is off by more than that, so the measure can fail.
  const Motion& m = bandai("dataset-2_walk_normal_007.bvh");
  const int root = body_root(m);
  const int left = resolve_foot(*m.skeleton, "left");
  const std::vector<int> starts = contact_starts(detect_contacts(m, left));
  ASSERT_GE(starts.size(), 4u)
      << "need four left touchdowns for two overlapping two-stride windows";
  double worst_frame0 = 0;
  for (int k : {1, 2}) {
    ASSERT_LT(k + 2, static_cast<int>(starts.size()));
    const Motion w = slice(m, starts[k], starts[k + 2] + 1);
    const double dir = walking_direction(w, root);
    const double facing = window_heading(w, root, 2);
    const double frame0 = window_heading(w, root, 0);
    std::printf("window [%d, %d]: walking %.2f deg, facing %.2f deg, frame-0 heading %.2f deg\n",
                starts[k], starts[k + 2], dir * kDeg, facing * kDeg, frame0 * kDeg);
    EXPECT_LT(angle_diff(facing, dir) * kDeg, 1.0) << "window from touchdown " << starts[k];
    worst_frame0 = std::max(worst_frame0, angle_diff(frame0, dir) * kDeg);
  }
  EXPECT_GT(worst_frame0, 1.0) << "the pelvis heading at a touchdown swings off the direction";
}

TEST(Facing, CanonicalWindowFacesForwardAndStartsAtTheOrigin) {
  const Motion& m = bandai("dataset-2_walk_normal_007.bvh");
  const int root = body_root(m);
  const int left = resolve_foot(*m.skeleton, "left");
  const std::vector<int> starts = contact_starts(detect_contacts(m, left));
  ASSERT_GE(starts.size(), 3u);
  const Motion w = slice(m, starts[0], starts[2] + 1);
  const Motion c = canonicalize_window(w, root, 2);
  EXPECT_NEAR(window_heading(c, root, 2), 0.0, 1e-9);
  const FloorPlacement p = placement_at(c, root, 0);
  EXPECT_NEAR(p.floor.norm(), 0.0, 1e-9);
  // Rigid: the frame-0 heading relative to the facing one is kept.
  EXPECT_NEAR(window_heading(c, root, 0), window_heading(w, root, 0) - window_heading(w, root, 2),
              1e-9);
  // gait_strides = 0 is the old canonicalization.
  const Motion c0 = canonicalize_window(w, root, 0);
  const Motion old = canonicalize(w, root);
  EXPECT_LT((joint_positions(c0) - joint_positions(old)).cwiseAbs().maxCoeff(), 1e-9);
}

// A synthetic gait window of two strides of P frames: the body root travels 4 units per frame
// along `travel` (radians), swaying sideways with amplitude 3 and yawing around `pelvis` with
// amplitude 0.1 rad, both once per stride with phase phi.
Motion synthetic_gait(double travel, double pelvis, double phi, double speed = 4.0) {
  const Motion& base = bandai("dataset-2_walk_normal_007.bvh");
  const int root = body_root(base);
  const int P = 34;
  Motion w = slice(base, 0, 2 * P + 1);
  const Eigen::Vector2d along(std::sin(travel), std::cos(travel));  // (x, z): heading convention
  const Eigen::Vector2d side(std::cos(travel), -std::sin(travel));
  for (int f = 0; f < w.frames; ++f) {
    const double wave = std::sin(2 * std::numbers::pi * f / P + phi);
    RootState st;
    st.floor = speed * f * along + 3.0 * wave * side;
    st.height = 90;
    st.heading = pelvis + 0.1 * wave;
    set_root_state(w, f, root, st, Quat::Identity());
  }
  return w;
}

TEST(Facing, SyntheticSwingAndSwayCancelOverOneStride) {
  // Analytic: the chord over one whole period of the sway is the travel direction for every
  // phase; the pelvis's stride mean is its centre (the trapezoid rule over a whole period of a
  // sampled sine is exact); the frame-0 heading is the swing's value at phi.
  const int root = body_root(bandai("dataset-2_walk_normal_007.bvh"));
  for (double phi : {0.0, 1.0, 2.5}) {
    const Motion w = synthetic_gait(0.3, 0.25, phi);
    EXPECT_NEAR(window_heading(w, root, 2), 0.3, 1e-9) << "phase " << phi;
    EXPECT_NEAR(stride_mean_heading(w, root, 2), 0.25, 1e-9) << "phase " << phi;
    EXPECT_NEAR(window_heading(w, root, 0), 0.25 + 0.1 * std::sin(phi), 1e-9);
  }
}

TEST(Facing, WalkingInPlaceUsesThePelvisAndBackwardsFacesAgainstTheTravel) {
  const int root = body_root(bandai("dataset-2_walk_normal_007.bvh"));
  // 0.05 units per frame: 1.7 units per stride, under 0.1 x 90.
  EXPECT_NEAR(window_heading(synthetic_gait(1.2, 0.25, 0.7, 0.05), root, 2), 0.25, 1e-9);
  // Travelling along 0.3 + pi while the pelvis faces 0.25: walking backwards, facing 0.3.
  EXPECT_NEAR(window_heading(synthetic_gait(0.3 + std::numbers::pi, 0.25, 0.7), root, 2), 0.3,
              1e-9);
}

}  // namespace
}  // namespace gmi::align
