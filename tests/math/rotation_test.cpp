// Rotations: Euler angles in the six orders against hand-composed matrices, quaternion/Euler
// round trips (also at and near gimbal lock), continuity of quat_to_euler_near and log_map_near,
// exp/log round trips (small angles and angles near pi), slerp and headings.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "gmi/math/rotation.hpp"

namespace {

using gmi::EulerOrder;
using gmi::Mat3;
using gmi::Quat;
using gmi::Vec3;

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;
const EulerOrder kOrders[] = {EulerOrder::XYZ, EulerOrder::XZY, EulerOrder::YXZ,
                              EulerOrder::YZX, EulerOrder::ZXY, EulerOrder::ZYX};

// Elementary rotation matrices written out by hand (the independent oracle; no Eigen geometry).
Mat3 elementary(char axis, double deg) {
  const double c = std::cos(deg * kDeg), s = std::sin(deg * kDeg);
  Mat3 m;
  switch (axis) {
    case 'X':
      m << 1, 0, 0, 0, c, -s, 0, s, c;
      break;
    case 'Y':
      m << c, 0, s, 0, 1, 0, -s, 0, c;
      break;
    default:
      m << c, -s, 0, s, c, 0, 0, 0, 1;
      break;
  }
  return m;
}

// R = R_first(a0) * R_second(a1) * R_third(a2) for the order's letters.
Mat3 composed(const Vec3& deg, EulerOrder order) {
  const std::string_view name = gmi::to_string(order);
  return elementary(name[0], deg[0]) * elementary(name[1], deg[1]) * elementary(name[2], deg[2]);
}

double matrix_error(const Mat3& a, const Mat3& b) {
  return (a - b).cwiseAbs().maxCoeff();
}

// Rotation angle (radians) between two unit quaternions.
double angle_between(const Quat& a, const Quat& b) {
  return 2.0 * std::asin(std::min(1.0, (a.conjugate() * b).vec().norm()));
}

TEST(EulerOrder, NamesRoundTripAndAxes) {
  for (EulerOrder o : kOrders) {
    ASSERT_EQ(gmi::parse_euler_order(gmi::to_string(o)), o);
    for (int i = 0; i < 3; ++i) EXPECT_EQ("XYZ"[gmi::euler_axis(o, i)], gmi::to_string(o)[i]);
  }
  EXPECT_EQ(gmi::to_string(EulerOrder::ZXY), "ZXY");
  EXPECT_FALSE(gmi::parse_euler_order("zxy"));
  EXPECT_FALSE(gmi::parse_euler_order("ZX"));
  EXPECT_FALSE(gmi::parse_euler_order("ZXYX"));
  EXPECT_FALSE(gmi::parse_euler_order("XXY"));
}

TEST(Euler, MatchesComposedMatricesOnRandomAngles) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> any(-360.0, 360.0);
  for (EulerOrder o : kOrders) {
    for (int n = 0; n < 2000; ++n) {
      const Vec3 a(any(rng), any(rng), any(rng));
      const Mat3 expected = composed(a, o);
      ASSERT_LT(matrix_error(gmi::euler_to_matrix(a, o), expected), 1e-13) << gmi::to_string(o);
      ASSERT_LT(matrix_error(gmi::euler_to_quat(a, o).toRotationMatrix(), expected), 1e-13)
          << gmi::to_string(o);
      ASSERT_NEAR(gmi::euler_to_quat(a, o).norm(), 1.0, 1e-15);
    }
  }
}

TEST(Euler, KnownValue) {
  // ZXY with Z = 90: x axis goes to y. Then R = Rz(90) * Rx(0) * Ry(0).
  const Vec3 x = gmi::euler_to_quat(Vec3(90, 0, 0), EulerOrder::ZXY) * Vec3::UnitX();
  EXPECT_NEAR(x.x(), 0.0, 1e-15);
  EXPECT_NEAR(x.y(), 1.0, 1e-15);
  // The first listed channel is the outermost rotation: Rz(90) Rx(90) maps y to z first, then z
  // stays z; the other composition Rx(90) Rz(90) would map y to -x then keep -x.
  const Vec3 y = gmi::euler_to_quat(Vec3(90, 90, 0), EulerOrder::ZXY) * Vec3::UnitY();
  EXPECT_NEAR((y - Vec3::UnitZ()).norm(), 0.0, 1e-15);
}

