#pragma once
// Internal to gmi::gen: the noise of one performance. Every random number of a clip is drawn from
// one seeded gen::SplitMix64 stream in a fixed order (draw_performance), so a clip depends only on
// its noise seed: a static variation of the final posture, timing, and a smooth wobble per channel.

#include <array>
#include <cmath>
#include <cstdint>

#include "body.hpp"
#include "gmi/gen/random.hpp"

namespace gmi::gen::detail {

struct Wobble {
  double amplitude = 0, f1 = 1, f2 = 2, p1 = 0, p2 = 0;
  double operator()(double u) const {
    if (amplitude == 0 || u <= 0 || u >= 1) return 0;
    return amplitude * std::sin(pi * u) *
           (std::sin(2 * pi * f1 * u + p1) + 0.5 * std::sin(2 * pi * f2 * u + p2)) / 1.5;
  }
};
// (A wobble of move progress u: zero for u <= 0 and u >= 1, smooth in between.)
// A wobble of this amplitude with seeded frequencies (f1 in [0.5, 1.5), f2 in [1.5, 3)) and phases.
Wobble make_wobble(SplitMix64& rng, double amplitude);

enum WobbleChannel {
  kWPelvisYaw,
  kWPelvisPitch,
  kWPelvisRoll,
  kWHipsX,
  kWHipsY,
  kWHipsZ,
  kWSpineYaw,
  kWSpinePitch,
  kWSpineRoll,
  kWNeckYaw,
  kWNeckPitch,
  kWClav,
  kWLeftDown,
  kWLeftForward,
  kWLeftElbow,
  kWArmX,
  kWArmY,
  kWArmZ,
  kWElbow,
  kWHandX,
  kWHandZ,
  kWobbleCount
};

// All random numbers of one performance, drawn in a fixed order.
struct Performance {
  // Static variation of the final posture.
  double chest_yaw = 0;     // rad
  double pelvis_share = 0;  // added to the pelvis share of the twist
  double spine_bend = 0;    // rad
  double hips_drop = 0;     // cm
  double tiptoe = 0;        // rad
  double clavicle = 0;      // rad
  double swivel = 0;        // rad, elbow swivel about the shoulder-wrist line
  double head_yaw = 0, head_pitch = 0;
  double left_arm = 0;
  // Timing.
  int move_frames = 0, hold_frames = 0;  // added frames
  double body_exponent = 1, arm_exponent = 1;
  std::array<Wobble, kWobbleCount> wobble{};
};

// The performance of noise seed `seed`, every amplitude multiplied by `scale` (>= 0; 0 gives the
// values of Performance{}, the noise-free performance).
Performance draw_performance(std::uint64_t seed, double scale);

}  // namespace gmi::gen::detail
