#pragma once
/// @file
/// @brief Orientation of a whole recording: initialisation, the EKF over every sample and,
///        optionally, the RTS smoother (docs/orientation.md).

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "mova/core/recording.hpp"
#include "mova/core/stationary.hpp"
#include "mova/io/timing.hpp"
#include "mova/orientation/ekf.hpp"
#include "mova/orientation/options.hpp"

namespace mova::orientation {

/// @brief Per-sample flags of OrientationResult::flags (bitwise or).
enum OrientationFlag : std::uint8_t {
  kAccUsed = 1,        ///< accelerometer update applied
  kMagUsed = 2,        ///< magnetometer update applied
  kMagDisturbed = 4,   ///< magnetometer sample rejected as disturbed
  kAtRest = 8,         ///< rest detected, bias updated
  kAccSaturated = 16,  ///< accelerometer sample at the sensor's range, not used
  kGyrSaturated = 32,  ///< gyroscope sample at the sensor's range (orientation unreliable)
};

/// @brief How the filter was started.
struct OrientationInit {
  Eigen::Vector4d q_ns = Eigen::Vector4d(1, 0, 0, 0);  ///< [w x y z] at sample 0
  Eigen::Vector3d gyr_bias = Eigen::Vector3d::Zero();  ///< [rad/s] initial bias
  std::optional<StationarySegment> rest;               ///< the initial rest used, if any
  MagneticReference mag_ref;  ///< magnetometer reference (invalid without one)
};

/// @brief The covariance of the deviation states [η; δb] (thesis 3.2) a filter starts from: the
/// tilt and heading std about the horizontal and vertical axes of o.frame, 1° and 5° after an
/// initial rest, 10° and 20° without one, 0.1° of heading when o.magnetometer is kNone (the
/// heading is then relative to the start); o.bias_initial_std_rad_s on the bias when
/// o.estimate_bias (estimate_orientation replaces it by the rest's own spread after a rest).
[[nodiscard]] Eigen::Matrix<double, 6, 6> initial_covariance(const OrientationOptions& o,
                                                             bool after_rest);

/// @brief Result of estimate_orientation().
struct OrientationResult {
  Eigen::VectorXd t_s;           ///< [s] N time stamps (the recording's)
  Quaternions q_ns;              ///< N×4 [w x y z], rotates sensor coordinates into the nav frame
  Samples3 gyr_bias;             ///< [rad/s] N×3 bias estimate
  Samples3 orientation_std_rad;  ///< [rad] N×3 std of η (nav-frame axes), from P
  std::vector<std::uint8_t> flags;  ///< N OrientationFlag bit sets (from the forward pass)
  OrientationInit init;             ///< initial state
  OrientationOptions options;       ///< settings used (after the fall-backs below)
  bool smoothed = false;            ///< RTS smoother applied
  /// Things the user should know (no initial rest, magnetometer unusable, saturation...).
  std::vector<std::string> warnings;
  /// The contiguous segments, as row ranges of this result: the filter restarted at the start
  /// of each (one segment for a recording without time gaps).
  std::vector<io::SampleSpan> segments;

  /// The summary, also when the rows were streamed (OrientationStream) and the per-sample
  /// members above are empty:
  Eigen::Index row_count = 0;  ///< rows of the result
  /// Rows whose flags contain bit b (flag 1 << b), for count().
  std::array<std::size_t, 8> flag_counts{};
  Eigen::Vector3d final_gyr_bias = Eigen::Vector3d::Zero();  ///< [rad/s] bias of the last row
  /// [s] times of the first and last row of each segment.
  std::vector<std::array<double, 2>> segment_times_s;

  /// @brief Number of samples whose flags contain `flag`.
  [[nodiscard]] std::size_t count(OrientationFlag flag) const;
  /// @brief A few lines: configuration, initialisation, update counts, final bias.
  [[nodiscard]] std::string brief_report() const;
};

/// @brief Orientation of every sample of IMU `imu_index` of a recording (OrientationStream of
///        mova/orientation/stream.hpp fed the recording as one block: a recording read block by
///        block gets the same result from it).
///
/// Initialisation (options.initial_pose): TRIAD on the mean of the first stationary segment
/// when it starts within options.init_rest_max_start_s (the segment's mean gyroscope is the
/// initial bias); else from the first init_fallback_window_s of samples, with a warning and a
/// wide prior. Each sample's dt is its own time step. A recording with gaps longer than
/// options.restart_after_gap_s (and than 5 median periods, see io::contiguous_segments) is
/// estimated segment by segment, the filter restarting after each such gap as at the start; a
/// single sample between two gaps is left out (warned), so the result may have fewer rows than
/// the recording. Samples at an accelerometer's clipping
/// level are not used for the accelerometer update. Without a usable magnetometer (absent,
/// constant, zero) a 9D request runs as 6D with a warning.
/// @param rec recording with gyr [rad/s] and acc [m/s²]; mag in any unit, optional
/// @param options settings (validated)
/// @param imu_index which IMU
/// @throws mova::InputError for a missing gyroscope or accelerometer, raw counts, non-finite
///         samples, fewer than 2 samples; mova::ConfigError for bad options
[[nodiscard]] OrientationResult estimate_orientation(const Recording& rec,
                                                     const OrientationOptions& options = {},
                                                     std::size_t imu_index = 0);

/// @brief BROAD's orientation errors (its broad_utils.py; docs/orientation.md) of one estimate
///        against a reference.
struct OrientationErrors {
  double total_rmse_deg = 0.0;        ///< RMSE of 2·acos(|w|) of q_est ⊙ q_ref*
  double heading_rmse_deg = 0.0;      ///< RMSE of 2·atan(|z/w|)
  double inclination_rmse_deg = 0.0;  ///< RMSE of 2·acos(√(w² + z²))
  std::size_t samples = 0;            ///< samples that counted
};

/// @brief BROAD's metric: errors in the earth frame, q_err = q_est ⊙ q_ref*, heading about the
///        z axis (up in ENU/NWU); rows where the reference is NaN or `mask` is false are skipped.
/// @param q_est N×4 estimate [w x y z]
/// @param q_ref N×4 reference [w x y z]
/// @param mask N flags (empty = all samples)
/// @throws mova::InputError for different lengths or no sample counted
[[nodiscard]] OrientationErrors orientation_errors(const Quaternions& q_est,
                                                   const Quaternions& q_ref,
                                                   const std::vector<bool>& mask = {});

}  // namespace mova::orientation
