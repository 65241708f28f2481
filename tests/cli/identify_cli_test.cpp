// End-to-end tests of mova identify and mova simulate-model: small tables of known systems
// written to a temporary folder, run through the built binary.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "cli/cli_support.hpp"
#include "mova/io/reader.hpp"
#include "test_support.hpp"

namespace mova {
namespace {

namespace fs = std::filesystem;
using Eigen::Index;
using Eigen::VectorXd;

using test::CliRun;
using test::mova;
using test::quoted;
using test::read_json;
using test::slurp;

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// Uniform in [-1, 1) from the generator's raw output (the same numbers on every platform,
// unlike std::uniform_real_distribution).
VectorXd noise(Index n, std::uint64_t seed) {
  std::mt19937_64 gen(seed);
  VectorXd u(n);
  for (Index k = 0; k < n; ++k) {
    u(k) = 2.0 * static_cast<double>(gen() >> 11) * 0x1.0p-53 - 1.0;
  }
  return u;
}

// y(t) = 0.6 y(t−1) − 0.2 y(t−2) + 0.5 u(t−1) + 0.25 u(t−2) + 0.1: an ARX system with
// (na, nb, nk) = (2, 2, 1) and an intercept; y = 0 before the record.
VectorXd linear_system(const VectorXd& u) {
  VectorXd y = VectorXd::Zero(u.size());
  for (Index t = 2; t < u.size(); ++t) {
    y(t) = 0.6 * y(t - 1) - 0.2 * y(t - 2) + 0.5 * u(t - 1) + 0.25 * u(t - 2) + 0.1;
  }
  return y;
}

// y(t) = 0.7 y(t−1) + 0.5 u(t−1) − 0.3 tanh(2 y(t−1)): slope 0.1 in y near 0, 0.7 far from it.
VectorXd nonlinear_system(const VectorXd& u) {
  VectorXd y = VectorXd::Zero(u.size());
  for (Index t = 1; t < u.size(); ++t) {
    y(t) = 0.7 * y(t - 1) + 0.5 * u(t - 1) - 0.3 * std::tanh(2.0 * y(t - 1));
  }
  return y;
}

// A table "u,y" (no time column) with every value written to round-trip; rows in
// `nan_rows` get "nan" for y.
void write_table(const fs::path& path, const VectorXd& u, const VectorXd& y,
                 const std::vector<Index>& nan_rows = {}, bool with_time = false) {
  std::ostringstream out;
  out << (with_time ? "t_s,u,y\n" : "u,y\n");
  char buffer[64];
  for (Index k = 0; k < u.size(); ++k) {
    if (with_time) out << k * 0.01 << ",";
    std::snprintf(buffer, sizeof buffer, "%.17g,", u(k));
    out << buffer;
    if (std::find(nan_rows.begin(), nan_rows.end(), k) != nan_rows.end()) {
      out << "nan\n";
    } else {
      std::snprintf(buffer, sizeof buffer, "%.17g\n", y(k));
      out << buffer;
    }
  }
  std::ofstream(path, std::ios::binary) << out.str();
}

// The linear system's training (2000 samples, seed 1) and validation (1000, seed 2) tables.
void write_linear(const test::TempDir& dir) {
  const VectorXd u = noise(2000, 1), v = noise(1000, 2);
  write_table(dir / "train.csv", u, linear_system(u));
  write_table(dir / "val.csv", v, linear_system(v));
}

void write_nonlinear(const test::TempDir& dir) {
  const VectorXd u = noise(3000, 3), v = noise(1000, 4);
  write_table(dir / "train.csv", u, nonlinear_system(u));
  write_table(dir / "val.csv", v, nonlinear_system(v));
}

std::string identify_args(const test::TempDir& dir, const std::string& structure) {
  return "identify --train " + quoted(dir / "train.csv") + " --validate " +
         quoted(dir / "val.csv") + " --input u --output y " + structure + " --json " +
         quoted(dir / "model.json");
}

constexpr const char* kArx = "--na 2 --nb 2 --nk 1 --basis none";
constexpr const char* kNonlinear = "--na 1 --nb 1 --nk 1";

void expect_linear_theta(const nlohmann::json& model) {
  const double expected[] = {0.6, -0.2, 0.5, 0.25, 0.1};
  ASSERT_EQ(model["Theta"].size(), 1u);
  ASSERT_EQ(model["Theta"][0].size(), 5u);
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(model["Theta"][0][i].get<double>(), expected[i], 1e-6) << i;
  }
}

TEST(IdentifyCli, ArxRecoversTheGeneratingCoefficients) {
  const test::TempDir dir;
  write_linear(dir);
  const CliRun run = mova(identify_args(dir, kArx) + " -o " + quoted(dir / "sim.csv"), dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json m = read_json(dir / "model.json");
  // Noise-free data: least squares from P(0) = 1e5 I is off by about |θ| / (1e5 · λmin(Σφφᵀ)),
  // far below 1e-6 with 1998 samples of a white input.
  expect_linear_theta(m);
  EXPECT_EQ(m["regressor"], nlohmann::json::array({"y(t-1)", "y(t-2)", "u(t-1)", "u(t-2)", "1"}));
  EXPECT_EQ(m["nz"], 0);
  EXPECT_EQ(m["training"]["samples"], 2000 - 2);
  // The exact model simulates the validation data exactly (up to rounding).
  const auto& v = m["validation"];
  EXPECT_EQ(v["samples"], 1000);
  EXPECT_EQ(v["init"], 50);
  EXPECT_LT(v["rmse"][0].get<double>(), 1e-6);
  EXPECT_GT(v["fit"][0].get<double>(), 99.9999);
  EXPECT_LT(v["one_step_rmse"][0].get<double>(), 1e-6);
  EXPECT_TRUE(contains(run.out, "FIT")) << run.out;

  // -o: the validation rows with y_sim and y_pred.
  io::ReadOptions ro;
  ro.rate_hz = 1.0;
  const Recording sim = io::read_recording(dir / "sim.csv", ro);
  ASSERT_EQ(sim.size(), 1000);
  ASSERT_NE(sim.find_extra("y_sim"), nullptr);
  ASSERT_NE(sim.find_extra("y_pred"), nullptr);
  const VectorXd& y = sim.find_extra("y")->values;
  const VectorXd& y_sim = sim.find_extra("y_sim")->values;
  EXPECT_EQ(y_sim.head(50), y.head(50));  // the initial samples are the measured ones
  EXPECT_LT((y_sim - y).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(IdentifyCli, TheJsonHasTheDocumentedFields) {
  const test::TempDir dir;
  write_nonlinear(dir);
  const CliRun run = mova(identify_args(dir, kNonlinear), dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json m = read_json(dir / "model.json");
  for (const char* key :
       {"config", "Theta", "Z", "nz", "nonzero", "basis", "training", "regressor", "validation"}) {
    EXPECT_TRUE(m.contains(key)) << key;
  }
  for (const char* key :
       {"file", "samples", "init", "rmse", "fit", "clamped", "one_step_rmse", "one_step_fit"}) {
    EXPECT_TRUE(m["validation"].contains(key)) << key;
  }
  EXPECT_EQ(m["config"]["inputs"], nlohmann::json::array({"u"}));
  EXPECT_EQ(m["config"]["outputs"], nlohmann::json::array({"y"}));
  EXPECT_EQ(m["config"]["basis"], "laplace");
  EXPECT_EQ(m["config"]["M"], 3);
  // Latent variables y(t−1), u(t−1): nγ = 3² per output.
  EXPECT_EQ(m["nz"], 9);
  EXPECT_EQ(m["Z"][0].size(), 9u);
  int nonzero = 0;  // "nonzero" is ‖Z‖₀ of the "Z" written beside it
  for (const auto& value : m["Z"][0]) nonzero += value.get<double>() != 0.0 ? 1 : 0;
  EXPECT_EQ(m["nonzero"].get<int>(), nonzero);
  EXPECT_GT(nonzero, 0);
  EXPECT_EQ(m["validation"]["file"], (dir / "val.csv").string());
  EXPECT_TRUE(m["validation"]["diverged_at"].is_null());
}

TEST(IdentifyCli, LavaBeatsArxOnTheNonlinearSystem) {
  const test::TempDir dir;
  write_nonlinear(dir);
  ASSERT_EQ(mova(identify_args(dir, std::string(kNonlinear) + " --basis none"), dir).exit_code, 0);
  const nlohmann::json arx = read_json(dir / "model.json");
  const CliRun run = mova(identify_args(dir, std::string(kNonlinear) + " --M 5"), dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json lava = read_json(dir / "model.json");
  const double arx_rmse = arx["validation"]["rmse"][0].get<double>();
  const double lava_rmse = lava["validation"]["rmse"][0].get<double>();
  // Measured (free run over validation rows 50-999): ARX RMSE 0.01322 (FIT 95.6 %), LAVA with
  // M = 5 (25 latent parameters, 14 non-zero) RMSE 0.00165 (FIT 99.45 %), 8 times smaller.
  // Asserted with margins: ARX within 20 % of its value, LAVA at least 4 times better.
  EXPECT_NEAR(arx_rmse, 0.0132, 0.2 * 0.0132);
  EXPECT_LT(lava_rmse, 0.25 * arx_rmse);
  EXPECT_GT(lava["validation"]["fit"][0].get<double>(), 99.0);
  EXPECT_LT(lava["nonzero"].get<int>(), 25);  // sparse
  EXPECT_TRUE(contains(run.out, "||Z||_0")) << run.out;
}

TEST(IdentifyCli, SimulateModelReproducesTheValidation) {
  const test::TempDir dir;
  write_nonlinear(dir);
  ASSERT_EQ(mova(identify_args(dir, kNonlinear) + " -o " + quoted(dir / "sim.csv"), dir).exit_code,
            0);
  const CliRun run =
      mova("simulate-model " + quoted(dir / "model.json") + " " + quoted(dir / "val.csv") + " -o " +
               quoted(dir / "out.csv") + " --json " + quoted(dir / "summary.json"),
           dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const double identified = read_json(dir / "model.json")["validation"]["rmse"][0].get<double>();
  const nlohmann::json summary = read_json(dir / "summary.json");
  EXPECT_NEAR(summary["rmse"][0].get<double>(), identified, 1e-9);
  EXPECT_EQ(summary["samples"], 1000);
  io::ReadOptions ro;
  ro.rate_hz = 1.0;
  const Recording a = io::read_recording(dir / "sim.csv", ro);
  const Recording b = io::read_recording(dir / "out.csv", ro);
  ASSERT_NE(b.find_extra("y_sim"), nullptr);
  EXPECT_EQ(b.find_extra("y_pred"), nullptr);
  EXPECT_EQ(a.find_extra("y_sim")->values, b.find_extra("y_sim")->values);
}

TEST(IdentifyCli, SeveralTrainingFilesShareTheStatistics) {
  const test::TempDir dir;
  const VectorXd u = noise(2000, 1), v = noise(1000, 2);
  const VectorXd y = linear_system(u);
  write_table(dir / "a.csv", u.head(1000), y.head(1000));
  // The second file has time stamps: they are not used.
  write_table(dir / "b.csv", u.tail(1000), y.tail(1000), {}, true);
  write_table(dir / "val.csv", v, linear_system(v));
  const CliRun run =
      mova("identify --train " + quoted(dir / "a.csv") + "," + quoted(dir / "b.csv") +
               " --validate " + quoted(dir / "val.csv") + " --input u --output y " + kArx +
               " --json " + quoted(dir / "model.json"),
           dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json m = read_json(dir / "model.json");
  expect_linear_theta(m);
  // Each record's first max(na, nk + nb − 1) = 2 samples only fill the history.
  EXPECT_EQ(m["training"]["samples"], 2 * (1000 - 2));
  ASSERT_EQ(m["training"]["files"].size(), 2u);
  EXPECT_EQ(m["training"]["files"][1]["file"], (dir / "b.csv").string());
  EXPECT_TRUE(contains(run.out, "from 2 files")) << run.out;
}

TEST(IdentifyCli, RowRangesChooseTheData) {
  const test::TempDir dir;
  const VectorXd u = noise(2000, 1), v = noise(1000, 2);
  // Unusable rows outside the ranges: NaN in the first 10 and the last 100 training rows.
  std::vector<Index> bad;
  for (Index k = 0; k < 10; ++k) bad.push_back(k);
  for (Index k = 1900; k < 2000; ++k) bad.push_back(k);
  write_table(dir / "train.csv", u, linear_system(u), bad);
  write_table(dir / "val.csv", v, linear_system(v), {0, 999});
  const std::string base = identify_args(dir, kArx);
  const CliRun run = mova(base + " --train-rows 10:1900 --validate-rows 1:999", dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json m = read_json(dir / "model.json");
  expect_linear_theta(m);
  EXPECT_EQ(m["training"]["samples"], 1890 - 2);
  EXPECT_EQ(m["validation"]["samples"], 998);
  EXPECT_EQ(m["validation"]["rows"], nlohmann::json::array({1, 999}));

  // A NaN inside the range: the message names the file line (header 1, data row 1899 + 2).
  fs::remove(dir / "model.json");
  const CliRun nan = mova(base + " --train-rows 10:1901 --validate-rows 1:999", dir);
  EXPECT_EQ(nan.exit_code, 2);
  EXPECT_TRUE(contains(nan.err, "train.csv:1902")) << nan.err;
  EXPECT_TRUE(contains(nan.err, "column 'y'")) << nan.err;
  EXPECT_FALSE(fs::exists(dir / "model.json"));

  // Out of range.
  const CliRun out = mova(base + " --train-rows 10:2001", dir);
  EXPECT_EQ(out.exit_code, 2);
  EXPECT_TRUE(contains(out.err, "--train-rows 10:2001")) << out.err;
  EXPECT_TRUE(contains(out.err, "2000 data rows")) << out.err;
  EXPECT_TRUE(contains(out.err, "Fix")) << out.err;
  const CliRun malformed = mova(base + " --validate-rows 5-10", dir);
  EXPECT_EQ(malformed.exit_code, 2);
  EXPECT_TRUE(contains(malformed.err, "FROM:TO")) << malformed.err;
  EXPECT_FALSE(fs::exists(dir / "model.json"));
}

TEST(IdentifyCli, FourierBasisWorks) {
  const test::TempDir dir;
  write_nonlinear(dir);
  const CliRun run = mova(identify_args(dir, std::string(kNonlinear) + " --basis fourier"), dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json m = read_json(dir / "model.json");
  EXPECT_EQ(m["basis"]["kind"], "fourier");
  EXPECT_EQ(m["nz"], 9);
  // Measured: FIT 99.81 % with M = 3 (ARX: 95.6 %, see above).
  EXPECT_GT(m["validation"]["fit"][0].get<double>(), 99.0);
}

TEST(IdentifyCli, ValidationOutsideTheBasisDomainIsClampedWithAWarning) {
  const test::TempDir dir;
  const VectorXd u = noise(2000, 3);
  const VectorXd v = 2.0 * noise(500, 4);  // twice the training input's range
  write_table(dir / "train.csv", u, nonlinear_system(u));
  write_table(dir / "val.csv", v, nonlinear_system(v));
  const CliRun run = mova(identify_args(dir, kNonlinear), dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json m = read_json(dir / "model.json");
  const int clamped = m["validation"]["clamped"].get<int>();
  // |v| beyond the box (1.3 × the training range) for about a third of the samples.
  EXPECT_GT(clamped, 50);
  EXPECT_LT(clamped, 400);
  EXPECT_TRUE(contains(run.err, std::to_string(clamped) +
                                    " of 450 validation samples had a latent variable outside "
                                    "the basis domain (clamped to its edge)"))
      << run.err;
  EXPECT_EQ(m["training"]["clamped"], 0);  // the domain covers the training data
}

TEST(IdentifyCli, WithoutValidationThereIsNoValidationBlock) {
  const test::TempDir dir;
  write_linear(dir);
  const CliRun run =
      mova("identify --train " + quoted(dir / "train.csv") + " --input u --output y " + kArx +
               " --json " + quoted(dir / "model.json"),
           dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_FALSE(read_json(dir / "model.json").contains("validation"));
  EXPECT_TRUE(contains(run.out, "no validation")) << run.out;
}

// Each bad input: exit code 2, a message naming the place and a fix, and no output file.
void expect_bad_input(const test::TempDir& dir, const std::string& args,
                      const std::vector<std::string>& parts, const fs::path& output) {
  const CliRun run = mova(args, dir);
  EXPECT_EQ(run.exit_code, 2) << args << "\n" << run.err;
  for (const std::string& p : parts) EXPECT_TRUE(contains(run.err, p)) << p << "\n" << run.err;
  EXPECT_TRUE(contains(run.err, "Fix")) << run.err;
  EXPECT_FALSE(fs::exists(output)) << args;
}

TEST(IdentifyCli, BadInputIsRefusedWithAFix) {
  const test::TempDir dir;
  write_linear(dir);
  const fs::path model = dir / "model.json";
  const std::string train = quoted(dir / "train.csv");
  const std::string val = quoted(dir / "val.csv");
  // A missing column: named, with the file's columns.
  expect_bad_input(dir,
                   "identify --train " + train + " --validate " + val + " --input w --output y " +
                       kArx + " --json " + quoted(model),
                   {"train.csv", "'w'", "u, y"}, model);
  // NaN in a row: the line.
  const VectorXd u = noise(500, 5);
  write_table(dir / "gap.csv", u, linear_system(u), {300});
  expect_bad_input(dir,
                   "identify --train " + quoted(dir / "gap.csv") + " --input u --output y " + kArx +
                       " --json " + quoted(model),
                   {"gap.csv:302", "column 'y'"}, model);
  // Too short for the orders.
  write_table(dir / "short.csv", u.head(4), linear_system(u).head(4));
  expect_bad_input(dir,
                   "identify --train " + quoted(dir / "short.csv") +
                       " --input u --output y --na 5 --nb 1 --basis none --json " + quoted(model),
                   {"short.csv", "too few for the orders"}, model);
  // A constant input: u(t−1) repeats the intercept.
  write_table(dir / "constant.csv", VectorXd::Ones(500), linear_system(VectorXd::Ones(500)));
  expect_bad_input(dir,
                   "identify --train " + quoted(dir / "constant.csv") + " --input u --output y " +
                       kArx + " --json " + quoted(model),
                   {"constant.csv", "input 1 'u' is constant", "excite"}, model);
  // A column that is both an input and an output, and the same file for two outputs.
  expect_bad_input(
      dir,
      "identify --train " + train + " --input u,y --output y " + kArx + " --json " + quoted(model),
      {"'y' is named twice", "input and as an output"}, model);
  expect_bad_input(dir,
                   "identify --train " + train + " --validate " + val + " --input u --output y " +
                       kArx + " --json " + quoted(model) + " -o " + quoted(model),
                   {"are the same file", "one would overwrite the other"}, model);
  // An absurd order and a basis too large to store.
  expect_bad_input(dir,
                   "identify --train " + train +
                       " --input u --output y --na 0 --nb 2 --nk "
                       "2147483647 --basis none --json " +
                       quoted(model),
                   {"nk", "from 0 to"}, model);
  expect_bad_input(dir,
                   "identify --train " + train +
                       " --input u --output y --na 1 --nb 1 --M 316 "
                       "--json " +
                       quoted(model),
                   {"GB", "--M"}, model);
  // An unknown basis.
  expect_bad_input(dir,
                   "identify --train " + train +
                       " --input u --output y --na 1 --nb 1 --basis "
                       "splines --json " +
                       quoted(model),
                   {"unknown basis 'splines'", "laplace, fourier or none"}, model);
}

TEST(IdentifyCli, SimulateModelRefusesBadModelsAndData) {
  const test::TempDir dir;
  write_linear(dir);
  ASSERT_EQ(mova(identify_args(dir, kArx), dir).exit_code, 0);
  const std::string text = slurp(dir / "model.json");
  const fs::path out = dir / "out.csv";
  const auto simulate = [&](const fs::path& model, const std::string& data) {
    return "simulate-model " + quoted(model) + " " + data + " -o " + quoted(out);
  };
  const std::string val = quoted(dir / "val.csv");
  // Cut off: not JSON.
  std::ofstream(dir / "cut.json", std::ios::binary) << text.substr(0, text.size() / 2);
  expect_bad_input(dir, simulate(dir / "cut.json", val), {"cut.json", "not valid JSON"}, out);
  // No "Theta".
  nlohmann::json j = nlohmann::json::parse(text);
  j.erase("Theta");
  std::ofstream(dir / "no_theta.json", std::ios::binary) << j.dump();
  expect_bad_input(dir, simulate(dir / "no_theta.json", val), {"no_theta.json", "\"Theta\""}, out);
  // Missing file.
  expect_bad_input(dir, simulate(dir / "absent.json", val), {"absent.json"}, out);
  // The data lack the model's input column.
  std::ofstream(dir / "renamed.csv", std::ios::binary) << "x,y\n1,2\n3,4\n5,6\n";
  expect_bad_input(dir, simulate(dir / "model.json", quoted(dir / "renamed.csv")),
                   {"renamed.csv", "'u'", "x, y"}, out);
}

TEST(IdentifyCli, AnUnstableModelFailsWithoutNumbersThatAreNot) {
  const test::TempDir dir;
  write_linear(dir);
  ASSERT_EQ(mova(identify_args(dir, kArx), dir).exit_code, 0);
  // y(t) = 3 y(t−1) + …: grows by 3 per sample, beyond the largest double after ~650 samples.
  nlohmann::json j = read_json(dir / "model.json");
  j["Theta"][0][0] = 3.0;
  std::ofstream(dir / "unstable.json", std::ios::binary) << j.dump();
  const CliRun run =
      mova("simulate-model " + quoted(dir / "unstable.json") + " " + quoted(dir / "val.csv") +
               " -o " + quoted(dir / "out.csv") + " --json " + quoted(dir / "summary.json"),
           dir);
  EXPECT_EQ(run.exit_code, 1) << run.err;
  EXPECT_TRUE(contains(run.err, "diverged")) << run.err;
  EXPECT_TRUE(contains(run.err, "--basis none")) << run.err;
  EXPECT_FALSE(fs::exists(dir / "out.csv"));
  const nlohmann::json s = read_json(dir / "summary.json");
  EXPECT_TRUE(s["rmse"].is_null());
  EXPECT_TRUE(s["fit"].is_null());
  EXPECT_GT(s["diverged_at"].get<int>(), 600);
  EXPECT_LT(s["diverged_at"].get<int>(), 1000);
}

}  // namespace
}  // namespace mova
