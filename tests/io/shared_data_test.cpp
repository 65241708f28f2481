// Every file of the shared reference data loads as it is (skipped when the data are absent).
#include <gtest/gtest.h>

#include <cmath>

#include "mova/io/reader.hpp"
#include "mova/io/timing.hpp"
#include "test_support.hpp"

namespace mova::io {
namespace {

// The read time per file is bench/io_bench.cpp's figure, not a unit test's (a loaded machine
// would make a time limit flaky).
TEST(SharedData, BroadFilesLoad) {
  MOVA_REQUIRE_DATA("broad");
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(data_dir)) {
    if (entry.path().string().find(".csv.gz") == std::string::npos) continue;
    ++files;
    const Recording r = read_recording(entry.path());
    ASSERT_EQ(r.imus.size(), 1U);
    EXPECT_TRUE(r.imu().has_acc() && r.imu().has_gyr() && r.imu().has_mag());
    // BROAD README: 285.714 Hz, t = k · 0.0035 s; opt_q* and movement as extra columns.
    EXPECT_NEAR(r.nominal_rate_hz, 1.0 / 0.0035, 1e-6) << entry.path();
    EXPECT_EQ(r.extra.size(), 5U);
    ASSERT_NE(r.find_extra("movement"), nullptr);
    // At rest at the start the accelerometer reads ≈ +9.8 m/s² in norm (specific force).
    EXPECT_NEAR(r.imu().acc.row(0).norm(), 9.81, 0.3) << entry.path();
    EXPECT_TRUE(analyse_timing(r).regular);
  }
  EXPECT_EQ(files, 11);
}

TEST(SharedData, BroadFirstLineValues) {
  MOVA_REQUIRE_DATA("broad");
  const Recording r = read_recording(data_dir / "02_undisturbed_slow_rotation_B.csv.gz");
  // The file's second line, as printed by zcat | head.
  EXPECT_EQ(r.size(), 53240);
  EXPECT_DOUBLE_EQ(r.t_s(1), 0.0035);
  EXPECT_DOUBLE_EQ(r.imu().gyr(1, 2), -0.005326744877);
  EXPECT_DOUBLE_EQ(r.imu().acc(0, 2), 9.850261125);
  EXPECT_DOUBLE_EQ(r.imu().mag(0, 2), -42.7047423);
  EXPECT_TRUE(std::isnan(r.find_extra("opt_qw")->values(0)));
}

TEST(SharedData, ImuTkXsensCounts) {
  MOVA_REQUIRE_DATA("calib/imu_tk_xsens");
  const Recording r = read_recording(data_dir / "xsens_acc_gyro.csv");
  // README: 51,175 samples, ~100 Hz, dt 9.0–10.4 ms, no gaps, raw counts.
  EXPECT_EQ(r.size(), 51175);
  EXPECT_EQ(r.imu().acc_unit, AccUnit::kCounts);
  EXPECT_EQ(r.imu().gyr_unit, GyrUnit::kCounts);
  const TimingReport timing = analyse_timing(r);
  EXPECT_NEAR(timing.median_rate_hz, 100.0, 0.5);
  EXPECT_NEAR(timing.min_dt_s, 0.0090, 2e-4);
  EXPECT_NEAR(timing.max_dt_s, 0.0104, 2e-4);
  EXPECT_TRUE(timing.gaps.empty());
  const Recording calibrated = read_recording(data_dir / "xsens_gyro_radps_imutk_calibrated.csv");
  EXPECT_EQ(calibrated.imu().gyr_unit, GyrUnit::kRadPerSecond);
  EXPECT_FALSE(calibrated.imu().has_acc());
  ReadOptions table;
  table.rate_hz = 1.0;  // a table of intervals, not a time series: row index as "time"
  EXPECT_EQ(read_recording(data_dir / "imu_tk_static_intervals.csv", table).extra.size(), 5U);
}

TEST(SharedData, CloudUpdrsIrregularPhoneRecordings) {
  MOVA_REQUIRE_DATA("tremor/cloudupdrs");
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(data_dir)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("cloudupdrs_", 0) != 0) continue;
    ++files;
    const Recording r = read_recording(entry.path());
    EXPECT_FALSE(r.imu().has_gyr());
    ASSERT_NE(r.find_extra("timestamp_ns"), nullptr);
    ASSERT_NE(r.find_extra("sensor_accuracy"), nullptr);
    const TimingReport timing = analyse_timing(r);
    // README: irregular, dt 3–19 ms, median 100 Hz.
    EXPECT_FALSE(timing.regular) << name;
    EXPECT_NEAR(timing.median_rate_hz, 100.0, 1.0) << name;
    EXPECT_GT(timing.min_dt_s, 0.0029);
    EXPECT_LT(timing.max_dt_s, 0.0190);
    EXPECT_DOUBLE_EQ(default_resample_rate_hz(r), 100.0);
  }
  EXPECT_EQ(files, 12);
  ReadOptions table;
  table.rate_hz = 1.0;
  const Recording labels = read_recording(data_dir / "labels.csv", table);
  ASSERT_NE(labels.find_extra("updrs_score"), nullptr);
  EXPECT_DOUBLE_EQ(labels.find_extra("updrs_score")->values(2), 3.0);  // leg agility, left leg
  EXPECT_EQ(labels.find_extra("file"), nullptr);                       // text column dropped
}

TEST(SharedData, SysidTablesLoadAsExtraColumns) {
  MOVA_REQUIRE_DATA("sysid");
  const Recording tanks = read_recording(data_dir / "cascaded_tanks.csv");
  EXPECT_EQ(tanks.size(), 1024);
  EXPECT_NEAR(tanks.nominal_rate_hz, 0.25, 1e-12);  // README: Ts = 4 s
  EXPECT_TRUE(tanks.imus.empty());
  EXPECT_NE(tanks.find_extra("y_val_V"), nullptr);
  ReadOptions silverbox;
  silverbox.rate_hz = 1e7 / 16384.0;  // README: fs = 1e7 / 2^14
  const Recording sb = read_recording(data_dir / "silverbox_SNLS80mV.csv", silverbox);
  EXPECT_EQ(sb.size(), 131072);
  EXPECT_NE(sb.find_extra("u_V"), nullptr);
  const Recording lava = read_recording(data_dir / "lava_testvector_siso.csv");
  EXPECT_EQ(lava.size(), 300);
  EXPECT_DOUBLE_EQ(lava.find_extra("u")->values(0), 0.5048825908847379);
}

}  // namespace
}  // namespace mova::io
