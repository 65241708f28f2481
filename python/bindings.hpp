#pragma once
// Each area registers its functions in the extension module from its own file (bind_<area>.cpp).

#include <pybind11/pybind11.h>

namespace mova::python {
void bind_core(pybind11::module_& m);
void bind_rotation(pybind11::module_& m);
void bind_io(pybind11::module_& m);
void bind_signal(pybind11::module_& m);
void bind_sim(pybind11::module_& m);
}  // namespace mova::python
