#pragma once
// Internal to gmi::gen: motion planning of one reach. plan_reach() decides the start and the final
// body state and right-arm rotations for a target; reach_motion() (reach.cpp) times the move and
// the foot steps between them.

#include "body.hpp"
#include "noise.hpp"

namespace gmi::gen::detail {

struct RightArmPose {
  Quat upper, fore, hand;  // local rotations of RightArm, RightForeArm, RightHand
};

// Start and final posture of one reach.
struct Plan {
  BodyState start, final;
  RightArmPose arm_start, arm_final;
};

// The plan for the target of (turn_deg, height) at `radius` cm (reach_target), with the static
// posture variation of `perf`. Throws gmi::Error when no lean of the spine up to 80 degrees brings
// the right shoulder within reach of the target.
Plan plan_reach(const Skeleton& sk, double radius, double turn_deg, double height,
                const Performance& perf);

}  // namespace gmi::gen::detail
