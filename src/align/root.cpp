#include "gmi/align/root.hpp"

#include <cassert>
#include <cmath>
#include <numbers>

#include "gmi/core/error.hpp"
#include "internal.hpp"

namespace gmi::align {
namespace {

using detail::floor_of;
using detail::from_floor;
using detail::height_of;

constexpr double kPi = std::numbers::pi;

double wrap_angle(double a) {
  a = std::remainder(a, 2 * kPi);  // in [-pi, pi]
  if (a <= -kPi) a += 2 * kPi;
  return a;
}

Quat yaw(double angle, const Vec3& up) {
  return Quat(Eigen::AngleAxisd(angle, up));
}

// Ancestors of `joint` from the ROOT down to the joint itself.
std::vector<int> chain_to(const Skeleton& skeleton, int joint) {
  std::vector<int> chain;
  for (int j = joint; j >= 0; j = skeleton.parent(j)) chain.push_back(j);
  return {chain.rbegin(), chain.rend()};
}

RootTransform chain_transform(const Motion& m, int frame, const std::vector<int>& chain) {
  RootTransform g;
  for (int j : chain) {
    g.position = g.position + g.rotation * m.translation(frame, j);
    g.rotation = (g.rotation * m.rotation(frame, j)).normalized();
  }
  return g;
}

void check_joint(const Motion& m, int joint, const char* what) {
  if (!m.skeleton || joint < 0 || joint >= m.joints())
    fail(what, "joint index " + std::to_string(joint) + " out of range (skeleton has " +
                   std::to_string(m.joints()) + " joints)");
}

}  // namespace

std::vector<int> body_joints(const Skeleton& skeleton, int body_root) {
  // Hierarchy order puts every parent before its children: one pass marks the subtree.
  std::vector<char> in(static_cast<std::size_t>(skeleton.size()), 0);
  std::vector<int> out;
  for (int j = 0; j < skeleton.size(); ++j) {
    const int p = skeleton.parent(j);
    if (j == body_root || (p >= 0 && in[static_cast<std::size_t>(p)])) {
      in[static_cast<std::size_t>(j)] = 1;
      out.push_back(j);
    }
  }
  return out;
}

int body_root(const Motion& motion, double tolerance) {
  const int J = motion.joints();
  for (int j = 0; j < J; ++j) {
    const Vec3 t0 = motion.translation(0, j);
    const Quat q0 = motion.rotation(0, j);
    for (int f = 1; f < motion.frames; ++f) {
      if ((motion.translation(f, j) - t0).cwiseAbs().maxCoeff() > tolerance) return j;
      const Quat& q = motion.rotation(f, j);
      const double d = std::min((q.coeffs() - q0.coeffs()).cwiseAbs().maxCoeff(),
                                (q.coeffs() + q0.coeffs()).cwiseAbs().maxCoeff());
      if (d > tolerance) return j;
    }
  }
  return 0;
}

std::vector<RootTransform> global_transforms(const Motion& motion, int joint) {
  check_joint(motion, joint, "global_transforms");
  const std::vector<int> chain = chain_to(*motion.skeleton, joint);
  std::vector<RootTransform> out(static_cast<std::size_t>(motion.frames));
  for (int f = 0; f < motion.frames; ++f) out[f] = chain_transform(motion, f, chain);
  return out;
}

double heading_of(const Quat& q, const Vec3& up) {
  const double s = q.vec().dot(up);
  const double c = q.w();
  if (s * s + c * c < 1e-20) return 0.0;  // upside down: the twist is undefined
  return wrap_angle(2.0 * std::atan2(s, c));
}

Quat tilt_of(const Quat& q, const Vec3& up) {
  return (yaw(-heading_of(q, up), up) * q).normalized();
}

Eigen::MatrixX4d root_states(const Motion& motion, int joint) {
  const UpAxis upa = motion.skeleton->up();
  const Vec3 up = up_vector(upa);
  const auto g = global_transforms(motion, joint);
  Eigen::MatrixX4d s(motion.frames, 4);
  double prev = 0;
  for (int f = 0; f < motion.frames; ++f) {
    const Eigen::Vector2d fl = floor_of(g[f].position, upa);
    const double h = heading_of(g[f].rotation, up);
    const double unwrapped = f == 0 ? h : prev + wrap_angle(h - prev);
    s.row(f) << fl.x(), fl.y(), height_of(g[f].position, upa), unwrapped;
    prev = unwrapped;
  }
  return s;
}

Eigen::MatrixX4d root_states(const Motion& motion) {
  return root_states(motion, body_root(motion));
}

RootState root_state(const Eigen::MatrixX4d& states, int frame) {
  assert(frame >= 0 && frame < states.rows());
  RootState r;
  r.floor = Eigen::Vector2d(states(frame, 0), states(frame, 1));
  r.height = states(frame, 2);
  r.heading = states(frame, 3);
  return r;
}

std::vector<Quat> root_tilts(const Motion& motion, int joint) {
  const Vec3 up = up_vector(motion.skeleton->up());
  const auto g = global_transforms(motion, joint);
  std::vector<Quat> out(g.size());
  for (std::size_t f = 0; f < g.size(); ++f) out[f] = tilt_of(g[f].rotation, up);
  return out;
}

std::vector<Quat> root_tilts(const Motion& motion) {
  return root_tilts(motion, body_root(motion));
}

void set_root_state(Motion& motion, int frame, int joint, const RootState& state,
                    const Quat& tilt) {
  check_joint(motion, joint, "set_root_state");
  assert(frame >= 0 && frame < motion.frames);
  const UpAxis upa = motion.skeleton->up();
  const Vec3 up = up_vector(upa);
  const Vec3 p = from_floor(state.floor, state.height, upa);
  const Quat r = (yaw(state.heading, up) * tilt).normalized();
  RootTransform parent;
  const int pj = motion.skeleton->parent(joint);
  if (pj >= 0) parent = chain_transform(motion, frame, chain_to(*motion.skeleton, pj));
  const Quat inv = parent.rotation.conjugate();
  motion.translation(frame, joint) = inv * (p - parent.position);
  motion.rotation(frame, joint) = (inv * r).normalized();
}

FloorPlacement placement_at(const Motion& motion, int joint, int frame) {
  check_joint(motion, joint, "placement_at");
  if (frame < 0 || frame >= motion.frames)
    fail("placement_at", "frame " + std::to_string(frame) + " out of range (clip has " +
                             std::to_string(motion.frames) + " frames)");
  const UpAxis upa = motion.skeleton->up();
  const RootTransform g = chain_transform(motion, frame, chain_to(*motion.skeleton, joint));
  FloorPlacement p;
  p.floor = floor_of(g.position, upa);
  p.heading = heading_of(g.rotation, up_vector(upa));
  return p;
}

Motion apply_placement(const Motion& motion, const FloorPlacement& placement, int joint) {
  Motion out = motion;
  if (out.joints() == 0) return out;
  check_joint(motion, joint, "apply_placement");
  const Skeleton& sk = *motion.skeleton;
  const UpAxis upa = sk.up();
  const Quat r = yaw(placement.heading, up_vector(upa));
  const Vec3 t = from_floor(placement.floor, 0.0, upa);
  // The joints that stay: the ancestors of `joint`. The ones that move: every joint that is not
  // one of them but whose parent is (or that has no parent); their subtrees follow.
  const int J = out.joints();
  std::vector<char> above(static_cast<std::size_t>(J), 0);
  for (int a = sk.parent(joint); a >= 0; a = sk.parent(a)) above[static_cast<std::size_t>(a)] = 1;
  for (int j = 0; j < J; ++j) {
    if (above[static_cast<std::size_t>(j)]) continue;
    const int p = sk.parent(j);
    if (p >= 0 && !above[static_cast<std::size_t>(p)]) continue;
    if (p < 0) {
      for (int f = 0; f < out.frames; ++f) {
        out.translation(f, j) = r * motion.translation(f, j) + t;
        out.rotation(f, j) = (r * motion.rotation(f, j)).normalized();
      }
      continue;
    }
    const std::vector<int> chain = chain_to(sk, p);
    for (int f = 0; f < out.frames; ++f) {
      const RootTransform g = chain_transform(motion, f, chain);
      const Vec3 gp = g.position + g.rotation * motion.translation(f, j);
      const Quat gr = (g.rotation * motion.rotation(f, j)).normalized();
      const Quat inv = g.rotation.conjugate();
      out.translation(f, j) = inv * (r * gp + t - g.position);
      out.rotation(f, j) = (inv * (r * gr)).normalized();
    }
  }
  return out;
}

Motion canonicalize(const Motion& motion, int joint) {
  if (motion.frames == 0) return motion;
  const UpAxis upa = motion.skeleton->up();
  const FloorPlacement p0 = placement_at(motion, joint, 0);
  // Inverse of x -> yaw(h) x + T is x -> yaw(-h) x - yaw(-h) T.
  const Quat inv = yaw(-p0.heading, up_vector(upa));
  FloorPlacement undo;
  undo.heading = -p0.heading;
  undo.floor = floor_of(-(inv * from_floor(p0.floor, 0.0, upa)), upa);
  return apply_placement(motion, undo, joint);
}

Motion canonicalize(const Motion& motion) {
  if (motion.frames == 0) return motion;
  return canonicalize(motion, body_root(motion));
}

}  // namespace gmi::align
