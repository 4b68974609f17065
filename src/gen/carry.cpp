// The carrying family (carry.hpp): postures holding an object with both hands, the timeline of
// approach, grip, transport and put, and the family's layout and files.

#include "gmi/gen/carry.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "body.hpp"
#include "gmi/core/error.hpp"
#include "gmi/gen/family.hpp"
#include "gmi/gen/reach.hpp"
#include "gmi/interp/manifest_writer.hpp"
#include "gmi/motion/bvh_io.hpp"
#include "noise.hpp"

namespace gmi::gen {
using namespace detail;

void CarrySettings::validate() const {
  auto bad = [](const std::string& field, double value, const std::string& allowed) {
    std::ostringstream v;
    v << value;
    fail("carry settings", field + " = " + v.str() + " is out of range", "allowed: " + allowed);
  };
  // 7: the manifest's p = auto is chosen by leave-one-out, whose folds need D + 2 = 6 samples.
  if (samples < 7 || samples > 1000)
    bad("samples", samples, "7..1000 (p = auto's leave-one-out folds need D + 2 = 6 of them)");
  if (!(noise_scale >= 0 && noise_scale <= 10)) bad("noise_scale", noise_scale, "[0, 10]");
  if (!(radius >= 30 && radius <= 50)) bad("radius", radius, "[30, 50] cm");
  if (!(width >= 20 && width <= 40)) bad("width", width, "[20, 40] cm");
  if (!(turn_min >= -120 && turn_min <= 120)) bad("turn_min", turn_min, "[-120, 120] deg");
  if (!(turn_max >= -120 && turn_max <= 120)) bad("turn_max", turn_max, "[-120, 120] deg");
  if (!(turn_min < turn_max)) bad("turn_max", turn_max, "greater than turn_min");
  if (!(height_min >= 20 && height_min <= 170)) bad("height_min", height_min, "[20, 170] cm");
  if (!(height_max >= 20 && height_max <= 170)) bad("height_max", height_max, "[20, 170] cm");
  if (!(height_min < height_max)) bad("height_max", height_max, "greater than height_min");
  if (!(frame_time > 0 && frame_time <= 0.1)) bad("frame_time", frame_time, "(0, 0.1] s");
  if (hold_frames < 3 || hold_frames > 1000) bad("hold_frames", hold_frames, "3..1000");
  if (move_frames < 10 || move_frames > 1000) bad("move_frames", move_frames, "10..1000");
  const bool name_ok = !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  });
  if (!name_ok)
    fail("carry settings", "name = '" + name + "' is not a plain file stem",
         "use letters, digits, '_' or '-'");
}

