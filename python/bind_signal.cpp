#include "bindings.hpp"

namespace mova::python {
void bind_signal(pybind11::module_& m) { static_cast<void>(m); }
}  // namespace mova::python
