// Writing the calibration file (see mova/calibration/calibration_file.hpp): the one place the
// result's keys live; calibration_file.cpp reads them back.

#include <nlohmann/json.hpp>

#include "mova/calibration/calibration_file.hpp"

namespace mova::calibration {
namespace {

// A vector (one column) as a flat array; a matrix as an array of rows.
template <typename Derived>
nlohmann::json array_of(const Eigen::DenseBase<Derived>& m) {
  auto out = nlohmann::json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    if (m.cols() == 1) {
      out.push_back(static_cast<double>(m(i, 0)));
      continue;
    }
    auto row = nlohmann::json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) row.push_back(static_cast<double>(m(i, j)));
    out.push_back(row);
  }
  return out;
}

}  // namespace

nlohmann::json to_json(const AccCalibrationResult& r) {
  nlohmann::json out;
  out["method"] = "maximum likelihood through the EKF (Paper I, Algorithm 1)";
  out["acc_unit"] = std::string(unit_suffix(r.calibration.unit));
  out["D"] = array_of(r.calibration.D);
  out["b"] = array_of(r.calibration.b);
  out["D_std"] = array_of(r.D_std());
  out["b_std"] = array_of(r.b_std());
  out["gyro_bias"] = array_of(r.gyr_bias);
  out["gyro_bias_unit"] = "rad_s";
  out["Sigma_acc"] = array_of(Eigen::Matrix3d(r.acc_variance.asDiagonal()));
  out["Sigma_gyr"] = array_of(Eigen::Matrix3d(r.gyr_variance.asDiagonal()));
  out["covariance"] = array_of(r.covariance);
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
  out["initial_D"] = array_of(r.initial.D);
  out["initial_b"] = array_of(r.initial.b);
  out["samples"] = to_string(r.samples_used);
  out["accelerometer_updates"] = r.updates;
  out["directions"] = r.directions;
  out["pose_directions"] = r.pose_directions;
  out["initial_rest"] = {{"begin_sample", r.initial_rest.begin},
                         {"end_sample", r.initial_rest.end},
                         {"begin_s", r.initial_rest.begin_s},
                         {"end_s", r.initial_rest.end_s}};
  auto poses = nlohmann::json::array();
  for (const StillPose& p : r.poses) {
    poses.push_back({{"begin_sample", p.segment.begin},
                     {"end_sample", p.segment.end},
                     {"begin_s", p.segment.begin_s},
                     {"end_s", p.segment.end_s},
                     {"mean_acc", array_of(p.mean_acc)},
                     {"calibrated_norm_m_s2", p.calibrated_norm_m_s2}});
  }
  out["still_poses"] = poses;
  auto history = nlohmann::json::array();
  for (const GaussNewtonIteration& it : r.history)
    history.push_back({{"cost", it.cost}, {"decrement", it.decrement}, {"step", it.step}});
  out["history"] = history;
  return out;
}

}  // namespace mova::calibration
