// Orientation for Python: mova.estimate_orientation(recording, ...) and BROAD's error metric.

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <optional>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "mova/core/error.hpp"
#include "mova/orientation/estimate.hpp"

namespace mova::python {
namespace {

namespace py = pybind11;

// The table's names; Python's own wording of the error, kept from before.
orientation::MagnetometerUse parse_magnetometer(const std::string& name) {
  if (const std::optional<orientation::MagnetometerUse> use =
          find_enum<orientation::MagnetometerUse>(name))
    return *use;
  std::string choices;
  for (const std::string& printed : enum_printed_names<orientation::MagnetometerUse>())
    choices += (choices.empty() ? "" : ", ") + printed;
  throw ConfigError("magnetometer must be one of " + choices + " (got '" + name + "')");
}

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
  using py::arg;
  m.def(
      "estimate_orientation",
      [](const py::object& recording, const std::string& frame,
         const std::optional<std::string>& magnetometer, bool smooth, bool thesis, std::size_t imu,
         const std::map<std::string, std::string>& params) {
        orientation::OrientationOptions o =
            thesis ? orientation::OrientationOptions::thesis() : orientation::OrientationOptions{};
        o.frame = parse_enum<NavFrame>(frame);
        if (magnetometer) o.magnetometer = parse_magnetometer(*magnetometer);
        o.smooth = smooth;
        for (const auto& [name, value] : params) o.set(name, value);
        const Recording rec = from_object(recording);
        const orientation::OrientationResult r = orientation::estimate_orientation(rec, o, imu);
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
        d["magnetometer"] = to_string(r.options.magnetometer);
        d["smoothed"] = r.smoothed;
        d["warnings"] = with_python_names(r.warnings);
        d["report"] = with_python_names(r.brief_report());
        return d;
      },
      arg("recording"), py::kw_only(), arg("frame") = "enu", arg("magnetometer") = py::none(),
      arg("smooth") = false, arg("thesis") = false, arg("imu") = 0,
      arg("params") = std::map<std::string, std::string>{},
      "Orientation of every sample (EKF with orientation-deviation states, thesis 3.2).\n\n"
      "recording: what read_recording returns (or any object with t_s, acc, gyr, mag).\n"
      "frame: 'enu', 'nwu', 'ned'. magnetometer: 'heading' (the default's), 'vector' (the\n"
      "thesis'), 'initial-heading' (Paper II), 'none' (6D); None keeps the preset's. smooth: RTS "
      "smoother (offline).\n"
      "thesis: the plain filter of thesis 3.2. params: {name: value} tuning options, as the\n"
      "CLI's --param. Returns a dict: t_s, q_ns (N×4 [w x y z], sensor → navigation frame),\n"
      "gyr_bias (N×3 rad/s), orientation_std_rad (N×3), flags (dict of boolean arrays),\n"
      "init_q_ns, init_gyr_bias, init_rest_s, magnetometer, smoothed, warnings, report.");
  m.def(
      "orientation_errors",
      [](const Quaternions& q_est, const Quaternions& q_ref, const std::vector<bool>& mask) {
        const orientation::OrientationErrors e =
            orientation::orientation_errors(q_est, q_ref, mask);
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
