// Paper III's Tables 7.1–7.4 (thesis 7.3.1 and 7.4.1): the simulated balance controllers
// (linear and nonlinear) identified from the IMU-derived states and torque estimates, and the
// position-servo controllers identified from the IMU-derived angle and rate, each model
// validated by free-run simulation (7.6)–(7.9) on a separate data set. Prints our numbers
// beside the thesis'.
//
//   mova_lava_paper3 [--seed N] [--json FILE]

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "mova/balance/servo_states.hpp"
#include "mova/balance/torque.hpp"
#include "mova/sim/balance.hpp"
#include "mova/sim/servo.hpp"
#include "mova/sysid/metrics.hpp"
#include "mova/sysid/model.hpp"

namespace {

using Eigen::Index;
using Eigen::MatrixXd;
using mova::sysid::BasisKind;

constexpr double kNa = std::numeric_limits<double>::quiet_NaN();  // not in the thesis

struct Row {
  int na, nb, m;  // m = 0: no latent part
  double thesis_rmse[2];
  double thesis_fit[2];
  int thesis_nonzero;
};

struct DataSet {
  MatrixXd input;   // what the controller sees, as the IMUs give it
  MatrixXd output;  // the controller output (estimated torques, or the servo's voltage)
  MatrixXd truth;   // the true controller output
};

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

DataSet balance_data(bool nonlinear, std::uint64_t seed) {
  mova::sim::BalanceOptions o;
  o.seed = seed;
  o.controller.nonlinear = nonlinear;
  const mova::sim::BalanceSimulation s = mova::sim::simulate_balance(o);
  const mova::Recording rec = mova::sim::balance_recording(s, o);
  const mova::balance::BalanceTorqueResult r = mova::balance::estimate_balance_torque(rec);
  // N = 8000 as in 7.3.1: the last sample has no successor in (7.14).
  const Index n = rec.size() - 1;
  return {r.states.topRows(n), r.estimate.torque.topRows(n), s.torque_Nm.topRows(n)};
}

DataSet servo_data(bool nonlinear, std::uint64_t seed) {
  mova::sim::ServoOptions o;
  o.seed = seed;
  o.nonlinear = nonlinear;
  const mova::sim::ServoSimulation s = mova::sim::simulate_servo(o);
  const MatrixXd states =
      mova::balance::estimate_servo_states(mova::sim::servo_recording(s), s.phi_rad(0));
  return {states, s.u_V, s.u_V};
}

struct Result {
  Index nz = 0, nonzero = 0;
  Eigen::VectorXd rmse, fit, rmse_truth, fit_truth;
  double seconds = 0;
};

Result evaluate(const DataSet& train, const DataSet& valid, int na, int nb, int m, int lags,
                int init) {
  mova::sysid::IdentificationOptions o;
  o.orders = {na, nb, 0, true};
  o.basis = m > 0 ? BasisKind::kLaplace : BasisKind::kNone;
  o.basis_functions = m > 0 ? m : 3;
  o.latent_lags = lags;
  const auto start = std::chrono::steady_clock::now();
  const mova::sysid::IdentifiedModel model =
      mova::sysid::identify({{.input = train.input, .output = train.output}}, o);
  Result r;
  r.seconds = seconds_since(start);
  r.nz = model.nz();
  r.nonzero = model.nonzero();
  const mova::sysid::ModelResponse sim =
      mova::sysid::simulate(model, valid.input, valid.output, init);
  const Index rows = valid.output.rows() - init;
  const auto fit =
      mova::sysid::fit_metrics(valid.output.bottomRows(rows), sim.output.bottomRows(rows));
  const auto fit_truth =
      mova::sysid::fit_metrics(valid.truth.bottomRows(rows), sim.output.bottomRows(rows));
  r.rmse = fit.rmse;
  r.fit = fit.fit_pct;
  r.rmse_truth = fit_truth.rmse;
  r.fit_truth = fit_truth.fit_pct;
  if (sim.diverged_at >= 0) {  // an unstable model: no numbers to show
    r.rmse.setConstant(kNa);
    r.fit.setConstant(kNa);
  }
  return r;
}

std::string pair(const Eigen::VectorXd& v, int decimals) {
  char text[64];
  if (v.size() == 2)
    std::snprintf(text, sizeof text, "(%.*f %.*f)", decimals, v(0), decimals, v(1));
  else
    std::snprintf(text, sizeof text, "%.*f", decimals, v(0));
  return text;
}

std::string thesis_pair(const double* v, Index outputs, int decimals) {
  if (std::isnan(v[0])) return "-";
  return pair(outputs == 2 ? Eigen::VectorXd(Eigen::Vector2d(v[0], v[1]))
                           : Eigen::VectorXd(Eigen::VectorXd::Constant(1, v[0])),
              decimals);
}

nlohmann::json table(const char* title, const char* unit, const DataSet& train,
                     const DataSet& valid, const std::vector<Row>& rows, int lags, int init,
                     int rmse_decimals) {
  const Index outputs = train.output.cols();
  std::printf("\n%s\n", title);
  std::printf("%3s %3s %5s %6s | %-15s %-13s | %-15s %-13s | %-16s %-13s | %6s\n", "na", "nb", "nz",
              "|Z|0", ("RMSE [" + std::string(unit) + "]").c_str(), "FIT [%]", "thesis RMSE",
              "thesis FIT", "vs true: RMSE", "FIT [%]", "time");
  nlohmann::json out = nlohmann::json::array();
  for (const Row& row : rows) {
    const Result r = evaluate(train, valid, row.na, row.nb, row.m, lags, init);
    std::printf("%3d %3d %5ld %6ld | %-15s %-13s | %-15s %-13s | %-16s %-13s | %5.1fs\n", row.na,
                row.nb, static_cast<long>(r.nz), static_cast<long>(r.nonzero),
                pair(r.rmse, rmse_decimals).c_str(), pair(r.fit, 1).c_str(),
                thesis_pair(row.thesis_rmse, outputs, rmse_decimals).c_str(),
                thesis_pair(row.thesis_fit, outputs, 1).c_str(),
                pair(r.rmse_truth, rmse_decimals).c_str(), pair(r.fit_truth, 1).c_str(), r.seconds);
    std::fflush(stdout);
    const auto list = [](const Eigen::VectorXd& v) {
      return std::vector<double>(v.begin(), v.end());
    };
    out.push_back({{"na", row.na},
                   {"nb", row.nb},
                   {"nz", r.nz},
                   {"nonzero", r.nonzero},
                   {"rmse", list(r.rmse)},
                   {"fit", list(r.fit)},
                   {"rmse_vs_truth", list(r.rmse_truth)},
                   {"fit_vs_truth", list(r.fit_truth)},
                   {"thesis_nonzero", row.thesis_nonzero},
                   {"thesis_rmse", std::vector<double>(row.thesis_rmse, row.thesis_rmse + outputs)},
                   {"thesis_fit", std::vector<double>(row.thesis_fit, row.thesis_fit + outputs)},
                   {"seconds", r.seconds}});
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::uint64_t seed = 1;
  std::string json_path;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--seed" && i + 1 < argc) {
      seed = std::strtoull(argv[++i], nullptr, 10);
    } else if (arg == "--json" && i + 1 < argc) {
      json_path = argv[++i];
    } else {
      std::cerr << "usage: mova_lava_paper3 [--seed N] [--json FILE]\n";
      return 2;
    }
  }
  try {
    const auto start = std::chrono::steady_clock::now();
    std::cerr << "simulating the balance experiments and estimating their torques...\n";
    // Separate estimation and validation sets (7.3.1): different disturbance phases, internal
    // noise and sensor noise.
    const DataSet lin_train = balance_data(false, seed), lin_valid = balance_data(false, seed + 1);
    const DataSet nl_train = balance_data(true, seed + 2), nl_valid = balance_data(true, seed + 3);
    std::cerr << "simulating the servo...\n";
    // One run each, first half for estimation, second for validation (7.4.1).
    const DataSet servo_lin = servo_data(false, seed), servo_nl = servo_data(true, seed);
    const auto halves = [](const DataSet& d) {
      const Index h = d.output.rows() / 2, rest = d.output.rows() - h;
      return std::pair<DataSet, DataSet>{
          {d.input.topRows(h), d.output.topRows(h), d.truth.topRows(h)},
          {d.input.bottomRows(rest), d.output.bottomRows(rest), d.truth.bottomRows(rest)}};
    };
    const auto [sl_train, sl_valid] = halves(servo_lin);
    const auto [sn_train, sn_valid] = halves(servo_nl);
    std::printf("data ready in %.1f s (seed %llu)\n", seconds_since(start),
                static_cast<unsigned long long>(seed));
    std::printf(
        "Validation by free-run simulation (7.6)-(7.9) against the identification data "
        "(the estimated torques; the servo's u is known exactly), and against the true "
        "controller output.\n");

    // Latent part of the balance models: current states only (7.3.1), lags 1: M⁴ per joint.
    const std::vector<Row> balance_linear = {
        {0, 1, 0, {8.7, 6.7}, {94.3, 95.0}, 0},
        {0, 2, 0, {8.6, 6.3}, {94.4, 95.4}, 0},
        {0, 3, 0, {8.6, 5.7}, {94.4, 95.8}, 0},
        {0, 4, 0, {8.5, 5.4}, {94.4, 96.1}, 0},
        {0, 5, 0, {8.5, 5.3}, {94.5, 96.1}, 0},
        {0, 6, 0, {8.5, 5.3}, {94.5, 96.2}, 0},
        {0, 6, 3, {8.4, 5.3}, {94.5, 96.1}, 65},
        // Beyond the thesis: lags that span our controller's 0.1 s delay.
        {0, 12, 0, {kNa, kNa}, {kNa, kNa}, 0}};
    const std::vector<Row> balance_nonlinear = {
        {0, 1, 0, {58.8, 40.4}, {59.8, 67.3}, 0},  {0, 2, 0, {42.1, 28.8}, {71.2, 76.7}, 0},
        {0, 3, 0, {38.4, 25.0}, {73.7, 79.7}, 0},  {0, 4, 0, {37.6, 24.0}, {74.3, 80.6}, 0},
        {0, 5, 0, {37.5, 23.6}, {74.3, 80.9}, 0},  {0, 6, 0, {37.7, 23.5}, {74.2, 81.0}, 0},
        {0, 6, 3, {33.9, 21.7}, {76.8, 82.4}, 76}, {0, 6, 5, {28.5, 19.5}, {80.5, 84.2}, 303},
        {0, 12, 0, {kNa, kNa}, {kNa, kNa}, 0},     {0, 12, 3, {kNa, kNa}, {kNa, kNa}, 0}};
    // Servo: latent lags 2, so (0, 2) is a function of 4 variables and (1, 2) of 5.
    const std::vector<Row> servo_linear = {{0, 1, 0, {0.1940}, {58.6}, 0},
                                           {0, 2, 0, {0.1740}, {62.8}, 0},
                                           {1, 1, 0, {0.0072}, {98.5}, 0},
                                           {1, 2, 0, {0.0067}, {98.6}, 0},
                                           {1, 2, 3, {0.0067}, {98.6}, 0}};
    const std::vector<Row> servo_nonlinear = {
        {0, 1, 0, {0.2362}, {53.9}, 0},  {0, 2, 0, {0.2338}, {54.4}, 0},
        {1, 1, 0, {0.3411}, {33.4}, 0},  {1, 2, 0, {0.3342}, {34.8}, 0},
        {0, 2, 3, {0.1532}, {70.1}, 18}, {0, 2, 5, {0.1523}, {70.3}, 36},
        {1, 2, 3, {0.0626}, {87.8}, 31}, {1, 2, 5, {0.0493}, {90.4}, 89}};

    nlohmann::json out = {{"seed", seed}};
    out["table_7_1"] = table("Table 7.1: linear neuromuscular controller (ankle hip)", "Nm",
                             lin_train, lin_valid, balance_linear, 1, 12, 1);
    out["table_7_2"] = table("Table 7.2: nonlinear neuromuscular controller (ankle hip)", "Nm",
                             nl_train, nl_valid, balance_nonlinear, 1, 12, 1);
    out["table_7_3"] =
        table("Table 7.3: linear servo controller", "V", sl_train, sl_valid, servo_linear, 2, 2, 4);
    out["table_7_4"] = table("Table 7.4: nonlinear servo controller", "V", sn_train, sn_valid,
                             servo_nonlinear, 2, 2, 4);
    std::printf("\ntotal %.1f s\n", seconds_since(start));
    if (!json_path.empty()) {
      std::ofstream(json_path) << out.dump(1) << "\n";
    }
  } catch (const std::exception& e) {
    std::cerr << "mova_lava_paper3: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
