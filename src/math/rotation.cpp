#include "gmi/math/rotation.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <numbers>

#if defined(__x86_64__) && defined(__GLIBC__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#endif

namespace gmi {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDegToRad = kPi / 180.0;
constexpr double kRadToDeg = 180.0 / kPi;

// Axis indices of each order, outermost first.
constexpr std::array<std::array<int, 3>, 6> kAxes = {{
    {0, 1, 2},  // XYZ
    {0, 2, 1},  // XZY
    {1, 0, 2},  // YXZ
    {1, 2, 0},  // YZX
    {2, 0, 1},  // ZXY
    {2, 1, 0},  // ZYX
}};

const std::array<int, 3>& axes_of(EulerOrder order) {
  return kAxes[static_cast<int>(order)];
}

// +1 when (i, j, k) is a cyclic permutation of (0, 1, 2), -1 otherwise.
int parity(const std::array<int, 3>& a) {
  return ((a[1] - a[0] + 3) % 3 == 1) ? 1 : -1;
}

Quat axis_quat(int axis, double angle_rad) {
  const double h = 0.5 * angle_rad;
  Quat q(std::cos(h), 0, 0, 0);
  q.vec()[axis] = std::sin(h);
  return q;
}

// Angle (radians) of a rotation assumed to be about coordinate axis `axis` only.
double angle_about(const Quat& q, int axis) {
  return 2.0 * std::atan2(q.vec()[axis], q.w());
}

// x + 360 k nearest `hint` (degrees).
double wrap_near(double x, double hint) {
  return x + 360.0 * std::round((hint - x) / 360.0);
}

double squared_distance(const Vec3& a, const Vec3& b) {
  return (a - b).squaredNorm();
}

}  // namespace

std::string_view to_string(EulerOrder order) {
  static constexpr std::array<std::string_view, 6> names = {"XYZ", "XZY", "YXZ",
                                                            "YZX", "ZXY", "ZYX"};
  return names[static_cast<int>(order)];
}

std::optional<EulerOrder> parse_euler_order(std::string_view text) {
  for (int i = 0; i < 6; ++i) {
    const auto order = static_cast<EulerOrder>(i);
    if (text == to_string(order)) return order;
  }
  return std::nullopt;
}

int euler_axis(EulerOrder order, int i) {
  return axes_of(order)[i];
}

Quat euler_to_quat(const Vec3& angles_deg, EulerOrder order) {
  const auto& a = axes_of(order);
  Quat q = axis_quat(a[0], angles_deg[0] * kDegToRad) * axis_quat(a[1], angles_deg[1] * kDegToRad) *
           axis_quat(a[2], angles_deg[2] * kDegToRad);
  return q.normalized();
}

Mat3 euler_to_matrix(const Vec3& angles_deg, EulerOrder order) {
  const auto& a = axes_of(order);
  Mat3 m = Eigen::AngleAxisd(angles_deg[0] * kDegToRad, Vec3::Unit(a[0])).toRotationMatrix() *
           Eigen::AngleAxisd(angles_deg[1] * kDegToRad, Vec3::Unit(a[1])).toRotationMatrix() *
           Eigen::AngleAxisd(angles_deg[2] * kDegToRad, Vec3::Unit(a[2])).toRotationMatrix();
  return m;
}

// R = R_i(a) R_j(b) R_k(c) with (i, j, k) the order's axes and s its parity. Then
// R(i,k) = s sin b, R(j,k) = -s sin a cos b, R(k,k) = cos a cos b, R(i,j) = -s cos b sin c,
// R(i,i) = cos b cos c. At gimbal lock (cos b = 0) c is set to 0 and a read from column j:
// R(k,j) = s sin a, R(j,j) = cos a.
Vec3 quat_to_euler(const Quat& q, EulerOrder order) {
  const auto& ax = axes_of(order);
  const int i = ax[0], j = ax[1], k = ax[2];
  const double s = parity(ax);
  const Mat3 r = q.normalized().toRotationMatrix();
  const double cb = std::hypot(r(i, i), r(i, j));
  const double b = std::atan2(s * r(i, k), cb);
  if (cb <= 1e-12) {
    const double a = std::atan2(s * r(k, j), r(j, j));
    return Vec3(a, b, 0.0) * kRadToDeg;
  }
  const double a = std::atan2(-s * r(j, k), r(k, k));
  // c from the residual rotation R_k(c) = (R_i(a) R_j(b))^-1 R rather than from R(i,j), R(i,i):
  // near gimbal lock a is poorly conditioned and this lets c absorb its error, so the triple
  // still reproduces R to rounding.
  const Quat residual = (axis_quat(i, a) * axis_quat(j, b)).conjugate() * q.normalized();
  const double c = angle_about(residual, k);
  return Vec3(a, b, std::remainder(c, 2.0 * kPi)) * kRadToDeg;
}

