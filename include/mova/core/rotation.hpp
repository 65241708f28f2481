#pragma once
/// @file
/// @brief Rotations: unit quaternions, rotation matrices, rotation vectors, Euler angles and the
///        Jacobians an orientation filter needs (thesis 3.1.1; docs/conventions.md).
///
/// Conventions (docs/conventions.md, Quaternions and rotation matrices):
/// - Quaternions are Hamilton, `q = [w x y z]` (scalar first) at every boundary. The type used
///   in the API is `Eigen::Quaternion<T>`, whose four-argument constructor is also `(w, x, y,
///   z)`; its internal storage (`coeffs()` = x y z w) must never be used to exchange data — use
///   to_wxyz() and from_wxyz().
/// - `q_ns` maps sensor-frame vectors to the navigation frame: `v_n = q_ns ⊙ v_s ⊙ q_ns*`, and
///   rotation_matrix(q_ns) = `R(q_ns)` of thesis (3.4) is the matrix of that map. The thesis'
///   `R^{SG}` is `R(q_ns)ᵀ`.
/// - `exp_q(v) = [cos|v|, sin|v| v/|v|]` has no hidden factor ½: the rotation by angle θ about
///   the unit axis n is exp_q(θ/2 · n), and the increment over a sample of length T with angular
///   rate ω is exp_q(T/2 · ω).
/// - A rotation vector `φ = θ n` (angle θ [rad] times the unit axis) maps to exp_q(φ/2).
///
/// Everything is templated on the scalar `T` so that automatic-differentiation scalars (Ceres
/// Jets) pass through: maths functions are called unqualified after `using std::sin; ...` so
/// that argument-dependent lookup finds the scalar's own overloads.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace mova {

/// @brief 3-vector of scalar T.
template <typename T>
using Vec3 = Eigen::Matrix<T, 3, 1>;
/// @brief 4-vector of scalar T; as a quaternion always [w x y z].
template <typename T>
using Vec4 = Eigen::Matrix<T, 4, 1>;
/// @brief 3×3 matrix of scalar T.
template <typename T>
using Mat3 = Eigen::Matrix<T, 3, 3>;
/// @brief Hamilton quaternion of scalar T (construct with `Quat<T>(w, x, y, z)` or from_wxyz()).
template <typename T>
using Quat = Eigen::Quaternion<T>;

/// @brief Quaternion from a 4-vector in scalar-first order.
/// @param wxyz [w x y z], not necessarily unit
template <typename T>
[[nodiscard]] Quat<T> from_wxyz(const Vec4<T>& wxyz) {
  return Quat<T>(wxyz(0), wxyz(1), wxyz(2), wxyz(3));
}

/// @brief The quaternion as a 4-vector in scalar-first order [w x y z].
/// @param q quaternion
template <typename T>
[[nodiscard]] Vec4<T> to_wxyz(const Quat<T>& q) {
  return Vec4<T>(q.w(), q.x(), q.y(), q.z());
}

/// @brief Hamilton product p ⊙ q (apply q first, then p, when both map into the outer frame).
/// @param p left factor
/// @param q right factor
template <typename T>
[[nodiscard]] Quat<T> quat_mul(const Quat<T>& p, const Quat<T>& q) {
  return Quat<T>(p.w() * q.w() - p.x() * q.x() - p.y() * q.y() - p.z() * q.z(),
                 p.w() * q.x() + p.x() * q.w() + p.y() * q.z() - p.z() * q.y(),
                 p.w() * q.y() - p.x() * q.z() + p.y() * q.w() + p.z() * q.x(),
                 p.w() * q.z() + p.x() * q.y() - p.y() * q.x() + p.z() * q.w());
}

/// @brief Conjugate [w, −x, −y, −z]; the inverse of a unit quaternion.
/// @param q quaternion
template <typename T>
[[nodiscard]] Quat<T> conjugate(const Quat<T>& q) {
  return Quat<T>(q.w(), -q.x(), -q.y(), -q.z());
}

/// @brief q / |q|. The caller guarantees q ≠ 0 (checked with MOVA_ENSURE where it matters).
/// @param q quaternion
template <typename T>
[[nodiscard]] Quat<T> normalize(const Quat<T>& q) {
  using std::sqrt;
  const T inv = T(1) / sqrt(q.w() * q.w() + q.x() * q.x() + q.y() * q.y() + q.z() * q.z());
  return Quat<T>(q.w() * inv, q.x() * inv, q.y() * inv, q.z() * inv);
}

