// One reaching clip (reach.hpp): settings, the skeleton, and the timeline of the move (duration
// from the hand's travel, stepping turns of the feet, the wobble of the performance).

#include "gmi/gen/reach.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>
#include <vector>

#include "body.hpp"
#include "gmi/core/error.hpp"
#include "noise.hpp"
#include "plan.hpp"

namespace gmi::gen {
using namespace detail;

std::string_view to_string(ReachLayout layout) {
  switch (layout) {
    case ReachLayout::scattered:
      return "scattered";
    case ReachLayout::grid:
      return "grid";
    case ReachLayout::random:
      return "random";
  }
  return "?";
}

std::optional<ReachLayout> parse_reach_layout(std::string_view text) {
  for (ReachLayout l : {ReachLayout::scattered, ReachLayout::grid, ReachLayout::random})
    if (text == to_string(l)) return l;
  return std::nullopt;
}

void ReachSettings::validate() const {
  auto bad = [](const std::string& field, double value, const std::string& allowed) {
    std::ostringstream v;
    v << value;
    fail("reach settings", field + " = " + v.str() + " is out of range", "allowed: " + allowed);
  };
  if (samples < 1 || samples > 1000) bad("samples", samples, "1..1000");
  if (!(noise_scale >= 0 && noise_scale <= 10)) bad("noise_scale", noise_scale, "[0, 10]");
  if (!(radius >= 30 && radius <= 45)) bad("radius", radius, "[30, 45] cm");
  if (!(turn_min >= -60 && turn_min <= 240)) bad("turn_min", turn_min, "[-60, 240] deg");
  if (!(turn_max >= -60 && turn_max <= 240)) bad("turn_max", turn_max, "[-60, 240] deg");
  if (!(turn_min < turn_max)) bad("turn_max", turn_max, "greater than turn_min");
  if (!(height_min >= 0 && height_min <= 200)) bad("height_min", height_min, "[0, 200] cm");
  if (!(height_max >= 0 && height_max <= 200)) bad("height_max", height_max, "[0, 200] cm");
  if (!(height_min < height_max)) bad("height_max", height_max, "greater than height_min");
  if (!(frame_time > 0 && frame_time <= 0.1)) bad("frame_time", frame_time, "(0, 0.1] s");
  if (base_frames < 10 || base_frames > 1000) bad("base_frames", base_frames, "10..1000");
  if (!(frames_per_cm >= 0 && frames_per_cm <= 10)) bad("frames_per_cm", frames_per_cm, "[0, 10]");
  if (hold_frames < 3 || hold_frames > 1000) bad("hold_frames", hold_frames, "3..1000");
  const bool name_ok = !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  });
  if (!name_ok)
    fail("reach settings", "name = '" + name + "' is not a plain file stem",
         "use letters, digits, '_' or '-'");
}

std::shared_ptr<const Skeleton> reach_skeleton() {
  static const std::shared_ptr<const Skeleton> skeleton = make_skeleton();
  return skeleton;
}

Vec3 reach_target(double radius, double turn_deg, double height_cm) {
  const double a = turn_deg * kDeg;
  return Vec3(radius * std::sin(a), height_cm, radius * std::cos(a));
}

namespace {

// The body's plan for the target; with noise, a target the noisy body cannot reach is named.
Plan planned_reach(const Skeleton& sk, const ReachSettings& settings, double turn_deg,
                   double height_cm, const Performance& perf,
                   std::optional<std::uint64_t> noise_seed) {
  try {
    return plan_reach(sk, settings.radius, turn_deg, height_cm, perf);
  } catch (const Error&) {
    // Inside the range the noise-free body reaches every target; a larger noise (its lean,
    // hips drop, arm swing) can take the target out of reach.
    if (!noise_seed || !(settings.noise_scale > 1)) throw;
    fail("reach_motion",
         "target (turn " + shortest(turn_deg) + " deg, height " + shortest(height_cm) +
             " cm), inside the generator's range, is out of the body's reach with this clip's "
             "noise at noise scale " +
             shortest(settings.noise_scale),
         "lower --noise-scale: the noise's amplitudes are designed for 1");
  }
}

// Frames of the move, from the hand's travel: the straight line to the target plus the arc the
// body's turn adds (the chest's yaw times kTurnArm).
int move_frames(const Skeleton& sk, const ReachSettings& settings, const Plan& plan,
                const Performance& perf, double turn_deg, double height_cm) {
  std::vector<Vec3> lt(sk.size()), gp(sk.size());
  std::vector<Quat> lr(sk.size(), Quat::Identity());
  for (int j = 0; j < sk.size(); ++j) lt[j] = sk.joint(j).offset;
  lr[kRArm] = plan.arm_start.upper;
  lr[kRForeArm] = plan.arm_start.fore;
  build_body(sk, plan.start, lt.data(), lr.data());
  const Vec3 hand_start = global_position(sk, lt.data(), lr.data(), kRHand, gp);
  const Vec3 target = reach_target(settings.radius, turn_deg, height_cm);
  const double chest_yaw = plan.final.pelvis_yaw + plan.final.spine_yaw;
  const double distance = (target - hand_start).norm() + kTurnArm * std::abs(chest_yaw);
  return std::max(
      10, static_cast<int>(std::lround(settings.base_frames + settings.frames_per_cm * distance)) +
              perf.move_frames);
}

// Stepping turn of the feet: `pairs` steps of each foot, alternating (the leading foot first),
// each turning the foot by feet / pairs about the start root's vertical axis, in [0.05, 0.95]
// of the move.
struct FootSteps {
  double feet;  // the feet's final yaw
  int pairs;
  double per_step, step_width, lift_height;
  int leading;  // turning left (toward +X): the left foot (0) leads

