// Plausibility checks against ground truth: simulated recordings whose units are known (and then
// deliberately mislabelled), and the real BROAD and imu_tk recordings, whose units are stated by
// their publishers (BROAD: rad/s and m/s²; imu_tk: gyroscope in rad/s after imu_tk's calibration).

#include "mova/core/plausibility.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>
#include <vector>

#include "mova/calibration/accelerometer.hpp"
#include "mova/core/rotation.hpp"
#include "mova/io/reader.hpp"
#include "mova/orientation/estimate.hpp"
#include "mova/sim/scenarios.hpp"
#include "mova/sim/simulator.hpp"
#include "mova/sim/trajectory.hpp"
#include "test_support.hpp"

namespace mova {
namespace {

constexpr double kDegPerRad = 180.0 / std::numbers::pi;

const Warning* find_code(const std::vector<Warning>& warnings, const std::string& code) {
  const auto it = std::find_if(warnings.begin(), warnings.end(),
                               [&](const Warning& w) { return w.code == code; });
  return it == warnings.end() ? nullptr : &*it;
}

std::string codes(const std::vector<Warning>& warnings) {
  std::string out;
  for (const Warning& w : warnings) out += "[" + w.code + "] " + w.message + "\n";
  return out;
}

Recording rotations() { return sim::simulate_scenario("rotations").recording; }

// --- gyroscope unit ---------------------------------------------------------------------------

TEST(GyroscopeUnit, TheSimulatorsRotationsAreConsistent) {
  const GyrUnitCheck c = check_gyroscope_unit(rotations());
  EXPECT_EQ(c.verdict, GyrUnitVerdict::kConsistent) << c.reason;
  // The simulated MEMS gyroscope has ≤ 1 % scale error: the fitted scale is 1 within the
  // accelerometer's direction errors (a few degrees over ≥ 20° turns).
  EXPECT_NEAR(c.scale, 1.0, 0.1);
  EXPECT_GE(c.intervals, 4);
  EXPECT_LT(c.residual_unscaled_deg, 5.0);
}

TEST(GyroscopeUnit, RadPerSecondReadAsDegreesIsFoundWithItsFix) {
  Recording rec = rotations();
  rec.imu().gyr *= 1.0 / kDegPerRad;  // a file in rad/s labelled deg/s: the reader divides
  const GyrUnitCheck c = check_gyroscope_unit(rec);
  ASSERT_EQ(c.verdict, GyrUnitVerdict::kRadPerSecondAsDeg) << c.reason;
  EXPECT_NEAR(c.scale / kDegPerRad, 1.0, 0.1);  // the truth: 57.3
  const std::vector<Warning> w = check_plausibility(rec);
  const Warning* unit = find_code(w, "gyr_unit_mismatch");
  ASSERT_NE(unit, nullptr) << codes(w);
  EXPECT_EQ(unit->option, "ReadOptions::gyr_unit");
  EXPECT_EQ(unit->value, "rad_s");
  EXPECT_NE(unit->message.find("rad/s read as deg/s"), std::string::npos) << unit->message;
  // The wrong unit explains a large or small gyroscope mean: no second warning about the bias.
  EXPECT_EQ(find_code(w, "gyr_bias_large"), nullptr) << codes(w);
}

TEST(GyroscopeUnit, DegreesReadAsRadPerSecondIsFoundWithItsFix) {
  Recording rec = rotations();
  rec.imu().gyr *= kDegPerRad;  // a file in deg/s taken for rad/s
  const GyrUnitCheck c = check_gyroscope_unit(rec);
  ASSERT_EQ(c.verdict, GyrUnitVerdict::kDegPerSecondAsRad) << c.reason;
  EXPECT_NEAR(c.scale * kDegPerRad, 1.0, 0.1);
  const auto w = gyroscope_unit_warning(c);
  ASSERT_TRUE(w.has_value());
  EXPECT_EQ(w->value, "deg_s");
}

TEST(GyroscopeUnit, AnotherScaleIsReportedWithoutASuspectedUnit) {
  Recording rec = rotations();
  rec.imu().gyr *= 0.2;  // e.g. a wrong gain: neither 1 nor 180/π
  const GyrUnitCheck c = check_gyroscope_unit(rec);
  ASSERT_EQ(c.verdict, GyrUnitVerdict::kOtherScale) << c.reason;
  EXPECT_NEAR(c.scale, 5.0, 0.5);
  const auto w = gyroscope_unit_warning(c);
  ASSERT_TRUE(w.has_value());
  EXPECT_EQ(w->code, "gyr_scale_mismatch");
  EXPECT_TRUE(w->value.empty());
}

TEST(GyroscopeUnit, WithoutRotationTheCheckIsUndecidedAndSilent) {
  Recording rec = sim::simulate_scenario("static").recording;
  rec.imu().gyr *= 1.0 / kDegPerRad;  // wrong, but nothing turns: nothing can be said
  const GyrUnitCheck c = check_gyroscope_unit(rec);
  EXPECT_EQ(c.verdict, GyrUnitVerdict::kUndecided);
  EXPECT_NE(c.reason.find("too little rotation"), std::string::npos) << c.reason;
  EXPECT_FALSE(gyroscope_unit_warning(c).has_value());
}

// A phone turned on a table, about the vertical only: gravity stays put in the sensor frame and
// only the magnetometer sees the turns. Its hard iron is calibrated away, as phones deliver it
// (Android's TYPE_MAGNETIC_FIELD, iOS' calibrated field); an uncalibrated one fails the dip test
// and is not used (NoWarningOnAnySimulatorScenario below covers that).
Recording turns_on_a_table(bool with_mag) {
  std::vector<Eigen::Quaterniond> poses;
  for (const double yaw_deg : {0.0, 90.0, 200.0, 300.0, 40.0, 160.0, 260.0, 10.0}) {
    poses.push_back(quat_from_euler<double>(Eigen::Vector3d(0.0, 0.0, yaw_deg / kDegPerRad)));
  }
  sim::PoseSequenceOptions timing;
  timing.hold_s = 3.0;
  timing.transition_s = 2.0;
  sim::SimulationOptions options;
  options.with_mag = with_mag;
  options.sensor.mag.bias.setZero();
  return sim::simulate(sim::pose_sequence(poses, timing), options).recording;
}

TEST(GyroscopeUnit, TurnsAboutTheVerticalAreSeenByTheMagnetometer) {
  // The truth: the simulator's gyroscope is in rad/s (≤ 1 % scale error).
  const GyrUnitCheck right = check_gyroscope_unit(turns_on_a_table(true));
  EXPECT_EQ(right.verdict, GyrUnitVerdict::kConsistent) << right.reason;
  EXPECT_NEAR(right.scale, 1.0, 0.1);
  EXPECT_GE(right.field_intervals, 4);

  Recording wrong = turns_on_a_table(true);
  wrong.imu().gyr *= kDegPerRad;  // a file in deg/s taken for rad/s
  const GyrUnitCheck c = check_gyroscope_unit(wrong);
  ASSERT_EQ(c.verdict, GyrUnitVerdict::kDegPerSecondAsRad) << c.reason;
  EXPECT_NEAR(c.scale * kDegPerRad, 1.0, 0.1);
  const auto w = gyroscope_unit_warning(c);
  ASSERT_TRUE(w.has_value());
  EXPECT_EQ(w->value, "deg_s");
  EXPECT_NE(w->message.find("accelerometer and magnetometer show"), std::string::npos)
      << w->message;

  // A gyroscope that reads too little (rad/s read as deg/s) or a gain of 2: missed at first,
  // when the misfit of gravity (0 in a turn about the vertical) diluted the field's.
  Recording small = turns_on_a_table(true);
  small.imu().gyr /= kDegPerRad;
  const GyrUnitCheck too_little = check_gyroscope_unit(small);
  ASSERT_EQ(too_little.verdict, GyrUnitVerdict::kRadPerSecondAsDeg) << too_little.reason;
  EXPECT_NEAR(too_little.scale / kDegPerRad, 1.0, 0.1);
  Recording doubled = turns_on_a_table(true);
  doubled.imu().gyr *= 2.0;
  const GyrUnitCheck gain = check_gyroscope_unit(doubled);
  ASSERT_EQ(gain.verdict, GyrUnitVerdict::kOtherScale) << gain.reason;
  EXPECT_NEAR(gain.scale, 0.5, 0.05);

  // Without the magnetometer the same turns cannot be told: gravity never moved.
  Recording blind = turns_on_a_table(false);
  blind.imu().gyr *= kDegPerRad;
  const GyrUnitCheck undecided = check_gyroscope_unit(blind);
  EXPECT_EQ(undecided.verdict, GyrUnitVerdict::kUndecided);
  EXPECT_NE(undecided.reason.find("too little rotation"), std::string::npos) << undecided.reason;
}

TEST(GyroscopeUnit, ADisturbedFieldIsNotUsed) {
  // A magnet carried with the phone (a hard iron of 25 ± 15 µT along its x axis) while it
  // turns: the field's norm and dip change with the heading, so the magnetometer may constrain
  // few intervals, and the check must not be misled into a pass or a wrong scale.
  Recording rec = turns_on_a_table(true);
  rec.imu().gyr *= kDegPerRad;
  for (Eigen::Index k = 0; k < rec.size(); ++k) {
    rec.imu().mag(k, 0) += 25.0 + 15.0 * std::sin(0.7 * rec.t_s(k));
  }
  const GyrUnitCheck c = check_gyroscope_unit(rec);
  EXPECT_TRUE(c.verdict == GyrUnitVerdict::kDegPerSecondAsRad ||
              c.verdict == GyrUnitVerdict::kUndecided)
      << static_cast<int>(c.verdict) << " scale " << c.scale << " " << c.reason;
}

TEST(GyroscopeUnit, RawCountsAreUndecided) {
  Recording rec = rotations();
  rec.imu().gyr_unit = GyrUnit::kCounts;
  EXPECT_EQ(check_gyroscope_unit(rec).verdict, GyrUnitVerdict::kUndecided);
}

// Every simulator scenario is in SI units: no check may fire on any of them (no false alarm).
TEST(Plausibility, NoWarningOnAnySimulatorScenario) {
  for (const sim::ScenarioInfo& info : sim::scenario_names()) {
    SCOPED_TRACE(info.name);
    const Recording rec = sim::simulate_scenario(info.name).recording;
    const std::vector<Warning> w = check_plausibility(rec);
    EXPECT_TRUE(w.empty()) << codes(w);
    for (std::size_t i = 0; i < rec.imus.size(); ++i) {
      const GyrUnitCheck c = check_gyroscope_unit(rec, {}, i);
      EXPECT_NE(c.verdict, GyrUnitVerdict::kOtherScale) << c.scale;
    }
  }
}

// --- accelerometer norm -------------------------------------------------------------------------

TEST(Plausibility, AccelerometerInGReadAsMetresPerSecondSquared) {
  Recording rec = rotations();
  rec.imu().acc /= 9.80665;  // the file held g, taken for m/s²
  const std::vector<Warning> w = check_plausibility(rec);
  const Warning* acc = find_code(w, "acc_norm_off");
  ASSERT_NE(acc, nullptr) << codes(w);
  EXPECT_EQ(acc->option, "ReadOptions::acc_unit");
  EXPECT_EQ(acc->value, "g");
  EXPECT_NE(acc->message.find("reads 1.0"), std::string::npos) << acc->message;
}

TEST(Plausibility, AccelerometerInMetresPerSecondSquaredReadAsG) {
  Recording rec = rotations();
  rec.imu().acc *= 9.80665;
  const std::vector<Warning> w = check_plausibility(rec);  // kept: find_code points into it
  const Warning* acc = find_code(w, "acc_norm_off");
  ASSERT_NE(acc, nullptr);
  EXPECT_EQ(acc->value, "m_s2");
}

TEST(Plausibility, AccelerometerEightPercentOffAsksForACalibration) {
  Recording rec = rotations();
  rec.imu().acc *= 1.08;  // beyond the 5 % tolerance, no unit explains it
  const std::vector<Warning> w = check_plausibility(rec);  // kept: find_code points into it
  const Warning* acc = find_code(w, "acc_norm_off");
  ASSERT_NE(acc, nullptr);
  EXPECT_TRUE(acc->value.empty());
  EXPECT_NE(acc->message.find("calibrate"), std::string::npos) << acc->message;
  // 2 % (plus the simulated sensor's own ≤ 1 % scale and ~10 mg bias): inside the tolerance.
  rec.imu().acc *= 1.02 / 1.08;
  const std::vector<Warning> inside = check_plausibility(rec);
  EXPECT_EQ(find_code(inside, "acc_norm_off"), nullptr) << codes(inside);
}

// --- gyroscope bias -----------------------------------------------------------------------------

TEST(Plausibility, ALargeGyroscopeBiasAtRestIsFlagged) {
  Recording rec = rotations();
  // The initial rest has gravity along the sensor z axis: a bias about x would turn it.
  rec.imu().gyr.col(0).array() += 0.3;
  const std::vector<Warning> w = check_plausibility(rec);
  const Warning* bias = find_code(w, "gyr_bias_large");
  ASSERT_NE(bias, nullptr) << codes(w);
  // The simulator's own bias (~1 °/s) adds to the 0.3 rad/s.
  EXPECT_NE(bias->message.find(" is 0.3"), std::string::npos) << bias->message;
}

TEST(Plausibility, CheckGyroscopeBiasThreshold) {
  EXPECT_FALSE(check_gyroscope_bias(Eigen::Vector3d(0.05, 0.05, 0.05), "b").has_value());
  const auto w = check_gyroscope_bias(Eigen::Vector3d(0.0, 0.3, 0.0), "the bias");
  ASSERT_TRUE(w.has_value());
  EXPECT_EQ(w->code, "gyr_bias_large");
  EXPECT_NE(w->message.find("0.300 rad/s (17.2 deg/s)"), std::string::npos) << w->message;
}

TEST(Plausibility, TheOrientationFiltersFinalBiasOfAThreeTenthsRadPerSecondBiasIsFlagged) {
  Recording rec = sim::simulate_scenario("random-motion").recording;
  const Eigen::Vector3d added(0.3, 0.0, 0.0);
  rec.imu().gyr.rowwise() += added.transpose();
  const orientation::OrientationResult r = orientation::estimate_orientation(rec);
  const Eigen::Vector3d final_bias = r.gyr_bias.bottomRows<1>().transpose();
  const auto w = check_gyroscope_bias(final_bias, "the filter's final gyroscope bias estimate");
  ASSERT_TRUE(w.has_value()) << final_bias.transpose();
  EXPECT_EQ(w->code, "gyr_bias_large");
}

// --- Allan deviation ----------------------------------------------------------------------------

TEST(Plausibility, AllanOnMovingDataAndOnTooShortARecord) {
  const Recording moving = sim::simulate_scenario("random-motion").recording;
  std::vector<Warning> w = check_allan_input(moving, 0, moving.size());
  EXPECT_NE(find_code(w, "allan_moving"), nullptr) << codes(w);
  EXPECT_NE(find_code(w, "allan_short"), nullptr) << codes(w);  // 60 s < 600 s

  sim::ScenarioOptions o;
  o.duration_s = 700.0;
  const Recording still = sim::simulate_scenario("static", o).recording;
  w = check_allan_input(still, 0, still.size());
  EXPECT_TRUE(w.empty()) << codes(w);
  w = check_allan_input(still, 0, 6001);  // the first 60 s
  ASSERT_EQ(w.size(), 1u) << codes(w);
  EXPECT_EQ(w[0].code, "allan_short");
  EXPECT_NE(w[0].message.find("60.0 s"), std::string::npos) << w[0].message;
}

// --- orientation's accelerometer-gate warning -------------------------------------------------

TEST(Plausibility, OrientationBlamesTheGyroscopeUnitWhenTheGateRejectsTheAccelerometer) {
  Recording rec = rotations();
  const auto gate_warning = [](const orientation::OrientationResult& r) -> std::string {
    for (const std::string& w : r.warnings) {
      if (w.find("passed the gate") != std::string::npos) return w;
    }
    return "";
  };
  EXPECT_EQ(gate_warning(orientation::estimate_orientation(rec)), "");
  // A gate of 0.2 % rejects nearly every sample of the simulated accelerometer (its bias and
  // scale errors move |y| by ~1 %): the warning fires whatever the gyroscope, and must name
  // the accelerometer when the gyroscope is right and the gyroscope when it is not.
  orientation::OrientationOptions strict;
  strict.acc_gate_rel = 0.002;
  const std::string right = gate_warning(orientation::estimate_orientation(rec, strict));
  ASSERT_FALSE(right.empty());
  EXPECT_NE(right.find("ReadOptions::acc_unit"), std::string::npos) << right;
  EXPECT_EQ(right.find("gyr_unit"), std::string::npos) << right;
  rec.imu().gyr *= 1.0 / kDegPerRad;
  const std::string wrong = gate_warning(orientation::estimate_orientation(rec, strict));
  ASSERT_FALSE(wrong.empty());
  EXPECT_NE(wrong.find("ReadOptions::gyr_unit = rad_s"), std::string::npos) << wrong;
  EXPECT_EQ(wrong.find("acc_unit"), std::string::npos) << wrong;
}

// --- options and JSON ---------------------------------------------------------------------------

TEST(Plausibility, OptionsAreValidated) {
  PlausibilityOptions o;
  o.acc_norm_tolerance = 0.0;
  test::expect_config_error([&] { o.validate(); }, {"acc_norm_tolerance"});
  o = {};
  o.scale_tolerance = 1.0;
  test::expect_config_error([&] { (void)check_gyroscope_unit(rotations(), o); },
                            {"scale_tolerance"});
}

TEST(Plausibility, WarningToJson) {
  const nlohmann::json j =
      to_json(Warning{"gyr_unit_mismatch", "m", "ReadOptions::gyr_unit", "rad_s"});
  EXPECT_EQ(j["code"], "gyr_unit_mismatch");
  EXPECT_EQ(j["message"], "m");
  EXPECT_EQ(j["option"], "ReadOptions::gyr_unit");
  EXPECT_EQ(j["value"], "rad_s");
  EXPECT_FALSE(to_json(Warning{"c", "m", "", ""}).contains("option"));
}

// --- real recordings ----------------------------------------------------------------------------

// BROAD (Laidig et al. 2021): every trial in rad/s and m/s². No check may fire; the rotation
// trials are decided consistent, and the same trial with its gyroscope divided by 57.3 is found.
TEST(PlausibilityRealData, BroadTrialsRaiseNoFalseAlarm) {
  MOVA_REQUIRE_DATA("broad");
  int decided = 0;
  for (const auto& entry : std::filesystem::directory_iterator(data_dir)) {
    if (entry.path().string().find(".csv.gz") == std::string::npos) continue;
    SCOPED_TRACE(entry.path().filename().string());
    Recording rec = io::read_recording(entry.path());
    const std::vector<Warning> w = check_plausibility(rec);
    EXPECT_TRUE(w.empty()) << codes(w);
    const GyrUnitCheck c = check_gyroscope_unit(rec);
    if (c.verdict == GyrUnitVerdict::kConsistent) ++decided;
    // The slow rotation trials turn the sensor through every pose with pauses: decided. The
    // fast and translation trials have too few quiet instants, or linear acceleration there,
    // and stay undecided (checked above: silent).
    if (entry.path().filename().string().find("slow_rotation") != std::string::npos) {
      EXPECT_EQ(c.verdict, GyrUnitVerdict::kConsistent) << c.reason;
      rec.imu().gyr *= 1.0 / kDegPerRad;
      const GyrUnitCheck wrong = check_gyroscope_unit(rec);
      EXPECT_EQ(wrong.verdict, GyrUnitVerdict::kRadPerSecondAsDeg) << wrong.reason;
      EXPECT_NEAR(wrong.scale / kDegPerRad, 1.0, 0.15) << wrong.scale;
    }
  }
  EXPECT_GE(decided, 3);  // measured: 02, 05 and 32 (attached magnet) are decided consistent
}

// imu_tk's Xsens recording: accelerometer in counts (calibrated here, Paper I), gyroscope in rad/s
// from imu_tk's calibration. Calibrated, it raises no warning.
TEST(PlausibilityRealData, ImuTkCalibrationRecordingRaisesNoFalseAlarm) {
  MOVA_REQUIRE_DATA("calib/imu_tk_xsens");
  Recording rec = io::read_recording(data_dir / "xsens_acc_gyro.csv");
  EXPECT_TRUE(check_plausibility(rec).empty());  // counts: nothing can be checked
  const Recording gyro = io::read_recording(data_dir / "xsens_gyro_radps_imutk_calibrated.csv");
  rec.imu().gyr = gyro.imu().gyr;
  rec.imu().gyr_unit = gyro.imu().gyr_unit;
  calibration::AccCalibrationOptions o;
  o.gravity_m_s2 = 9.81744;
  const calibration::AccCalibrationResult r = calibration::calibrate_accelerometer(rec, o);
  ASSERT_TRUE(r.ok()) << r.message;
  const Recording calibrated = calibration::apply_calibration(rec, r.calibration, std::nullopt);
  const std::vector<Warning> w = check_plausibility(calibrated);
  EXPECT_TRUE(w.empty()) << codes(w);
  const GyrUnitCheck c = check_gyroscope_unit(calibrated);
  EXPECT_NE(c.verdict, GyrUnitVerdict::kOtherScale) << c.scale;
  EXPECT_NE(c.verdict, GyrUnitVerdict::kRadPerSecondAsDeg);
}

}  // namespace
}  // namespace mova
