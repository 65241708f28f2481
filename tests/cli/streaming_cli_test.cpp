// mova info and mova stats read their input in blocks (apps/mova/streamed_input.hpp): the same
// JSON whatever the block size, with a gap, a saturated run and a rest segment that span block
// edges reported once. MOVA_BLOCK_SAMPLES makes a short file span many blocks.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <string>

#include "cli_support.hpp"
#include "io/sensor_logger_fixture.hpp"
#include "mova/sim/scenarios.hpp"

namespace mova::test {
namespace {

// 100 Hz for 120 s: at rest but for turns at 20–30 s and 60–70 s, a 0.5 s gap after sample
// 3000 (the edge of blocks of 1000), acc_x clipped at 40 m/s² on samples 4995–5004 (across
// the edge at 5000).
void write_recording(const std::filesystem::path& path) {
  std::mt19937 rng(12);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::ofstream out(path);
  out << "t_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2,gyr_x_rad_s,gyr_y_rad_s,gyr_z_rad_s\n";
  for (int k = 0; k < 12000; ++k) {
    const double t = 0.01 * k + (k >= 3001 ? 0.5 : 0.0);
    const bool turning = (t >= 20.0 && t < 30.0) || (t >= 60.0 && t < 70.0);
    const double rate = turning ? 0.8 : 0.0;
    double ax = 0.02 * noise(rng) + (turning ? std::sin(7.0 * t) : 0.0);
    if (k >= 4995 && k < 5005) ax = 40.0;
    char line[200];
    std::snprintf(line, sizeof line, "%.3f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f\n", t, ax,
                  0.02 * noise(rng), 9.81 + 0.02 * noise(rng), rate + 0.003 * noise(rng),
                  0.003 * noise(rng), 0.01 + 0.003 * noise(rng));
    out << line;
  }
}

// The command with the whole file as one block, and with blocks of `block` samples.
std::pair<nlohmann::json, nlohmann::json> both(const std::string& args, const TempDir& dir,
                                               const char* block) {
  const CliRun one = mova(args + " --json " + quoted(dir / "one.json"), dir);
  EXPECT_EQ(one.exit_code, 0) << one.err;
  setenv("MOVA_BLOCK_SAMPLES", block, 1);
  const CliRun many = mova(args + " --json " + quoted(dir / "many.json"), dir);
  unsetenv("MOVA_BLOCK_SAMPLES");
  EXPECT_EQ(many.exit_code, 0) << many.err;
  return {read_json(dir / "one.json"), read_json(dir / "many.json")};
}

TEST(CliStreaming, InfoIsTheSameInBlocksWithEdgesSpanned) {
  TempDir dir;
  write_recording(dir / "rec.csv");
  for (const char* block : {"1000", "7"}) {
    SCOPED_TRACE(std::string("blocks of ") + block);
    const auto [one, many] = both("info " + quoted(dir / "rec.csv"), dir, block);
    EXPECT_EQ(one, many);
    // The gap across the block edge, once, where it was written.
    const auto& gaps = many["timing"]["gaps"];
    ASSERT_EQ(gaps.size(), 1u) << many["timing"].dump();
    EXPECT_EQ(gaps[0]["sample"], 3001);
    EXPECT_NEAR(gaps[0]["duration_s"].get<double>(), 0.51, 1e-9);
    // The clipped run across the edge at 5000, once.
    const auto& runs = many["timing"]["saturation"];
    ASSERT_EQ(runs.size(), 1u) << many["timing"].dump();
    EXPECT_EQ(runs[0]["first_sample"], 4995);
    EXPECT_EQ(runs[0]["samples"], 10);
    // Rest on 0–20 s, 30–60 s (the clipped knock may split it) and 70–120.49 s.
    const auto& segments = many["stationary"][0]["segments"];
    ASSERT_GE(segments.size(), 3u) << many["stationary"].dump();
    EXPECT_NEAR(segments.back()["end_s"].get<double>(), 120.49, 0.02);
  }
}

TEST(CliStreaming, StatsIsTheSameInBlocks) {
  TempDir dir;
  write_recording(dir / "rec.csv");
  const auto [one, many] = both("stats --allow-gaps " + quoted(dir / "rec.csv"), dir, "1000");
  EXPECT_EQ(one, many);
  // The gyroscope bias (3.30) over the longest rest (70–120 s): the 0.01 rad/s built in.
  const auto& bias = many["imus"][0]["gyroscope_bias"];
  ASSERT_TRUE(bias.is_object()) << many.dump();
  EXPECT_NEAR(bias["mean"][2].get<double>(), 0.01, 0.0005);
  EXPECT_GT(bias["segment"]["begin_s"].get<double>(), 70.0);
  // Whole-file statistics: 12000 samples.
  EXPECT_EQ(many["imus"][0]["acc"]["samples"], 12000);
  // With --allan on a stretch without the gap (cropped on reading), blocks of 1000.
  const auto [allan_one, allan_many] =
      both("stats --allan --from 31 " + quoted(dir / "rec.csv"), dir, "1000");
  EXPECT_EQ(allan_one, allan_many);
  EXPECT_TRUE(allan_many["allan"].contains("gyr_z"));
}

TEST(CliStreaming, SamplesLeftOutForASensorsGapAreNotedOnceAcrossBlocks) {
  // The "poses" scenario as a Sensor Logger export with the magnetometer missing 10–14 s and
  // 70–75 s: info leaves those samples out, blocks of 1000 or not.
  TempDir dir;
  sim::ScenarioOptions so;
  so.rate_hz = 100.0;
  const sim::SimulatedRecording sim = sim::simulate_scenario("poses", so);
  write_logger_export(dir / "export", sim.recording, {}, {{10.0, 14.0}, {70.0, 75.0}});
  const auto [one, many] = both("info " + quoted(dir / "export"), dir, "1000");
  EXPECT_EQ(one["notes"], many["notes"]);
  EXPECT_EQ(one["samples"], many["samples"]);
  // Not the stationary segments: their window is set from the first block's rate (100 Hz)
  // with blocks of 1000, from the whole recording's mean rate (lowered by the samples left
  // out) as one block.
  EXPECT_EQ(one["timing"]["gaps"], many["timing"]["gaps"]);
  EXPECT_EQ(one["timing"]["saturation"], many["timing"]["saturation"]);
  bool noted = false;
  for (const auto& note : many["notes"]) {
    const std::string text = note.get<std::string>();
    if (text.find("has a gap of its own") != std::string::npos) {
      noted = true;
      EXPECT_NE(text.find("mag"), std::string::npos) << text;
    }
  }
  EXPECT_TRUE(noted) << many["notes"].dump();
}

}  // namespace
}  // namespace mova::test
