// sim::to_json(SimulatedRecording) (mova/sim/simulator_json.hpp): the sensor keys of
// `mova simulate SCENARIO --json` (docs/simulator.md) on a hand-set sensor, and the ideal
// sensor of a real simulation.
#include "mova/sim/simulator_json.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "mova/sim/scenarios.hpp"

namespace mova::sim {
namespace {

TEST(SimulatorJson, KeysAndHandSetValues) {
  SimulatedRecording s;
  s.g_up_n = Eigen::Vector3d(0, 0, 9.81);
  s.m_n = Eigen::Vector3d(0, 20, -45);
  s.acc_noise_std = Eigen::Vector3d(0.03, 0.03, 0.04);
  s.gyr_noise_std = Eigen::Vector3d::Constant(0.001);
  s.mag_noise_std = Eigen::Vector3d::Constant(0.5);
  s.sensor.acc.gain(0, 1) = 0.005;  // misalignment: row 0, column 1
  s.sensor.acc.gain(2, 2) = 1.01;
  s.sensor.gyr.bias = Eigen::Vector3d(0.01, -0.02, 0.03);
  s.sensor.mag.bias = Eigen::Vector3d(5, 0, 0);
  const nlohmann::json j = to_json(s);
  EXPECT_EQ(j.size(), 4u);
  EXPECT_DOUBLE_EQ(j["g_up_n"][2].get<double>(), 9.81);
  EXPECT_DOUBLE_EQ(j["m_n_uT"][1].get<double>(), 20.0);
  EXPECT_DOUBLE_EQ(j["m_n_uT"][2].get<double>(), -45.0);
  EXPECT_DOUBLE_EQ(j["noise_std"]["acc"][2].get<double>(), 0.04);
  EXPECT_DOUBLE_EQ(j["noise_std"]["gyr"][0].get<double>(), 0.001);
  EXPECT_DOUBLE_EQ(j["noise_std"]["mag"][1].get<double>(), 0.5);
  for (const char* sensor : {"acc", "gyr", "mag"}) {
    ASSERT_EQ(j["sensor"][sensor]["gain"].size(), 3u) << sensor;
    ASSERT_EQ(j["sensor"][sensor]["gain"][0].size(), 3u) << sensor;
    ASSERT_EQ(j["sensor"][sensor]["bias"].size(), 3u) << sensor;
  }
  EXPECT_DOUBLE_EQ(j["sensor"]["acc"]["gain"][0][1].get<double>(), 0.005);
  EXPECT_DOUBLE_EQ(j["sensor"]["acc"]["gain"][1][0].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(j["sensor"]["acc"]["gain"][2][2].get<double>(), 1.01);
  EXPECT_DOUBLE_EQ(j["sensor"]["gyr"]["bias"][1].get<double>(), -0.02);
  EXPECT_DOUBLE_EQ(j["sensor"]["mag"]["bias"][0].get<double>(), 5.0);
  EXPECT_DOUBLE_EQ(j["sensor"]["gyr"]["gain"][1][1].get<double>(), 1.0);
}

TEST(SimulatorJson, IdealSensorOfARealScenario) {
  ScenarioOptions o;
  o.ideal_sensor = true;
  const nlohmann::json j = to_json(simulate_scenario("static", o));
  // An ideal sensor: D = I, b = 0, no noise; the ENU field of gravity at rest points up.
  for (const char* sensor : {"acc", "gyr", "mag"}) {
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) {
        EXPECT_DOUBLE_EQ(j["sensor"][sensor]["gain"][r][c].get<double>(), r == c ? 1.0 : 0.0);
      }
      EXPECT_DOUBLE_EQ(j["sensor"][sensor]["bias"][r].get<double>(), 0.0);
      EXPECT_DOUBLE_EQ(j["noise_std"][sensor][r].get<double>(), 0.0);
    }
  }
  EXPECT_DOUBLE_EQ(j["g_up_n"][0].get<double>(), 0.0);
  EXPECT_GT(j["g_up_n"][2].get<double>(), 9.7);
  EXPECT_LT(j["g_up_n"][2].get<double>(), 9.9);
}

}  // namespace
}  // namespace mova::sim
