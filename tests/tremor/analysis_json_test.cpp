// tremor::to_json (mova/tremor/analysis_json.hpp): the keys of `mova tremor --json` as
// docs/tremor.md lists them, with the values of the analysis they come from (mm = 1e3 × m).

#include "mova/tremor/analysis_json.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "mova/sim/phone_task.hpp"

namespace mova {
namespace {

tremor::TremorAnalysis analyse_simulated_task(bool with_gyr) {
  sim::PhoneTaskOptions task;
  task.seed = 3;
  sim::SimulationOptions so;
  so.seed = 103;
  Recording rec = sim::simulate_phone_task(task, so).sim.recording;
  if (!with_gyr) rec.imus[0].gyr.resize(0, 3);
  tremor::TremorOptions o;
  o.hands = tremor::parse_hands("right,left");
  o.bootstrap.resamples = 50;
  return tremor::analyse_tremor(rec, o);
}

TEST(TremorJson, SeverityKeysCarryTheAnalysisInMillimetres) {
  const tremor::TremorAnalysis a = analyse_simulated_task(true);
  ASSERT_TRUE(a.time_domain);
  ASSERT_TRUE(a.all.has_value());
  const nlohmann::json j = tremor::to_json(a);
  for (const char* key : {"rate_hz",
                          "resampled_hz",
                          "band_hz",
                          "voluntary_filter",
                          "spectral",
                          "time_domain",
                          "cycles",
                          "hands",
                          "postural",
                          "parts",
                          "warnings",
                          "state_radius_mm",
                          "d_mean_mm",
                          "d_std_mm",
                          "d_95_mm",
                          "d_mean_mm_ci",
                          "ci_level",
                          "bootstrap_resamples",
                          "invariant_distribution",
                          "states",
                          "frequency_hz",
                          "amplitude",
                          "cycles_analysed"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  // The front-end's keys are not the library's.
  for (const char* key : {"file", "samples", "notes"}) EXPECT_FALSE(j.contains(key)) << key;
  const tremor::MarkovResult& m = a.all->markov.estimate;
  ASSERT_GT(m.states, 1);
  EXPECT_DOUBLE_EQ(j["d_mean_mm"].get<double>(), 1e3 * m.d_mean_m);
  EXPECT_DOUBLE_EQ(j["d_95_mm"].get<double>(), 1e3 * m.d_95_m);
  EXPECT_DOUBLE_EQ(j["d_mean_mm_ci"][0].get<double>(), 1e3 * a.all->markov.d_mean_m.low);
  EXPECT_EQ(j["states"].get<int>(), m.states);
  ASSERT_EQ(j["invariant_distribution"].size(),
            static_cast<std::size_t>(m.invariant_distribution.size()));
  EXPECT_DOUBLE_EQ(j["invariant_distribution"][0].get<double>(), m.invariant_distribution(0));
  EXPECT_EQ(j["cycles"].size(), a.cycles.size());
  EXPECT_EQ(j["cycles"][0]["hand"], "right");
  EXPECT_EQ(j["cycles"][5]["hand"], "left");
  ASSERT_TRUE(j["hands"].contains("right") && j["hands"].contains("left"));
  EXPECT_DOUBLE_EQ(j["hands"]["left"]["d_mean_mm"].get<double>(),
                   1e3 * a.hands[1].markov.estimate.d_mean_m);
  // Every axis, with its PSD: 6 with a gyroscope.
  for (const char* axis : {"acc_x", "acc_y", "acc_z", "gyr_x", "gyr_y", "gyr_z"}) {
    ASSERT_TRUE(j["spectral"][axis].is_object()) << axis;
  }
  EXPECT_EQ(j["spectral"]["acc_x"]["psd"]["f_hz"].size(),
            static_cast<std::size_t>(a.spectral.axes[0].spectrum.f_hz.size()));
  EXPECT_TRUE(j["postural"].is_null());
  EXPECT_EQ(j["warnings"].size(), a.warnings.size());
}

TEST(TremorJson, WithoutAGyroscopeTheSeverityIsNullAndTheGyroscopeAxesToo) {
  const tremor::TremorAnalysis a = analyse_simulated_task(false);
  ASSERT_FALSE(a.time_domain);
  const nlohmann::json j = tremor::to_json(a);
  const nlohmann::json none = tremor::no_severity_json();
  EXPECT_EQ(none.size(), 10u);
  for (const auto& [key, value] : none.items()) EXPECT_TRUE(j.at(key).is_null()) << key;
  EXPECT_TRUE(j["spectral"]["acc_z"].is_object());
  EXPECT_TRUE(j["spectral"]["gyr_x"].is_null());
  EXPECT_TRUE(j["hands"].empty());
  bool no_gyroscope = false;
  for (const auto& w : j["warnings"]) no_gyroscope = no_gyroscope || w["code"] == "no_gyroscope";
  EXPECT_TRUE(no_gyroscope);
}

TEST(TremorJson, OneRingMeasuresTheRingNotTheTremorSoTheDistancesAreNull) {
  tremor::TremorSummary s;
  s.markov.estimate.states = 1;
  s.markov.estimate.state_radius_m = 5e-4;
  s.markov.estimate.d_mean_m = 5e-4;
  s.markov.available = true;
  s.frequency.mean_hz = std::nan("");  // no frequency estimate
  const nlohmann::json j = tremor::to_json(s);
  EXPECT_DOUBLE_EQ(j["state_radius_mm"].get<double>(), 0.5);
  EXPECT_TRUE(j["d_mean_mm"].is_null());
  EXPECT_TRUE(j["d_mean_mm_ci"].is_null());
  EXPECT_TRUE(j["frequency_hz"]["mean"].is_null());  // JSON has no NaN
}

}  // namespace
}  // namespace mova