/// @brief Cross-product matrix [v×], so that [v×] u = v × u.
/// @param v 3-vector
template <typename T>
[[nodiscard]] Mat3<T> cross_matrix(const Vec3<T>& v) {
  Mat3<T> m;
  m << T(0), -v(2), v(1), v(2), T(0), -v(0), -v(1), v(0), T(0);
  return m;
}

/// @brief Quaternion exponential exp_q(v) = [cos|v|, sin|v| v/|v|] (docs/conventions.md).
///
/// No factor ½ is hidden: the rotation by θ about unit n is exp_q(θ/2 · n). Below |v| = 0.01
/// (the increments of a filter, a correction) the Taylor series to fourth order is used: its
/// remainder, |v|⁶/720 < 1.4e-15, is below double rounding, it needs no sin, cos or sqrt, and it
/// keeps derivatives finite at v = 0.
/// @param v 3-vector [rad] (half the rotation vector)
template <typename T>
[[nodiscard]] Quat<T> exp_q(const Vec3<T>& v) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const T n2 = v.squaredNorm();
  if (n2 < T(1e-4)) {
    const T c = T(1) - n2 * (T(1) / T(2) - n2 * (T(1) / T(24)));
    const T s = T(1) - n2 * (T(1) / T(6) - n2 * (T(1) / T(120)));
    return Quat<T>(c, s * v(0), s * v(1), s * v(2));
  }
  const T n = sqrt(n2);
  const T s = sin(n) / n;
  return Quat<T>(cos(n), s * v(0), s * v(1), s * v(2));
}

/// @brief Quaternion logarithm, the inverse of exp_q(): v with exp_q(v) = ±q and |v| ≤ π/2.
///
/// Returns the shortest representative (the sign of q is chosen so that w ≥ 0). The angle comes
/// from atan2(|xyz|, w), which stays accurate near θ = 0 and θ = π where acos(w) does not.
/// @param q unit quaternion
/// @return 3-vector [rad], half the rotation vector
template <typename T>
[[nodiscard]] Vec3<T> log_q(const Quat<T>& q) {
  using std::atan2;
  using std::sqrt;
  Vec3<T> u(q.x(), q.y(), q.z());
  T w = q.w();
  if (w < T(0)) {
    w = -w;
    u = -u;
  }
  const T n2 = u.squaredNorm();
  if (n2 < T(1e-16)) {
    // atan2(n, w)/n = (1/w)(1 − n²/(3w²) + …) for small n.
    return u * ((T(1) - n2 / (T(3) * w * w)) / w);
  }
  const T n = sqrt(n2);
  return u * (atan2(n, w) / n);
}

/// @brief Quaternion of the rotation vector φ = θ n: exp_q(φ/2).
/// @param rotvec rotation vector [rad], 3-vector
template <typename T>
[[nodiscard]] Quat<T> quat_from_rotvec(const Vec3<T>& rotvec) {
  return exp_q<T>(rotvec / T(2));
}

/// @brief Rotation vector θ n of q, with θ ∈ [0, π] (the shortest rotation).
/// @param q unit quaternion
/// @return rotation vector [rad], 3-vector
template <typename T>
[[nodiscard]] Vec3<T> rotvec_from_quat(const Quat<T>& q) {
  return T(2) * log_q(q);
}

/// @brief Quaternion of the rotation by angle_rad about axis (normalised here).
/// @param axis rotation axis, nonzero 3-vector
/// @param angle_rad rotation angle [rad], right-hand rule
template <typename T>
[[nodiscard]] Quat<T> quat_from_angle_axis(const Vec3<T>& axis, const T& angle_rad) {
  return exp_q<T>(axis.normalized() * (angle_rad / T(2)));
}

/// @brief Rotation matrix R(q) exactly as thesis (3.4), the matrix of v ↦ q ⊙ v ⊙ q*.
/// @param q unit quaternion (for q_ns: R maps sensor-frame vectors to the navigation frame)
// thesis (3.4)
template <typename T>
[[nodiscard]] Mat3<T> rotation_matrix(const Quat<T>& q) {
  const T q1 = q.w(), q2 = q.x(), q3 = q.y(), q4 = q.z();
  Mat3<T> r;
  r << T(2) * q1 * q1 + T(2) * q2 * q2 - T(1), T(2) * (q2 * q3 - q1 * q4),
      T(2) * (q2 * q4 + q1 * q3),  //
      T(2) * (q2 * q3 + q1 * q4), T(2) * q1 * q1 + T(2) * q3 * q3 - T(1),
      T(2) * (q3 * q4 - q1 * q2),  //
      T(2) * (q2 * q4 - q1 * q3), T(2) * (q3 * q4 + q1 * q2),
      T(2) * q1 * q1 + T(2) * q4 * q4 - T(1);
  return r;
}

