// The simulator for Python: mova.simulate(scenario, ...) returns a dict of NumPy arrays.

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <string>
#include <utility>
#include <vector>

#include "bindings.hpp"
#include "mova/core/error.hpp"
#include "mova/sim/scenarios.hpp"

namespace mova::python {

void bind_sim(pybind11::module_& m) {
  namespace py = pybind11;
  using py::arg;
  m.def(
      "scenario_names",
      [] {
        std::vector<std::pair<std::string, std::string>> out;
        for (const sim::ScenarioInfo& s : sim::scenario_names()) {
          out.emplace_back(s.name, s.description);
        }
        return out;
      },
      "List of (name, description) of the simulator's scenarios.");
  m.def(
      "simulate",
      [](const std::string& scenario, std::uint64_t seed, double rate_hz, double duration_s,
         const std::string& frame, bool ideal_sensor) {
        sim::ScenarioOptions o;
        o.seed = seed;
        o.rate_hz = rate_hz;
        o.duration_s = duration_s;
        o.frame = parse_nav_frame(frame);
        o.ideal_sensor = ideal_sensor;
        const sim::SimulatedRecording s = sim::simulate_scenario(scenario, o);
        const ImuSamples& imu = s.recording.imu();
        py::dict d;
        d["t"] = s.recording.t_s;
        d["acc"] = imu.acc;
        d["gyr"] = imu.gyr;
        d["mag"] = imu.mag;
        d["true_q"] = s.truth.q_ns;
        d["true_gyr"] = s.truth.gyr;
        d["true_acc"] = s.truth.acc;
        d["true_mag"] = s.truth.mag;
        d["position"] = s.truth.position;
        d["velocity"] = s.truth.velocity;
        d["acc_bias"] = s.truth.acc_bias;
        d["gyr_bias"] = s.truth.gyr_bias;
        d["mag_bias"] = s.truth.mag_bias;
        d["mag_disturbed"] = s.truth.mag_disturbed;
        d["acc_gain"] = s.sensor.acc.gain;
        d["gyr_gain"] = s.sensor.gyr.gain;
        d["mag_gain"] = s.sensor.mag.gain;
        d["g_up_n"] = s.g_up_n;
        d["m_n"] = s.m_n;
        d["acc_noise_std"] = s.acc_noise_std;
        d["gyr_noise_std"] = s.gyr_noise_std;
        d["mag_noise_std"] = s.mag_noise_std;
        d["rate_hz"] = s.recording.nominal_rate_hz;
        d["frame"] = std::string(to_string(s.frame));
        return d;
      },
      arg("scenario"), py::kw_only(), arg("seed") = 1, arg("rate_hz") = 100.0,
      arg("duration_s") = 0.0, arg("frame") = "enu", arg("ideal_sensor") = false,
      "Simulate a scenario (see scenario_names()). Returns a dict of arrays: t [s] (N), acc "
      "[m/s²], gyr [rad/s], mag [µT] (N×3, measured), true_q (N×4 [w x y z], q_ns), true_gyr, "
      "true_acc (specific force), true_mag, position [m], velocity [m/s], acc_bias, gyr_bias, "
      "mag_bias (N×3, the bias b of each sample), mag_disturbed (N, 1 where a magnetic "
      "disturbance is present), and the constants acc_gain, gyr_gain, mag_gain (3×3 D, so that "
      "y = D x + b + noise per sample, e.g. acc = true_acc @ acc_gain.T + acc_bias + e), g_up_n, "
      "m_n, *_noise_std, rate_hz, frame.");
}
}  // namespace mova::python
