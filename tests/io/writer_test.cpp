#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <csignal>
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

std::size_t entries_in(const std::filesystem::path& folder) {
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(folder)) ++entries;
  return entries;
}

TEST(Writer, FailureLeavesNothingBehind) {
  // A write that fails half-way, also as root: in a child process, files may not grow beyond
  // 100 bytes (RLIMIT_FSIZE, with SIGXFSZ ignored so that write() fails with EFBIG instead of
  // killing the process).
  test::TempDir dir;
  const auto out = dir / "out.json";
  test::write_text(out, "old content\n");
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    std::signal(SIGXFSZ, SIG_IGN);
    const rlimit limit{100, 100};
    if (::setrlimit(RLIMIT_FSIZE, &limit) != 0) ::_exit(10);
    try {
      write_json(out, nlohmann::json{{"big", std::string(100000, 'x')}});
    } catch (const Error& error) {
      const std::string what = error.what();
      const bool named = what.find(out.string()) != std::string::npos &&
                         what.find("Fix: ") != std::string::npos &&
                         what.find("cannot write the output") != std::string::npos;
      ::_exit(named ? 0 : 11);
    } catch (...) {
      ::_exit(12);
    }
    ::_exit(13);  // no error: the limit did not bite
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  // 0: mova::Error naming the file, the cause and a fix; 10 setrlimit, 11 message, 12 another
  // exception, 13 nothing thrown.
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_EQ(slurp(out), "old content\n");  // untouched
  EXPECT_EQ(entries_in(dir.path()), 1U);   // and no temporary beside it
  // Missing folder: same error, no file.
  EXPECT_THROW(write_csv_table(dir / "absent" / "t.csv", {"a"}, Eigen::MatrixXd::Ones(1, 1)),
               Error);
}

TEST(Writer, ReplacingKeepsTheModeOfTheFile) {
  test::TempDir dir;
  const auto out = dir / "private.csv";
  test::write_text(out, "old\n");
  ASSERT_EQ(::chmod(out.c_str(), 0600), 0);
  write_csv_table(out, {"a"}, Eigen::MatrixXd::Ones(2, 1));
  struct stat info {};
  ASSERT_EQ(::stat(out.c_str(), &info), 0);
  EXPECT_EQ(info.st_mode & 07777, 0600U);  // as before the write, not 0666 minus the umask
  EXPECT_EQ(slurp(out), "a\n1\n1\n");
}

TEST(Writer, LongFileNamesStillGetATemporary) {
  test::TempDir dir;
  // 250 characters: "." + name + ".tmp-<pid>-<n>" would exceed NAME_MAX (255).
  const auto out = dir / (std::string(246, 'n') + ".csv");
  write_csv_table(out, {"a"}, Eigen::MatrixXd::Zero(1, 1));
  EXPECT_EQ(slurp(out), "a\n0\n");
  EXPECT_EQ(entries_in(dir.path()), 1U);
}

TEST(Writer, RecordingCsvRefusesExtraNamesThatWouldNotReadBack) {
  test::TempDir dir;
  Recording r;
  r.t_s = Eigen::Vector2d(0.0, 0.01);
  r.imus.resize(1);
  r.imus[0].gyr = Samples3::Zero(2, 3);
  auto refused = [&](const std::string& name, const std::string& fragment) {
    Recording with = r;
    with.extra.push_back(ExtraColumn{name, Eigen::Vector2d(1.0, 2.0)});
    try {
      write_recording_csv(dir / "r.csv", with);
      ADD_FAILURE() << "'" << name << "' was written";
    } catch (const ConfigError& error) {
      EXPECT_NE(std::string(error.what()).find(fragment), std::string::npos) << error.what();
    }
  };
  refused("gyr_x", "would be read back as a sensor (gyr) column");  // a sensor column of read_csv
  refused("acc_z_g", "would be read back as a sensor (acc) column");
  refused("t", "would be read back as a time column");  // a second time column
  refused("", "empty name");
  refused(" pad", "surrounding blanks");
  refused("T_S", "would be read back as a time column");  // names are matched ignoring case
  Recording twice = r;
  twice.extra.push_back(ExtraColumn{"u", Eigen::Vector2d(1.0, 2.0)});
  twice.extra.push_back(ExtraColumn{"U", Eigen::Vector2d(3.0, 4.0)});
  try {
    write_recording_csv(dir / "r.csv", twice);
    ADD_FAILURE() << "'u' and 'U' were written";
  } catch (const ConfigError& error) {
    EXPECT_NE(std::string(error.what()).find("'U' has the name of another column"),
              std::string::npos)
        << error.what();
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "r.csv"));
  // timestamp_ns beside t_s reads back as an extra column (t_s wins): accepted, and exact.
  Recording stamps = r;
  stamps.extra.push_back(ExtraColumn{"timestamp_ns", Eigen::Vector2d(1e15, 1.00001e15)});
  write_recording_csv(dir / "r.csv", stamps);
  const Recording back = read_csv(dir / "r.csv");
  ASSERT_NE(back.find_extra("timestamp_ns"), nullptr);
  EXPECT_EQ(back.find_extra("timestamp_ns")->values(1), 1.00001e15);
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
  EXPECT_EQ(entries_in(dir.path()), 1U);  // no temporary left beside it
}

}  // namespace
}  // namespace mova::io