TEST(Euler, QuatToEulerRecoversPrincipalAngles) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> outer(-179.9, 179.9), middle(-89.9, 89.9);
  for (EulerOrder o : kOrders) {
    for (int n = 0; n < 2000; ++n) {
      const Vec3 a(outer(rng), middle(rng), outer(rng));
      const Vec3 back = gmi::quat_to_euler(gmi::euler_to_quat(a, o), o);
      ASSERT_LT((back - a).cwiseAbs().maxCoeff(), 1e-9)
          << gmi::to_string(o) << " " << a.transpose();
    }
  }
}

TEST(Euler, QuatToEulerReproducesAnyRotationWithMiddleInRange) {
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> any(-720.0, 720.0);
  for (EulerOrder o : kOrders) {
    for (int n = 0; n < 2000; ++n) {
      const Vec3 a(any(rng), any(rng), any(rng));
      const Vec3 back = gmi::quat_to_euler(gmi::euler_to_quat(a, o), o);
      ASSERT_LE(std::abs(back[1]), 90.0);
      ASSERT_LE(std::abs(back[0]), 180.0);
      ASSERT_LE(std::abs(back[2]), 180.0);
      ASSERT_LT(matrix_error(composed(back, o), composed(a, o)), 1e-12) << gmi::to_string(o);
    }
  }
}

TEST(Euler, GimbalLockAndNearIt) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> outer(-179.0, 179.0);
  const double middles[] = {90.0,         -90.0,       90.0 - 1e-9, -90.0 + 1e-9, 90.0 - 1e-6,
                            -90.0 + 1e-6, 90.0 - 1e-3, 89.9,        -89.99};
  for (EulerOrder o : kOrders) {
    for (double b : middles) {
      for (int n = 0; n < 200; ++n) {
        const Vec3 a(outer(rng), b, outer(rng));
        const Quat q = gmi::euler_to_quat(a, o);
        const Vec3 back = gmi::quat_to_euler(q, o);
        ASSERT_LT(matrix_error(composed(back, o), composed(a, o)), 1e-12)
            << gmi::to_string(o) << " middle " << b;
        ASSERT_NEAR(std::abs(back[1]), std::abs(b), 1e-5);
        if (std::abs(b) == 90.0) {
          EXPECT_EQ(back[2], 0.0) << "at gimbal lock the last angle is 0";
        }
        // The near variant, given the true angles as the hint, must give them back (up to the
        // free a +- c combination at exact lock, where it keeps the hint's last angle).
        const Vec3 near = gmi::quat_to_euler_near(q, o, a);
        ASSERT_LT(matrix_error(composed(near, o), composed(a, o)), 1e-7);
        ASSERT_LT((near - a).cwiseAbs().maxCoeff(), 1e-3) << gmi::to_string(o) << " middle " << b;
      }
    }
  }
}

TEST(Euler, NearIsContinuousAlongPathsBeyondPrincipalRanges) {
  // Smooth curves that wind past +-180 on the outer angles and past +-90 on the middle one: the
  // unwrapped truth must be recovered frame by frame.
  for (EulerOrder o : kOrders) {
    Vec3 hint = Vec3(10, 20, -30);
    for (int t = 0; t <= 600; ++t) {
      const Vec3 a(10 + 1.7 * t, 20 + 40 * std::sin(0.02 * t) + 0.3 * t, -30 - 2.3 * t);
      if (std::abs(std::remainder(a[1] - 90.0, 180.0)) < 0.5) {
        hint = a;  // skip the immediate neighbourhood of gimbal lock (tested below)
        continue;
      }
      const Vec3 got = gmi::quat_to_euler_near(gmi::euler_to_quat(a, o), o, hint);
      ASSERT_LT((got - a).cwiseAbs().maxCoeff(), 1e-7) << gmi::to_string(o) << " t=" << t;
      hint = got;
    }
  }
}

