#pragma once
/// @file
/// @brief Paper II's setup in the simulator (thesis chapter 6, docs/simulator.md): two rigid
///        links joined by a spherical joint, one IMU on each link.
///
/// Sign convention (docs/joint.md): r_i is the vector FROM the joint centre TO sensor i's
/// origin, in sensor i's frame, so the joint centre in sensor-i coordinates is −r_i. Sensor i's
/// position is p_i(t) = p_j(t) + R(q_i(t)) r_i and its true specific force obeys the rigid-body
/// relation a_i = a0_i + ω_i × (ω_i × r_i) + ω̇_i × r_i (thesis (6.1)–(6.2)), a0_i = R(q_i)ᵀ
/// (p̈_j + g_up) the joint's specific force in sensor i's frame. Hence R(q_1)(a_1 − K_1 r_1) =
/// R(q_2)(a_2 − K_2 r_2) and |a_1 − K_1 r_1| = |a_2 − K_2 r_2| (6.5), (6.15).
///
/// Orientations: link 1 q_1(t) = q_1,0 ⊙ exp_q(φ_1(t)/2), link 2 q_2(t) = q_1(t) ⊙ q_rel(t), the
/// relative rotation at the joint. At q_rel = I the links are straight: with the default r1
/// (+x) and r2 (−x) sensor 1 lies on one side of the joint and sensor 2 on the other, like a
/// thigh and a shank. q_1,0 points sensor 1's x axis up (turned 0.4 rad about the vertical), so
/// the sensor y axes are horizontal. The joint centre p_j(t) = p_j,0 + w(t) d(t) translates by a
/// few cm: each component of d is a sum of two sinusoids of 0.1–0.5 Hz, |d_k| ≤ 3 cm.
///
/// Timeline: both links at rest for initial_rest_s, then the motion fades in with the quintic
/// w(t) = s((t − initial_rest_s)/2 s), s(τ) = 10τ³ − 15τ⁴ + 6τ⁵ (zero rate and angular
/// acceleration at the start of the fade). Motions (A = amplitude_rad, f = max_frequency_hz, all
/// phases and frequencies drawn from TwoLinkOptions::seed):
/// - kRandom: every component of φ_1 and of the rotation vector of q_rel is w(t) times a sum of
///   three sinusoids with frequencies uniform in [f/10, f] and amplitudes summing to A (so
///   |component| ≤ A); every axis is excited ("ideal-ish excitation").
/// - kSwingPlane: φ_1 = w A sin(2πft + α) e_y and q_rel = exp_q(w A sin(2πft + β) e_y / 2): both
///   links turn about the common sensor y axis and the joint translates only in the plane
///   ⟂ y; both gyroscopes read ω_x = ω_z = 0. The joint estimate is ill-conditioned (the
///   y component of r is unobservable; thesis Table 6.3, S3).
/// - kCircles: link 2's x axis moves on a cone of half-angle w A about link 1's x axis, once per
///   1/f s, without twisting about its own axis: q_rel = exp_q(ψ e_x/2) ⊙ exp_q(w A e_y/2) ⊙
///   exp_q(−ψ e_x/2), ψ = 2πft (the thesis' circles, S6/S7); link 1 swings slightly, φ_1 =
///   0.2 w A sin(πft + α) e_y.
///
/// Soft-tissue artefacts (thesis (6.29)): after simulate(), H_i ω̇_i is added to sensor i's
/// accelerometer samples, with ω̇_i the central difference of the true gyroscope (one-sided at
/// the first and last sample) and H_i's nine elements drawn N(0, sta_std_m_per_rad²) from
/// TwoLinkOptions::seed (H_i = sta_std_m_per_rad · Z_i with Z_i drawn whatever the std, so the
/// trajectory and Z_i do not depend on sta_std_m_per_rad). The artefact is added after
/// saturation; the ground truth (truth1.acc, truth2.acc) stays the rigid-body specific force.
///
/// Every rate and acceleration comes from from_pose_functions() (numerical differentiation,
/// truncation below 1e-8 m/s² for these bandwidths).

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "mova/core/enum_names.hpp"
#include "mova/core/recording.hpp"
#include "mova/sim/simulator.hpp"

