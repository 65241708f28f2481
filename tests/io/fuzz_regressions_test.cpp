// Inputs found by the fuzz targets of fuzz/ (scripts/fuzz.sh) that broke a promise of the
// library, each kept here with the fix it led to. The raw finding is also a seed in
// fuzz/corpus/<target>/, so every fuzz run replays it.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "io_test_support.hpp"
#include "mova/core/error.hpp"
#include "mova/io/reader.hpp"
#include "mova/io/writer.hpp"
#include "test_support.hpp"

namespace mova::io {
namespace {

// The extra columns of `a` and `b` are the same: names, and values bit for bit.
void expect_same_extras(const Recording& a, const Recording& b) {
  ASSERT_EQ(a.extra.size(), b.extra.size());
  for (std::size_t i = 0; i < a.extra.size(); ++i) {
    EXPECT_EQ(a.extra[i].name, b.extra[i].name);
    ASSERT_EQ(a.extra[i].values.size(), b.extra[i].values.size());
    for (Eigen::Index k = 0; k < a.extra[i].values.size(); ++k) {
      const double x = a.extra[i].values(k), y = b.extra[i].values(k);
      EXPECT_TRUE(x == y || (std::isnan(x) && std::isnan(y)))
          << a.extra[i].name << " sample " << k << ": " << x << " vs " << y;
    }
  }
}

// fuzz_csv_reader, crash-0b0b8b6c (fuzz/corpus/csv_reader/finding_comma_in_column_name): a
// semicolon-separated file may name a column "acc_x0,1"; read_csv keeps it as an extra column,
// but write_recording_csv refused the name (ConfigError "contains a comma"), so `mova resample`
// and `mova apply-calibration` failed on such a file. The writer now quotes the name.
TEST(FuzzRegressions, ColumnNameWithACommaFromASemicolonFileIsWrittenAndReadBack) {
  test::TempDir dir;
  // The finding as the fuzzer wrote it (after its settings byte 0x62: read_recording, ';',
  // decimal comma): "9,8" and "-0,2" are column names too, the last column is not numeric.
  test::write_text(dir / "finding.csv",
                   "time_s;acc_x0,1;-0,2;9,8;1\n0,01;0,11;-0,18;9,79;an\n0,05;1e-3;+2;9,81;-\x97"
                   "\x91\x99\xff");
  ReadOptions options;
  options.delimiter = ';';
  options.decimal_comma = true;
  const Recording found = read_recording(dir / "finding.csv", options);
  ASSERT_EQ(found.extra.size(), 3U);
  EXPECT_EQ(found.extra[0].name, "acc_x0,1");
  EXPECT_EQ(found.extra[0].values(1), 1e-3);  // "1e-3" on line 3
  write_recording_csv(dir / "written.csv", found);
  expect_same_extras(found, read_csv(dir / "written.csv"));

  // The same with names a spreadsheet writes, and a quote inside a name (written as ""). The
  // header has a comma, so the separator is stated (a decimal comma comes with it).
  test::write_text(dir / "sheet.csv", "t_s;Temp, °C;note \"a\"\n0;21,5;1\n0,01;21,75;2\n");
  ReadOptions semicolon;
  semicolon.delimiter = ';';
  const Recording sheet = read_csv(dir / "sheet.csv", semicolon);
  ASSERT_EQ(sheet.extra.size(), 2U);
  EXPECT_EQ(sheet.extra[0].name, "Temp, °C");
  EXPECT_EQ(sheet.extra[1].name, "note \"a\"");
  write_recording_csv(dir / "sheet_written.csv", sheet);
  EXPECT_EQ(test::read_bytes(dir / "sheet_written.csv"),
            "t_s,\"Temp, °C\",\"note \"\"a\"\"\"\n0,21.5,1\n0.01,21.75,2\n");
  expect_same_extras(sheet, read_csv(dir / "sheet_written.csv"));

  // A line break still cannot be written (read_csv could not read the name back).
  EXPECT_THROW(write_csv_table(dir / "t.csv", {"a\nb"}, Eigen::MatrixXd::Ones(1, 1)), ConfigError);
}

}  // namespace
}  // namespace mova::io
