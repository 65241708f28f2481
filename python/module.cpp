#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "mova/version.hpp"

PYBIND11_MODULE(_mova, m) {
  m.doc() = "mova: inertial sensors for human movement analysis (NumPy in, NumPy out)";
  m.attr("__version__") = mova::kVersion;
  mova::python::bind_core(m);
  mova::python::bind_rotation(m);
  mova::python::bind_io(m);
  mova::python::bind_signal(m);
  mova::python::bind_sim(m);
  mova::python::bind_orientation(m);
  mova::python::bind_ekf(m);
  mova::python::bind_tremor(m);
  mova::python::bind_calibration(m);
  mova::python::bind_joint(m);
  mova::python::bind_control(m);
  mova::python::bind_balance(m);
  mova::python::bind_sysid(m);
  mova::python::bind_plausibility(m);
}
