// set_options: keyword arguments onto a bound options object, with the errors named in Python's
// words (options_binding.hpp).

#include "options_binding.hpp"

#include <string>

#include "mova/core/error.hpp"

namespace mova::python {

namespace py = pybind11;

void set_options(py::object& options, const py::dict& kwargs) {
  const py::tuple fields = options.attr("_fields");
  const auto type = py::type::handle_of(options).attr("__name__").cast<std::string>();
  for (const auto& [key, value] : kwargs) {
    const auto name = py::str(key).cast<std::string>();
    if (!fields.contains(py::str(name))) {
      std::string valid;
      for (const py::handle field : fields) {
        // Appended piece by piece: "literal" + std::string trips GCC 12's -Wstringop-overflow.
        if (!valid.empty()) valid += ", ";
        valid += field.cast<std::string>();
      }
      throw ConfigError("unknown option '" + name + "' of " + type + "; valid: " + valid);
    }
    py::object current = options.attr(name.c_str());
    if (py::isinstance<py::dict>(value) && py::hasattr(current, "_fields")) {
      set_options(current, py::reinterpret_borrow<py::dict>(value));  // nested, in place
      continue;
    }
    try {
      options.attr(name.c_str()) = value;
    } catch (py::error_already_set& e) {
      // A TypeError, or pybind11's ValueError for a str that is not one character (a char
      // member); a mova.Error (a ValueError too: an enum's unknown name) says more as it is.
      const bool wrong_value = e.matches(PyExc_ValueError) &&
                               !e.matches(py::module_::import("mova._mova").attr("Error").ptr());
      if (!e.matches(PyExc_TypeError) && !wrong_value) throw;
      throw ConfigError(type + "." + name + " must be of type " +
                        py::type::handle_of(current).attr("__name__").cast<std::string>() +
                        " (like its default, " + py::repr(current).cast<std::string>() + "), got " +
                        py::repr(value).cast<std::string>());
    }
  }
}

}  // namespace mova::python
