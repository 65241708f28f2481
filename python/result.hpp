#pragma once
// Typed results for Python: a dict of NumPy arrays and numbers (what the bindings build) wrapped in
// a class of python/mova/_results.py that adds attribute access and to_dict() = the library's JSON.

#include <pybind11/pybind11.h>

#include <nlohmann/json.hpp>

#include "bindings.hpp"

namespace mova::python {

/// mova._results.<class_name>(values, to_python(json)): `values` is what Python reads (arrays,
/// tuples), `json` the result's to_json, which to_dict() returns (the CLI's --json without the
/// keys only the CLI adds). A null json means the result has no JSON form.
inline pybind11::object make_result(const char* class_name, const pybind11::dict& values,
                                    const nlohmann::json& json = nullptr) {
  return pybind11::module_::import("mova._results")
      .attr(class_name)(values, json.is_null() ? pybind11::none() : to_python(json));
}

}  // namespace mova::python
