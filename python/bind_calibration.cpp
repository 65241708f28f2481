// Accelerometer calibration for Python (Paper I): mova.calibrate_accelerometer(recording, ...)
// with the keys of the library's calibration file (`mova calibrate --json`), and
// mova.apply_calibration(acc, D, b).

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

namespace mova::python {
namespace {

namespace py = pybind11;

// The calibration file's keys (the library's to_json, as `mova calibrate --json` writes them),
// with matrices and vectors as NumPy arrays, the message in Python's names, and two keys of
// Python's own kept from before: still_poses' "begin"/"end" and "cost_history".
py::dict result_dict(const calibration::AccCalibrationResult& r) {
  auto d = to_python(to_json(r)).cast<py::dict>();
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
  return d;
}

}  // namespace

void bind_calibration(py::module_& m) {
  m.def(
      "calibrate_accelerometer",
      [](const py::object& recording, double gravity_m_s2,
         std::optional<std::pair<double, double>> stationary, const std::string& samples, bool fd,
         bool from_identity, bool gyr_midpoint, double gyr_scale_uncertainty, int max_iterations) {
        calibration::AccCalibrationOptions o;
        o.gravity_m_s2 = gravity_m_s2;
        if (stationary)
          o.initial_rest = calibration::TimeSpan{stationary->first, stationary->second};
        o.samples = parse_enum<calibration::AccSampleSelection>(samples);
        o.solver.derivatives = fd ? calibration::DerivativeMethod::kFiniteDifference
                                  : calibration::DerivativeMethod::kExact;
        o.initialise_from_poses = !from_identity;
        o.gyr_midpoint = gyr_midpoint;
        o.gyr_scale_uncertainty = gyr_scale_uncertainty;
        o.solver.max_iterations = max_iterations;
        const Recording rec = from_object(recording);
        calibration::AccCalibrationResult r;
        {
          py::gil_scoped_release release;
          r = calibration::calibrate_accelerometer(rec, o);
        }
        return result_dict(r);
      },
      py::arg("recording"), py::arg("gravity_m_s2") = kStandardGravity,
      py::arg("stationary") = py::none(), py::arg("samples") = "auto", py::arg("fd") = false,
      py::arg("from_identity") = false, py::arg("gyr_midpoint") = false,
      py::arg("gyr_scale_uncertainty") = calibration::AccCalibrationOptions{}.gyr_scale_uncertainty,
      py::arg("max_iterations") = 50,
      "Accelerometer calibration through the EKF (Paper I): a dict with D, b, gyro_bias,\n"
      "Sigma_acc, Sigma_gyr, covariance, iterations, cost, converged, static_norm_rms_error\n"
      "(the names of `mova calibrate --json`), and status: 'ok', 'not-converged' or\n"
      "'ill-conditioned' (then D, b are only the starting point) or 'inconsistent'; message says\n"
      "why.\n"
      "stationary=(t0, t1) gives the initial rest [s]; samples: 'auto', 'all', 'still'.");
  m.def(
      "apply_calibration",
      [](const Samples3& acc, const Eigen::Matrix3d& D, const Eigen::Vector3d& b) {
        calibration::AccCalibration c;
        c.D = D;
        c.b = b;
        if (!(std::abs(D.determinant()) > 0.0) || !D.allFinite())
          throw ConfigError("D is singular or not finite. Fix: give a calibration's D.");
        return c.apply(acc);
      },
      py::arg("acc"), py::arg("D"), py::arg("b"),
      "Calibrated accelerometer D^-1 (y - b), (5.4), one sample per row [m/s²].");
}

}  // namespace mova::python
