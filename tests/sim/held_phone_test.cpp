// The held-phone simulation (sim/held_phone.hpp): the ground truth the postural tremor tests
// rely on, its options' validation, and the scenario.

#include "mova/sim/held_phone.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "mova/core/error.hpp"
#include "mova/sim/scenarios.hpp"

namespace mova::sim {
namespace {

const ExtraColumn& column(const SimulatedRecording& s, const std::string& name) {
  for (const ExtraColumn& c : s.extra_truth) {
    if (c.name == name) return c;
  }
  throw std::runtime_error("no column " + name);
}

TEST(HeldPhone, TruthIsTheSinusoidAlongItsDirectionAndThePositionHoldsIt) {
  HeldPhoneOptions held;
  held.tremor_amplitude_mm = 2.0;
  held.tremor_frequency_hz = 6.0;
  held.sway_amplitude_m = 0.0;  // no sway: the position is p0 plus the tremor alone
  SimulationOptions so;
  so.sensor = SensorModel::ideal();
  const SimulatedRecording s = simulate_held_phone(held, so);
  ASSERT_EQ(s.recording.size(), 6001);
  Eigen::MatrixXd d(s.recording.size(), 3);
  for (int a = 0; a < 3; ++a) {
    d.col(a) = column(s, std::string("true_tremor_") + "xyz"[a] + "_m").values;
  }
  const Eigen::Vector3d u = held.tremor_direction_n.normalized();
  // Peak 2 mm along u: 100 Hz samples of 6 Hz come within a factor cos(π·6/100) of the peak.
  EXPECT_NEAR(d.rowwise().norm().maxCoeff(), 2e-3, 2e-3 * (1.0 - std::cos(3.14159 * 0.06)));
  EXPECT_LT((d - d * u * u.transpose()).cwiseAbs().maxCoeff(), 1e-15);
  // Without sway the true position moves only by the tremor.
  const Eigen::MatrixXd moved = s.truth.position.rowwise() - s.truth.position.row(0);
  EXPECT_LT((moved - d).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_DOUBLE_EQ(column(s, "true_tremor_amplitude_m").values(17), 2e-3);
  EXPECT_DOUBLE_EQ(column(s, "true_tremor_frequency_hz").values(17), 6.0);
}

TEST(HeldPhone, OptionsAreValidatedAndTheScenarioIsRegistered) {
  HeldPhoneOptions held;
  held.tremor_frequency_hz = 2.0;
  EXPECT_THROW(held.validate(), ConfigError);
  held = {};
  held.tremor_direction_n.setZero();
  EXPECT_THROW(held.validate(), ConfigError);
  ScenarioOptions o;
  o.duration_s = 20.0;
  const SimulatedRecording s = simulate_scenario("held-phone", o);
  EXPECT_NEAR(s.recording.duration_s(), 20.0, 1e-9);
  EXPECT_DOUBLE_EQ(column(s, "true_tremor_amplitude_m").values(0), 1e-3);
}

}  // namespace
}  // namespace mova::sim
