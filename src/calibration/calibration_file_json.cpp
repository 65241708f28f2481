// Writing the calibration file (see mova/calibration/calibration_file.hpp): the one place the
// result's keys live; calibration_file.cpp reads them back.

#include <nlohmann/json.hpp>

#include "../core/json_arrays.hpp"
#include "mova/calibration/calibration_file.hpp"
#include "mova/core/statistics_json.hpp"

namespace mova::calibration {
using detail::json_array;

nlohmann::json to_json(const AccCalibrationResult& r) {
  nlohmann::json out;
  out["method"] = "maximum likelihood through the EKF (Paper I, Algorithm 1)";
  out["acc_unit"] = std::string(enum_name(r.calibration.unit));
  out["D"] = json_array(r.calibration.D);
  out["b"] = json_array(r.calibration.b);
  out["D_std"] = json_array(r.D_std());
  out["b_std"] = json_array(r.b_std());
  out["gyro_bias"] = json_array(r.gyr_bias);
  out["gyro_bias_unit"] = "rad_s";
  out["Sigma_acc"] = json_array(Eigen::Matrix3d(r.acc_variance.asDiagonal()));
  out["Sigma_gyr"] = json_array(Eigen::Matrix3d(r.gyr_variance.asDiagonal()));
  out["covariance"] = json_array(r.covariance);
  out["parameter_order"] = "vec(D) column-major (D00, D10, D20, D01, ...), then b";
  out["iterations"] = r.iterations;
  out["cost"] = r.cost;
  out["initial_cost"] = r.initial_cost;
  out["status"] = to_string(r.status);
  out["message"] = r.message;
  out["converged"] = r.termination == Termination::kNewtonDecrement;
  out["mean_normalized_innovation"] = r.mean_normalized_innovation;
  out["termination"] = to_string(r.termination);
  out["condition"] = r.condition;
  out["static_norm_rms_error"] = r.static_norm_rms_error_m_s2;
  out["start"] = to_string(r.start);
  out["initial_D"] = json_array(r.initial.D);
  out["initial_b"] = json_array(r.initial.b);
  out["samples"] = to_string(r.samples_used);
  out["accelerometer_updates"] = r.updates;
  out["directions"] = r.directions;
  out["pose_directions"] = r.pose_directions;
  out["initial_rest"] = to_json(r.initial_rest);
  auto poses = nlohmann::json::array();
  for (const StillPose& p : r.poses) {
    nlohmann::json pose = to_json(p.segment);
    pose["mean_acc"] = json_array(p.mean_acc);
    pose["calibrated_norm_m_s2"] = p.calibrated_norm_m_s2;
    poses.push_back(pose);
  }
  out["still_poses"] = poses;
  auto history = nlohmann::json::array();
  for (const GaussNewtonIteration& it : r.history)
    history.push_back({{"cost", it.cost}, {"decrement", it.decrement}, {"step", it.step}});
  out["history"] = history;
  return out;
}

}  // namespace mova::calibration
