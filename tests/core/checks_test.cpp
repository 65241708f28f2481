#include "mova/core/checks.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "mova/core/error.hpp"

namespace mova {
namespace {

TEST(RequireFinite, NamesTheEarliestSampleAndItsAxisOrColumn) {
  Eigen::MatrixXd x = Eigen::MatrixXd::Zero(5, 3);
  x(3, 0) = std::numeric_limits<double>::quiet_NaN();
  x(2, 2) = std::numeric_limits<double>::infinity();  // earlier sample, later column
  EXPECT_NO_THROW(require_finite(Eigen::MatrixXd::Zero(5, 3), "x", "fix"));
  try {
    require_finite(x, "the gyroscope", "drop it", "gyr_", 100);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().sample, 102);
    EXPECT_EQ(e.where().column_name, "gyr_z");
    EXPECT_NE(std::string(e.what()).find("the gyroscope has a non-finite value (inf)"),
              std::string::npos)
        << e.what();
    EXPECT_EQ(e.fix(), "drop it");
  }
  try {
    require_finite(x, "the signals", "fix");  // no axis names: the 1-based column
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().sample, 2);
    EXPECT_EQ(e.where().column, 3);
    EXPECT_TRUE(e.where().column_name.empty());
  }
}

TEST(RequireIncreasing, NamesTheSampleTheLineAndBothStamps) {
  EXPECT_NO_THROW(require_increasing(Eigen::Vector3d(0.0, 1e-9, 2e-9), "t", "fix"));
  // A 50 ns step back at 10 ms: printed with 9 significant digits, 0.00999995 after 0.01.
  const Eigen::Vector4d back(0.0, 0.005, 0.01, 0.00999995);
  const std::vector<std::int64_t> lines{2, 3, 5, 8};  // sample → file line
  try {
    require_increasing(back, "the time column", "sort it", Location{"f.csv", {}, {}, "t_s", {}},
                       lines);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().sample, 3);
    EXPECT_EQ(e.where().line, 8);
    EXPECT_EQ(e.where().file, "f.csv");
    EXPECT_EQ(e.where().column_name, "t_s");
    EXPECT_NE(std::string(e.what()).find(
                  "decreasing time stamp (0.00999995 s after 0.01 s) in the time column"),
              std::string::npos)
        << e.what();
    EXPECT_EQ(e.fix(), "sort it");
  }
  try {
    require_increasing(Eigen::Vector3d(0.0, 0.5, 0.5), "the sample times", "fix");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().sample, 2);
    EXPECT_FALSE(e.where().line.has_value());  // no line mapping given
    EXPECT_NE(std::string(e.what()).find("repeated time stamp (0.5 s after 0.5 s)"),
              std::string::npos)
        << e.what();
  }
  try {
    require_increasing(Eigen::Vector3d(0.0, std::numeric_limits<double>::quiet_NaN(), 1.0), "t",
                       "fix");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().sample, 1);
    EXPECT_NE(std::string(e.what()).find("non-finite time stamp (nan)"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace mova
