// control::to_json(FrequencyResponse) (mova/control/frf_json.hpp): the keys of `mova frf --json`
// (docs/balance.md) on an estimate whose answer is known exactly, and on hand-built responses.
#include "mova/control/frf_json.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>

namespace mova::control {
namespace {

TEST(FrfJson, KeysAndValuesOfAnExactEstimate) {
  // One channel, φ = d and T = −2 φ: H = 2 at every excited bin, and the 1 × 1 S_dφ has
  // condition σ_max/σ_min = 1. 400 samples at 100 Hz in segments of 100: 4 segments.
  const double fs = 100.0;
  const Eigen::Index n = 400;
  Eigen::MatrixXd d(n, 1);
  for (Eigen::Index k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) / fs;
    d(k, 0) =
        std::sin(2 * std::numbers::pi * 1.0 * t) + 0.5 * std::cos(2 * std::numbers::pi * 3.0 * t);
  }
  const Eigen::MatrixXd phi = d;
  const Eigen::MatrixXd T = -2.0 * d;
  Eigen::VectorXd f(2);
  f << 1.0, 3.0;
  const FrequencyResponse frf = estimate_frf(d, T, phi, fs, f, 100);
  ASSERT_NEAR(std::abs(frf.H[0](0, 0)), 2.0, 1e-9);  // the estimate is the one expected
  const nlohmann::json j = to_json(frf);
  EXPECT_EQ(j.size(), 3u);
  EXPECT_EQ(j["frequencies"].get<int>(), 2);
  EXPECT_EQ(j["segments"].get<int>(), 4);
  EXPECT_NEAR(j["max_condition"].get<double>(), 1.0, 1e-9);
}

TEST(FrfJson, MaxConditionIsTheLargestAndNullWhenInfiniteOrEmpty) {
  FrequencyResponse frf;
  frf.f_hz = Eigen::Vector3d(0.05, 0.10, 0.15);
  frf.condition = Eigen::Vector3d(1.5, 3.0, 2.0);
  frf.H.assign(3, Eigen::MatrixXcd::Identity(2, 2));
  frf.segments = 7;
  nlohmann::json j = to_json(frf);
  EXPECT_EQ(j["frequencies"].get<int>(), 3);
  EXPECT_EQ(j["segments"].get<int>(), 7);
  EXPECT_DOUBLE_EQ(j["max_condition"].get<double>(), 3.0);

  // A singular S_dφ at one frequency: condition ∞, which JSON cannot hold.
  frf.condition(1) = std::numeric_limits<double>::infinity();
  j = to_json(frf);
  EXPECT_TRUE(j["max_condition"].is_null());

  const nlohmann::json empty = to_json(FrequencyResponse{});
  EXPECT_EQ(empty["frequencies"].get<int>(), 0);
  EXPECT_TRUE(empty["max_condition"].is_null());
}

}  // namespace
}  // namespace mova::control
