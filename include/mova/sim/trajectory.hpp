#pragma once
/// @file
/// @brief Trajectories for the simulator (docs/simulator.md): the pose of a sensor over time, with
///        the derivatives an IMU measures.
///
/// A trajectory gives, at any time t in [0, duration], the orientation q_ns (sensor → navigation,
/// [w x y z] Hamilton), the angular rate of the sensor frame expressed in the sensor frame, and
/// position, velocity and acceleration of the sensor in the navigation frame. The built-in
/// trajectories compute the rate and the acceleration analytically (exact to rounding); only
/// from_pose_functions() differentiates numerically.
///
/// Every duration, amplitude, frequency, rotation vector and position given here must be finite
/// (and in the range its comment states); every quaternion must be finite with a non-zero norm
/// and is normalised. A violation throws ConfigError naming the option, its value and a fix.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace mova::sim {

/// @brief The state of the sensor at one instant.
struct PoseState {
  Eigen::Quaterniond q_ns = Eigen::Quaterniond::Identity();  ///< orientation, sensor → navigation
  Eigen::Vector3d omega_s = Eigen::Vector3d::Zero();         ///< [rad/s] angular rate, sensor frame
  Eigen::Vector3d p_n = Eigen::Vector3d::Zero();             ///< [m] position, navigation frame
  Eigen::Vector3d v_n = Eigen::Vector3d::Zero();             ///< [m/s] velocity, navigation frame
  Eigen::Vector3d a_n = Eigen::Vector3d::Zero();  ///< [m/s²] acceleration (no gravity), nav frame
};

/// @brief A pose over time: a function of t ∈ [0, duration_s] with its derivatives.
struct Trajectory {
  std::function<PoseState(double t_s)> state;  ///< pose and derivatives at time t [s]
  double duration_s = 0.0;                     ///< [s] length, > 0
  std::string description;                     ///< one line, used in the recording's provenance
};

/// @brief One piece of a piecewise rotation: a smooth rotation about a fixed sensor-frame axis.
///
/// Over the segment the orientation is q_start ⊙ exp_q(s(τ) φ / 2) with τ = (t − t_start)/T and
/// s the quintic minimum-jerk profile 10τ³ − 15τ⁴ + 6τ⁵, so the rate ω_s = ṡ φ and the angular
/// acceleration are zero at both ends. A zero rotation vector is a stationary hold.
struct RotationSegment {
  double duration_s = 1.0;                             ///< [s] T, > 0
  Eigen::Vector3d rotvec_s = Eigen::Vector3d::Zero();  ///< [rad] φ, sensor frame; |φ| may be ≥ 2π
};

/// @brief A sensor at rest in one pose.
/// @param q_ns orientation, sensor → navigation
/// @param duration_s [s] length, > 0
/// @param p_n [m] position, navigation frame
[[nodiscard]] Trajectory static_pose(const Eigen::Quaterniond& q_ns, double duration_s,
                                     const Eigen::Vector3d& p_n = Eigen::Vector3d::Zero());

/// @brief Consecutive smooth rotations (and holds) starting from q0, at a fixed position.
/// @param q0_ns initial orientation, sensor → navigation
/// @param segments the pieces in order; at least one
[[nodiscard]] Trajectory piecewise_rotations(const Eigen::Quaterniond& q0_ns,
                                             const std::vector<RotationSegment>& segments);

/// @brief Timing of axis_rotations().
struct AxisRotationsOptions {
  double initial_rest_s = 10.0;  ///< [s] stationary part before the first rotation, > 0
  double rotation_s = 4.0;       ///< [s] duration of each full turn, > 0
  double pause_s = 3.0;          ///< [s] stationary pause after each turn, > 0
  /// @brief Throws ConfigError naming the violated constraint.
  void validate() const;
};

/// @brief Paper I's experiment: at rest, then one full turn (2π) about the sensor x, y and z axes
///        in turn, each smooth with zero rate at its ends and followed by a pause. The sensor ends
///        in the orientation it started in.
/// @param q0_ns initial orientation, sensor → navigation
/// @param options timing
[[nodiscard]] Trajectory axis_rotations(const Eigen::Quaterniond& q0_ns,
                                        const AxisRotationsOptions& options = {});

