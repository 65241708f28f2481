#pragma once
/// @file
/// @brief The simulator (docs/simulator.md): trajectory → true specific force, angular rate and
///        magnetic field in the sensor frame → sensor errors → a Recording with ground truth.
///
/// Measurement models (thesis (3.6)–(3.8), with the errors of (3.31)), per sample k:
/// - f_s = R(q_ns)ᵀ (a_n + g_up),  y_a = D_a f_s + b_a(k) + e_a
/// - ω_s from the trajectory,        y_ω = D_ω ω_s + b_ω(k) + e_ω
/// - m_s = R(q_ns)ᵀ (m_n + d_n(t)),  y_m = D_m m_s + b_m(k) + e_m  (D_m soft iron, b_m hard iron)
/// with white Gaussian e, a bias b(k) that may follow a random walk, the output clipped to
/// ±range, and then samples removed where dropouts occur (the time stamps keep the gaps).
///
/// Determinism: one std::mt19937_64 seeded with SimulationOptions::seed draws, for every sample
/// and in a fixed order, the noise of acc, gyr, mag, the bias steps and the dropout draw, whether
/// or not the sample is later dropped. The same seed and options give a bit-identical recording
/// with the same build (std::normal_distribution is implementation-defined across libraries).
///
/// Validation: every option must be finite (the only infinity accepted is TriadErrors::range,
/// meaning no saturation), the trajectory's duration too, and the recording may have at most
/// kMaxSimulationSamples samples; each violation throws ConfigError naming the option and a fix.

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <string_view>
#include <vector>

#include "mova/core/frames.hpp"
#include "mova/core/recording.hpp"
#include "mova/sim/trajectory.hpp"

namespace mova::sim {

/// @brief Most samples simulate() produces, floor(duration_s · rate_hz) + 1 ≤ 1e9. Each sample
///        takes ~310 bytes (recording and ground truth), so even the cap is ~310 GB: the cap
///        guards the conversion to an index, and memory is usually the tighter limit.
inline constexpr double kMaxSimulationSamples = 1e9;

/// @brief Errors of one three-axis sensor: y = D x + b + e, clipped to ±range.
///
/// Units are those of the sensor: m/s² (accelerometer), rad/s (gyroscope), µT (magnetometer).
struct TriadErrors {
  Eigen::Matrix3d gain = Eigen::Matrix3d::Identity();  ///< D: scale factors (diagonal) and
                                                       ///< misalignment (off-diagonal), [1]
  Eigen::Vector3d bias = Eigen::Vector3d::Zero();      ///< [unit] b at t = 0 (hard iron for mag)
  Eigen::Vector3d noise_density = Eigen::Vector3d::Zero();  ///< [unit/√Hz] white noise, ≥ 0;
                                                            ///< per-sample std = density·√rate
  Eigen::Vector3d bias_random_walk = Eigen::Vector3d::Zero();  ///< [unit/√s] bias drift, ≥ 0;
                                                               ///< per-sample step std = rw·√T
  double range = std::numeric_limits<double>::infinity();  ///< [unit] saturation |y| ≤ range, > 0

  /// @brief Per-sample noise standard deviation [unit] at a sampling rate.
  /// @param rate_hz sampling rate [Hz], > 0
  [[nodiscard]] Eigen::Vector3d noise_std(double rate_hz) const;
  /// @brief Throws ConfigError naming the sensor and the violated constraint.
  /// @param sensor "acc", "gyr" or "mag", used in the message
  void validate(std::string_view sensor) const;
};

/// @brief Errors of an IMU (accelerometer, gyroscope, magnetometer).
struct SensorModel {
  TriadErrors acc;  ///< accelerometer [m/s²]
  TriadErrors gyr;  ///< gyroscope [rad/s]
  TriadErrors mag;  ///< magnetometer [µT]

  /// @brief Perfect sensors: D = I, b = 0, no noise, no saturation.
  [[nodiscard]] static SensorModel ideal();
  /// @brief A consumer MEMS IMU, MPU-6500/9250-like (data-sheet orders of magnitude):
  ///        acc 300 µg/√Hz, ±16 g, bias ~10 mg, scale errors ≤ 1 %, misalignment ~0.3°;
  ///        gyro 0.01 °/s/√Hz, ±2000 °/s, bias ~1 °/s, bias random walk 2e-5 rad/s/√s;
  ///        mag (AK8963-like) 0.015 µT/√Hz, ±4900 µT, hard iron ~10 µT, soft iron ≤ 3 %.
  [[nodiscard]] static SensorModel mems();
  /// @brief Throws ConfigError naming the sensor and the violated constraint.
  void validate() const;
};

/// @brief A time interval [start_s, end_s).
struct TimeInterval {
  double start_s = 0.0;  ///< [s], finite
  double end_s = 0.0;    ///< [s], finite, > start_s
  /// @brief True when start_s ≤ t < end_s (half-open).
  /// @param t_s time [s]
  [[nodiscard]] bool contains(double t_s) const { return t_s >= start_s && t_s < end_s; }
};

/// @brief An extra magnetic field added in the navigation frame during an interval (e.g. a
///        steel object near the sensor), switched on and off abruptly.
struct MagneticDisturbance {
  TimeInterval interval;                                 ///< when it is present
  Eigen::Vector3d field_n_uT = Eigen::Vector3d::Zero();  ///< [µT] added field, nav frame
};

/// @brief Everything simulate() needs besides the trajectory.
struct SimulationOptions {
  double rate_hz = 100.0;                  ///< [Hz] sampling rate, finite, > 0
  NavFrame frame = NavFrame::kEnu;         ///< navigation frame of q_ns, positions and fields
  double gravity_m_s2 = kStandardGravity;  ///< [m/s²] |g|, finite, > 0
  double field_strength_uT = 50.0;         ///< [µT] |m_n|, finite, > 0
  double dip_deg = 65.0;  ///< [deg] inclination of m_n below horizontal, [−90, 90]
  std::vector<MagneticDisturbance> disturbances;  ///< magnetic disturbances, may overlap
  SensorModel sensor = SensorModel::mems();       ///< sensor errors
  bool with_mag = true;                           ///< false: the recording has no magnetometer
  std::vector<TimeInterval> dropouts;             ///< samples with t in an interval are removed
  double dropout_probability = 0.0;  ///< [1] each sample is also lost at random, [0, 1)
  std::uint64_t seed = 1;            ///< seed of the random number generator

