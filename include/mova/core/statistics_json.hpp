#pragma once
/// @file
/// @brief Core results as JSON, the blocks of `mova stats --json` and `mova info --json`
///        (docs/file-formats.md), written in one place for every front-end and result that
///        embeds them. Vectors are flat arrays, matrices arrays of rows.

#include <nlohmann/json_fwd.hpp>
#include <string>

#include "mova/core/allan.hpp"
#include "mova/core/stationary.hpp"
#include "mova/core/statistics.hpp"

namespace mova {

/// @brief "samples", "first_sample", "end_sample" ([first, end) of the recording), "mean",
///        "variance", "std", "covariance".
[[nodiscard]] nlohmann::json to_json(const AxisStatistics& stats);

/// @brief "begin_sample", "end_sample" (samples [begin, end)), "begin_s", "end_s".
[[nodiscard]] nlohmann::json to_json(const StationarySegment& segment);

/// @brief The segment in `json` (as to_json() writes it); `source` names it in errors.
/// @throws mova::InputError naming `source` for a missing field or a wrong type, and for
///         end_sample < begin_sample
[[nodiscard]] StationarySegment stationary_segment_from_json(const nlohmann::json& json,
                                                             const std::string& source);

/// @brief "tau_s", "adev", "adev_sigma", "noise_density", "bias_instability",
///        "tau_at_minimum_s", "rate_random_walk" (the three fitted values null when not found).
[[nodiscard]] nlohmann::json to_json(const AllanDeviation& adev);

}  // namespace mova
