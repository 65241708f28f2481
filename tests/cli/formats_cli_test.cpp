// The command line on the app and dataset layouts of tests/io/data: info and stats accept
// gravity-removed acceleration, the commands that need the specific force refuse it.

#include <gtest/gtest.h>

#include "cli_support.hpp"

namespace mova::test {
namespace {

std::filesystem::path fixtures() {
  return std::filesystem::path(kSourceDir) / "tests" / "io" / "data";
}

// A Sensor Logger folder with Accelerometer.csv (gravity removed) and no way to the specific
// force, beside the gyroscope and magnetometer.
void linear_only_folder(const std::filesystem::path& folder) {
  std::filesystem::create_directories(folder);
  for (const char* name : {"Accelerometer.csv", "Gyroscope.csv", "Magnetometer.csv"}) {
    std::filesystem::copy_file(fixtures() / "sensor_logger" / name, folder / name);
  }
}

TEST(CliFormats, InfoAndStatsReadGravityRemovedAccelerationOthersRefuseIt) {
  const TempDir dir;
  const auto folder = dir / "logger";
  linear_only_folder(folder);

  const CliRun info = mova("info " + quoted(folder) + " --json " + quoted(dir / "info.json"), dir);
  ASSERT_EQ(info.exit_code, 0) << info.err;
  EXPECT_NE(info.out.find("gyroscope"), std::string::npos) << info.out;
  EXPECT_EQ(info.out.find("accelerometer ["), std::string::npos) << info.out;
  const nlohmann::json json = read_json(dir / "info.json");
  EXPECT_EQ(json["extra_columns"][0], "linear_acc_x_m_s2") << json.dump(2);
  EXPECT_NE(json["notes"].dump().find("gravity removed"), std::string::npos);

  const CliRun stats = mova("stats " + quoted(folder), dir);
  ASSERT_EQ(stats.exit_code, 0) << stats.err;
  EXPECT_NE(stats.out.find("gyr:"), std::string::npos) << stats.out;
  EXPECT_EQ(stats.out.find("acc:"), std::string::npos) << stats.out;

  const CliRun orient = mova("orient " + quoted(folder) + " -o " + quoted(dir / "q.csv"), dir);
  EXPECT_EQ(orient.exit_code, 2) << orient.out << orient.err;
  EXPECT_NE(orient.err.find("gravity removed"), std::string::npos) << orient.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "q.csv"));
}

TEST(CliFormats, InfoReadsTheLayoutsWithoutFlags) {
  const TempDir dir;
  for (const char* name : {"euroc", "phyphox_raw_data", "sensor_logger_ios",
                           "coremotion_device_motion.csv", "accel_x_style.csv"}) {
    const CliRun run = mova("info " + quoted(fixtures() / name), dir);
    EXPECT_EQ(run.exit_code, 0) << name << "\n" << run.err;
    EXPECT_NE(run.out.find("accelerometer [m/s^2]"), std::string::npos) << name << "\n" << run.out;
  }
  // An AccX/GyroX log: the gyroscope's unit must be stated, and the message says how.
  const CliRun refused = mova("info " + quoted(fixtures() / "mpu6050_accx.csv"), dir);
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("--gyr-unit"), std::string::npos) << refused.err;
  const CliRun stated =
      mova("info " + quoted(fixtures() / "mpu6050_accx.csv") + " --gyr-unit deg_s", dir);
  EXPECT_EQ(stated.exit_code, 0) << stated.err;
  EXPECT_NE(stated.out.find("gyroscope [rad/s]"), std::string::npos) << stated.out;
}

}  // namespace
}  // namespace mova::test