namespace {

// The object's centre and the grips for an object at (turn deg, height cm).
struct Grip {
  Vec3 centre, left, right;
};
Grip grip(const CarrySettings& s, double turn_deg, double height) {
  Grip g;
  g.centre = reach_target(s.radius, turn_deg, height);
  const double a = turn_deg * kDeg;
  const Vec3 side(std::cos(a), 0, -std::sin(a));  // the character's left when facing the object
  g.left = g.centre + 0.5 * s.width * side;
  g.right = g.centre - 0.5 * s.width * side;
  return g;
}

// Turning split as the reach planner's: the feet take the part beyond ~70 degrees of twist.
double feet_turn(double chest) {
  const double twist = 70 * kDeg;
  return chest - twist * std::tanh(chest / twist);
}

// The body posture (everything but the arms) holding an object at (turn, height).
BodyState posture(const Skeleton& sk, const CarrySettings& s, double turn_deg, double height,
                  const Performance& perf) {
  BodyState b = standing_state();
  const Grip g = grip(s, turn_deg, height);
  const double turn = turn_deg * kDeg;
  const double low = std::pow(clamp01((90 - height) / 90), 1.5);
  const double high = smoothstep((height - 130) / 70);
  const double chest = turn + perf.chest_yaw;
  const double feet = feet_turn(chest);
  const double pelvis_share = std::clamp(0.4 + perf.pelvis_share, 0.2, 0.6);
  b.pelvis_yaw = feet + pelvis_share * (chest - feet);
  b.spine_yaw = chest - b.pelvis_yaw;
  const BodyState start = standing_state();
  for (int k = 0; k < 2; ++k) {
    b.feet[k].toe = rot_y(feet) * start.feet[k].toe;
    b.feet[k].yaw = feet;
    b.feet[k].tiptoe = std::max(0.0, 25 * kDeg * high + perf.tiptoe * high);
  }
  const double heel_rise = -kToeOffset.y() * (std::cos(b.feet[0].tiptoe) - 1) +
                           kToeOffset.z() * std::sin(b.feet[0].tiptoe);
  const Vec3 toward(std::sin(turn), 0, std::cos(turn));
  b.hips.y() = kHipsHeight + 0.9 * heel_rise - (40 * low + perf.hips_drop * (0.3 + low));
  b.hips += (-6 * low + 2 * high) * toward;
  b.bend_axis = Vec3::UnitY().cross(toward).normalized();
  b.pelvis_bend = 45 * kDeg * low;
  b.spine_bend = 50 * kDeg * low + perf.spine_bend;
  b.clav_elevation = 15 * kDeg * high + perf.clavicle;
  b.clav_protraction = 10 * kDeg;
  b.neck_yaw = perf.head_yaw;
  b.neck_pitch = std::clamp(std::atan2(155 - height, s.radius + 10) -
                                (b.pelvis_bend + b.spine_bend) * 0.8 + perf.head_pitch,
                            -40 * kDeg, 50 * kDeg);
  // Lean toward the object while a shoulder is out of 95% of the arm's reach (bisection).
  std::vector<Vec3> lt(sk.size()), gp(sk.size());
  std::vector<Quat> lr(sk.size(), Quat::Identity());
  for (int j = 0; j < sk.size(); ++j) lt[j] = sk.joint(j).offset;
  const double reach = 0.95 * (kUpperArm + kForeArm);
  const double designed = b.spine_bend;
  auto too_far = [&](double lean) {
    b.spine_bend = designed + lean;
    build_body(sk, b, lt.data(), lr.data());
    forward_kinematics(sk, lt.data(), lr.data(), gp.data());
    return std::max((gp[kLArm] - g.left).norm(), (gp[kRArm] - g.right).norm()) > reach;
  };
  if (too_far(0)) {
    double lo = 0, hi = 80 * kDeg;
    if (too_far(hi))
      fail("carry_motion",
           "object at (turn " + std::to_string(turn_deg) + " deg, height " +
               std::to_string(height) + " cm) is out of the body's reach",
           "keep heights in [20, 170] cm and the radius in [30, 50] cm");
    for (int it = 0; it < 40; ++it) {
      const double mid = 0.5 * (lo + hi);
      (too_far(mid) ? lo : hi) = mid;
    }
    b.spine_bend = designed + hi;
  } else {
    b.spine_bend = designed;
  }
  return b;
}

// Both arms by two-bone IK to their grips (elbows down, out and back), after build_body: writes
// the local rotations of the arm, forearm and hand joints of both sides.
void solve_arms(const Skeleton& sk, const Vec3& left, const Vec3& right, double swivel, Vec3* lt,
                Quat* lr) {
  std::vector<Vec3> gp(sk.size());
  std::vector<Quat> gr(sk.size());
  forward_kinematics(sk, lt, lr, gp.data(), gr.data());
  const Quat chest = gr[kSpine2];
  const Vec3 forward = chest * Vec3::UnitZ();
  for (int side = 0; side < 2; ++side) {
    const int shoulder = side == 0 ? kLShoulder : kRShoulder;
    const int arm = shoulder + 1;
    const double s = side == 0 ? 1.0 : -1.0;
    const Vec3 target = side == 0 ? left : right;
    const Vec3 out = chest * Vec3(s, 0, 0);
    const Vec3 base = gp[arm];
    const Vec3 u = (target - base).normalized();
    const Vec3 pole = axis_angle(s * swivel, u) * (-Vec3::UnitY() + 0.6 * out - 0.4 * forward);
    const TwoBone ik = two_bone(base, target, kUpperArm, kForeArm, pole);
    auto frame = [&](const Vec3& bone) {
      const Vec3 ex = s * bone.normalized();  // the bone along local +X (left) or -X (right)
      const Vec3 ey = (ik.hinge - ik.hinge.dot(ex) * ex).normalized();
      return frame_quat(ex, ey, ex.cross(ey));
    };
    const Quat upper = frame(ik.mid - base), fore = frame(ik.end - ik.mid);
    lr[arm] = (gr[shoulder].conjugate() * upper).normalized();
    lr[arm + 1] = (upper.conjugate() * fore).normalized();
    lr[arm + 2] = Quat::Identity();
  }
}

// Stepping turn of the feet from heading a0 to a1 at move progress u (the reach timeline's
// alternating steps, the leading foot first, each lifted before it turns).
void step_feet(BodyState& b, double a0, double a1, double u) {
  const BodyState start = standing_state();
  const double total = a1 - a0;
  const int pairs = std::max(1, static_cast<int>(std::ceil(std::abs(total) / (80 * kDeg))));
  const double per_step = total / pairs;
  const double width = 0.9 / (2 * pairs);
  const double lift_height = 4.0 * (1 - std::exp(-std::abs(per_step) / (15 * kDeg)));
  const int leading = total >= 0 ? 0 : 1;
  for (int k = 0; k < 2; ++k) {
    double turned = 0, lift = 0;
    for (int i = 0; i < pairs; ++i) {
      const int slot = 2 * i + (k == leading ? 0 : 1);
      const double us = (u - 0.05 - slot * width) / width;
      turned += per_step * min_jerk((us - 0.1) / 0.8);
      if (us > 0 && us < 1) lift = std::sin(pi * us);
    }
    b.feet[k].toe = rot_y(a0 + turned) * start.feet[k].toe;
    b.feet[k].yaw = a0 + turned;
    b.feet[k].lift = lift_height * lift * lift;
  }
}

void add_wobble(BodyState& b, const Performance& perf, double u) {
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
}

// Every joint's local rotations with the arms hanging at the start (build_body's left arm, the
// reach family's right arm) and gripping at the pick (IK on the pick posture).
struct CarryArms {
  std::vector<Quat> hanging, gripping;
};

CarryArms carry_arms(const Skeleton& sk, const BodyState& start, const BodyState& pick,
                     const Grip& g0, const Performance& perf) {
  std::vector<Vec3> lt(sk.size()), gp(sk.size());
  std::vector<Quat> lr(sk.size(), Quat::Identity());
  for (int j = 0; j < sk.size(); ++j) lt[j] = sk.joint(j).offset;
  lr[kRArm] = kRightArmHanging;
  lr[kRForeArm] = kRightElbowHanging;
  build_body(sk, start, lt.data(), lr.data());
  CarryArms out;
  out.hanging = lr;
  forward_kinematics(sk, lt.data(), lr.data(), gp.data());
  build_body(sk, pick, lt.data(), lr.data());
  solve_arms(sk, g0.left, g0.right, perf.swivel, lt.data(), lr.data());
  out.gripping = lr;
  return out;
}

// An approach frame at move progress u: the body from the start to the pick posture, the arms
// blended from hanging to the grip.
void approach_pose(const Skeleton& sk, const BodyState& start, const BodyState& pick,
                   const CarryArms& arms, const Performance& perf, double u, Vec3* t, Quat* r) {
  const double s = min_jerk(std::pow(u, perf.body_exponent));
  BodyState b = lerp(start, pick, s);
  step_feet(b, 0, pick.feet[0].yaw, u);
  const double feet_mean = 0.5 * (b.feet[0].yaw + b.feet[1].yaw);
  b.pelvis_yaw = feet_mean + s * (pick.pelvis_yaw - pick.feet[0].yaw);
  b.spine_yaw = s * pick.spine_yaw;
  add_wobble(b, perf, u);
  build_body(sk, b, t, r);
  const double sa = min_jerk(std::pow(u, perf.arm_exponent));
  for (int j : {kLArm, kLForeArm, kLHand, kRArm, kRForeArm, kRHand})
    r[j] = slerp(arms.hanging[j], arms.gripping[j], sa).normalized();
}

// The body during the transport at move progress u, from the pick to the put posture; s: the
// progress of the object's centre.
BodyState transport_body(const BodyState& pick, const BodyState& put, const Performance& perf,
                         double u, double& s) {
  s = min_jerk(std::pow(u, perf.body_exponent));
  BodyState b = lerp(pick, put, s);
  step_feet(b, pick.feet[0].yaw, put.feet[0].yaw, u);
  const double feet_mean = 0.5 * (b.feet[0].yaw + b.feet[1].yaw);
  const double twist0 = pick.pelvis_yaw - pick.feet[0].yaw;
  const double twist1 = put.pelvis_yaw - put.feet[0].yaw;
  b.pelvis_yaw = feet_mean + twist0 + s * (twist1 - twist0);
  b.spine_yaw = pick.spine_yaw + s * (put.spine_yaw - pick.spine_yaw);
  add_wobble(b, perf, u);
  return b;
}

}  // namespace

