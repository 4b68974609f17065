#include "gmi/metrics/foot_sliding.hpp"

#include <cmath>

#include "gmi/align/contacts.hpp"

namespace gmi {

namespace {

// Calls run(start, end) for every run [start, end) of set flags at least min_frames long that
// overlaps one of the windows (every run when windows = nullptr).
template <class Run>
void for_runs(const std::vector<char>& flag, int min_frames,
              const std::vector<std::pair<int, int>>* windows, Run run) {
  const int F = static_cast<int>(flag.size());
  for (int f = 0; f < F;) {
    if (!flag[f]) {
      ++f;
      continue;
    }
    int e = f;
    while (e < F && flag[e]) ++e;
    bool counted = !windows;
    if (windows)
      for (const auto& [a, b] : *windows) counted = counted || (f < b && a < e);
    if (e - f >= min_frames && counted) run(f, e);
    f = e;
  }
}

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
  const double scale = align::body_scale(*motion.skeleton);
  const double max_height = settings.height.value_or(8.0 * scale);
  const double max_speed = settings.speed.value_or(30.0 * scale);
  auto pos = [&](int f, int j) { return Vec3(p.block<1, 3>(f, 3 * j).transpose()); };
  auto horizontal = [&](const Vec3& v) { return Vec3(v - v.dot(up) * up); };
  auto step = [&](int g, int j) { return horizontal(pos(g, j) - pos(g - 1, j)).norm(); };
  auto contact_flags = [&](int j) {
    double lowest = INFINITY;
    for (int f = 0; f < F; ++f) lowest = std::min(lowest, pos(f, j).dot(up));
    std::vector<char> contact(F, 0);
    for (int f = 0; f < F; ++f) {
      const int a = std::max(0, f - 1), b = std::min(F - 1, f + 1);
      const double speed = horizontal(pos(b, j) - pos(a, j)).norm() / ((b - a) * dt);
      contact[f] = pos(f, j).dot(up) <= lowest + max_height && speed < max_speed;
    }
    return contact;
  };
  for (int j : feet) {
    const std::vector<char> contact = contact_flags(j);
    for_runs(contact, settings.min_frames, windows, [&](int f, int e) {
      for (int g = f + 1; g < e; ++g) out.travel += step(g, j);
      ++out.contacts;
    });
    const int toe = align::toe_of(*motion.skeleton, j);
    const std::vector<char> toe_contact = toe >= 0 ? contact_flags(toe) : std::vector<char>(F, 0);
    std::vector<char> planted(F);
    for (int f = 0; f < F; ++f) planted[f] = contact[f] || toe_contact[f];
    for_runs(planted, settings.min_frames, windows, [&](int f, int e) {
      for (int g = f + 1; g < e; ++g) out.planted_travel += step(g, toe_contact[g] ? toe : j);
      ++out.planted_contacts;
    });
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
