#include "gmi/align/pose_distance.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "gmi/align/root.hpp"
#include "gmi/core/error.hpp"

namespace gmi::align {

void PoseDistanceSettings::validate(int joints, const std::string& where) const {
  if (window < 1 || window % 2 == 0)
    fail(where, "window = " + std::to_string(window) + " frames is invalid",
         "use an odd number of frames >= 1 (default 5)");
  if (!joint_weights.empty()) {
    if (static_cast<int>(joint_weights.size()) != joints)
      fail(where, "joint_weights has " + std::to_string(joint_weights.size()) +
                      " entries, expected " + std::to_string(joints) + " (one per joint)");
    double total = 0;
    for (std::size_t j = 0; j < joint_weights.size(); ++j) {
      const double w = joint_weights[j];
      if (!(w >= 0) || !std::isfinite(w))
        fail(where,
             "joint_weights[" + std::to_string(j) + "] = " + std::to_string(w) + " is invalid",
             "weights must be finite and >= 0");
      total += w;
    }
    if (total <= 0)
      fail(where, "joint_weights are all zero", "give at least one joint a weight > 0");
  }
}

PoseFeatures::PoseFeatures(const Motion& motion, const PoseDistanceSettings& settings,
                           const std::string& name) {
  if (!motion.skeleton || motion.joints() == 0) fail(name, "clip has no skeleton");
  settings.validate(motion.joints(), name + ": pose distance");
  if (motion.frames < settings.window)
    fail(name,
         "clip too short for the pose-distance window: " + std::to_string(motion.frames) +
             " frames, window " + std::to_string(settings.window) + " frames",
         "use a longer clip or a smaller window");
  frames_ = motion.frames;
  joints_ = motion.joints();
  window_ = settings.window;
  up_ = motion.skeleton->up();

  // Default weights: 1 for the body root and its descendants, 0 for the joints above it (a static
  // ROOT such as Bandai's joint_Root stays at the file origin while the body walks away: it would
  // measure where the clips were captured, not their poses). Normalised to sum 1 over the window's
  // joints x window points.
  if (!settings.joint_weights.empty()) {
    weights_ = settings.joint_weights;
  } else {
    weights_.assign(static_cast<std::size_t>(joints_), 0.0);
    const int root = body_root(motion);
    for (int j = 0; j < joints_; ++j) {
      int k = j;
      while (k > root) k = motion.skeleton->parent(k);
      if (k == root) weights_[j] = 1.0;
    }
  }
  double total = 0;
  for (double w : weights_) total += w;
  for (double& w : weights_) w /= total * window_;

  // Positions in (e1, e2, up) coordinates with e1 x e2 = up.
  const Eigen::MatrixXd p = joint_positions(motion);  // frames x 3J
  positions_.resize(static_cast<std::size_t>(frames_) * joints_ * 3);
  for (int f = 0; f < frames_; ++f)
    for (int j = 0; j < joints_; ++j) {
      const double x = p(f, 3 * j), y = p(f, 3 * j + 1), z = p(f, 3 * j + 2);
      double* q = &positions_[(static_cast<std::size_t>(f) * joints_ + j) * 3];
      if (up_ == UpAxis::Y) {
        q[0] = z, q[1] = x, q[2] = y;
      } else {
        q[0] = x, q[1] = y, q[2] = z;
      }
    }

  std::vector<double> fsq(frames_, 0.0), fe1(frames_, 0.0), fe2(frames_, 0.0);
  for (int f = 0; f < frames_; ++f)
    for (int j = 0; j < joints_; ++j) {
      const double* q = &positions_[(static_cast<std::size_t>(f) * joints_ + j) * 3];
      const double w = weights_[j];
      fsq[f] += w * (q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
      fe1[f] += w * q[0];
      fe2[f] += w * q[1];
    }
  sum_sq_.assign(frames_, 0.0);
  sum_e1_.assign(frames_, 0.0);
  sum_e2_.assign(frames_, 0.0);
  for (int f = 0; f < frames_; ++f)
    for (int k = 0; k < window_; ++k) {
      const int g = window_frame(f, k);
      sum_sq_[f] += fsq[g];
      sum_e1_[f] += fe1[g];
      sum_e2_[f] += fe2[g];
    }
}

int PoseFeatures::window_frame(int f, int k) const {
  return std::clamp(f - window_ / 2 + k, 0, frames_ - 1);
}

namespace {

// Cross sums of one window pair: C = sum w (a1 b1 + a2 b2), S = sum w (a2 b1 - a1 b2),
// Y = sum w a3 b3.
struct Cross {
  double c = 0, s = 0, y = 0;
};

Cross cross_sums(const PoseFeatures& a, int fa, const PoseFeatures& b, int fb) {
  assert(a.joints() == b.joints() && a.window() == b.window());
  Cross x;
  const int J = a.joints();
  const double* wts = a.weights().data();
  for (int k = 0; k < a.window(); ++k) {
    const double* pa = &a.positions()[static_cast<std::size_t>(a.window_frame(fa, k)) * J * 3];
    const double* pb = &b.positions()[static_cast<std::size_t>(b.window_frame(fb, k)) * J * 3];
    for (int j = 0; j < J; ++j, pa += 3, pb += 3) {
      const double w = wts[j];
      x.c += w * (pa[0] * pb[0] + pa[1] * pb[1]);
      x.s += w * (pa[1] * pb[0] - pa[0] * pb[1]);
      x.y += w * pa[2] * pb[2];
    }
  }
  return x;
}

// Centred cross sums (C', S') and the minimum distance for given raw cross sums.
double closed_form(const PoseFeatures& a, int fa, const PoseFeatures& b, int fb, const Cross& x,
                   double* cc = nullptr, double* sc = nullptr) {
  const double a1 = a.window_sum_e1()[fa], a2 = a.window_sum_e2()[fa];
  const double b1 = b.window_sum_e1()[fb], b2 = b.window_sum_e2()[fb];
  const double c = x.c - (a1 * b1 + a2 * b2);
  const double s = x.s - (a2 * b1 - a1 * b2);
  if (cc) *cc = c;
  if (sc) *sc = s;
  const double d = a.window_sum_sq()[fa] + b.window_sum_sq()[fb] - 2.0 * x.y - (a1 * a1 + a2 * a2) -
                   (b1 * b1 + b2 * b2) - 2.0 * std::sqrt(c * c + s * s);
  return std::max(d, 0.0);  // rounding can leave about -1e-12 for identical windows
}

void check_pair(const PoseFeatures& a, const PoseFeatures& b) {
  if (a.joints() != b.joints() || a.window() != b.window() || a.up() != b.up() ||
      a.weights() != b.weights())
    fail("pose distance",
         "features of different skeletons or settings: " + std::to_string(a.joints()) + " vs " +
             std::to_string(b.joints()) + " joints, window " + std::to_string(a.window()) + " vs " +
             std::to_string(b.window()) +
             (a.weights() != b.weights() ? ", different joint weights" : ""),
         "clips whose body roots differ need explicit joint_weights");
}

}  // namespace

double pose_distance(const PoseFeatures& a, int fa, const PoseFeatures& b, int fb) {
  assert(fa >= 0 && fa < a.frames() && fb >= 0 && fb < b.frames());
  check_pair(a, b);
  return closed_form(a, fa, b, fb, cross_sums(a, fa, b, fb));
}

FloorFit FloorFit::compute(const PoseFeatures& a, int fa, const PoseFeatures& b, int fb) {
  check_pair(a, b);
  double c = 0, s = 0;
  FloorFit fit;
  fit.distance = closed_form(a, fa, b, fb, cross_sums(a, fa, b, fb), &c, &s);
  fit.heading = std::atan2(s, c);
  const double co = std::cos(fit.heading), si = std::sin(fit.heading);
  const double a1 = a.window_sum_e1()[fa], a2 = a.window_sum_e2()[fa];
  const double b1 = b.window_sum_e1()[fb], b2 = b.window_sum_e2()[fb];
  // t = centroid(a) - R centroid(b), in (e1, e2).
  const double t1 = a1 - (co * b1 - si * b2);
  const double t2 = a2 - (si * b1 + co * b2);
  // (e1, e2) = (z, x) for Y-up, (x, y) for Z-up.
  fit.floor = a.up() == UpAxis::Y ? Eigen::Vector2d(t2, t1) : Eigen::Vector2d(t1, t2);
  return fit;
}

Eigen::MatrixXd pose_distance_matrix(const PoseFeatures& a, const PoseFeatures& b) {
  check_pair(a, b);
  const int Ta = a.frames(), Tb = b.frames(), J = a.joints(), W = a.window();
  // Per-frame cross sums of all frame pairs as three matrix products, then window sums along
  // (clamped) diagonals: O(Ta Tb J) in GEMMs plus O(Ta Tb W) additions.
  Eigen::MatrixXd A12(Ta, 2 * J), A21(Ta, 2 * J), A3(Ta, J), B12(Tb, 2 * J), B3(Tb, J);
  for (int f = 0; f < Ta; ++f)
    for (int j = 0; j < J; ++j) {
      const double* p = &a.positions()[(static_cast<std::size_t>(f) * J + j) * 3];
      const double w = a.weights()[j];
      A12(f, 2 * j) = w * p[0];
      A12(f, 2 * j + 1) = w * p[1];
      A21(f, 2 * j) = w * p[1];       // pairs with b1
      A21(f, 2 * j + 1) = -w * p[0];  // pairs with b2
      A3(f, j) = w * p[2];
    }
  for (int f = 0; f < Tb; ++f)
    for (int j = 0; j < J; ++j) {
      const double* p = &b.positions()[(static_cast<std::size_t>(f) * J + j) * 3];
      B12(f, 2 * j) = p[0];
      B12(f, 2 * j + 1) = p[1];
      B3(f, j) = p[2];
    }
  // Transposed products (Tb x Ta, column-major): for a fixed frame of a, the cross sums with every
  // frame of b are one contiguous column.
  const Eigen::MatrixXd Ct = B12 * A12.transpose();
  const Eigen::MatrixXd St = B12 * A21.transpose();
  const Eigen::MatrixXd Yt = B3 * A3.transpose();

  Eigen::MatrixXd D(Ta, Tb);
  std::vector<double> xc(Tb), xs(Tb), xy(Tb);
  std::vector<int> wb(static_cast<std::size_t>(Tb) * W);
  for (int j = 0; j < Tb; ++j)
    for (int k = 0; k < W; ++k) wb[static_cast<std::size_t>(k) * Tb + j] = b.window_frame(j, k);
  for (int i = 0; i < Ta; ++i) {
    std::fill(xc.begin(), xc.end(), 0.0);
    std::fill(xs.begin(), xs.end(), 0.0);
    std::fill(xy.begin(), xy.end(), 0.0);
    for (int k = 0; k < W; ++k) {
      const int ia = a.window_frame(i, k);
      const double* c = Ct.col(ia).data();
      const double* sn = St.col(ia).data();
      const double* y = Yt.col(ia).data();
      const int* jb = &wb[static_cast<std::size_t>(k) * Tb];
      for (int j = 0; j < Tb; ++j) {
        xc[j] += c[jb[j]];
        xs[j] += sn[jb[j]];
        xy[j] += y[jb[j]];
      }
    }
    for (int j = 0; j < Tb; ++j) {
      Cross x;
      x.c = xc[j];
      x.s = xs[j];
      x.y = xy[j];
      D(i, j) = closed_form(a, i, b, j, x);
    }
  }
  return D;
}

double pose_distance(const Motion& a, int fa, const Motion& b, int fb,
                     const PoseDistanceSettings& settings) {
  const PoseFeatures pa(a, settings, "clip a"), pb(b, settings, "clip b");
  if (fa < 0 || fa >= pa.frames() || fb < 0 || fb >= pb.frames())
    fail("pose distance", "frame out of range: " + std::to_string(fa) + " of " +
                              std::to_string(pa.frames()) + ", " + std::to_string(fb) + " of " +
                              std::to_string(pb.frames()));
  return pose_distance(pa, fa, pb, fb);
}

double mean_frame_distance(const PoseFeatures& a, const PoseFeatures& b) {
  if (a.frames() != b.frames())
    fail("mean pose distance",
         "clips have " + std::to_string(a.frames()) + " and " + std::to_string(b.frames()) +
             " frames",
         "align them to one timeline first");
  double sum = 0;
  for (int t = 0; t < a.frames(); ++t) sum += pose_distance(a, t, b, t);
  return sum / a.frames();
}

}  // namespace gmi::align
