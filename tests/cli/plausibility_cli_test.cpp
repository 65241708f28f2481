// End-to-end: the plausibility warnings appear in each command's summary and in its JSON, with
// their code and the flag that fixes them.

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli/cli_support.hpp"
#include "test_support.hpp"

namespace mova {
namespace {

namespace fs = std::filesystem;
using test::CliRun;
using test::mova;
using test::quoted;
using test::read_json;
using test::slurp;

const nlohmann::json* warning_with_code(const nlohmann::json& j, const std::string& code) {
  for (const auto& w : j["warnings"]) {
    if (w.is_object() && w["code"] == code) return &w;
  }
  return nullptr;
}

// The simulated rotations (rad/s), and a copy whose header claims deg/s: the reader divides
// every gyroscope value by 57.3, a mistake seen in real exports that no check caught.
struct Recordings {
  fs::path right, mislabelled;
};
Recordings simulate_rotations(const test::TempDir& dir) {
  Recordings r{dir / "rotations.csv", dir / "mislabelled.csv"};
  EXPECT_EQ(mova("simulate rotations --seed 3 -o " + quoted(r.right), dir).exit_code, 0);
  std::string text = slurp(r.right);
  for (const char* axis : {"x", "y", "z"}) {
    const std::string from = std::string("gyr_") + axis + "_rad_s";
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << text.substr(0, 200);
    if (at != std::string::npos)
      text.replace(at, from.size(), std::string("gyr_") + axis + "_deg_s");
  }
  std::ofstream(r.mislabelled, std::ios::binary) << text;
  return r;
}

TEST(CliPlausibility, AGyroscopeInRadPerSecondLabelledDegreesIsNamedByInfoAndOrient) {
  const test::TempDir dir;
  const Recordings rec = simulate_rotations(dir);

  CliRun run = mova("info " + quoted(rec.mislabelled) + " --json " + quoted(dir / "i.json"), dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("[gyr_unit_mismatch]"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("--gyr-unit rad_s"), std::string::npos) << run.out;
  const nlohmann::json info = read_json(dir / "i.json");
  const nlohmann::json* w = warning_with_code(info, "gyr_unit_mismatch");
  ASSERT_NE(w, nullptr) << info["warnings"].dump();
  EXPECT_EQ((*w)["flag"], "--gyr-unit");
  EXPECT_EQ((*w)["value"], "rad_s");

  run = mova("orient " + quoted(rec.mislabelled) + " -o " + quoted(dir / "q.csv") + " --json " +
                 quoted(dir / "o.json"),
             dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("[gyr_unit_mismatch]"), std::string::npos) << run.out;
  const nlohmann::json orient = read_json(dir / "o.json");
  EXPECT_NE(warning_with_code(orient, "gyr_unit_mismatch"), nullptr) << orient["warnings"].dump();
  // Every entry has a code and a sentence, the filter's own warnings included.
  for (const auto& entry : orient["warnings"]) {
    EXPECT_TRUE(entry["code"].is_string()) << entry.dump();
    EXPECT_TRUE(entry["message"].is_string()) << entry.dump();
  }

  // The same file with the right unit given: no warning about the gyroscope.
  run = mova(
      "info " + quoted(rec.mislabelled) + " --gyr-unit rad_s --json " + quoted(dir / "fixed.json"),
      dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.out.find("[gyr_unit_mismatch]"), std::string::npos) << run.out;
  EXPECT_TRUE(read_json(dir / "fixed.json")["warnings"].empty());
}

TEST(CliPlausibility, ACorrectRecordingHasAnEmptyWarningsArray) {
  const test::TempDir dir;
  const Recordings rec = simulate_rotations(dir);
  for (const std::string cmd : {"info", "stats"}) {
    const CliRun run =
        mova(cmd + " " + quoted(rec.right) + " --json " + quoted(dir / "j.json"), dir);
    ASSERT_EQ(run.exit_code, 0) << run.err;
    EXPECT_EQ(run.out.find("warnings:"), std::string::npos) << cmd << "\n" << run.out;
    const nlohmann::json j = read_json(dir / "j.json");
    ASSERT_TRUE(j["warnings"].is_array()) << cmd;
    EXPECT_TRUE(j["warnings"].empty()) << cmd << " " << j["warnings"].dump();
  }
}

TEST(CliPlausibility, AnAccelerometerInMetresPerSecondSquaredReadAsG) {
  const test::TempDir dir;
  const Recordings rec = simulate_rotations(dir);
  const CliRun run =
      mova("stats " + quoted(rec.right) + " --acc-unit g --json " + quoted(dir / "s.json"), dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("[acc_norm_off]"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("--acc-unit m_s2"), std::string::npos) << run.out;
  const nlohmann::json stats = read_json(dir / "s.json");
  const nlohmann::json* w = warning_with_code(stats, "acc_norm_off");
  ASSERT_NE(w, nullptr);
  EXPECT_EQ((*w)["value"], "m_s2");
}

TEST(CliPlausibility, StatsAllanOnMovingDataIsFlagged) {
  const test::TempDir dir;
  const fs::path rec = dir / "moving.csv";
  ASSERT_EQ(mova("simulate random-motion -o " + quoted(rec), dir).exit_code, 0);
  const CliRun run =
      mova("stats " + quoted(rec) + " --allan --json " + quoted(dir / "s.json"), dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("[allan_moving]"), std::string::npos) << run.out;
  const nlohmann::json j = read_json(dir / "s.json");
  EXPECT_NE(warning_with_code(j, "allan_moving"), nullptr) << j["warnings"].dump();
  EXPECT_NE(warning_with_code(j, "allan_short"), nullptr) << j["warnings"].dump();
}

TEST(CliPlausibility, JointNamesEachImuWhoseAccelerometerIsInTheWrongUnit) {
  const test::TempDir dir;
  const fs::path rec = dir / "two-link.csv";
  ASSERT_EQ(mova("simulate two-link -o " + quoted(rec), dir).exit_code, 0);
  const CliRun run =
      mova("joint " + quoted(rec) + " --acc-unit g --json " + quoted(dir / "j.json"), dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("[acc_norm_off] IMU 1:"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("[acc_norm_off] IMU 2:"), std::string::npos) << run.out;
  const nlohmann::json j = read_json(dir / "j.json");
  int flagged = 0;
  for (const auto& w : j["warnings"]) {
    if (w["code"] == "acc_norm_off" && w["value"] == "m_s2") ++flagged;
  }
  EXPECT_EQ(flagged, 2) << j["warnings"].dump();
}

}  // namespace
}  // namespace mova
