// The text layer of the readers: line endings, byte-order mark, quoting, separators, number
// syntax and gzip variants. Each expected value is the cell written in the test's own file.
#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <limits>
#include <string>

#include "../../src/io/text_table.hpp"
#include "io_test_support.hpp"
#include "mova/io/reader.hpp"
#include "test_support.hpp"

namespace mova::io {
namespace {

using test::input_error_message;
using test::read_bytes;
using test::TempDir;
using test::write_gz;
using test::write_text;

constexpr const char* kHeader = "t_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2\n";
const std::string kBody = "0,1.5,2,3\n0.01,4,5,6.25\n";

// The two rows of kBody, whatever the container.
void expect_body(const Recording& r) {
  ASSERT_EQ(r.size(), 2);
  EXPECT_EQ(r.t_s(1), 0.01);
  EXPECT_EQ(r.imu().acc(0, 0), 1.5);
  EXPECT_EQ(r.imu().acc(1, 2), 6.25);
}

TEST(TextFormat, CrlfAndByteOrderMark) {
  TempDir dir;
  write_text(dir / "crlf.csv",
             "t_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2\r\n0,1.5,2,3\r\n0.01,4,5,6.25\r\n");
  expect_body(read_csv(dir / "crlf.csv"));
  write_text(dir / "bom.csv", "\xEF\xBB\xBF" + std::string(kHeader) + kBody);
  expect_body(read_csv(dir / "bom.csv"));  // a BOM glued to 't_s' would be "no time column"
}

TEST(TextFormat, CrOnlyLineBreaksAreNamed) {
  TempDir dir;
  write_text(dir / "mac.csv", "t_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2\r0,1.5,2,3\r0.01,4,5,6.25\r");
  mova::Location where;
  const std::string message =
      input_error_message([&] { static_cast<void>(read_csv(dir / "mac.csv")); }, &where);
  EXPECT_NE(message.find("line breaks are CR only"), std::string::npos) << message;
  EXPECT_NE(message.find("LF (or CRLF)"), std::string::npos) << message;
  EXPECT_EQ(where.line, 1);
}

TEST(TextFormat, QuotedFieldsKeepSeparatorsAndEscapedQuotes) {
  TempDir dir;
  // "a,b" is one name; "say ""hi""" is say "hi"; the quoted number "4" is a number.
  write_text(dir / "q.csv",
             "t_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2,\"a,b\",\"say \"\"hi\"\"\"\n"
             "0,1.5,2,3,7,8\n0.01,\"4\",5,6.25,9,10\n");
  const Recording r = read_csv(dir / "q.csv");
  expect_body(r);
  ASSERT_NE(r.find_extra("a,b"), nullptr);
  EXPECT_EQ(r.find_extra("a,b")->values(1), 9.0);
  ASSERT_NE(r.find_extra("say \"hi\""), nullptr);
  EXPECT_EQ(r.find_extra("say \"hi\"")->values(0), 8.0);
}

TEST(TextFormat, StrayQuoteInsideAFieldDoesNotSwallowTheLine) {
  TempDir dir;
  // 5" (inches) in a label column: an ordinary character, the line still has 5 fields.
  write_text(dir / "s.csv",
             "t_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2,label\n0,1.5,2,3,5\" screen\n"
             "0.01,4,5,6.25,x\n");
  const Recording r = read_csv(dir / "s.csv");
  expect_body(r);
  // The label column holds no numbers and is dropped, as any text column.
  EXPECT_TRUE(r.extra.empty());
  // In a numeric column the cell is reported whole, with its column.
  write_text(dir / "n.csv", std::string(kHeader) + "0,1.5,2\"x,3\n0.01,4,5,6.25\n");
  mova::Location where;
  const std::string message =
      input_error_message([&] { static_cast<void>(read_csv(dir / "n.csv")); }, &where);
  EXPECT_NE(message.find("non-numeric value '2\"x'"), std::string::npos) << message;
  EXPECT_EQ(where.column, 3);
}

TEST(TextFormat, TabSeparator) {
  TempDir dir;
  write_text(dir / "t.csv",
             "t_s\tacc_x_m_s2\tacc_y_m_s2\tacc_z_m_s2\n0\t1.5\t2\t3\n0.01\t4\t5\t6.25\n");
  expect_body(read_csv(dir / "t.csv"));
}

TEST(TextFormat, NumberSyntax) {
  TempDir dir;
  write_text(dir / "n.csv",
             std::string(kHeader) + "0,-0,+1.5e2,2.5E-3\n1e-2,1e-400,-1e-400,4.9e-324\n");
  const Recording r = read_csv(dir / "n.csv");
  // -0 keeps its sign; exponents in either case; underflow reads as ±0 (as strtod), the
  // smallest subnormal 4.9e-324 as itself.
  EXPECT_EQ(r.imu().acc(0, 0), 0.0);
  EXPECT_TRUE(std::signbit(r.imu().acc(0, 0)));
  EXPECT_EQ(r.imu().acc(0, 1), 150.0);
  EXPECT_EQ(r.imu().acc(0, 2), 2.5e-3);
  EXPECT_EQ(r.t_s(1), 0.01);
  EXPECT_EQ(r.imu().acc(1, 0), 0.0);
  EXPECT_FALSE(std::signbit(r.imu().acc(1, 0)));
  EXPECT_TRUE(std::signbit(r.imu().acc(1, 1)));
  EXPECT_EQ(r.imu().acc(1, 2), std::numeric_limits<double>::denorm_min());
}

TEST(TextFormat, OverflowAndDoubleSignAreErrors) {
  TempDir dir;
  write_text(dir / "big.csv", std::string(kHeader) + "0,1,2,3\n0.01,1e400,5,6\n");
  mova::Location where;
  std::string message =
      input_error_message([&] { static_cast<void>(read_csv(dir / "big.csv")); }, &where);
  EXPECT_NE(message.find("'1e400' is outside the range of a double"), std::string::npos) << message;
  EXPECT_EQ(where.line, 3);
  EXPECT_EQ(where.column, 2);
  write_text(dir / "sign.csv", std::string(kHeader) + "0,1,2,3\n0.01,+-1,5,6\n");
  message = input_error_message([&] { static_cast<void>(read_csv(dir / "sign.csv")); });
  EXPECT_NE(message.find("non-numeric value '+-1'"), std::string::npos) << message;
}

TEST(TextFormat, ParseFunctions) {
  double value = 0.0;
  bool out_of_range = false;
  EXPECT_TRUE(detail::parse_double("+2", false, value, out_of_range));
  EXPECT_EQ(value, 2.0);
  EXPECT_FALSE(detail::parse_double("++2", false, value, out_of_range));
  EXPECT_FALSE(detail::parse_double("+", false, value, out_of_range));
  EXPECT_FALSE(detail::parse_double("-1e999", false, value, out_of_range));
  EXPECT_TRUE(out_of_range);
  EXPECT_TRUE(detail::parse_double("1,25", true, value, out_of_range));
  EXPECT_EQ(value, 1.25);
  EXPECT_FALSE(detail::parse_double("1,25", false, value, out_of_range));
  EXPECT_FALSE(out_of_range);
  std::int64_t integer = 0;
  EXPECT_TRUE(detail::parse_integer("+9223372036854775807", integer));
  EXPECT_EQ(integer, std::numeric_limits<std::int64_t>::max());
  EXPECT_TRUE(detail::parse_integer("-12.000", integer));
  EXPECT_EQ(integer, -12);
  EXPECT_FALSE(detail::parse_integer("12.5", integer));
  EXPECT_FALSE(detail::parse_integer("+-12", integer));
  EXPECT_FALSE(detail::parse_integer(".0", integer));
}

TEST(TextFormat, GzipIsRecognisedByContent) {
  TempDir dir;
  // gzip data named .csv: read (and said to be csv.gz).
  write_gz(dir / "packed.csv", std::string(kHeader) + kBody);
  const Recording packed = read_recording(dir / "packed.csv");
  expect_body(packed);
  EXPECT_EQ(packed.provenance.format, "csv.gz");
  // Plain text named .csv.gz: a message that says so, not a zlib error.
  write_text(dir / "plain.csv.gz", std::string(kHeader) + kBody);
  std::string message =
      input_error_message([&] { static_cast<void>(read_recording(dir / "plain.csv.gz")); });
  EXPECT_NE(message.find("not gzip data"), std::string::npos) << message;
  EXPECT_NE(message.find("rename it to 'plain.csv'"), std::string::npos) << message;
  // 0 bytes.
  write_text(dir / "empty.csv.gz", "");
  message = input_error_message([&] { static_cast<void>(read_recording(dir / "empty.csv.gz")); });
  EXPECT_NE(message.find("the .gz file is empty"), std::string::npos) << message;
}

TEST(TextFormat, ConcatenatedMembersAndZeroPadding) {
  TempDir dir;
  write_gz(dir / "a.gz", kHeader);
  write_gz(dir / "b.gz", kBody);
  const std::string two = read_bytes(dir / "a.gz") + read_bytes(dir / "b.gz");
  write_text(dir / "cat.csv.gz", two);  // what `cat a.gz b.gz` makes: valid gzip
  expect_body(read_recording(dir / "cat.csv.gz"));
  // Zero bytes after the last member (block padding): gzip -t accepts them, so do we, also
  // when the padding is longer than the 256 KiB read buffer.
  write_text(dir / "pad.csv.gz", two + std::string(300000, '\0'));
  expect_body(read_recording(dir / "pad.csv.gz"));
  // Anything else after the end is damage.
  write_text(dir / "junk.csv.gz", two + std::string(10, '\0') + "junk");
  const std::string message =
      input_error_message([&] { static_cast<void>(read_recording(dir / "junk.csv.gz")); });
  EXPECT_NE(message.find("after the zero padding"), std::string::npos) << message;
}

TEST(TextFormat, ManyBlankLinesUnderAWideHeaderDoNotExhaustMemory) {
  TempDir dir;
  // 2001 columns and 2,000,000 empty lines: reserving one slot per line per column would ask
  // for 2001 × 2e6 × 8 B = 32 GB; the text (~2 MB) can hold at most ~1000 rows of 2001 fields.
  std::string text = "t_s";
  for (int c = 1; c < 2001; ++c) text += ",c" + std::to_string(c);
  text += '\n';
  text.append(2000000, '\n');
  write_text(dir / "wide.csv", text);
  const std::string message =
      input_error_message([&] { static_cast<void>(read_csv(dir / "wide.csv")); });
  EXPECT_NE(message.find("header but no data lines"), std::string::npos) << message;
}

TEST(TextFormat, InterpolationNeverExtrapolates) {
  const Eigen::VectorXd t = Eigen::Vector3d(0.0, 1.0, 2.0);
  const Eigen::MatrixXd values = Eigen::Vector3d(0.0, 10.0, 40.0);
  // Inside: numpy.interp([0.5, 2], [0, 1, 2], [0, 10, 40]) = [5, 40].
  const Eigen::MatrixXd inside = detail::interpolate_rows(t, values, Eigen::Vector2d(0.5, 2.0));
  EXPECT_EQ(inside(0, 0), 5.0);
  EXPECT_EQ(inside(1, 0), 40.0);
  // Before the first or after the last sample: a broken invariant of the caller.
  EXPECT_THROW(static_cast<void>(detail::interpolate_rows(t, values, Eigen::Vector2d(-0.1, 1.0))),
               InternalError);
  EXPECT_THROW(static_cast<void>(detail::interpolate_rows(t, values, Eigen::Vector2d(1.0, 2.1))),
               InternalError);
}

}  // namespace
}  // namespace mova::io
