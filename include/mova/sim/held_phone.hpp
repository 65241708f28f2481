#pragma once
/// @file
/// @brief A phone held in the hand with no rest on a table (a postural-tremor recording, as a
///        phyphox gait or hold recording): slow voluntary sway of position and orientation with a
///        known sinusoidal tremor displacement on top. The ground truth of `mova tremor`'s
///        postural amplitude (docs/tremor.md).
///
/// Position p(t) = p0 + Σ_i s_i sin(2π f_i t + φ_i) e_i + A sin(2π f0 t) u: three sway
/// components (random unit directions e_i, frequencies in [0.1, 0.5] Hz, amplitudes up to
/// sway_amplitude_m) and the tremor of peak amplitude A at f0 along the fixed unit direction u.
/// Orientation q(t) = q0 ⊙ exp_q(θ(t)/2): θ the sum of three slow sway rotations (random axes,
/// [0.1, 0.5] Hz, up to sway_rotation_deg each) and a rotational tremor rotation_deg sin(2π f0
/// t + δ) about a random axis. Derivatives by sim::from_pose_functions() (five-point
/// differences, below 1e-8 m/s² for these motions).

#include <Eigen/Core>
#include <cstdint>

#include "mova/sim/simulator.hpp"

namespace mova::sim {

/// @brief The held phone and its tremor.
struct HeldPhoneOptions {
  double duration_s = 60.0;          ///< [s] length, in [2, 3600]
  double tremor_amplitude_mm = 1.0;  ///< [mm] A, peak displacement of the tremor, in [0, 20]
  double tremor_frequency_hz = 5.0;  ///< [Hz] f0, in [3, 12]
  /// Unit direction u of the tremor displacement in the navigation frame (normalised here; not
  /// zero).
  Eigen::Vector3d tremor_direction_n = Eigen::Vector3d(0.6, 0.3, 0.74);
  double rotation_deg = 0.5;       ///< [deg] rotational tremor amplitude, in [0, 5]
  double sway_amplitude_m = 0.03;  ///< [m] largest amplitude of each sway component, [0, 0.2]
  double sway_rotation_deg = 8.0;  ///< [deg] largest amplitude of each sway rotation, [0, 45]
  std::uint64_t seed = 1;  ///< seed of the sway and the axes; the noise uses SimulationOptions'

  /// @brief Throws ConfigError naming the violated constraint and a fix.
  void validate() const;
};

/// @brief The truth columns of a held-phone recording (SimulatedRecording::extra_truth):
///        true_tremor_x_m, true_tremor_y_m, true_tremor_z_m (the tremor displacement, nav frame),
///        true_tremor_amplitude_m (A, constant) and true_tremor_frequency_hz (f0, constant).
/// @param options the held phone (validated)
/// @param sim sampling, frame, sensor (SensorModel::mems() is a phone's IMU), noise seed
/// @throws ConfigError for invalid options
[[nodiscard]] SimulatedRecording simulate_held_phone(const HeldPhoneOptions& options,
                                                     const SimulationOptions& sim);

}  // namespace mova::sim
