// io::FileTransaction: several outputs renamed into place only when all are written, and the
// temporaries of killed runs removed (a killed run must not leave a half-written output).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "io_test_support.hpp"
#include "mova/core/error.hpp"
#include "mova/io/writer.hpp"
#include "test_support.hpp"

namespace mova::io {
namespace {

namespace fs = std::filesystem;
using test::read_bytes;
using test::TempDir;
using test::write_text;

// The PID of a process that has ended (and been reaped), so that no process has it for now.
pid_t ended_process() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  int status = 0;
  ::waitpid(child, &status, 0);
  return child;
}

std::size_t entries(const fs::path& folder) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(folder)) ++n;
  return n;
}

TEST(FileTransaction, AllOutputsAppearTogether) {
  const TempDir dir;
  write_text(dir / "b.json", "old\n");
  FileTransaction transaction;
  transaction.add(dir / "a.csv", "t_s\n0\n");
  transaction.add(dir / "b.json", "{}\n");
  EXPECT_FALSE(fs::exists(dir / "a.csv"));  // nothing before commit
  transaction.commit();
  EXPECT_EQ(read_bytes(dir / "a.csv"), "t_s\n0\n");
  EXPECT_EQ(read_bytes(dir / "b.json"), "{}\n");
  EXPECT_EQ(entries(dir.path()), 2u);  // no temporary left
  EXPECT_TRUE(transaction.files().empty());
}

TEST(FileTransaction, WhenOneOutputCannotBeWrittenNoneIsWritten) {
  const TempDir dir;
  write_text(dir / "first.csv", "the old first\n");
  FileTransaction transaction;
  transaction.add(dir / "first.csv", "the new first\n");
  // A folder that does not exist: the second temporary cannot be created (also as root, who
  // may write into read-only folders).
  transaction.add(dir / "missing" / "second.json", "{}\n");
  const std::string message = test::input_error_message([&] { transaction.commit(); });
  EXPECT_NE(message.find("second.json"), std::string::npos) << message;
  EXPECT_EQ(read_bytes(dir / "first.csv"), "the old first\n");
  EXPECT_FALSE(fs::exists(dir / "missing"));
  EXPECT_EQ(entries(dir.path()), 1u);  // first.csv only: its temporary was removed
}

TEST(FileTransaction, TemporariesOfEndedProcessesAreRemoved) {
  const TempDir dir;
  const pid_t ended = ended_process();
  const std::string mine = std::to_string(::getpid());
  const std::string dead = std::to_string(ended);
  const fs::path stale = dir / (".out.json.tmp-" + dead + "-0");
  const fs::path live = dir / (".out.json.tmp-" + mine + "-7");      // this process: running
  const fs::path other = dir / (".other.json.tmp-" + dead + "-0");   // another output's
  const fs::path not_ours = dir / (".out.json.tmp-" + dead + "-x");  // not the pattern
  for (const fs::path& p : {stale, live, other, not_ours}) write_text(p, "partial");
  write_json(dir / "out.json", nlohmann::json::object());
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_TRUE(fs::exists(live));
  EXPECT_TRUE(fs::exists(other));
  EXPECT_TRUE(fs::exists(not_ours));
  EXPECT_EQ(read_bytes(dir / "out.json"), "{}\n");
  EXPECT_EQ(remove_stale_temporaries(dir / "other.json"), 1);
  EXPECT_FALSE(fs::exists(other));
}

TEST(FileTransaction, AShortenedTemporaryNameIsRecognisedToo) {
  const TempDir dir;
  // "." + name + ".tmp-PID-N" longer than NAME_MAX (255): the name part is cut to fit.
  const std::string name(250, 'n');
  const std::string suffix = ".tmp-" + std::to_string(ended_process()) + "-3";
  const std::string stale = ("." + name).substr(0, 255 - suffix.size()) + suffix;
  ASSERT_EQ(stale.size(), 255u);
  write_text(dir / stale, "partial");
  write_file_atomically(dir / name, "x");
  EXPECT_FALSE(fs::exists(dir / stale));
  EXPECT_EQ(entries(dir.path()), 1u);
}

}  // namespace
}  // namespace mova::io
