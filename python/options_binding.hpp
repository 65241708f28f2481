#pragma once
// Option structs for Python: a class whose attributes and keyword arguments are the C++ member
// names (`mova.StationaryOptions(window_s=1.0)`), with repr, ==, to_dict(), copy and pickle. An
// unknown keyword or a value of the wrong type is a mova.Error naming the option and the valid
// names. Functions take `options=None, **kwargs` and call options_from<T>(options, kwargs).

#include <pybind11/pybind11.h>

#include <string>
#include <utility>

#include "mova/core/enum_names.hpp"
#include "mova/core/error.hpp"

namespace mova::python {

/// Sets each keyword of `kwargs` on `options` (an object of a class made by OptionsClass): a name
/// must be one of its fields, a dict sets a nested options field member by member.
/// options_binding.cpp.
void set_options(pybind11::object& options, const pybind11::dict& kwargs);

/// A keyword's value as V (a number, a bool), or a mova.Error naming the keyword and what it
/// must be (`expected`, e.g. "a number [mm]").
template <class V>
V keyword_value(const pybind11::handle& value, const char* name, const char* expected) {
  try {
    return value.cast<V>();
  } catch (const pybind11::cast_error&) {
    throw ConfigError(std::string(name) + " must be " + expected + ", got " +
                      pybind11::repr(value).cast<std::string>());
  }
}

/// A copy of `options` (a T, or None for T's defaults) with `kwargs` set on it.
template <class T>
T options_from(const pybind11::object& options, const pybind11::dict& kwargs) {
  namespace py = pybind11;
  if (!options.is_none() && !py::isinstance<T>(options)) {
    throw py::type_error("options must be a mova." +
                         py::type::of<T>().attr("__name__").template cast<std::string>() +
                         " or None");
  }
  py::object copy = py::cast(options.is_none() ? T{} : options.cast<T>());
  set_options(copy, kwargs);
  return copy.cast<T>();
}

/// Binds an options struct T member by member, then finish() adds what every options class has.
template <class T>
class OptionsClass {
 public:
  OptionsClass(pybind11::module_& m, const char* name, const char* doc) : class_(m, name, doc) {}

  /// A plain member (number, bool, string, nested options class, …); doc gives its unit.
  template <class Member>
  OptionsClass& field(const char* name, Member T::*member, const char* doc) {
    class_.def_readwrite(name, member, doc);
    fields_.append(name);
    return *this;
  }

  /// An enum member, read and written as its name in the enum's table ('enu', 'heading', …).
  template <NamedEnum E>
  OptionsClass& enum_field(const char* name, E T::*member, const char* doc) {
    class_.def_property(
        name, [member](const T& o) { return std::string(enum_name(o.*member)); },
        [member](T& o, const std::string& value) { o.*member = parse_enum<E>(value); }, doc);
    fields_.append(name);
    return *this;
  }

  /// A member read and written through a getter and a setter (an optional, a pair, …).
  template <class Getter, class Setter>
  OptionsClass& property(const char* name, Getter&& getter, Setter&& setter, const char* doc) {
    class_.def_property(name, std::forward<Getter>(getter), std::forward<Setter>(setter), doc);
    fields_.append(name);
    return *this;
  }

  /// __init__(**kwargs), _fields, to_dict(), __repr__, __eq__, __copy__, __deepcopy__, pickle.
  /// Returns the class for what is particular to T (validate(), presets, …).
  pybind11::class_<T>& finish() {
    namespace py = pybind11;
    class_.attr("_fields") = py::tuple(fields_);
    class_.def(py::init([](const py::kwargs& kwargs) {
                 py::object o = py::cast(T{});
                 set_options(o, kwargs);
                 return o.cast<T>();
               }),
               "Defaults, with the members given as keywords changed.");
    class_.def("to_dict", &to_dict, "The members as {name: value} (nested options as dicts).");
    class_.def("__repr__", [](const py::object& self) {
      std::string text = py::type::handle_of(self).attr("__name__").cast<std::string>() + "(";
      bool first = true;
      for (const auto& [name, value] : to_dict(self)) {
        text += std::string(first ? "" : ", ") + std::string(py::str(name)) + "=" +
                std::string(py::repr(value));
        first = false;
      }
      return text + ")";
    });
    class_.def("__eq__", [](const py::object& self, const py::object& other) {
      return py::type::handle_of(self).is(py::type::handle_of(other)) &&
             to_dict(self).equal(to_dict(other));
    });
    class_.def("__copy__", [](const T& self) { return T(self); });
    class_.def("__deepcopy__", [](const T& self, const py::dict&) { return T(self); });
    class_.def(py::pickle([](const py::object& self) { return to_dict(self); },
                          [](const py::dict& state) {
                            py::object o = py::cast(T{});
                            set_options(o, state);
                            return o.cast<T>();
                          }));
    return class_;
  }

 private:
  static pybind11::dict to_dict(const pybind11::object& self) {
    namespace py = pybind11;
    py::dict d;
    for (const py::handle name : self.attr("_fields")) {
      py::object value = self.attr(name);
      d[name] = py::hasattr(value, "_fields") ? value.attr("to_dict")() : value;
    }
    return d;
  }

  pybind11::class_<T> class_;
  pybind11::list fields_;
};

}  // namespace mova::python
