// Rotations: every identity checked against an independent reference (Eigen's own quaternion
// algebra, analytic values, or central finite differences for the Jacobians).

#include "mova/core/rotation.hpp"

#include <gtest/gtest.h>

#include <cmath>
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
    // R(q) v = q ⊙ [0 v] ⊙ q*  (methods.md §0)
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
    EXPECT_NEAR(back(1), sy * kPi / 2, 1e-7);
    EXPECT_TRUE(equal_up_to_sign(quat_from_euler(back), q, 1e-8)) << back.transpose();
  }
}

TEST(Rotation, ShortestArc) {
  std::mt19937_64 rng(5);
  for (int i = 0; i < 100; ++i) {
    const V3 a = random_vec(rng).normalized(), b = random_vec(rng).normalized();
    const Qd q = shortest_arc(a, b);
    EXPECT_LT((rotate(q, a) - b).norm(), 1e-14);
    // Shortest: the angle equals acos(a·b) (analytic).
    EXPECT_NEAR(angle_between(Qd::Identity(), q), std::acos(a.dot(b)), 1e-7);
  }
  // Antiparallel, including an axis-aligned case and a near-antiparallel pair.
  for (const V3& a : {V3(1, 0, 0), V3(0, 0, 1), V3(0.3, -0.5, 0.8).normalized().eval()}) {
    const Qd q = shortest_arc<double>(a, -a);
    EXPECT_LT((rotate(q, a) + a).norm(), 1e-14);
    EXPECT_NEAR(angle_between(Qd::Identity(), q), kPi, 1e-14);
  }
  const V3 a = V3::UnitX();
  const V3 b = V3(-1, 1e-7, 0).normalized();
  EXPECT_LT((rotate(shortest_arc(a, b), a) - b).norm(), 1e-8);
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

TEST(Rotation, MeasurementJacobianSignMatchesDeviationDefinition) {
  // methods.md §2: q = exp_q(η/2) ⊙ q̃, prediction R(q)ᵀ v; the analytic Jacobian R(q̃)ᵀ[v×]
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
  // The filter paths must work with non-double scalars (Ceres Jets later); long double stands in.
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
