// Streamed outputs of `mova orient` and `mova resample` (apps/mova/output_files.hpp): the rows
// go block by block into a temporary beside the output, and a failure in a late block leaves
// neither an output nor a temporary.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli/cli_support.hpp"
#include "test_support.hpp"

namespace mova {
namespace {

namespace fs = std::filesystem;

using test::mova;
using test::quoted;
using test::slurp;

std::vector<std::string> names_in(const fs::path& folder) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(folder)) {
    names.push_back(entry.path().filename().string());
  }
  return names;
}

TEST(StreamedOutputsCli, ANonFiniteRowInALateBlockLeavesNoOutputAndNoTemporary) {
  const test::TempDir dir;
  const fs::path rec = dir / "rec.csv";
  // 800 s at 100 Hz: more samples than one block (65536) of the command.
  ASSERT_EQ(mova("simulate random-motion --duration 800 --seed 2 -o " + quoted(rec), dir).exit_code,
            0);
  // A gyroscope value no sensor measures at sample 70000 (in the second block) overflows the
  // filter: the quaternion of that row is NaN.
  std::string text = slurp(rec);
  std::size_t line = 0;
  for (int k = 0; k < 70001; ++k) line = text.find('\n', line) + 1;
  std::size_t field = line;
  for (int c = 0; c < 4; ++c) field = text.find(',', field) + 1;  // gyr_x is the 5th column
  text.replace(field, text.find(',', field) - field, "1e300");
  std::ofstream(dir / "bad.csv", std::ios::binary) << text;
  fs::remove(rec);
  fs::remove(dir / "stdout");
  fs::remove(dir / "stderr");

  const fs::path out = dir / "q.csv";
  const auto run = mova("orient " + quoted(dir / "bad.csv") + " -o " + quoted(out) + " --json " +
                            quoted(dir / "q.json"),
                        dir);
  EXPECT_EQ(run.exit_code, 1) << run.err;
  EXPECT_NE(run.err.find("column 'qw' is nan at row 70000"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("Nothing was written"), std::string::npos) << run.err;
  // Only the input and the captured streams: no q.csv, no q.json, no .q.csv.tmp-*.
  std::vector<std::string> names = names_in(dir.path());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"bad.csv", "stderr", "stdout"}));
}

TEST(StreamedOutputsCli, SmoothedAndOnlineRowsAreWrittenInTimeOrder) {
  const test::TempDir dir;
  const fs::path rec = dir / "rec.csv";
  ASSERT_EQ(mova("simulate rotations -o " + quoted(rec), dir).exit_code, 0);
  for (const std::string flag : {"", " --smooth"}) {
    SCOPED_TRACE(flag);
    const fs::path out = dir / "q.csv";
    const auto run = mova("orient " + quoted(rec) + " -o " + quoted(out) + flag, dir);
    ASSERT_EQ(run.exit_code, 0) << run.err;
    std::istringstream lines(slurp(out));
    std::string line;
    std::getline(lines, line);
    EXPECT_EQ(line, "t_s,qw,qx,qy,qz");
    double previous = -1.0;
    int rows = 0;
    while (std::getline(lines, line)) {
      const double t = std::stod(line.substr(0, line.find(',')));
      EXPECT_GT(t, previous);
      previous = t;
      ++rows;
    }
    EXPECT_EQ(rows, 3101);  // every sample of the 31 s at 100 Hz
  }
}

}  // namespace
}  // namespace mova
