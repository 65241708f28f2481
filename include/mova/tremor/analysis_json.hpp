#pragma once
/// @file
/// @brief The tremor analysis as JSON, the keys of `mova tremor --json` and of each row of
///        `mova tremor compare --json` (docs/tremor.md), written in one place for every
///        front-end.

#include <nlohmann/json_fwd.hpp>

#include "mova/tremor/analysis.hpp"

namespace mova::tremor {

/// @brief One severity summary: "cycles_analysed", "state_radius_mm",
///        "state_radius_enlarged", "d_mean_mm", "d_std_mm", "d_95_mm" and their "*_ci"
///        (null when the chain has one state or, for the intervals, without a bootstrap),
///        "ci_level", "bootstrap_resamples", "invariant_distribution", "states",
///        "frequency_hz" {mean, median, estimates, histogram} and "amplitude"
///        {kinetic_rms_mm, postural_rms_mm, kinetic_samples, postural_samples}. Lengths in mm.
[[nodiscard]] nlohmann::json to_json(const TremorSummary& summary);

/// @brief The severity keys of to_json(const TremorSummary&) that tools look for, every one
///        null: a result without a time-domain severity (no gyroscope, no cycle).
[[nodiscard]] nlohmann::json no_severity_json();

/// @brief The held phone's postural tremor: "definition", "band_hz", "window_s",
///        "amplitude_mm", "rms_3d_mm", "frequency_hz" and "windows" [{t_start_s, t_end_s,
///        amplitude_mm, rms_3d_mm, frequency_hz}] (non-finite values as null).
[[nodiscard]] nlohmann::json to_json(const PosturalResult& postural);

/// @brief The whole analysis: "rate_hz", "resampled_hz", "band_hz", "voluntary_filter",
///        "spectral" (every axis acc_x … gyr_z, null without its sensor), "time_domain",
///        "cycles", the pooled severity's keys at the top level (as to_json(TremorSummary), or
///        no_severity_json()), "hands" {right, left, all}, "postural", "parts" and "warnings"
///        [{code, message}].
///        "message" names library option members; a front-end renames them to its own. The
///        recording's name, sample count and notes are the front-end's to add.
[[nodiscard]] nlohmann::json to_json(const TremorAnalysis& analysis);

}  // namespace mova::tremor
