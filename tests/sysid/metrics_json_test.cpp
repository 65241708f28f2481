// sysid::to_json(FitMetrics), to_json(ModelResponse, measured) and validation_to_json()
// (mova/sysid/metrics_json.hpp): the "validation" block of `mova identify --json` and the metrics
// of `mova torque --json`, on responses small enough to score by hand.
#include "mova/sysid/metrics_json.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "mova/core/error.hpp"

namespace mova::sysid {
namespace {

TEST(MetricsJson, FitMetricsWithAnUndefinedFitAsNull) {
  FitMetrics fit{Eigen::Vector2d(1.5, 0.25),
                 Eigen::Vector2d(80.0, std::numeric_limits<double>::quiet_NaN())};
  const nlohmann::json j = to_json(fit);
  EXPECT_EQ(j.size(), 2u);
  ASSERT_EQ(j["rmse"].size(), 2u);
  EXPECT_DOUBLE_EQ(j["rmse"][0].get<double>(), 1.5);
  EXPECT_DOUBLE_EQ(j["rmse"][1].get<double>(), 0.25);
  EXPECT_DOUBLE_EQ(j["fit"][0].get<double>(), 80.0);
  EXPECT_TRUE(j["fit"][1].is_null());  // the FIT of a constant output is undefined (7.9)
}

// Measured y = 1, 2, 3, 4; the first 2 rows initialise the response.
Eigen::MatrixXd measured() { return Eigen::Vector4d(1, 2, 3, 4); }

ModelResponse response(const Eigen::Vector4d& output, Eigen::Index clamped) {
  ModelResponse r;
  r.output = output;
  r.init = 2;
  r.clamped = clamped;
  return r;
}

TEST(MetricsJson, ResponseScoredOverTheRowsAfterInit) {
  // Rows 2, 3: truth 3, 4; response 3, 6. Error norm 2, RMSE 2/√2 = √2 (7.8); the truth's
  // spread about its mean 3.5 is √0.5, FIT = 100 (1 − 2/√0.5) = −182.84 % (7.9).
  const nlohmann::json j = to_json(response(Eigen::Vector4d(1, 2, 3, 6), 5), measured());
  for (const char* key : {"samples", "init", "clamped", "diverged_at", "rmse", "fit"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j.size(), 6u);
  EXPECT_EQ(j["samples"].get<int>(), 4);
  EXPECT_EQ(j["init"].get<int>(), 2);
  EXPECT_EQ(j["clamped"].get<int>(), 5);
  EXPECT_TRUE(j["diverged_at"].is_null());
  ASSERT_EQ(j["rmse"].size(), 1u);
  EXPECT_NEAR(j["rmse"][0].get<double>(), std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(j["fit"][0].get<double>(), 100.0 * (1.0 - 2.0 / std::sqrt(0.5)), 1e-9);
}

TEST(MetricsJson, DivergedResponseHasNullMetrics) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  ModelResponse r = response(Eigen::Vector4d(1, 2, 3, nan), 0);
  r.diverged_at = 3;
  const nlohmann::json j = to_json(r, measured());
  EXPECT_EQ(j["diverged_at"].get<int>(), 3);
  EXPECT_TRUE(j["rmse"].is_null());
  EXPECT_TRUE(j["fit"].is_null());
}

TEST(MetricsJson, ValidationAddsTheOneStepPrediction) {
  // Free run 3, 6 as above; one step 3, 4.5: error 0.5, RMSE 0.5/√2, FIT 100 (1 − 0.5/√0.5).
  const nlohmann::json j =
      validation_to_json(response(Eigen::Vector4d(1, 2, 3, 6), 1),
                         response(Eigen::Vector4d(1, 2, 3, 4.5), 2), measured());
  EXPECT_EQ(j.size(), 9u);
  EXPECT_NEAR(j["rmse"][0].get<double>(), std::sqrt(2.0), 1e-12);
  EXPECT_EQ(j["clamped"].get<int>(), 1);
  EXPECT_NEAR(j["one_step_rmse"][0].get<double>(), 0.5 / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(j["one_step_fit"][0].get<double>(), 100.0 * (1.0 - 0.5 / std::sqrt(0.5)), 1e-9);
  EXPECT_EQ(j["one_step_clamped"].get<int>(), 2);
}

TEST(MetricsJson, ResponseOfAnotherSizeIsAnInputError) {
  ModelResponse r;
  r.output = Eigen::Vector3d(1, 2, 3);
  r.init = 1;
  EXPECT_THROW((void)to_json(r, measured()), InputError);
  r.output = Eigen::Vector4d(1, 2, 3, 4);
  r.init = 4;  // no row left to score
  EXPECT_THROW((void)to_json(r, measured()), InputError);
}

}  // namespace
}  // namespace mova::sysid
