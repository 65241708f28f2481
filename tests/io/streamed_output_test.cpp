// Streamed outputs of io::FileTransaction (include/mova/io/writer.hpp): written piece by piece
// into a temporary beside the destination, renamed into place by commit(), removed when the
// transaction ends without it; the block-wise CSV helpers give the whole-table text.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "mova/io/writer.hpp"
#include "test_support.hpp"

namespace mova::io {
namespace {

namespace fs = std::filesystem;

std::string read_all(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Everything in `folder` (temporaries start with '.').
std::size_t entries(const fs::path& folder) {
  return static_cast<std::size_t>(std::distance(fs::directory_iterator(folder), {}));
}

TEST(StreamedOutput, CommitRenamesTheTemporaryIntoPlaceWithTheOtherOutputs) {
  const test::TempDir dir;
  const fs::path out = dir / "big.csv";
  const fs::path json = dir / "summary.json";
  std::string expected;
  {
    FileTransaction transaction;
    StreamedOutput& file = transaction.add_streamed(out);
    EXPECT_FALSE(fs::exists(out));
    EXPECT_EQ(entries(dir.path()), 1U);  // the temporary, beside the destination
    EXPECT_EQ(fs::path(file.temporary_path()).parent_path(), dir.path());
    // More than the 1 MB buffer, so that it is written in several pieces.
    for (int i = 0; i < 300000; ++i) {
      const std::string line = std::to_string(i) + ",0.5\n";
      file.write(line);
      expected += line;
    }
    transaction.add(json, "{}\n");
    transaction.commit();
  }
  EXPECT_EQ(read_all(out), expected);
  EXPECT_EQ(read_all(json), "{}\n");
  EXPECT_EQ(entries(dir.path()), 2U);  // no temporary left
}

TEST(StreamedOutput, AFailureBeforeCommitLeavesNoOutputAndNoTemporary) {
  const test::TempDir dir;
  const fs::path out = dir / "q.csv";
  std::ofstream(out) << "old content\n";
  try {
    FileTransaction transaction;
    StreamedOutput& file = transaction.add_streamed(out);
    for (int i = 0; i < 200000; ++i) file.write("1,2,3,4,5\n");
    throw std::runtime_error("a non-finite row late in the file");
  } catch (const std::runtime_error&) {
  }
  EXPECT_EQ(read_all(out), "old content\n");  // the destination is untouched
  EXPECT_EQ(entries(dir.path()), 1U);         // and the temporary is gone
}

TEST(StreamedOutput, BlockWiseTextIsTheWholeTableText) {
  Eigen::MatrixXd table(5, 2);
  table << 0.0, 1.5, 0.01, -2.25e-7, 0.02, 1e300, 0.03, 3.0, 0.04, 0.1;
  std::string blocks = csv_header_text({"t_s", "x"});
  append_csv_rows(blocks, table.topRows(2));
  append_csv_rows(blocks, table.bottomRows(3));
  EXPECT_EQ(blocks, csv_table_text({"t_s", "x"}, table));
  EXPECT_EQ(blocks.substr(0, 5), "t_s,x");

  Recording rec;
  rec.t_s = table.col(0);
  rec.imus.resize(1);
  rec.imus[0].acc = Samples3::Constant(5, 3, 9.81);
  rec.imus[0].gyr = Samples3::Constant(5, 3, 0.125);
  std::string recording = csv_header_text(recording_csv_names(rec));
  append_recording_rows(recording, rec);
  EXPECT_EQ(recording, recording_csv_text(rec));
  EXPECT_NE(recording.find("acc_x_"), std::string::npos);
}

}  // namespace
}  // namespace mova::io
