#pragma once
/// @file
/// @brief Closed-loop simulation of standing balance, Paper III 7.3 (docs/balance.md): the
/// inverted double pendulum, the neuromuscular controller with its delay and muscle activation,
/// the two-channel multisine disturbance d added to the joint torques, the internal noise v on
/// the controller's senses, and one IMU on each segment.

#include <Eigen/Core>
#include <cstdint>

#include "mova/balance/neuromuscular.hpp"
#include "mova/balance/segment_imu.hpp"
#include "mova/biomech/pendulum.hpp"
#include "mova/control/multisine.hpp"
#include "mova/control/noise.hpp"
#include "mova/core/recording.hpp"

namespace mova::sim {

/// @brief Parameters of the balance experiment; the defaults are Paper III's.
struct BalanceOptions {
  biomech::DoublePendulumParameters body = biomech::winter_double_pendulum();
  balance::NeuromuscularController controller = balance::default_balance_controller();
  /// Integrate the linearised plant (2.25), as Paper III's Simulink model did (7.3), or the
  /// nonlinear (2.19). Under Paper III's disturbance the segments sway 7.6° and 19° rms (see
  /// docs/balance.md), where the two differ by a few per cent.
  bool linear_plant = true;
  double duration_s = 80.0;     ///< [s] > 0 (7.3: 80 s, four periods of 0.05 Hz)
  double sample_time_s = 0.01;  ///< Ts [s] of the recording (7.3)
  double step_s = 0.001;        ///< [s] RK4 step (docs/balance.md: ≥ 1 kHz); must divide Ts
  double max_delay_s = 0.5;     ///< [s] length of the delay line; the controller's τ must fit
  /// d: 27 frequencies log-spaced 0.05–5 Hz, 10 Nm each, period 20 s, 2 channels, d2 inverted
  /// after two periods (7.3). Its seed is replaced by `seed`.
  control::MultisineOptions disturbance{0.05, 5.0, 27, 10.0, 20.0, 2, 2, 1};
  /// v: white, 5·10⁻³ rad² per sample, through 1/(s + 1) (7.3); added to both sensed angles.
  control::LowpassNoiseOptions internal_noise{5e-3, 1.0, 1.0};
  double internal_noise_sample_time_s = 0.01;  ///< [s] v is drawn and held at this period
                                               ///< (Paper III's Ts), whatever sample_time_s
  balance::ImuMount imu_legs{0.45, 0.06};      ///< on the thigh, 0.45 m above the ankle
  balance::ImuMount imu_trunk{0.30, 0.12};     ///< on the chest, 0.30 m above the hip
  double acc_noise_variance_m2_s4 = 1e-2;      ///< per sample (7.3) ≥ 0
  double gyr_noise_variance_rad2_s2 = 1e-5;    ///< per sample (7.3) ≥ 0
  Eigen::Vector2d initial_phi_rad = Eigen::Vector2d::Zero();  ///< [rad] a lean at t = 0 (at
                                                              ///< rest; upright before t = 0)
  double fall_angle_rad =
      1.5707963267948966;  ///< [rad] a segment beyond this (horizontal) has fallen: error
  std::uint64_t seed = 1;  ///< phases of d, v and the IMU noise

  /// @brief Throws ConfigError naming the violated constraint: step not dividing Ts, a delay
  /// shorter than one step (but not 0) or longer than max_delay_s, bad body or controller.
  void validate() const;
};

/// @brief The simulated experiment at the recording rate.
struct BalanceSimulation {
  Eigen::VectorXd t_s;                                      ///< N = duration/Ts + 1 time stamps [s]
  Eigen::Matrix<double, Eigen::Dynamic, 2> phi_rad;         ///< true segment angles
  Eigen::Matrix<double, Eigen::Dynamic, 2> dphi_rad_s;      ///< true angular rates
  Eigen::Matrix<double, Eigen::Dynamic, 2> torque_Nm;       ///< controller torques T = T_p + T_a
  Eigen::Matrix<double, Eigen::Dynamic, 2> disturbance_Nm;  ///< d (the plant gets T + d)
  Eigen::Matrix<double, Eigen::Dynamic, 2> internal_noise_rad;  ///< v
  ImuSamples imu_legs;                                          ///< acc, gyr of the IMU on link 1
  ImuSamples imu_trunk;                                         ///< acc, gyr of the IMU on link 2
  control::Multisine disturbance;                               ///< the designed d
  balance::LoopStability stability;  ///< of the linear loop with its delay
};

/// @brief Runs the experiment (fixed-step RK4 with a delay line interpolated linearly between
/// steps; d evaluated exactly, v held over each sample).
/// @throws ConfigError for invalid options, a linear loop that is unstable (the message gives
/// its growth rate), or a body that falls or whose state stops being finite (time and angle)
[[nodiscard]] BalanceSimulation simulate_balance(const BalanceOptions& options);

/// @brief The recording of a balance run: IMUs 1 (legs) and 2 (trunk) and the extra columns
/// phi1_rad, phi2_rad, dphi1_rad_s, dphi2_rad_s, T1_Nm, T2_Nm, d1_Nm, d2_Nm, v1_rad, v2_rad.
[[nodiscard]] Recording balance_recording(const BalanceSimulation& simulation,
                                          const BalanceOptions& options);

}  // namespace mova::sim