  /// @brief Throws ConfigError naming the violated constraint.
  void validate() const;
};

/// @brief Ground truth, one row per sample of the recording (dropped samples removed).
struct GroundTruth {
  Eigen::Matrix<double, Eigen::Dynamic, 4> q_ns;  ///< N×4 orientation [w x y z], sensor → nav
  Samples3 gyr;                                   ///< N×3 [rad/s] true angular rate, sensor frame
  Samples3 acc;       ///< N×3 [m/s²] true specific force, sensor frame
  Samples3 mag;       ///< N×3 [µT] true magnetic field (with disturbances), sensor frame
  Samples3 position;  ///< N×3 [m] position, navigation frame
  Samples3 velocity;  ///< N×3 [m/s] velocity, navigation frame
  Samples3 acc_bias;  ///< N×3 [m/s²] accelerometer bias b_a at each sample
  Samples3 gyr_bias;  ///< N×3 [rad/s] gyroscope bias b_ω at each sample
  Samples3 mag_bias;  ///< N×3 [µT] magnetometer bias b_m (hard iron) at each sample
  Eigen::VectorXd mag_disturbed;  ///< N, 1 where a magnetic disturbance is present, else 0
};

/// @brief A simulated recording with everything that produced it.
struct SimulatedRecording {
  Recording recording;              ///< what a real sensor would give (one IMU)
  GroundTruth truth;                ///< the true values at the recording's time stamps
  SensorModel sensor;               ///< the sensor errors used
  NavFrame frame = NavFrame::kEnu;  ///< navigation frame
  Eigen::Vector3d g_up_n = Eigen::Vector3d::Zero();  ///< [m/s²] specific force at rest, nav frame
  Eigen::Vector3d m_n = Eigen::Vector3d::Zero();     ///< [µT] undisturbed field, nav frame
  Eigen::Vector3d acc_noise_std = Eigen::Vector3d::Zero();  ///< [m/s²] per-sample std used
  Eigen::Vector3d gyr_noise_std = Eigen::Vector3d::Zero();  ///< [rad/s] per-sample std used
  Eigen::Vector3d mag_noise_std = Eigen::Vector3d::Zero();  ///< [µT] per-sample std used
  std::uint64_t seed = 0;                                   ///< seed used
  /// Scenario-specific ground truth (e.g. the phone task's tremor, mova/sim/phone_task.hpp),
  /// one value per sample; truth_columns() appends these after the common ones
  std::vector<ExtraColumn> extra_truth;
};

/// @brief Sample a trajectory at rate_hz from t = 0 to its duration and apply the sensor model.
/// @param trajectory pose over time
/// @param options sampling, frame, field, sensor errors, dropouts, seed
/// @return recording (t_s[k] = k / rate_hz, minus dropped samples) and ground truth
/// @throws ConfigError for invalid options, a trajectory without a finite duration_s > 0, more
///         than kMaxSimulationSamples samples, or a trajectory state that is not finite
[[nodiscard]] SimulatedRecording simulate(const Trajectory& trajectory,
                                          const SimulationOptions& options);

/// @brief What `options` says of a simulation before any sample is drawn: the sensor model,
///        frame, seed, g_up_n, m_n and the per-sample noise stds at options.rate_hz; recording
///        and truth are empty. For simulators that sample their own trajectories (two_link).
[[nodiscard]] SimulatedRecording describe_simulation(const SimulationOptions& options);

/// @brief The ground truth as named columns for a CSV file: true_qw true_qx true_qy true_qz,
///        true_gyr_x.., true_acc_x.., true_mag_x.., true_pos_x.., true_vel_x..,
///        true_acc_bias_x.., true_gyr_bias_x.., true_mag_bias_x.., true_mag_disturbed, then the
///        scenario's SimulatedRecording::extra_truth; one value per sample.
/// @param sim a simulated recording
[[nodiscard]] std::vector<ExtraColumn> truth_columns(const SimulatedRecording& sim);

}  // namespace mova::sim
