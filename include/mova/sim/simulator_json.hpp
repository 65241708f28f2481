#pragma once
/// @file
/// @brief A simulated recording's sensor description as JSON, the sensor keys of
///        `mova simulate SCENARIO --json` (docs/simulator.md), written in one place for every
///        front-end.

#include <nlohmann/json_fwd.hpp>

#include "mova/sim/simulator.hpp"

namespace mova::sim {

/// @brief "g_up_n" ([m/s²] specific force at rest, navigation frame), "m_n_uT" ([µT] the
///        undisturbed field, navigation frame), "noise_std" {"acc", "gyr", "mag"} (per-sample
///        std per axis, in m/s², rad/s, µT) and "sensor" {"acc", "gyr", "mag"} each {"gain" (the
///        3×3 D as rows), "bias" (b at t = 0)}. The samples and the ground truth are the
///        recording's file; the scenario, seed and sampling settings are the front-end's to add.
[[nodiscard]] nlohmann::json to_json(const SimulatedRecording& sim);

}  // namespace mova::sim