TEST(Euler, NearStaysContinuousThroughGimbalLock) {
  for (EulerOrder o : kOrders) {
    Vec3 hint(10, 80, -30);
    for (int t = 0; t <= 40; ++t) {
      const Vec3 a(10 + 2.0 * t, 80 + 0.5 * t, -30 + 1.5 * t);  // middle = 90 exactly at t = 20
      const Quat q = gmi::euler_to_quat(a, o);
      const Vec3 got = gmi::quat_to_euler_near(q, o, hint);
      ASSERT_LT(matrix_error(composed(got, o), composed(a, o)), 1e-7)
          << gmi::to_string(o) << " t=" << t;
      if (t > 0) {
        ASSERT_LT((got - hint).cwiseAbs().maxCoeff(), 5.0) << gmi::to_string(o) << " t=" << t;
      }
      hint = got;
    }
  }
}

TEST(ExpLog, RoundTripsOnRandomVectors) {
  std::mt19937 rng(19);
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> angle(0.0, kPi - 1e-6);
  for (int n = 0; n < 5000; ++n) {
    const Vec3 axis = Vec3(g(rng), g(rng), g(rng)).normalized();
    const Vec3 v = axis * angle(rng);
    ASSERT_LT((gmi::log_map(gmi::exp_map(v)) - v).norm(), 1e-9);
    // exp against the axis-angle formula
    const Quat q = gmi::exp_map(v);
    const Quat ref(Eigen::AngleAxisd(v.norm(), axis));
    ASSERT_LT(angle_between(q, ref), 1e-12);
  }
}

TEST(ExpLog, SmallAngles) {
  for (double s : {0.0, 1e-300, 1e-15, 1e-10, 1e-8, 1e-7, 1e-5, 1e-3}) {
    const Vec3 v = Vec3(0.3, -0.5, 0.8).normalized() * s;
    const Quat q = gmi::exp_map(v);
    ASSERT_NEAR(q.norm(), 1.0, 1e-15);
    const Vec3 back = gmi::log_map(q);
    ASSERT_LE((back - v).norm(), 1e-12 * std::max(s, 1e-300)) << s;
  }
  EXPECT_EQ(gmi::log_map(Quat::Identity()), Vec3::Zero());
}

TEST(ExpLog, AnglesNearPi) {
  std::mt19937 rng(23);
  std::normal_distribution<double> g;
  for (double eps : {1e-3, 1e-6, 1e-9, 1e-12, 0.0}) {
    for (int n = 0; n < 200; ++n) {
      const Vec3 axis = Vec3(g(rng), g(rng), g(rng)).normalized();
      const Vec3 v = axis * (kPi - eps);
      const Quat q = gmi::exp_map(v);
      const Vec3 back = gmi::log_map(q);
      ASSERT_LE(back.norm(), kPi + 1e-12);
      // Same rotation.
      ASSERT_LT(angle_between(gmi::exp_map(back), q), 1e-9);
      // The same vector, or at exactly pi possibly its antipode (the same rotation).
      if (eps >= 1e-9) {
        ASSERT_LT((back - v).norm(), 1e-6) << eps;
      } else {
        ASSERT_LT(std::min((back - v).norm(), (back + v).norm()), 1e-6) << eps;
      }
    }
  }
  // The double cover: q and -q have the same log.
  const Quat q = gmi::exp_map(Vec3(0.2, 2.9, -0.4));
  Quat mq = q;
  mq.coeffs() = -q.coeffs();
  EXPECT_LT((gmi::log_map(q) - gmi::log_map(mq)).norm(), 1e-12);
}