CarryTargets carry_targets(const CarrySettings& s, const Eigen::Vector4d& c) {
  const Grip a = grip(s, c[0], c[1]), b = grip(s, c[2], c[3]);
  return {a.left, a.right, b.left, b.right};
}

CarryMotion carry_motion(const CarrySettings& settings, const Eigen::Vector4d& c,
                         std::optional<std::uint64_t> noise_seed) {
  settings.validate();
  for (int k : {0, 2})
    if (!(c[k] >= -120 && c[k] <= 120 && c[k + 1] >= 20 && c[k + 1] <= 170))
      fail("carry_motion",
           "object position (turn " + std::to_string(c[k]) + " deg, height " +
               std::to_string(c[k + 1]) + " cm) is outside the generator's range",
           "turn in [-120, 120] deg, height in [20, 170] cm");
  const std::shared_ptr<const Skeleton> skp = reach_skeleton();
  const Skeleton& sk = *skp;
  const Performance perf =
      noise_seed ? draw_performance(*noise_seed, settings.noise_scale) : Performance{};
  const BodyState start = standing_state();
  const BodyState pick = posture(sk, settings, c[0], c[1], perf);
  const BodyState put = posture(sk, settings, c[2], c[3], perf);
  const Grip g0 = grip(settings, c[0], c[1]), g1 = grip(settings, c[2], c[3]);

  const CarryArms arms = carry_arms(sk, start, pick, g0, perf);

  // One timeline for every clip (carry.hpp): the pick and the put are at the same frames.
  const int move1 = settings.move_frames, move2 = settings.move_frames;
  const int hold = settings.hold_frames;
  const int grip_end = move1 + hold;
  const int put_at = grip_end + move2;
  const int frames = put_at + hold + 1;

  CarryMotion out;
  out.pick_frame = move1 + hold / 2;
  out.put_frame = put_at;
  out.motion = Motion::rest(skp, frames, settings.frame_time);
  Motion& m = out.motion;
  for (int f = 0; f < frames; ++f) {
    Vec3* t = &m.translation(f, 0);
    Quat* r = &m.rotation(f, 0);
    if (f <= move1) {  // approach: arms blended from hanging to the grip
      approach_pose(sk, start, pick, arms, perf, static_cast<double>(f) / move1, t, r);
      continue;
    }
    BodyState b = pick;
    Grip g = g0;
    if (f > grip_end && f <= put_at) {  // transport: the object's centre from pick to put
      double s = 0;
      b = transport_body(pick, put, perf, static_cast<double>(f - grip_end) / move2, s);
      g = grip(settings, c[0] + s * (c[2] - c[0]), c[1] + s * (c[3] - c[1]));
    } else if (f > put_at) {
      b = put;
      g = g1;
    }
    build_body(sk, b, t, r);
    solve_arms(sk, g.left, g.right, perf.swivel, t, r);
  }
  return out;
}

