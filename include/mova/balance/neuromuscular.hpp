#pragma once
/// @file
/// @brief Neuromuscular controllers of standing balance (thesis 2.4.2–2.4.3, Paper III 7.3):
/// passive PD (2.34), delayed active PD (2.35) with muscle activation (2.36)–(2.37), the sigmoid
/// input nonlinearity (7.11)–(7.12) and sensory weighting (2.46).
///
/// Sign convention: T = −H φ, so a restoring controller has positive stiffness and the FRF of
/// (2.44) is H(iω) itself (H = K + iωB for a PD controller).

#include <Eigen/Core>
#include <complex>

#include "mova/biomech/pendulum.hpp"

namespace mova::balance {

/// @brief Second-order muscle activation H_act(s) = ω0² / (s² + 2ζω0 s + ω0²), thesis (2.37).
struct ActivationDynamics {
  bool enabled = true;                    ///< false: H_act = 1
  double natural_frequency_rad_s = 16.8;  ///< ω0 > 0 (docs/balance.md: single-segment fit)
  double damping = 0.99;                  ///< ζ > 0

  /// @brief H_act(iω).
  [[nodiscard]] std::complex<double> response(double omega_rad_s) const;
};

/// @brief The input nonlinearity (7.11)–(7.12): g(φ) = Kφ·e^{φ'−b}/(e^{φ'−b} + 1),
/// φ' = |φ|/φ0 · (b − ln(K − 1)). Small angles are under-reported, g(±φ0) = ±φ0, and g → Kφ for
/// large |φ|. Defaults are Paper III's (K = 1.2, b = 5, φ0 = 10°).
struct SigmoidNonlinearity {
  double gain = 1.2;                           ///< K > 1
  double flatness = 5.0;                       ///< b ≥ 0
  double threshold_rad = 0.17453292519943295;  ///< φ0 > 0 [rad] (10°)

  /// @brief Throws ConfigError naming the violated constraint.
  void validate() const;
  /// @brief g(φ) [rad].
  [[nodiscard]] double operator()(double phi_rad) const;
};

/// @brief Sensory weighting (2.46): y = w_vis y_vis + w_ves y_ves + w_pro y_pro.
/// @param weights [w_vis, w_ves, w_pro] (Peterka 2002: they sum to 1 in steady state)
/// @param channels [y_vis, y_ves, y_pro] the three senses' estimates of the same quantity
[[nodiscard]] double sensory_weighting(const Eigen::Vector3d& weights,
                                       const Eigen::Vector3d& channels);

/// @brief The balance controller of Paper III (Engelhart et al. 2016's structure), for the
/// double pendulum with state x = [φ1, φ2, φ̇1, φ̇2] (segment angles from the vertical):
///   T = T_p + T_a,  T_p = −K_p x (2.34, intrinsic: no delay),
///   T_a(s) = −H_act(s) e^{−τ s} K_a x(s) (2.35)–(2.36, reflexive).
/// The active part sees the senses' angles: φ + v (internal noise, 7.3), through the
/// nonlinearity g when `nonlinear` (7.11); velocities are seen as they are.
struct NeuromuscularController {
  Eigen::Matrix<double, 2, 4> passive_gain = Eigen::Matrix<double, 2, 4>::Zero();  ///< K_p
  Eigen::Matrix<double, 2, 4> active_gain = Eigen::Matrix<double, 2, 4>::Zero();   ///< K_a
  double delay_s = 0.0;  ///< τ [s] ≥ 0, neural time delay of the active part
  ActivationDynamics activation;
  bool nonlinear = false;  ///< apply `nonlinearity` to the active part's angles
  SigmoidNonlinearity nonlinearity;

  /// @brief Throws ConfigError naming the violated constraint.
  void validate() const;
  /// @brief The linear controller's FRF H(iω) (2×2, T = −H φ) for ω [rad/s]:
  /// H = K_p,φ + iω K_p,φ̇ + (K_a,φ + iω K_a,φ̇) e^{−iωτ} H_act(iω).
  [[nodiscard]] Eigen::Matrix2cd frequency_response(double omega_rad_s) const;
};

/// @brief K_p of a joint-space PD on the ankle angle φ1 and the hip angle φ2 − φ1:
/// T1 = −k1 φ1 − b1 φ̇1, T2 = −k2 (φ2 − φ1) − b2 (φ̇2 − φ̇1).
[[nodiscard]] Eigen::Matrix<double, 2, 4> joint_pd_gain(double ankle_stiffness_Nm_rad,
                                                        double ankle_damping_Nms_rad,
                                                        double hip_stiffness_Nm_rad,
                                                        double hip_damping_Nms_rad);

/// @brief mova's default balance controller for winter_double_pendulum() (75 kg, 1.80 m).
/// Passive: ankle 40.5 Nm/rad, 68.8 Nms/rad (the single-segment fit of docs/balance.md), hip
/// 20 Nm/rad, 20 Nms/rad. Active: τ = 0.1 s, ω0 = 16.8 rad/s, ζ = 0.99 (ibid.) and
/// K_a = [[831, 266, 348, 123], [129, 256, 92, 83]]. The LQ gain (2.39)–(2.41) of the linearised
/// plant with the passive part (Q = diag(100, 100, 10⁴, 10), R = I) decays at 2 s⁻¹ without
/// delay but at only 0.04 s⁻¹ once delayed by 0.1 s, so K_a was found numerically: the gains
/// that minimise the larger rms segment angle under Paper III's disturbance (computed in the
/// frequency domain at its 27 frequencies) while the delayed loop decays at ≥ 1 s⁻¹ (1.06). Its
/// ankle stiffness 831 Nm/rad is 1.5 × the gravitational stiffness (m1 c1 + m2 l1) g = 560 Nm/rad
/// that it must exceed to hold the body up; the single-segment fit (docs/balance.md) has 943.9
/// Nm/rad against m g h = 611 Nm/rad (1.5 ×).
[[nodiscard]] NeuromuscularController default_balance_controller();

/// @brief A PD controller with no delay or activation (2.34): T = −K_p x.
[[nodiscard]] NeuromuscularController pd_controller(const Eigen::Matrix<double, 2, 4>& gain);

/// @brief Stability of the linear closed loop of a double pendulum and a controller, with its
/// delay: the loop is discretised exactly at a step h (plant, activation, and a delay line of
/// τ/h samples); the spectral radius ρ(h) of the augmented transition matrix gives the slowest
/// decay rate −ln ρ / h, which converges to the continuous loop's at first order in h.
struct LoopStability {
  double spectral_radius = 0;  ///< ρ of the augmented discrete loop at h/2 (< 1: stable)
  double decay_rate_1_s = 0;   ///< slowest decay rate [1/s], extrapolated to h → 0 (> 0: stable)
  [[nodiscard]] bool stable() const { return decay_rate_1_s > 0.0; }
};

/// @brief See LoopStability: ρ at h = step_s and h/2, and Richardson's extrapolation of the
/// decay rate. The nonlinearity is ignored (the linear controller's loop).
/// @throws ConfigError for a delay that is not a multiple of step_s within 1e-9
[[nodiscard]] LoopStability balance_loop_stability(const biomech::DoublePendulum& plant,
                                                   const NeuromuscularController& controller,
                                                   double step_s = 0.005);

}  // namespace mova::balance