TEST(ExpLog, LogMapNearIsContinuousPastPi) {
  // A rotation spinning about a fixed axis for several turns: the unwrapped vector is recovered.
  const Vec3 axis = Vec3(1, 2, -0.5).normalized();
  Vec3 hint = Vec3::Zero();
  for (int t = 0; t <= 100; ++t) {
    const Vec3 v = axis * (0.29 * t);
    const Vec3 got = gmi::log_map_near(gmi::exp_map(v), hint);
    ASSERT_LT((got - v).norm(), 1e-9) << "t=" << t;
    hint = got;
  }
  // Spinning the other way, and through the identity after whole turns.
  hint = Vec3::Zero();
  for (int t = 0; t <= 100; ++t) {
    const Vec3 v = axis * (-0.31 * t);
    const Vec3 got = gmi::log_map_near(gmi::exp_map(v), hint);
    ASSERT_LT((got - v).norm(), 1e-9) << "t=" << t;
    hint = got;
  }
  // A wobbling axis crossing the pi sphere.
  hint = Vec3::Zero();
  for (int t = 0; t <= 200; ++t) {
    const Vec3 ax = Vec3(1, 0.3 * std::sin(0.1 * t), 0.2 * std::cos(0.07 * t)).normalized();
    const Vec3 v = ax * (0.03 * t);
    const Vec3 got = gmi::log_map_near(gmi::exp_map(v), hint);
    ASSERT_LT((got - v).norm(), 1e-9) << "t=" << t;
    hint = got;
  }
  // The nearest representative, not the principal one.
  const Vec3 v(0, 0, 3.0);
  const Vec3 got = gmi::log_map_near(gmi::exp_map(v), Vec3(0, 0, -3.2));
  EXPECT_NEAR(got.z(), 3.0 - 2 * kPi, 1e-12);
}

TEST(Slerp, EndpointsMidpointShorterArcAndConstantSpeed) {
  const Vec3 axis = Vec3(0.3, 1, 0.2).normalized();
  const Quat a(Eigen::AngleAxisd(0.4, axis)), b(Eigen::AngleAxisd(1.6, axis));
  EXPECT_LT(angle_between(gmi::slerp(a, b, 0.0), a), 1e-12);
  EXPECT_LT(angle_between(gmi::slerp(a, b, 1.0), b), 1e-12);
  for (double t : {0.1, 0.25, 0.5, 0.9}) {
    const Quat expect(Eigen::AngleAxisd(0.4 + t * 1.2, axis));
    EXPECT_LT(angle_between(gmi::slerp(a, b, t), expect), 1e-12) << t;
  }
  // -b is the same rotation: the shorter arc is taken either way.
  Quat mb = b;
  mb.coeffs() = -b.coeffs();
  EXPECT_LT(angle_between(gmi::slerp(a, mb, 0.3), gmi::slerp(a, b, 0.3)), 1e-12);
  // Nearly identical inputs.
  const Quat c(Eigen::AngleAxisd(0.4 + 1e-9, axis));
  EXPECT_LT(angle_between(gmi::slerp(a, c, 0.5), Quat(Eigen::AngleAxisd(0.4 + 0.5e-9, axis))),
            1e-14);
  // Rotations 170 degrees apart about different axes: constant angular speed.
  const Quat p(Eigen::AngleAxisd(0.0, Vec3::UnitX()));
  const Quat r(Eigen::AngleAxisd(170 * kDeg, Vec3(1, 1, 0).normalized()));
  for (double t : {0.2, 0.5, 0.7})
    EXPECT_NEAR(angle_between(p, gmi::slerp(p, r, t)), t * 170 * kDeg, 1e-12);
}

