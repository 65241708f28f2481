// Gaps of one sensor, cropping and splitting from the command line: the defect seen on a public
// Sensor Logger export whose gyroscope and magnetometer stopped while the accelerometer ran on.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "cli_support.hpp"
#include "io/io_test_support.hpp"
#include "io/sensor_logger_fixture.hpp"
#include "mova/io/reader.hpp"
#include "mova/io/writer.hpp"
#include "mova/sim/scenarios.hpp"

namespace mova::test {
namespace {

// The "poses" scenario (89 s at 100 Hz) as a Sensor Logger export: the gyroscope is missing from
// 30 to 60 s and the magnetometer from 10 to 14 s and from 70 to 75 s.
sim::SimulatedRecording write_gapped_export(const std::filesystem::path& dir) {
  sim::ScenarioOptions so;
  so.rate_hz = 100.0;
  sim::SimulatedRecording sim = sim::simulate_scenario("poses", so);
  write_logger_export(dir, sim.recording, {{30.0, 60.0}}, {{10.0, 14.0}, {70.0, 75.0}});
  return sim;
}

TEST(CliGaps, InfoNamesTheSensorAndTheSpanOfEachGapInOneLinePerSensor) {
  TempDir dir;
  write_gapped_export(dir / "export");
  const CliRun run =
      mova("info " + quoted(dir / "export") + " --json " + quoted(dir / "info.json"), dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("gyr (Gyroscope.csv): 5902 samples, 100 Hz, regular, 1 gap(s), longest "
                         "30 s, 30 s in all: 30.000–60.000 s"),
            std::string::npos)
      << run.out;
  EXPECT_NE(run.out.find("mag (Magnetometer.csv): "), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("2 gap(s), longest 5 s, 9 s in all: 10.000–14.000 s, 70.000–75.000 s"),
            std::string::npos)
      << run.out;
  EXPECT_NE(run.out.find("acc (TotalAcceleration.csv): 8901 samples, 100 Hz, regular, no gaps"),
            std::string::npos)
      << run.out;
  const nlohmann::json info = read_json(dir / "info.json");
  const nlohmann::json& streams = info["timing"]["streams"];
  ASSERT_EQ(streams.size(), 3U);
  EXPECT_EQ(streams[1]["sensor"], "gyr");
  EXPECT_EQ(streams[1]["gap_count"], 1);
  EXPECT_NEAR(streams[1]["gaps"][0]["t_begin_s"].get<double>(), 30.0, 1e-9);
  EXPECT_NEAR(streams[1]["gaps"][0]["t_s"].get<double>(), 60.0, 1e-9);
  EXPECT_EQ(streams[2]["gaps"].size(), 2U);
}

TEST(CliGaps, ManyShortGapsAreSummarisedNotListedOneByOne) {
  // 86 gaps of 59 ms in a 100 Hz stream (what `mova info` listed one per line before).
  TempDir dir;
  sim::ScenarioOptions so;
  so.rate_hz = 100.0;
  const sim::SimulatedRecording sim = sim::simulate_scenario("static", so);
  std::vector<Hole> holes;
  // Each hole leaves out 5 samples: the steps around it are 60 ms.
  for (int i = 0; i < 86; ++i) holes.push_back({0.505 + 0.6 * i, 0.555 + 0.6 * i});
  write_logger_export(dir / "export", sim.recording, holes, {});
  const CliRun run = mova("info " + quoted(dir / "export"), dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("86 gap(s), longest 0.06 s, 5.16 s in all: 0.500–0.560 s, "
                         "1.100–1.160 s, 1.700–1.760 s and 83 more"),
            std::string::npos)
      << run.out;
  EXPECT_LT(std::count(run.out.begin(), run.out.end(), '\n'), 40) << run.out;
}

TEST(CliGaps, OrientRefusesAGyroscopeGapAndWithAllowGapsRestartsAfterIt) {
  TempDir dir;
  const sim::SimulatedRecording sim = write_gapped_export(dir / "export");
  CliRun run = mova("orient " + quoted(dir / "export") + " -o " + quoted(dir / "q.csv"), dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("Gyroscope.csv"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("from 30.000 s to 60.000 s"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("mova split --at-gaps"), std::string::npos) << run.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "q.csv"));

  run = mova("orient " + quoted(dir / "export") + " --allow-gaps --no-mag -o " +
                 quoted(dir / "q.csv") + " --json " + quoted(dir / "q.json"),
             dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json out = read_json(dir / "q.json");
  ASSERT_EQ(out["segments"].size(), 2U);
  EXPECT_NEAR(out["segments"][1]["t_begin_s"].get<double>(), 60.0, 0.011);
  // Rows inside the gap are left out: 8901 samples less the 2999 between 30 and 60 s.
  EXPECT_EQ(out["samples"], 8901 - 2999);
  const nlohmann::json& bias = out["final_gyr_bias_rad_s"];
  const Eigen::Vector3d true_bias = sim.truth.gyr_bias.bottomRows<1>().transpose();
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(bias[a].get<double>(), true_bias(a), 0.02) << a;
  }
  bool warned = false;
  for (const auto& w : out["warnings"]) {
    warned = warned ||
             w["message"].get<std::string>().find("restarted after a gap") != std::string::npos;
  }
  EXPECT_TRUE(warned) << out["warnings"];
}

// The same recording as one ordinary CSV and as a multi-rate file: acc and gyr on lines of their
// own (sharing stamps), mag at a fifth of the rate on lines of its own.
void write_multi_rate(const std::filesystem::path& path, const Recording& rec) {
  std::string text =
      "t_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2,gyr_x_rad_s,gyr_y_rad_s,gyr_z_rad_s,"
      "mag_x_uT,mag_y_uT,mag_z_uT\n";
  char line[256];
  const ImuSamples& imu = rec.imu();
  for (Eigen::Index k = 0; k < rec.size(); ++k) {
    const double t = rec.t_s(k);
    std::snprintf(line, sizeof line, "%.17g,%.17g,%.17g,%.17g,,,,,,\n", t, imu.acc(k, 0),
                  imu.acc(k, 1), imu.acc(k, 2));
    text += line;
    std::snprintf(line, sizeof line, "%.17g,,,,%.17g,%.17g,%.17g,,,\n", t, imu.gyr(k, 0),
                  imu.gyr(k, 1), imu.gyr(k, 2));
    text += line;
    if (k % 5 == 0) {
      std::snprintf(line, sizeof line, "%.17g,,,,,,,%.17g,%.17g,%.17g\n", t, imu.mag(k, 0),
                    imu.mag(k, 1), imu.mag(k, 2));
      text += line;
    }
  }
  write_text(path, text);
}

TEST(CliGaps, AMultiRateFileIsReadAsOneStreamPerSensor) {
  TempDir dir;
  const sim::SimulatedRecording sim = sim::simulate_scenario("rotations");
  io::write_recording_csv(dir / "single.csv", sim.recording);
  write_multi_rate(dir / "events.csv", sim.recording);

  const CliRun info = mova("info " + quoted(dir / "events.csv"), dir);
  ASSERT_EQ(info.exit_code, 0) << info.err;
  EXPECT_NE(info.out.find("mag (events.csv): "), std::string::npos) << info.out;
  EXPECT_NE(info.out.find(" 20 Hz, regular, no gaps"), std::string::npos) << info.out;
  EXPECT_NE(info.out.find("each sensor has lines of its own"), std::string::npos) << info.out;

  // The orientation from the multi-rate file (its magnetometer at 20 Hz, interpolated) matches
  // the one from every sample of the same recording.
  for (const char* name : {"single", "events"}) {
    const CliRun orient = mova("orient " + quoted(dir / (std::string(name) + ".csv")) + " -o " +
                                   quoted(dir / (std::string(name) + "_q.csv")),
                               dir);
    ASSERT_EQ(orient.exit_code, 0) << orient.err;
  }
  const Recording single = io::read_recording(dir / "single_q.csv");
  const Recording events = io::read_recording(dir / "events_q.csv");
  ASSERT_GE(events.size(), single.size() - 5);
  double worst_deg = 0.0;
  for (Eigen::Index k = 0; k < events.size(); ++k) {
    ASSERT_NEAR(events.t_s(k), single.t_s(k), 1e-9);
    double dot = 0.0;
    for (const char* q : {"qw", "qx", "qy", "qz"}) {
      dot += events.find_extra(q)->values(k) * single.find_extra(q)->values(k);
    }
    worst_deg = std::max(worst_deg, 2.0 * std::acos(std::min(1.0, std::abs(dot))) * 180.0 / M_PI);
  }
  EXPECT_LT(worst_deg, 1.0);
}

// A command that does not use the magnetometer loses nothing to its gaps: calibrate (Paper I
// uses acc and gyr) was refused, the gyroscope blamed for a gap only the magnetometer had.
TEST(CliGaps, AMagnetometerGapDoesNotStopACommandThatDoesNotUseIt) {
  TempDir dir;
  sim::ScenarioOptions so;
  so.rate_hz = 100.0;
  const sim::SimulatedRecording sim = sim::simulate_scenario("poses", so);
  write_logger_export(dir / "export", sim.recording, {}, {{40.0, 43.0}});
  const CliRun run = mova(
      "calibrate " + quoted(dir / "export") + " --allow-gaps --json " + quoted(dir / "cal.json"),
      dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(read_json(dir / "cal.json")["status"], "ok");
}

TEST(CliGaps, CropAroundTheGapsOrSplitAtThem) {
  TempDir dir;
  write_gapped_export(dir / "export");
  // A stretch without gaps needs no --allow-gaps.
  CliRun run = mova(
      "stats " + quoted(dir / "export") + " --from 15 --to 29 --json " + quoted(dir / "s.json"),
      dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NEAR(read_json(dir / "s.json")["from_s"].get<double>(), 15.0, 1e-9);
  EXPECT_NEAR(read_json(dir / "s.json")["to_s"].get<double>(), 29.0, 1e-9);
  run = mova("stats " + quoted(dir / "export") + " --from nan", dir);
  EXPECT_EQ(run.exit_code, 2) << run.out;

  run = mova("split " + quoted(dir / "export") + " --at-gaps -o " + quoted(dir / "parts"), dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  // Every sensor has data over 0–10, 14–30, 60–70 and 75–89 s.
  const double bounds[4][2] = {{0.0, 10.0}, {14.0, 30.0}, {60.0, 70.0}, {75.0, 89.0}};
  for (int i = 0; i < 4; ++i) {
    const auto part = dir / "parts" / ("export_part00" + std::to_string(i + 1) + ".csv");
    ASSERT_TRUE(std::filesystem::exists(part)) << run.out;
    const Recording rec = io::read_recording(part);  // no --allow-gaps needed any more
    EXPECT_NEAR(rec.t_s(0), bounds[i][0], 1e-9) << i;
    EXPECT_NEAR(rec.t_s(rec.size() - 1), bounds[i][1], 1e-9) << i;
    EXPECT_TRUE(rec.imu().gyr.allFinite());
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "parts" / "export_part005.csv"));
  // Nothing to split by, and a folder that is a file, are errors that write nothing.
  run = mova("split " + quoted(dir / "export") + " -o " + quoted(dir / "none"), dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(dir / "none"));
  run = mova("split " + quoted(dir / "export") + " --every 20 -o " + quoted(dir / "p2"), dir);
  EXPECT_EQ(run.exit_code, 2) << run.out;  // gaps, and not --at-gaps
  EXPECT_NE(run.err.find("gyr (Gyroscope.csv) has a gap of 30 s"), std::string::npos) << run.err;
  // The fix is split's own flag (split has no --allow-gaps), and no column is named.
  EXPECT_NE(run.err.find("cut at the gaps as well (--at-gaps)"), std::string::npos) << run.err;
  EXPECT_EQ(run.err.find("--allow-gaps"), std::string::npos) << run.err;
  EXPECT_EQ(run.err.find("column 'gyr'"), std::string::npos) << run.err;
  // A second split into the folder of the first would mix their pieces: refused.
  run = mova("split " + quoted(dir / "export") + " --at-gaps --every 5 -o " + quoted(dir / "parts"),
             dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("already holds 4 piece(s) of an earlier split (export_part001.csv, …)"),
            std::string::npos)
      << run.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "parts" / "export_part005.csv"));
}

}  // namespace
}  // namespace mova::test