Vec3 quat_to_euler_near(const Quat& q, EulerOrder order, const Vec3& hint_deg) {
  const auto& ax = axes_of(order);
  const Vec3 e = quat_to_euler(q, order);
  const Mat3 r = q.normalized().toRotationMatrix();
  const double cb = std::hypot(r(ax[0], ax[0]), r(ax[0], ax[1]));
  if (cb < 1e-7) {
    // Gimbal lock: only a +- c is determined. Keep the hint's last angle and solve the first one
    // exactly: R_i(a) = q * (R_j(b) R_k(c))^-1.
    const double b = e[1];
    const double c = hint_deg[2];
    const Quat rest = axis_quat(ax[1], b * kDegToRad) * axis_quat(ax[2], c * kDegToRad);
    const double a = angle_about(q.normalized() * rest.conjugate(), ax[0]) * kRadToDeg;
    return Vec3(wrap_near(a, hint_deg[0]), wrap_near(b, hint_deg[1]), c);
  }
  // The two triples of a rotation: (a, b, c) and (a + 180, 180 - b, c + 180), each angle up to
  // multiples of 360.
  const Vec3 e2(e[0] + 180.0, 180.0 - e[1], e[2] + 180.0);
  Vec3 best;
  double best_d = INFINITY;
  for (const Vec3& cand : {e, e2}) {
    Vec3 w(wrap_near(cand[0], hint_deg[0]), wrap_near(cand[1], hint_deg[1]),
           wrap_near(cand[2], hint_deg[2]));
    const double d = squared_distance(w, hint_deg);
    if (d < best_d) {
      best_d = d;
      best = w;
    }
  }
  return best;
}

Vec3 log_map(const Quat& q_in) {
  Quat q = q_in.normalized();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  const Vec3 v = q.vec();
  const double s = v.norm();
  if (s < 1e-8) {
    // angle / sin(angle/2) -> 2 / w as the angle -> 0 (relative error below 1e-16 here).
    return v * (2.0 / q.w());
  }
  const double angle = 2.0 * std::atan2(s, q.w());
  return v * (angle / s);
}

Vec3 log_map_near(const Quat& q, const Vec3& hint) {
  const Vec3 v = log_map(q);
  const double angle = v.norm();
  Vec3 axis;
  if (angle < 1e-12) {
    // Identity: representatives are 2 pi k n for any unit n; the one along the hint is nearest.
    const double hn = hint.norm();
    if (hn < 1e-12) return v;
    axis = hint / hn;
  } else {
    axis = v / angle;
  }
  // Representatives: axis * (angle + 2 pi k), k integer (k < 0 gives the antipodal branch).
  const double p = hint.dot(axis);
  const double k0 = std::round((p - angle) / (2.0 * kPi));
  Vec3 best = v;
  double best_d = INFINITY;
  for (double k = k0 - 1; k <= k0 + 1; k += 1) {
    const Vec3 cand = axis * (angle + 2.0 * kPi * k);
    const double d = (cand - hint).squaredNorm();
    if (d < best_d) {
      best_d = d;
      best = cand;
    }
  }
  return best;
}

Quat exp_map(const Vec3& v) {
  double angle = v.norm();
  // A finite vector beyond 1e154 overflows the squared norm; its angle is still finite, and so is
  // the rotation (a prediction far outside the samples).
  if (std::isinf(angle) && v.allFinite()) angle = v.stableNorm();
  if (angle < 1e-8) {
    // sin(x/2)/x ~ 1/2 - x^2/48, cos(x/2) ~ 1 - x^2/8.
    const double a2 = angle * angle;
    Quat q(1.0 - a2 / 8.0, 0, 0, 0);
    q.vec() = v * (0.5 - a2 / 48.0);
    return q.normalized();
  }
  const double h = 0.5 * angle;
  Quat q(std::cos(h), 0, 0, 0);
  q.vec() = v * (std::sin(h) / angle);
  return q;
}

Quat slerp(const Quat& a, const Quat& b_in, double t) {
  Quat b = b_in;
  double d = a.dot(b);
  if (d < 0) {
    b.coeffs() = -b.coeffs();
    d = -d;
  }
  if (d > 1.0 - 1e-10) {
    // Nearly equal: linear interpolation is exact to rounding.
    Quat q;
    q.coeffs() = a.coeffs() + t * (b.coeffs() - a.coeffs());
    return q.normalized();
  }
  const double theta = std::acos(std::min(1.0, d));
  const double s = std::sin(theta);
  const double wa = std::sin((1.0 - t) * theta) / s;
  const double wb = std::sin(t * theta) / s;
  Quat q;
  q.coeffs() = wa * a.coeffs() + wb * b.coeffs();
  return q.normalized();
}

