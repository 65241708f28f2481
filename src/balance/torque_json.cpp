// The balance-torque estimate's summary as JSON (see mova/balance/torque_json.hpp).

#include "mova/balance/torque_json.hpp"

#include <nlohmann/json.hpp>

#include "../core/json_arrays.hpp"

namespace mova::balance {

nlohmann::json to_json(const BalanceTorqueResult& r) {
  nlohmann::json out;
  out["sample_time_s"] = r.sample_time_s;
  out["windows"] = r.estimate.windows;
  out["model_residual_rms"] = r.estimate.model_residual_rms;
  out["F"] = detail::json_array(r.model.F);
  out["G"] = detail::json_array(r.model.G);
  return out;
}

}  // namespace mova::balance
