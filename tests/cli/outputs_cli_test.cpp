// The outputs of every command as one transaction, non-finite results, and the messages of
// bad input: each test reproduces a defect that was seen on real recordings.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli/cli_support.hpp"
#include "io/io_test_support.hpp"
#include "test_support.hpp"

namespace mova {
namespace {

namespace fs = std::filesystem;

using test::CliRun;
using test::mova;
using test::quoted;
using test::slurp;

using test::write_text;

// A short recording with a time column and all three sensors.
fs::path simulated_recording(const test::TempDir& dir) {
  const fs::path rec = dir / "rec.csv";
  EXPECT_EQ(mova("simulate rotations -o " + quoted(rec), dir).exit_code, 0);
  return rec;
}

// Every command that reads REC and writes a file, with the output named `out` (and, where the
// command has two outputs, the other in `other`).
std::vector<std::string> commands_writing(const fs::path& rec, const fs::path& out,
                                          const fs::path& other, const fs::path& cal) {
  const std::string r = quoted(rec);
  const std::string o = quoted(out);
  const std::string x = quoted(other);
  return {
      "info " + r + " --json " + o,
      "stats " + r + " --json " + o,
      "resample " + r + " --rate 50 -o " + o,
      "orient " + r + " -o " + o + " --json " + x,
      "orient " + r + " -o " + x + " --json " + o,
      "tremor " + r + " --json " + o + " -o " + x,
      "tremor compare " + r + " " + r + " --json " + o,
      "calibrate " + r + " --json " + o,
      "apply-calibration " + r + " " + quoted(cal) + " -o " + o,
      "joint " + r + " --json " + o,
      "torque " + r + " -o " + o + " --json " + x,
      "frf " + r + " -o " + o + " --json " + x,
      "identify --train " + r + " --input acc_x --output acc_y --na 2 --nb 2 --json " + o,
      "identify --train " + r + " --validate " + x +
          " --input acc_x --output acc_y --na 2 --nb 2 --json " + quoted(cal) + " -o " + o,
      "simulate-model " + quoted(cal) + " " + r + " -o " + o,
  };
}

TEST(CliOutputs, AnOutputThatIsTheInputIsRefusedAndTheInputKept) {
  const test::TempDir dir;
  const fs::path rec = simulated_recording(dir);
  const std::string before = slurp(rec);
  // The same file by another spelling, and through a hard link.
  const fs::path spelled = dir / "sub" / ".." / "rec.csv";
  fs::create_directory(dir / "sub");
  fs::create_hard_link(rec, dir / "link.csv");
  for (const fs::path& same : {rec, spelled, dir / "link.csv"}) {
    for (const std::string& command :
         commands_writing(rec, same, dir / "other.out", dir / "cal.json")) {
      const CliRun run = mova(command, dir);
      EXPECT_EQ(run.exit_code, 2) << command << "\n" << run.err;
      EXPECT_NE(run.err.find("would overwrite the input"), std::string::npos) << command << "\n"
                                                                              << run.err;
      EXPECT_EQ(slurp(rec), before) << command;
      EXPECT_FALSE(fs::exists(dir / "other.out")) << command;
    }
  }
}

TEST(CliOutputs, TwoOutputsOfOneNameAreRefused) {
  const test::TempDir dir;
  const fs::path rec = simulated_recording(dir);
  const fs::path out = dir / "x.out";
  for (const std::string& command :
       {"orient " + quoted(rec) + " -o " + quoted(out) + " --json " + quoted(out),
        "tremor " + quoted(rec) + " -o " + quoted(out) + " --json " + quoted(dir / "." / "x.out"),
        "simulate rotations -o " + quoted(out) + " --json " + quoted(out)}) {
    const CliRun run = mova(command, dir);
    EXPECT_EQ(run.exit_code, 2) << command << "\n" << run.err;
    EXPECT_NE(run.err.find("are the same file"), std::string::npos) << run.err;
    EXPECT_FALSE(fs::exists(out)) << command;
  }
}

TEST(CliOutputs, ASecondOutputThatCannotBeWrittenLeavesNoFirstOutput) {
  const test::TempDir dir;
  const fs::path rec = simulated_recording(dir);
  fs::create_directory(dir / "a_folder");
  const fs::path first = dir / "q.csv";
  // A folder as the second output: found before anything is computed or written.
  CliRun run =
      mova("orient " + quoted(rec) + " -o " + quoted(first) + " --json " + quoted(dir / "a_folder"),
           dir);
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find("is a folder"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(first));
  run = mova(
      "simulate rotations -o " + quoted(first) + " --json " + quoted(dir / "missing" / "s.json"),
      dir);
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find("does not exist or is not writable"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(first));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()),
            4);  // rec.csv, a_folder, stdout, stderr and nothing else
}

