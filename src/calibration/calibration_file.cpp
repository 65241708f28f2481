// Reading the calibration file (see mova/calibration/calibration_file.hpp). On its own, without
// the calibration itself, so that fuzz/ can build the loader; the writer is
// calibration_file_json.cpp.

#include "mova/calibration/calibration_file.hpp"

#include <cmath>
#include <fstream>
#include <optional>

#include <nlohmann/json.hpp>

#include "mova/core/error.hpp"

namespace mova::calibration {

CalibrationFile calibration_from_json(const nlohmann::json& j, const std::string& source) {
  const Location where{source, std::nullopt, std::nullopt, {}, std::nullopt};
  CalibrationFile f;
  try {
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) f.calibration.D(r, c) = j.at("D").at(r).at(c).get<double>();
      f.calibration.b(r) = j.at("b").at(r).get<double>();
      f.gyro_bias(r) = j.at("gyro_bias").at(r).get<double>();
    }
    const std::string unit = j.at("acc_unit").get<std::string>();
    if (unit == "counts") {
      f.calibration.unit = AccUnit::kCounts;
    } else if (unit == "m_s2") {
      f.calibration.unit = AccUnit::kMetersPerSecond2;
    } else {
      throw InputError("unknown acc_unit '" + unit + "' in the calibration file", where,
                       "acc_unit must be \"counts\" or \"m_s2\"");
    }
    f.status = j.at("status").get<std::string>();
  } catch (const nlohmann::json::exception& e) {
    throw InputError(
        std::string("the calibration file lacks a field or has a wrong type: ") + e.what(), where,
        "give the file written by calibration::to_json (D 3x3, b, gyro_bias, "
        "acc_unit, status)");
  }
  const double det = f.calibration.D.determinant();
  if (!f.calibration.D.allFinite() || !f.calibration.b.allFinite() || !(std::abs(det) > 0.0))
    throw InputError("the calibration's D is singular or not finite", where,
                     "calibrate again with calibration::calibrate_accelerometer");
  return f;
}

CalibrationFile read_calibration_file(const std::filesystem::path& path) {
  const Location where{path.string(), std::nullopt, std::nullopt, {}, std::nullopt};
  std::ifstream in(path);
  if (!in) throw InputError("cannot open the calibration file", where, "check the path");
  nlohmann::json j;
  try {
    in >> j;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(std::string("the calibration file is not valid JSON: ") + e.what(), where,
                     "give the file written by calibration::to_json");
  }
  return calibration_from_json(j, path.string());
}

}  // namespace mova::calibration
