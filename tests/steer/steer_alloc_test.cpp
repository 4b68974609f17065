// Steer::advance allocates nothing (its header's promise): this executable counts every heap
// allocation of the process (tests/common/alloc_counter.hpp replaces malloc and friends, which
// every operator new goes through) inside the guarded region, over a minute of walking at 60 fps
// under controls of every kind that change every frame, with both switching policies and joint
// positions on; the count must be zero, and windows must have been synthesized inside it.

#include <gtest/gtest.h>

#include <cmath>

#include "alloc_counter.hpp"
#include "gmi/runtime/steer.hpp"
#include "steer_fixture.hpp"

namespace {

TEST(SteerAlloc, AdvanceAllocatesNothing) {
  const auto& walk = gmi::test::steer_walk();
  for (gmi::SteerSwitch policy : {gmi::SteerSwitch::NextStride, gmi::SteerSwitch::Resynthesize}) {
    gmi::SteerSettings s;
    s.policy = policy;
    s.positions = true;
    gmi::Steer steer(walk.model, s);
    long windows = 0;
    double sum = 0;
    {
      gmi::test::CountAllocations guard;
      for (int f = 0; f < 3600; ++f) {
        const double t = f / 60.0;
        gmi::SteerControl c;
        if (f % 3 == 0) c = gmi::SteerControl::axes(200 + 40 * std::sin(t), 80 * std::sin(3 * t));
        if (f % 3 == 1) c = gmi::SteerControl::heading_speed(2 * std::sin(0.7 * t), 100);
        if (f % 3 == 2) c = gmi::SteerControl::target(300 * std::cos(t), 300 * std::sin(t));
        const gmi::SteerFrame& fr = steer.advance(1.0 / 60, c);
        sum += fr.positions[0].norm() + fr.rho;
        windows = fr.windows;
      }
      EXPECT_EQ(guard.count(), 0) << "policy " << static_cast<int>(policy);
    }
    EXPECT_GT(windows, 40);  // a window per stride (1.1 s) at least: the switches were inside
    EXPECT_TRUE(std::isfinite(sum));
  }
}

TEST(SteerAlloc, SettingDeclaredAxesAllocatesNothing) {
  // The 3-axis model (forward, left, a declared energy): the energy set every frame, a walk that
  // tires and recovers, windows synthesized with it.
  const auto& walk = gmi::test::steer_style_walk();
  gmi::Steer steer(walk.model);
  long windows = 0;
  double sum = 0;
  {
    gmi::test::CountAllocations guard;
    for (int f = 0; f < 1800; ++f) {
      const double e = 0.5 + 0.5 * std::cos(f / 300.0);
      steer.set_declared(std::span<const double>(&e, 1));
      const gmi::SteerFrame& fr = steer.advance(1.0 / 60, gmi::SteerControl::heading_speed(0, 100));
      sum += fr.rotations[0].w() + steer.window_axes()[2];
      windows = fr.windows;
    }
    EXPECT_EQ(guard.count(), 0);
  }
  EXPECT_GT(windows, 20);
  EXPECT_TRUE(std::isfinite(sum));
}

}  // namespace
