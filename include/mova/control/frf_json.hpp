#pragma once
/// @file
/// @brief The frequency response's summary as JSON, the keys of `mova frf --json`
///        (docs/balance.md), written in one place for every front-end.

#include <nlohmann/json_fwd.hpp>

#include "mova/control/frf.hpp"

namespace mova::control {

/// @brief "frequencies" (K, the number of frequencies), "segments" (Welch segments averaged)
///        and "max_condition" (the largest condition number of S_dφ over the K frequencies;
///        null when it is infinite, i.e. S_dφ is singular somewhere, or when K = 0). The
///        response itself (H at each frequency) is the front-end's table, not part of this.
[[nodiscard]] nlohmann::json to_json(const FrequencyResponse& frf);

}  // namespace mova::control
