// Accelerometer calibration for Python (Paper I): mova.AccCalibrationOptions (keywords = the C++
// member names), mova.calibrate_accelerometer(recording, options=None, **kwargs), whose result is
// a mova._results.AccCalibration with the keys of the library's calibration file (`mova calibrate
// --json`; to_dict() = to_json), and mova.apply_calibration(acc, D, b).

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>

#include "bindings.hpp"
#include "mova/calibration/accelerometer.hpp"
#include "mova/calibration/calibration_file.hpp"
#include "mova/core/error.hpp"
#include "options_binding.hpp"
#include "result.hpp"

namespace mova::python {
namespace {

namespace py = pybind11;

// The calibration file's keys (the library's to_json, as `mova calibrate --json` writes them),
// with matrices and vectors as NumPy arrays, the message in Python's names, and two keys of
// Python's own kept from before: still_poses' "begin"/"end" and "cost_history".
py::object calibration_result(const calibration::AccCalibrationResult& r) {
  nlohmann::json j = to_json(r);
  j["message"] = with_python_names(r.message);
  auto d = to_python(j).cast<py::dict>();
  d["message"] = with_python_names(r.message);
  d["D"] = Eigen::Matrix3d(r.calibration.D);
  d["b"] = Eigen::Vector3d(r.calibration.b);
  d["D_std"] = r.D_std();
  d["b_std"] = r.b_std();
  d["gyro_bias"] = r.gyr_bias;
  d["Sigma_acc"] = Eigen::Matrix3d(r.acc_variance.asDiagonal());
  d["Sigma_gyr"] = Eigen::Matrix3d(r.gyr_variance.asDiagonal());
  d["covariance"] = Eigen::MatrixXd(r.covariance);
  d["initial_D"] = Eigen::Matrix3d(r.initial.D);
  d["initial_b"] = Eigen::Vector3d(r.initial.b);
  auto poses = d["still_poses"].cast<py::list>();
  for (std::size_t i = 0; i < r.poses.size(); ++i) {
    auto pose = poses[i].cast<py::dict>();
    pose["begin"] = r.poses[i].segment.begin;
    pose["end"] = r.poses[i].segment.end;
    pose["mean_acc"] = r.poses[i].mean_acc;
  }
  py::list costs;
  for (const calibration::GaussNewtonIteration& it : r.history) costs.append(it.cost);
  d["cost_history"] = costs;
  return make_result("AccCalibration", d, j);
}

// The options of calibrate_accelerometer: `options` with kwargs set on it. Besides the members,
// the keywords of before are accepted: stationary=(t0, t1) (the initial rest, initial_rest; a
// dict or StationaryOptions sets the member), fd (finite-difference derivatives), from_identity
// (not initialise_from_poses) and max_iterations (the solver's).
calibration::AccCalibrationOptions calibration_options(const py::object& options, py::dict kwargs) {
  auto pop = [&kwargs](const char* name) {
    return kwargs.contains(name) ? py::object(kwargs.attr("pop")(name)) : py::object(py::none());
  };
  const py::object fd = pop("fd");
  const py::object from_identity = pop("from_identity");
  const py::object max_iterations = pop("max_iterations");
  if (kwargs.contains("stationary") && (py::isinstance<py::tuple>(kwargs["stationary"]) ||
                                        py::isinstance<py::list>(kwargs["stationary"]))) {
    kwargs["initial_rest"] = pop("stationary");
  }
  calibration::AccCalibrationOptions o;
  try {
    o = options_from<calibration::AccCalibrationOptions>(options, kwargs);
  } catch (const ConfigError& e) {
    throw ConfigError(std::string(e.what()) +
                      "; and stationary=(t0, t1), fd, from_identity, max_iterations");
  }
  if (!fd.is_none())
    o.solver.derivatives = keyword_value<bool>(fd, "fd", "True or False")
                               ? calibration::DerivativeMethod::kFiniteDifference
                               : calibration::DerivativeMethod::kExact;
  if (!from_identity.is_none())
    o.initialise_from_poses = !keyword_value<bool>(from_identity, "from_identity", "True or False");
  if (!max_iterations.is_none())
    o.solver.max_iterations = keyword_value<int>(max_iterations, "max_iterations", "an integer");
  o.validate();
  return o;
}

}  // namespace

void bind_calibration(py::module_& m) {
  using calibration::GaussNewtonOptions;
  OptionsClass<GaussNewtonOptions>(m, "GaussNewtonOptions",
                                   "The Gauss-Newton solver of the calibration (Paper I)")
      .enum_field("derivatives", &GaussNewtonOptions::derivatives,
                  "'exact' (automatic differentiation) or 'finite-difference' (the thesis')")
      .field("max_iterations", &GaussNewtonOptions::max_iterations, "iterations at most, >= 1")
      .field("newton_decrement_tol", &GaussNewtonOptions::newton_decrement_tol,
             "stop when the Newton decrement is below this")
      .field("min_step", &GaussNewtonOptions::min_step, "smallest line-search step")
      .field("armijo_c1", &GaussNewtonOptions::armijo_c1, "sufficient-decrease constant, (0, 1)")
      .finish()
      .def("validate", &GaussNewtonOptions::validate);
  using calibration::AccCalibrationOptions;
  OptionsClass<AccCalibrationOptions>(m, "AccCalibrationOptions",
                                      "Settings of calibrate_accelerometer (Paper I)")
      .field("gravity_m_s2", &AccCalibrationOptions::gravity_m_s2, "[m/s²] local |g|, > 0")
      .property(
          "initial_rest",
          [](const AccCalibrationOptions& o) -> py::object {
            if (!o.initial_rest) return py::none();
            return py::make_tuple(o.initial_rest->begin_s, o.initial_rest->end_s);
          },
          [](AccCalibrationOptions& o, const py::object& v) {
            if (v.is_none()) {
              o.initial_rest.reset();
              return;
            }
            try {
              const auto [t0, t1] = v.cast<std::pair<double, double>>();
              o.initial_rest = calibration::TimeSpan{t0, t1};
            } catch (const py::cast_error&) {
              throw ConfigError("initial_rest must be (t0_s, t1_s) or None, got " +
                                py::repr(v).cast<std::string>());
            }
          },
          "[s] (t0, t1) the initial rest; None: the first rest found")
      .enum_field("samples", &AccCalibrationOptions::samples,
                  "'auto' (still poses when there are >= 6 well-spread ones), 'all' or 'still'")
      .field("initialise_from_poses", &AccCalibrationOptions::initialise_from_poses,
             "start from the ellipsoid fit of the poses (else from D = I, b = 0)")
      .field("gyr_midpoint", &AccCalibrationOptions::gyr_midpoint,
             "integrate the gyroscope by the midpoint rule")
      .field("gyr_scale_uncertainty", &AccCalibrationOptions::gyr_scale_uncertainty,
             "relative gyroscope scale uncertainty in the process noise")
      .field("stationary", &AccCalibrationOptions::stationary,
             "StationaryOptions: the rest detection")
      .field("solver", &AccCalibrationOptions::solver, "GaussNewtonOptions")
      .field("max_condition", &AccCalibrationOptions::max_condition,
             "largest condition number of a trusted result")
      .finish()
      .def("validate", &AccCalibrationOptions::validate);

  m.def(
      "calibrate_accelerometer",
      [](const py::object& recording, const py::object& options, const py::kwargs& kwargs) {
        const AccCalibrationOptions o = calibration_options(options, py::dict(kwargs));
        const Recording rec = from_object(recording);
        calibration::AccCalibrationResult r;
        {
          py::gil_scoped_release release;
          r = calibration::calibrate_accelerometer(rec, o);
        }
        return calibration_result(r);
      },
      py::arg("recording"), py::arg("options") = py::none(),
      "Accelerometer calibration through the EKF (Paper I): an AccCalibration (a dict) with D, b,\n"
      "gyro_bias, Sigma_acc, Sigma_gyr, covariance, iterations, cost, converged,\n"
      "static_norm_rms_error (the names of `mova calibrate --json`), and status: 'ok',\n"
      "'not-converged' or 'ill-conditioned' (then D, b are only the starting point) or\n"
      "'inconsistent'; message says why.\n"
      "options: an AccCalibrationOptions; keywords set its members (gravity_m_s2, samples:\n"
      "'auto', 'all', 'still', initial_rest=(t0, t1) [s], solver={'max_iterations': 20}, …) and,\n"
      "as before, stationary=(t0, t1) (= initial_rest), fd, from_identity, max_iterations.");
  m.def(
      "apply_calibration",
      [](const py::object& acc_object, const Eigen::Matrix3d& D, const Eigen::Vector3d& b) {
        const Samples3 acc = samples_arg(acc_object, "acc", "m/s²");
        calibration::AccCalibration c;
        c.D = D;
        c.b = b;
        if (!(std::abs(D.determinant()) > 0.0) || !D.allFinite())
          throw ConfigError("D is singular or not finite. Fix: give a calibration's D.");
        py::gil_scoped_release release;
        return Samples3(c.apply(acc));
      },
      py::arg("acc"), py::arg("D"), py::arg("b"),
      "Calibrated accelerometer D^-1 (y - b), (5.4), one sample per row [m/s²].");
}

}  // namespace mova::python