TEST(CliOutputs, ATinyRateGivesNoNaNQuaternionsButExitOne) {
  const test::TempDir dir;
  const fs::path rec = dir / "no_time.csv";
  std::string text = "acc_x_m_s2,acc_y_m_s2,acc_z_m_s2,gyr_x_rad_s,gyr_y_rad_s,gyr_z_rad_s\n";
  for (int k = 0; k < 200; ++k) text += "0.1,0.2,9.8,0.01,0.02,0.03\n";
  write_text(rec, text);
  const fs::path q = dir / "q.csv";
  CliRun run = mova("orient " + quoted(rec) + " --rate 100 --no-mag -o " + quoted(q), dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;  // the same file at a sensible rate
  fs::remove(q);
  run = mova("orient " + quoted(rec) + " --rate 1e-300 --no-mag -o " + quoted(q) + " --json " +
                 quoted(dir / "q.json"),
             dir);
  EXPECT_EQ(run.exit_code, 1) << run.err;
  EXPECT_NE(run.err.find("not finite"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("--rate"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(q));
  EXPECT_FALSE(fs::exists(dir / "q.json"));
}

TEST(CliOutputs, TorqueWithAHugeLambdaGivesExitOneAndNoFile) {
  const test::TempDir dir;
  const fs::path rec = dir / "balance.csv";
  ASSERT_EQ(mova("simulate balance --duration 20 -o " + quoted(rec), dir).exit_code, 0);
  const fs::path out = dir / "t.csv";
  const CliRun run = mova("torque " + quoted(rec) + " --lambda 1e300 -o " + quoted(out) +
                              " --json " + quoted(dir / "t.json"),
                          dir);
  EXPECT_EQ(run.exit_code, 1) << run.err;
  EXPECT_NE(run.err.find("not finite"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("--lambda"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(dir / "t.json"));
}

TEST(CliOutputs, StaleTemporariesOfAKilledRunAreRemoved) {
  const test::TempDir dir;
  const fs::path rec = simulated_recording(dir);
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ::waitpid(child, nullptr, 0);
  const fs::path stale = dir / (".info.json.tmp-" + std::to_string(child) + "-0");
  write_text(stale, "{\"half");
  const CliRun run = mova("info " + quoted(rec) + " --json " + quoted(dir / "info.json"), dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_TRUE(fs::exists(dir / "info.json"));
}

TEST(CliMessages, NumericOptionsSayWhatIsWrongBriefly) {
  const test::TempDir dir;
  const fs::path rec = simulated_recording(dir);
  // CLI11's range check printed the limits of a double, 309 digits each.
  CliRun run = mova("info " + quoted(rec) + " --rate abc", dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("'abc' is not a finite number > 0"), std::string::npos) << run.err;
  EXPECT_LT(run.err.size(), 300u) << run.err;
  run = mova("stats " + quoted(rec) + " --from nan", dir);
  EXPECT_EQ(run.exit_code, 2) << run.out;
  EXPECT_NE(run.err.find("'nan' is not a finite number"), std::string::npos) << run.err;
  run = mova("torque " + quoted(rec) + " -o " + quoted(dir / "t.csv") + " --lambda inf", dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("'inf' is not a finite number >= 0"), std::string::npos) << run.err;
}

TEST(CliMessages, ARateOfOneE300IsReportedAsANumber) {
  const test::TempDir dir;
  const fs::path rec = simulated_recording(dir);
  for (const std::string& command :
       {"resample " + quoted(rec) + " --rate 1e300 -o " + quoted(dir / "r.csv"),
        "stats " + quoted(rec) + " --resample --rate 1e300"}) {
    const CliRun run = mova(command, dir);
    EXPECT_EQ(run.exit_code, 2) << command << "\n" << run.err;
    EXPECT_EQ(run.err.find("-9223372036854775808"), std::string::npos) << run.err;
    EXPECT_NE(run.err.find("Fix"), std::string::npos) << run.err;
  }
}

TEST(CliMessages, AHugeCellIsNotEchoedWhole) {
  const test::TempDir dir;
  const fs::path rec = dir / "huge.csv";
  write_text(rec, "t_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2\n0,0,0,9.8\n0.01," +
                      std::string(std::size_t{32} << 20, 'x') + ",0,9.8\n");
  CliRun run = mova("info " + quoted(rec), dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_LT(run.err.size(), 800u) << run.err.substr(0, 400);
  EXPECT_NE(run.err.find("--max-cell-bytes"), std::string::npos) << run.err.substr(0, 400);
  run = mova("info " + quoted(rec) + " --max-cell-bytes 40000000", dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_LT(run.err.size(), 800u) << run.err.substr(0, 400);
  EXPECT_NE(run.err.find("non-numeric value 'xxxxxxxx"), std::string::npos)
      << run.err.substr(0, 400);
  EXPECT_NE(run.err.find("(33554432 bytes)"), std::string::npos) << run.err.substr(0, 400);
}

// `text` with the field `column` (1-based) of line `line` (1-based) replaced by `value`.
std::string with_cell(const std::string& text, int line, int column, const std::string& value) {
  std::istringstream in(text);
  std::string out;
  int number = 0;
  for (std::string row; std::getline(in, row);) {
    if (++number == line) {
      std::size_t begin = 0;
      for (int c = 1; c < column; ++c) begin = row.find(',', begin) + 1;
      const std::size_t end = row.find(',', begin);
      row.replace(begin, end == std::string::npos ? std::string::npos : end - begin, value);
    }
    out += row + "\n";
  }
  return out;
}

TEST(CliMessages, ANonFiniteCellInTheFrfColumnsNamesTheFileAndTheSample) {
  const test::TempDir dir;
  const fs::path rec = dir / "balance.csv";
  ASSERT_EQ(mova("simulate balance --duration 60 -o " + quoted(rec), dir).exit_code, 0);
  // d1_Nm is column 20 of the balance recording (docs/file-formats.md); line 102 is sample 100.
  const std::string header = slurp(rec).substr(0, slurp(rec).find('\n'));
  ASSERT_NE(header.find(",d1_Nm,"), std::string::npos) << header;
  const fs::path bad = dir / "bad.csv";
  write_text(bad, with_cell(slurp(rec), 102, 20, "nan"));
  const CliRun run = mova("frf " + quoted(bad) + " -o " + quoted(dir / "f.csv"), dir);
  EXPECT_EQ(run.exit_code, 2);
  // Before: "(column 20, sample 100)" without the file, read as a line number.
  EXPECT_NE(run.err.find(bad.string() + " (column 'd1_Nm', sample 100)"), std::string::npos)
      << run.err;
  EXPECT_NE(run.err.find("at t = 1 s"), std::string::npos) << run.err;  // 100 Hz
  EXPECT_FALSE(fs::exists(dir / "f.csv"));
}

TEST(CliMessages, AnOverflowingTremorSampleIsNamedAtItsOwnSample) {
  const test::TempDir dir;
  const fs::path rec = simulated_recording(dir);
  const fs::path bad = dir / "bad.csv";
  // Line 50 is sample 48; column 2 is acc_x.
  write_text(bad, with_cell(slurp(rec), 50, 2, "1e300"));
  const CliRun run = mova("tremor " + quoted(bad) + " --json " + quoted(dir / "t.json"), dir);
  EXPECT_EQ(run.exit_code, 2);
  // Before: "(sample 0): the ordinates has a non-finite value (inf)", from a spectrum's bins.
  EXPECT_NE(run.err.find(bad.string() + " (column 'acc_x', sample 48)"), std::string::npos)
      << run.err;
  EXPECT_NE(run.err.find("1e+300 is too large"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(dir / "t.json"));
}

TEST(CliMessages, LibraryMessagesNameTheCliFlags) {
  const test::TempDir dir;
  const fs::path rec = dir / "no_time.csv";
  write_text(rec, "acc_x_m_s2,acc_y_m_s2,acc_z_m_s2\n0,0,9.8\n0,0,9.8\n");
  const CliRun run = mova("info " + quoted(rec), dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("no time column"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("(--column)"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("(--rate)"), std::string::npos) << run.err;
  EXPECT_EQ(run.err.find("ReadOptions::"), std::string::npos) << run.err;
}

// The same for messages of the orientation and tremor areas (their members, mapped by
// kFlagOfMember in apps/mova/report.cpp).
TEST(CliMessages, OrientationAndTremorMessagesNameTheCliFlags) {
  const test::TempDir dir;
  const fs::path rec = dir / "acc_only.csv";
  std::string text = "t_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2\n";
  for (int k = 0; k < 400; ++k) {
    text += std::to_string(k / 50.0) + ",0.01," + std::to_string(0.02 * std::sin(k)) + ",9.81\n";
  }
  write_text(rec, text);
  const CliRun orient = mova("orient " + quoted(rec) + " -o " + quoted(dir / "q.csv"), dir);
  EXPECT_EQ(orient.exit_code, 2);
  EXPECT_NE(orient.err.find("(--column, e.g. GyroX=gyr_x_rad_s)"), std::string::npos) << orient.err;
  EXPECT_EQ(orient.err.find("Options::"), std::string::npos) << orient.err;

  const CliRun tremor = mova("tremor " + quoted(rec) + " --band 3:40", dir);
  EXPECT_EQ(tremor.exit_code, 2);
  EXPECT_NE(tremor.err.find("above the Nyquist frequency"), std::string::npos) << tremor.err;
  EXPECT_NE(tremor.err.find("(--band)"), std::string::npos) << tremor.err;
  EXPECT_EQ(tremor.err.find("Options::"), std::string::npos) << tremor.err;
}

}  // namespace
}  // namespace mova
