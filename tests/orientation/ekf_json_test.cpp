// to_json / ekf_state_from_json of the streaming EKF's state (mova/orientation/ekf_json.hpp):
// an exact round trip, a continuation through the text that is bit for bit the straight run, and
// malformed JSON rejected naming the member.

#include "mova/orientation/ekf_json.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "mova/core/error.hpp"
#include "mova/sim/scenarios.hpp"

namespace mova::orientation {
namespace {

using State = OrientationEkf<double>::State;

void feed(OrientationEkf<double>& ekf, const Recording& rec, Eigen::Index k) {
  const ImuSamples& imu = rec.imu();
  const double dt = k == 0 ? 0.0 : rec.t_s(k) - rec.t_s(k - 1);
  ekf.update(imu.gyr.row(k).transpose(), imu.acc.row(k).transpose(), imu.mag.row(k).transpose(),
             dt);
}

OrientationOptions vector_magnetometer() {
  OrientationOptions o;
  o.magnetometer = MagnetometerUse::kVector;
  return o;
}

// Every member compared with ==: "exact" means the same doubles, not close ones.
void expect_same(const State& a, const State& b) {
  EXPECT_EQ(a.q_ns.coeffs(), b.q_ns.coeffs());
  EXPECT_EQ(a.gyr_bias, b.gyr_bias);
  EXPECT_EQ(a.covariance, b.covariance);
  EXPECT_EQ(a.mag_reference.field_n, b.mag_reference.field_n);
  EXPECT_EQ(a.mag_reference.norm_uT, b.mag_reference.norm_uT);
  EXPECT_EQ(a.mag_reference.dip_rad, b.mag_reference.dip_rad);
  EXPECT_EQ(a.q_is.coeffs(), b.q_is.coeffs());
  EXPECT_EQ(a.acc_lp_z1, b.acc_lp_z1);
  EXPECT_EQ(a.acc_lp_z2, b.acc_lp_z2);
  EXPECT_EQ(a.acc_lp, b.acc_lp);
  EXPECT_EQ(a.lp_dt_s, b.lp_dt_s);
  EXPECT_EQ(a.lp_seed_pending, b.lp_seed_pending);
  EXPECT_EQ(a.lp_b, b.lp_b);
  EXPECT_EQ(a.lp_a, b.lp_a);
  EXPECT_EQ(a.gyr_previous, b.gyr_previous);
  EXPECT_EQ(a.gyr_previous_valid, b.gyr_previous_valid);
  EXPECT_EQ(a.rest_gyr_lp, b.rest_gyr_lp);
  EXPECT_EQ(a.rest_acc_lp, b.rest_acc_lp);
  EXPECT_EQ(a.rest_time_s, b.rest_time_s);
  EXPECT_EQ(a.rest_filters_started, b.rest_filters_started);
  EXPECT_EQ(a.rate2_rad2_s2, b.rate2_rad2_s2);
  EXPECT_EQ(a.mag_undisturbed_s, b.mag_undisturbed_s);
  EXPECT_EQ(a.mag_candidate_norm, b.mag_candidate_norm);
  EXPECT_EQ(a.mag_candidate_dip, b.mag_candidate_dip);
  EXPECT_EQ(a.mag_candidate_s, b.mag_candidate_s);
}

// 90 s of hand motion with a magnetic disturbance over 40–60 s; at the half, every memory of the
// filter (low-pass, rest detector, disturbance timers) holds values that are not round numbers.
TEST(OrientationEkfJson, RoundTripThroughTextIsExactAndContinuesBitForBit) {
  const sim::SimulatedRecording sim = sim::disturbed_hand_motion(3);
  const Recording& rec = sim.recording;
  const Eigen::Index n = rec.size(), half = n / 2;
  const OrientationOptions options = vector_magnetometer();
  OrientationEkf<double> straight(options);
  for (Eigen::Index k = 0; k < half; ++k) feed(straight, rec, k);
  const State checkpoint = straight.state();
  ASSERT_GT(checkpoint.lp_dt_s, 0.0);
  ASSERT_TRUE(checkpoint.rest_filters_started);

  // Through the text a file would hold (nlohmann writes the shortest round-trip digits).
  const std::string text = to_json(checkpoint).dump();
  const State parsed = ekf_state_from_json(nlohmann::json::parse(text));
  expect_same(parsed, checkpoint);
  EXPECT_EQ(nlohmann::json::parse(text)["version"], 1);

  OrientationEkf<double> restored(options);
  restored.set_state(parsed);
  std::size_t mismatches = 0;
  for (Eigen::Index k = half; k < n; ++k) {
    feed(straight, rec, k);
    feed(restored, rec, k);
    mismatches += straight.q_ns().coeffs() == restored.q_ns().coeffs() &&
                          straight.covariance() == restored.covariance() &&
                          straight.gyr_bias() == restored.gyr_bias()
                      ? 0
                      : 1;
  }
  EXPECT_EQ(mismatches, 0u) << "of " << n - half << " samples after the checkpoint";
  expect_same(restored.state(), straight.state());
}

// The message of the InputError that ekf_state_from_json throws for `j`.
std::string error_of(const nlohmann::json& j) {
  try {
    (void)ekf_state_from_json(j, "state.json");
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, "state.json");
    return e.what();
  }
  ADD_FAILURE() << "no InputError for " << j.dump();
  return "";
}

TEST(OrientationEkfJson, MalformedStateNamesTheMember) {
  const nlohmann::json good = to_json(State{});
  EXPECT_NO_THROW((void)ekf_state_from_json(good));

  nlohmann::json missing = good;
  missing.erase("rest_time_s");
  EXPECT_NE(error_of(missing).find("member 'rest_time_s' is missing"), std::string::npos)
      << error_of(missing);

  nlohmann::json short_row = good;
  short_row["covariance"][2] = {1.0, 0.0};
  EXPECT_NE(error_of(short_row).find("'covariance[2]' is not an array of 6 numbers"),
            std::string::npos)
      << error_of(short_row);

  nlohmann::json wrong_type = good;
  wrong_type["mag_reference"]["norm_uT"] = "48";
  EXPECT_NE(error_of(wrong_type).find("'mag_reference.norm_uT' is not a number"), std::string::npos)
      << error_of(wrong_type);

  nlohmann::json not_bool = good;
  not_bool["lp_seed_pending"] = 1;
  EXPECT_NE(error_of(not_bool).find("'lp_seed_pending' is not true or false"), std::string::npos)
      << error_of(not_bool);

  nlohmann::json future = good;
  future["version"] = 2;
  EXPECT_NE(error_of(future).find("'version' is 2"), std::string::npos) << error_of(future);

  EXPECT_NE(error_of(nlohmann::json::array()).find("state is not a JSON object"),
            std::string::npos);
}

}  // namespace
}  // namespace mova::orientation
