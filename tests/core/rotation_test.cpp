// Rotations: every identity checked against an independent reference (Eigen's own quaternion
// algebra, analytic values, or central finite differences for the Jacobians).

#include "mova/core/rotation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

namespace mova {
namespace {

using Qd = Quat<double>;
using V3 = Vec3<double>;
using M3 = Mat3<double>;
constexpr double kPi = std::numbers::pi;

Qd random_quat(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return normalize(Qd(n(rng), n(rng), n(rng), n(rng)));
}

V3 random_vec(std::mt19937_64& rng, double scale = 1.0) {
  std::normal_distribution<double> n(0.0, scale);
  return V3(n(rng), n(rng), n(rng));
}

TEST(Rotation, WxyzConversionsKeepScalarFirst) {
  const Vec4<double> v(0.1, 0.2, 0.3, 0.4);
  const Qd q = from_wxyz(v);
  EXPECT_EQ(q.w(), 0.1);  // Eigen stores xyzw; the API must not expose that order
  EXPECT_EQ(q.x(), 0.2);
  EXPECT_EQ(to_wxyz(q), v);
}

TEST(Rotation, ProductAndRotationMatrixMatchEigen) {
  // Reference: Eigen's Hamilton product and toRotationMatrix(), independent implementations.
  std::mt19937_64 rng(1);
  for (int i = 0; i < 100; ++i) {
    const Qd p = random_quat(rng), q = random_quat(rng);
    EXPECT_LT((to_wxyz(quat_mul(p, q)) - to_wxyz(Qd(p * q))).norm(), 1e-15);
    EXPECT_LT((rotation_matrix(q) - q.toRotationMatrix()).norm(), 1e-14);
    const V3 v = random_vec(rng);
    // R(q) v = q ⊙ [0 v] ⊙ q*  (docs/conventions.md)
    const Qd qv = quat_mul(quat_mul(q, Qd(0, v(0), v(1), v(2))), conjugate(q));
    EXPECT_LT((rotate(q, v) - V3(qv.x(), qv.y(), qv.z())).norm(), 1e-14);
    // R(p ⊙ q) = R(p) R(q)
    EXPECT_LT((rotation_matrix(quat_mul(p, q)) - rotation_matrix(p) * rotation_matrix(q)).norm(),
              1e-14);
  }
}

TEST(Rotation, ExpHasNoHiddenHalf) {
  // Analytic: exp_q(θ/2 · z) is the rotation by θ about z, so π/2 maps x to y.
  const Qd q = exp_q<double>(V3(0, 0, kPi / 4));
  EXPECT_NEAR(q.w(), std::cos(kPi / 4), 1e-16);
  EXPECT_LT((rotate(q, V3::UnitX().eval()) - V3::UnitY()).norm(), 1e-15);
  EXPECT_LT((quat_from_rotvec<double>(V3(0, 0, kPi / 2)).coeffs() - q.coeffs()).norm(), 1e-16);
  EXPECT_TRUE(equal_up_to_sign(quat_from_angle_axis<double>(V3(0, 0, 3), kPi / 2), q, 1e-15));
}

TEST(Rotation, ExpLogRoundTripIncludingHardAngles) {
  std::mt19937_64 rng(2);
  // Rotation angles 2|v|: generic, tiny (1e-9, 1e-12, 0) and within 1e-9 of π.
  for (double half : {0.7, 1e-9, 1e-12, 0.0, kPi / 2 - 0.5e-9, kPi / 2}) {
    for (int i = 0; i < 20; ++i) {
      const V3 axis = random_vec(rng).normalized();
      const V3 v = half * axis;
      const Qd q = exp_q(v);
      EXPECT_NEAR(to_wxyz(q).norm(), 1.0, 1e-15);
      const V3 back = log_q(q);
      if (half < kPi / 2) {
        // Relative accuracy, including at 1e-12 where acos-based logs lose all digits.
        EXPECT_LE((back - v).norm(), 1e-15 * std::max(half, 1e-300) + 1e-300) << half;
      } else {
        // At exactly π, ±axis are both valid: compare the rotations.
        EXPECT_TRUE(equal_up_to_sign(exp_q(back), q, 1e-15));
        EXPECT_NEAR(back.norm(), kPi / 2, 1e-15);
      }
      // A sign flip of q is the same rotation: log returns the same shortest vector.
      const Qd neg(-q.w(), -q.x(), -q.y(), -q.z());
      if (half < kPi / 2 - 1e-6) {
        EXPECT_LE((log_q(neg) - v).norm(), 1e-15 + 1e-15 * half);
      }
    }
  }
}

TEST(Rotation, LogOfNearPiIsAccurate) {
  // Reference: analytic; angle π − 1e-9 about a fixed axis. acos(w) would give ~1e-8 error.
  const V3 axis = V3(1, -2, 0.5).normalized();
  const double angle = kPi - 1e-9;
  const V3 rv = rotvec_from_quat(quat_from_rotvec<double>(angle * axis));
  EXPECT_NEAR(rv.norm(), angle, 1e-15);
  EXPECT_LT((rv.normalized() - axis).norm(), 1e-12);
}

TEST(Rotation, MatrixToQuaternionRobustEverywhere) {
  std::mt19937_64 rng(3);
  for (int i = 0; i < 200; ++i) {
    const Qd q = random_quat(rng);
    EXPECT_TRUE(equal_up_to_sign(quat_from_matrix(rotation_matrix(q)), q, 1e-14));
  }
  // 180° about each axis and an oblique axis, and 180° − 1e-9: the trace method fails here.
  for (const V3& axis : {V3(1, 0, 0), V3(0, 1, 0), V3(0, 0, 1), V3(1, 1, 1).normalized().eval()}) {
    for (double angle : {kPi, kPi - 1e-9}) {
      const Qd q = quat_from_angle_axis<double>(axis, angle);
      const Qd back = quat_from_matrix(rotation_matrix(q));
      EXPECT_TRUE(equal_up_to_sign(back, q, 1e-14));
      EXPECT_GE(back.w(), 0.0);
    }
  }
}

TEST(Rotation, EulerIsThesisZyxSequence) {
  // thesis (3.2)/(3.3): q = qx ⊙ qy ⊙ qz and R = Rx Ry Rz, the same rotation.
  const V3 e(0.3, -0.4, 1.2);
  const Qd q = quat_from_euler(e);
  EXPECT_LT((rotation_matrix(q) - matrix_from_euler(e)).norm(), 1e-15);
  const M3 ref = (Eigen::AngleAxisd(0.3, V3::UnitX()) * Eigen::AngleAxisd(-0.4, V3::UnitY()) *
                  Eigen::AngleAxisd(1.2, V3::UnitZ()))
                     .toRotationMatrix();
  EXPECT_LT((matrix_from_euler(e) - ref).norm(), 1e-15);
  // Round trip over the valid range.
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 200; ++i) {
    const V3 a(u(rng) * kPi * 0.999, u(rng) * kPi / 2 * 0.999, u(rng) * kPi * 0.999);
    EXPECT_LT((euler_from_quat(quat_from_euler(a)) - a).norm(), 1e-12) << a.transpose();
  }
}

TEST(Rotation, EulerGimbalLockKeepsTheRotation) {
  // At φy = ±π/2 only φx ± φz is observable; the rotation itself must survive the round trip.
  for (double sy : {1.0, -1.0}) {
    const V3 e(0.4, sy * kPi / 2, -0.3);
    const Qd q = quat_from_euler(e);
    const V3 back = euler_from_quat(q);
    EXPECT_EQ(back(2), 0.0);
    // Analytic: at φy = ±π/2, Rx(φx) Ry Rz(φz) = Rx(φx ± φz) Ry, so with φz = 0 the returned
    // φx is 0.4 + (−0.3) = 0.1 at +π/2 and 0.4 − (−0.3) = 0.7 at −π/2.
    EXPECT_NEAR(back(1), sy * kPi / 2, 1e-15);
    EXPECT_NEAR(back(0), sy > 0 ? 0.4 + (-0.3) : 0.4 - (-0.3), 1e-15);
    EXPECT_TRUE(equal_up_to_sign(quat_from_euler(back), q, 1e-15)) << back.transpose();
  }
}

TEST(Rotation, EulerNearGimbalLockReconstructsTheRotation) {
  // δ from ±π/2: R(1,2) and R(2,2) are O(δ) with rounding ~1e-16, so φx alone is ill-conditioned
  // (an error ~1e-16/δ), and a φz that does not absorb it leaves a reconstruction error of that
  // size (7.6e-7 rad at δ = 1e-9 before). Reference: the matrix and quaternion of the input.
  for (double delta : {1e-6, 1e-9, 1e-12}) {
    for (double sy : {1.0, -1.0}) {
      const V3 e(0.4, sy * (kPi / 2 - delta), -0.3);
      const Qd q = quat_from_euler(e);
      const V3 back = euler_from_quat(q);
      EXPECT_LE((matrix_from_euler(back) - rotation_matrix(q)).norm(), 1e-14) << delta;
      EXPECT_TRUE(equal_up_to_sign(quat_from_euler(back), q, 1e-14)) << delta;
      // φy itself is well conditioned: atan2(sin φy, |cos φy|) with |cos φy| = O(δ).
      EXPECT_NEAR(back(1), e(1), 1e-15) << delta;
    }
  }
}

TEST(Rotation, ShortestArc) {
  std::mt19937_64 rng(5);
  for (int i = 0; i < 100; ++i) {
    const V3 a = random_vec(rng).normalized(), b = random_vec(rng).normalized();
    const Qd q = shortest_arc(a, b);
    EXPECT_LT((rotate(q, a) - b).norm(), 1e-14);
    // Shortest: the angle equals the angle between a and b, atan2(|a×b|, a·b) (analytic, and
    // accurate at every angle, unlike acos).
    EXPECT_NEAR(angle_between(Qd::Identity(), q), std::atan2(a.cross(b).norm(), a.dot(b)), 1e-14);
  }
  // Antiparallel, including an axis-aligned case.
  for (const V3& a : {V3(1, 0, 0), V3(0, 0, 1), V3(0.3, -0.5, 0.8).normalized().eval()}) {
    const Qd q = shortest_arc<double>(a, -a);
    EXPECT_LT((rotate(q, a) + a).norm(), 1e-14);
    EXPECT_NEAR(angle_between(Qd::Identity(), q), kPi, 1e-14);
  }
}

TEST(Rotation, ShortestArcNearAntiparallel) {
  // b at an angle ε from −a: b = −cos ε a + sin ε u with u ⊥ a. The rounding of a×b (~1e-16)
  // tilts a naive axis by ~1e-16/ε towards a, so |R a − b| was 4.4e-6 at ε = 1e-10. Reference:
  // b itself, and the angle π − ε (analytic).
  for (const V3& a0 : {V3(1, 0, 0), V3(0.3, -0.5, 0.8), V3(-0.2, 0.9, 0.1)}) {
    const V3 a = a0.normalized();
    const V3 u = a.unitOrthogonal();
    for (double eps : {1e-7, 1e-9, 1e-10, 1e-12, 1e-14}) {
      const V3 b = (-std::cos(eps) * a + std::sin(eps) * u).normalized();
      const Qd q = shortest_arc(a, b);
      EXPECT_LE((rotate(q, a) - b).norm(), 1e-14) << eps << " " << a.transpose();
      EXPECT_NEAR(angle_between(Qd::Identity(), q), kPi - eps, 1e-14) << eps;
      EXPECT_NEAR(angle_between(Qd::Identity(), q), std::atan2(a.cross(b).norm(), a.dot(b)), 1e-14)
          << eps;
    }
  }
}

TEST(Rotation, AngleBetweenAndSignEquality) {
  const Qd q1 = quat_from_euler<double>(V3(0.1, 0.2, 0.3));
  const Qd d = quat_from_angle_axis<double>(V3(0.2, 1, -1), 0.25);
  const Qd q2 = quat_mul(q1, d);
  EXPECT_NEAR(angle_between(q1, q2), 0.25, 1e-15);  // analytic: the increment's angle
  const Qd q2neg(-q2.w(), -q2.x(), -q2.y(), -q2.z());
  EXPECT_NEAR(angle_between(q1, q2neg), 0.25, 1e-15);
  EXPECT_TRUE(equal_up_to_sign(q2, q2neg, 1e-15));
  EXPECT_FALSE(equal_up_to_sign(q1, q2, 0.1));  // |Δq| ≈ 0.125 for a 0.25 rad rotation
  EXPECT_TRUE(equal_up_to_sign(q1, q2, 0.13));
}

TEST(Rotation, CrossMatrix) {
  const V3 v(1, -2, 3), u(0.5, 4, -1);
  EXPECT_LT((cross_matrix(v) * u - v.cross(u)).norm(), 1e-15);
  EXPECT_LT((cross_matrix(v) + cross_matrix(v).transpose()).norm(), 0.0 + 1e-300);
}

// Central difference of f: R³ → R³ at x, step h; truncation O(h²).
template <typename F>
M3 numeric_jacobian(F f, const V3& x, double h) {
  M3 j;
  for (int k = 0; k < 3; ++k) {
    V3 dx = V3::Zero();
    dx(k) = h;
    j.col(k) = (f(x + dx) - f(x - dx)) / (2 * h);
  }
  return j;
}

TEST(Rotation, So3JacobiansMatchFiniteDifferences) {
  std::mt19937_64 rng(6);
  const V3 dir = V3(0.3, -0.9, 0.2).normalized();
  for (double angle : {0.0, 1e-12, 1e-9, 1e-5, 0.5, 2.0, kPi - 1e-9}) {
    const V3 phi = angle * dir;
    const Qd q0 = quat_from_rotvec(phi);
    // J_r: δ ↦ rotvec(exp(φ/2)* ⊙ exp((φ+δ)/2)) at δ = 0.
    const M3 jr_num = numeric_jacobian(
        [&](const V3& d) {
          return rotvec_from_quat(quat_mul(conjugate(q0), quat_from_rotvec<double>(phi + d)));
        },
        V3::Zero(), 1e-6);
    const M3 jl_num = numeric_jacobian(
        [&](const V3& d) {
          return rotvec_from_quat(quat_mul(quat_from_rotvec<double>(phi + d), conjugate(q0)));
        },
        V3::Zero(), 1e-6);
    // Finite-difference error ~h² ≈ 1e-12 plus rounding ~1e-10.
    EXPECT_LT((so3_right_jacobian(phi) - jr_num).norm(), 1e-8) << angle;
    EXPECT_LT((so3_left_jacobian(phi) - jl_num).norm(), 1e-8) << angle;
    EXPECT_LT((so3_right_jacobian(phi) * so3_right_jacobian_inverse(phi) - M3::Identity()).norm(),
              1e-12)
        << angle;
    EXPECT_LT((so3_left_jacobian(phi) * so3_left_jacobian_inverse(phi) - M3::Identity()).norm(),
              1e-12)
        << angle;
    EXPECT_LT((so3_left_jacobian(phi) - so3_right_jacobian(phi).transpose()).norm(), 1e-15);
  }
  static_cast<void>(rng);
}

TEST(Rotation, So3JacobianCoefficientsAccurateAroundTheSeriesSwitch) {
  // The switch to the series is at θ = 1e-4. Just above it (1 − cos θ)/θ² had a relative error
  // ~2e-16/θ² = 2e-8. Reference: the Taylor series of a = (1 − cos θ)/θ² and b = (θ − sin θ)/θ³
  // summed in long double (terms to θ¹⁶, far below the double rounding here).
  const V3 dir = V3(0.3, -0.9, 0.2).normalized();
  for (double angle : {1.01e-4, 0.99e-4, 1e-3, 1e-2}) {
    const V3 phi = angle * dir;
    using L = long double;
    const L t2 = L(phi(0)) * L(phi(0)) + L(phi(1)) * L(phi(1)) + L(phi(2)) * L(phi(2));
    L a_ref = 0, b_ref = 0, term_a = L(1) / L(2), term_b = L(1) / L(6);
    for (int k = 0; k < 8; ++k) {
      a_ref += term_a;
      b_ref += term_b;
      term_a *= -t2 / L((2 * k + 3) * (2 * k + 4));
      term_b *= -t2 / L((2 * k + 4) * (2 * k + 5));
    }
    double a = 0, b = 0;
    detail::so3_jacobian_coefficients(phi, a, b);
    EXPECT_NEAR(a, static_cast<double>(a_ref), 1e-15 * 0.5) << angle;
    const M3 k = cross_matrix(phi);
    const M3 jr_ref =
        M3::Identity() - static_cast<double>(a_ref) * k + static_cast<double>(b_ref) * (k * k);
    EXPECT_LT((so3_right_jacobian(phi) - jr_ref).norm(), 1e-15) << angle;
    EXPECT_LT((so3_left_jacobian(phi) - jr_ref.transpose()).norm(), 1e-15) << angle;
  }
}

TEST(Rotation, MeasurementJacobianSignMatchesDeviationDefinition) {
  // docs/orientation.md: q = exp_q(η/2) ⊙ q̃, prediction R(q)ᵀ v; the analytic Jacobian R(q̃)ᵀ[v×]
  // must equal the central difference in η (this fixes the sign).
  std::mt19937_64 rng(7);
  for (int i = 0; i < 20; ++i) {
    const Qd qt = random_quat(rng);
    const V3 v = random_vec(rng, 10.0);
    const M3 num = numeric_jacobian(
        [&](const V3& eta) {
          return (rotation_matrix(quat_mul(exp_q<double>(eta / 2), qt)).transpose() * v).eval();
        },
        V3::Zero(), 1e-6);
    EXPECT_LT((jacobian_nav_to_sensor_wrt_deviation(qt, v) - num).norm(), 1e-8);
  }
}

TEST(Rotation, QuaternionJacobianOfRotateMatchesFiniteDifferences) {
  std::mt19937_64 rng(8);
  const Qd q = random_quat(rng);
  const V3 v = random_vec(rng);
  const Eigen::Matrix<double, 3, 4> j = jacobian_rotate_wrt_quat(q, v);
  const double h = 1e-6;
  for (int k = 0; k < 4; ++k) {
    Vec4<double> dq = Vec4<double>::Zero();
    dq(k) = h;
    const V3 num = (rotation_matrix(from_wxyz<double>(to_wxyz(q) + dq)) * v -
                    rotation_matrix(from_wxyz<double>(to_wxyz(q) - dq)) * v) /
                   (2 * h);
    EXPECT_LT((j.col(k) - num).norm(), 1e-9) << k;  // (3.4) is quadratic: FD exact to rounding
  }
}

TEST(Rotation, IncrementConventionIntegratesConstantRate) {
  // Thesis convention: q ← q ⊙ exp_q(T/2 · ω) with ω in the sensor frame. Constant rate for 1 s
  // must give exactly the rotation by |ω| · 1 s about ω (analytic).
  const V3 w(0.3, -0.2, 0.9);
  Qd q = Qd::Identity();
  const double dt = 0.01;
  for (int k = 0; k < 100; ++k) q = quat_mul(q, exp_q<double>(dt / 2 * w));
  EXPECT_TRUE(equal_up_to_sign(q, quat_from_rotvec<double>(w), 1e-13));
}

TEST(Rotation, CustomScalarCompiles) {
  // long double: a second floating-point type passes through every function.
  using L = long double;
  const Vec3<L> v(L(0.1), L(-0.2), L(0.3));
  const Quat<L> q = exp_q(v);
  const Quat<L> p = quat_mul(q, conjugate(q));
  EXPECT_NEAR(static_cast<double>(p.w()), 1.0, 1e-18);
  const Mat3<L> r = rotation_matrix(q);
  EXPECT_NEAR(static_cast<double>((r * r.transpose() - Mat3<L>::Identity()).norm()), 0.0, 1e-18);
  EXPECT_NEAR(static_cast<double>((log_q(q) - v).norm()), 0.0, 1e-18);
  EXPECT_NEAR(static_cast<double>(angle_between(q, Quat<L>::Identity())), 2 * 0.3741657386773941,
              1e-15);
  const Mat3<L> h = jacobian_nav_to_sensor_wrt_deviation(q, v) * so3_right_jacobian(v);
  EXPECT_TRUE(h.allFinite());
}

}  // namespace
}  // namespace mova

