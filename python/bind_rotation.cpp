// Rotation functions for Python: quaternions are length-4 arrays [w, x, y, z] (Hamilton).

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <sstream>
#include <string>

#include "bindings.hpp"
#include "mova/core/error.hpp"
#include "mova/core/rotation.hpp"

namespace mova::python {
namespace {
using V3 = Eigen::Vector3d;
using V4 = Eigen::Vector4d;
using M3 = Eigen::Matrix3d;

// A NaN or infinite input would come back as a NaN rotation without a word: refused here,
// naming the argument; `nonzero` for the arguments that are normalised.
template <class M>
const M& checked(const M& value, const char* name, bool nonzero = false) {
  if (!value.allFinite() || (nonzero && value.norm() == 0.0)) {
    std::ostringstream text;
    text << name << " must be " << (nonzero ? "finite and non-zero" : "finite") << ", got ["
         << value.reshaped().transpose() << "]";
    throw ConfigError(text.str() + ". Fix: drop or interpolate the missing samples first");
  }
  return value;
}
Quat<double> q_of(const V4& v, const char* name = "q") {
  return from_wxyz<double>(checked(v, name));
}
}  // namespace

void bind_rotation(pybind11::module_& m) {
  namespace py = pybind11;
  using py::arg;
  m.def(
      "exp_q", [](const V3& v) { return to_wxyz(exp_q<double>(checked(v, "v"))); }, arg("v"),
      "exp_q(v) = [cos|v|, sin|v| v/|v|]; the rotation by θ about n is exp_q(θ/2 n).");
  m.def(
      "log_q", [](const V4& q) { return log_q(q_of(q)); }, arg("q"),
      "Inverse of exp_q: the shortest v (|v| <= pi/2) with exp_q(v) = ±q.");
  m.def(
      "quat_mul", [](const V4& p, const V4& q) { return to_wxyz(quat_mul(q_of(p, "p"), q_of(q))); },
      arg("p"), arg("q"), "Hamilton product p ⊙ q.");
  m.def(
      "quat_conj", [](const V4& q) { return to_wxyz(conjugate(q_of(q))); }, arg("q"),
      "Conjugate [w, -x, -y, -z].");
  m.def(
      "quat_normalize",
      [](const V4& q) { return to_wxyz(normalize(from_wxyz<double>(checked(q, "q", true)))); },
      arg("q"), "q / |q|.");
  m.def(
      "rotation_matrix", [](const V4& q) { return rotation_matrix(q_of(q)); }, arg("q"),
      "R(q) of thesis (3.4): for q_ns it maps sensor-frame vectors to the navigation frame.");
  m.def(
      "quat_from_matrix",
      [](const M3& r) { return to_wxyz(quat_from_matrix<double>(checked(r, "R"))); }, arg("R"),
      "Unit quaternion (w >= 0) of a rotation matrix (Shepperd).");
  m.def(
      "quat_from_euler",
      [](const V3& e) { return to_wxyz(quat_from_euler<double>(checked(e, "euler_rad"))); },
      arg("euler_rad"),
      "q = qx(φx) ⊙ qy(φy) ⊙ qz(φz), R = Rx Ry Rz (thesis (3.2)-(3.3), z-y-x sequence; "
      "SciPy 'XYZ').");
  m.def(
      "euler_from_quat", [](const V4& q) { return euler_from_quat(q_of(q)); }, arg("q"),
      "[φx, φy, φz] [rad] of the thesis' z-y-x sequence; φz = 0 at gimbal lock.");
  m.def(
      "quat_from_rotvec",
      [](const V3& r) { return to_wxyz(quat_from_rotvec<double>(checked(r, "rotvec"))); },
      arg("rotvec"), "exp_q(rotvec / 2).");
  m.def(
      "rotvec_from_quat", [](const V4& q) { return rotvec_from_quat(q_of(q)); }, arg("q"),
      "Rotation vector θ n [rad], θ in [0, pi].");
  m.def(
      "shortest_arc",
      [](const V3& a, const V3& b) {
        return to_wxyz(shortest_arc<double>(checked(a, "a", true), checked(b, "b", true)));
      },
      arg("a"), arg("b"), "Shortest rotation q with R(q) a = b (a, b normalised).");
  m.def(
      "angle_between",
      [](const V4& p, const V4& q) { return angle_between(q_of(p, "q1"), q_of(q, "q2")); },
      arg("q1"), arg("q2"), "Angle [rad] of the rotation between q1 and q2, sign-independent.");
  m.def(
      "cross_matrix", [](const V3& v) { return cross_matrix<double>(checked(v, "v")); }, arg("v"),
      "[v×], so that [v×] u = v × u.");
}
}  // namespace mova::python