/// @brief Twelve well-spread calibration orientations q_ns: each of the six sensor axes pointing
///        along navigation +z, and six poses tilted 45° between them (so that every pair of axes
///        is excited). +z is up in ENU/NWU; in NED it is down, and the set is as well spread.
[[nodiscard]] std::vector<Eigen::Quaterniond> calibration_poses();

/// @brief Timing of pose_sequence().
struct PoseSequenceOptions {
  double hold_s = 5.0;        ///< [s] stationary time in each pose, > 0
  double transition_s = 2.0;  ///< [s] duration of each smooth rotation between poses, > 0
  /// @brief Throws ConfigError naming the violated constraint.
  void validate() const;
};

/// @brief Holds each pose in turn, with the shortest smooth rotation between consecutive poses.
/// @param poses_ns orientations, sensor → navigation; at least one
/// @param options timing
[[nodiscard]] Trajectory pose_sequence(const std::vector<Eigen::Quaterniond>& poses_ns,
                                       const PoseSequenceOptions& options = {});

/// @brief Parameters of random_motion().
struct RandomMotionOptions {
  double duration_s = 60.0;           ///< [s] total length, > initial_rest_s
  double initial_rest_s = 5.0;        ///< [s] at rest first (for filter initialisation), ≥ 0
  double ramp_s = 2.0;                ///< [s] smooth fade-in of the motion after the rest, > 0
  double angle_amplitude_rad = 0.8;   ///< [rad] amplitude of each rotation-vector component, ≥ 0
  double position_amplitude_m = 0.2;  ///< [m] amplitude of each position component, ≥ 0
  double min_frequency_hz = 0.1;      ///< [Hz] lowest sinusoid frequency, > 0
  double max_frequency_hz = 1.0;      ///< [Hz] highest sinusoid frequency, ≥ min_frequency_hz
  int components = 3;                 ///< sinusoids per axis, in [1, 1000]
  /// @brief Throws ConfigError naming the violated constraint.
  void validate() const;
};

/// @brief Smooth random rotation and translation: rotation vector r(t) and position p(t) are sums
///        of sinusoids with random frequencies and phases, faded in after a rest.
///
/// q_ns(t) = exp_q(r(t)/2) ⊙ q0; the rate follows analytically as ω_n = J_l(r) ṙ, ω_s = R(q)ᵀ ω_n
/// (so3_left_jacobian()), exact to rounding.
/// @param q0_ns orientation at rest, sensor → navigation
/// @param options amplitudes and bandwidth
/// @param seed random seed; equal seeds give identical trajectories
[[nodiscard]] Trajectory random_motion(const Eigen::Quaterniond& q0_ns,
                                       const RandomMotionOptions& options, std::uint64_t seed);

/// @brief A trajectory from arbitrary orientation and position functions, differentiated
///        numerically.
///
/// ω_s(t) is the five-point central difference of ρ(τ) = 2 log_q(q(t)* ⊙ q(t+τ)) at τ = 0 with
/// step 1 ms; v_n and a_n are five-point central differences of p with step 2 ms. The truncation
/// error is O(h⁴) (below 1e-9 rad/s and 1e-8 m/s² for motions below ~5 Hz); rounding adds
/// ~1e-13 rad/s and ~1e-11 |p| m/s². The functions must be smooth and are evaluated up to 4 ms
/// outside [0, duration_s].
/// @param q_ns orientation at t [s], sensor → navigation (unit; sign may flip between calls)
/// @param p_n position [m] at t [s], navigation frame
/// @param duration_s [s] length, > 0
/// @param description one line for provenance
[[nodiscard]] Trajectory from_pose_functions(std::function<Eigen::Quaterniond(double)> q_ns,
                                             std::function<Eigen::Vector3d(double)> p_n,
                                             double duration_s, std::string description);

}  // namespace mova::sim