// A minimal forward-mode dual number, value + derivative, standing in for a Ceres Jet: its maths
// functions live only in its own namespace, so a `std::sin(x)` on T in rotation.hpp fails to
// compile and an unqualified `sin(x)` finds these by argument-dependent lookup.
namespace dualtest {
struct Dual {
  double v = 0.0;  // value
  double d = 0.0;  // derivative along the seeded direction
  Dual() = default;
  Dual(double value) : v(value) {}  // NOLINT(google-explicit-constructor): like Jet(double)
  Dual(double value, double deriv) : v(value), d(deriv) {}
  Dual& operator+=(const Dual& o) { return *this = Dual(v + o.v, d + o.d); }
  Dual& operator-=(const Dual& o) { return *this = Dual(v - o.v, d - o.d); }
  Dual& operator*=(const Dual& o) { return *this = Dual(v * o.v, d * o.v + v * o.d); }
  Dual& operator/=(const Dual& o) {
    return *this = Dual(v / o.v, (d * o.v - v * o.d) / (o.v * o.v));
  }
};
inline Dual operator+(Dual a, const Dual& b) { return a += b; }
inline Dual operator-(Dual a, const Dual& b) { return a -= b; }
inline Dual operator*(Dual a, const Dual& b) { return a *= b; }
inline Dual operator/(Dual a, const Dual& b) { return a /= b; }
inline Dual operator-(const Dual& a) { return Dual(-a.v, -a.d); }
inline Dual operator+(const Dual& a) { return a; }
inline bool operator<(const Dual& a, const Dual& b) { return a.v < b.v; }
inline bool operator>(const Dual& a, const Dual& b) { return a.v > b.v; }
inline bool operator<=(const Dual& a, const Dual& b) { return a.v <= b.v; }
inline bool operator>=(const Dual& a, const Dual& b) { return a.v >= b.v; }
inline bool operator==(const Dual& a, const Dual& b) { return a.v == b.v; }
inline bool operator!=(const Dual& a, const Dual& b) { return a.v != b.v; }
inline Dual sin(const Dual& a) { return Dual(std::sin(a.v), std::cos(a.v) * a.d); }
inline Dual cos(const Dual& a) { return Dual(std::cos(a.v), -std::sin(a.v) * a.d); }
inline Dual sqrt(const Dual& a) {
  const double s = std::sqrt(a.v);
  return Dual(s, a.d / (2.0 * s));
}
inline Dual abs(const Dual& a) { return a.v < 0 ? -a : a; }
inline Dual atan2(const Dual& y, const Dual& x) {
  const double r2 = x.v * x.v + y.v * y.v;
  return Dual(std::atan2(y.v, x.v), (x.v * y.d - y.v * x.d) / r2);
}
}  // namespace dualtest

