#include "bindings.hpp"

namespace mova::python {
void bind_rotation(pybind11::module_& m) { static_cast<void>(m); }
}  // namespace mova::python
