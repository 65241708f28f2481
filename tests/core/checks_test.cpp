#include "mova/core/checks.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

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

}  // namespace
}  // namespace mova