namespace Eigen {
template <>
struct NumTraits<dualtest::Dual> : GenericNumTraits<double> {
  using Real = dualtest::Dual;
  using NonInteger = dualtest::Dual;
  using Nested = dualtest::Dual;
  using Literal = dualtest::Dual;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = 2,
    AddCost = 2,
    MulCost = 4
  };
  static Real epsilon() { return Real(std::numeric_limits<double>::epsilon()); }
  static Real dummy_precision() { return Real(1e-12); }
  static Real highest() { return Real(std::numeric_limits<double>::max()); }
  static Real lowest() { return Real(-std::numeric_limits<double>::max()); }
  static int digits10() { return std::numeric_limits<double>::digits10; }
};
}  // namespace Eigen

namespace mova {
namespace {

using dualtest::Dual;
using V3 = Vec3<double>;
using M3 = Mat3<double>;
using Qd = Quat<double>;

// Value and derivative parts of a dual-valued matrix.
template <typename M>
Eigen::MatrixXd values(const M& m) {
  Eigen::MatrixXd out(m.rows(), m.cols());
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    for (Eigen::Index j = 0; j < m.cols(); ++j) out(i, j) = m(i, j).v;
  }
  return out;
}
template <typename M>
Eigen::MatrixXd derivs(const M& m) {
  Eigen::MatrixXd out(m.rows(), m.cols());
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    for (Eigen::Index j = 0; j < m.cols(); ++j) out(i, j) = m(i, j).d;
  }
  return out;
}

