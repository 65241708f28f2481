#pragma once
/// @file
/// @brief Named simulation scenarios for the CLI (`mova simulate SCENARIO`), tests and demos.
///
/// Built in: "static", "rotations" (Paper I), "poses" (calibration), "random-motion",
/// "phone-to-ear" (Paper IV, mova/sim/phone_task.hpp; its task truth is in
/// SimulatedRecording::extra_truth), "two-link" (Paper II, mova/sim/two_link.hpp: the recording
/// holds two IMUs, truth is sensor 1's, extra_truth sensor 2's orientation and the true r1, r2).
/// Later areas add their own (balance, tremor) with register_scenario().

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "mova/core/frames.hpp"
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

}  // namespace mova::sim
