#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <nlohmann/json.hpp>
#include <optional>

#include "bindings.hpp"
#include "mova/core/allan.hpp"
#include "mova/core/stationary.hpp"
#include "mova/core/statistics.hpp"
#include "mova/core/statistics_json.hpp"
#include "options_binding.hpp"

namespace py = pybind11;

namespace mova::python {
void bind_core(py::module_& m) {
  py::class_<AxisStatistics>(m, "AxisStatistics",
                             "Per-axis sample statistics, thesis (3.10)-(3.12)")
      .def_readonly("mean", &AxisStatistics::mean, "(3,) sample mean (3.10)")
      .def_readonly("variance", &AxisStatistics::variance, "(3,) unbiased variance (3.12)")
      .def_readonly("covariance", &AxisStatistics::covariance, "(3,3) diagonal Sigma (3.11)")
      .def_readonly("std", &AxisStatistics::std, "(3,) standard deviation")
      .def_readonly("count", &AxisStatistics::count)
      .def_readonly("begin", &AxisStatistics::begin)
      .def_readonly("end", &AxisStatistics::end)
      .def("brief_report", &AxisStatistics::brief_report, py::arg("unit") = "")
      .def(
          "to_dict", [](const AxisStatistics& s) { return to_python(to_json(s)); },
          "The block of one sensor in mova stats --json (samples, first_sample, end_sample, "
          "mean, variance, std, covariance).");

  m.def(
      "axis_statistics",
      [](const Samples3& samples, Eigen::Index begin, std::optional<Eigen::Index> end) {
        return axis_statistics(samples, begin, end.value_or(samples.rows()));
      },
      py::call_guard<py::gil_scoped_release>(), py::arg("samples"), py::arg("begin") = 0,
      py::arg("end") = py::none(),
      "Sample mean, unbiased variance and diagonal Sigma of rows [begin, end) of an (N,3) "
      "array.");
  m.def("gyroscope_bias", &gyroscope_bias, py::call_guard<py::gil_scoped_release>(), py::arg("gyr"),
        py::arg("begin"), py::arg("end"),
        "Gyroscope bias (3.30): sample mean of gyr [rad/s] over the stationary rows "
        "[begin, end).");

  OptionsClass<StationaryOptions>(m, "StationaryOptions", "Options of detect_stationary (SI units)")
      .field("window_s", &StationaryOptions::window_s, "[s] centred moving window, > 0")
      .field("gyr_norm_std_max_rad_s", &StationaryOptions::gyr_norm_std_max_rad_s,
             "[rad/s] max moving std of |gyr|")
      .field("gyr_norm_mean_max_rad_s", &StationaryOptions::gyr_norm_mean_max_rad_s,
             "[rad/s] max moving mean of |gyr| (inf disables)")
      .field("acc_std_max_m_s2", &StationaryOptions::acc_std_max_m_s2,
             "[m/s²] max moving spread of the accelerometer vector")
      .field("min_duration_s", &StationaryOptions::min_duration_s, "[s] shortest segment kept")
      .field("max_gap_s", &StationaryOptions::max_gap_s,
             "[s] longest disturbance that does not split a rest")
      .finish()
      .def("validate", &StationaryOptions::validate);
  py::class_<StationarySegment>(m, "StationarySegment", "Stationary samples [begin, end)")
      .def_readonly("begin", &StationarySegment::begin)
      .def_readonly("end", &StationarySegment::end)
      .def_readonly("begin_s", &StationarySegment::begin_s)
      .def_readonly("end_s", &StationarySegment::end_s)
      .def_property_readonly("duration_s", &StationarySegment::duration_s)
      .def("__repr__",
           [](const StationarySegment& s) {
             return "StationarySegment(begin=" + std::to_string(s.begin) +
                    ", end=" + std::to_string(s.end) + ")";
           })
      .def(
          "to_dict", [](const StationarySegment& s) { return to_python(to_json(s)); },
          "A segment as mova info --json writes it: begin_sample, end_sample, begin_s, end_s.");
  py::class_<StationaryResult>(m, "StationaryResult")
      .def_readonly("segments", &StationaryResult::segments)
      .def_readonly("gyr_norm_std", &StationaryResult::gyr_norm_std)
      .def_readonly("acc_std", &StationaryResult::acc_std)
      .def_readonly("window_samples", &StationaryResult::window_samples)
      .def_readonly("rate_hz", &StationaryResult::rate_hz)
      .def_readonly("used_acc", &StationaryResult::used_acc)
      .def_readonly("used_gyr", &StationaryResult::used_gyr)
      .def_property_readonly("stationary_duration_s", &StationaryResult::stationary_duration_s)
      .def("brief_report", &StationaryResult::brief_report);
  m.def(
      "detect_stationary",
      [](const Eigen::VectorXd& t_s, const std::optional<Samples3>& acc,
         const std::optional<Samples3>& gyr, const py::object& options, const py::kwargs& kwargs) {
        const auto o = options_from<StationaryOptions>(options, kwargs);
        const Samples3 none(0, 3);
        py::gil_scoped_release release;
        return detect_stationary(t_s, acc ? *acc : none, gyr ? *gyr : none, o);
      },
      py::arg("t_s"), py::arg("acc") = py::none(), py::arg("gyr") = py::none(),
      py::arg("options") = py::none(),
      "Stationary segments from t_s (N,) [s], acc (N,3) [m/s^2] and/or gyr (N,3) [rad/s].\n"
      "options: a StationaryOptions, or None; keywords (window_s=…) change members of it.");
  m.def("moving_std", &moving_std, py::call_guard<py::gil_scoped_release>(), py::arg("x"),
        py::arg("window_samples"),
        "Centred moving (unbiased) standard deviation of x (N,), odd window >= 3.");

  OptionsClass<AllanOptions>(m, "AllanOptions", "Options of allan_deviation")
      .field("points_per_decade", &AllanOptions::points_per_decade,
             "τ grid density, 1..100 (log-spaced cluster sizes)")
      .field("max_cluster_fraction", &AllanOptions::max_cluster_fraction,
             "largest cluster size as a fraction of N, in (0, 0.5]")
      .field("slope_tolerance", &AllanOptions::slope_tolerance,
             "points within this of slope ∓½ feed the noise-density (rate-random-walk) fit")
      .finish()
      .def("validate", &AllanOptions::validate);
  py::class_<AllanDeviation>(m, "AllanDeviation", "Overlapping Allan deviation of one axis")
      .def_readonly("tau_s", &AllanDeviation::tau_s)
      .def_readonly("cluster_size", &AllanDeviation::cluster_size)
      .def_readonly("adev", &AllanDeviation::adev)
      .def_readonly("adev_sigma", &AllanDeviation::adev_sigma)
      .def_readonly("noise_density", &AllanDeviation::noise_density)
      .def_readonly("bias_instability", &AllanDeviation::bias_instability)
      .def_readonly("tau_at_minimum_s", &AllanDeviation::tau_at_minimum_s)
      .def_readonly("rate_random_walk", &AllanDeviation::rate_random_walk)
      .def_readonly("rate_hz", &AllanDeviation::rate_hz)
      .def_readonly("samples", &AllanDeviation::samples)
      .def("brief_report", &AllanDeviation::brief_report, py::arg("unit") = "")
      .def(
          "to_dict", [](const AllanDeviation& a) { return to_python(to_json(a)); },
          "One axis' block of \"allan\" in mova stats --allan --json.");
  m.def(
      "allan_deviation",
      [](const Eigen::VectorXd& y, double rate_hz, const py::object& options,
         const py::kwargs& kwargs) {
        const auto o = options_from<AllanOptions>(options, kwargs);
        py::gil_scoped_release release;
        return allan_deviation(y, rate_hz, o);
      },
      py::arg("y"), py::arg("rate_hz"), py::arg("options") = py::none(),
      "Overlapping Allan deviation of y (N,) sampled at rate_hz [Hz]; options: an AllanOptions\n"
      "or None, keywords (points_per_decade=…) change members of it.");
  m.def(
      "allan_deviation_per_axis",
      [](const Samples3& samples, double rate_hz, const py::object& options,
         const py::kwargs& kwargs) {
        const auto o = options_from<AllanOptions>(options, kwargs);
        py::gil_scoped_release release;
        const auto a = allan_deviation_per_axis(samples, rate_hz, o);
        return std::vector<AllanDeviation>(a.begin(), a.end());
      },
      py::arg("samples"), py::arg("rate_hz"), py::arg("options") = py::none(),
      "allan_deviation of each column of an (N,3) array; a list of three results.");
}
}  // namespace mova::python
