// The calibration file of the library (mova/calibration/calibration_file.hpp): what to_json()
// writes, calibration_from_json() reads back, and malformed files are refused naming the file
// and the key.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "mova/calibration/calibration_file.hpp"
#include "mova/core/error.hpp"

namespace mova::calibration {
namespace {

// A result with distinct, hand-chosen numbers in every field that the file carries back.
AccCalibrationResult hand_made_result() {
  AccCalibrationResult r;
  r.status = CalibrationStatus::kOk;
  r.calibration.unit = AccUnit::kCounts;
  r.calibration.D << 1.1, 0.01, -0.02, 0.0, 0.9, 0.03, 0.0, 0.0, 1.05;
  r.calibration.b << 10.0, -20.0, 30.5;
  r.gyr_bias << 0.001, -0.002, 0.0035;
  r.covariance = CalibrationMatrix::Identity() * 4e-6;
  r.iterations = 7;
  r.termination = Termination::kNewtonDecrement;
  r.poses.push_back({StationarySegment{0, 100, 0.0, 0.99}, Eigen::Vector3d(1, 2, 3), 9.81});
  r.history.push_back({12.5, 0.25, 1.0});
  return r;
}

std::string refusal(const nlohmann::json& j) {
  try {
    (void)calibration_from_json(j, "cal.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "not refused";
}

TEST(CalibrationFile, ToJsonRoundTripsThroughCalibrationFromJson) {
  const AccCalibrationResult r = hand_made_result();
  const nlohmann::json j = to_json(r);
  // Keys and values the file format fixes (docs/file-formats.md): rows of D, the status text.
  EXPECT_EQ(j.at("status"), "ok");
  EXPECT_EQ(j.at("acc_unit"), "counts");
  EXPECT_EQ(j.at("converged"), true);
  EXPECT_DOUBLE_EQ(j.at("D").at(0).at(2).get<double>(), -0.02);  // row 0, column 2
  // D_std = sqrt of the covariance's diagonal = sqrt(4e-6) = 2e-3
  EXPECT_NEAR(j.at("D_std").at(1).at(1).get<double>(), 2e-3, 1e-12);
  EXPECT_EQ(j.at("still_poses").at(0).at("end_sample"), 100);
  EXPECT_DOUBLE_EQ(j.at("history").at(0).at("decrement").get<double>(), 0.25);

  const CalibrationFile f = calibration_from_json(nlohmann::json::parse(j.dump()), "cal.json");
  EXPECT_EQ(f.status, "ok");
  EXPECT_EQ(f.calibration.unit, AccUnit::kCounts);
  EXPECT_TRUE(f.calibration.D.isApprox(r.calibration.D, 0.0));
  EXPECT_TRUE(f.calibration.b.isApprox(r.calibration.b, 0.0));
  EXPECT_TRUE(f.gyro_bias.isApprox(r.gyr_bias, 0.0));
}

TEST(CalibrationFile, RefusalsNameTheFileAndTheKey) {
  const nlohmann::json good = to_json(hand_made_result());

  nlohmann::json no_b = good;
  no_b.erase("b");
  const std::string missing = refusal(no_b);
  EXPECT_NE(missing.find("cal.json"), std::string::npos) << missing;
  EXPECT_NE(missing.find("'b'"), std::string::npos) << missing;
  EXPECT_NE(missing.find("lacks a field"), std::string::npos) << missing;

  nlohmann::json bad_unit = good;
  bad_unit["acc_unit"] = "g";
  const std::string unit = refusal(bad_unit);
  EXPECT_NE(unit.find("unknown acc_unit 'g'"), std::string::npos) << unit;
  EXPECT_NE(unit.find("cal.json"), std::string::npos) << unit;

  nlohmann::json singular = good;
  singular["D"][2] = {0.0, 0.0, 0.0};
  const std::string det = refusal(singular);
  EXPECT_NE(det.find("singular or not finite"), std::string::npos) << det;
}

TEST(CalibrationFile, UnreadableFileIsAnInputError) {
  EXPECT_THROW((void)read_calibration_file("no/such/calibration.json"), InputError);
}

}  // namespace
}  // namespace mova::calibration
