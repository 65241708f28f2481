// Orientation for Python: mova.OrientationOptions, mova.estimate_orientation(recording, ...) and
// BROAD's error metric (the streaming filter is in bind_ekf.cpp).

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bindings.hpp"
#include "mova/core/error.hpp"
#include "mova/orientation/ekf.hpp"
#include "mova/orientation/estimate.hpp"
#include "mova/orientation/estimate_json.hpp"
#include "options_binding.hpp"
#include "result.hpp"

namespace mova::python {
namespace {

namespace py = pybind11;

// Each flag of OrientationResult::flags as a boolean array.
py::dict flags_dict(const orientation::OrientationResult& r) {
  const std::pair<const char*, orientation::OrientationFlag> names[] = {
      {"acc_used", orientation::kAccUsed},           {"mag_used", orientation::kMagUsed},
      {"mag_disturbed", orientation::kMagDisturbed}, {"at_rest", orientation::kAtRest},
      {"acc_saturated", orientation::kAccSaturated}, {"gyr_saturated", orientation::kGyrSaturated}};
  py::dict d;
  for (const auto& [name, flag] : names) {
    Eigen::Array<bool, Eigen::Dynamic, 1> a(static_cast<Eigen::Index>(r.flags.size()));
    for (std::size_t k = 0; k < r.flags.size(); ++k) {
      a(static_cast<Eigen::Index>(k)) = (r.flags[k] & flag) != 0;
    }
    d[name] = a;
  }
  return d;
}

}  // namespace

void bind_orientation(py::module_& m) {
  using orientation::OrientationOptions;
  using py::arg;
  OptionsClass<OrientationOptions>(
      m, "OrientationOptions",
      "Options of OrientationEkf and estimate_orientation (docs/orientation.md): the C++ members "
      "as keywords, units in their names. OrientationOptions() is the project's best online 9D "
      "configuration; OrientationOptions.thesis() the plain filter of thesis 3.2.")
      .enum_field("frame", &OrientationOptions::frame,
                  "navigation frame of q_ns: 'enu', 'nwu' or 'ned'")
      .enum_field("magnetometer", &OrientationOptions::magnetometer,
                  "'none' (6D), 'initial-heading' (Paper II), 'heading' (heading-only updates), "
                  "'vector' (the thesis' full 3D update)")
      .enum_field("initial_pose", &OrientationOptions::initial_pose,
                  "batch initialisation: 'stationary' (TRIAD on the initial rest) or 'identity' "
                  "(the sensor's first pose, Paper IV)")
      .field("gravity_m_s2", &OrientationOptions::gravity_m_s2, "[m/s²] |g| read at rest, > 0")
      .field("init_rest_max_start_s", &OrientationOptions::init_rest_max_start_s,
             "[s] the initial rest must start within this time of the first sample, >= 0")
      .field("init_fallback_window_s", &OrientationOptions::init_fallback_window_s,
             "[s] without an initial rest, the first this-long of samples are averaged, > 0")
      .field("restart_after_gap_s", &OrientationOptions::restart_after_gap_s,
             "[s] a longer time step restarts the filter after it, > 0")
      .field("stationary", &OrientationOptions::stationary,
             "StationaryOptions of the initial-rest detector (batch only); a dict sets members")
      .field("gyr_noise_density_rad_s_sqrt_hz",
             &OrientationOptions::gyr_noise_density_rad_s_sqrt_hz,
             "[rad/s/√Hz] gyroscope white-noise density, > 0")
      .field("gyr_scale_uncertainty", &OrientationOptions::gyr_scale_uncertainty,
             "[-] relative gyroscope scale and misalignment uncertainty per sample, >= 0")
      .field("gyr_midpoint", &OrientationOptions::gyr_midpoint,
             "integrate the mean of the two samples that bound each step")
      .field("estimate_bias", &OrientationOptions::estimate_bias,
             "estimate the gyroscope bias as three more states")
      .field("bias_initial_std_rad_s", &OrientationOptions::bias_initial_std_rad_s,
             "[rad/s] prior std of each bias component without an initial rest, > 0")
      .field("bias_random_walk_rad_s_sqrt_s", &OrientationOptions::bias_random_walk_rad_s_sqrt_s,
             "[rad/s/√s] bias random walk, >= 0")
      .field("acc_gate_rel", &OrientationOptions::acc_gate_rel,
             "[-] accelerometer used when | |y| - |g| | <= gate·|g| (thesis 6.6.3), > 0")
      .field("acc_lowpass_tau_s", &OrientationOptions::acc_lowpass_tau_s,
             "[s] low-pass of the specific force in the strapdown frame, >= 0 (0: raw samples)")
      .field("acc_noise_density_m_s2_sqrt_hz", &OrientationOptions::acc_noise_density_m_s2_sqrt_hz,
             "[m/s²/√Hz] noise density of the accelerometer measurement, > 0")
      .field("rest_detection", &OrientationOptions::rest_detection,
             "detect rest and update the bias from the gyroscope meanwhile")
      .field("rest_gyr_deviation_max_rad_s", &OrientationOptions::rest_gyr_deviation_max_rad_s,
             "[rad/s] rest: |gyr - low-passed gyr| below this, > 0")
      .field("rest_gyr_max_rad_s", &OrientationOptions::rest_gyr_max_rad_s,
             "[rad/s] rest: |low-passed gyr| below this, > 0")
      .field("rest_acc_deviation_max_m_s2", &OrientationOptions::rest_acc_deviation_max_m_s2,
             "[m/s²] rest: |acc - low-passed acc| below this, > 0")
      .field("rest_min_duration_s", &OrientationOptions::rest_min_duration_s,
             "[s] rest is declared after this long below the thresholds, > 0")
      .field("rest_filter_tau_s", &OrientationOptions::rest_filter_tau_s,
             "[s] time constant of the rest detector's low-pass, > 0")
      .field("rest_gyr_noise_floor_rad_s", &OrientationOptions::rest_gyr_noise_floor_rad_s,
             "[rad/s] floor of the per-sample gyroscope noise in the rest update, >= 0")
      .field("mag_heading_noise_density_rad_sqrt_hz",
             &OrientationOptions::mag_heading_noise_density_rad_sqrt_hz,
             "[rad/√Hz] noise density of the heading measurement ('heading'), > 0")
      .field("mag_noise_density_uT_sqrt_hz", &OrientationOptions::mag_noise_density_uT_sqrt_hz,
             "[µT/√Hz] noise density of each magnetometer axis ('vector'), > 0")
      .field("mag_rejection", &OrientationOptions::mag_rejection,
             "reject magnetometer samples whose norm or dip disagree with the reference")
      .field("mag_norm_tolerance_rel", &OrientationOptions::mag_norm_tolerance_rel,
             "[-] disturbed when | |m| - ref | > tol·ref, > 0")
      .field("mag_dip_tolerance_deg", &OrientationOptions::mag_dip_tolerance_deg,
             "[deg] disturbed when |dip - ref dip| > tol, > 0")
      .field("mag_min_undisturbed_s", &OrientationOptions::mag_min_undisturbed_s,
             "[s] updates resume once the field agrees for this long, >= 0")
      .field("mag_new_reference_s", &OrientationOptions::mag_new_reference_s,
             "[s] a field that holds its own norm and dip this long while turning becomes the "
             "reference, > 0")
      .field("mag_new_reference_min_rate_rad_s",
             &OrientationOptions::mag_new_reference_min_rate_rad_s,
             "[rad/s] the sensor turns above this rate, >= 0")
      .field("smooth", &OrientationOptions::smooth,
             "batch only: RTS smoother after the filter (offline, not causal)")
      .finish()
      .def_static(
          "thesis",
          [](const py::kwargs& kwargs) {
            py::object o = py::cast(OrientationOptions::thesis());
            set_options(o, kwargs);
            return o.cast<OrientationOptions>();
          },
          "The plain filter of thesis 3.2 (raw accelerometer with the 5 % gate, 3 states, the "
          "full magnetometer vector, no rest detection or disturbance rejection), with the "
          "members given as keywords changed.")
      .def("validate", &OrientationOptions::validate,
           "mova.Error naming the violated constraint and its value.");

  m.def(
      "estimate_orientation",
      [](const py::object& recording, const py::object& options, std::size_t imu, bool thesis,
         const py::kwargs& kwargs) {
        if (thesis && !options.is_none()) {
          throw ConfigError(
              "estimate_orientation: give thesis=True or options, not both. Fix: pass "
              "options=OrientationOptions.thesis(...)");
        }
        const OrientationOptions o = options_from<OrientationOptions>(
            thesis ? py::cast(OrientationOptions::thesis()) : options, kwargs);
        const Recording rec = from_object(recording);
        orientation::OrientationResult r;
        nlohmann::json json;
        {
          const py::gil_scoped_release release;  // pure C++ from here to the end of the block
          r = orientation::estimate_orientation(rec, o, imu);
          json = orientation::summary_to_json(r);
          json["warnings"] = with_python_names(r.warnings);
        }
        // As `mova orient` refuses to write it: an impossible input value (a finite 1e200 rad/s)
        // can overflow the filter, and every later orientation with it.
        for (Eigen::Index k = 0; k < r.q_ns.rows(); ++k) {
          if (r.q_ns.row(k).allFinite()) continue;
          throw Error("the orientation is not finite from sample " + std::to_string(k) +
                      " (t_s = " + py::repr(py::float_(r.t_s(k))).cast<std::string>() +
                      " s) on: the input holds a value no sensor measures there (check "
                      "recording.gyr, acc and mag near that sample and their units; drop or clip "
                      "it)");
        }
        py::dict d;
        d["t_s"] = r.t_s;
        d["q_ns"] = r.q_ns;
        d["gyr_bias"] = r.gyr_bias;
        d["orientation_std_rad"] = r.orientation_std_rad;
        d["flags"] = flags_dict(r);
        d["init_q_ns"] = r.init.q_ns;
        d["init_gyr_bias"] = r.init.gyr_bias;
        d["init_rest_s"] =
            r.init.rest ? py::object(py::make_tuple(r.init.rest->begin_s, r.init.rest->end_s))
                        : py::object(py::none());
        // What OrientationEkf.initialize(init_q_ns, init_gyr_bias, mag_reference=...) needs to
        // start where this estimate started.
        d["init_mag_reference"] =
            r.init.mag_ref.valid() ? py::cast(r.init.mag_ref) : py::object(py::none());
        d["magnetometer"] = to_string(r.options.magnetometer);
        d["smoothed"] = r.smoothed;
        d["warnings"] = with_python_names(r.warnings);
        d["report"] = with_python_names(r.brief_report());
        return make_result("OrientationEstimate", d, json);
      },
      arg("recording"), arg("options") = py::none(), py::kw_only(), arg("imu") = 0,
      arg("thesis") = false,
      "Orientation of every sample (EKF with orientation-deviation states, thesis 3.2), the\n"
      "GIL released while it runs.\n\n"
      "recording: what read_recording returns (or any object with t_s, acc, gyr, mag).\n"
      "options: an OrientationOptions (None: the defaults); keywords set its members, e.g.\n"
      "frame='ned', magnetometer='vector' ('none' for 6D, 'initial-heading' for Paper II),\n"
      "smooth=True (RTS smoother, offline), acc_gate_rel=0.1. thesis=True starts from\n"
      "OrientationOptions.thesis(). imu: which IMU of a two-IMU recording (0 or 1).\n"
      "Returns an OrientationEstimate (a dict with attribute access): t_s, q_ns (N×4\n"
      "[w x y z], sensor → navigation frame), gyr_bias (N×3 rad/s), orientation_std_rad (N×3),\n"
      "flags (dict of boolean arrays), init_q_ns, init_gyr_bias, init_rest_s,\n"
      "init_mag_reference (the MagneticReference it started from, or None), magnetometer,\n"
      "smoothed, warnings, report; to_dict() is what `mova orient --json` writes (without the\n"
      "CLI's own keys), to_pandas() a table per sample.");
  m.def(
      "orientation_errors",
      [](const Quaternions& q_est, const Quaternions& q_ref, const std::vector<bool>& mask) {
        orientation::OrientationErrors e;
        {
          const py::gil_scoped_release release;
          e = orientation::orientation_errors(q_est, q_ref, mask);
        }
        py::dict d;
        d["total_rmse_deg"] = e.total_rmse_deg;
        d["heading_rmse_deg"] = e.heading_rmse_deg;
        d["inclination_rmse_deg"] = e.inclination_rmse_deg;
        d["samples"] = e.samples;
        return d;
      },
      arg("q_est"), arg("q_ref"), arg("mask") = std::vector<bool>{},
      "BROAD's metric: RMSE [deg] of the total, heading (about z) and inclination angles of\n"
      "q_est ⊙ q_ref* over the rows where mask is true (all when empty) and q_ref is finite.");
}

}  // namespace mova::python
