// summary_to_json (mova/orientation/estimate_json.hpp): the keys of `mova orient --json`
// (docs/orientation.md), from an estimate on a simulated recording.

#include "mova/orientation/estimate_json.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "mova/sim/scenarios.hpp"

namespace mova::orientation {
namespace {

TEST(OrientationJson, SummaryKeysAndValuesOfTheEstimate) {
  sim::ScenarioOptions so;
  so.seed = 4;
  const sim::SimulatedRecording sim = sim::simulate_scenario("rotations", so);
  OrientationOptions o;
  o.magnetometer = MagnetometerUse::kNone;
  const OrientationResult r = estimate_orientation(sim.recording, o);
  const nlohmann::json j = summary_to_json(r);
  for (const char* key :
       {"samples", "frame", "magnetometer", "smoothed", "init", "share_acc_used", "share_mag_used",
        "share_mag_disturbed", "share_at_rest", "final_gyr_bias_rad_s", "segments", "warnings"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j.size(), 12u);
  EXPECT_EQ(j["samples"].get<Eigen::Index>(), r.q_ns.rows());
  EXPECT_EQ(j["frame"], "enu");
  EXPECT_EQ(j["magnetometer"], to_string(MagnetometerUse::kNone));
  EXPECT_EQ(j["share_mag_used"].get<double>(), 0.0);  // 6D: the magnetometer is never used
  // The rotations scenario rests 10 s of its 31 s first and 2.9 s between turns.
  const double at_rest = j["share_at_rest"].get<double>();
  EXPECT_DOUBLE_EQ(at_rest, static_cast<double>(r.count(kAtRest)) / r.flags.size());
  EXPECT_GT(at_rest, 0.25);
  EXPECT_LT(at_rest, 0.75);
  ASSERT_EQ(j["init"]["q_ns"].size(), 4u);
  EXPECT_DOUBLE_EQ(j["init"]["q_ns"][0].get<double>(), r.init.q_ns(0));
  EXPECT_FALSE(j["init"].contains("mag_norm"));  // no magnetometer reference in 6D
  ASSERT_EQ(j["final_gyr_bias_rad_s"].size(), 3u);
  EXPECT_DOUBLE_EQ(j["final_gyr_bias_rad_s"][2].get<double>(),
                   r.gyr_bias(r.gyr_bias.rows() - 1, 2));
  ASSERT_EQ(j["segments"].size(), 1u);  // no gap
  EXPECT_EQ(j["segments"][0]["rows"].get<Eigen::Index>(), r.q_ns.rows());
  EXPECT_DOUBLE_EQ(j["segments"][0]["t_end_s"].get<double>(), r.t_s(r.t_s.size() - 1));
}

}  // namespace
}  // namespace mova::orientation