TEST(Slerp, BatchMatchesSlerpAndTheAnalyticArc) {
  // b = a * rot(phi) about a random axis: slerp(a, b, t) = a * rot(t phi), for angles from 1e-9
  // (the nearly-equal branch) through the branch's edge (1 - cos(phi / 2) ~ 1e-10) to 179 degrees,
  // b given as -b half the time (the shorter arc), t inside [0, 1] and beyond it.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Quat> a, b, expect, got;
  std::vector<double> phis = {1e-9, 1e-6, 2.8e-5, 2.83e-5, 2.9e-5, 1e-4, 1e-3, 0.01, 0.1,
                              0.5,  1.0,  2.0,    3.0,     179 * kDeg};
  for (double t : {0.0, 0.1, 0.37, 0.5, 0.9, 1.0, -0.25, 1.25}) {
    a.clear(), b.clear(), expect.clear();
    for (std::size_t i = 0; i < phis.size(); ++i) {
      const Vec3 axis = Vec3(u(rng), u(rng), u(rng)).normalized();
      const Quat qa = Quat(Eigen::AngleAxisd(3 * u(rng), Vec3(u(rng), u(rng), u(rng)).normalized()));
      Quat qb = qa * Quat(Eigen::AngleAxisd(phis[i], axis));
      if (i % 2) qb.coeffs() = -qb.coeffs();
      a.push_back(qa);
      b.push_back(qb);
      expect.push_back(qa * Quat(Eigen::AngleAxisd(t * phis[i], axis)));
    }
    got.assign(a.size(), Quat::Identity());
    gmi::slerp_batch(a.data(), b.data(), t, static_cast<int>(a.size()), got.data());
    // Extrapolation weighs the arc's ends by more than 1: its rounding too (measured on 200,000
    // random pairs: 6.7e-16 inside [0, 1], 2.4e-15 for t in [-1.5, 1.5]).
    const double tol = t >= 0 && t <= 1 ? 1e-15 : 5e-15;
    for (std::size_t i = 0; i < a.size(); ++i) {
      Quat e = expect[i];
      if (e.dot(got[i]) < 0) e.coeffs() = -e.coeffs();
      EXPECT_LT((got[i].coeffs() - e.coeffs()).cwiseAbs().maxCoeff(), 2 * tol) << phis[i] << " " << t;
      EXPECT_LT((got[i].coeffs() - gmi::slerp(a[i], b[i], t).coeffs()).cwiseAbs().maxCoeff(), tol)
          << phis[i] << " " << t;
      EXPECT_NEAR(got[i].norm(), 1.0, tol);
    }
    // In place (out = a), as the header allows.
    gmi::slerp_batch(a.data(), b.data(), t, static_cast<int>(a.size()), a.data());
    for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].coeffs(), got[i].coeffs());
  }
}

TEST(Heading, YawRotationHeadingRoundTrip) {
  const Vec3 up = Vec3::UnitY(), fwd = Vec3::UnitZ();
  for (double h = -3.1; h <= 3.1; h += 0.1) {
    EXPECT_NEAR(gmi::heading_angle(gmi::yaw_rotation(h, up), up, fwd), h, 1e-12);
    // A tilt about the (body) side axis does not change the heading.
    const Quat tilted = gmi::yaw_rotation(h, up) * Quat(Eigen::AngleAxisd(0.3, Vec3::UnitX()));
    EXPECT_NEAR(gmi::heading_angle(tilted, up, fwd), h, 1e-12);
  }
  EXPECT_NEAR(gmi::heading_angle(gmi::yaw_rotation(kPi, up), up, fwd), kPi, 1e-12);
  // Yaw about Y by +90 degrees turns +Z (forward) towards +X.
  EXPECT_LT((gmi::yaw_rotation(kPi / 2, up) * fwd - Vec3::UnitX()).norm(), 1e-15);
  // Z up, Y forward.
  EXPECT_NEAR(
      gmi::heading_angle(gmi::yaw_rotation(0.7, Vec3::UnitZ()), Vec3::UnitZ(), Vec3::UnitY()), 0.7,
      1e-12);
  // Forward pointing straight up: no heading, defined as 0.
  EXPECT_EQ(gmi::heading_angle(Quat(Eigen::AngleAxisd(-kPi / 2, Vec3::UnitX())), up, fwd), 0.0);
}

}  // namespace