namespace slerp_detail {
namespace {

// st = sin(t theta), ct = cos(t theta), theta = acos(d), for 4 entries (slerp_batch's arcs).
void arcs_scalar(const double* d, double t, double* st, double* ct) {
  for (int i = 0; i < 4; ++i) {
    const double theta = std::acos(d[i]);
    st[i] = std::sin(t * theta);
    ct[i] = std::cos(t * theta);
  }
}

#if defined(__x86_64__) && defined(__GLIBC__) && (defined(__GNUC__) || defined(__clang__))
#define GMI_SLERP_LIBMVEC 1
extern "C" __attribute__((target("avx2,fma"))) __m256d _ZGVdN4v_acos(__m256d);
extern "C" __attribute__((target("avx2,fma"))) __m256d _ZGVdN4v_sin(__m256d);
extern "C" __attribute__((target("avx2,fma"))) __m256d _ZGVdN4v_cos(__m256d);

// The same through glibc's vector math (libmvec, within 4 ulp like the scalar functions), when
// the CPU has AVX2 and FMA and GMI_NO_AVX2 is unset (as geostat's vector exp): each lane's result
// depends on its own d alone.
__attribute__((target("avx2,fma"))) void arcs_avx2(const double* d, double t, double* st,
                                                   double* ct) {
  const __m256d x = _mm256_mul_pd(_mm256_set1_pd(t), _ZGVdN4v_acos(_mm256_loadu_pd(d)));
  _mm256_storeu_pd(st, _ZGVdN4v_sin(x));
  _mm256_storeu_pd(ct, _ZGVdN4v_cos(x));
}

bool use_avx2() {
  static const bool yes = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") &&
                          std::getenv("GMI_NO_AVX2") == nullptr;
  return yes;
}
#endif

void arcs(const double* d, double t, double* st, double* ct) {
#ifdef GMI_SLERP_LIBMVEC
  if (use_avx2()) return arcs_avx2(d, t, st, ct);
#endif
  arcs_scalar(d, t, st, ct);
}

}  // namespace
}  // namespace slerp_detail

void slerp_batch(const Quat* a, const Quat* b, double t, int n, Quat* out) {
  // Four pairs at a time: their dots and shorter arcs, the four arcs' acos, sin and cos in one
  // call, then the blends. Pairs on the nearly-equal branch (and the padding) take d = 0.5 in the
  // call and are blended as slerp blends them.
  for (int j0 = 0; j0 < n; j0 += 4) {
    const int m = std::min(4, n - j0);
    Eigen::Vector4d bc[4];
    double d[4] = {0.5, 0.5, 0.5, 0.5}, st[4], ct[4];
    bool near[4] = {true, true, true, true};
    for (int i = 0; i < m; ++i) {
      bc[i] = b[j0 + i].coeffs();
      double di = a[j0 + i].coeffs().dot(bc[i]);
      if (di < 0) {
        bc[i] = -bc[i];
        di = -di;
      }
      near[i] = di > 1.0 - 1e-10;
      if (!near[i]) d[i] = di;
    }
    slerp_detail::arcs(d, t, st, ct);
    for (int i = 0; i < m; ++i) {
      const Eigen::Vector4d& ac = a[j0 + i].coeffs();
      Quat& o = out[j0 + i];
      if (near[i]) {
        // slerp's nearly-equal branch: the chord shortens q by up to 3e-11, normalized.
        Quat q;
        q.coeffs() = ac + t * (bc[i] - ac);
        o = q.normalized();
        continue;
      }
      // d <= 1 - 1e-10: 1 - d is exact (Sterbenz), so sin(theta) keeps full relative precision.
      const double di = d[i];
      const double s = std::sqrt((1.0 - di) * (1.0 + di));
      const double wb = st[i] / s;
      const double wa = ct[i] - di * wb;
      // |wa a + wb b| = 1 exactly for unit a, b: rounding leaves a few 1e-16, as normalizing would.
      o.coeffs() = wa * ac + wb * bc[i];
    }
  }
}

Quat yaw_rotation(double angle, const Vec3& up) {
  return Quat(Eigen::AngleAxisd(angle, up.normalized()));
}

double heading_angle(const Quat& q, const Vec3& up, const Vec3& forward) {
  const Vec3 f = q * forward;
  const Vec3 floor = f - f.dot(up) * up;
  if (floor.squaredNorm() < 1e-24) return 0.0;  // forward points straight up or down
  const double h = std::atan2(forward.cross(floor).dot(up), forward.dot(floor));
  return h <= -kPi ? kPi : h;
}

}  // namespace gmi