  explicit FootSteps(const Plan& plan)
      : feet(plan.final.feet[0].yaw),
        pairs(std::max(1, static_cast<int>(std::ceil(std::abs(feet) / (80 * kDeg))))),
        per_step(feet / pairs),
        step_width(0.9 / (2 * pairs)),
        lift_height(4.0 * (1 - std::exp(-std::abs(per_step) / (15 * kDeg)))),
        leading(feet >= 0 ? 0 : 1) {}

  // Both feet of b at move fraction u.
  void apply(BodyState& b, const Plan& plan, double u) const {
    for (int k = 0; k < 2; ++k) {
      double turned = 0, lift = 0;
      for (int i = 0; i < pairs; ++i) {
        const int slot = 2 * i + (k == leading ? 0 : 1);
        const double us = (u - 0.05 - slot * step_width) / step_width;
        turned += per_step * min_jerk((us - 0.1) / 0.8);  // lifted first, set down last
        if (us > 0 && us < 1) lift = std::sin(pi * us);
      }
      b.feet[k].toe = rot_y(turned) * plan.start.feet[k].toe;
      b.feet[k].yaw = turned;
      b.feet[k].lift = lift_height * lift * lift;
    }
  }
};

// The body at move fraction u: interpolated from the plan's start to its final state, the feet
// stepping, the pelvis following them, and the performance's wobble added.
BodyState body_at(const Plan& plan, const Performance& perf, const FootSteps& steps, double u,
                  double s_body) {
  BodyState b = lerp(plan.start, plan.final, s_body);
  steps.apply(b, plan, u);
  // The pelvis follows the feet while they step (its twist over them is interpolated above).
  const double feet_mean = 0.5 * (b.feet[0].yaw + b.feet[1].yaw);
  const double twist_final = plan.final.pelvis_yaw - steps.feet;
  b.pelvis_yaw = feet_mean + s_body * twist_final;
  b.spine_yaw = s_body * plan.final.spine_yaw;
  const auto& w = perf.wobble;
  b.pelvis_yaw += w[kWPelvisYaw](u);
  b.pelvis_bend += w[kWPelvisPitch](u);
  b.pelvis_side += w[kWPelvisRoll](u);
  b.hips += Vec3(w[kWHipsX](u), w[kWHipsY](u), w[kWHipsZ](u));
  b.spine_yaw += w[kWSpineYaw](u);
  b.spine_bend += w[kWSpinePitch](u);
  b.spine_side += w[kWSpineRoll](u);
  b.neck_yaw += w[kWNeckYaw](u);
  b.neck_pitch += w[kWNeckPitch](u);
  b.clav_elevation += w[kWClav](u);
  b.left_arm_down += w[kWLeftDown](u);
  b.left_arm_forward += w[kWLeftForward](u);
  b.left_elbow += w[kWLeftElbow](u);
  return b;
}

// The reaching arm's rotations at arm progress s_arm, with the wobble at u.
void set_reaching_arm(Quat* r, const Plan& plan, const Performance& perf, double u,
                      double s_arm) {
  const auto& w = perf.wobble;
  r[kRArm] = (slerp(plan.arm_start.upper, plan.arm_final.upper, s_arm) * rot_x(w[kWArmX](u)) *
              rot_y(w[kWArmY](u)) * rot_z(w[kWArmZ](u)))
                 .normalized();
  r[kRForeArm] = (slerp(plan.arm_start.fore, plan.arm_final.fore, s_arm) * rot_y(w[kWElbow](u)))
                     .normalized();
  r[kRHand] = (slerp(plan.arm_start.hand, plan.arm_final.hand, s_arm) * rot_x(w[kWHandX](u)) *
               rot_z(w[kWHandZ](u)))
                  .normalized();
}

}  // namespace

Motion reach_motion(const ReachSettings& settings, double turn_deg, double height_cm,
                    std::optional<std::uint64_t> noise_seed) {
  settings.validate();
  if (!(turn_deg >= -60 && turn_deg <= 240 && height_cm >= 0 && height_cm <= 200))
    fail("reach_motion",
         "target (turn " + shortest(turn_deg) + " deg, height " + shortest(height_cm) +
             " cm) is outside the generator's range",
         "turn in [-60, 240] deg, height in [0, 200] cm");
  const std::shared_ptr<const Skeleton> skp = reach_skeleton();
  const Skeleton& sk = *skp;
  const Performance perf =
      noise_seed ? draw_performance(*noise_seed, settings.noise_scale) : Performance{};
  const Plan plan = planned_reach(sk, settings, turn_deg, height_cm, perf, noise_seed);
  const int move = move_frames(sk, settings, plan, perf, turn_deg, height_cm);
  const int hold = std::max(3, settings.hold_frames + perf.hold_frames);
  const int frames = move + 1 + hold;  // frame 0 is the start pose, frame `move` the arrival

  Motion m = Motion::rest(skp, frames, settings.frame_time);
  const FootSteps steps(plan);
  for (int f = 0; f < frames; ++f) {
    const double u = std::min(1.0, static_cast<double>(f) / move);
    const double s_body = min_jerk(std::pow(u, perf.body_exponent));
    const double s_arm = min_jerk(std::pow(u, perf.arm_exponent));
    const BodyState b = body_at(plan, perf, steps, u, s_body);
    Vec3* t = &m.translation(f, 0);
    Quat* r = &m.rotation(f, 0);
    build_body(sk, b, t, r);
    set_reaching_arm(r, plan, perf, u, s_arm);
  }
  return m;
}

}  // namespace gmi::gen
