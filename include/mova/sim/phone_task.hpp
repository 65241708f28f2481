#pragma once
/// @file
/// @brief Paper IV's task in the simulator (thesis chapter 8, docs/simulator.md): a smartphone
///        lifted from the table to the ear and back, several cycles per hand, with a known
///        hand tremor superimposed while the phone is held.
///
/// Timeline: rest_s on the table, then for each hand of hand_order cycles_per_hand cycles, each
/// followed by rest_s on the table (the phone is put down exactly where it was lifted). One cycle
/// of duration T (drawn in [cycle_min_s, cycle_max_s]) moves the phone from the table to the ear
/// and back: p(τ) = p_table + σ(τ) e + 4σ(1 − σ) b(τ), τ = (t − t_lift)/T, with the progress
/// σ = sin⁴(πτ) (0 on the table, 1 at the ear), e the ear 0.31–0.45 m away (up, towards the
/// person and to the hand's side, mirrored for the left hand) and b a bow of a few cm that
/// changes from the way up to the way back. The orientation turns about a fixed sensor axis,
/// q = q_table ⊙ exp_q(σ φ/2), by 60–100° (a roll that turns the screen to the head, the top
/// tilted up, some yaw). σ ≈ (πτ)⁴ near the table, so velocity, acceleration, jerk and angular
/// rate vanish at lift-off and put-down; σ stays within 5 % of the ear for ~0.1 T (the brief
/// pause at the ear, where the velocity is zero). sin⁴(πτ) = 3/8 − cos(2πτ)/2 + cos(4πτ)/8 has
/// only the frequencies 1/T and 2/T (≤ 0.67 Hz for T ≥ 3 s): the voluntary movement lies well
/// below the 3–12 Hz tremor band (the tremor pipeline separates it with a 1 s cubic
/// Savitzky–Golay filter, which for 0.4 m in 3 s still leaves a few mm at 0.3–0.7 Hz).
///
/// Tremor, only while the phone is held: d(t) = w(t) A(t) [cos Φ(t) u(t) + r(t) sin Φ(t) v(t)]
/// with Φ = 2π∫f, u ⟂ v unit vectors whose directions drift slowly, r(t) ∈ [0.3, 0.9] the
/// ellipse's axis ratio, A(t) ∈ [amplitude_min, amplitude_max] the envelope (the semi-major axis)
/// and w(t) a fade-in/out over 0.3 s at lift-off and put-down. A rotational tremor of angle
/// w(t) rotation_deg sin(Φ + δ) about a slowly drifting sensor-frame axis is applied on top of
/// the voluntary orientation. Slow processes (A, f, r, the directions) are sums of three
/// sinusoids of 0.05–0.5 Hz with seeded random frequencies and phases, scaled so that they stay
/// inside their bounds exactly.
///
/// Every position, velocity, acceleration and angular rate is computed analytically (second-
/// order forward differentiation of the closed-form expressions), exact to rounding.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "mova/core/hand.hpp"
#include "mova/core/recording.hpp"
#include "mova/sim/simulator.hpp"
#include "mova/sim/trajectory.hpp"

namespace mova::sim {

/// @brief The hand that holds the phone (core's Hand, shared with tremor; kRight or kLeft).
using mova::Hand;

/// @brief One hand's tremor. Defaults: 1–4 mm, 5.5 ± 0.5 Hz, 1° rotation.
struct TremorProfile {
  double amplitude_min_mm = 1.0;    ///< [mm] lowest envelope A, 0 < min ≤ max
  double amplitude_max_mm = 4.0;    ///< [mm] highest envelope A, ≤ 10
  double frequency_hz = 5.5;        ///< [Hz] centre frequency f0, in [3, 12]
  double frequency_drift_hz = 0.5;  ///< [Hz] f(t) drifts within f0 ± drift, ≥ 0, and
                                    ///< f0 ± drift must stay in [3, 12]
  double rotation_deg = 1.0;        ///< [deg] amplitude of the rotational tremor angle, in [0, 10]

