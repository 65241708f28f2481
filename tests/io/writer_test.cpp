#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "io_test_support.hpp"
#include "mova/core/error.hpp"
#include "mova/io/reader.hpp"
#include "mova/io/writer.hpp"
#include "test_support.hpp"

namespace mova::io {
namespace {

std::string slurp(const std::filesystem::path& path) { return test::read_bytes(path); }

TEST(Writer, RoundTripIsBitExact) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal(0.0, 3.0);
  Recording r;
  const Eigen::Index n = 200;
  r.t_s = Eigen::VectorXd::LinSpaced(n, 0.0, static_cast<double>(n - 1)) * 0.0035;
  r.imus.resize(2);
  for (ImuSamples& imu : r.imus) {
    imu.acc = Samples3::NullaryExpr(n, 3, [&] { return normal(rng); });
    imu.gyr = Samples3::NullaryExpr(n, 3, [&] { return normal(rng) * 1e-3; });
  }
  r.imus[1].mag = Samples3::NullaryExpr(n, 3, [&] { return normal(rng) * 40.0; });
  r.imus[1].mag_unit = MagUnit::kArbitrary;
  r.imus[0].acc_unit = AccUnit::kCounts;
  Eigen::VectorXd extra = Eigen::VectorXd::NullaryExpr(n, [&] { return normal(rng); });
  extra(3) = std::nan("");
  r.extra.push_back(ExtraColumn{"opt_qw", extra});

  test::TempDir dir;
  write_recording_csv(dir / "r.csv", r);
  const std::string text = slurp(dir / "r.csv");
  EXPECT_EQ(text.substr(0, text.find('\n')),
            "t_s,acc1_x_counts,acc1_y_counts,acc1_z_counts,gyr1_x_rad_s,gyr1_y_rad_s,gyr1_z_rad_s,"
            "acc2_x_m_s2,acc2_y_m_s2,acc2_z_m_s2,gyr2_x_rad_s,gyr2_y_rad_s,gyr2_z_rad_s,"
            "mag2_x_au,mag2_y_au,mag2_z_au,opt_qw");
  const Recording back = read_csv(dir / "r.csv");
  // Shortest round-trip formatting: every double must come back identical (== not NEAR).
  ASSERT_EQ(back.size(), n);
  EXPECT_TRUE((back.t_s.array() == r.t_s.array()).all());
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_TRUE((back.imu(i).acc.array() == r.imu(i).acc.array()).all());
    EXPECT_TRUE((back.imu(i).gyr.array() == r.imu(i).gyr.array()).all());
  }
  EXPECT_TRUE((back.imu(1).mag.array() == r.imu(1).mag.array()).all());
  EXPECT_EQ(back.imu(0).acc_unit, AccUnit::kCounts);
  EXPECT_EQ(back.imu(1).mag_unit, MagUnit::kArbitrary);
  const ExtraColumn* column = back.find_extra("opt_qw");
  ASSERT_NE(column, nullptr);
  for (Eigen::Index k = 0; k < n; ++k) {
    // NaN where it was written, the identical double everywhere else.
    if (k == 3) {
      EXPECT_TRUE(std::isnan(column->values[k]));
    } else {
      EXPECT_EQ(column->values[k], extra[k]) << k;
    }
  }
}

TEST(Writer, CsvTableAndJson) {
  test::TempDir dir;
  Eigen::MatrixXd table(2, 3);
  table << 0.0, 1.0, 0.1, 0.5, -2.5e-300, 1e300;
  write_csv_table(dir / "q.csv", {"t_s", "qw", "qx"}, table);
  EXPECT_EQ(slurp(dir / "q.csv"), "t_s,qw,qx\n0,1,0.1\n0.5,-2.5e-300,1e+300\n");
  EXPECT_THROW(write_csv_table(dir / "x.csv", {"a"}, table), ConfigError);

  write_json(dir / "r.json", nlohmann::json{{"rate_hz", 285.714}, {"gaps", 0}});
  EXPECT_EQ(nlohmann::json::parse(slurp(dir / "r.json"))["rate_hz"].get<double>(), 285.714);
}

TEST(Writer, FailureLeavesNothingBehind) {
  test::TempDir dir;
  const auto locked = dir / "locked";
  std::filesystem::create_directory(locked);
  std::filesystem::permissions(
      locked, std::filesystem::perms::owner_read | std::filesystem::perms::owner_exec);
  if (::access(locked.c_str(), W_OK) == 0)
    GTEST_SKIP() << "running as root: permissions are not enforced";
  try {
    write_json(locked / "out.json", nlohmann::json{{"a", 1}});
    FAIL() << "expected an error";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find((locked / "out.json").string()), std::string::npos);
    EXPECT_NE(std::string(error.what()).find("Fix: "), std::string::npos);
  }
  std::filesystem::permissions(locked, std::filesystem::perms::owner_all);
  EXPECT_TRUE(std::filesystem::is_empty(locked));
  // Missing folder: same error, no file.
  EXPECT_THROW(write_csv_table(dir / "absent" / "t.csv", {"a"}, Eigen::MatrixXd::Ones(1, 1)),
               Error);
}

TEST(Writer, FailedRenameRemovesTheTemporary) {
  // Works as root too: a file cannot be renamed over a non-empty directory.
  test::TempDir dir;
  std::filesystem::create_directories(dir / "out.csv" / "inside");
  EXPECT_THROW(write_csv_table(dir / "out.csv", {"a"}, Eigen::MatrixXd::Ones(3, 1)), Error);
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir.path()))
    ++entries;
  EXPECT_EQ(entries, 1U);  // only the directory: the temporary was removed
  EXPECT_TRUE(std::filesystem::is_directory(dir / "out.csv" / "inside"));
}

TEST(Writer, ReplacesExistingFileWhole) {
  test::TempDir dir;
  write_csv_table(dir / "t.csv", {"a"}, Eigen::MatrixXd::Ones(1000, 1));
  write_csv_table(dir / "t.csv", {"b"}, Eigen::MatrixXd::Zero(1, 1));
  EXPECT_EQ(slurp(dir / "t.csv"), "b\n0\n");
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir.path()))
    ++entries;
  EXPECT_EQ(entries, 1U);  // no temporary left beside it
}

}  // namespace
}  // namespace mova::io
