// gmi::Steer (runtime/steer.hpp) on a model of 9 real Bandai walks: where it starts, determinism,
// a minute of a control changed every frame (finite, in bounds, no pops against the captured
// windows' own accelerations), planted feet across switches, heading and target response, the
// bounds' clamp and the extrapolation flag, non-finite controls refused with the state kept, and a
// model without gait windows refused by name.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "error_of.hpp"
#include "gmi/align/contacts.hpp"
#include "gmi/align/root.hpp"
#include "gmi/core/error.hpp"
#include "gmi/runtime/steer.hpp"
#include "gmi/metrics/foot_sliding.hpp"
#include "steer_fixture.hpp"

namespace {

using gmi::SteerControl;

// Records `frames` frames at dt of a controller under control(f) into a Motion.
template <class Control>
gmi::Motion steer_record(gmi::Steer& steer, int frames, double dt, Control control,
                         std::vector<Eigen::Vector2d>* windows = nullptr) {
  const gmi::Model& m = steer.model();
  const int J = m.skeleton()->size();
  gmi::Motion out = gmi::Motion::rest(m.skeleton(), frames, dt);
  long seen = 0;
  for (int f = 0; f < frames; ++f) {
    const gmi::SteerFrame& fr = f == 0 ? steer.frame() : steer.advance(dt, control(f));
    std::copy(fr.translations, fr.translations + J, out.translations.begin() + long(f) * J);
    std::copy(fr.rotations, fr.rotations + J, out.rotations.begin() + long(f) * J);
    if (windows && fr.windows != seen)
      windows->push_back(steer.window_control()), seen = fr.windows;
  }
  return out;
}

// |second difference| of every body joint's global position (toes included), per frame and joint.
std::vector<double> steer_accelerations(const gmi::Motion& motion, int body_root) {
  const auto body = gmi::align::body_joints(*motion.skeleton, body_root);
  const Eigen::MatrixXd p = gmi::joint_positions(motion);
  std::vector<double> out;
  for (int f = 1; f + 1 < motion.frames; ++f)
    for (int j : body)
      out.push_back(
          (p.block<1, 3>(f + 1, 3 * j) - 2 * p.block<1, 3>(f, 3 * j) + p.block<1, 3>(f - 1, 3 * j))
              .norm());
  return out;
}

double steer_p99(std::vector<double> v) {
  const auto k = static_cast<std::size_t>(0.99 * (v.size() - 1));
  std::nth_element(v.begin(), v.begin() + long(k), v.end());
  return v[k];
}

// The captured windows' p99 and largest acceleration.
std::pair<double, double> captured_accelerations() {
  const auto& walk = gmi::test::steer_walk();
  std::vector<double> all;
  for (const gmi::Motion& c : walk.samples.clips) {
    const auto a = steer_accelerations(c, walk.model->body_root());
    all.insert(all.end(), a.begin(), a.end());
  }
  return {steer_p99(all), *std::max_element(all.begin(), all.end())};
}

TEST(Steer, StartsAtItsStartFacingItsHeading) {
  const auto& walk = gmi::test::steer_walk();
  gmi::SteerSettings s;
  s.start.floor = Eigen::Vector2d(120, -40);
  s.start.heading = 0.7;
  gmi::Steer steer(walk.model, s, SteerControl::axes(230, 0));
  const double dt = walk.model->frame_time();
  const gmi::Motion m =
      steer_record(steer, 120, dt, [](int) { return SteerControl::axes(230, 0); });
  const auto st = gmi::align::root_states(m, walk.model->body_root());
  EXPECT_NEAR(st(0, 0), 120, 1e-9);
  EXPECT_NEAR(st(0, 1), -40, 1e-9);
  // Facing over the first stride (the first window's), as the synthesizer places a segment.
  const int P = (walk.model->frames() - 1) / 2;
  const Eigen::Vector2d d(st(P, 0) - st(0, 0), st(P, 1) - st(0, 1));
  const double heading = std::atan2(d[0], d[1]);  // Y-up: forward +z, left +x
  EXPECT_NEAR(heading, 0.7, 0.03);
  // Straight ahead for two windows: about one window's displacement (230) per two strides.
  const double travelled = std::hypot(st(m.frames - 1, 0) - 120, st(m.frames - 1, 1) + 40);
  EXPECT_GT(travelled, 230 * (m.frames - 1.0) / (walk.model->frames() - 1) * 0.8);
}

TEST(Steer, DeterministicAndResetStartsOver) {
  const auto& walk = gmi::test::steer_walk();
  auto control = [](int f) {
    return f % 2 ? SteerControl::target(400 * std::cos(f * 0.01), 300 * std::sin(f * 0.013))
                 : SteerControl::heading_speed(std::sin(f * 0.05), 90 + 20 * std::sin(f * 0.1));
  };
  for (gmi::SteerSwitch policy : {gmi::SteerSwitch::NextStride, gmi::SteerSwitch::Resynthesize}) {
    gmi::SteerSettings s;
    s.policy = policy;
    gmi::Steer a(walk.model, s), b(walk.model, s);
    const gmi::Motion ma = steer_record(a, 400, 1.0 / 60, control);
    const gmi::Motion mb = steer_record(b, 400, 1.0 / 60, control);
    ASSERT_EQ(ma.rotations.size(), mb.rotations.size());
    for (std::size_t i = 0; i < ma.rotations.size(); ++i) {
      ASSERT_EQ(ma.rotations[i].coeffs(), mb.rotations[i].coeffs()) << i;
      ASSERT_EQ(ma.translations[i], mb.translations[i]) << i;
    }
    // After a reset, a walks exactly as a fresh controller.
    a.reset(s.start, SteerControl::axes(0, 0));
    const gmi::Motion again = steer_record(a, 400, 1.0 / 60, control);
    for (std::size_t i = 0; i < ma.rotations.size(); ++i)
      ASSERT_EQ(again.rotations[i].coeffs(), ma.rotations[i].coeffs()) << i;
  }
}

TEST(Steer, ControlChangedEveryFrameForAMinuteStaysFiniteInBoundsWithoutPops) {
  const auto& walk = gmi::test::steer_walk();
  const gmi::Model& m = *walk.model;
  const auto [cap_p99, cap_max] = captured_accelerations();
  gmi::Steer steer(walk.model);
  // A control that swings through directions every frame: random axes far outside the bounds,
  // a heading swinging +-120 degrees twice a second, a target jumping around the character.
  std::uint64_t x = 7;
  auto rnd = [&]() {
    x = x * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(x >> 11) / 9007199254740992.0;
  };
  const double dt = m.frame_time();
  std::vector<Eigen::Vector2d> windows;
  const gmi::Motion motion = steer_record(
      steer, static_cast<int>(60 / dt), dt,
      [&](int f) {
        const double t = f * dt;
        if (t < 20) return SteerControl::axes(400 * rnd(), -300 + 600 * rnd());
        if (t < 40) return SteerControl::heading_speed(2.1 * std::sin(4 * M_PI * t), 100);
        const auto& p = steer.frame().root_position;
        return SteerControl::target(p.x() - 300 + 600 * rnd(), p.z() - 300 + 600 * rnd());
      },
      &windows);
  for (std::size_t i = 0; i < motion.rotations.size(); ++i) {
    ASSERT_TRUE(motion.rotations[i].coeffs().allFinite()) << i;
    ASSERT_TRUE(motion.translations[i].allFinite()) << i;
  }
  ASSERT_GT(windows.size(), 50u);
  for (const auto& c : windows)
    for (int d = 0; d < 2; ++d) {
      EXPECT_GE(c[d], m.lower()[d] - 1e-9);
      EXPECT_LE(c[d], m.upper()[d] + 1e-9);
    }
  const auto acc = steer_accelerations(motion, m.body_root());
  const double p99 = steer_p99(acc), largest = *std::max_element(acc.begin(), acc.end());
  // The thresholds: p99 at most 1.2 times the captured walks', no frame above their
  // largest (measured on this model: p99 2.65 against 2.92, largest 4.89 against 5.01 cm per
  // frame^2; before the pose cache kept t0 through t1's fill, the switches reached 10).
  std::printf(
      "a minute of swinging controls: acceleration p99 %.3f (captured %.3f), largest %.3f "
      "(captured %.3f)\n",
      p99, cap_p99, largest, cap_max);
  EXPECT_LE(p99, 1.2 * cap_p99) << "captured p99 " << cap_p99;
  EXPECT_LE(largest, cap_max) << "captured largest " << cap_max;
}

TEST(Steer, PlantedFootStaysPlantedAcrossSwitches) {
  const auto& walk = gmi::test::steer_walk();
  const gmi::Model& m = *walk.model;
  const auto feet = gmi::align::guess_feet(*m.skeleton());
  ASSERT_TRUE(feet);
  const std::vector<int> f{feet->left, feet->right};
  gmi::FootSliding captured;
  for (const gmi::Motion& c : walk.samples.clips) captured += gmi::foot_sliding(c, f);
  // A zig-zag that reverses every stride: every window switch turns the other way.
  auto zigzag = [&](int fr) {
    const int stride = static_cast<int>(fr * m.frame_time() / 1.1);
    return SteerControl::axes(220, stride % 2 ? m.lower()[1] : m.upper()[1]);
  };
  gmi::Steer locked(walk.model);
  const gmi::Motion a = steer_record(locked, 600, m.frame_time(), zigzag);
  const gmi::FootSliding sa = gmi::foot_sliding(a, f);
  gmi::SteerSettings off;
  off.foot_lock = false;
  gmi::Steer raw(walk.model, off);
  const gmi::FootSliding sb = gmi::foot_sliding(steer_record(raw, 600, m.frame_time(), zigzag), f);
  std::printf("zig-zag planted sliding: locked %.3f, unlocked %.3f, captured %.3f cm/contact\n",
              sa.planted_per_contact(), sb.planted_per_contact(), captured.planted_per_contact());
  ASSERT_GT(sa.planted_contacts, 15);
  EXPECT_LE(sa.planted_per_contact(), captured.planted_per_contact());
  EXPECT_LT(sa.planted_per_contact(), 0.5 * sb.planted_per_contact())
      << "unlocked " << sb.planted_per_contact();
}

TEST(Steer, TurnsToANewHeadingAndReachesATarget) {
  const auto& walk = gmi::test::steer_walk();
  const gmi::Model& m = *walk.model;
  const double dt = m.frame_time();
  const int stride = static_cast<int>(std::round((m.frames() - 1) / 2.0));
  {
    gmi::Steer steer(walk.model, {}, SteerControl::heading_speed(0, 100));
    const int change = 4 * stride;
    const gmi::Motion mo = steer_record(steer, 12 * stride, dt, [&](int f) {
      return SteerControl::heading_speed(f < change ? 0.0 : M_PI / 4, 100);
    });
    const auto st = gmi::align::root_states(mo, m.body_root());
    int reached = -1;
    for (int f = change; f < mo.frames && reached < 0; ++f) {
      const double h = std::atan2(st(f, 0) - st(f - stride, 0), st(f, 1) - st(f - stride, 1));
      if (std::abs(h - M_PI / 4) < 10 * M_PI / 180) reached = f;
    }
    ASSERT_GE(reached, 0);
    EXPECT_LE(reached - change, 3 * stride);  // 45 degrees: within three strides of the request
  }
  {
    const Eigen::Vector2d target(350, 500);  // x (left), z (ahead)
    gmi::Steer steer(walk.model, {}, SteerControl::target(target[0], target[1]));
    const gmi::Motion mo = steer_record(
        steer, 10 * stride, dt, [&](int) { return SteerControl::target(target[0], target[1]); });
    const auto st = gmi::align::root_states(mo, m.body_root());
    double closest = 1e9;
    for (int f = 0; f < mo.frames; ++f)
      closest = std::min(closest, std::hypot(st(f, 0) - target[0], st(f, 1) - target[1]));
    double mean_d = 0;
    for (int i = 0; i < m.samples(); ++i) mean_d += m.controls().row(i).norm() / m.samples();
    EXPECT_LT(closest, mean_d / 2);  // within one stride length
  }
}

// Strides from `change` until the body root's travel over the last stride is within 10 degrees
// of `heading` (docs/results.md's response), -1 if never.
double strides_to_heading(const gmi::Motion& mo, int body_root, int change, int stride,
                          double heading) {
  const auto st = gmi::align::root_states(mo, body_root);
  for (int f = std::max(change, stride); f < mo.frames; ++f) {
    const double h = std::atan2(st(f, 0) - st(f - stride, 0), st(f, 1) - st(f - stride, 1));
    if (std::abs(std::remainder(h - heading, 2 * M_PI)) < 10 * M_PI / 180)
      return double(f - change) / stride;
  }
  return -1;
}

TEST(Steer, WarpTurnsNinetyDegreesWithinTwoStridesOnThePlantedFoot) {
  // A sudden 90-degree turn: the samples' windows turn at most a chord's angle per stride, so
  // without the orientation warp it takes more than two strides; with it (the default), within
  // two, the body turned about the planted foot, which slides no more than the captured walks'.
  const auto& walk = gmi::test::steer_walk();
  const gmi::Model& m = *walk.model;
  const double dt = m.frame_time();
  const int stride = static_cast<int>(std::round((m.frames() - 1) / 2.0));
  const auto feet = gmi::align::guess_feet(*m.skeleton());
  ASSERT_TRUE(feet);
  const std::vector<int> f{feet->left, feet->right};
  gmi::FootSliding captured;
  for (const gmi::Motion& c : walk.samples.clips) captured += gmi::foot_sliding(c, f);
  const int change = 4 * stride + stride / 2;
  auto turn = [&](int fr) { return SteerControl::heading_speed(fr < change ? 0 : M_PI / 2, 100); };
  gmi::SteerSettings off;
  off.warp = 0;
  gmi::Steer plain(walk.model, off, turn(0));
  const gmi::Motion a = steer_record(plain, 10 * stride, dt, turn);
  gmi::Steer warped(walk.model, {}, turn(0));
  double most = 0, prev = 0;  // the warp's largest turn in one frame
  const int J = m.skeleton()->size();
  gmi::Motion b = gmi::Motion::rest(m.skeleton(), 10 * stride, dt);
  for (int fr = 0; fr < b.frames; ++fr) {
    const gmi::SteerFrame& x = fr == 0 ? warped.frame() : warped.advance(dt, turn(fr));
    std::copy(x.translations, x.translations + J, b.translations.begin() + long(fr) * J);
    std::copy(x.rotations, x.rotations + J, b.rotations.begin() + long(fr) * J);
    most = std::max(most, std::abs(x.warp - prev)), prev = x.warp;
  }
  const double ra = strides_to_heading(a, m.body_root(), change, stride, M_PI / 2);
  const double rb = strides_to_heading(b, m.body_root(), change, stride, M_PI / 2);
  const gmi::FootSliding sb = gmi::foot_sliding(b, f);
  std::printf("90-degree turn: %.2f strides without the warp, %.2f with (warp %.1f degrees, at "
              "most %.2f a frame); planted sliding %.3f cm/contact (captured %.3f)\n",
              ra, rb, prev * 180 / M_PI, most * 180 / M_PI, sb.planted_per_contact(),
              captured.planted_per_contact());
  ASSERT_GT(ra, 0);
  ASSERT_GT(rb, 0);
  EXPECT_GT(ra, 2);
  EXPECT_LE(rb, 2);
  EXPECT_GT(prev, 30 * M_PI / 180);  // the warp turned the body
  EXPECT_LT(prev, 90 * M_PI / 180);  // ... never beyond the turn asked
  const double per_frame = warped.settings().warp * M_PI / 180 / (0.5 * (m.frames() - 1));
  EXPECT_LE(most, 1.2 * per_frame);  // its rate limit (strides of the slowest window vary)
  ASSERT_GT(sb.planted_contacts, 10);
  EXPECT_LE(sb.planted_per_contact(), captured.planted_per_contact());
  // Axes are walked as asked: no warp.
  gmi::Steer axes(walk.model, {}, SteerControl::axes(220, m.upper()[1]));
  for (int fr = 0; fr < 4 * stride; ++fr) axes.advance(dt, SteerControl::axes(220, m.upper()[1]));
  EXPECT_EQ(axes.frame().warp, 0);
}

TEST(Steer, ClampsToTheBoundsWithAFlagAndExtrapolatesOnlyWhenAsked) {
  const auto& walk = gmi::test::steer_walk();
  const gmi::Model& m = *walk.model;
  gmi::Steer steer(walk.model, {}, SteerControl::axes(1000, 0));
  EXPECT_TRUE(steer.frame().clamped);
  EXPECT_FALSE(steer.frame().extrapolated);
  EXPECT_DOUBLE_EQ(steer.window_control()[0], m.upper()[0]);
  gmi::SteerSettings s;
  s.extrapolate = true;
  gmi::Steer far(walk.model, s, SteerControl::axes(1000, 0));
  EXPECT_TRUE(far.frame().clamped);  // still kept within 0.25 of the range beyond the bounds
  EXPECT_TRUE(far.frame().extrapolated);
  const double range = m.upper()[0] - m.lower()[0];
  EXPECT_NEAR(far.window_control()[0], m.upper()[0] + 0.25 * range, 1e-9);
  // rho falls outside the samples.
  EXPECT_LT(far.frame().rho, steer.frame().rho);
  gmi::Steer inside(walk.model, {}, SteerControl::axes(m.controls()(0, 0), m.controls()(0, 1)));
  EXPECT_FALSE(inside.frame().clamped);
  EXPECT_NEAR(inside.frame().rho, 1, 1e-9);  // at a sample
}

TEST(Steer, NonFiniteControlsAreRefusedAndTheStateKept) {
  const auto& walk = gmi::test::steer_walk();
  gmi::Steer a(walk.model), b(walk.model);
  for (int f = 0; f < 50; ++f)
    a.advance(1.0 / 60, SteerControl::axes(220, 30)),
        b.advance(1.0 / 60, SteerControl::axes(220, 30));
  const double nan = std::nan(""), inf = INFINITY;
  for (const SteerControl& bad : {SteerControl::axes(nan, 0), SteerControl::heading_speed(0, inf),
                                  SteerControl::target(-inf, 3)}) {
    const std::string e = gmi::test::error_of([&] { a.advance(1.0 / 60, bad); });
    EXPECT_NE(e.find("steer control"), std::string::npos) << e;
    EXPECT_NE(e.find("is not finite"), std::string::npos) << e;
  }
  EXPECT_NE(
      gmi::test::error_of([&] { a.advance(nan, SteerControl::axes(220, 30)); }).find("dt = nan"),
      std::string::npos);
  EXPECT_NE(gmi::test::error_of([&] {
              a.advance(-1, SteerControl::axes(220, 30));
            }).find("not within 0..10"),
            std::string::npos);
  // The refused calls changed nothing: a walks on exactly as b, which never saw them.
  for (int f = 0; f < 100; ++f) {
    const gmi::SteerFrame& fa = a.advance(1.0 / 60, SteerControl::axes(220, 30));
    const gmi::SteerFrame& fb = b.advance(1.0 / 60, SteerControl::axes(220, 30));
    ASSERT_EQ(fa.time, fb.time);
    for (int j = 0; j < fa.joints; ++j)
      ASSERT_EQ(fa.rotations[j].coeffs(), fb.rotations[j].coeffs());
  }
}

TEST(Steer, ModelWithoutGaitWindowsIsRefusedByName) {
  // A reaching-like model: 9 samples on a grid, a chain of joints, no gait windows.
  const int n = 9, joints = 4, frames = 5;
  gmi::SampleSet s;
  s.manifest.name = "reach-like";
  s.manifest.axes = {"a", "b"};
  s.manifest.units = {"", ""};
  std::vector<gmi::SkeletonJoint> js(joints);
  for (int j = 0; j < joints; ++j) {
    js[j].name = std::to_string(j).insert(0, 1, 'j');
    js[j].parent = j - 1;
    js[j].offset = gmi::Vec3(0, j ? 5 : 0, 0);
    js[j].has_rotation = true;
    js[j].has_position = j == 0;
  }
  s.skeleton = std::make_shared<const gmi::Skeleton>(js);
  s.controls.resize(n, 2);
  for (int i = 0; i < n; ++i) s.controls.row(i) << 50.0 * (i % 3) + std::sin(i), 40.0 * (i / 3);
  s.scales = Eigen::Vector2d(40, 40);
  for (int i = 0; i < n; ++i) s.names.push_back(std::to_string(i).insert(0, 1, 's'));
  s.body_root = 0;
  for (int j = 0; j < joints; ++j) s.rotation_joints.push_back(j);
  s.clips.push_back(gmi::Motion::rest(s.skeleton, frames, 1.0 / 30));
  const int C = s.layout().channels();
  for (int t = 0; t < frames; ++t) {
    Eigen::MatrixXd v(n, C);
    Eigen::VectorXd d(n);
    for (int i = 0; i < n; ++i) {
      for (int c = 0; c < C; ++c) v(i, c) = 0.1 * std::sin(s.controls(i, 0) / 40 + 0.1 * c + t);
      v(i, s.layout().timing()) = 1;
      d[i] = s.controls(i, 0) / 40 + s.controls(i, 1) / 40;
    }
    s.values.push_back(v);
    s.pose_scalar.push_back(d);
  }
  gmi::SilentProgress quiet;
  gmi::BuildSettings bs;
  bs.variogram.p.fixed = gmi::geostat::VariogramShape::stable(1.5);
  bs.pairwise_kernel = false;  // these samples have no aligned motions to measure poses on
  const auto model = gmi::build_model(s, bs, quiet);
  const std::string e = gmi::test::error_of([&] { gmi::Steer steer(model); });
  EXPECT_NE(e.find("steer: model 'reach-like' has no gait windows"), std::string::npos) << e;
}

}  // namespace
