// Provenance::time_from_file: whether a reader took the time stamps from the file or made them
// from a stated rate (cmd_identify relies on it to know if a file had a time column).

#include <gtest/gtest.h>

#include "io_test_support.hpp"
#include "mova/io/reader.hpp"
#include "test_support.hpp"

namespace mova::io {
namespace {

using test::TempDir;
using test::write_gz;
using test::write_text;

constexpr const char* kAccRows = "0,0,9.8\n0,0.5,9.7\n0,0,9.8\n";

TEST(TimeProvenance, TimeColumnIsFromFileEvenWithAStatedRate) {
  TempDir dir;
  write_text(dir / "t.csv", std::string("t_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2\n") +
                                "0.0,0,0,9.8\n0.02,0,0.5,9.7\n0.04,0,0,9.8\n");
  ReadOptions options;
  options.rate_hz = 10.0;  // ignored for the time stamps: the file has them
  const Recording r = read_recording(dir / "t.csv", options);
  EXPECT_TRUE(r.provenance.time_from_file);
  EXPECT_DOUBLE_EQ(r.t_s(2), 0.04);  // the file's cell, not 2 / 10 Hz
}

TEST(TimeProvenance, NoTimeColumnMakesTimeFromTheRate) {
  TempDir dir;
  write_text(dir / "k.csv", std::string("acc_x_m_s2,acc_y_m_s2,acc_z_m_s2\n") + kAccRows);
  write_gz(dir / "k.csv.gz", std::string("acc_x_m_s2,acc_y_m_s2,acc_z_m_s2\n") + kAccRows);
  ReadOptions options;
  options.rate_hz = 25.0;
  for (const char* name : {"k.csv", "k.csv.gz"}) {
    SCOPED_TRACE(name);
    const Recording r = read_recording(dir / name, options);
    EXPECT_FALSE(r.provenance.time_from_file);
    EXPECT_DOUBLE_EQ(r.t_s(2), 2.0 / 25.0);  // t = k / rate
  }
}

TEST(TimeProvenance, PhoneExportsHaveTheirTimeStamps) {
  const Recording r = read_recording(test::io_fixture_dir() / "phyphox_comma");
  EXPECT_EQ(r.provenance.format, "phyphox");
  EXPECT_TRUE(r.provenance.time_from_file);
}

}  // namespace
}  // namespace mova::io
