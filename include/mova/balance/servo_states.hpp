#pragma once
/// @file
/// @brief Paper III's servo experiment (7.16): the disk's angle and rate from the IMU on it, the
/// states that identify the servo's controller.

#include <Eigen/Core>

#include "mova/core/recording.hpp"

namespace mova::balance {

/// @brief Paper III's servo identification inputs (7.16) from the IMU on the disk: φ̂, the
/// disk's heading from the orientation EKF (6D: the axis is vertical, so this is the gyroscope
/// integrated with the tilt corrected), unwrapped and starting at `initial_angle_rad`, and φ̇̂,
/// the gyroscope's z reading (the sensor's z along the motor axis, as sim/servo.hpp mounts it).
/// @return N × 2 [φ̂, φ̇̂]
/// @throws InputError as estimate_orientation does
[[nodiscard]] Eigen::MatrixXd estimate_servo_states(const Recording& rec,
                                                    double initial_angle_rad = 0.0);

}  // namespace mova::balance
