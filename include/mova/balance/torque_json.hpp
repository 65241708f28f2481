#pragma once
/// @file
/// @brief The balance-torque estimate's summary as JSON, the model keys of `mova torque --json`
///        (docs/balance.md), written in one place for every front-end.

#include <nlohmann/json_fwd.hpp>

#include "mova/balance/torque.hpp"

namespace mova::balance {

/// @brief "sample_time_s" (Ts [s]), "windows" (problems of (7.14) solved),
///        "model_residual_rms" (rms of G û + F ŷ − ŷ(t+1), state units) and "F", "G" (the
///        linearised plant (7.13) at Ts, arrays of rows). The per-sample states and torques are
///        the front-end's table; errors against a known truth are sysid::to_json(FitMetrics).
[[nodiscard]] nlohmann::json to_json(const BalanceTorqueResult& result);

}  // namespace mova::balance