Eigen::MatrixXd carry_layout(const CarrySettings& settings) {
  settings.validate();
  const int n = settings.samples;
  Eigen::MatrixXd unit(n, 4);
  const int fixed = std::min(n, 16);
  // Fewer than 16 clips: the corners in an order whose every prefix of 6 or more spans the box
  // (the origin, the four unit corners, the far corner, then the rest), so no axis keeps one value
  // and every leave-one-out fold has a full-rank trend; 16 or more: binary order.
  static constexpr int kSpanning[16] = {0, 1, 2, 4, 8, 15, 3, 12, 5, 10, 6, 9, 7, 11, 13, 14};
  for (int i = 0; i < fixed; ++i) {
    const int corner = n < 16 ? kSpanning[i] : i;
    for (int d = 0; d < 4; ++d) unit(i, d) = (corner >> d) & 1;
  }
  SplitMix64 rng{settings.seed};
  for (int i = fixed; i < n; ++i) {
    double best = -1;
    Eigen::Vector4d pick(0.5, 0.5, 0.5, 0.5);
    for (int k = 0; k < 30 * n; ++k) {
      Eigen::Vector4d q(rng.uniform(), rng.uniform(), rng.uniform(), rng.uniform());
      double nearest = INFINITY;
      for (int j = 0; j < i; ++j) nearest = std::min(nearest, (unit.row(j).transpose() - q).norm());
      if (nearest > best) best = nearest, pick = q;
    }
    unit.row(i) = pick.transpose();
  }
  Eigen::MatrixXd c(n, 4);
  for (int i = 0; i < n; ++i) {
    c(i, 0) = settings.turn_min + unit(i, 0) * (settings.turn_max - settings.turn_min);
    c(i, 1) = settings.height_min + unit(i, 1) * (settings.height_max - settings.height_min);
    c(i, 2) = settings.turn_min + unit(i, 2) * (settings.turn_max - settings.turn_min);
    c(i, 3) = settings.height_min + unit(i, 3) * (settings.height_max - settings.height_min);
    for (int d = 0; d < 4; ++d) {  // the manifest's 6 decimals
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.6f", c(i, d));
      c(i, d) = std::strtod(buf, nullptr);
    }
  }
  return c;
}

