#include "gmi/align/foot_lock.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace gmi::align {

namespace {

double smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3 - 2 * x);
}

// A unit vector perpendicular to v.
Vec3 any_perpendicular(const Vec3& v) {
  Vec3 a = std::abs(v.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  return v.cross(a).normalized();
}

}  // namespace

int lock_feet(Motion& motion, const std::vector<int>& feet, const FootLockSettings& settings) {
  const Skeleton& sk = *motion.skeleton;
  const int J = sk.size();
  const Vec3 up = up_vector(sk.up());
  const int F = motion.frames;
  int locked = 0;
  std::vector<Vec3> gp(J);
  std::vector<Quat> gr(J);
  for (int foot : feet) {
    if (foot < 0 || foot >= J) continue;
    const int knee = sk.parent(foot);
    const int hip = knee >= 0 ? sk.parent(knee) : -1;
    if (hip < 0) continue;
    const int above = sk.parent(hip);
    const auto runs = detect_contacts(motion, foot, settings.contacts);
    if (runs.empty()) continue;
    // Per frame: the lock weight and the floor target (the strongest run's).
    std::vector<double> weight(F, 0.0);
    std::vector<Vec3> target(F, Vec3::Zero());
    const Eigen::MatrixXd P = joint_positions(motion);
    const int k = std::max(0, settings.blend_frames);
    for (const ContactRun& r : runs) {
      Vec3 mean = Vec3::Zero();
      for (int f = r.start; f < r.end; ++f) mean += P.block<1, 3>(f, 3 * foot).transpose();
      mean /= r.length();
      mean -= mean.dot(up) * up;
      for (int f = std::max(0, r.start - k); f < std::min(F, r.end + k); ++f) {
        double w = 1;
        if (f < r.start) w = smoothstep(double(f - (r.start - k - 1)) / (k + 1));
        if (f >= r.end) w = smoothstep(double(r.end + k - f) / (k + 1));
        if (w > weight[f]) weight[f] = w, target[f] = mean;
      }
      ++locked;
    }
    for (int f = 0; f < F; ++f) {
      if (weight[f] <= 0) continue;
      const std::size_t o = static_cast<std::size_t>(f) * J;
      Vec3* lt = &motion.translations[o];
      Quat* lr = &motion.rotations[o];
      forward_kinematics(sk, lt, lr, gp.data(), gr.data());
      const Vec3 H = gp[hip], K = gp[knee], A = gp[foot];
      // The wanted foot position: its floor position pulled to the target, its height kept.
      const Vec3 A_floor = A - A.dot(up) * up;
      const Vec3 goal = A + weight[f] * (target[f] - A_floor);
      const double l1 = (K - H).norm(), l2 = (A - K).norm();
      if (l1 <= 0 || l2 <= 0) continue;
      const double lo = std::abs(l1 - l2) + 1e-6, hi = l1 + l2 - 1e-6;
      const double d = std::clamp((goal - H).norm(), lo, hi);
      // 1. Bend the knee in the leg's plane so that the hip-foot distance is d.
      const Vec3 u = (H - K) / l1, v = (A - K) / l2;
      const double cur = std::acos(std::clamp(u.dot(v), -1.0, 1.0));
      const double want =
          std::acos(std::clamp((l1 * l1 + l2 * l2 - d * d) / (2 * l1 * l2), -1.0, 1.0));
      Vec3 n = u.cross(v);
      n = n.norm() > 1e-9 ? n.normalized() : any_perpendicular(u);
      const Quat bend(Eigen::AngleAxisd(want - cur, n));
      const Vec3 A1 = K + bend * (A - K);
      // 2. Swing the leg about the hip onto the goal.
      const Quat swing = Quat::FromTwoVectors(A1 - H, goal - H);
      const Quat hip_g = (swing * gr[hip]).normalized();
      const Quat knee_g = (swing * bend * gr[knee]).normalized();
      const Quat parent_g = above >= 0 ? gr[above] : Quat::Identity();
      lr[hip] = (parent_g.conjugate() * hip_g).normalized();
      lr[knee] = (hip_g.conjugate() * knee_g).normalized();
      lr[foot] = (knee_g.conjugate() * gr[foot]).normalized();
    }
  }
  return locked;
}

}  // namespace gmi::align
