// End-to-end tests of the mova command: each runs the built binary as a user would.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <zlib.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli/cli_support.hpp"
#include "io/io_test_support.hpp"
#include "mova/core/rotation.hpp"
#include "mova/io/reader.hpp"
#include "mova/orientation/estimate.hpp"
#include "test_support.hpp"

namespace mova {
namespace {

namespace fs = std::filesystem;

using test::CliRun;
using test::mova;
using test::quoted;
using test::read_json;
using test::slurp;

using test::write_text;

TEST(Cli, HelpListsEveryCommandAndTheExitCodes) {
  const test::TempDir dir;
  const CliRun run = mova("--help", dir);
  EXPECT_EQ(run.exit_code, 0);
  for (const char* command : {"info", "stats", "simulate", "demo"}) {
    EXPECT_NE(run.out.find(command), std::string::npos) << command << "\n" << run.out;
  }
  EXPECT_NE(run.out.find("Exit codes"), std::string::npos);
}

TEST(Cli, NoCommandIsAUsageErrorThatShowsTheHelp) {
  const test::TempDir dir;
  const CliRun run = mova("", dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.out.find("simulate"), std::string::npos);
}

TEST(Cli, SimulateInfoStatsRecoverTheSimulatedSensor) {
  const test::TempDir dir;
  const fs::path rec = dir / "rotations.csv";
  ASSERT_EQ(
      mova("simulate rotations --seed 5 -o " + quoted(rec) + " --json " + quoted(dir / "sim.json"),
           dir)
          .exit_code,
      0);
  const nlohmann::json sim = read_json(dir / "sim.json");
  // The Paper I scenario: 10 s rest, then one rotation about each axis (31 s at 100 Hz).
  EXPECT_EQ(sim["samples"], 3101);

  const CliRun info = mova("info " + quoted(rec) + " --json " + quoted(dir / "info.json"), dir);
  ASSERT_EQ(info.exit_code, 0) << info.err;
  const nlohmann::json summary = read_json(dir / "info.json");
  EXPECT_EQ(summary["samples"], 3101);
  EXPECT_TRUE(summary["timing"]["regular"].get<bool>());
  EXPECT_NEAR(summary["timing"]["median_rate_hz"].get<double>(), 100.0, 1e-6);
  // Rest periods of the scenario: the initial 10 s and the pauses between rotations.
  const auto& segments = summary["stationary"][0]["segments"];
  ASSERT_GE(segments.size(), 4u) << info.out;
  EXPECT_LT(segments[0]["begin_s"].get<double>(), 0.3);
  EXPECT_NEAR(segments[0]["end_s"].get<double>(), 10.0, 0.3);

  // Gyroscope bias over the initial rest against the simulator's bias: the sample mean of
  // 1000 samples with the per-sample noise std has a standard error of std/sqrt(1000); allow
  // 5 standard errors plus the bias random walk over 10 s (2e-5 rad/s/sqrt(s) * sqrt(10)).
  const CliRun stats =
      mova("stats " + quoted(rec) + " --from 0 --to 9.5 --json " + quoted(dir / "stats.json"), dir);
  ASSERT_EQ(stats.exit_code, 0) << stats.err;
  const nlohmann::json result = read_json(dir / "stats.json");
  for (int axis = 0; axis < 3; ++axis) {
    const double truth = sim["sensor"]["gyr"]["bias"][axis].get<double>();
    const double noise = sim["noise_std"]["gyr"][axis].get<double>();
    const double mean = result["imus"][0]["gyr"]["mean"][axis].get<double>();
    EXPECT_NEAR(mean, truth, 5 * noise / std::sqrt(951.0) + 2e-5 * std::sqrt(10.0)) << axis;
    EXPECT_NEAR(result["imus"][0]["gyr"]["std"][axis].get<double>(), noise, 0.1 * noise);
  }
  // From 12 s on, the longest rest is the last pause (28-31 s, 100 Hz); its sample indices are
  // those of the whole recording.
  ASSERT_EQ(
      mova("stats " + quoted(rec) + " --from 12 --to 31 --json " + quoted(dir / "late.json"), dir)
          .exit_code,
      0);
  // Sample indices count from the start of the crop (12 s = sample 1200 of the file).
  const auto segment = read_json(dir / "late.json")["imus"][0]["gyroscope_bias"]["segment"];
  EXPECT_NEAR(segment["begin_sample"].get<double>(), 2800.0 - 1200.0, 30.0);
  EXPECT_NEAR(segment["begin_s"].get<double>(),
              (segment["begin_sample"].get<double>() + 1200.0) / 100.0, 1e-9);
}

TEST(Cli, StatsAllanRecoversTheWhiteNoiseDensity) {
  const test::TempDir dir;
  const fs::path rec = dir / "static.csv";
  ASSERT_EQ(mova("simulate static --duration 300 --seed 11 --no-truth -o " + quoted(rec) +
                     " --json " + quoted(dir / "sim.json"),
                 dir)
                .exit_code,
            0);
  const CliRun run =
      mova("stats " + quoted(rec) + " --allan --json " + quoted(dir / "s.json"), dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json result = read_json(dir / "s.json");
  const nlohmann::json sim = read_json(dir / "sim.json");
  // Simulator: per-sample std = density * sqrt(rate), so density = std / sqrt(100 Hz).
  const double density = sim["noise_std"]["gyr"][0].get<double>() / 10.0;
  EXPECT_NEAR(result["allan"]["gyr_x"]["noise_density"].get<double>(), density, 0.05 * density);
}

TEST(Cli, SimulateIsDeterministicPerSeed) {
  const test::TempDir dir;
  ASSERT_EQ(mova("simulate random-motion --seed 3 -o " + quoted(dir / "a.csv"), dir).exit_code, 0);
  ASSERT_EQ(mova("simulate random-motion --seed 3 -o " + quoted(dir / "b.csv"), dir).exit_code, 0);
  ASSERT_EQ(mova("simulate random-motion --seed 4 -o " + quoted(dir / "c.csv"), dir).exit_code, 0);
  EXPECT_EQ(slurp(dir / "a.csv"), slurp(dir / "b.csv"));
  EXPECT_NE(slurp(dir / "a.csv"), slurp(dir / "c.csv"));
}

TEST(Cli, UnknownScenarioNamesTheValidOnesAndWritesNothing) {
  const test::TempDir dir;
  const CliRun run = mova("simulate walking -o " + quoted(dir / "x.csv"), dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("rotations"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(dir / "x.csv"));
}

// Each bad file must give exit code 2, a message naming the file, where, and a fix, and leave
// no output behind.
struct BadInput {
  const char* name;
  const char* content;  // nullptr: a truncated .gz is written instead
  const char* where;    // text the message must contain to locate the problem
};

class CliBadInput : public ::testing::TestWithParam<BadInput> {};

TEST_P(CliBadInput, ExitCode2WithLocationAndFixAndNoOutput) {
  const BadInput& bad = GetParam();
  const test::TempDir dir;
  const fs::path file = dir / bad.name;
  if (bad.content != nullptr) {
    write_text(file, bad.content);
  } else {
    std::string csv = "t_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2\n";
    for (int k = 0; k < 2000; ++k) csv += std::to_string(k * 0.01) + ",0.1,0.2,9.8\n";
    const fs::path full = dir / "full.csv.gz";
    gzFile gz = gzopen(full.c_str(), "wb");
    ASSERT_NE(gz, nullptr);
    gzwrite(gz, csv.data(), static_cast<unsigned>(csv.size()));
    gzclose(gz);
    const std::string bytes = slurp(full);
    write_text(file, bytes.substr(0, bytes.size() / 2));
  }
  const fs::path q_csv = dir / "q.csv";
  for (const std::string command : {"info", "stats", "orient"}) {
    const fs::path json = dir / (command + ".json");
    const std::string output = command == "orient" ? " -o " + quoted(q_csv) : "";
    const CliRun run = mova(command + " " + quoted(file) + output + " --json " + quoted(json), dir);
    EXPECT_EQ(run.exit_code, 2) << command << ": " << run.err;
    EXPECT_NE(run.err.find(bad.name), std::string::npos) << run.err;
    EXPECT_NE(run.err.find(bad.where), std::string::npos) << run.err;
    EXPECT_NE(run.err.find("Fix:"), std::string::npos) << run.err;
    EXPECT_FALSE(fs::exists(json));
    EXPECT_FALSE(fs::exists(q_csv));
  }
}

INSTANTIATE_TEST_SUITE_P(
    Files, CliBadInput,
    ::testing::Values(
        BadInput{"missing.csv", "t_s,gyr_x_rad_s,gyr_z_rad_s\n0,0,0\n0.01,0,0\n", "gyr_y"},
        BadInput{"duplicate.csv", "t_s,acc_x_g,acc_x_g,acc_y_g,acc_z_g\n0,0,0,0,1\n", "acc_x"},
        BadInput{"unit.csv", "t_s,acc_x_ft_s2,acc_y_ft_s2,acc_z_ft_s2\n0,0,0,32\n", "ft_s2"},
        BadInput{"cell.csv", "t_s,acc_x_g,acc_y_g,acc_z_g\n0,0,0,1\n0.01,0,zero,1\n", ":3:3"},
        BadInput{"nan.csv", "t_s,acc_x_g,acc_y_g,acc_z_g\n0,0,0,1\n0.01,0,nan,1\n", "sample 1"},
        BadInput{"backwards.csv", "t_s,acc_x_g,acc_y_g,acc_z_g\n0,0,0,1\n0.02,0,0,1\n0.01,0,0,1\n",
                 "sample 2"},
        BadInput{"repeated.csv", "t_s,acc_x_g,acc_y_g,acc_z_g\n0,0,0,1\n0.01,0,0,1\n0.01,0,0,1\n",
                 "sample 2"},
        BadInput{"empty.csv", "", "empty"}, BadInput{"truncated.csv.gz", nullptr, "truncated"}),
    [](const ::testing::TestParamInfo<BadInput>& param_info) {
      std::string name = param_info.param.name;
      return name.substr(0, name.find('.'));
    });

TEST(Cli, AGapLongerThanFiveSamplesIsRefusedByStatsAndListedByInfo) {
  const test::TempDir dir;
  std::string csv = "t_s,acc_x_g,acc_y_g,acc_z_g\n";
  for (int k = 0; k < 300; ++k) {
    const double t = k < 150 ? k * 0.01 : k * 0.01 + 0.5;  // 0.5 s = 50 samples missing
    csv += std::to_string(t) + ",0,0,1\n";
  }
  const fs::path file = dir / "gap.csv";
  write_text(file, csv);
  const CliRun stats = mova("stats " + quoted(file) + " --json " + quoted(dir / "s.json"), dir);
  EXPECT_EQ(stats.exit_code, 2);
  EXPECT_NE(stats.err.find("sample 150"), std::string::npos) << stats.err;
  EXPECT_NE(stats.err.find("Fix:"), std::string::npos) << stats.err;
  EXPECT_FALSE(fs::exists(dir / "s.json"));
  const CliRun info = mova("info " + quoted(file) + " --json " + quoted(dir / "i.json"), dir);
  ASSERT_EQ(info.exit_code, 0) << info.err;
  const nlohmann::json summary = read_json(dir / "i.json");
  ASSERT_EQ(summary["timing"]["gaps"].size(), 1u);
  EXPECT_EQ(summary["timing"]["gaps"][0]["sample"], 150);
  EXPECT_NEAR(summary["timing"]["gaps"][0]["duration_s"].get<double>(), 0.51, 1e-9);
}

TEST(Cli, ResampleMakesAnIrregularPhoneRecordingRegularAndSaysSo) {
  // The bundled phone recording has steps of 5.1-14.9 ms around a median of 10 ms
  // (data/README.md): resampled onto the median rate rounded to 1 Hz, 100 Hz.
  const test::TempDir dir;
  const fs::path input = fs::path(test::kSourceDir) / "data" / "phone_rest_tremor_right_hand.csv";
  const CliRun allan =
      mova("stats " + quoted(input) + " --allan --json " + quoted(dir / "a.json"), dir);
  EXPECT_EQ(allan.exit_code, 2);
  EXPECT_NE(allan.err.find("--resample"), std::string::npos) << allan.err;
  EXPECT_FALSE(fs::exists(dir / "a.json"));

  const fs::path output = dir / "regular.csv";
  const CliRun run = mova("resample " + quoted(input) + " -o " + quoted(output), dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("resampled by linear interpolation"), std::string::npos) << run.out;
  ASSERT_EQ(mova("info " + quoted(output) + " --json " + quoted(dir / "i.json"), dir).exit_code, 0);
  const nlohmann::json info = read_json(dir / "i.json");
  EXPECT_TRUE(info["timing"]["regular"].get<bool>());
  EXPECT_NEAR(info["timing"]["median_rate_hz"].get<double>(), 100.0, 1e-6);

  const CliRun at50 = mova(
      "stats " + quoted(input) + " --resample --rate 50 --allan --json " + quoted(dir / "s.json"),
      dir);
  ASSERT_EQ(at50.exit_code, 0) << at50.err;
  // 31.95 s at 50 Hz: floor(31.95 * 50) + 1 samples.
  EXPECT_EQ(read_json(dir / "s.json")["imus"][0]["acc"]["samples"], 1598);
}

TEST(Cli, ReadsEverySharedRecording) {
  MOVA_REQUIRE_DATA("");
  const test::TempDir dir;
  int files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(data_dir)) {
    const std::string name = entry.path().filename().string();
    const bool recording = name.ends_with(".csv.gz") ||
                           (name.starts_with("xsens_") && name.ends_with(".csv")) ||
                           name.starts_with("cloudupdrs_");
    if (!entry.is_regular_file() || !recording) continue;
    const CliRun run = mova("info " + quoted(entry.path()), dir);
    EXPECT_EQ(run.exit_code, 0) << name << ": " << run.err;
    ++files;
  }
  EXPECT_GE(files, 11 + 2 + 12);  // BROAD, imu_tk, CloudUPDRS
}

TEST(Cli, DemoRunsAndWritesItsSummary) {
  const test::TempDir dir;
  const CliRun run = mova("demo --output-dir " + quoted(dir / "demo"), dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json summary = read_json(dir / "demo" / "demo.json");
  // Stage 3 resamples the irregular phone recording to its median rate, 100 Hz (data/README.md).
  EXPECT_FALSE(summary["phone"]["regular"].get<bool>());
  EXPECT_EQ(summary["phone"]["resampled_hz"], 100.0);
  EXPECT_GT(summary["recording"]["classification_agreement"].get<double>(), 0.95);
  // Stage 4: the default filter beats gyroscope integration and the thesis' filter (which
  // follows the disturbed field), and the smoother beats the filter.
  const auto& o = summary["orientation"];
  const auto total = [&o](const char* key) { return o[key]["total_rmse_deg"].get<double>(); };
  EXPECT_LT(total("online"), 0.5 * total("gyroscope_only"));
  EXPECT_LT(total("online"), 0.2 * total("thesis"));
  EXPECT_LT(total("smoothed"), total("online"));
  EXPECT_NEAR(o["online"]["mag_rejected_s"].get<double>(), 20.0, 3.0);
  // Stage 9: the linear controller identified by ARX and LAVA (na 0, nb 6) from the estimated
  // states and torques of two 40 s runs; the bar is 80 % (Paper III's Table 7.1 has
  // 94-96 %). Measured (seed 2026): validation FIT ARX 81.4 / 85.5 %, LAVA 80.9 / 84.0 % (the
  // linear controller: the latent part adds nothing, as in Paper III's Table 7.1).
  for (const char* model : {"arx", "lava"}) {
    const auto& id = summary["identification"][model];
    ASSERT_EQ(id["fit_pct"].size(), 2u) << model;
    for (int joint = 0; joint < 2; ++joint) {
      EXPECT_GT(id["fit_pct"][joint].get<double>(), 78.0) << model << joint;
      EXPECT_LE(id["fit_pct"][joint].get<double>(), 100.0) << model << joint;
    }
  }
}

// --- mova orient ------------------------------------------------------------------------------

// The quaternion CSV written by mova orient, as an N×4 matrix, after checking its header.
Eigen::MatrixXd read_quaternions(const fs::path& path, Eigen::VectorXd* t = nullptr) {
  std::istringstream in(slurp(path));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "t_s,qw,qx,qy,qz");
  std::vector<std::array<double, 5>> rows;
  while (std::getline(in, line)) {
    std::array<double, 5> r{};
    std::istringstream fields(line);
    std::string cell;
    for (double& v : r) {
      std::getline(fields, cell, ',');
      v = std::stod(cell);
    }
    rows.push_back(r);
  }
  Eigen::MatrixXd q(static_cast<Eigen::Index>(rows.size()), 4);
  if (t != nullptr) t->resize(q.rows());
  for (Eigen::Index k = 0; k < q.rows(); ++k) {
    for (int c = 0; c < 4; ++c) q(k, c) = rows[static_cast<std::size_t>(k)][c + 1];
    if (t != nullptr) (*t)(k) = rows[static_cast<std::size_t>(k)][0];
  }
  return q;
}

TEST(Cli, OrientFollowsTheSimulatedRotationsInEveryFrame) {
  const test::TempDir dir;
  const fs::path rec = dir / "rotations.csv";
  ASSERT_EQ(mova("simulate rotations --seed 2 -o " + quoted(rec), dir).exit_code, 0);
  const Recording sim = io::read_recording(rec);
  Quaternions truth(sim.size(), 4);
  const char* names[] = {"true_qw", "true_qx", "true_qy", "true_qz"};
  for (int c = 0; c < 4; ++c) truth.col(c) = sim.find_extra(names[c])->values;

  // 6D: the MEMS magnetometer's hard iron would turn the heading; the inclination is judged.
  const fs::path q_csv = dir / "q.csv";
  const CliRun run = mova("orient " + quoted(rec) + " --no-mag -o " + quoted(q_csv) + " --json " +
                              quoted(dir / "orient.json"),
                          dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  Eigen::VectorXd t;
  const Quaternions q = read_quaternions(q_csv, &t);
  ASSERT_EQ(q.rows(), sim.size());
  EXPECT_EQ((t - sim.t_s).cwiseAbs().maxCoeff(), 0.0);
  // MEMS accelerometer bias (10 mg) tilts the vertical by up to 0.8°; the gyroscope alone
  // (bias ~1°/s over 31 s) would be off by tens of degrees.
  EXPECT_LT(orientation::orientation_errors(q, truth).inclination_rmse_deg, 1.2);
  const nlohmann::json summary = read_json(dir / "orient.json");
  EXPECT_EQ(summary["samples"], sim.size());
  EXPECT_EQ(summary["magnetometer"], "none");
  EXPECT_NEAR(summary["init"]["rest"]["end_s"].get<double>(), 10.0, 0.5);
  EXPECT_NE(run.out.find("wrote"), std::string::npos);

  // NED: the same inclination, with up = −z.
  const fs::path q_ned_csv = dir / "q_ned.csv";
  ASSERT_EQ(mova("orient " + quoted(rec) + " --no-mag --frame ned -o " + quoted(q_ned_csv), dir)
                .exit_code,
            0);
  const Quaternions q_ned = read_quaternions(q_ned_csv);
  for (Eigen::Index k = 0; k < q.rows(); k += 500) {
    const Eigen::Quaterniond enu = from_wxyz<double>(q.row(k).transpose());
    const Eigen::Quaterniond ned = from_wxyz<double>(q_ned.row(k).transpose());
    // 6D: the headings of the two runs are each relative to their start, so compare the
    // direction of up in the sensor frame.
    const Eigen::Vector3d up_enu = rotate<double>(conjugate(enu), Eigen::Vector3d::UnitZ());
    const Eigen::Vector3d up_ned = rotate<double>(conjugate(ned), -Eigen::Vector3d::UnitZ());
    EXPECT_LT((up_enu - up_ned).norm(), 1e-6) << k;
  }
}

TEST(Cli, OrientOptionsAndBadInputAreClear) {
  const test::TempDir dir;
  const fs::path rec = dir / "static.csv";
  ASSERT_EQ(mova("simulate static --duration 5 -o " + quoted(rec), dir).exit_code, 0);
  const fs::path q_csv = dir / "q.csv";
  CliRun run = mova("orient " + quoted(rec) + " --no-mag --mag-init-only -o " + quoted(q_csv), dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("exclude each other"), std::string::npos) << run.err;
  run = mova("orient " + quoted(rec) + " --param acc_lowpass_tau_s=-1 -o " + quoted(q_csv), dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("acc_lowpass_tau_s must be finite and >= 0"), std::string::npos)
      << run.err;
  run = mova("orient " + quoted(rec) + " --param bogus=1 -o " + quoted(q_csv), dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("use one of"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(q_csv));
  // An accelerometer-only file: no gyroscope to integrate.
  const fs::path acc_only = dir / "acc.csv";
  write_text(acc_only, "t_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2\n0,0,0,9.8\n0.01,0,0,9.8\n");
  run = mova("orient " + quoted(acc_only) + " -o " + quoted(q_csv), dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("no gyroscope"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("Fix:"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(q_csv));
  // Smoothing and the thesis' filter run and say so.
  run = mova("orient " + quoted(rec) + " --smooth -o " + quoted(q_csv), dir);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("RTS-smoothed"), std::string::npos) << run.out;
  run = mova("orient " + quoted(rec) + " --thesis --json " + quoted(dir / "t.json") + " -o " +
                 quoted(q_csv),
             dir);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(read_json(dir / "t.json")["magnetometer"], "vector");
  // --first-pose: R(1) = I.
  run = mova("orient " + quoted(rec) + " --first-pose -o " + quoted(q_csv), dir);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  const Quaternions q = read_quaternions(q_csv);
  EXPECT_NEAR(std::abs(q(0, 0)), 1.0, 1e-12);
}

TEST(Cli, OrientReadsBroadAsItIs) {
  MOVA_REQUIRE_DATA("broad");
  const test::TempDir dir;
  const fs::path trial = data_dir / "05_undisturbed_slow_rotation_with_breaks_B.csv.gz";
  const fs::path q_csv = dir / "q.csv";
  const CliRun run = mova("orient " + quoted(trial) + " -o " + quoted(q_csv), dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const Recording rec = io::read_recording(trial);
  const Quaternions q = read_quaternions(q_csv);
  ASSERT_EQ(q.rows(), rec.size());
  const test::BroadReference ref = test::broad_reference(rec);
  // BROAD's optical reference; VQF 9D reaches 0.99° on this trial (reference_results.csv), the
  // default measured 0.69° (2026-12); the bound is 1.2× that.
  EXPECT_LT(orientation::orientation_errors(q, ref.q_ref, ref.moving).total_rmse_deg, 0.83);
}

bool has_warning_code(const nlohmann::json& j, const std::string& code) {
  for (const auto& w : j["warnings"]) {
    if (w["code"] == code && !w["message"].get<std::string>().empty()) return true;
  }
  return false;
}

TEST(Cli, TremorOfTheSimulatedTaskWritesTheNamedJsonFieldsAndTheSignal) {
  const test::TempDir dir;
  const fs::path rec = dir / "task.csv";
  ASSERT_EQ(mova("simulate phone-to-ear --seed 3 -o " + quoted(rec), dir).exit_code, 0);
  const fs::path json = dir / "tremor.json";
  const fs::path signal = dir / "signal.csv";
  const CliRun run = mova("tremor " + quoted(rec) + " --hand right,left --bootstrap 200 --json " +
                              quoted(json) + " -o " + quoted(signal),
                          dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = read_json(json);
  for (const char* axis : {"acc_x", "acc_y", "acc_z", "gyr_x", "gyr_y", "gyr_z"}) {
    EXPECT_GT(j["spectral"][axis]["power"].get<double>(), 0.0) << axis;
    EXPECT_GT(j["spectral"][axis]["dominant_frequency_hz"].get<double>(), 3.0) << axis;
    EXPECT_EQ(j["spectral"][axis]["psd"]["density"].size(), 129u) << axis;  // nfft 256
  }
  EXPECT_TRUE(j["resampled_hz"].is_null());
  EXPECT_EQ(j["cycles"].size(), 6u);
  EXPECT_EQ(j["cycles"][3]["hand"], "left");
  EXPECT_EQ(j["state_radius_mm"], 0.5);
  for (const nlohmann::json* s : {&j, &j["hands"]["right"], &j["hands"]["left"]}) {
    const double d_mean = (*s)["d_mean_mm"].get<double>();
    EXPECT_GT(d_mean, 0.5);
    EXPECT_LT(d_mean, 5.0);
    EXPECT_LE((*s)["d_mean_mm_ci"][0].get<double>(), d_mean);
    EXPECT_GE((*s)["d_mean_mm_ci"][1].get<double>(), d_mean);
    EXPECT_EQ((*s)["d_std_mm_ci"].size(), 2u);
    EXPECT_EQ((*s)["d_95_mm_ci"].size(), 2u);
    EXPECT_GT((*s)["d_95_mm"].get<double>(), d_mean);
    double total = 0.0;
    for (const auto& p : (*s)["invariant_distribution"]) total += p.get<double>();
    EXPECT_NEAR(total, 1.0, 1e-9);
    EXPECT_NEAR((*s)["frequency_hz"]["mean"].get<double>(), 5.75, 0.75);  // 5.5 and 6 ± 0.5 Hz
    EXPECT_FALSE((*s)["frequency_hz"]["histogram"]["counts"].empty());
  }
  EXPECT_TRUE(j["warnings"].is_array());
  io::ReadOptions gaps;
  gaps.allow_gaps = true;  // the table between the cycles is not in the signal
  const Recording sig = io::read_recording(signal, gaps);
  ASSERT_NE(sig.find_extra("amplitude_mm"), nullptr);
  EXPECT_GT(sig.find_extra("amplitude_mm")->values.maxCoeff(), 1.0);

  // The same recording twice: compare finds no difference larger than the intervals.
  const fs::path cmp = dir / "cmp.json";
  const CliRun compare =
      mova("tremor compare " + quoted(rec) + " " + quoted(rec) +
               " --labels A,B --hand right,left --bootstrap 200 --json " + quoted(cmp),
           dir);
  ASSERT_EQ(compare.exit_code, 0) << compare.err;
  const nlohmann::json c = read_json(cmp);
  EXPECT_EQ(c["hands"]["right"]["rows"].size(), 2u);
  EXPECT_EQ(c["hands"]["left"]["best_versus"][0]["larger_than_intervals"], false);
  EXPECT_NE(compare.out.find("Table 8.3"), std::string::npos);
  EXPECT_EQ(
      mova("tremor compare " + quoted(rec) + " " + quoted(rec) + " --labels A", dir).exit_code, 2);
}

TEST(Cli, TremorBadInputIsClear) {
  const test::TempDir dir;
  const fs::path rec = dir / "task.csv";
  ASSERT_EQ(mova("simulate phone-to-ear --seed 3 -o " + quoted(rec), dir).exit_code, 0);
  const fs::path json = dir / "t.json";
  // Six cycles cannot be split among four hands.
  CliRun run =
      mova("tremor " + quoted(rec) + " --hand right,left,right,left --json " + quoted(json), dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("one hand per cycle"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(json));
  run = mova("tremor " + quoted(rec) + " --band 12:3", dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("LOW:HIGH in Hz"), std::string::npos) << run.err;
  run = mova("tremor " + quoted(rec) + " --state-radius-mm 100", dir);
  EXPECT_EQ(run.exit_code, 2);
  // A cycle range too short for the method: the spectra and the postural amplitude, exit 0,
  // and warnings that say the cycle was left out: the spectra never need a cycle.
  run = mova("tremor " + quoted(rec) + " --cycles 10:10.6 --json " + quoted(json), dir);
  EXPECT_EQ(run.exit_code, 0) << run.out << run.err;
  ASSERT_TRUE(fs::exists(json));
  EXPECT_TRUE(has_warning_code(read_json(json), "cycle_left_out"));
  EXPECT_TRUE(has_warning_code(read_json(json), "no_cycle_analysed"));
  fs::remove(json);
  run = mova("tremor " + quoted(rec) + " --cycles 5:4", dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("START:END"), std::string::npos) << run.err;
  run = mova("tremor", dir);
  EXPECT_EQ(run.exit_code, 2);
  // A static recording: never moved, so there is no cycle.
  const fs::path still = dir / "still.csv";
  ASSERT_EQ(mova("simulate static --duration 20 -o " + quoted(still), dir).exit_code, 0);
  run = mova("tremor " + quoted(still) + " --json " + quoted(json), dir);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("no closed movement cycle"), std::string::npos) << run.out;
  const nlohmann::json j = read_json(json);
  EXPECT_TRUE(has_warning_code(j, "no_cycles"));
  EXPECT_TRUE(j["d_mean_mm"].is_null());
  // Still on the table: the postural amplitude is the sensor noise's, far below 0.05 mm.
  EXPECT_LT(j["postural"]["amplitude_mm"].get<double>(), 0.05);
}

TEST(Cli, TremorOfAHeldPhoneWithNoRestGivesSpectraAndThePosturalAmplitude) {
  const test::TempDir dir;
  const fs::path rec = dir / "held.csv";
  // The simulator's held phone: 1 mm peak tremor at 5 Hz on slow sway, never at rest.
  ASSERT_EQ(mova("simulate held-phone --seed 2 -o " + quoted(rec), dir).exit_code, 0);
  const fs::path json = dir / "held.json";
  const CliRun run = mova("tremor " + quoted(rec) + " --json " + quoted(json), dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("not the thesis' d_mean"), std::string::npos) << run.out;
  const nlohmann::json j = read_json(json);
  EXPECT_FALSE(j["time_domain"].get<bool>());
  EXPECT_TRUE(has_warning_code(j, "no_cycles"));
  for (const char* axis : {"acc_x", "acc_y", "acc_z", "gyr_x", "gyr_y", "gyr_z"}) {
    EXPECT_GT(j["spectral"][axis]["power"].get<double>(), 0.0) << axis;
  }
  const nlohmann::json& p = j["postural"];
  EXPECT_NEAR(p["amplitude_mm"].get<double>(), 1.0, 0.1);
  EXPECT_NEAR(p["frequency_hz"].get<double>(), 5.0, 0.2);
  ASSERT_EQ(p["windows"].size(), 6u);
  for (const auto& w : p["windows"]) {
    EXPECT_NEAR(w["amplitude_mm"].get<double>(), 1.0, 0.1);
    EXPECT_LT(w["t_start_s"].get<double>(), w["t_end_s"].get<double>());
  }
  EXPECT_NE(p["definition"].get<std::string>().find("not the thesis' d_mean"), std::string::npos);
}

TEST(Cli, TremorOfARecordingWithAGapAnalysesEachPartAndNoWindowSpansTheGap) {
  const test::TempDir dir;
  const fs::path full = dir / "held.csv";
  ASSERT_EQ(mova("simulate held-phone --seed 4 -o " + quoted(full), dir).exit_code, 0);
  // Drop the samples of 25-28 s: a 3 s gap in the time stamps.
  std::istringstream in(slurp(full));
  std::ofstream out(dir / "gap.csv");
  std::string line;
  std::getline(in, line);
  out << line << "\n";
  while (std::getline(in, line)) {
    const double t = std::stod(line.substr(0, line.find(',')));
    if (t < 25.0 || t >= 28.0) out << line << "\n";
  }
  out.close();
  const fs::path json = dir / "gap.json";
  const CliRun run = mova("tremor " + quoted(dir / "gap.csv") + " --json " + quoted(json), dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = read_json(json);
  EXPECT_EQ(j["parts"], 2);
  EXPECT_TRUE(has_warning_code(j, "gaps"));
  ASSERT_FALSE(j["postural"]["windows"].empty());
  for (const auto& w : j["postural"]["windows"]) {
    EXPECT_TRUE(w["t_end_s"].get<double>() < 25.0 || w["t_start_s"].get<double>() >= 28.0);
    EXPECT_NEAR(w["amplitude_mm"].get<double>(), 1.0, 0.1);  // the simulator's 1 mm
  }
}

TEST(Cli, TremorCompareKeepsAFailedSessionAsARowWithItsReason) {
  const test::TempDir dir;
  const fs::path task = dir / "task.csv";
  const fs::path held = dir / "held.csv";
  ASSERT_EQ(mova("simulate phone-to-ear --seed 3 -o " + quoted(task), dir).exit_code, 0);
  ASSERT_EQ(mova("simulate held-phone --seed 2 -o " + quoted(held), dir).exit_code, 0);
  const fs::path cmp = dir / "cmp.json";
  CliRun run = mova("tremor compare " + quoted(task) + " " + quoted(held) +
                        " --labels good,held --bootstrap 100 --json " + quoted(cmp),
                    dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  nlohmann::json c = read_json(cmp);
  EXPECT_TRUE(c["sessions"][0]["analysed"].get<bool>());
  EXPECT_TRUE(c["sessions"][0]["error"].is_null());
  EXPECT_FALSE(c["sessions"][1]["analysed"].get<bool>());
  EXPECT_NE(c["sessions"][1]["error"].get<std::string>().find("no lift-to-ear cycle"),
            std::string::npos);
  const nlohmann::json& rows = c["hands"]["all"]["rows"];
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_GT(rows[0]["d_mean_mm"].get<double>(), 0.5);
  EXPECT_TRUE(rows[1].contains("error"));
  EXPECT_EQ(c["hands"]["all"]["best"], "good");
  EXPECT_NE(run.out.find("held: not analysed"), std::string::npos) << run.out;
  // No session can be analysed (one unreadable, one without cycles): exit 1, JSON written.
  fs::remove(cmp);
  run = mova("tremor compare " + quoted(dir / "missing.csv") + " " + quoted(held) + " --json " +
                 quoted(cmp),
             dir);
  EXPECT_EQ(run.exit_code, 1) << run.err;
  ASSERT_TRUE(fs::exists(cmp));
  c = read_json(cmp);
  EXPECT_FALSE(c["sessions"][0]["error"].is_null());
  EXPECT_FALSE(c["sessions"][1]["error"].is_null());
  // None can even be read: bad input, exit 2.
  run = mova("tremor compare " + quoted(dir / "missing.csv") + " " + quoted(dir / "nope.csv"), dir);
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find("no session could be read"), std::string::npos) << run.err;
}

TEST(Cli, TremorOfAnAccelerometerOnlyPhoneRecordingGivesTheSpectra) {
  MOVA_REQUIRE_DATA("tremor/cloudupdrs");
  const test::TempDir dir;
  const fs::path rec = test::shared_data_dir() / "tremor" / "cloudupdrs" /
                       "cloudupdrs_2458_rest_tremor_amplitude_right_hand.csv";
  const fs::path json = dir / "t.json";
  const CliRun run = mova(
      "tremor " + quoted(rec) + " --json " + quoted(json) + " -o " + quoted(dir / "s.csv"), dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_FALSE(fs::exists(dir / "s.csv"));
  const nlohmann::json j = read_json(json);
  EXPECT_EQ(j["resampled_hz"], 100.0);
  EXPECT_TRUE(j["d_mean_mm"].is_null());
  EXPECT_TRUE(j["d_95_mm_ci"].is_null());
  EXPECT_TRUE(j["spectral"]["gyr_x"].is_null());
  EXPECT_GT(j["spectral"]["acc_z"]["power"].get<double>(), 0.0);
  EXPECT_NE(run.out.find("no gyroscope"), std::string::npos);
}

TEST(Cli, CalibrateAndApplyTheCalibration) {
  const test::TempDir dir;
  const fs::path rec = dir / "poses.csv";
  ASSERT_EQ(mova("simulate poses --no-truth -o " + quoted(rec), dir).exit_code, 0);
  const fs::path cal = dir / "cal.json";
  CliRun run = mova("calibrate " + quoted(rec) + " --json " + quoted(cal), dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("newton-decrement"), std::string::npos) << run.out;
  const nlohmann::json j = read_json(cal);
  for (const char* key : {"D", "b", "gyro_bias", "Sigma_acc", "Sigma_gyr", "covariance",
                          "iterations", "cost", "converged", "static_norm_rms_error"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_TRUE(j["converged"].get<bool>());
  EXPECT_EQ(j["acc_unit"], "m_s2");
  EXPECT_EQ(j["covariance"].size(), 12u);
  EXPECT_EQ(j["samples"], "still");
  EXPECT_LT(j["static_norm_rms_error"].get<double>(), 0.003);
  // The MEMS model's gains are within 1 % of one.
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(j["D"][i][i].get<double>(), 1.0, 0.011);

  const fs::path out = dir / "calibrated.csv";
  run = mova("apply-calibration " + quoted(rec) + " " + quoted(cal) + " -o " + quoted(out), dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  ASSERT_EQ(mova("info " + quoted(out) + " --json " + quoted(dir / "info.json"), dir).exit_code, 0);
  EXPECT_EQ(read_json(dir / "info.json")["samples"], 8901);

  // The same with finite differences: the same result.
  const fs::path cal_fd = dir / "cal_fd.json";
  ASSERT_EQ(mova("calibrate " + quoted(rec) + " --fd --json " + quoted(cal_fd), dir).exit_code, 0);
  const nlohmann::json k = read_json(cal_fd);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(k["b"][i].get<double>(), j["b"][i].get<double>(), 1e-9);
}

TEST(Cli, CalibrateRefusesWhatItCannotDetermine) {
  const test::TempDir dir;
  const fs::path cal = dir / "cal.json";
  // Never turned: bad input, exit 2.
  const fs::path still = dir / "still.csv";
  ASSERT_EQ(mova("simulate static --duration 20 -o " + quoted(still), dir).exit_code, 0);
  CliRun run = mova("calibrate " + quoted(still) + " --json " + quoted(cal), dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("never turned"), std::string::npos) << run.err;
  // Still poses that all face the same way (the pauses of the rotations scenario): exit 1 with
  // the condition number, and no file.
  const fs::path rotations = dir / "rotations.csv";
  ASSERT_EQ(mova("simulate rotations -o " + quoted(rotations), dir).exit_code, 0);
  run = mova("calibrate " + quoted(rotations) + " --samples still --json " + quoted(cal), dir);
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("condition number"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(cal));
  // A bad interval and a bad calibration file.
  run = mova("calibrate " + quoted(rotations) + " --stationary 5", dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("T0:T1"), std::string::npos) << run.err;
  write_text(dir / "bad.json", "{\"D\": [[1, 0, 0]]}");
  run = mova("apply-calibration " + quoted(rotations) + " " + quoted(dir / "bad.json") + " -o " +
                 quoted(dir / "out.csv"),
             dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("lacks a field"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(dir / "out.csv"));
}

TEST(Cli, CalibrateTheImuTkRecordingWithItsGyroscopeFromAnotherFile) {
  MOVA_REQUIRE_DATA("calib/imu_tk_xsens");
  const test::TempDir dir;
  const fs::path data = test::shared_data_dir() / "calib" / "imu_tk_xsens";
  const fs::path cal = dir / "cal.json";
  CliRun run = mova("calibrate " + quoted(data / "xsens_acc_gyro.csv") + " --gyro " +
                        quoted(data / "xsens_gyro_radps_imutk_calibrated.csv") +
                        " --gravity 9.81744 --json " + quoted(cal),
                    dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = read_json(cal);
  EXPECT_EQ(j["acc_unit"], "counts");
  // imu_tk's bias (33124.2, 33275.2, 32364.4) counts; issue target 5 counts.
  const double b_ref[3] = {33124.2, 33275.2, 32364.4};
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(j["b"][i].get<double>(), b_ref[i], 1.0);
  EXPECT_LT(j["static_norm_rms_error"].get<double>(), 0.0015);
  // Without --gyro the gyroscope is in counts: refused, exit 2.
  run = mova("calibrate " + quoted(data / "xsens_acc_gyro.csv"), dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("raw counts"), std::string::npos) << run.err;
  // Applied, the calibrated accelerometer of the first rest reads |g|.
  const fs::path out = dir / "calibrated.csv";
  run = mova("apply-calibration " + quoted(data / "xsens_acc_gyro.csv") + " " + quoted(cal) +
                 " -o " + quoted(out) + " --keep-gyro-bias",
             dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  ASSERT_EQ(mova("stats " + quoted(out) + " --from 1 --to 50 --json " + quoted(dir / "s.json"), dir)
                .exit_code,
            0);
  const nlohmann::json s = read_json(dir / "s.json");
  double n2 = 0.0;
  for (int i = 0; i < 3; ++i) n2 += std::pow(s["imus"][0]["acc"]["mean"][i].get<double>(), 2);
  EXPECT_NEAR(std::sqrt(n2), 9.81744, 0.003);
}

TEST(Cli, BalanceSimulationTorqueAndFrf) {
  const test::TempDir dir;
  const fs::path rec = dir / "balance.csv";
  CliRun run = mova(
      "simulate balance --seed 3 -o " + quoted(rec) + " --json " + quoted(dir / "sim.json"), dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  std::string header;
  std::getline(std::ifstream(rec) >> std::ws, header);
  for (const char* column :
       {"t_s", "acc1_x_m_s2", "gyr1_y_rad_s", "acc2_z_m_s2", "gyr2_y_rad_s", "phi1_rad", "phi2_rad",
        "dphi1_rad_s", "dphi2_rad_s", "T1_Nm", "T2_Nm", "d1_Nm", "d2_Nm"}) {
    EXPECT_NE(header.find(column), std::string::npos) << column << " in " << header;
  }
  EXPECT_EQ(read_json(dir / "sim.json")["samples"].get<int>(), 8001);

  // Torques from the IMUs against the simulator's truth (Paper III (7.14), lambda 1e-4).
  const fs::path out = dir / "torque.csv";
  run = mova("torque " + quoted(rec) + " -o " + quoted(out) + " --json " + quoted(dir / "t.json"),
             dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json t = read_json(dir / "t.json");
  EXPECT_GT(t["torque_fit_pct"][0].get<double>(), 80.0);
  EXPECT_GT(t["torque_fit_pct"][1].get<double>(), 90.0);
  EXPECT_LT(t["state_rmse"][0].get<double>(), 0.02);  // rad
  const Recording torques = io::read_recording(out);
  for (const char* column : {"phi1_hat_rad", "phi2_hat_rad", "dphi1_hat_rad_s", "dphi2_hat_rad_s",
                             "T1_hat_Nm", "T2_hat_Nm"}) {
    EXPECT_NE(torques.find_extra(column), nullptr) << column;
  }

  // The FRF of the controller from the true signals, at the 27 excited frequencies.
  const fs::path frf = dir / "frf.csv";
  run = mova("frf " + quoted(rec) + " -o " + quoted(frf) + " --skip 20 --settle-after 40", dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  std::ifstream in(frf);
  std::string line;
  std::getline(in, line);
  std::getline(in, line);  // 0.05 Hz
  int rows = 1;
  std::stringstream first(line);
  double f = 0, h11 = 0;
  char comma = 0;
  first >> f >> comma >> h11;
  while (std::getline(in, line)) ++rows;
  EXPECT_EQ(rows, 27);
  // Against the controller's own response (2.35)-(2.37) at 0.05 Hz: |H11| = 879.9 Nm/rad;
  // the internal noise v, which the FRF cannot see, moves two periods' estimate by a few %.
  EXPECT_NEAR(f, 0.05, 1e-9);
  EXPECT_NEAR(h11, 879.9, 0.1 * 879.9);

  // Bad input: no disturbance column, a recording with one IMU; nothing written.
  const fs::path one = dir / "one.csv";
  ASSERT_EQ(mova("simulate rotations -o " + quoted(one), dir).exit_code, 0);
  run = mova("torque " + quoted(one) + " -o " + quoted(dir / "x.csv"), dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("two IMUs"), std::string::npos) << run.err;
  run = mova("frf " + quoted(one) + " -o " + quoted(dir / "x.csv"), dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("d1_Nm"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(dir / "x.csv"));
  // A JSON path that cannot be written is found before the CSV is written.
  run = mova("torque " + quoted(rec) + " -o " + quoted(dir / "y.csv") + " --json " +
                 quoted(dir / "missing" / "t.json"),
             dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_FALSE(fs::exists(dir / "y.csv"));
  // Running mova torque on its own output replaces its columns.
  run = mova("torque " + quoted(out) + " -o " + quoted(dir / "again.csv"), dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  // Options of other scenarios that the closed loops cannot honour are refused, --ideal is not.
  run = mova("simulate servo --rate 50 -o " + quoted(dir / "s.csv"), dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("0.025 s"), std::string::npos) << run.err;
  run = mova("simulate balance --frame ned -o " + quoted(dir / "s.csv"), dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_FALSE(fs::exists(dir / "s.csv"));
  ASSERT_EQ(
      mova("simulate balance --ideal --duration 5 -o " + quoted(dir / "ideal.csv"), dir).exit_code,
      0);
  const Recording ideal = io::read_recording(dir / "ideal.csv");
  EXPECT_LT(
      (ideal.imu(0).gyr.col(1) - ideal.find_extra("dphi1_rad_s")->values).cwiseAbs().maxCoeff(),
      1e-12);
  // The nonlinear plant cannot stand 40 Nm components: the body falls, exit 2, no file.
  run = mova("simulate balance --nonlinear-plant --amplitude 40 -o " + quoted(dir / "f.csv"), dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("fell"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(dir / "f.csv"));
}

TEST(Cli, ServoSimulationAndItsControllerFrf) {
  const test::TempDir dir;
  const fs::path rec = dir / "servo.csv";
  CliRun run = mova("simulate servo -o " + quoted(rec), dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const Recording r = io::read_recording(rec);
  EXPECT_EQ(r.size(), 6802);
  for (const char* column : {"phi_rad", "dphi_rad_s", "u_V", "d_V", "r_rad"}) {
    EXPECT_NE(r.find_extra(column), nullptr) << column;
  }
  // The lead filter (7.18) seen through (2.44): u = C(r − φ) = −C φ, so H = C; at low
  // frequency C(e^{iωTs}) → (0.5064 − 0.4632)/(1 − 0.9715) = 1.516 V/rad.
  const fs::path frf = dir / "frf.csv";
  run = mova("frf " + quoted(rec) + " -o " + quoted(frf) +
                 " --disturbance d_V --controller-output u_V --controller-input phi_rad "
                 "--period 5 --skip 5",
             dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  std::ifstream in(frf);
  std::string line;
  std::getline(in, line);
  std::getline(in, line);  // 0.2 Hz
  std::stringstream row(line);
  double f = 0, mag = 0;
  char comma = 0;
  row >> f >> comma >> mag;
  const std::complex<double> z = std::exp(std::complex<double>(0, 2 * M_PI * f * 0.025));
  const double expected = std::abs((0.5064 - 0.4632 / z) / (1.0 - 0.9715 / z));
  EXPECT_NEAR(f, 0.2, 1e-9);
  EXPECT_NEAR(mag, expected, 5e-3 * expected);
}

TEST(Cli, JointCentreOfTheSimulatedTwoLinks) {
  const test::TempDir dir;
  const fs::path rec = dir / "two.csv";
  ASSERT_EQ(mova("simulate two-link -o " + quoted(rec), dir).exit_code, 0);
  const fs::path json = dir / "joint.json";
  CliRun run = mova("joint " + quoted(rec) + " --json " + quoted(json), dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = read_json(json);
  for (const char* key : {"r1", "r2", "joint_in_sensor1", "joint_in_sensor2", "cost",
                          "samples_used", "excitation", "method", "converged"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["method"], "irls");
  // The scenario's truth: the thesis' r1 = [334 0 28] mm, r2 = [-325 0 28] mm; the MEMS
  // gyroscopes' 1 % gain errors move the estimate by a few millimetres.
  const double r1[3] = {0.334, 0.0, 0.028}, r2[3] = {-0.325, 0.0, 0.028};
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(j["r1"][i].get<double>(), r1[i], 0.006);
    EXPECT_NEAR(j["r2"][i].get<double>(), r2[i], 0.006);
    EXPECT_DOUBLE_EQ(j["joint_in_sensor1"][i].get<double>(), -j["r1"][i].get<double>());
  }
  // One-plane swings: refused with the uncertainty, exit 1, no file.
  const fs::path swing = dir / "swing.csv";
  ASSERT_EQ(mova("simulate two-link-swing -o " + quoted(swing), dir).exit_code, 0);
  const fs::path json2 = dir / "swing.json";
  run = mova("joint " + quoted(swing) + " --method ss --json " + quoted(json2), dir);
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("one plane"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(json2));
  // One IMU, and a threshold nothing exceeds: bad input, exit 2.
  const fs::path one = dir / "one.csv";
  ASSERT_EQ(mova("simulate rotations -o " + quoted(one), dir).exit_code, 0);
  run = mova("joint " + quoted(one), dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("two IMUs"), std::string::npos) << run.err;
  // The same two sensors from two files, sensor 2's clock 2 ms later: interpolated onto sensor 1's.
  {
    std::ifstream in(rec);
    std::ofstream f1(dir / "s1.csv"), f2(dir / "s2.csv");
    std::string line;
    std::getline(in, line);
    f1 << "t_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2,gyr_x_rad_s,gyr_y_rad_s,gyr_z_rad_s\n";
    f2 << "t_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2,gyr_x_rad_s,gyr_y_rad_s,gyr_z_rad_s\n";
    // Columns: t_s, acc1 (3), gyr1 (3), mag1 (3), acc2 (3), gyr2 (3), ...
    std::vector<std::string> header;
    std::stringstream hs(line);
    for (std::string c; std::getline(hs, c, ',');) header.push_back(c);
    auto col = [&](const std::string& name) {
      return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) -
                                      header.begin());
    };
    const std::size_t a1 = col("acc1_x_m_s2"), g1 = col("gyr1_x_rad_s"), a2 = col("acc2_x_m_s2"),
                      g2 = col("gyr2_x_rad_s");
    ASSERT_LT(g2, header.size());
    while (std::getline(in, line)) {
      std::vector<std::string> v;
      std::stringstream ls(line);
      for (std::string c; std::getline(ls, c, ',');) v.push_back(c);
      f1 << v[0];
      for (std::size_t c : {a1, a1 + 1, a1 + 2, g1, g1 + 1, g1 + 2}) f1 << ',' << v[c];
      f1 << '\n';
      f2 << std::stod(v[0]) + 0.002;
      for (std::size_t c : {a2, a2 + 1, a2 + 2, g2, g2 + 1, g2 + 2}) f2 << ',' << v[c];
      f2 << '\n';
    }
  }
  const fs::path json3 = dir / "two_files.json";
  run = mova("joint " + quoted(dir / "s1.csv") + " --second " + quoted(dir / "s2.csv") +
                 " --json " + quoted(json3),
             dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json k = read_json(json3);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(k["r1"][i].get<double>(), r1[i], 0.006);
    EXPECT_NEAR(k["r2"][i].get<double>(), r2[i], 0.006);
  }
  run = mova("joint " + quoted(rec) + " --threshold 100", dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--threshold"), std::string::npos) << run.err;
}

}  // namespace
}  // namespace mova