CarryFamily write_carry_family(const std::filesystem::path& dir, const CarrySettings& settings) {
  settings.validate();
  CarryFamily family;
  family.controls = carry_layout(settings);
  Manifest m;
  m.length_unit = "cm";  // glTF outputs of the model in metres without --scale
  m.path = dir / (settings.name + ".toml");
  m.name = settings.name;
  m.mode = Mode::PerPose;
  m.axes = {"pick_turn", "pick_height", "put_turn", "put_height"};
  m.units = {"deg", "cm", "deg", "cm"};
  m.extractor.kind = ExtractorKind::Explicit;
  // Every clip has one timeline: DTW may leave the diagonal for one step at a time only (the
  // samples' picks stay nearer one aligned frame: RMS pick error of the hands at the samples' own
  // controls 7.9 cm with max_run = 1, 17.0 with 2, 20.2 with the default 3; seed 1, 40 clips).
  // With keyframes (the pick and put frames of every clip mapped onto the reference's) DTW keeps
  // its default max_run.
  if (!settings.keyframes) m.alignment.max_run = 1;
  // The per-pose model chooses its pose trend (two-step or constant) with p by the leave-one-out
  // of its constraint, the poses at the keyframes (docs/method.md "The pose trend").
  if (settings.keyframes) m.variogram.pose_trend = "auto";
  const int width = settings.samples > 100 ? 3 : 2;
  for (int i = 0; i < settings.samples; ++i) {
    char name[64];
    std::snprintf(name, sizeof name, "%s_%0*d", settings.name.c_str(), width, i);
    const Eigen::Vector4d c = family.controls.row(i).transpose();
    const auto seed = settings.noise
                          ? std::optional<std::uint64_t>(reach_clip_seed(settings.seed, i))
                          : std::nullopt;
    const CarryMotion cm = carry_motion(settings, c, seed);
    ManifestClip clip;
    clip.name = name;
    clip.file = dir / (std::string(name) + ".bvh");
    clip.control = std::vector<double>{c[0], c[1], c[2], c[3]};
    if (settings.keyframes) clip.keyframes = {cm.pick_frame, cm.put_frame};
    save_bvh(cm.motion, clip.file);
    m.clips.push_back(clip);
    family.names.push_back(name);
    family.pick_frames.push_back(cm.pick_frame);
    family.put_frames.push_back(cm.put_frame);
  }
  char comment[320];
  std::snprintf(comment, sizeof comment,
                "Procedural carrying family (gmi generate carry): both hands pick an object of "
                "width %.0f cm up at\n(pick_turn, pick_height) and put it down at (put_turn, "
                "put_height), %.1f cm from the start root's axis;\nturns in [%.0f, %.0f] deg, "
                "heights in [%.0f, %.0f] cm; seed = %llu, noise = %s, noise_scale = %g",
                settings.width, settings.radius, settings.turn_min, settings.turn_max,
                settings.height_min, settings.height_max,
                static_cast<unsigned long long>(settings.seed), settings.noise ? "true" : "false",
                settings.noise_scale);
  write_manifest(m, comment);
  family.manifest = m.path;
  return family;
}

}  // namespace gmi::gen