  /// @brief Throws ConfigError naming the violated constraint and a fix.
  /// @param name "right" or "left", used in the message
  void validate(const char* name = "tremor") const;
};

/// @brief The task's layout and its tremor.
struct PhoneTaskOptions {
  int cycles_per_hand = 3;                                     ///< cycles per hand, in [1, 100]
  std::vector<Hand> hand_order = {Hand::kRight, Hand::kLeft};  ///< one block of cycles per entry
  TremorProfile right;                                         ///< right hand's tremor
  /// left hand's tremor; a little larger by default (thesis Table 8.3: the left hand is worse)
  TremorProfile left{1.5, 5.0, 6.0, 0.5, 1.5};
  double cycle_min_s = 3.0;  ///< [s] shortest cycle (lift-off to put-down), ≥ 2
  double cycle_max_s = 6.0;  ///< [s] longest cycle, ≥ cycle_min_s, ≤ 60
  /// [s] on the table before the first cycle, between cycles and after the last, ≥ 2 (so that
  /// stationary detection, 0.5 s window and 1 s minimum, finds every rest), ≤ 600
  double rest_s = 4.0;
  /// [s] total length: 0 = the task's own (rest_s + Σ (cycle + rest_s)); a longer value extends
  /// the final rest; a positive shorter one is a ConfigError
  double duration_s = 0.0;
  std::uint64_t seed = 1;  ///< seed of the task (paths, durations, tremor); the sensor noise
                           ///< uses SimulationOptions::seed

  /// @brief Throws ConfigError naming the violated constraint and a fix (the duration_s check
  ///        against the task's own length happens in phone_task_trajectory()).
  void validate() const;
};

/// @brief The task's ground truth, one row per sample of the recording.
struct PhoneTaskTruth {
  std::vector<TimeInterval> cycles;  ///< [s] lift-off to put-down of each cycle, in time order
  std::vector<Hand> hands;           ///< the hand of each cycle
  Samples3 tremor_n;              ///< [m] N×3 true tremor displacement d, nav frame (0 on table)
  Samples3 voluntary_velocity_n;  ///< [m/s] N×3 velocity of the voluntary path (without tremor)
  Eigen::VectorXd tremor_frequency_hz;  ///< [Hz] N instantaneous frequency f (0 on the table)
  Eigen::VectorXd tremor_envelope_m;    ///< [m] N faded envelope w A (≥ |d|; 0 on the table)
  /// [m] N |d projected onto the plane ⟂ n|, n = v/|v| of the voluntary velocity; where |v| <
  /// 1 mm/s the previous sample's n is kept (e_z before the first): the true velocity has no
  /// error, so its direction is kept down to almost zero speed; 0 on the table
  Eigen::VectorXd projected_amplitude_m;
  Eigen::VectorXd held;   ///< N, 1 while the phone is in the hand (inside a cycle), else 0
  Eigen::VectorXd cycle;  ///< N, the cycle number 1..n inside a cycle, else 0
  Eigen::VectorXd hand;   ///< N, 1 right hand, 2 left hand inside a cycle, else 0

  /// @brief projected_amplitude_m over the held samples of each of `hand`'s cycles, in time
  ///        order: the input of the thesis' chain (8.19)–(8.30) for the true severity.
  [[nodiscard]] std::vector<Eigen::VectorXd> held_amplitudes(Hand hand) const;
};

/// @brief A simulated recording of the task and the task's ground truth.
struct PhoneTaskRecording {
  SimulatedRecording sim;  ///< recording and sensor truth; sim.extra_truth holds the task's
                           ///< truth columns (phone_task_columns())
  PhoneTaskTruth task;     ///< the task's truth at the recording's time stamps
};

/// @brief The task's trajectory alone (for simulate() with other settings).
/// @param task layout and tremor (validated)
/// @param frame navigation frame (up is +z in ENU/NWU, −z in NED)
/// @param cycles if not null, receives each cycle's interval [s]
/// @param hands if not null, receives each cycle's hand
[[nodiscard]] Trajectory phone_task_trajectory(const PhoneTaskOptions& task, NavFrame frame,
                                               std::vector<TimeInterval>* cycles = nullptr,
                                               std::vector<Hand>* hands = nullptr);

/// @brief Simulate the task: phone_task_trajectory() through simulate(), with the task's truth.
/// @param task layout and tremor (validated)
/// @param sim sampling, frame, sensor (SensorModel::mems() is a phone's MPU-6500-like IMU),
///        with_mag, dropouts and the noise seed
/// @throws ConfigError for invalid options
[[nodiscard]] PhoneTaskRecording simulate_phone_task(const PhoneTaskOptions& task,
                                                     const SimulationOptions& sim);

/// @brief The task's truth as CSV columns: true_tremor_x_m, true_tremor_y_m, true_tremor_z_m,
///        true_voluntary_vel_x_m_s.., true_tremor_amplitude_m (projected), true_tremor_envelope_m,
///        true_tremor_frequency_hz, held, cycle (0 outside, 1..n inside), hand (0 none, 1 right,
///        2 left).
/// @param truth the task's truth
[[nodiscard]] std::vector<ExtraColumn> phone_task_columns(const PhoneTaskTruth& truth);

}  // namespace mova::sim