/// @brief Rotate v by q: R(q) v = q ⊙ v ⊙ q*.
/// @param q unit quaternion
/// @param v 3-vector
template <typename T>
[[nodiscard]] Vec3<T> rotate(const Quat<T>& q, const Vec3<T>& v) {
  return rotation_matrix(q) * v;
}

/// @brief Unit quaternion (w ≥ 0) of a rotation matrix, by Shepperd's method.
///
/// Of the four candidates 4w², 4x², 4y², 4z² (from the trace and the diagonal) the largest is
/// solved for first, so the square root is never taken of a small number; this keeps the result
/// accurate at 180° where the trace method breaks down.
/// @param r proper orthonormal 3×3 matrix
template <typename T>
[[nodiscard]] Quat<T> quat_from_matrix(const Mat3<T>& r) {
  using std::sqrt;
  const T tr = r(0, 0) + r(1, 1) + r(2, 2);
  T w, x, y, z;
  if (tr >= r(0, 0) && tr >= r(1, 1) && tr >= r(2, 2)) {
    const T s = T(2) * sqrt(T(1) + tr);  // = 4w
    w = s / T(4);
    x = (r(2, 1) - r(1, 2)) / s;
    y = (r(0, 2) - r(2, 0)) / s;
    z = (r(1, 0) - r(0, 1)) / s;
  } else if (r(0, 0) >= r(1, 1) && r(0, 0) >= r(2, 2)) {
    const T s = T(2) * sqrt(T(1) + r(0, 0) - r(1, 1) - r(2, 2));  // = 4x
    w = (r(2, 1) - r(1, 2)) / s;
    x = s / T(4);
    y = (r(0, 1) + r(1, 0)) / s;
    z = (r(0, 2) + r(2, 0)) / s;
  } else if (r(1, 1) >= r(2, 2)) {
    const T s = T(2) * sqrt(T(1) - r(0, 0) + r(1, 1) - r(2, 2));  // = 4y
    w = (r(0, 2) - r(2, 0)) / s;
    x = (r(0, 1) + r(1, 0)) / s;
    y = s / T(4);
    z = (r(1, 2) + r(2, 1)) / s;
  } else {
    const T s = T(2) * sqrt(T(1) - r(0, 0) - r(1, 1) + r(2, 2));  // = 4z
    w = (r(1, 0) - r(0, 1)) / s;
    x = (r(0, 2) + r(2, 0)) / s;
    y = (r(1, 2) + r(2, 1)) / s;
    z = s / T(4);
  }
  if (w < T(0)) {
    w = -w;
    x = -x;
    y = -y;
    z = -z;
  }
  return normalize(Quat<T>(w, x, y, z));
}

/// @brief Quaternion of Euler angles in the thesis' z–y–x sequence: q = qx(φx) ⊙ qy(φy) ⊙ qz(φz).
///
/// The matrix is R(q) = Rx(φx) Ry(φy) Rz(φz) (thesis (3.2)): applied to a vector, the rotation
/// about z acts first, then y, then x, all about fixed axes (equivalently: intrinsic x, then the
/// new y, then the newest z; SciPy's `Rotation.from_euler("XYZ", ...)`).
/// @param euler_rad [φx φy φz] = [roll pitch yaw] [rad]
// thesis (3.3)
template <typename T>
[[nodiscard]] Quat<T> quat_from_euler(const Vec3<T>& euler_rad) {
  using std::cos;
  using std::sin;
  const T h(0.5);
  const Quat<T> qx(cos(h * euler_rad(0)), sin(h * euler_rad(0)), T(0), T(0));
  const Quat<T> qy(cos(h * euler_rad(1)), T(0), sin(h * euler_rad(1)), T(0));
  const Quat<T> qz(cos(h * euler_rad(2)), T(0), T(0), sin(h * euler_rad(2)));
  return quat_mul(quat_mul(qx, qy), qz);
}

