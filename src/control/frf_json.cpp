// The frequency response's summary as JSON (see mova/control/frf_json.hpp).

#include "mova/control/frf_json.hpp"

#include <nlohmann/json.hpp>

#include "../core/json_arrays.hpp"

namespace mova::control {

nlohmann::json to_json(const FrequencyResponse& frf) {
  nlohmann::json out;
  out["frequencies"] = frf.f_hz.size();
  out["segments"] = frf.segments;
  // JSON has no infinity: a singular S_dphi (condition ∞) is null, as is an empty response.
  out["max_condition"] = frf.condition.size() > 0 ? detail::finite_or_null(frf.condition.maxCoeff())
                                                  : nlohmann::json(nullptr);
  return out;
}

}  // namespace mova::control
