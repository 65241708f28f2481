// A simulated recording's sensor description as JSON (see mova/sim/simulator_json.hpp).

#include "mova/sim/simulator_json.hpp"

#include <nlohmann/json.hpp>

#include "../core/json_arrays.hpp"

namespace mova::sim {

using detail::json_array;

namespace {

nlohmann::json errors_json(const TriadErrors& e) {
  return {{"gain", json_array(e.gain)}, {"bias", json_array(e.bias)}};
}

}  // namespace

nlohmann::json to_json(const SimulatedRecording& sim) {
  nlohmann::json out;
  out["g_up_n"] = json_array(sim.g_up_n);
  out["m_n_uT"] = json_array(sim.m_n);
  out["noise_std"] = {{"acc", json_array(sim.acc_noise_std)},
                      {"gyr", json_array(sim.gyr_noise_std)},
                      {"mag", json_array(sim.mag_noise_std)}};
  out["sensor"] = {{"acc", errors_json(sim.sensor.acc)},
                   {"gyr", errors_json(sim.sensor.gyr)},
                   {"mag", errors_json(sim.sensor.mag)}};
  return out;
}

}  // namespace mova::sim
