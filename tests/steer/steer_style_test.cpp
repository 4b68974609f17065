// The steering controller's cost and style (issues 26 and 30): the next window's synthesis spread
// over the advances before its boundary is the whole synthesis (the same timeline and rho bit for
// bit, the same walk as synthesizing it at the boundary); a model with a declared energy axis
// steered with set_declared walks with the cadence of the style asked for; declared values are
// refused by name, clamped or extrapolated with the flags.

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "error_of.hpp"
#include "gmi/core/error.hpp"
#include "gmi/runtime/steer.hpp"
#include "steer_fixture.hpp"

namespace {

TEST(SteerCost, SpreadSynthesisIsTheWholeSynthesis) {
  const auto& walk = gmi::test::steer_walk();
  const auto& model = walk.model;
  const int T = model->frames();
  // Synthesizer: set_control in pieces (3, then 17 frames at a time) and reliability in pieces
  // give set_control's timeline and reliability() exactly.
  gmi::Synthesizer whole(model), parts(model);
  // Between two samples.
  const Eigen::VectorXd c =
      (0.97 * model->controls().row(0) + 0.03 * model->controls().row(4)).transpose();
  whole.set_control(c);
  parts.begin_control(c);
  parts.control_timing(1, 3);
  for (int t = 4; t < T; t += 17) parts.control_timing(t, 17);
  parts.finish_control();
  EXPECT_EQ(parts.output_frames(), whole.output_frames());
  for (int t = 0; t < T; ++t) ASSERT_EQ(parts.warp(t), whole.warp(t)) << "aligned frame " << t;
  double var = 0, sill = 0;
  for (int t = 0; t < T; t += 5) parts.reliability_sums(t, 5, var, sill);
  EXPECT_EQ(gmi::Synthesizer::reliability_of(var, sill), whole.reliability());
  EXPECT_GT(whole.reliability(), 0.0);  // near a sample: a real rho, not the 0 or 1 ends
  EXPECT_LT(whole.reliability(), 1.0);

  // Steer: a window prepared over the last quarter stride before its boundary, or synthesized
  // at the boundary: under a held control the same walk (every joint, every frame, bit for bit),
  // the same windows and rho.
  gmi::SteerSettings spread, at_once;
  at_once.prepare = 0;
  ASSERT_EQ(spread.prepare, 0.25);
  const auto control = gmi::SteerControl::heading_speed(0.6, 110);
  gmi::Steer a(model, spread, control), b(model, at_once, control);
  long windows = 0;
  for (int f = 0; f < 600; ++f) {
    const gmi::SteerFrame& fa = a.advance(1.0 / 60, control);
    const gmi::SteerFrame& fb = b.advance(1.0 / 60, control);
    ASSERT_EQ(fa.windows, fb.windows) << "frame " << f;
    ASSERT_EQ(fa.rho, fb.rho) << "frame " << f;
    for (int j = 0; j < fa.joints; ++j) {
      ASSERT_EQ(fa.rotations[j].coeffs(), fb.rotations[j].coeffs()) << "frame " << f << " joint " << j;
      ASSERT_EQ(fa.translations[j], fb.translations[j]) << "frame " << f << " joint " << j;
    }
    windows = fa.windows;
  }
  EXPECT_GE(windows, 9);  // 10 s: a window per stride of about 1.1 s
  // A control changed inside the quarter stride before a boundary waits for the next window
  // (it was taken when the quarter began), one changed before it is taken at once.
  gmi::Steer s(model, spread, gmi::SteerControl::axes(240, 0));
  while (s.frame().windows < 2) s.advance(1.0 / 60, gmi::SteerControl::axes(240, 0));
  while (s.frame().phase < 0.8) s.advance(1.0 / 60, gmi::SteerControl::axes(240, 0));
  while (s.frame().windows < 3) s.advance(1.0 / 60, gmi::SteerControl::axes(240, 60));
  EXPECT_EQ(s.window_control()[1], 0) << "taken in the last quarter, used at once";
  while (s.frame().windows < 4) s.advance(1.0 / 60, gmi::SteerControl::axes(240, 60));
  EXPECT_NEAR(s.window_control()[1], std::min(60.0, model->upper()[1]), 1e-9);
}

// Seconds between window switches (one per stride) over the last `count` strides of a walk of
// `seconds` at 30 fps, straight ahead at 100 cm/s.
double steered_stride(gmi::Steer& s, double seconds, int count) {
  std::vector<double> at;
  for (int f = 0; f < static_cast<int>(seconds * 30); ++f)
    if (s.advance(1.0 / 30, gmi::SteerControl::heading_speed(0, 100)).switched)
      at.push_back(s.frame().time);
  if (static_cast<int>(at.size()) <= count) return -1;
  return (at.back() - at[at.size() - 1 - static_cast<std::size_t>(count)]) / count;
}

TEST(SteerStyle, StrideDurationFollowsEnergy) {
  const auto& walk = gmi::test::steer_style_walk();
  const gmi::Model& m = *walk.model;
  ASSERT_EQ(m.dimension(), 3);
  ASSERT_EQ(m.axes()[2], "energy");
  // The captured styles' own stride durations (each clip is a two-stride window).
  std::array<double, 3> captured{0, 0, 0};
  std::array<int, 3> n{0, 0, 0};
  for (std::size_t i = 0; i < walk.energy.size(); ++i) {
    const auto k = static_cast<std::size_t>(std::lround(walk.energy[i] * 2));
    captured[k] += (walk.samples.clips[i].frames - 1) * walk.samples.clips[i].frame_time / 2;
    ++n[k];
  }
  for (int k = 0; k < 3; ++k) captured[k] /= n[k];
  // The captured styles' speeds (cm/s over their windows): the active walks are the fastest.
  std::array<double, 3> speed{0, 0, 0};
  for (std::size_t i = 0; i < walk.energy.size(); ++i) {
    const auto k = static_cast<std::size_t>(std::lround(walk.energy[i] * 2));
    const gmi::Motion& clip = walk.samples.clips[i];
    speed[k] += m.controls().row(static_cast<int>(i)).head<2>().norm() /
                ((clip.frames - 1) * clip.frame_time) / n[k];
  }
  std::printf("captured speeds: exhausted %.1f, normal %.1f, active %.1f cm/s\n", speed[0],
              speed[1], speed[2]);
  ASSERT_GT(speed[2], 1.2 * speed[0]);

  gmi::Steer s(walk.model, {}, gmi::SteerControl::heading_speed(0, 100));
  EXPECT_EQ(s.declared_count(), 1);
  EXPECT_NEAR(s.declared()[0], 0.5, 1e-12);  // the samples' mean until set
  std::array<double, 5> stride{};
  const double energies[] = {1, 0.75, 0.5, 0.25, 0};
  for (int k = 0; k < 5; ++k) {
    const double e = energies[k];
    s.set_declared(std::span<const double>(&e, 1));
    stride[static_cast<std::size_t>(k)] = steered_stride(s, 6, 3);
    EXPECT_NEAR(s.window_axes()[2], e, 1e-12);
    std::printf("energy %.2f: stride %.3f s\n", e, stride[static_cast<std::size_t>(k)]);
  }
  std::printf("captured strides: exhausted %.3f, normal %.3f, active %.3f s\n", captured[0],
              captured[1], captured[2]);
  // A walk that tires, each window asked for the same 240 cm: every step of energy down
  // lengthens the stride (the cadence falls), exhausted (0) by more than 10% over active (1)
  // (measured: 1.033 -> 1.178 s), as the captured exhausted walks are slower than the active.
  for (int k = 1; k < 5; ++k) EXPECT_GT(stride[k], stride[k - 1]) << "energy " << energies[k];
  EXPECT_GT(stride[4], 1.1 * stride[0]);
}

TEST(SteerStyle, DeclaredValuesRefusedByNameClampedOrExtrapolated) {
  const auto& walk = gmi::test::steer_style_walk();
  gmi::Steer s(walk.model, {}, gmi::SteerControl::heading_speed(0, 100));
  const double half = 0.5, two[2] = {0.5, 0.5}, nan = NAN, high = 1.5;
  // Refused, nothing changed.
  EXPECT_EQ(gmi::test::error_of([&] { s.set_declared(std::span<const double>(two, 2)); }),
            "steer declared axes: 2 value(s) given, the model 'walk-energy' declares 1 (energy) "
            "(hint: the controller kept its state)");
  EXPECT_EQ(gmi::test::error_of([&] { s.set_declared(std::span<const double>(&nan, 1)); }),
            "steer declared axes: axis 'energy' = nan is not finite (hint: pass finite numbers; "
            "the controller kept its state)");
  EXPECT_EQ(s.declared()[0], 0.5);
  // Clamped to the samples' bound, flagged on the windows synthesized from then on.
  s.set_declared(std::span<const double>(&high, 1));
  EXPECT_EQ(s.declared()[0], 1);
  while (!s.advance(1.0 / 30, gmi::SteerControl::heading_speed(0, 100)).switched) {
  }
  EXPECT_TRUE(s.frame().clamped);
  EXPECT_EQ(s.window_axes()[2], 1);
  s.set_declared(std::span<const double>(&half, 1));
  while (!s.advance(1.0 / 30, gmi::SteerControl::heading_speed(0, 100)).switched) {
  }
  EXPECT_FALSE(s.frame().clamped);
  // Extrapolating: up to a quarter of the range beyond it (1.25), flagged.
  gmi::SteerSettings ex;
  ex.extrapolate = true;
  gmi::Steer e(walk.model, ex, gmi::SteerControl::heading_speed(0, 100));
  e.set_declared(std::span<const double>(&high, 1));
  EXPECT_EQ(e.declared()[0], 1.25);
  e.reset({}, gmi::SteerControl::heading_speed(0, 100));
  EXPECT_TRUE(e.frame().extrapolated);
  EXPECT_EQ(e.window_axes()[2], 1.25);

  // A two-axis model declares nothing: an empty span is accepted, a value refused.
  gmi::Steer plain(gmi::test::steer_walk().model);
  EXPECT_EQ(plain.declared_count(), 0);
  plain.set_declared({});
  EXPECT_EQ(gmi::test::error_of([&] { plain.set_declared(std::span<const double>(&half, 1)); }),
            "steer declared axes: 1 value(s) given, the model 'walk9' declares 0 (hint: the "
            "controller kept its state)");
}

}  // namespace
