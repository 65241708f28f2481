// The layouts of apps and datasets that are read without flags (tests/io/data/README.md says
// which public layout each fixture follows; make_layout_fixtures.py wrote them).

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "io_test_support.hpp"
#include "mova/core/frames.hpp"
#include "mova/io/reader.hpp"
#include "mova/io/writer.hpp"
#include "test_support.hpp"

namespace mova::io {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

bool has_note(const Recording& r, const std::string& text) {
  for (const auto& note : r.provenance.notes) {
    if (note.find(text) != std::string::npos) return true;
  }
  return false;
}

std::string all_notes(const Recording& r) {
  std::string out;
  for (const auto& note : r.provenance.notes) out += "  " + note + "\n";
  return out;
}

// The specific force of the phone fixtures, as make_layout_fixtures.py wrote it [m/s²].
void expect_specific_force(const Recording& r, Eigen::Index k, double tol) {
  const double t = r.t_s(k);
  EXPECT_NEAR(r.imu().acc(k, 0), 0.1 + t, tol) << k;
  EXPECT_NEAR(r.imu().acc(k, 1), -0.2 + 2 * t, tol) << k;
  EXPECT_NEAR(r.imu().acc(k, 2), 9.8 - t, tol) << k;
}

void expect_gyro_lines(const Recording& r, Eigen::Index k, double tol) {
  const double t = r.t_s(k);
  EXPECT_NEAR(r.imu().gyr(k, 0), 0.5 + 3 * t, tol) << k;
  EXPECT_NEAR(r.imu().gyr(k, 1), -1.0 + 0.5 * t, tol) << k;
  EXPECT_NEAR(r.imu().gyr(k, 2), 0.25 - 2 * t, tol) << k;
}

TEST(LayoutReader, PhyphoxRawDataFileAndFolder) {
  const auto folder = test::io_fixture_dir() / "phyphox_raw_data";
  for (const auto& path : {folder / "Raw Data.csv", folder}) {
    const Recording r = read_recording(path);
    ASSERT_EQ(r.size(), 20) << path;
    EXPECT_DOUBLE_EQ(r.t_s(19), 0.19);
    for (Eigen::Index k = 0; k < r.size(); ++k) expect_specific_force(r, k, 1e-8);
    EXPECT_NE(r.find_extra("Absolute acceleration (m/s^2)"), nullptr);
    EXPECT_TRUE(has_note(r, "'Acceleration x (m/s^2)' as acc_x_m_s2")) << all_notes(r);
  }
  EXPECT_EQ(read_recording(folder).provenance.format, "phyphox");
}

TEST(LayoutReader, PhyphoxStyleNamesInGAndDegreesPerSecondAreConverted) {
  const Recording r = read_recording(test::io_fixture_dir() / "phyphox_style_g_deg_s.csv");
  ASSERT_EQ(r.size(), 20);
  for (Eigen::Index k = 0; k < r.size(); ++k) {
    const double t = r.t_s(k);
    // Written as g and deg/s; 1 g = 9.80665 m/s² (standard gravity), 1° = π/180 rad.
    EXPECT_NEAR(r.imu().acc(k, 0), (0.01 + 0.1 * t) * 9.80665, 1e-8) << k;
    EXPECT_NEAR(r.imu().acc(k, 2), (1.0 - 0.1 * t) * 9.80665, 1e-8) << k;
    EXPECT_NEAR(r.imu().gyr(k, 0), (10 + 30 * t) * kDeg, 1e-9) << k;
    EXPECT_NEAR(r.imu().gyr(k, 1), -5.0 * kDeg, 1e-9) << k;
  }
  EXPECT_TRUE(has_note(r, "converted from g")) << all_notes(r);
  EXPECT_TRUE(has_note(r, "converted from deg/s")) << all_notes(r);
}

TEST(LayoutReader, GravityRemovedAccelerationIsRefusedUnlessAccepted) {
  const auto path = test::io_fixture_dir() / "phyphox_linear" / "Raw Data.csv";
  Location where;
  const std::string message =
      test::input_error_message([&] { static_cast<void>(read_recording(path)); }, &where);
  EXPECT_EQ(where.column_name, "Linear Acceleration x (m/s^2)") << message;
  EXPECT_NE(message.find("gravity removed"), std::string::npos) << message;
  EXPECT_NE(message.find("accept_linear_acceleration"), std::string::npos) << message;

  ReadOptions accepting;
  accepting.accept_linear_acceleration = true;
  const Recording r = read_recording(path, accepting);
  EXPECT_TRUE(r.imus.empty());  // never the accelerometer
  const ExtraColumn* z = r.find_extra("linear_acc_z_m_s2");
  ASSERT_NE(z, nullptr);
  for (Eigen::Index k = 0; k < r.size(); ++k) EXPECT_NEAR(z->values(k), -r.t_s(k), 1e-9);
  EXPECT_TRUE(has_note(r, "gravity removed kept as the extra columns")) << all_notes(r);
}

TEST(LayoutReader, EurocImuDataWithNanosecondStamps) {
  const auto root = test::io_fixture_dir() / "euroc";
  const Recording r = read_recording(root / "mav0" / "imu0" / "data.csv");
  ASSERT_EQ(r.size(), 20);
  // 1403636579758555392 ns + 5 ms per sample: relative time, exact in integers.
  for (Eigen::Index k = 0; k < r.size(); ++k) {
    EXPECT_NEAR(r.t_s(k), 0.005 * static_cast<double>(k), 1e-12) << k;
    const double t = r.t_s(k);
    EXPECT_NEAR(r.imu().gyr(k, 0), -0.099 + 0.1 * t, 1e-12) << k;
    EXPECT_NEAR(r.imu().gyr(k, 2), 0.02 - t, 1e-12) << k;
    EXPECT_NEAR(r.imu().acc(k, 0), 8.1 + t, 1e-12) << k;
    EXPECT_NEAR(r.imu().acc(k, 2), -3.2 + 2 * t, 1e-12) << k;
  }
  EXPECT_TRUE(has_note(r, "EuRoC/ASL names")) << all_notes(r);
  EXPECT_TRUE(has_note(r, "1403636579758555392 ns is t = 0")) << all_notes(r);
  // The dataset folder and its mav0 folder are read too.
  for (const auto& folder : {root, root / "mav0"}) {
    const Recording again = read_recording(folder);
    EXPECT_EQ(again.provenance.format, "euroc");
    EXPECT_EQ(again.imu().acc, r.imu().acc);
  }
}

TEST(LayoutReader, AccelXStyleInfersGFromTheNormOfTheSamples) {
  const Recording r = read_recording(test::io_fixture_dir() / "accel_x_style.csv");
  ASSERT_EQ(r.size(), 20);
  for (Eigen::Index k = 0; k < r.size(); ++k) {
    const auto i = static_cast<double>(k);
    EXPECT_NEAR(r.t_s(k), 0.01 * i, 1e-12);  // "Time (ms)" from 1000 ms
    EXPECT_NEAR(r.imu().acc(k, 0), (0.02 + 0.001 * i) * kStandardGravity, 1e-9) << k;
    EXPECT_NEAR(r.imu().acc(k, 2), (0.99 - 0.001 * i) * kStandardGravity, 1e-9) << k;
    EXPECT_NEAR(r.imu().gyr(k, 0), (1.5 + 0.1 * i) * kDeg, 1e-9) << k;  // Gyro_X_dps
  }
  EXPECT_TRUE(has_note(r, "g assumed, since the median norm of its samples is 0.98"))
      << all_notes(r);
}

TEST(LayoutReader, Mpu6050GyroscopeWithoutUnitNamesTheColumnAndTheFix) {
  const auto path = test::io_fixture_dir() / "mpu6050_accx.csv";
  Location where;
  const std::string message =
      test::input_error_message([&] { static_cast<void>(read_recording(path)); }, &where);
  EXPECT_EQ(where.column_name, "GyroX") << message;
  EXPECT_NE(message.find("'GyroX'"), std::string::npos) << message;
  // The library names the options by member; each front-end maps them to its own names.
  EXPECT_NE(message.find("ReadOptions::gyr_unit: rad_s, deg_s or counts"), std::string::npos)
      << message;
  EXPECT_NE(message.find("ReadOptions::rename: GyroX=gyr_x_deg_s"), std::string::npos) << message;
  EXPECT_EQ(message.find("--"), std::string::npos) << message;

  ReadOptions stated;
  stated.gyr_unit = "deg_s";
  const Recording r = read_recording(path, stated);
  ASSERT_EQ(r.size(), 20);
  // "Time" has no unit: the median step 10 makes it ms (100 Hz), relative to 5000 ms.
  EXPECT_NEAR(r.t_s(1), 0.01, 1e-12);
  EXPECT_TRUE(has_note(r, "read as ms, since its median step is 10")) << all_notes(r);
  EXPECT_NEAR(r.imu().acc(0, 2), 1.003 * kStandardGravity, 1e-9);
  EXPECT_NEAR(r.imu().gyr(19, 0), (0.5 + 0.05 * 19) * kDeg, 1e-9);

  // Counts cannot be told from a unit: the norm 16384 fits none, and the error says so.
  test::TempDir dir;
  test::write_text(dir / "raw.csv", "t_s,AccX,AccY,AccZ\n0,0,0,16384\n0.01,1,0,16383\n");
  const std::string counts = test::input_error_message(
      [&] { static_cast<void>(read_recording(dir / "raw.csv")); }, &where);
  EXPECT_EQ(where.column_name, "AccX") << counts;
  EXPECT_NE(counts.find("ReadOptions::acc_unit"), std::string::npos) << counts;
  EXPECT_NE(counts.find("fits no unit"), std::string::npos) << counts;
}

TEST(LayoutReader, PerSensorFileTimestampsXyzNamedByItsFile) {
  const auto path = test::io_fixture_dir() / "per_sensor" / "gyro.csv";
  const Recording r = read_recording(path);
  ASSERT_EQ(r.size(), 20);
  EXPECT_FALSE(r.imu().has_acc());
  for (Eigen::Index k = 0; k < r.size(); ++k) {
    EXPECT_NEAR(r.t_s(k), 0.01 * static_cast<double>(k), 1e-12);  // ns since the epoch
    expect_gyro_lines(r, k, 1e-8);
  }
  EXPECT_TRUE(has_note(r, "told by the file name 'gyro.csv'")) << all_notes(r);
  EXPECT_TRUE(has_note(r, "read as ns")) << all_notes(r);
  // The same columns in a file whose name says nothing: the error names them and the fix.
  test::TempDir dir;
  std::filesystem::copy_file(path, dir / "data.csv");
  Location where;
  const std::string message = test::input_error_message(
      [&] { static_cast<void>(read_recording(dir / "data.csv")); }, &where);
  EXPECT_EQ(where.column_name, "x") << message;
  EXPECT_NE(message.find("ReadOptions::rename: x=acc_x_m_s2"), std::string::npos) << message;
}

TEST(LayoutReader, SensorLoggerFilesReadOneByOne) {
  const auto folder = test::io_fixture_dir() / "sensor_logger";
  const Recording gyro = read_recording(folder / "Gyroscope.csv");
  EXPECT_NEAR(gyro.t_s(0), 0.013, 1e-12);  // seconds_elapsed, not the epoch clock
  for (Eigen::Index k = 0; k < gyro.size(); ++k) expect_gyro_lines(gyro, k, 1e-9);
  EXPECT_TRUE(has_note(gyro, "seconds_elapsed")) << all_notes(gyro);
  const Recording total = read_recording(folder / "TotalAcceleration.csv");
  for (Eigen::Index k = 0; k < total.size(); ++k) expect_specific_force(total, k, 1e-9);
  // Sensor Logger's Accelerometer.csv has gravity removed.
  const std::string message = test::input_error_message(
      [&] { static_cast<void>(read_recording(folder / "Accelerometer.csv")); });
  EXPECT_NE(message.find("gravity removed"), std::string::npos) << message;
}

TEST(LayoutReader, SensorLoggerIosAccelerometerPlusGravityWithTheSignOfMetadata) {
  const auto folder = test::io_fixture_dir() / "sensor_logger_ios";
  const Recording r = read_recording(folder);
  EXPECT_EQ(r.provenance.format, "sensor-logger");
  // Accelerometer 0.00…0.19 s, Gravity 0.005…0.195 s, Gyroscope 0.003…0.193 s: the sum starts
  // at 0.01 s; the gyroscope covers it all, so 19 samples.
  ASSERT_EQ(r.size(), 19);
  EXPECT_NEAR(r.t_s(0), 0.01, 1e-12);
  // Both files are written negated (iOS) and gravity is interpolated: the sum of straight lines
  // is exact, so 1e-9 only allows for the printed digits.
  for (Eigen::Index k = 0; k < r.size(); ++k) {
    expect_specific_force(r, k, 1e-9);
    expect_gyro_lines(r, k, 1e-9);
  }
  EXPECT_TRUE(has_note(r, "negated: iOS without \"Standardise Units & Frames\"")) << all_notes(r);

  // Without Metadata.csv the sign is unknown: refused, saying what to bring.
  test::TempDir dir;
  for (const char* name : {"Accelerometer.csv", "Gravity.csv", "Gyroscope.csv"}) {
    std::filesystem::copy_file(folder / name, dir / name);
  }
  const std::string message =
      test::input_error_message([&] { static_cast<void>(read_recording(dir.path())); });
  EXPECT_NE(message.find("Metadata.csv"), std::string::npos) << message;
  // Android's Metadata.csv: the same files are then taken with their own sign.
  test::write_text(dir / "Metadata.csv",
                   "version,device name,platform,standardisation\n3,Pixel,android,false\n");
  const Recording android = read_recording(dir.path());
  EXPECT_NEAR(android.imu().acc(0, 2), -(9.8 - android.t_s(0)), 1e-9);
}

TEST(LayoutReader, SensorLoggerUncalibratedInGIsNegatedAndScaled) {
  const Recording r = read_recording(test::io_fixture_dir() / "sensor_logger_uncalibrated");
  ASSERT_EQ(r.size(), 19);  // 0.00…0.19 s, the gyroscope from 0.003 s
  for (Eigen::Index k = 0; k < r.size(); ++k) {
    expect_specific_force(r, k, 1e-9);
    expect_gyro_lines(r, k, 1e-9);
  }
  EXPECT_TRUE(has_note(r, "AccelerometerUncalibrated.csv")) << all_notes(r);
  EXPECT_TRUE(has_note(r, "g assumed")) << all_notes(r);
  EXPECT_TRUE(has_note(r, "negated")) << all_notes(r);
}

TEST(LayoutReader, SensorLoggerGravityRemovedOnlyIsAcceptedForStatistics) {
  test::TempDir dir;
  for (const char* name : {"Accelerometer.csv", "Gyroscope.csv", "Magnetometer.csv"}) {
    std::filesystem::copy_file(test::io_fixture_dir() / "sensor_logger" / name, dir / name);
  }
  const std::string message =
      test::input_error_message([&] { static_cast<void>(read_recording(dir.path())); });
  EXPECT_NE(message.find("gravity removed"), std::string::npos) << message;
  ReadOptions accepting;
  accepting.accept_linear_acceleration = true;
  const Recording r = read_recording(dir.path(), accepting);
  EXPECT_FALSE(r.imu().has_acc());
  EXPECT_TRUE(r.imu().has_gyr());
  EXPECT_TRUE(r.imu().has_mag());
  const ExtraColumn* z = r.find_extra("linear_acc_z_m_s2");
  ASSERT_NE(z, nullptr);
  for (Eigen::Index k = 0; k < r.size(); ++k) {
    EXPECT_NEAR(z->values(k), -r.t_s(k), 1e-9);  // the fixture's linear z = −t
    expect_gyro_lines(r, k, 1e-9);
  }
  EXPECT_TRUE(has_note(r, "gravity removed: kept as the extra columns")) << all_notes(r);
}

// CoreMotion's attitude quaternion [w x y z] as a rotation matrix (Hamilton, scalar first).
Eigen::Matrix3d attitude(const Recording& r, Eigen::Index k) {
  const Eigen::Quaterniond q(
      r.find_extra("attitude_w")->values(k), r.find_extra("attitude_x")->values(k),
      r.find_extra("attitude_y")->values(k), r.find_extra("attitude_z")->values(k));
  return q.normalized().toRotationMatrix();
}

TEST(LayoutReader, CoreMotionDeviceMotionSpecificForceIsMinusUserPlusGravity) {
  const auto path = test::io_fixture_dir() / "coremotion_device_motion.csv";
  const Recording r = read_recording(path);
  ASSERT_EQ(r.size(), 20);
  EXPECT_NEAR(r.t_s(1), 0.01, 1e-9);  // "timestamp": s since boot, step 0.01
  EXPECT_TRUE(r.imu().has_gyr());
  EXPECT_EQ(r.find_extra("user_acc_x_g"), nullptr);  // summed, not kept
  ASSERT_NE(r.find_extra("attitude_w"), nullptr);
  // The file's own columns, to check f = −(user + gravity) · 9.80665 on every row.
  ReadOptions raw;
  raw.rename = {{"user_acc_x_g", "u_x"}, {"user_acc_y_g", "u_y"}, {"user_acc_z_g", "u_z"}};
  const Recording parts = read_recording(path, raw);  // no device motion now: extras
  for (Eigen::Index k = 0; k < r.size(); ++k) {
    for (int a = 0; a < 3; ++a) {
      const std::string axis(1, static_cast<char>('x' + a));
      const double user = parts.find_extra("u_" + axis)->values(k);
      const double gravity = parts.find_extra("gravity_" + axis + "_g")->values(k);
      EXPECT_NEAR(r.imu().acc(k, a), -(user + gravity) * 9.80665, 1e-12) << k << " " << a;
    }
  }
  // The sign, checked against the attitude: CoreMotion's quaternion maps the device frame to its
  // Z-vertical reference frame, and the specific force at rest points up there, (0, 0, +g0).
  // Rows 1–5 are at rest (user = 0) on the fixture's rotation; row 0 is a real iPhone sample
  // (README), whose gravity part −g0·gravity the real attitude turns to (0, 0, +g0) as well,
  // to the 1e-8 its printed digits allow.
  const Eigen::Vector3d up(0.0, 0.0, 9.80665);
  for (Eigen::Index k = 1; k <= 5; ++k) {
    const Eigen::Vector3d f = r.imu().acc.row(k).transpose();
    EXPECT_LT((attitude(r, k) * f - up).norm(), 1e-9) << k;
  }
  Eigen::Vector3d gravity_part;
  for (int a = 0; a < 3; ++a) {
    gravity_part(a) =
        -9.80665 *
        parts.find_extra(std::string("gravity_") + static_cast<char>('x' + a) + "_g")->values(0);
  }
  EXPECT_LT((attitude(r, 0) * gravity_part - up).norm(), 1e-6);
  // With the opposite sign the check fails by 2 g: the test can tell the conventions apart.
  EXPECT_GT((attitude(r, 0) * (-gravity_part) - up).norm(), 19.0);
  EXPECT_TRUE(has_note(r, "−(userAcceleration + gravity) × 9.80665")) << all_notes(r);
}

TEST(LayoutReader, CoreMotionDottedNamesAsResearchKitWritesThem) {
  test::TempDir dir;
  test::write_text(dir / "motion.csv",
                   "timestamp,rotationRate.x,rotationRate.y,rotationRate.z,userAcceleration.x,"
                   "userAcceleration.y,userAcceleration.z,gravity.x,gravity.y,gravity.z\n"
                   "100.00,0.1,0.2,0.3,0.01,0.02,0.03,0,0,-1\n"
                   "100.01,0.1,0.2,0.3,0.01,0.02,0.03,0,0,-1\n"
                   "100.02,0.1,0.2,0.3,0.01,0.02,0.03,0,0,-1\n");
  const Recording r = read_recording(dir / "motion.csv");
  ASSERT_EQ(r.size(), 3);
  EXPECT_NEAR(r.imu().acc(0, 0), -0.01 * 9.80665, 1e-12);
  EXPECT_NEAR(r.imu().acc(0, 2), (1.0 - 0.03) * 9.80665, 1e-12);
  EXPECT_NEAR(r.imu().gyr(0, 2), 0.3, 1e-12);  // CoreMotion's rotationRate is in rad/s
  EXPECT_TRUE(has_note(r, "unit g assumed")) << all_notes(r);
}

TEST(LayoutReader, WriterRefusesExtraColumnsThatWouldReadBackAsSensors) {
  Recording r;
  r.t_s = Eigen::VectorXd::LinSpaced(3, 0.0, 0.02);
  for (const char* name : {"GyroX", "Acceleration x (m/s^2)", "w_RS_S_x [rad s^-1]"}) {
    r.extra = {ExtraColumn{name, Eigen::VectorXd::Zero(3)}};
    test::TempDir dir;
    EXPECT_THROW(write_recording_csv(dir / "out.csv", r), ConfigError) << name;
  }
  // Gravity-removed acceleration reads back as extra columns, so it may be written.
  r.extra = {ExtraColumn{"linear_acc_x_m_s2", Eigen::VectorXd::Zero(3)}};
  test::TempDir dir;
  write_recording_csv(dir / "out.csv", r);
  ReadOptions accepting;
  accepting.accept_linear_acceleration = true;
  EXPECT_NE(read_recording(dir / "out.csv", accepting).find_extra("linear_acc_x_m_s2"), nullptr);
}

}  // namespace
}  // namespace mova::io
