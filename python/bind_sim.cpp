// The simulator for Python: mova.ScenarioOptions (keywords = the C++ member names),
// mova.simulate(scenario, options=None, **kwargs) and mova.simulate_phone_task(...), which return a
// mova._results.Simulation (a dict of NumPy arrays; to_dict() = sim::to_json, the sensor keys of
// `mova simulate --json`). Both release the GIL while they simulate.

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "bindings.hpp"
#include "mova/core/error.hpp"
#include "mova/sim/phone_task.hpp"
#include "mova/sim/scenarios.hpp"
#include "mova/sim/simulator_json.hpp"
#include "options_binding.hpp"
#include "result.hpp"

namespace mova::python {
namespace {

/// The arrays of a simulated recording, as mova.simulate() returns them.
pybind11::dict recording_dict(const sim::SimulatedRecording& s) {
  namespace py = pybind11;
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
  py::dict extra;
  for (const ExtraColumn& c : s.extra_truth) extra[py::str(c.name)] = c.values;
  d["extra_truth"] = extra;
  // The recording as a real sensor would give it (every IMU: two-link has imus[0] and imus[1]),
  // ready for estimate_orientation, estimate_joint_centre, ...
  d["recording"] = to_namespace(s.recording);
  return d;
}

Hand hand_from(const std::string& s) {
  // Core's table spells the hands; the simulator needs a real one, not "unknown".
  const std::optional<Hand> hand = find_enum<Hand>(s);
  if (hand && *hand != Hand::kUnknown) return *hand;
  throw ConfigError("simulate_phone_task: hand_order entry '" + s +
                    "' is not a hand. Fix: use \"right\" or \"left\"");
}

}  // namespace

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
  OptionsClass<sim::ScenarioOptions>(m, "ScenarioOptions", "Settings of simulate(scenario)")
      .field("seed", &sim::ScenarioOptions::seed, "random seed (noise, random trajectories)")
      .field("rate_hz", &sim::ScenarioOptions::rate_hz, "[Hz] sampling rate, > 0")
      .field("duration_s", &sim::ScenarioOptions::duration_s,
             "[s] 0: the scenario's default; otherwise >= its minimum")
      .enum_field("frame", &sim::ScenarioOptions::frame, "navigation frame: 'enu' or 'ned'")
      .field("ideal_sensor", &sim::ScenarioOptions::ideal_sensor,
             "no noise, bias, gain error or saturation")
      .finish()
      .def("validate", &sim::ScenarioOptions::validate);
  m.def(
      "simulate",
      [](const std::string& scenario, const py::object& options, const py::kwargs& kwargs) {
        const auto o = options_from<sim::ScenarioOptions>(options, kwargs);
        o.validate();
        std::optional<sim::SimulatedRecording> s;
        {
          py::gil_scoped_release release;
          s = sim::simulate_scenario(scenario, o);
        }
        return make_result("Simulation", recording_dict(*s), sim::to_json(*s));
      },
      arg("scenario"), arg("options") = py::none(),
      "Simulate a scenario (see scenario_names()). options: a ScenarioOptions; keywords set its "
      "members (seed=1, rate_hz=100, duration_s=0, frame='enu', ideal_sensor=False). Returns a "
      "Simulation, a dict of arrays: t [s] (N), acc "
      "[m/s²], gyr [rad/s], mag [µT] (N×3, measured), true_q (N×4 [w x y z], q_ns), true_gyr, "
      "true_acc (specific force), true_mag, position [m], velocity [m/s], acc_bias, gyr_bias, "
      "mag_bias (N×3, the bias b of each sample), mag_disturbed (N, 1 where a magnetic "
      "disturbance is present), and the constants acc_gain, gyr_gain, mag_gain (3×3 D, so that "
      "y = D x + b + noise per sample, e.g. acc = true_acc @ acc_gain.T + acc_bias + e), g_up_n, "
      "m_n, *_noise_std, rate_hz, frame, and extra_truth (dict of the scenario's own truth "
      "columns, e.g. phone-to-ear's true_tremor_x_m, held, cycle, hand), and recording (the "
      "Recording a real sensor would give, every IMU in recording.imus: two-link has two). "
      "to_dict() is "
      "`mova simulate --json` without scenario, seed, rate_hz, samples, duration_s, frame and "
      "output.");
  using sim::TremorProfile;
  OptionsClass<TremorProfile>(m, "TremorProfile", "One hand's simulated tremor (Paper IV's task)")
      .field("amplitude_min_mm", &TremorProfile::amplitude_min_mm,
             "[mm] lowest envelope A, 0 < min <= max")
      .field("amplitude_max_mm", &TremorProfile::amplitude_max_mm, "[mm] highest envelope A, <= 10")
      .field("frequency_hz", &TremorProfile::frequency_hz, "[Hz] centre frequency f0, in [3, 12]")
      .field("frequency_drift_hz", &TremorProfile::frequency_drift_hz,
             "[Hz] f(t) drifts within f0 ± drift")
      .field("rotation_deg", &TremorProfile::rotation_deg,
             "[deg] amplitude of the rotational tremor angle, in [0, 10]")
      .finish()
      .def("validate", [](const TremorProfile& p) { p.validate(); });
  using sim::PhoneTaskOptions;
  OptionsClass<PhoneTaskOptions>(m, "PhoneTaskOptions",
                                 "Paper IV's task: the phone lifted to the ear and back")
      .field("cycles_per_hand", &PhoneTaskOptions::cycles_per_hand, "cycles per hand, [1, 100]")
      .property(
          "hand_order",
          [](const PhoneTaskOptions& o) {
            std::vector<std::string> out;
            for (const Hand h : o.hand_order) out.push_back(to_string(h));
            return out;
          },
          [](PhoneTaskOptions& o, const std::vector<std::string>& hands) {
            o.hand_order.clear();
            for (const std::string& h : hands) o.hand_order.push_back(hand_from(h));
          },
          "one block of cycles per entry: ['right', 'left']")
      .field("right", &PhoneTaskOptions::right, "TremorProfile of the right hand (1-4 mm, 5.5 Hz)")
      .field("left", &PhoneTaskOptions::left, "TremorProfile of the left hand (1.5-5 mm, 6 Hz)")
      .field("cycle_min_s", &PhoneTaskOptions::cycle_min_s, "[s] shortest cycle, >= 2")
      .field("cycle_max_s", &PhoneTaskOptions::cycle_max_s, "[s] longest cycle, <= 60")
      .field("rest_s", &PhoneTaskOptions::rest_s, "[s] rest on the table between cycles")
      .field("duration_s", &PhoneTaskOptions::duration_s,
             "[s] 0: as the cycles need; longer: a longer final rest")
      .field("seed", &PhoneTaskOptions::seed, "seed of the task (paths, durations, tremor)")
      .finish()
      .def("validate", &PhoneTaskOptions::validate);
  m.def(
      "simulate_phone_task",
      [](const py::object& options, const py::kwargs& kwargs) {
        // The sensor's keywords are not PhoneTaskOptions members: rate_hz, frame, ideal_sensor,
        // with_mag, noise_seed (the sensor noise's seed) and calibrated_acc.
        py::dict rest(kwargs);
        auto pop = [&rest](const char* name) {
          return rest.contains(name) ? py::object(rest.attr("pop")(name)) : py::object(py::none());
        };
        const py::object rate_hz = pop("rate_hz");
        const py::object frame = pop("frame");
        const py::object ideal_sensor = pop("ideal_sensor");
        const py::object with_mag = pop("with_mag");
        const py::object noise_seed = pop("noise_seed");
        const py::object calibrated_acc = pop("calibrated_acc");
        PhoneTaskOptions task;
        try {
          task = options_from<PhoneTaskOptions>(options, rest);
        } catch (const ConfigError& e) {
          const std::string what = e.what();
          if (what.find(" of PhoneTaskOptions;") == std::string::npos) throw;
          throw ConfigError(what +
                            "; and the sensor's: rate_hz, frame, ideal_sensor, with_mag, "
                            "noise_seed, calibrated_acc");
        }
        task.validate();
        sim::SimulationOptions so;
        if (!rate_hz.is_none()) so.rate_hz = keyword_value<double>(rate_hz, "rate_hz", "a number");
        if (!frame.is_none())
          so.frame = parse_enum<NavFrame>(keyword_value<std::string>(frame, "frame", "a frame"));
        const bool ideal =
            !ideal_sensor.is_none() && keyword_value<bool>(ideal_sensor, "ideal_sensor", "a bool");
        so.sensor = ideal ? sim::SensorModel::ideal() : sim::SensorModel::mems();
        if (!calibrated_acc.is_none() &&
            keyword_value<bool>(calibrated_acc, "calibrated_acc", "a bool")) {
          // as after Paper I's calibration: noise only
          so.sensor.acc.bias.setZero();
          so.sensor.acc.gain.setIdentity();
        }
        so.with_mag = with_mag.is_none() || keyword_value<bool>(with_mag, "with_mag", "a bool");
        so.seed = noise_seed.is_none()
                      ? 1
                      : keyword_value<std::uint64_t>(noise_seed, "noise_seed", "an integer");
        std::optional<sim::PhoneTaskRecording> simulated;
        {
          py::gil_scoped_release release;
          simulated = sim::simulate_phone_task(task, so);
        }
        const sim::PhoneTaskRecording& r = *simulated;
        py::dict d = recording_dict(r.sim);
        const sim::PhoneTaskTruth& t = r.task;
        Eigen::MatrixXd cycles(static_cast<Eigen::Index>(t.cycles.size()), 2);
        std::vector<std::string> hands;
        for (std::size_t i = 0; i < t.cycles.size(); ++i) {
          cycles(static_cast<Eigen::Index>(i), 0) = t.cycles[i].start_s;
          cycles(static_cast<Eigen::Index>(i), 1) = t.cycles[i].end_s;
          hands.push_back(to_string(t.hands[i]));
        }
        d["cycles"] = cycles;
        d["hands"] = hands;
        d["tremor_n"] = t.tremor_n;
        d["voluntary_velocity_n"] = t.voluntary_velocity_n;
        d["tremor_frequency_hz"] = t.tremor_frequency_hz;
        d["tremor_envelope_m"] = t.tremor_envelope_m;
        d["projected_amplitude_m"] = t.projected_amplitude_m;
        d["held"] = t.held;
        d["cycle"] = t.cycle;
        d["hand"] = t.hand;
        return make_result("Simulation", d, sim::to_json(r.sim));
      },
      arg("options") = py::none(),
      "Paper IV's task (phone lifted to the ear and back, cycles_per_hand per hand in "
      "hand_order) with a known tremor. options: a PhoneTaskOptions; keywords set its members "
      "(seed, cycles_per_hand, hand_order, right, left — TremorProfile or dicts overriding "
      "amplitude_min_mm, amplitude_max_mm, frequency_hz, frequency_drift_hz, rotation_deg; "
      "defaults 1-4 mm, 5.5±0.5 Hz, 1° right; 1.5-5 mm, 6±0.5 Hz, 1.5° left — cycle_min_s, "
      "cycle_max_s, rest_s, duration_s) and the sensor's: rate_hz=100, frame='enu', "
      "ideal_sensor=False, with_mag=True, noise_seed=1 (the sensor noise), calibrated_acc=False "
      "(no accelerometer bias or gain error, as after Paper I's calibration, the noise kept). "
      "Returns a Simulation: simulate()'s keys plus cycles (n×2 [s] lift-off, put-down), hands "
      "(list of 'right'/'left'), tremor_n (N×3 [m], nav frame), voluntary_velocity_n (N×3 "
      "[m/s]), tremor_frequency_hz, tremor_envelope_m, projected_amplitude_m (|tremor| in the "
      "plane ⟂ voluntary velocity), held, cycle (0 or 1..n), hand (0, 1 right, 2 left), all N.");
}
}  // namespace mova::python