namespace mova::sim {

/// @brief The motion of the two links after the initial rest.
enum class TwoLinkMotion {
  kRandom,      ///< sums of sinusoids on every axis of link 1 and of the joint
  kSwingPlane,  ///< both links swing about the common sensor y axis (planar, ill-conditioned)
  kCircles,     ///< link 2 on a cone about link 1's x axis, link 1 swings slightly
};

/// @brief Names of TwoLinkMotion: "random", "swing-plane", "circles" (core/enum_names.hpp).
inline constexpr EnumNames<TwoLinkMotion, 3> kTwoLinkMotionNames{
    "two-link motion",
    {{{TwoLinkMotion::kRandom, "random"},
      {TwoLinkMotion::kSwingPlane, "swing-plane"},
      {TwoLinkMotion::kCircles, "circles"}}}};
[[nodiscard]] constexpr const auto& enum_names(TwoLinkMotion) { return kTwoLinkMotionNames; }
[[nodiscard]] inline std::string to_string(TwoLinkMotion value) {
  return std::string(enum_name(value));
}

/// @brief Geometry and motion of the two links.
struct TwoLinkOptions {
  /// [m] joint centre → sensor 1's origin, sensor-1 frame (thesis (6.24)); finite, |r1| ≤ 5 m
  Eigen::Vector3d r1_m{0.334, 0.0, 0.028};
  /// [m] joint centre → sensor 2's origin, sensor-2 frame (thesis (6.25)); finite, |r2| ≤ 5 m
  Eigen::Vector3d r2_m{-0.325, 0.0, 0.028};
  TwoLinkMotion motion = TwoLinkMotion::kRandom;  ///< what the links do after the rest
  double duration_s = 60.0;                       ///< [s] total length, finite, > initial_rest_s
  double initial_rest_s = 5.0;  ///< [s] both links at rest first (bias/orientation init), ≥ 0
  double amplitude_rad = 1.0;   ///< [rad] amplitude of each rotation component, in [0, π]
  /// [Hz] random-motion bandwidth (kRandom); the swing or circle frequency otherwise; in (0, 5]
  double max_frequency_hz = 1.5;
  /// [m/rad] soft-tissue artefact (thesis (6.29)): elements of H_i ~ N(0, std²), in [0, 0.1];
  /// the thesis uses 18/π mm/rad = 0.0057
  double sta_std_m_per_rad = 0.0;
  std::uint64_t seed = 1;  ///< trajectory and H draws (the sensor noise uses
                           ///< SimulationOptions::seed)

  /// @brief Throws ConfigError naming the violated option and a fix.
  void validate() const;
};

/// @brief Two simulated IMUs on two links and everything that produced them.
struct TwoLinkRecording {
  Recording recording;  ///< two IMUs, same time stamps: imus[0] = sensor 1, imus[1] = sensor 2
  GroundTruth truth1;   ///< sensor 1's truth (as simulate() gives; acc without STA)
  GroundTruth truth2;   ///< sensor 2's truth
  Eigen::Matrix3d H1 = Eigen::Matrix3d::Zero();    ///< [m/rad] STA matrix of sensor 1 (6.29)
  Eigen::Matrix3d H2 = Eigen::Matrix3d::Zero();    ///< [m/rad] STA matrix of sensor 2
  Eigen::Vector3d r1_m = Eigen::Vector3d::Zero();  ///< [m] the true r1 (sensor-1 frame)
  Eigen::Vector3d r2_m = Eigen::Vector3d::Zero();  ///< [m] the true r2 (sensor-2 frame)
};

/// @brief The two sensors' trajectories alone (for simulate() with other settings).
/// @param link geometry and motion (validated)
/// @param frame navigation frame (up is +z in ENU/NWU, −z in NED)
/// @return {sensor 1's trajectory, sensor 2's trajectory}
[[nodiscard]] std::vector<Trajectory> two_link_trajectories(const TwoLinkOptions& link,
                                                            NavFrame frame);

/// @brief Simulate both sensors: each trajectory through simulate() with `sim`, except that
///        sensor 2's noise uses seed sim.seed + 1; then the soft-tissue artefacts.
/// @param link geometry, motion, STA and the trajectory seed (validated)
/// @param sim sampling, frame, sensor model, with_mag and the noise seed; no dropouts
/// @throws ConfigError for invalid options or dropouts (the two IMUs must share time stamps)
[[nodiscard]] TwoLinkRecording simulate_two_link(const TwoLinkOptions& link,
                                                 const SimulationOptions& sim);

/// @brief Sensor 2's truth and the true vectors as CSV columns: true2_qw, true2_qx, true2_qy,
///        true2_qz, then the constants true_r1_x_m, true_r1_y_m, true_r1_z_m, true_r2_x_m,
///        true_r2_y_m, true_r2_z_m.
/// @param rec a two-link recording
[[nodiscard]] std::vector<ExtraColumn> two_link_columns(const TwoLinkRecording& rec);

}  // namespace mova::sim
