#include "mova/core/recording.hpp"

#include <gtest/gtest.h>

#include "mova/core/error.hpp"

namespace mova {
namespace {

TEST(Recording, ImuIndexOutOfRangeIsAnErrorNamingTheFix) {
  Recording rec;
  rec.provenance.source = "walk.csv";
  rec.imus.resize(1);
  EXPECT_NO_THROW(static_cast<void>(rec.imu(0)));
  try {
    static_cast<void>(rec.imu(1));
    FAIL() << "expected mova::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("walk.csv"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("acc2_"), std::string::npos);
  }
}

TEST(Recording, DurationAndExtraColumns) {
  Recording rec;
  rec.t_s = Eigen::VectorXd::LinSpaced(11, 2.0, 3.0);
  rec.extra.push_back({"movement", Eigen::VectorXd::Ones(11)});
  EXPECT_DOUBLE_EQ(rec.duration_s(), 1.0);
  ASSERT_NE(rec.find_extra("movement"), nullptr);
  EXPECT_EQ(rec.find_extra("opt_qw"), nullptr);
}

TEST(InputError, MessageNamesFileLineColumnAndFix) {
  const InputError error("non-numeric value 'abc'",
                         Location{"a.csv", 12, 3, "acc_x_m_s2", std::nullopt},
                         "correct the cell or remove the row");
  EXPECT_STREQ(error.what(),
               "a.csv:12:3 (column 'acc_x_m_s2'): non-numeric value 'abc'. Fix: correct the cell "
               "or remove the row");
}

}  // namespace
}  // namespace mova
