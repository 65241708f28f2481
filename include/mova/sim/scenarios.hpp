#pragma once
/// @file
/// @brief Named simulation scenarios for the CLI (`mova simulate SCENARIO`), tests and demos.
///
/// Built in: "static", "rotations" (Paper I), "poses" (calibration), "random-motion",
/// "phone-to-ear" (Paper IV, mova/sim/phone_task.hpp; its task truth is in
/// SimulatedRecording::extra_truth), "two-link" (Paper II, mova/sim/two_link.hpp: the recording
/// holds two IMUs, truth is sensor 1's, extra_truth sensor 2's orientation and the true r1, r2).
/// Later areas add their own (balance, tremor) with register_scenario().
///
/// Below them, the experiments of `mova demo`: recordings with fixed settings (and their
/// truth) that the demo's stages analyse, one function per experiment.

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "mova/core/frames.hpp"
#include "mova/sim/balance.hpp"
#include "mova/sim/phone_task.hpp"
#include "mova/sim/simulator.hpp"

namespace mova::sim {

/// @brief Options common to every scenario.
struct ScenarioOptions {
  std::uint64_t seed = 1;           ///< random seed (noise, random trajectories)
  double rate_hz = 100.0;           ///< [Hz] sampling rate, > 0
  double duration_s = 0.0;          ///< [s] 0: the scenario's default; otherwise ≥ its minimum
  NavFrame frame = NavFrame::kEnu;  ///< navigation frame
  bool ideal_sensor = false;        ///< true: no noise, bias, gain error or saturation
  /// @brief Throws ConfigError naming the violated constraint.
  void validate() const;
};

/// @brief A scenario's name and one-line description.
struct ScenarioInfo {
  std::string name;         ///< e.g. "rotations"
  std::string description;  ///< one line for `mova simulate --help`
};

/// @brief Produces a recording from the common options.
using ScenarioFunction = std::function<SimulatedRecording(const ScenarioOptions&)>;

/// @brief The registered scenarios, sorted by name.
[[nodiscard]] std::vector<ScenarioInfo> scenario_names();

/// @brief Run a registered scenario.
/// @param name scenario name; unknown names throw ConfigError listing the valid ones
/// @param options seed, rate, duration, frame
[[nodiscard]] SimulatedRecording simulate_scenario(std::string_view name,
                                                   const ScenarioOptions& options = {});

/// @brief Add a scenario; throws ConfigError if the name is empty or already taken.
/// @param name unique name (lower case, words joined by '-')
/// @param description one line
/// @param fn the scenario
void register_scenario(std::string name, std::string description, ScenarioFunction fn);

/// @brief The SimulationOptions a scenario starts from: rate, frame, seed and the sensor model
///        (SensorModel::mems(), or ideal() when requested) taken from the scenario options.
/// @param options common scenario options (validated here)
[[nodiscard]] SimulationOptions base_simulation_options(const ScenarioOptions& options);

// ---- The demo's experiments -----------------------------------------------------------------

/// @brief 90 s of random hand motion at 100 Hz seen by a calibrated MEMS IMU (no accelerometer
///        or magnetometer bias or gain error: hard iron alone would turn the heading by tens of
///        degrees), with a magnetic disturbance of (15, 10, −20) µT, a steel cabinet near the
///        sensor, from 40 to 60 s.
/// @param seed seed of the noise and of the random motion
[[nodiscard]] SimulatedRecording disturbed_hand_motion(std::uint64_t seed);

/// @brief Paper I's case: a phone (no magnetometer) whose accelerometer is off by 3 % gain, 1°
///        axes and 0.3–0.4 m/s² bias, recorded in its calibration routine and later in the hand.
struct MiscalibratedPhone {
  SimulationOptions options;   ///< the sensor model of `routine`: true D (acc.gain), b_a (acc.bias)
  SimulatedRecording routine;  ///< a long first rest, then the twelve calibration_poses()
  SimulatedRecording use;      ///< 60 s of random hand motion with the same sensor
};

/// @param seed seed of the routine's noise; the use in the hand takes seed + 1
[[nodiscard]] MiscalibratedPhone miscalibrated_phone(std::uint64_t seed);

/// @brief One session of Paper IV's comparison of therapy settings: the phone-to-ear task, 3
///        lifts per hand, of a simulated patient with one tremor per hand.
struct TherapySession {
  std::string label;             ///< "DBS off", "DBS on"
  PhoneTaskRecording recording;  ///< the task, its recording and truth
};

/// @brief The same patient with DBS off and with DBS on (a smaller tremor in both hands).
/// @param seed session i's task takes seed + i, its sensor noise seed + 10 + i
[[nodiscard]] std::vector<TherapySession> therapy_sessions(std::uint64_t seed);

/// @brief One closed-loop balance run (Paper III) and the options it was simulated with.
struct BalanceRun {
  BalanceOptions options;
  BalanceSimulation simulation;
};

/// @brief Paper III's identification experiment: two 40 s balance runs with the default
///        controller and disturbances of different phases (estimation, validation).
/// @param seed run i takes seed + 100 + i
[[nodiscard]] std::vector<BalanceRun> balance_identification_runs(std::uint64_t seed);

}  // namespace mova::sim
