// Inputs found by the fuzz target fuzz_model_json (fuzz/model_json.cpp, scripts/fuzz.sh) that
// broke a promise of model_from_json or simulate, each kept with the fix it led to. The raw
// finding is also a seed in fuzz/corpus/model_json/, so every fuzz run replays it.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "mova/core/error.hpp"
#include "mova/sysid/model.hpp"

namespace mova::sysid {
namespace {

// An ARX model y(t) = 0.5 y(t-1) - 0.2 y(t-2) [+ inputs], as mova identify writes it.
nlohmann::json ar_model(int n_inputs, int nb) {
  const nlohmann::json theta_row =
      nb == 0 ? nlohmann::json{0.5, -0.2} : nlohmann::json{0.5, -0.2, 1.0, 1.0, 1.0, 1.0};
  return {{"config",
           {{"na", 2},
            {"nb", nb},
            {"nk", 2},
            {"intercept", false},
            {"basis", "none"},
            {"M", 2},
            {"latent_lags", 1},
            {"domain_scale", 1.3},
            {"sweeps", 3},
            {"initial_covariance", 1e5},
            {"n_inputs", n_inputs},
            {"n_outputs", 1},
            {"inputs", nlohmann::json::array()},
            {"outputs", {"y"}}}},
          {"Theta", {theta_row}},
          {"Z", {nlohmann::json::array()}}};
}

// fuzz_model_json, crash-e3d28e32 (fuzz/corpus/model_json/finding_nb_without_inputs.json):
// n_inputs 0 with nb 4 loaded (Theta had the 2 + 4 * 0 columns that implies), and simulate()
// then took rows of the N x 0 input matrix: UBSan "applying non-zero offset to null pointer" in
// arx_regressor. identify() refuses nb > 0 without inputs; model_from_json now does too.
TEST(ModelFuzzRegressions, InputLagsWithoutInputsAreRefused) {
  nlohmann::json bad = ar_model(0, 4);
  bad["Theta"] = {{0.5, -0.2}};
  try {
    (void)model_from_json(bad);
    FAIL() << "a model with nb 4 and no inputs was loaded";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("nb = 4 and no inputs"), std::string::npos) << e.what();
  }

  // Without input lags a model needs no inputs: an AR model, which simulates as its recursion.
  const IdentifiedModel ar = model_from_json(ar_model(0, 0));
  const Eigen::Index n = 12;
  Eigen::MatrixXd input(n, 0), output(n, 1);
  for (Eigen::Index t = 0; t < n; ++t) output(t, 0) = 1.0 + 0.1 * static_cast<double>(t);
  const ModelResponse r = simulate(ar, input, output, 2);
  EXPECT_EQ(r.diverged_at, -1);
  // Expected: the recursion by hand, from the two measured samples.
  double y1 = output(1, 0), y2 = output(0, 0);
  for (Eigen::Index t = 2; t < n; ++t) {
    const double y = 0.5 * y1 - 0.2 * y2;
    EXPECT_NEAR(r.output(t, 0), y, 1e-14) << "t = " << t;
    y2 = y1;
    y1 = y;
  }
}

}  // namespace
}  // namespace mova::sysid
