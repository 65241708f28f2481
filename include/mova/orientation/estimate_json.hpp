#pragma once
/// @file
/// @brief The summary of an orientation estimate as JSON, the keys of `mova orient --json`
///        (docs/orientation.md), written in one place for every front-end. The per-sample
///        quaternions are not in it: they go to a table.

#include <nlohmann/json_fwd.hpp>

#include "mova/orientation/estimate.hpp"

namespace mova::orientation {

/// @brief "samples", "frame", "magnetometer", "smoothed", "init" {q_ns, gyr_bias_rad_s, rest,
///        and with a magnetometer reference mag_norm [µT], mag_dip_deg}, "share_acc_used",
///        "share_mag_used", "share_mag_disturbed", "share_at_rest" (fractions of the samples),
///        "final_gyr_bias_rad_s", "segments" [{first_row, rows, t_begin_s, t_end_s}] and
///        "warnings" (plain strings, naming library option members; a front-end renames
///        them to its own). The recording's name, notes and timing are the front-end's to add.
[[nodiscard]] nlohmann::json summary_to_json(const OrientationResult& result);

}  // namespace mova::orientation
