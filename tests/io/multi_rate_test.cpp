// A single CSV file whose sensors are logged at their own rates, each on lines of its own with
// the other sensors' cells empty (what Android loggers that write one line per SensorEvent
// produce; the layout is written by hand here). Each sensor must be a stream of its own: its
// own rate and gap check, and no interpolation across its own gaps (interpolating would invent
// data where the sensor sent none).

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "io_test_support.hpp"
#include "mova/io/reader.hpp"
#include "mova/io/timing.hpp"
#include "test_support.hpp"

namespace mova::io {
namespace {

// Straight lines in t (interpolation between two samples of a line is exact): acc_x = 1 + t,
// gyr_x = 0.1 t, mag_x = 20 + 2 t, the other axes constant, and an extra column 20 + t on the
// accelerometer's lines. acc at 100 Hz, gyr at 100 Hz
// 4 ms later, each on its own line; mag at 20 Hz sharing the accelerometer's stamps; no mag
// lines inside `mag_hole` (seconds).
std::string multi_rate_csv(double duration_s, double hole_begin_s = -1.0,
                           double hole_end_s = -1.0) {
  std::string text =
      "t_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2,gyr_x_rad_s,gyr_y_rad_s,gyr_z_rad_s,"
      "mag_x_uT,mag_y_uT,mag_z_uT,temperature\n";
  char line[200];
  for (int k = 0; k * 0.01 <= duration_s + 1e-9; ++k) {
    const double t = 0.01 * k;
    std::snprintf(line, sizeof line, "%.3f,%.6f,0,9.81,,,,,,,%.2f\n", t, 1.0 + t, 20.0 + t);
    text += line;
    if (k % 5 == 0 && !(t >= hole_begin_s && t <= hole_end_s)) {
      std::snprintf(line, sizeof line, "%.3f,,,,,,,%.6f,5,-40,\n", t, 20.0 + 2.0 * t);
      text += line;
    }
    const double tg = t + 0.004;
    std::snprintf(line, sizeof line, "%.3f,,,,%.6f,0,0.02,,,,\n", tg, 0.1 * tg);
    text += line;
  }
  return text;
}

TEST(MultiRateFile, EachSensorIsAStreamOfItsOwnMergedOntoTheAccelerometer) {
  const test::TempDir dir;
  test::write_text(dir / "events.csv", multi_rate_csv(3.0));
  const Recording r = read_recording(dir / "events.csv");
  ASSERT_EQ(r.streams.size(), 3U);
  EXPECT_EQ(r.streams[0].sensor, "acc");  // the densest (tied with gyr: acc first)
  EXPECT_EQ(r.streams[0].source, "events.csv");
  EXPECT_EQ(r.streams[0].t_s.size(), 301);
  EXPECT_EQ(r.streams[1].sensor, "gyr");
  EXPECT_EQ(r.streams[2].sensor, "mag");
  EXPECT_EQ(r.streams[2].t_s.size(), 61);
  EXPECT_EQ(r.provenance.source, (dir / "events.csv").string());
  // The span all three cover: the accelerometer's stamps from 0.004 (the first gyr) to 3.0.
  ASSERT_EQ(r.size(), 300);
  EXPECT_NEAR(r.t_s(0), 0.01, 1e-12);
  EXPECT_NEAR(r.nominal_rate_hz, 100.0, 1e-6);
  for (Eigen::Index k = 0; k < r.size(); ++k) {
    const double t = r.t_s(k);
    EXPECT_NEAR(r.imu().acc(k, 0), 1.0 + t, 1e-9);
    EXPECT_NEAR(r.imu().gyr(k, 0), 0.1 * t, 1e-9);  // interpolated between its own lines
    EXPECT_NEAR(r.imu().gyr(k, 2), 0.02, 1e-12);
    EXPECT_NEAR(r.imu().mag(k, 0), 20.0 + 2.0 * t, 1e-9);
  }
  // The extra column on the accelerometer's lines.
  ASSERT_EQ(r.extra.size(), 1U);
  EXPECT_NEAR(r.extra[0].values(0), 20.01, 1e-9);
  EXPECT_NEAR(r.extra[0].values(299), 23.0, 1e-9);
  const TimingReport timing = analyse_timing(r);
  ASSERT_EQ(timing.streams.size(), 3U);
  EXPECT_NEAR(timing.streams[2].median_rate_hz, 20.0, 1e-6);
  bool noted = false;
  for (const std::string& note : r.provenance.notes) {
    noted = noted || note.find("each sensor has lines of its own") != std::string::npos;
  }
  EXPECT_TRUE(noted);
}

TEST(MultiRateFile, AGapOfOneSensorIsItsOwnAndIsNotInterpolatedAcross) {
  const test::TempDir dir;
  test::write_text(dir / "events.csv", multi_rate_csv(3.0, 1.0, 2.0));
  Location where;
  const std::string message = test::input_error_message(
      [&] { static_cast<void>(read_recording(dir / "events.csv")); }, &where);
  // mag lines at 0.95 and 2.05 s: a gap of 1.1 s in the magnetometer's stream only.
  EXPECT_NE(message.find("a gap of 1.1 s"), std::string::npos) << message;
  EXPECT_NE(message.find("from 0.950 s to 2.050 s"), std::string::npos) << message;
  EXPECT_EQ(where.column_name, "t_s (mag lines)") << message;
  ASSERT_TRUE(where.line.has_value());

  ReadOptions gaps;
  gaps.allow_gaps = true;
  const Recording r = read_recording(dir / "events.csv", gaps);
  ASSERT_EQ(r.size(), 300);
  for (Eigen::Index k = 0; k < r.size(); ++k) {
    const double t = r.t_s(k);
    EXPECT_NEAR(r.imu().acc(k, 0), 1.0 + t, 1e-9);
    if (t > 0.95 + 1e-9 && t < 2.05 - 1e-9) {
      EXPECT_TRUE(std::isnan(r.imu().mag(k, 0))) << t;
    } else {
      EXPECT_NEAR(r.imu().mag(k, 0), 20.0 + 2.0 * t, 1e-9) << t;
    }
  }
  const TimingReport timing = analyse_timing(r);
  EXPECT_TRUE(timing.streams[0].gaps.empty());
  ASSERT_EQ(timing.streams[2].gaps.size(), 1U);
  EXPECT_NEAR(timing.streams[2].gaps[0].begin_s, 0.95, 1e-9);
}

// What pandas writes for an outer merge of two sensor tables on their time stamps: its index as
// an unnamed first column, and the cells of the sensor without a sample empty.
TEST(MultiRateFile, APandasOuterMergeWithItsIndexColumnIsRead) {
  const test::TempDir dir;
  std::string text =
      ",timestamp_ms,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2,gyr_x_rad_s,gyr_y_rad_s,"
      "gyr_z_rad_s\n";
  for (int k = 0; k < 100; ++k) {
    text += std::to_string(2 * k) + "," + std::to_string(10 * k) + ",0,0,9.81,,,\n";
    text += std::to_string(2 * k + 1) + "," + std::to_string(10 * k + 5) + ",,,,0.1,0,0\n";
  }
  test::write_text(dir / "merged.csv", text);
  const Recording r = read_recording(dir / "merged.csv");
  ASSERT_EQ(r.streams.size(), 2U);
  EXPECT_NEAR(analyse_timing(r).streams[1].median_rate_hz, 100.0, 1e-9);
  ASSERT_EQ(r.size(), 99);  // acc at 10, 20, …, 990 ms: inside the gyroscope's 5–995 ms
  EXPECT_NEAR(r.t_s(0), 0.01, 1e-12);
  EXPECT_NEAR(r.imu().gyr(0, 0), 0.1, 1e-12);
  ASSERT_EQ(r.extra.size(), 1U);
  EXPECT_EQ(r.extra[0].name, "index");
  EXPECT_EQ(r.extra[0].values(0), 2.0);  // the index of the accelerometer's line at 10 ms
}

TEST(MultiRateFile, APartlyFilledSensorIsAnErrorWithItsLine) {
  const test::TempDir dir;
  test::write_text(dir / "events.csv",
                   "t_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2,gyr_x_rad_s,gyr_y_rad_s,gyr_z_rad_s\n"
                   "0.00,0,0,9.81,,,\n0.01,,,,0,0,0\n0.02,0,,9.81,,,\n0.03,,,,0,0,0\n");
  Location where;
  const std::string message = test::input_error_message(
      [&] { static_cast<void>(read_recording(dir / "events.csv")); }, &where);
  EXPECT_NE(message.find("other axes on the line are filled"), std::string::npos) << message;
  EXPECT_EQ(where.line, 4);
  EXPECT_EQ(where.column_name, "acc_y_m_s2");
}

TEST(MultiRateFile, AnEmptyCellOfAFileWithoutTimeStampsIsStillAnError) {
  const test::TempDir dir;
  test::write_text(dir / "plain.csv", "acc_x_m_s2,acc_y_m_s2,acc_z_m_s2\n0,0,9.81\n,,\n0,0,9.81\n");
  ReadOptions o;
  o.rate_hz = 100.0;
  Location where;
  const std::string message = test::input_error_message(
      [&] { static_cast<void>(read_recording(dir / "plain.csv", o)); }, &where);
  EXPECT_NE(message.find("empty value"), std::string::npos) << message;
  EXPECT_NE(message.find("no time column"), std::string::npos) << message;
  EXPECT_EQ(where.line, 3);
}

TEST(MultiRateFile, AnEmptyExtraCellOfAnOrdinaryFileIsStillAnError) {
  const test::TempDir dir;
  test::write_text(dir / "plain.csv",
                   "t_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2,temperature\n0,0,0,9.81,20\n"
                   "0.01,0,0,9.81,\n0.02,0,0,9.81,20\n");
  Location where;
  const std::string message = test::input_error_message(
      [&] { static_cast<void>(read_recording(dir / "plain.csv")); }, &where);
  EXPECT_NE(message.find("empty value"), std::string::npos) << message;
  EXPECT_EQ(where.line, 3);
  EXPECT_EQ(where.column_name, "temperature");
}

}  // namespace
}  // namespace mova::io
