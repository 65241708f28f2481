// io::to_json(TimingReport) (mova/io/timing_json.hpp): the "timing" block of `mova info --json`
// (docs/file-formats.md) on a recording with one hand-placed gap.

#include "mova/io/timing_json.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

namespace mova::io {
namespace {

TEST(TimingJson, GapAndRatesAsTheReportHasThem) {
  Eigen::VectorXd t(8);
  t << 0.0, 0.01, 0.02, 0.03, 0.04, 0.05, 0.15, 0.16;  // a 0.1 s step onto sample 6
  Recording r;
  r.t_s = t;
  r.imus.resize(1);
  r.imus[0].acc = Samples3::Zero(t.size(), 3);
  r.imus[0].acc.col(2).setConstant(9.81);
  const nlohmann::json j = to_json(analyse_timing(r));
  for (const char* key : {"median_dt_s", "min_dt_s", "max_dt_s", "median_rate_hz", "regular",
                          "gaps", "streams", "saturation"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j.size(), 8u);
  EXPECT_NEAR(j["median_dt_s"].get<double>(), 0.01, 1e-12);
  EXPECT_NEAR(j["max_dt_s"].get<double>(), 0.10, 1e-12);
  ASSERT_EQ(j["gaps"].size(), 1u);
  const nlohmann::json& gap = j["gaps"][0];
  EXPECT_EQ(gap["sample"].get<int>(), 6);
  EXPECT_NEAR(gap["t_s"].get<double>(), 0.15, 1e-12);  // the gap's end: sample 6's stamp
  EXPECT_NEAR(gap["t_begin_s"].get<double>(), 0.05, 1e-12);
  EXPECT_NEAR(gap["duration_s"].get<double>(), 0.10, 1e-12);
  EXPECT_TRUE(j["saturation"].empty());
}

}  // namespace
}  // namespace mova::io
