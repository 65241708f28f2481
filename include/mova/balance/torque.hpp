#pragma once
/// @file
/// @brief Paper III's identification data from two IMUs (7.10): the segment states ŷ from the
/// IMUs' orientation estimates, and the joint torques T̂ by inverse dynamics (7.13)–(7.15).

#include <Eigen/Core>

#include "mova/biomech/pendulum.hpp"
#include "mova/core/recording.hpp"
#include "mova/sysid/inverse_dynamics.hpp"

namespace mova::balance {

/// @brief Options of estimate_balance_torque().
struct BalanceTorqueOptions {
  biomech::DoublePendulumParameters body = biomech::winter_double_pendulum();  ///< plant model
  sysid::TorqueEstimationOptions solver;  ///< λ and windows of (7.14)
  /// Per-sample accelerometer variance the EKF assumes [m²/s⁴], a tuning value: it must cover
  /// the sensors' 1e-2 (7.3) and the mounting point's own acceleration, which a tilt filter
  /// treats as noise. On the simulated Paper III run (docs/balance.md, Torques from the IMUs)
  /// the sensors' 1e-2 leaves the leg angle 1.7° off, 4 leaves 0.48°, 25 or 100 hardly differ.
  double acc_noise_variance_m2_s4 = 4.0;
  double gyr_noise_variance_rad2_s2 = 1e-5;  ///< per-sample, for the EKF
};

/// @brief ŷ and T̂ of a balance recording.
struct BalanceTorqueResult {
  Eigen::MatrixXd states;          ///< N × 4 ŷ = [φ̂1, φ̂2, φ̇̂1, φ̇̂2]
  sysid::TorqueEstimate estimate;  ///< û and T̂ = û − d
  control::DiscreteSystem model;   ///< F, G of (7.13): the linearised plant, ZOH at Ts
  double sample_time_s = 0;        ///< Ts [s]
};

/// @brief From a two-IMU recording (IMU 1 on the legs, IMU 2 on the trunk, axes as in
/// balance/segment_imu.hpp) with the known disturbance in columns d1_Nm, d2_Nm.
/// @throws InputError for a recording without two IMUs or without d1_Nm/d2_Nm (what to add),
///         irregular time stamps (the sample), non-finite samples
[[nodiscard]] BalanceTorqueResult estimate_balance_torque(const Recording& rec,
                                                          const BalanceTorqueOptions& options = {});

}  // namespace mova::balance
