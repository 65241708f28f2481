#pragma once
// Each area registers its functions in the extension module from its own file (bind_<area>.cpp).

#include <pybind11/pybind11.h>

#include <nlohmann/json_fwd.hpp>

#include <string>
#include <vector>

#include "mova/core/recording.hpp"

namespace mova::python {
void bind_core(pybind11::module_& m);
void bind_rotation(pybind11::module_& m);
void bind_io(pybind11::module_& m);
void bind_signal(pybind11::module_& m);
void bind_sim(pybind11::module_& m);
void bind_orientation(pybind11::module_& m);
void bind_ekf(pybind11::module_& m);
void bind_tremor(pybind11::module_& m);
void bind_calibration(pybind11::module_& m);
void bind_joint(pybind11::module_& m);
void bind_control(pybind11::module_& m);
void bind_balance(pybind11::module_& m);
void bind_sysid(pybind11::module_& m);
void bind_plausibility(pybind11::module_& m);

/// A Recording from a Python object with t_s and acc/gyr/mag arrays (what read_recording
/// returns, or any namespace like it), checked; defined in bind_io.cpp.
Recording from_object(const pybind11::object& object);
/// The Python namespace read_recording returns (t_s, acc, gyr, mag, imus, extra, ...); bind_io.cpp.
pybind11::object to_namespace(const Recording& recording);
/// A library message with its option members ("ReadOptions::rate_hz") named as the Python
/// keywords ("rate_hz"); what mova.Error carries. bind_io.cpp.
std::string with_python_names(std::string message);
/// with_python_names of each message.
std::vector<std::string> with_python_names(const std::vector<std::string>& messages);
/// An (N, 3) array argument named `name` [unit] as Samples3 (N >= 2), or a mova.Error naming
/// it and the shape it got; bind_tremor.cpp.
Samples3 samples_arg(const pybind11::object& object, const char* name, const char* unit);
/// A library JSON value (a result's to_json) as Python objects: dict, list, str, bool, int,
/// float, None for null; numbers kept as they are. json_to_python.cpp.
pybind11::object to_python(const nlohmann::json& j);
}  // namespace mova::python
