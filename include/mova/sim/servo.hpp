#pragma once
/// @file
/// @brief Closed-loop simulation of the position servo of Paper III, 7.4 (docs/balance.md): a DC
/// motor turning a disk, the computer-implemented lead filter (7.17)/(7.18) at Ts = 0.025 s, the
/// optional dead zone and saturation (7.19) on its output, and a multisine voltage disturbance
/// added to the motor input; an IMU on the disk.

#include <Eigen/Core>
#include <cstdint>

#include "mova/control/multisine.hpp"
#include "mova/core/recording.hpp"

namespace mova::sim {

/// @brief Parameters of the servo experiment; defaults reproduce Paper III 7.4.
struct ServoOptions {
  /// DC motor with disk, φ(s)/V(s) = K / (s (τ s + 1)) (armature inductance neglected).
  double motor_gain_rad_s_V = 8.0;      ///< K [rad/(V s)] > 0: steady speed per volt
  double motor_time_constant_s = 0.15;  ///< τ [s] > 0: mechanical time constant of motor + disk
  double voltage_limit_V = 2.5;         ///< the motor's input range ±2.5 V (7.4); > 0
  bool nonlinear = false;               ///< apply the dead zone + saturation h of (7.19)
  double dead_zone_V = 0.02;            ///< u_min (7.19) ≥ 0
  double saturation_V = 0.8;            ///< u_max (7.19) > u_min
  double sample_time_s = 0.025;         ///< controller and recording period Ts [s] (7.18)
  double step_s = 0.001;                ///< [s] RK4 step of the motor; must divide Ts
  Eigen::Index samples = 6802;          ///< N (7.4.1)
  double reference_rad = 0.0;           ///< constant reference r (7.4.1: 0)
  /// Disturbance: 9 frequencies log-spaced 0.2–8 Hz, 0.3 V each, random phases (7.4).
  control::MultisineOptions disturbance{0.2, 8.0, 9, 0.3, 5.0, 1, 0, 1};
  double imu_radius_m = 0.05;                ///< IMU distance from the axis [m] ≥ 0
  double acc_noise_variance_m2_s4 = 1e-2;    ///< per-sample variance (Paper III's) ≥ 0
  double gyr_noise_variance_rad2_s2 = 1e-5;  ///< per-sample variance ≥ 0
  std::uint64_t seed = 1;                    ///< phases of d and the IMU noise

  /// @brief Throws ConfigError naming the violated constraint (including a step that does not
  /// divide the sample time).
  void validate() const;
};

/// @brief The simulated experiment, one row per controller sample.
struct ServoSimulation {
  Eigen::VectorXd t_s;              ///< N time stamps [s], k·Ts
  Eigen::VectorXd phi_rad;          ///< disk angle at the sample instants
  Eigen::VectorXd dphi_rad_s;       ///< disk angular rate
  Eigen::VectorXd u_V;              ///< controller output u(t) (after h when nonlinear)
  Eigen::VectorXd d_V;              ///< disturbance d(t), held over each sample
  Eigen::VectorXd r_rad;            ///< reference
  ImuSamples imu;                   ///< IMU on the disk (sensor z along the vertical motor axis)
  control::Multisine disturbance;   ///< the designed multisine
  double loop_spectral_radius = 0;  ///< of the linear discrete closed loop (< 1: stable)
  ServoOptions options;             ///< the options of the run (servo_recording's notes)
};

/// @brief Runs the servo: at each t_k = k Ts the controller reads φ(t_k), e = r − φ,
/// w(t) = 0.9715 w(t−1) + 0.5064 e(t) − 0.4632 e(t−1) (7.18), u = h(w) (or w), and the motor gets
/// clamp(u + d, ±voltage_limit) held until t_{k+1} (RK4 at step_s).
/// @throws ConfigError for invalid options or an unstable linear loop (the message gives ρ)
[[nodiscard]] ServoSimulation simulate_servo(const ServoOptions& options);

/// @brief The recording of a servo run: one IMU, extra columns phi_rad, dphi_rad_s, u_V, d_V,
/// r_rad (the names `mova identify` reads).
[[nodiscard]] Recording servo_recording(const ServoSimulation& simulation);

}  // namespace mova::sim
