// Identified models: regressors (7.3), training over records, free-run simulation (7.6)–(7.7),
// JSON, and what bad data get. Expected values come from the generating equations.

#include "mova/sysid/model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>

#include "mova/core/error.hpp"
#include "mova/sysid/metrics.hpp"
#include "test_support.hpp"

namespace mova::sysid {
namespace {

using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;

TEST(ArxRegressor, FollowsTheOrderOf73) {
  MatrixXd x(4, 2), y(4, 1);
  x << 1, 10, 2, 20, 3, 30, 4, 40;
  y << -1, -2, -3, -4;
  const ArxOrders orders{2, 2, 1, true};
  EXPECT_EQ(orders.max_lag(), 2);
  ASSERT_EQ(orders.size(2, 1), 7);
  VectorXd phi(7);
  arx_regressor(orders, x, y, 3, phi);
  VectorXd expected(7);
  expected << -3, -2, 3, 30, 2, 20, 1;  // y(t−1), y(t−2), x(t−1), x(t−2), 1
  EXPECT_EQ(phi, expected);
  // The latent variables follow the linear orders, capped by the lags.
  EXPECT_EQ(latent_dimension(orders, 1, 2, 1), 3);
  EXPECT_EQ(latent_dimension(ArxOrders{0, 6, 0, true}, 1, 4, 2), 4);  // Paper III balance: M⁴
  EXPECT_EQ(latent_dimension(ArxOrders{1, 2, 0, true}, 2, 2, 1), 5);  // Paper III servo: M⁵
  VectorXd v(3);
  latent_variables(orders, 1, x, y, 3, v);
  EXPECT_EQ(v, Eigen::Vector3d(-3, 3, 30));
}

// y(t) = 0.5 y(t−1) − 0.2 y(t−2) + 0.8 x1(t−1) + 0.3 x2(t−2) + 0.1, x white: an ARX system.
IdentificationData linear_record(Index n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  IdentificationData d;
  d.input.resize(n, 2);
  d.output = MatrixXd::Zero(n, 1);
  for (Index t = 0; t < n; ++t) d.input.row(t) << noise(rng), noise(rng);
  for (Index t = 2; t < n; ++t)
    d.output(t, 0) = 0.5 * d.output(t - 1, 0) - 0.2 * d.output(t - 2, 0) + 0.8 * d.input(t - 1, 0) +
                     0.3 * d.input(t - 2, 1) + 0.1;
  return d;
}

IdentificationOptions arx(int na, int nb, int nk) {
  IdentificationOptions o;
  o.orders = {na, nb, nk, true};
  o.basis = BasisKind::kNone;
  return o;
}

TEST(Identify, ArxRecoversTheGeneratingCoefficientsFromSeveralRecords) {
  // Two records: the history restarts at the second one, so no regressor spans the seam.
  const IdentifiedModel m = identify({linear_record(400, 1), linear_record(300, 2)}, arx(2, 2, 1));
  VectorXd truth(7);
  truth << 0.5, -0.2, 0.8, 0.0, 0.0, 0.3, 0.1;
  EXPECT_LT((m.theta.row(0).transpose() - truth).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_EQ(m.training_samples, 398 + 298);
  // The same in units a thousand times smaller: the regressors are scaled before LAVA's ridge
  // of P(0) acts (unscaled, this gave 30 % errors).
  IdentificationData small_a = linear_record(400, 1), small_b = linear_record(300, 2);
  for (IdentificationData* d : {&small_a, &small_b}) {
    d->input *= 1e-3;
    d->output *= 1e-3;
  }
  VectorXd small_truth = truth;
  small_truth(6) *= 1e-3;  // the intercept is in the output's unit
  const IdentifiedModel small = identify({small_a, small_b}, arx(2, 2, 1));
  EXPECT_LT((small.theta.row(0).transpose() - small_truth).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_EQ(m.nz(), 0);
  // Its free run reproduces a fresh record of the same system.
  const IdentificationData v = linear_record(500, 3);
  const ModelResponse sim = simulate(m, v.input, v.output, 50);
  EXPECT_LT((sim.output - v.output).cwiseAbs().maxCoeff(), 1e-5);
  EXPECT_EQ(sim.diverged_at, -1);
}

// y(t) = 0.7 y(t−1) + 0.5 u(t−1) − 0.3 tanh(2 y(t−1)) + noise, the test vector's system.
IdentificationData nonlinear_record(Index n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  IdentificationData d;
  d.input.resize(n, 1);
  d.output = MatrixXd::Zero(n, 1);
  for (Index t = 0; t < n; ++t) d.input(t, 0) = 1.5 * noise(rng);
  for (Index t = 1; t < n; ++t)
    d.output(t, 0) = 0.7 * d.output(t - 1, 0) + 0.5 * d.input(t - 1, 0) -
                     0.3 * std::tanh(2 * d.output(t - 1, 0)) + 0.01 * noise(rng);
  return d;
}

TEST(Identify, TheLatentPartCapturesWhatTheLinearModelMisses) {
  const IdentificationData train = nonlinear_record(3000, 4);
  const IdentificationData valid = nonlinear_record(2000, 5);
  IdentificationOptions lava = arx(1, 1, 1);
  lava.basis = BasisKind::kLaplace;
  lava.basis_functions = 6;
  const IdentifiedModel linear = identify({train}, arx(1, 1, 1));
  const IdentifiedModel nonlinear = identify({train}, lava);
  ASSERT_EQ(nonlinear.nz(), 36);
  const auto rmse = [&](const IdentifiedModel& m) {
    const ModelResponse r = simulate(m, valid.input, valid.output, 50);
    return fit_metrics(valid.output.bottomRows(1950), r.output.bottomRows(1950)).rmse(0);
  };
  const double rmse_linear = rmse(linear);
  const double rmse_lava = rmse(nonlinear);
  // Measured: ARX 0.100, LAVA 0.027 with 10 of 36 latent parameters non-zero.
  EXPECT_GT(rmse_linear, 0.08);
  EXPECT_LT(rmse_lava, 0.035);
  EXPECT_GT(nonlinear.nonzero(), 0);
  EXPECT_LT(nonlinear.nonzero(), 36);
  // One step ahead is at least as good as the free run.
  const ModelResponse one_step = predict(nonlinear, valid.input, valid.output, 50);
  EXPECT_LT(fit_metrics(valid.output.bottomRows(1950), one_step.output.bottomRows(1950)).rmse(0),
            rmse_lava * 1.01);
  // The same through the Fourier basis, less well suited (periodic) but still far better.
  lava.basis = BasisKind::kFourier;
  EXPECT_LT(rmse(identify({train}, lava)), 0.5 * rmse_linear);
}

TEST(Identify, JsonRoundTripSimulatesIdentically) {
  IdentificationOptions o = arx(1, 1, 1);
  o.basis = BasisKind::kLaplace;
  o.basis_functions = 4;
  IdentifiedModel m = identify({nonlinear_record(800, 6)}, o);
  m.input_names = {"u"};
  m.output_names = {"y"};
  const nlohmann::json j = to_json(m);
  for (const char* key : {"config", "Theta", "Z", "nz", "nonzero", "basis", "training"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["nz"], 16);
  EXPECT_EQ(j["regressor"], nlohmann::json({"y(t-1)", "u(t-1)", "1"}));
  const IdentifiedModel back = model_from_json(nlohmann::json::parse(j.dump()));
  const IdentificationData v = nonlinear_record(300, 7);
  EXPECT_EQ(simulate(m, v.input, v.output, 50).output,
            simulate(back, v.input, v.output, 50).output);
  EXPECT_EQ(back.input_names, m.input_names);

  nlohmann::json broken = j;
  broken.erase("Theta");
  test::expect_config_error([&] { (void)model_from_json(broken); }, {"Theta"});
  broken = j;
  broken["Z"][0].erase(0);
  test::expect_config_error([&] { (void)model_from_json(broken); }, {"Z", "entries"});
  broken = j;
  broken["config"]["basis"] = "spline";
  test::expect_config_error([&] { (void)model_from_json(broken); }, {"spline"});
}

TEST(Simulate, CountsClampedSamplesAndReportsDivergence) {
  IdentificationOptions o = arx(1, 1, 1);
  o.basis = BasisKind::kLaplace;
  const IdentifiedModel m = identify({nonlinear_record(800, 8)}, o);
  IdentificationData v = nonlinear_record(300, 9);
  v.input *= 3.0;  // beyond the training range
  EXPECT_GT(simulate(m, v.input, v.output, 50).clamped, 0);

  IdentifiedModel unstable = identify({linear_record(300, 1)}, arx(2, 2, 1));
  unstable.theta(0, 0) = 3.0;  // a pole far outside the unit circle
  const IdentificationData w = linear_record(2000, 2);
  const ModelResponse r = simulate(unstable, w.input, w.output, 50);
  ASSERT_GT(r.diverged_at, 50);
  EXPECT_TRUE(std::isnan(r.output(r.diverged_at, 0)));
  EXPECT_TRUE(r.output.topRows(r.diverged_at).allFinite());
}

void expect_input_error(const std::vector<IdentificationData>& data, const IdentificationOptions& o,
                        const char* part) {
  try {
    (void)identify(data, o);
    ADD_FAILURE() << "no InputError; expected one mentioning " << part;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

TEST(Identify, BadDataGetClearErrors) {
  IdentificationData short_record = linear_record(2, 1);
  short_record.source = "short.csv";
  expect_input_error({short_record}, arx(2, 2, 1), "too few for the orders");

  IdentificationData mismatched = linear_record(50, 1);
  mismatched.output.conservativeResize(40, 1);
  expect_input_error({mismatched}, arx(1, 1, 0), "samples but the output");

  IdentificationData with_nan = linear_record(50, 1);
  with_nan.source = "walk.csv";
  with_nan.first_row = 2;
  with_nan.input(17, 1) = std::numeric_limits<double>::quiet_NaN();
  expect_input_error({with_nan}, arx(1, 1, 0), "walk.csv:19");

  IdentificationData constant = linear_record(200, 1);
  constant.input.col(1).setConstant(2.0);  // collinear with the intercept
  constant.input_names = {"x1", "x2"};
  expect_input_error({constant}, arx(1, 1, 0), "input 2 'x2' is constant");

  // A repeated input is a warning: the prediction is still determined.
  IdentificationData repeated = linear_record(200, 1);
  repeated.input.col(1) = repeated.input.col(0);
  const IdentifiedModel collinear = identify({repeated}, arx(1, 1, 0));
  ASSERT_EQ(collinear.warnings.size(), 1u);
  EXPECT_NE(collinear.warnings[0].find("collinear"), std::string::npos);
  // It round-trips through JSON, where a singular matrix' infinite condition number is null.
  const IdentifiedModel back = model_from_json(nlohmann::json::parse(to_json(collinear).dump()));
  EXPECT_EQ(back.theta, collinear.theta);

  test::expect_config_error([] { (void)identify({}, arx(1, 1, 0)); }, {"no training data"});
  IdentificationOptions no_latent = arx(0, 0, 0);
  no_latent.basis = BasisKind::kLaplace;
  test::expect_config_error([&] { (void)identify({linear_record(50, 1)}, no_latent); },
                            {"no variables"});
  const IdentifiedModel m = identify({linear_record(300, 1)}, arx(2, 2, 1));
  const IdentificationData v = linear_record(100, 2);
  test::expect_config_error([&] { (void)simulate(m, v.input, v.output, 1); },
                            {"after 50 samples (sysid::simulate(init))"});
}

}  // namespace
}  // namespace mova::sysid
