#pragma once
/// @file
/// @brief The calibration file: an accelerometer calibration result as JSON (written by
///        `mova calibrate --json`, read by `mova apply-calibration`; docs/file-formats.md), so
///        that every front-end writes and reads the same keys.

#include <Eigen/Core>
#include <filesystem>
#include <nlohmann/json_fwd.hpp>
#include <string>

#include "mova/calibration/accelerometer.hpp"

namespace mova::calibration {

/// @brief The result as the calibration file's JSON: "method", "acc_unit", "D", "b", "D_std",
///        "b_std", "gyro_bias", "Sigma_acc", "Sigma_gyr", "covariance", "status", "message",
///        "iterations", "cost", "still_poses", "history", … (matrices as arrays of rows).
///        "message" names library option members; a front-end renames them to its own.
///        The recording's name, notes, |g| and timing are the front-end's to add.
[[nodiscard]] nlohmann::json to_json(const AccCalibrationResult& result);

/// @brief What a calibration file holds for applying it: D, b, unit and the gyroscope bias.
struct CalibrationFile {
  AccCalibration calibration;                           ///< D, b_a and the accelerometer unit
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();  ///< [rad/s] b_ω
  std::string status;                                   ///< "ok" when the calibration can be used
};

/// @brief The calibration in `json` (as to_json() writes it); `source` names it in errors.
/// @throws mova::InputError naming `source` for a missing field or a wrong type, an unknown
///         acc_unit, and a singular or non-finite D
[[nodiscard]] CalibrationFile calibration_from_json(const nlohmann::json& json,
                                                    const std::string& source);

/// @brief Reads the calibration file at `path`.
/// @throws mova::InputError naming the file when it cannot be opened or is not JSON, and as
///         calibration_from_json()
[[nodiscard]] CalibrationFile read_calibration_file(const std::filesystem::path& path);

}  // namespace mova::calibration
