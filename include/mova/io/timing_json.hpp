#pragma once
/// @file
/// @brief The timing report as JSON, the "timing" block of `mova info --json`
///        (docs/file-formats.md), written in one place for every front-end.

#include <nlohmann/json_fwd.hpp>

#include "mova/io/timing.hpp"

namespace mova::io {

/// @brief "median_dt_s", "min_dt_s", "max_dt_s", "median_rate_hz", "regular", "gaps"
///        [{sample, t_s (the end of the gap), t_begin_s, duration_s}], "streams" [{sensor,
///        source, samples, first_s, last_s, median_rate_hz, min_dt_s, max_dt_s, regular,
///        gap_count, longest_gap_s, total_gap_s, gaps}] and "saturation" [{imu (1-based),
///        channel, first_sample, samples, value}].
[[nodiscard]] nlohmann::json to_json(const TimingReport& report);

}  // namespace mova::io
