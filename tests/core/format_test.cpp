#include "mova/core/format.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace mova {
namespace {

// Expected texts: the shortest round-trip form (std::to_chars, C++17 [charconv]) and printf's
// %g, worked out by hand.
TEST(FormatNumber, ShortestTextReadsBackAsTheSameDouble) {
  EXPECT_EQ(format_number(1e-7), "1e-07");  // std::to_string gave "0.000000"
  EXPECT_EQ(format_number(0.1), "0.1");     // not 0.10000000000000001
  EXPECT_EQ(format_number(300.0), "300");   // std::to_string gave "300.000000"
  EXPECT_EQ(format_number(-2.5), "-2.5");
  EXPECT_EQ(format_number(8000.000000000001), "8000.000000000001");
  EXPECT_EQ(format_number(1e300), "1e+300");
  EXPECT_EQ(format_number(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(format_number(-std::numeric_limits<double>::infinity()), "-inf");
  EXPECT_EQ(format_number(std::nan("")), "nan");
  EXPECT_EQ(format_number(-std::nan("")), "nan");  // no "-nan"
  for (const double v : {0.1, 1e-7, 1.0 / 3.0, 8000.000000000001, 123456789.123}) {
    EXPECT_EQ(std::stod(format_number(v)), v) << format_number(v);
  }
}

TEST(FormatNumber, SignificantDigitsDropRoundingNoise) {
  EXPECT_EQ(format_number(8000.000000000001, 6), "8000");  // the Gram matrix size in GB
  EXPECT_EQ(format_number(0.1, 6), "0.1");
  EXPECT_EQ(format_number(1e-7, 6), "1e-07");
  EXPECT_EQ(format_number(0.0100000015, 9), "0.0100000015");
  EXPECT_EQ(format_number(0.0100000015, 6), "0.01");
  EXPECT_EQ(format_number(1234567.0, 3), "1.23e+06");
  EXPECT_EQ(format_number(std::nan(""), 6), "nan");
  EXPECT_EQ(format_number(2.0, 0), "2");                     // clamped to 1 digit
  EXPECT_EQ(format_number(0.1, 40), "0.10000000000000001");  // clamped to 17
}

}  // namespace
}  // namespace mova
