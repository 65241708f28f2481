// Core results as JSON (mova/core/statistics_json.hpp): the blocks of `mova stats --json`
// (docs/file-formats.md) with hand-computed values, and the stationary segment's round trip.

#include "mova/core/statistics_json.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "mova/core/error.hpp"

namespace mova {
namespace {

TEST(StatisticsJson, AxisStatisticsKeysAndHandComputedValues) {
  Samples3 x(4, 3);
  x << 1, 0, 2,  //
      2, 0, 2,   //
      3, 0, 2,   //
      4, 4, 2;
  const nlohmann::json j = to_json(axis_statistics(x, 0, 4));
  // By hand: x mean 2.5, unbiased variance (2.25 + 0.25 + 0.25 + 2.25) / 3 = 5/3;
  // y mean 1, variance (1 + 1 + 1 + 9) / 3 = 4; z constant.
  EXPECT_EQ(j["samples"].get<int>(), 4);
  EXPECT_EQ(j["first_sample"].get<int>(), 0);
  EXPECT_EQ(j["end_sample"].get<int>(), 4);
  EXPECT_DOUBLE_EQ(j["mean"][0].get<double>(), 2.5);
  EXPECT_DOUBLE_EQ(j["variance"][0].get<double>(), 5.0 / 3.0);
  EXPECT_DOUBLE_EQ(j["std"][1].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(j["variance"][2].get<double>(), 0.0);
  // The covariance as an array of 3 rows.
  ASSERT_EQ(j["covariance"].size(), 3u);
  ASSERT_EQ(j["covariance"][1].size(), 3u);
  EXPECT_DOUBLE_EQ(j["covariance"][1][1].get<double>(), 4.0);
  EXPECT_EQ(j.size(), 7u);
}

TEST(StatisticsJson, StationarySegmentRoundTripAndBadInput) {
  StationarySegment s;
  s.begin = 10;
  s.end = 250;
  s.begin_s = 0.1;
  s.end_s = 2.49;
  const nlohmann::json j = to_json(s);
  EXPECT_EQ(j, (nlohmann::json{
                   {"begin_sample", 10}, {"end_sample", 250}, {"begin_s", 0.1}, {"end_s", 2.49}}));
  const StationarySegment back =
      stationary_segment_from_json(nlohmann::json::parse(j.dump()), "rest.json");
  EXPECT_EQ(back.begin, 10);
  EXPECT_EQ(back.end, 250);
  EXPECT_EQ(back.begin_s, 0.1);
  EXPECT_EQ(back.end_s, 2.49);
  nlohmann::json reversed = j;
  reversed["end_sample"] = 5;
  try {
    (void)stationary_segment_from_json(reversed, "rest.json");
    FAIL() << "a segment that ends before it begins was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("rest.json"), std::string::npos) << e.what();
  }
  nlohmann::json missing = j;
  missing.erase("begin_s");
  EXPECT_THROW((void)stationary_segment_from_json(missing, "rest.json"), InputError);
  nlohmann::json text = j;
  text["begin_sample"] = "ten";
  EXPECT_THROW((void)stationary_segment_from_json(text, "rest.json"), InputError);
}

TEST(StatisticsJson, AllanFitsThatWereNotFoundAreNull) {
  AllanDeviation a;
  a.tau_s = Eigen::Vector2d(0.01, 0.02);
  a.adev = Eigen::Vector2d(3.0, 2.0);
  a.adev_sigma = Eigen::Vector2d(0.3, 0.2);
  a.noise_density = 0.25;
  a.tau_at_minimum_s = 0.02;
  const nlohmann::json j = to_json(a);
  EXPECT_DOUBLE_EQ(j["noise_density"].get<double>(), 0.25);
  EXPECT_TRUE(j["bias_instability"].is_null());
  EXPECT_TRUE(j["rate_random_walk"].is_null());
  EXPECT_EQ(j["tau_s"], (nlohmann::json{0.01, 0.02}));
  EXPECT_EQ(j["adev"], (nlohmann::json{3.0, 2.0}));
  EXPECT_DOUBLE_EQ(j["tau_at_minimum_s"].get<double>(), 0.02);
}

}  // namespace
}  // namespace mova
