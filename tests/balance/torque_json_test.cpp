// balance::to_json(BalanceTorqueResult) (mova/balance/torque_json.hpp): the model keys of
// `mova torque --json` (docs/balance.md) on a hand-built result, so that every value is known.
#include "mova/balance/torque_json.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

namespace mova::balance {
namespace {

TEST(TorqueJson, KeysAndValuesAsTheResultHasThem) {
  BalanceTorqueResult r;
  r.sample_time_s = 0.01;
  r.estimate.windows = 3;
  r.estimate.model_residual_rms = 2.5e-4;
  r.model.F = Eigen::MatrixXd::Identity(4, 4);
  r.model.F(0, 2) = 0.01;  // φ1(t+1) = φ1 + Ts φ̇1: an entry off the diagonal shows the layout
  r.model.G = Eigen::MatrixXd::Zero(4, 2);
  r.model.G(2, 0) = 0.3;
  r.model.G(3, 1) = -0.7;
  const nlohmann::json j = to_json(r);
  for (const char* key : {"sample_time_s", "windows", "model_residual_rms", "F", "G"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j.size(), 5u);
  EXPECT_DOUBLE_EQ(j["sample_time_s"].get<double>(), 0.01);
  EXPECT_EQ(j["windows"].get<int>(), 3);
  EXPECT_DOUBLE_EQ(j["model_residual_rms"].get<double>(), 2.5e-4);
  // Arrays of rows: F is 4 rows of 4, G 4 rows of 2.
  ASSERT_EQ(j["F"].size(), 4u);
  ASSERT_EQ(j["F"][0].size(), 4u);
  EXPECT_DOUBLE_EQ(j["F"][0][2].get<double>(), 0.01);
  EXPECT_DOUBLE_EQ(j["F"][2][0].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(j["F"][3][3].get<double>(), 1.0);
  ASSERT_EQ(j["G"].size(), 4u);
  ASSERT_EQ(j["G"][0].size(), 2u);
  EXPECT_DOUBLE_EQ(j["G"][2][0].get<double>(), 0.3);
  EXPECT_DOUBLE_EQ(j["G"][3][1].get<double>(), -0.7);
  EXPECT_DOUBLE_EQ(j["G"][0][1].get<double>(), 0.0);
}

}  // namespace
}  // namespace mova::balance
