#include <gtest/gtest.h>

#include <cmath>

#include "io_test_support.hpp"
#include "mova/io/reader.hpp"
#include "test_support.hpp"

namespace mova::io {
namespace {

// The fixtures' channels are straight lines in t (tests/io/data/README.md), so the value
// interpolated at any time stamp is the line's value there; 1e-8 covers the 10 significant
// digits phyphox writes.
void expect_lines(const Recording& r, double tol) {
  for (Eigen::Index k = 0; k < r.size(); ++k) {
    const double t = r.t_s(k);
    const ImuSamples& imu = r.imu();
    EXPECT_NEAR(imu.acc(k, 0), 0.1 + t, tol) << k;
    EXPECT_NEAR(imu.acc(k, 1), -0.2 + 2 * t, tol) << k;
    EXPECT_NEAR(imu.acc(k, 2), 9.8 - t, tol) << k;
    EXPECT_NEAR(imu.gyr(k, 0), 0.5 + 3 * t, tol) << k;
    EXPECT_NEAR(imu.gyr(k, 1), -1.0 + 0.5 * t, tol) << k;
    EXPECT_NEAR(imu.gyr(k, 2), 0.25 - 2 * t, tol) << k;
    if (imu.has_mag()) {
      EXPECT_NEAR(imu.mag(k, 0), 20 + 10 * t, tol) << k;
      EXPECT_NEAR(imu.mag(k, 1), 5 - 10 * t, tol) << k;
      EXPECT_NEAR(imu.mag(k, 2), -40 + 20 * t, tol) << k;
    }
  }
}

TEST(PhoneReader, PhyphoxCommaMergesOntoAccelerometer) {
  const Recording r = read_recording(test::io_fixture_dir() / "phyphox_comma");
  EXPECT_EQ(r.provenance.format, "phyphox");
  // acc at 0.00…0.19 s, gyro covers 0.005…0.175 s, mag 0.002…0.182 s: the common span keeps
  // the acc samples 0.01…0.17 s, i.e. 17 samples (1 dropped at the start, 2 at the end).
  ASSERT_EQ(r.size(), 17);
  EXPECT_NEAR(r.t_s(0), 0.01, 1e-12);
  EXPECT_NEAR(r.t_s(16), 0.17, 1e-12);
  EXPECT_TRUE(r.imu().has_mag());
  expect_lines(r, 1e-8);
  bool trimmed = false;
  for (const auto& note : r.provenance.notes) {
    trimmed =
        trimmed || note.find("1 samples dropped at the start, 2 at the end") != std::string::npos;
  }
  EXPECT_TRUE(trimmed);
}

TEST(PhoneReader, PhyphoxSemicolonDecimalComma) {
  const Recording r = read_phyphox(test::io_fixture_dir() / "phyphox_semicolon");
  // gyro 0.005…0.175 s → acc samples 0.01…0.17 s again; no magnetometer file.
  ASSERT_EQ(r.size(), 17);
  EXPECT_FALSE(r.imu().has_mag());
  expect_lines(r, 1e-8);
}

TEST(PhoneReader, PhyphoxTabDecimalCommaInterpolatesQuadraticsWithKnownError) {
  const Recording r = read_recording(test::io_fixture_dir() / "phyphox_tab");
  EXPECT_EQ(r.provenance.format, "phyphox");
  // Same clocks as phyphox_comma: acc samples 0.01…0.17 s are kept.
  ASSERT_EQ(r.size(), 17);
  EXPECT_NEAR(r.t_s(0), 0.01, 1e-12);
  EXPECT_NEAR(r.t_s(16), 0.17, 1e-12);
  // tests/io/data/README.md: linear interpolation of a·t² between t_j and t_j+1 gives
  // a·(x² + (x − t_j)(t_j+1 − x)). A wrong bracket or an extrapolation changes gyr_x by
  // ≥ 1e-3 and mag_z by ≥ 4e-3, far beyond the 1e-7 the 10 written digits allow.
  for (Eigen::Index k = 0; k < r.size(); ++k) {
    const double x = r.t_s(k);
    const ImuSamples& imu = r.imu();
    EXPECT_NEAR(imu.acc(k, 0), 0.1 + x, 1e-8) << k;
    EXPECT_NEAR(imu.acc(k, 2), 9.8 - x, 1e-8) << k;
    EXPECT_NEAR(imu.gyr(k, 0), 0.5 + 3 * x + 20 * (x * x + 0.005 * 0.005), 1e-8) << k;
    EXPECT_NEAR(imu.gyr(k, 1), -1.0 + 0.5 * x, 1e-8) << k;
    const double tj = 0.002 + 0.02 * std::floor((x - 0.002) / 0.02);
    EXPECT_NEAR(imu.mag(k, 2), -40 + 20 * x + 100 * (x * x + (x - tj) * (tj + 0.02 - x)), 1e-7)
        << k;
    EXPECT_NEAR(imu.mag(k, 0), 20 + 10 * x, 1e-7) << k;
  }
}

TEST(PhoneReader, MessagesNameTheFilesColumnsAndTheCliOptions) {
  test::TempDir dir;
  const auto source = test::io_fixture_dir() / "phyphox_comma";
  for (const char* name : {"Gyroscope.csv", "Magnetometer.csv"}) {
    std::filesystem::copy_file(source / name, dir / name);
  }
  // Line 4 of the accelerometer file gets a bad x value.
  std::string accelerometer = test::read_bytes(source / "Accelerometer.csv");
  std::size_t line_start = 0;
  for (int line = 1; line < 4; ++line) line_start = accelerometer.find('\n', line_start) + 1;
  const std::size_t y = accelerometer.find(',', line_start) + 1;
  const std::size_t y_end = accelerometer.find(',', y);
  accelerometer.replace(y, y_end - y, "n/a");
  test::write_text(dir / "Accelerometer.csv", accelerometer);
  Location where;
  std::string message =
      test::input_error_message([&] { static_cast<void>(read_recording(dir.path())); }, &where);
  EXPECT_EQ(where.column_name, "Acceleration x (m/s^2)") << message;
  EXPECT_EQ(where.line, 4);
  EXPECT_EQ(message.find("acc_x_m_s2"), std::string::npos) << message;
  // A stated unit the CLI user can type.
  test::TempDir logger;
  for (const char* name : {"TotalAcceleration.csv", "Gyroscope.csv"}) {
    std::filesystem::copy_file(test::io_fixture_dir() / "sensor_logger" / name, logger / name);
  }
  std::string gyroscope = test::read_bytes(logger / "Gyroscope.csv");
  gyroscope.replace(gyroscope.find("0.023000"), 8, "0.013000");  // repeats the first stamp
  test::write_text(logger / "Gyroscope.csv", gyroscope);
  message =
      test::input_error_message([&] { static_cast<void>(read_recording(logger.path())); }, &where);
  EXPECT_EQ(where.column_name, "seconds_elapsed") << message;
  EXPECT_EQ(where.sample, 1);
  EXPECT_NE(message.find("repeated time stamp (0.013 s after 0.013 s)"), std::string::npos)
      << message;
  ReadOptions bad_unit;
  bad_unit.gyr_unit = "rpm";
  try {
    static_cast<void>(read_recording(test::io_fixture_dir() / "sensor_logger", bad_unit));
    ADD_FAILURE() << "expected ConfigError";
  } catch (const ConfigError& error) {
    // The library names the member; each front-end maps it to its own name (--gyr-unit).
    EXPECT_NE(std::string(error.what()).find("ReadOptions::gyr_unit"), std::string::npos)
        << error.what();
  }
}

TEST(PhoneReader, SensorLoggerUsesTotalAcceleration) {
  const Recording r = read_recording(test::io_fixture_dir() / "sensor_logger");
  EXPECT_EQ(r.provenance.format, "sensor-logger");
  // TotalAcceleration 0.01…0.20 s, gyro 0.013…0.203 s, mag 0…0.225 s → acc samples 0.02…0.20.
  ASSERT_EQ(r.size(), 19);
  EXPECT_NEAR(r.t_s(0), 0.02, 1e-12);
  // z = 9.8 − t proves TotalAcceleration (with gravity) was read, not Accelerometer.csv.
  expect_lines(r, 1e-9);
}

TEST(PhoneReader, SensorLoggerWithoutTotalAccelerationIsAnError) {
  test::TempDir dir;
  for (const char* name : {"Accelerometer.csv", "Gyroscope.csv"}) {
    std::filesystem::copy_file(test::io_fixture_dir() / "sensor_logger" / name, dir / name);
  }
  const std::string message =
      test::input_error_message([&] { static_cast<void>(read_recording(dir.path())); });
  // Neither TotalAcceleration.csv, AccelerometerUncalibrated.csv nor Gravity.csv (the fallbacks,
  // tests/io/layout_reader_test.cpp) is there.
  EXPECT_NE(message.find("has gravity removed, and neither TotalAcceleration.csv"),
            std::string::npos)
      << message;
  EXPECT_NE(message.find(dir.path().string()), std::string::npos) << message;
}

TEST(PhoneReader, UnknownFolderIsAnError) {
  test::TempDir dir;
  const std::string message =
      test::input_error_message([&] { static_cast<void>(read_recording(dir.path())); });
  EXPECT_NE(message.find("not a phyphox or Sensor Logger export"), std::string::npos) << message;
}

}  // namespace
}  // namespace mova::io