/// @brief Rotation matrix Rx(φx) Ry(φy) Rz(φz) of thesis (3.2) (the z–y–x sequence).
/// @param euler_rad [φx φy φz] [rad]
// thesis (3.2)
template <typename T>
[[nodiscard]] Mat3<T> matrix_from_euler(const Vec3<T>& euler_rad) {
  using std::cos;
  using std::sin;
  const T cx = cos(euler_rad(0)), sx = sin(euler_rad(0));
  const T cy = cos(euler_rad(1)), sy = sin(euler_rad(1));
  const T cz = cos(euler_rad(2)), sz = sin(euler_rad(2));
  Mat3<T> rx, ry, rz;
  rx << T(1), T(0), T(0), T(0), cx, -sx, T(0), sx, cx;
  ry << cy, T(0), sy, T(0), T(1), T(0), -sy, T(0), cy;
  rz << cz, -sz, T(0), sz, cz, T(0), T(0), T(0), T(1);
  return rx * ry * rz;
}

/// @brief Euler angles [φx φy φz] of the z–y–x sequence of thesis (3.2), inverse of
///        quat_from_euler(): φx, φz ∈ (−π, π], φy ∈ [−π/2, π/2].
///
/// φy = atan2(R(0,2), √(R(0,0)² + R(0,1)²)) and φx = atan2(−R(1,2), R(2,2)); then φz comes from
/// combinations of the second and third rows that stay O(1) at every φy (Day, "Converting a
/// rotation matrix to Euler angles", 2012): c_x R(1,0) + s_x R(2,0) = sin φz and
/// c_x R(1,1) + s_x R(2,1) = cos φz. Near gimbal lock (|φy| → π/2) R(1,2) and R(2,2) are both
/// O(cos φy), so φx is ill-conditioned there, but φz is computed from the φx actually returned
/// and absorbs its error: the returned angles reproduce q to rounding at every distance from lock.
/// At lock itself (cos φy < 1e-15, below which the difference to the true rotation is rounding)
/// only φx ± φz is defined; φz is then set to exactly 0 and φx carries the whole rotation about
/// the common axis.
///
/// Not differentiable at gimbal lock (and its derivatives blow up near it): do not use Euler
/// angles inside a residual or a filter update; use log_q() of a relative rotation instead.
/// @param q unit quaternion
/// @return [φx φy φz] [rad]
// thesis (3.2)-(3.3)
template <typename T>
[[nodiscard]] Vec3<T> euler_from_quat(const Quat<T>& q) {
  using std::atan2;
  using std::cos;
  using std::sin;
  using std::sqrt;
  const Mat3<T> r = rotation_matrix(q);
  // R = Rx Ry Rz has R(0,2) = sin φy, R(0,0) = cos φy cos φz, R(0,1) = −cos φy sin φz,
  // R(1,2) = −sin φx cos φy, R(2,2) = cos φx cos φy.
  const T cy = sqrt(r(0, 0) * r(0, 0) + r(0, 1) * r(0, 1));
  const T phi_y = atan2(r(0, 2), cy);
  if (cy < T(1e-15)) {
    // With φz = 0: R(2,1) = sin φx, R(1,1) = cos φx.
    return Vec3<T>(atan2(r(2, 1), r(1, 1)), phi_y, T(0));
  }
  const T phi_x = atan2(-r(1, 2), r(2, 2));
  const T cx = cos(phi_x), sx = sin(phi_x);
  const T phi_z = atan2(cx * r(1, 0) + sx * r(2, 0), cx * r(1, 1) + sx * r(2, 1));
  return Vec3<T>(phi_x, phi_y, phi_z);
}

/// @brief The shortest rotation q with R(q) a = b: normalize([1 + a·b, a×b]).
///
/// For a·b < 0 the scalar part is computed as |a×b|²/(1 − a·b), equal to 1 + a·b for unit
/// vectors but free of cancellation, and the rounding components of a×b along a and b are
/// removed: an axis tilted by δ towards a maps a off b by ~2δ, and rounding alone tilts it by
/// ~1e-16/ε at an angle ε from antiparallel. With both, |R(q) a − b| stays at rounding level
/// (~1e-16) for every ε. Only when a×b is exactly zero (exactly antiparallel, every rotation by
/// π about an axis perpendicular to a qualifies) is the axis perpendicular to a along a's
/// smallest component used.
/// @param a unit 3-vector (normalised here)
/// @param b unit 3-vector (normalised here)
template <typename T>
[[nodiscard]] Quat<T> shortest_arc(const Vec3<T>& a, const Vec3<T>& b) {
  using std::abs;
  const Vec3<T> an = a.normalized();
  const Vec3<T> bn = b.normalized();
  const T d = an.dot(bn);
  Vec3<T> c = an.cross(bn);
  if (d >= T(0)) {
    return normalize(Quat<T>(T(1) + d, c(0), c(1), c(2)));
  }
  c -= c.dot(an) * an;
  c -= c.dot(bn) * bn;
  const T c2 = c.squaredNorm();
  if (c2 > T(0)) {
    // (1 + d)(1 − d) = 1 − d² = |a×b|² for unit a, b.
    return normalize(Quat<T>(c2 / (T(1) - d), c(0), c(1), c(2)));
  }
  Vec3<T> other = Vec3<T>::Zero();
  if (abs(an(0)) <= abs(an(1)) && abs(an(0)) <= abs(an(2))) {
    other(0) = T(1);
  } else if (abs(an(1)) <= abs(an(2))) {
    other(1) = T(1);
  } else {
    other(2) = T(1);
  }
  const Vec3<T> axis = an.cross(other).normalized();
  return Quat<T>(T(0), axis(0), axis(1), axis(2));
}

