// Plausibility checks (mova/core/plausibility.hpp): the warnings as a list of dicts.

#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <nlohmann/json.hpp>

#include "bindings.hpp"
#include "mova/core/plausibility.hpp"
#include "result.hpp"

namespace py = pybind11;

namespace mova::python {
namespace {

// The dict names the option as the Python keyword that sets it (ReadOptions::gyr_unit →
// gyr_unit); to_dict() is the library's JSON of the warning, as in mova … --json: the option as
// the library names it (the CLI adds the flag), the message in Python's words.
py::object to_result(const Warning& w) {
  py::dict d;
  d["code"] = w.code;
  d["message"] = with_python_names(w.message);
  d["option"] = with_python_names(w.option);
  d["value"] = w.value;
  Warning worded = w;
  worded.message = with_python_names(w.message);
  return make_result("PlausibilityWarning", d, to_json(worded));
}

}  // namespace

void bind_plausibility(py::module_& m) {
  m.def(
      "check_plausibility",
      [](const py::object& recording) {
        const Recording rec = from_object(recording);
        std::vector<Warning> warnings;
        {
          py::gil_scoped_release release;
          warnings = check_plausibility(rec);
        }
        py::list out;
        for (const Warning& w : warnings) out.append(to_result(w));
        return out;
      },
      py::arg("recording"),
      "Plausibility warnings of a recording (gyroscope unit, accelerometer norm at rest, "
      "gyroscope bias): a list of mova.PlausibilityWarning (dicts code, message, option, value; "
      "to_dict() is the entry in the warnings of mova … --json).");
  m.def(
      "check_gyroscope_unit",
      [](const py::object& recording, std::size_t imu) {
        const Recording rec = from_object(recording);
        GyrUnitCheck c;
        {
          py::gil_scoped_release release;
          c = check_gyroscope_unit(rec, {}, imu);
        }
        py::dict d;
        d["verdict"] = to_string(c.verdict);
        d["scale"] = c.scale;
        d["intervals"] = c.intervals;
        d["field_intervals"] = c.field_intervals;
        d["total_rotation_deg"] = c.total_rotation_deg;
        d["residual_deg"] = c.residual_deg;
        d["residual_unscaled_deg"] = c.residual_unscaled_deg;
        d["reason"] = c.reason;
        return make_result("GyroscopeUnitCheck", d);
      },
      py::arg("recording"), py::arg("imu") = 0,
      "Whether the gyroscope's unit agrees with the turns the accelerometer (gravity) and an "
      "undisturbed magnetometer (the field) show: verdict, scale (the factor the stored "
      "gyroscope needs; ~57.3 for rad/s read as deg/s), intervals, field_intervals (those the "
      "magnetometer constrained too), total_rotation_deg, residual_deg, residual_unscaled_deg, "
      "reason.");
}

}  // namespace mova::python
