#include <gtest/gtest.h>

#include <cmath>

#include "io_test_support.hpp"
#include "mova/io/reader.hpp"
#include "test_support.hpp"

namespace mova::io {
namespace {

using test::TempDir;
using test::write_gz;
using test::write_text;

bool has_note(const Recording& recording, const std::string& fragment) {
  for (const auto& note : recording.provenance.notes) {
    if (note.find(fragment) != std::string::npos) return true;
  }
  return false;
}

TEST(CsvReader, ReadsSiColumnsAndExtras) {
  TempDir dir;
  write_text(dir / "r.csv",
             "t_s,gyr_x_rad_s,gyr_y_rad_s,gyr_z_rad_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2,"
             "mag_x_uT,mag_y_uT,mag_z_uT,opt_qw,movement\n"
             "0.0,0.1,0.2,0.3,1,2,9.8,10,20,-40,nan,0\n"
             "0.01,0.4,0.5,0.6,1.5,2.5,9.7,11,21,-41,0.5,1\n"
             "0.02,0.7,0.8,0.9,1.25,2.25,9.6,12,22,-42,1,1\n");
  const Recording r = read_recording(dir / "r.csv");
  ASSERT_EQ(r.size(), 3);
  ASSERT_EQ(r.imus.size(), 1U);
  // Expected values: the cells of the file above, unchanged (SI already).
  EXPECT_DOUBLE_EQ(r.t_s(2), 0.02);
  EXPECT_DOUBLE_EQ(r.imu().gyr(1, 2), 0.6);
  EXPECT_DOUBLE_EQ(r.imu().acc(2, 0), 1.25);
  EXPECT_DOUBLE_EQ(r.imu().mag(0, 2), -40.0);
  EXPECT_NEAR(r.nominal_rate_hz, 100.0, 1e-9);  // 1 / median dt = 1 / 0.01 s
  ASSERT_EQ(r.extra.size(), 2U);
  EXPECT_TRUE(std::isnan(r.find_extra("opt_qw")->values(0)));  // nan kept in extras
  EXPECT_DOUBLE_EQ(r.find_extra("movement")->values(1), 1.0);
  EXPECT_EQ(r.provenance.format, "csv");
}

TEST(CsvReader, ConvertsUnitsAndNotesIt) {
  TempDir dir;
  write_text(dir / "u.csv",
             " \"Time_S\" ,ACC_X_G,acc_y_g,acc_z_g,gyro_x_deg_s,gyro_y_dps,gyro_z_deg_s,"
             "mag_x_nT,mag_y_nT,mag_z_nT\n"
             "0,1,0,-0.5,180,90,-45,50000,0,-1000\n"
             "0.5,0,0,1,0,0,0,0,0,0\n");
  const Recording r = read_recording(dir / "u.csv");
  const ImuSamples& imu = r.imu();
  // Expected: 1 g = 9.80665 m/s² (standard gravity), 180 deg/s = π rad/s, 1000 nT = 1 µT.
  EXPECT_DOUBLE_EQ(imu.acc(0, 0), 9.80665);
  EXPECT_DOUBLE_EQ(imu.acc(0, 2), -0.5 * 9.80665);
  EXPECT_DOUBLE_EQ(imu.gyr(0, 0), M_PI);
  EXPECT_DOUBLE_EQ(imu.gyr(0, 1), M_PI / 2);
  EXPECT_DOUBLE_EQ(imu.gyr(0, 2), -M_PI / 4);
  EXPECT_DOUBLE_EQ(imu.mag(0, 0), 50.0);
  EXPECT_DOUBLE_EQ(imu.mag(0, 2), -1.0);
  EXPECT_TRUE(has_note(r, "9.80665"));
  EXPECT_TRUE(has_note(r, "deg/s"));
  EXPECT_TRUE(has_note(r, "nT"));
}

TEST(CsvReader, GaussAndCountsAndArbitraryUnits) {
  TempDir dir;
  write_text(dir / "c.csv",
             "t,acc_x_counts,acc_y_counts,acc_z_counts,gyr_x_counts,gyr_y_counts,gyr_z_counts,"
             "mag_x_gauss,mag_y_gauss,mag_z_gauss\n"
             "0,33108,33329,36429,32786,32429,32499,0.5,0,-0.25\n"
             "1,33096,33336,36437,32797,32410,32531,0,0,0\n");
  const Recording r = read_csv(dir / "c.csv");
  EXPECT_EQ(r.imu().acc_unit, AccUnit::kCounts);
  EXPECT_EQ(r.imu().gyr_unit, GyrUnit::kCounts);
  EXPECT_DOUBLE_EQ(r.imu().acc(0, 2), 36429.0);  // counts are kept as they are
  EXPECT_DOUBLE_EQ(r.imu().mag(0, 0), 50.0);     // 1 gauss = 100 µT
  EXPECT_DOUBLE_EQ(r.imu().mag(0, 2), -25.0);
  write_text(dir / "a.csv", "t_s,mag_x_au,mag_y_au,mag_z_au\n0,1,2,3\n1,4,5,6\n");
  EXPECT_EQ(read_csv(dir / "a.csv").imu().mag_unit, MagUnit::kArbitrary);
}

TEST(CsvReader, OptionsOverrideUnitsNamesAndRate) {
  TempDir dir;
  write_text(dir / "o.csv", "AccX,AccY,AccZ,temp\n0,0,1,20\n0,0.5,1,21\n0,0,1,22\n");
  ReadOptions options;
  options.rename = {{"accx", "acc_x"}, {"AccY", "acc_y"}, {"ACCZ", "acc_z"}};
  options.acc_unit = "g";
  options.rate_hz = 50.0;
  const Recording r = read_csv(dir / "o.csv", options);
  // t = k / rate; acc in g × 9.80665.
  EXPECT_DOUBLE_EQ(r.t_s(2), 2.0 / 50.0);
  EXPECT_DOUBLE_EQ(r.nominal_rate_hz, 50.0);
  EXPECT_DOUBLE_EQ(r.imu().acc(1, 1), 0.5 * 9.80665);
  EXPECT_DOUBLE_EQ(r.find_extra("temp")->values(2), 22.0);
  EXPECT_TRUE(has_note(r, "stated in the options"));
  EXPECT_TRUE(has_note(r, "t = k / 50 Hz"));

  ReadOptions bad;
  bad.acc_unit = "furlong";
  EXPECT_THROW(bad.validate(), ConfigError);
  bad = {};
  bad.max_gap_periods = 0.5;
  EXPECT_THROW(bad.validate(), ConfigError);
}

TEST(CsvReader, EpochNanosecondsAreExactAndRelative) {
  TempDir dir;
  // 1.7e18 ns exceeds 2^53: a double parse would round the 1 ns steps away.
  write_text(dir / "ns.csv",
             "timestamp_ns,acc_x_mps2,acc_y_mps2,acc_z_mps2\n"
             "1700000000000000000,0,0,9.8\n"
             "1700000000010000001,0,0,9.8\n"
             "1700000000020000002,0,0,9.8\n");
  const Recording r = read_csv(dir / "ns.csv");
  // Exact: the integer difference (…010000001 − …000000000 ns = 10000001 ns) divided by 1e9,
  // the correctly rounded double of 0.010000001 s; a double parse of the stamps would be off by
  // up to 128 ns, and a multiplication by 1e-9 by one ulp.
  EXPECT_EQ(r.t_s(0), 0.0);
  EXPECT_EQ(r.t_s(1), 10000001 / 1e9);
  EXPECT_EQ(r.t_s(2), 20000002 / 1e9);
  EXPECT_TRUE(has_note(r, "1700000000000000000 ns is t = 0"));
  write_text(dir / "ms.csv", "timestamp_ms,acc_x_g,acc_y_g,acc_z_g\n1000.5,0,0,1\n1010.5,0,0,1\n");
  EXPECT_EQ(read_csv(dir / "ms.csv").t_s(1), 10.0 / 1e3);  // (1010.5 − 1000.5) ms / 1e3
}

TEST(CsvReader, EpochIntegersWithPlusSignOrZeroFractionStayExact) {
  TempDir dir;
  // A spreadsheet's "+…" and "….0" are still integers: the column must not fall back to
  // doubles, which cannot hold 1.7e18 to the nanosecond (spacing 256 ns there).
  write_text(dir / "ns.csv",
             "timestamp_ns,acc_x_mps2,acc_y_mps2,acc_z_mps2\n"
             "1700000000000000000,0,0,9.8\n"
             "+1700000000010000001,0,0,9.8\n"
             "1700000000020000002.000,0,0,9.8\n");
  const Recording r = read_csv(dir / "ns.csv");
  EXPECT_EQ(r.t_s(1), 10000001 / 1e9);  // exact integer difference / 1e9
  EXPECT_EQ(r.t_s(2), 20000002 / 1e9);
  EXPECT_TRUE(has_note(r, "1700000000000000000 ns is t = 0"));
}

TEST(CsvReader, EpochDifferenceThatOverflowsIsAnInputError) {
  TempDir dir;
  // 9e18 − (−9e18) = 1.8e19 > 2^63 − 1 ≈ 9.22e18: the subtraction would overflow.
  write_text(dir / "ns.csv",
             "timestamp_ns,acc_x_mps2,acc_y_mps2,acc_z_mps2\n"
             "-9000000000000000000,0,0,9.8\n"
             "9000000000000000000,0,0,9.8\n");
  mova::Location where;
  const std::string message =
      test::input_error_message([&] { static_cast<void>(read_csv(dir / "ns.csv")); }, &where);
  EXPECT_NE(message.find("2^63"), std::string::npos) << message;
  EXPECT_EQ(where.line, 3);
  EXPECT_EQ(where.sample, 1);
}

TEST(CsvReader, TSecondsWinsOverTimestampNs) {
  TempDir dir;
  write_text(dir / "both.csv",
             "t_s,timestamp_ns,acc_x_mps2,acc_y_mps2,acc_z_mps2,sensor_accuracy\n"
             "0.000000,1253968563434968,2.8,2.1,8.6,3\n"
             "0.009924,1253968573358978,2.6,1.8,8.7,3\n");
  const Recording r = read_csv(dir / "both.csv");
  EXPECT_DOUBLE_EQ(r.t_s(1), 0.009924);
  ASSERT_NE(r.find_extra("timestamp_ns"), nullptr);
  EXPECT_DOUBLE_EQ(r.find_extra("timestamp_ns")->values(1), 1253968573358978.0);
  EXPECT_DOUBLE_EQ(r.find_extra("sensor_accuracy")->values(0), 3.0);
}

TEST(CsvReader, TwoImus) {
  TempDir dir;
  write_text(dir / "two.csv",
             "t_s,acc1_x_m_s2,acc1_y_m_s2,acc1_z_m_s2,gyr1_x_rad_s,gyr1_y_rad_s,gyr1_z_rad_s,"
             "acc2_x_g,acc2_y_g,acc2_z_g,gyr2_x_deg_s,gyr2_y_deg_s,gyr2_z_deg_s\n"
             "0,1,2,3,4,5,6,1,0,0,90,0,0\n0.1,1,2,3,4,5,6,0,1,0,0,90,0\n");
  const Recording r = read_csv(dir / "two.csv");
  ASSERT_EQ(r.imus.size(), 2U);
  EXPECT_DOUBLE_EQ(r.imu(0).gyr(0, 2), 6.0);
  EXPECT_DOUBLE_EQ(r.imu(1).acc(1, 1), 9.80665);
  EXPECT_DOUBLE_EQ(r.imu(1).gyr(0, 0), M_PI / 2);
  EXPECT_FALSE(r.imu(1).has_mag());
}

TEST(CsvReader, GzipAndNonNumericColumnDropped) {
  TempDir dir;
  write_gz(dir / "r.csv.gz",
           "t_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2,label\n0,1,2,3,rest\n0.01,4,5,6,walk\n");
  const Recording r = read_recording(dir / "r.csv.gz");
  EXPECT_EQ(r.provenance.format, "csv.gz");
  EXPECT_DOUBLE_EQ(r.imu().acc(1, 2), 6.0);
  EXPECT_TRUE(r.extra.empty());
  EXPECT_TRUE(has_note(r, "'label' dropped"));
}

TEST(CsvReader, TableWithoutSensorsLoadsAsExtras) {
  TempDir dir;
  write_text(dir / "sysid.csv", "sample,u_V,y_V\n0,0.5,0\n1,1.0,0.25\n2,0.0,0.5\n");
  ReadOptions options;
  options.rate_hz = 610.35;
  const Recording r = read_csv(dir / "sysid.csv", options);
  EXPECT_TRUE(r.imus.empty());
  EXPECT_EQ(r.extra.size(), 3U);
  EXPECT_DOUBLE_EQ(r.find_extra("y_V")->values(2), 0.5);
  EXPECT_DOUBLE_EQ(r.t_s(1), 1.0 / 610.35);
}

TEST(CsvReader, SemicolonAndDecimalComma) {
  TempDir dir;
  write_text(dir / "eu.csv",
             "t_s;acc_x_m_s2;acc_y_m_s2;acc_z_m_s2\n0;0,5;1;9,81\n0,01;0,25;1;9,8\n");
  ReadOptions options;
  options.decimal_comma = true;
  const Recording r = read_csv(dir / "eu.csv", options);
  // The cells of the file with ',' read as '.'.
  EXPECT_EQ(r.t_s(1), 0.01);
  EXPECT_EQ(r.imu().acc(0, 2), 9.81);
  // Without the option too: with ';' as the separator a comma can only be a decimal comma.
  const Recording automatic = read_csv(dir / "eu.csv");
  EXPECT_EQ(automatic.imu().acc(1, 0), 0.25);
  EXPECT_EQ(automatic.t_s(1), 0.01);
}

TEST(CsvReader, TabSeparatorWithDecimalPointOrComma) {
  TempDir dir;
  write_text(dir / "tab.csv",
             "t_s\tacc_x_m_s2\tacc_y_m_s2\tacc_z_m_s2\n0\t0.5\t1\t9,81\n0,01\t-2.5e-1\t1\t9.8\n");
  const Recording r = read_csv(dir / "tab.csv");
  // The cells of the file: both decimal marks in one tab-separated file.
  EXPECT_EQ(r.t_s(1), 0.01);
  EXPECT_EQ(r.imu().acc(0, 0), 0.5);
  EXPECT_EQ(r.imu().acc(0, 2), 9.81);
  EXPECT_EQ(r.imu().acc(1, 0), -0.25);
}

}  // namespace
}  // namespace mova::io