/// @brief Angle of the rotation q1* ⊙ q2 that takes q1 to q2, in [0, π], independent of signs.
///
/// Not differentiable where the angle is zero (it behaves like |x| there, and the derivative of
/// the norm of the vector part is 0/0): do not use it inside a residual or as a cost; use
/// log_q(q1* ⊙ q2), which is smooth at zero, instead.
/// @param q1 unit quaternion
/// @param q2 unit quaternion
/// @return angle [rad]
template <typename T>
[[nodiscard]] T angle_between(const Quat<T>& q1, const Quat<T>& q2) {
  using std::abs;
  using std::atan2;
  using std::sqrt;
  const Quat<T> d = quat_mul(conjugate(q1), q2);
  const T n = sqrt(d.x() * d.x() + d.y() * d.y() + d.z() * d.z());
  return T(2) * atan2(n, abs(d.w()));
}

/// @brief True when q1 and q2 are the same rotation: min(|q1 − q2|, |q1 + q2|) ≤ tol.
/// @param q1 quaternion
/// @param q2 quaternion
/// @param tol tolerance on the 4-vector distance (≈ half the angle [rad] for small errors)
template <typename T>
[[nodiscard]] bool equal_up_to_sign(const Quat<T>& q1, const Quat<T>& q2, const T& tol) {
  const Vec4<T> a = to_wxyz(q1);
  const Vec4<T> b = to_wxyz(q2);
  return (a - b).norm() <= tol || (a + b).norm() <= tol;
}

namespace detail {
/// Coefficients a = (1 − cos θ)/θ² and b = (θ − sin θ)/θ³ of the SO(3) Jacobians, with series
/// below θ = 1e-4. a is computed as 2 sin²(θ/2)/θ², which has no cancellation: 1 − cos θ would
/// carry an absolute error ~1e-16, i.e. a relative error ~2e-16/θ² (2e-8 just above the switch)
/// and ~1e-16/θ in a [φ×]. b's closed form does lose relative accuracy (~6e-16/θ²), but it
/// multiplies [φ×]² = O(θ²), so its contribution to the Jacobian stays accurate to ~1e-16.
template <typename T>
void so3_jacobian_coefficients(const Vec3<T>& phi, T& a, T& b) {
  using std::sin;
  using std::sqrt;
  const T t2 = phi.squaredNorm();
  if (t2 < T(1e-8)) {
    a = T(0.5) - t2 / T(24);
    b = T(1) / T(6) - t2 / T(120);
    return;
  }
  const T t = sqrt(t2);
  const T sh = sin(t / T(2));
  a = T(2) * sh * sh / t2;
  b = (t - sin(t)) / (t2 * t);
}

/// Coefficient 1/θ² − cot(θ/2)/(2θ) of the inverse Jacobians (series below θ = 1e-4). The
/// cot form stays finite at θ = π where (1 + cos θ)/(2θ sin θ) is 0/0.
template <typename T>
T so3_inverse_jacobian_coefficient(const Vec3<T>& phi) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const T t2 = phi.squaredNorm();
  if (t2 < T(1e-8)) {
    return T(1) / T(12) + t2 / T(720);
  }
  const T t = sqrt(t2);
  const T half = t / T(2);
  return T(1) / t2 - cos(half) / (sin(half) * T(2) * t);
}
}  // namespace detail

