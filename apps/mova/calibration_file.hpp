#pragma once
// The calibration file written by `mova calibrate --json` and read by `mova apply-calibration`.
// On its own so that fuzz/ can build the loader without the rest of the CLI.

#include <Eigen/Core>
#include <filesystem>
#include <string>

#include "mova/calibration/accelerometer.hpp"

namespace mova::cli {

// D, b, unit and the gyroscope bias.
struct CalibrationFile {
  AccCalibration calibration;
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();
  std::string status;  // "ok" when the calibration can be used
};

// Throws InputError naming the file for unreadable JSON, a missing field or a wrong type, an
// unknown acc_unit, and a singular or non-finite D.
CalibrationFile read_calibration(const std::filesystem::path& path);

}  // namespace mova::cli
