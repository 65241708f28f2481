#pragma once
/// @file
/// @brief Inverted single and double pendulum models of standing balance (thesis chapter 2):
/// equations of motion M(φ)φ̈ + C(φ, φ̇)φ̇ + G(φ) = D T (2.17), the nonlinear state-space form
/// (2.19), its linearisation (2.21)–(2.30), and segment parameters from an anthropometric table.
///
/// Angles φ_i are measured from the upright vertical, positive when the segment leans forward;
/// the links move in the sagittal plane. Joint torques T act as in (2.18): T1 at the ankle on
/// the legs, T2 at the hip on the trunk and, opposite, on the legs.

#include <Eigen/Core>

#include "mova/control/lti.hpp"
#include "mova/core/gravity.hpp"

namespace mova::biomech {

/// @brief One rigid link of an inverted pendulum.
struct Segment {
  double mass_kg = 0;        ///< m > 0
  double length_m = 0;       ///< l > 0, from its lower joint to its upper joint
  double com_m = 0;          ///< c [m] in (0, l]: distance from the lower joint to the CoM
  double inertia_kg_m2 = 0;  ///< I ≥ 0 about the CoM, for rotation in the sagittal plane
};

/// @brief Parameters of the inverted single pendulum (2.3)–(2.7).
struct SinglePendulumParameters {
  Segment body;                            ///< everything above the ankle, lumped
  double gravity_m_s2 = kPendulumGravity;  ///< [m/s²] g > 0 (9.81: core/gravity.hpp)

  /// @brief Throws ConfigError naming the violated constraint.
  void validate() const;
};

/// @brief Parameters of the inverted double pendulum (2.8)–(2.16): legs (ankle → hip) and
/// head-arms-trunk (hip → shoulder).
struct DoublePendulumParameters {
  Segment legs;   ///< link 1: both legs, ankle to hip (feet fixed to the floor)
  Segment trunk;  ///< link 2: head, arms and trunk (HAT) above the hip
  double gravity_m_s2 = kPendulumGravity;  ///< [m/s²] g > 0 (9.81: core/gravity.hpp)

  /// @brief Throws ConfigError naming the violated constraint.
  void validate() const;
};

/// @brief Segment parameters of an adult from Winter, "Biomechanics and Motor Control of Human
/// Movement", 4th ed. (2009), Table 4.1 (Dempster's cadaver data): joint heights as fractions of
/// the body height (ankle 0.039 H, knee 0.285 H, hip 0.530 H, shoulder 0.818 H), segment masses
/// as fractions of the body mass (thigh 0.100, shank 0.0465, HAT 0.678), CoM positions and radii
/// of gyration as fractions of segment length (thigh 0.433/0.323, shank 0.433/0.302 from the
/// proximal joint; HAT 0.626/0.496 from the hip). Legs = two thighs and two shanks; the feet
/// (2·0.0145 M) stay on the floor and are not part of the pendulum.
/// @param body_mass_kg M > 0 (default 75 kg)
/// @param height_m H > 0 (default 1.80 m)
/// For the default subject: legs 21.98 kg, l1 = 0.884 m, c1 = 0.553 m, I1 = 1.36 kg m²;
/// trunk 50.85 kg, l2 = 0.518 m, c2 = 0.325 m, I2 = 3.36 kg m².
[[nodiscard]] DoublePendulumParameters winter_double_pendulum(double body_mass_kg = 75.0,
                                                              double height_m = 1.80);

/// @brief The single-segment set of Peterka-type fits (docs/balance.md: J = 66 kg m² about the
/// ankle, m = 75 kg, CoM height 0.83 m): body.inertia_kg_m2 = J − m c² about the CoM.
[[nodiscard]] SinglePendulumParameters typical_single_pendulum();

/// @brief Inverted single pendulum (mc² + I)φ̈ − m g c sin φ = T, thesis (2.7) with D = 1.
class SinglePendulum {
 public:
  explicit SinglePendulum(const SinglePendulumParameters& parameters);

  /// @brief Angular acceleration φ̈ [rad/s²] for angle φ [rad] and ankle torque T [Nm].
  [[nodiscard]] double acceleration(double phi_rad, double torque_Nm) const;
  /// @brief Linearisation (2.25)–(2.30) at φ0 (the upright φ0 = 0 by default): state [φ, φ̇],
  /// input T.
  [[nodiscard]] control::LinearSystem linearise(double phi0_rad = 0.0) const;
  [[nodiscard]] const SinglePendulumParameters& parameters() const { return p_; }

 private:
  SinglePendulumParameters p_;
};

/// @brief Inverted double pendulum, thesis (2.16)–(2.19).
class DoublePendulum {
 public:
  explicit DoublePendulum(const DoublePendulumParameters& parameters);

  /// @brief M(φ) of (2.16) [kg m²].
  [[nodiscard]] Eigen::Matrix2d mass_matrix(const Eigen::Vector2d& phi_rad) const;
  /// @brief C(φ, φ̇) of (2.16) [kg m²/s]; C(φ, φ̇)φ̇ holds the centrifugal terms.
  [[nodiscard]] Eigen::Matrix2d coriolis_matrix(const Eigen::Vector2d& phi_rad,
                                                const Eigen::Vector2d& dphi_rad_s) const;
  /// @brief G(φ) of (2.16) [Nm] (gravity; negative for a forward lean: it pulls the body down).
  [[nodiscard]] Eigen::Vector2d gravity_torque(const Eigen::Vector2d& phi_rad) const;
  /// @brief D of (2.18).
  [[nodiscard]] static Eigen::Matrix2d input_matrix();
  /// @brief φ̈ = M⁻¹(D T − C φ̇ − G), the second row of (2.19) [rad/s²].
  [[nodiscard]] Eigen::Vector2d acceleration(const Eigen::Vector2d& phi_rad,
                                             const Eigen::Vector2d& dphi_rad_s,
                                             const Eigen::Vector2d& torque_Nm) const;
  /// @brief Linearisation (2.24)–(2.30) around z0 = (φ0, φ̇0, φ̈0, T0) (the upright z0 = 0 by
  /// default): state x = [φ1, φ2, φ̇1, φ̇2], input T = [T1, T2] (deviations from z0).
  [[nodiscard]] control::LinearSystem linearise(
      const Eigen::Vector2d& phi0_rad = Eigen::Vector2d::Zero(),
      const Eigen::Vector2d& dphi0_rad_s = Eigen::Vector2d::Zero(),
      const Eigen::Vector2d& ddphi0_rad_s2 = Eigen::Vector2d::Zero()) const;
  [[nodiscard]] const DoublePendulumParameters& parameters() const { return p_; }

 private:
  DoublePendulumParameters p_;
  double a_, b_, e_;  // M = [[a, b cos(φ1−φ2)], [b cos(φ1−φ2), e]]
  double g1_, g2_;    // G = −[g1 sin φ1, g2 sin φ2]
};

}  // namespace mova::biomech