/// @brief Right Jacobian of SO(3): exp_q((φ + δ)/2) ≈ exp_q(φ/2) ⊙ exp_q(J_r(φ) δ / 2).
///
/// J_r = I − (1 − cos θ)/θ² [φ×] + (θ − sin θ)/θ³ [φ×]², θ = |φ|.
/// @param phi rotation vector [rad], 3-vector
template <typename T>
[[nodiscard]] Mat3<T> so3_right_jacobian(const Vec3<T>& phi) {
  T a, b;
  detail::so3_jacobian_coefficients(phi, a, b);
  const Mat3<T> k = cross_matrix(phi);
  return Mat3<T>::Identity() - a * k + b * k * k;
}

/// @brief Left Jacobian of SO(3): exp_q((φ + δ)/2) ≈ exp_q(J_l(φ) δ / 2) ⊙ exp_q(φ/2);
///        J_l(φ) = J_r(−φ) = J_r(φ)ᵀ.
/// @param phi rotation vector [rad], 3-vector
template <typename T>
[[nodiscard]] Mat3<T> so3_left_jacobian(const Vec3<T>& phi) {
  T a, b;
  detail::so3_jacobian_coefficients(phi, a, b);
  const Mat3<T> k = cross_matrix(phi);
  return Mat3<T>::Identity() + a * k + b * k * k;
}

/// @brief Inverse of so3_right_jacobian(): I + ½[φ×] + (1/θ² − cot(θ/2)/(2θ)) [φ×]².
/// @param phi rotation vector [rad], |φ| < 2π (singular at 2π), 3-vector
template <typename T>
[[nodiscard]] Mat3<T> so3_right_jacobian_inverse(const Vec3<T>& phi) {
  const Mat3<T> k = cross_matrix(phi);
  return Mat3<T>::Identity() + T(0.5) * k + detail::so3_inverse_jacobian_coefficient(phi) * k * k;
}

/// @brief Inverse of so3_left_jacobian(): I − ½[φ×] + (1/θ² − cot(θ/2)/(2θ)) [φ×]².
/// @param phi rotation vector [rad], |φ| < 2π, 3-vector
template <typename T>
[[nodiscard]] Mat3<T> so3_left_jacobian_inverse(const Vec3<T>& phi) {
  const Mat3<T> k = cross_matrix(phi);
  return Mat3<T>::Identity() - T(0.5) * k + detail::so3_inverse_jacobian_coefficient(phi) * k * k;
}

/// @brief Measurement Jacobian of the orientation-deviation EKF (docs/orientation.md):
///        d/dη R(exp_q(η/2) ⊙ q̃)ᵀ v at η = 0, which is R(q̃)ᵀ [v×].
///
/// The deviation η is expressed in the navigation frame (q_ns = exp_q(η/2) ⊙ q̃_ns); v is a
/// navigation-frame vector (g_up, m_n) and R(q)ᵀ v its prediction in the sensor frame.
/// @param q_ns linearisation point q̃_ns, unit quaternion
/// @param v_n navigation-frame vector, 3-vector
/// @return 3×3 Jacobian [unit of v per rad]
template <typename T>
[[nodiscard]] Mat3<T> jacobian_nav_to_sensor_wrt_deviation(const Quat<T>& q_ns,
                                                           const Vec3<T>& v_n) {
  return rotation_matrix(q_ns).transpose() * cross_matrix(v_n);
}

/// @brief Jacobian of R(q) v of thesis (3.4) with respect to the four components [w x y z] of q,
///        treated as independent (no unit-norm constraint).
/// @param q quaternion
/// @param v 3-vector
/// @return 3×4 matrix, columns d/dw, d/dx, d/dy, d/dz
// derivative of thesis (3.4)
template <typename T>
[[nodiscard]] Eigen::Matrix<T, 3, 4> jacobian_rotate_wrt_quat(const Quat<T>& q, const Vec3<T>& v) {
  const T w = q.w(), x = q.x(), y = q.y(), z = q.z();
  const Vec3<T> u(x, y, z);
  Eigen::Matrix<T, 3, 4> j;
  // dR/dw = 2 (2w I + [u×]);  dR/dx, dR/dy, dR/dz from differentiating (3.4) entrywise.
  j.col(0) = T(2) * (T(2) * w * v + u.cross(v));
  Mat3<T> dx, dy, dz;
  dx << T(2) * x, y, z, y, T(0), -w, z, w, T(0);
  dy << T(0), x, w, x, T(2) * y, z, -w, z, T(0);
  dz << T(0), -w, x, w, T(0), y, x, y, T(2) * z;
  j.col(1) = T(2) * dx * v;
  j.col(2) = T(2) * dy * v;
  j.col(3) = T(2) * dz * v;
  return j;
}

}  // namespace mova