Eigen::Vector4d wxyz(const Qd& q) { return to_wxyz(q); }
Vec4<Dual> wxyz(const Quat<Dual>& q) { return to_wxyz(q); }

TEST(Rotation, DualNumberDerivativesMatchFiniteDifferences) {
  // At a generic point x(s) = x0 + s dx the dual part of f(x(s)), seeded with dx, is df/ds. The
  // reference is the central difference (f(x(h)) - f(x(-h))) / 2h in double, whose error is
  // ~h^2 f''' + 1e-16/h, about 1e-10 for h = 1e-5. A derivative lost on the way (a cast to
  // double, a branch that drops it, a wrong chain rule) gives an O(0.1) error.
  const V3 v0(0.31, -0.47, 0.22), dv(0.6, 0.3, -0.8);
  const Eigen::Vector4d p0(0.7, -0.1, 0.4, 0.3), dp(-0.2, 0.5, 0.1, 0.9);
  const double h = 1e-5;
  Vec3<Dual> vd;
  for (int i = 0; i < 3; ++i) vd(i) = Dual(v0(i), dv(i));
  Vec4<Dual> pv;
  for (int i = 0; i < 4; ++i) pv(i) = Dual(p0(i), dp(i));
  const Quat<Dual> pd = from_wxyz(pv);
  auto p_at = [&](double s) { return from_wxyz<double>(p0 + s * dp); };

  {  // exp_q
    const Vec4<Dual> e = wxyz(exp_q(vd));
    const Eigen::Vector4d fd =
        (wxyz(exp_q<double>(v0 + h * dv)) - wxyz(exp_q<double>(v0 - h * dv))) / (2 * h);
    EXPECT_LT((values(e) - wxyz(exp_q(v0))).norm(), 1e-15);
    EXPECT_LT((derivs(e) - fd).norm(), 1e-9);
    EXPECT_GT(fd.norm(), 0.1);  // the derivative compared is not trivially zero
  }
  {  // rotation_matrix, at a non-unit quaternion (the formula (3.4) is used as is)
    const Mat3<Dual> r = rotation_matrix(pd);
    const M3 fd = (rotation_matrix(p_at(h)) - rotation_matrix(p_at(-h))) / (2 * h);
    EXPECT_LT((values(r) - rotation_matrix(p_at(0))).norm(), 1e-15);
    EXPECT_LT((derivs(r) - fd).norm(), 1e-9);
    EXPECT_GT(fd.norm(), 0.1);
  }
  {  // quat_mul of two varying factors
    const Vec4<Dual> m = wxyz(quat_mul(pd, exp_q(vd)));
    auto f = [&](double s) { return wxyz(quat_mul(p_at(s), exp_q<double>(v0 + s * dv))); };
    const Eigen::Vector4d fd = (f(h) - f(-h)) / (2 * h);
    EXPECT_LT((values(m) - f(0)).norm(), 1e-15);
    EXPECT_LT((derivs(m) - fd).norm(), 1e-9);
    EXPECT_GT(fd.norm(), 0.1);
  }
  {  // log_q of a unit quaternion moving on the sphere
    auto f = [&](double s) { return log_q(normalize(p_at(s))); };
    const Vec3<Dual> l = log_q(normalize(pd));
    const V3 fd = (f(h) - f(-h)) / (2 * h);
    EXPECT_LT((values(l) - f(0)).norm(), 1e-15);
    EXPECT_LT((derivs(l) - fd).norm(), 1e-9);
    EXPECT_GT(fd.norm(), 0.1);
  }
  {  // The rest of the header instantiates with the dual scalar too (values against double).
    const Quat<Dual> q = quat_from_euler(vd);
    const Qd qv = quat_from_euler<double>(v0);
    EXPECT_LT((values(euler_from_quat(q)) - v0).norm(), 1e-15);
    EXPECT_LT((values(wxyz(quat_from_matrix(rotation_matrix(q)))) - wxyz(qv)).norm(), 1e-15);
    const V3 b0(-0.5, 0.2, -0.1);
    const Vec3<Dual> b(Dual(b0(0)), Dual(b0(1)), Dual(b0(2)));
    EXPECT_LT((values(wxyz(shortest_arc(vd, b))) - wxyz(shortest_arc<double>(v0, b0))).norm(),
              1e-15);
    EXPECT_LT(
        (values(so3_right_jacobian(vd) * so3_right_jacobian_inverse(vd)) - M3::Identity()).norm(),
        1e-14);
    EXPECT_LT((values(so3_left_jacobian(vd)) - so3_left_jacobian(v0)).norm(), 1e-15);
    EXPECT_NEAR(angle_between(q, quat_from_rotvec(vd)).v,
                angle_between(qv, quat_from_rotvec<double>(v0)), 1e-15);
    EXPECT_LT((values(jacobian_rotate_wrt_quat(q, vd)) - jacobian_rotate_wrt_quat(qv, v0)).norm(),
              1e-15);
  }
}

}  // namespace
}  // namespace mova
