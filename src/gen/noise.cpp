// The noise of one performance (noise.hpp).

#include "noise.hpp"

namespace gmi::gen::detail {

Wobble make_wobble(SplitMix64& rng, double amplitude) {
  Wobble w;
  w.amplitude = amplitude;
  w.f1 = 0.5 + rng.uniform();
  w.f2 = 1.5 + 1.5 * rng.uniform();
  w.p1 = 2 * pi * rng.uniform();
  w.p2 = 2 * pi * rng.uniform();
  return w;
}

Performance draw_performance(std::uint64_t seed, double scale) {
  SplitMix64 rng{seed};
  Performance p;
  p.chest_yaw = scale * 4 * kDeg * rng.symmetric();
  p.pelvis_share = scale * 0.05 * rng.symmetric();
  p.spine_bend = scale * 4 * kDeg * rng.symmetric();
  p.hips_drop = scale * 1.5 * rng.symmetric();
  p.tiptoe = scale * 3 * kDeg * rng.symmetric();
  p.clavicle = scale * 3 * kDeg * rng.symmetric();
  p.swivel = scale * 10 * kDeg * rng.symmetric();
  p.head_yaw = scale * 5 * kDeg * rng.symmetric();
  p.head_pitch = scale * 5 * kDeg * rng.symmetric();
  p.left_arm = scale * 6 * kDeg * rng.symmetric();
  p.move_frames = static_cast<int>(std::lround(scale * 3 * rng.symmetric()));
  p.hold_frames = static_cast<int>(std::lround(scale * 2 * rng.symmetric()));
  p.body_exponent = 1 + scale * 0.1 * rng.symmetric();
  p.arm_exponent = 1 + scale * 0.1 * rng.symmetric();
  p.body_exponent = std::clamp(p.body_exponent, 0.6, 1.6);
  p.arm_exponent = std::clamp(p.arm_exponent, 0.6, 1.6);
  const double amp[kWobbleCount] = {
      1.5 * kDeg, 1.0 * kDeg, 1.0 * kDeg, 0.5,        0.4,        0.5,  // pelvis, hips (cm)
      2.0 * kDeg, 2.0 * kDeg, 1.5 * kDeg, 3.0 * kDeg, 3.0 * kDeg,       // spine, neck
      2.0 * kDeg, 4.0 * kDeg, 4.0 * kDeg, 4.0 * kDeg,                   // clavicle, left arm
      3.0 * kDeg, 3.0 * kDeg, 3.0 * kDeg, 3.0 * kDeg, 4.0 * kDeg, 4.0 * kDeg};  // right arm
  for (int i = 0; i < kWobbleCount; ++i) p.wobble[i] = make_wobble(rng, scale * amp[i]);
  return p;
}

}  // namespace gmi::gen::detail
