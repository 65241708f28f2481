#pragma once
/// @file
/// @brief An IMU strapped to a pendulum segment (thesis 7.3, "Measurement models"): the specific
/// force and angular rate it measures, and the segment angles estimated back from it.
///
/// Frames: the navigation frame is NWU with the subject facing north (x forward, y to the
/// subject's left, z up). The sensor's z axis runs up along the segment and its y axis along the
/// joints' rotation axis, so q_ns is a rotation by φ about y and the gyroscope reads (0, φ̇, 0).

#include <Eigen/Core>

#include "mova/core/gravity.hpp"
#include "mova/core/recording.hpp"
#include "mova/orientation/options.hpp"

namespace mova::balance {

/// @brief Where the sensor sits on its segment.
struct ImuMount {
  double along_m = 0.0;   ///< [m] ≥ 0 from the segment's lower joint along the segment
  double normal_m = 0.0;  ///< [m] forward of the segment's axis (sensor x), e.g. on the skin
};

/// @brief Exact specific force and angular rate, in the sensor frame, of an IMU at `mount` on a
/// segment whose lower joint moves with acceleration `joint_acc_n` (NWU, m/s²).
/// @param phi_rad, dphi_rad_s, ddphi_rad_s2 the segment's angle and its derivatives
/// @param joint_acc_n acceleration of the lower joint (zero for the ankle)
/// @param gravity_m_s2 |g|
/// @return (acc [m/s²], gyr [rad/s]) as the two columns of a 3×2 matrix
[[nodiscard]] Eigen::Matrix<double, 3, 2> segment_imu_signals(double phi_rad, double dphi_rad_s,
                                                              double ddphi_rad_s2,
                                                              const ImuMount& mount,
                                                              const Eigen::Vector3d& joint_acc_n,
                                                              double gravity_m_s2);

/// @brief Acceleration (NWU) of the upper joint of a segment of length l.
[[nodiscard]] Eigen::Vector3d joint_acceleration(double phi_rad, double dphi_rad_s,
                                                 double ddphi_rad_s2, double length_m,
                                                 const Eigen::Vector3d& lower_joint_acc_n);

/// @brief Segment angle and rate estimated from one IMU of a recording: the orientation EKF
/// (thesis 3.2, Paper III 7.2.2) gives q_ns; φ is the lean of the sensor's z axis in the plane
/// normal to its y axis (independent of the filter's heading), φ̇ the gyroscope's y reading.
struct SegmentAngles {
  Eigen::VectorXd phi_rad;     ///< N
  Eigen::VectorXd dphi_rad_s;  ///< N
};

/// @brief The EKF settings for a segment IMU of Paper III: 6D (no magnetometer), no rest
/// detection and no bias estimation (the IMUs are calibrated; a swaying body is never at rest),
/// smoothed (offline). The variances are what the update assumes per sample, turned into the
/// filter's densities at the given rate; for the accelerometer it is a tuning value, since the
/// update uses the low-passed specific force (acc_lowpass_tau_s) and must also absorb the
/// segment's own acceleration.
[[nodiscard]] orientation::OrientationOptions segment_orientation_options(
    double rate_hz, double acc_variance_m2_s4 = 1e-2, double gyr_variance_rad2_s2 = 1e-5,
    double gravity_m_s2 = kPendulumGravity);

/// @brief φ̂, φ̇̂ of IMU `imu_index` of `rec` (see SegmentAngles).
/// @throws InputError as estimate_orientation does
[[nodiscard]] SegmentAngles estimate_segment_angles(const Recording& rec, std::size_t imu_index,
                                                    const orientation::OrientationOptions& options);

}  // namespace mova::balance
