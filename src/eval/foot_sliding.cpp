#include "gmi/eval/foot_sliding.hpp"

#include <cmath>

namespace gmi {

namespace {

// windows = nullptr: every run counts.
FootSliding sliding(const Motion& motion, const std::vector<int>& feet,
                    const FootSlidingSettings& settings,
                    const std::vector<std::pair<int, int>>* windows) {
  FootSliding out;
  const int F = motion.frames;
  if (F < 2) return out;
  const Eigen::MatrixXd p = joint_positions(motion);
  const Vec3 up = up_vector(motion.skeleton->up());
  const double dt = motion.frame_time;
  for (int j : feet) {
    auto pos = [&](int f) { return Vec3(p.block<1, 3>(f, 3 * j).transpose()); };
    auto horizontal = [&](const Vec3& v) { return Vec3(v - v.dot(up) * up); };
    double lowest = INFINITY;
    for (int f = 0; f < F; ++f) lowest = std::min(lowest, pos(f).dot(up));
    std::vector<char> contact(F, 0);
    for (int f = 0; f < F; ++f) {
      const int a = std::max(0, f - 1), b = std::min(F - 1, f + 1);
      const double speed = horizontal(pos(b) - pos(a)).norm() / ((b - a) * dt);
      contact[f] = pos(f).dot(up) <= lowest + settings.height && speed < settings.speed;
    }
    for (int f = 0; f < F;) {
      if (!contact[f]) {
        ++f;
        continue;
      }
      int e = f;
      while (e < F && contact[e]) ++e;
      bool counted = !windows;
      if (windows)
        for (const auto& [a, b] : *windows) counted = counted || (f < b && a < e);
      if (e - f >= settings.min_frames && counted) {
        double travel = 0;
        for (int g = f + 1; g < e; ++g) travel += horizontal(pos(g) - pos(g - 1)).norm();
        out.travel += travel;
        ++out.contacts;
      }
      f = e;
    }
  }
  return out;
}

}  // namespace

FootSliding foot_sliding(const Motion& motion, const std::vector<int>& feet,
                         const FootSlidingSettings& settings) {
  return sliding(motion, feet, settings, nullptr);
}

FootSliding foot_sliding(const Motion& motion, const std::vector<int>& feet,
                         const FootSlidingSettings& settings,
                         const std::vector<std::pair<int, int>>& windows) {
  return sliding(motion, feet, settings, &windows);
}

}  // namespace gmi
