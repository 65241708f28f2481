// Each malformed input must give a mova::InputError whose message names the file, the line
// (or sample) and a fix.
#include <gtest/gtest.h>

#include <fstream>

#include "io_test_support.hpp"
#include "mova/io/reader.hpp"
#include "test_support.hpp"

namespace mova::io {
namespace {

using test::input_error_message;
using test::TempDir;
using test::write_text;

class BadInput : public ::testing::Test {
 protected:
  // Writes `content` to a file, reads it, and checks the message for the file, `expected`,
  // the location fragment and "Fix:".
  Location expect_error(const std::string& content, const std::string& expected,
                        const std::string& location_fragment, const ReadOptions& options = {},
                        const std::string& name = "bad.csv") {
    const auto path = dir_ / name;
    write_text(path, content);
    Location where;
    const std::string message =
        input_error_message([&] { static_cast<void>(read_recording(path, options)); }, &where);
    EXPECT_NE(message.find(path.string()), std::string::npos) << message;
    EXPECT_NE(message.find(expected), std::string::npos) << message;
    EXPECT_NE(message.find(location_fragment), std::string::npos) << message;
    EXPECT_NE(message.find("Fix: "), std::string::npos) << message;
    return where;
  }
  TempDir dir_;
};

constexpr const char* kHeader = "t_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2\n";

TEST_F(BadInput, MissingAxis) {
  const Location where = expect_error("t_s,gyr_x_rad_s,gyr_z_rad_s\n0,1,2\n0.01,1,2\n",
                                      "column gyr_y is missing (gyr_x, gyr_z present)", ":1");
  EXPECT_EQ(where.line, 1);
}

TEST_F(BadInput, DuplicateColumn) {
  const Location where = expect_error(
      "t_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2,ACC_X_M_S2\n0,1,2,3,4\n", "duplicate column", ":1:5");
  EXPECT_EQ(where.column, 5);
  // The same axis in two units is also a duplicate.
  expect_error("t_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2,acc_x_g\n0,1,2,3,4\n0.1,1,2,3,4\n",
               "duplicate column for acc axis x", "column 'acc_x_g'");
}

TEST_F(BadInput, UnknownUnitSuffix) {
  expect_error("t_s,acc_x_ft_s2,acc_y_ft_s2,acc_z_ft_s2\n0,1,2,3\n", "unknown unit suffix 'ft_s2'",
               "column 'acc_x_ft_s2'");
}

TEST_F(BadInput, NonNumericCell) {
  const Location where =
      expect_error(std::string(kHeader) + "0,1,2,3\n0.01,1,abc,3\n", "non-numeric value 'abc'",
                   ":3:3 (column 'acc_y_m_s2', sample 1)");
  EXPECT_EQ(where.line, 3);
  EXPECT_EQ(where.sample, 1);
}

TEST_F(BadInput, NanAndInfInSensorColumns) {
  expect_error(std::string(kHeader) + "0,1,2,3\n0.01,nan,2,3\n", "non-finite value",
               ":3:2 (column 'acc_x_m_s2', sample 1)");
  expect_error(std::string(kHeader) + "0,1,2,3\n0.01,1,2,inf\n0.02,1,2,3\n", "non-finite value",
               ":3:4");
  expect_error(std::string(kHeader) + "0,1,2,3\nnan,1,2,3\n", "non-finite time stamp", ":3");
}

TEST_F(BadInput, TimeStampMessagesShowNanoseconds) {
  // 50 ns back at 10 ms: with 6 decimals both stamps would print as 0.010000.
  expect_error(std::string(kHeader) + "0,1,2,3\n0.01,1,2,3\n0.00999995,1,2,3\n",
               "decreasing time stamp (0.00999995 s after 0.01 s)", ":4 (column 't_s', sample 2)");
}

TEST_F(BadInput, DecreasingAndRepeatedTimeStamps) {
  expect_error(std::string(kHeader) + "0,1,2,3\n0.02,1,2,3\n0.01,1,2,3\n", "decreasing time stamp",
               ":4 (column 't_s', sample 2)");
  expect_error(std::string(kHeader) + "0,1,2,3\n0.01,1,2,3\n0.01,1,2,3\n", "repeated time stamp",
               ":4 (column 't_s', sample 2)");
}

TEST_F(BadInput, GapLongerThanFivePeriods) {
  std::string content = kHeader;
  for (int k = 0; k < 10; ++k) content += std::to_string(0.01 * k) + ",1,2,3\n";
  content += "0.2,1,2,3\n";  // 0.11 s after 0.09 s: 11 median periods
  expect_error(content, "gap of 0.11", "sample 10", {}, "gap.csv");
  ReadOptions options;
  options.allow_gaps = true;
  EXPECT_EQ(read_recording(dir_ / "gap.csv", options).size(), 11);
}

TEST_F(BadInput, EmptyAndHeaderOnly) {
  expect_error("", "the file is empty", "bad.csv");
  expect_error("\n  \n", "the file is empty", "bad.csv");
  const Location where = expect_error(kHeader, "header but no data lines", ":1");
  EXPECT_EQ(where.line, 1);
}

TEST_F(BadInput, RaggedRows) {
  expect_error(std::string(kHeader) + "0,1,2,3\n0.01,1,2\n",
               "the line has 3 fields, the header has 4", ":3 (sample 1)");
  expect_error(std::string(kHeader) + "0,1,2,3,4\n", "the line has 5 fields, the header has 4",
               ":2 (sample 0)");
}

TEST_F(BadInput, NoTimeColumnAndNoRate) {
  expect_error("acc_x_m_s2,acc_y_m_s2,acc_z_m_s2\n1,2,3\n1,2,3\n", "no time column", ":1");
}

TEST_F(BadInput, TruncatedGzip) {
  const auto full = dir_ / "full.csv.gz";
  std::string content = kHeader;
  for (int k = 0; k < 5000; ++k) content += std::to_string(0.01 * k) + ",1.2345,2.3456,9.81\n";
  test::write_gz(full, content);
  const std::string bytes = test::read_bytes(full);
  const auto cut = dir_ / "cut.csv.gz";
  write_text(cut, bytes.substr(0, bytes.size() / 2));
  const std::string message = input_error_message([&] { static_cast<void>(read_recording(cut)); });
  EXPECT_NE(message.find(cut.string()), std::string::npos) << message;
  EXPECT_NE(message.find("truncated"), std::string::npos) << message;
  EXPECT_NE(message.find("Fix: "), std::string::npos) << message;
  // The intact file reads: the error came from the truncation, not from the format.
  EXPECT_EQ(read_recording(full).size(), 5000);
}

TEST_F(BadInput, MixedNumericExtraColumnAndMissingFile) {
  expect_error(
      std::string("t_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2,temp\n") + "0,1,2,3,20\n0.01,1,2,3,hot\n",
      "non-numeric value 'hot'", ":3:5 (column 'temp', sample 1)");
  const std::string message =
      input_error_message([&] { static_cast<void>(read_recording(dir_ / "absent.csv")); });
  EXPECT_NE(message.find("no such file"), std::string::npos) << message;
}

}  // namespace
}  // namespace mova::io
