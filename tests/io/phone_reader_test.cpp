#include <gtest/gtest.h>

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
  EXPECT_NE(message.find("TotalAcceleration.csv is missing"), std::string::npos) << message;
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
