// Hard limits of the readers (no input may exhaust memory or time): a small .gz that inflates to
// gigabytes stops at ReadOptions::max_decompressed_bytes, a cell longer than
// ReadOptions::max_cell_bytes is refused without being copied into the message, and a header of
// many columns is read in linear time.
#include <gtest/gtest.h>
#include <zlib.h>

#include <ctime>
#include <string>
#include <vector>

#include "io_test_support.hpp"
#include "mova/core/error.hpp"
#include "mova/io/reader.hpp"
#include "test_support.hpp"

namespace mova::io {
namespace {

using test::input_error_message;
using test::TempDir;
using test::write_text;

constexpr const char* kHeader = "t_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2\n";

// Processor time, not wall-clock time: the bounds below must hold on a loaded machine too.
double cpu_seconds_since(std::clock_t start) {
  return static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC;
}

// A header line and then `bytes` bytes of `pattern` repeated, gzip-compressed.
void write_gzip_bomb(const std::filesystem::path& path, const std::string& pattern,
                     std::size_t bytes) {
  gzFile file = gzopen(path.c_str(), "wb6");
  ASSERT_NE(file, nullptr);
  ASSERT_GT(gzputs(file, kHeader), 0);
  std::string block;
  while (block.size() < (std::size_t{1} << 20)) block += pattern;
  block.resize(std::size_t{1} << 20);
  for (std::size_t written = 0; written < bytes; written += block.size()) {
    ASSERT_EQ(gzwrite(file, block.data(), static_cast<unsigned>(block.size())),
              static_cast<int>(block.size()));
  }
  ASSERT_EQ(gzclose(file), Z_OK);
}

TEST(ReadLimits, AGzipBombStopsAtTheDecompressedSizeLimit) {
  const TempDir dir;
  const auto path = dir / "bomb.csv.gz";
  // 200 MiB of valid-looking rows ("0,0,0,9.8"; every row the same) in about 1 MB.
  write_gzip_bomb(path, "0,0,0,9.8\n", std::size_t{200} << 20);
  ASSERT_LT(std::filesystem::file_size(path), std::uintmax_t{4} << 20);
  ReadOptions options;
  options.max_decompressed_bytes = std::uint64_t{8} << 20;
  const std::clock_t start = std::clock();
  const std::string message =
      input_error_message([&] { static_cast<void>(read_recording(path, options)); });
  const double elapsed_s = cpu_seconds_since(start);
  EXPECT_NE(message.find(path.string()), std::string::npos) << message;
  EXPECT_NE(message.find("inflates to more than 8388608 bytes"), std::string::npos) << message;
  EXPECT_NE(message.find("ReadOptions::max_decompressed_bytes"), std::string::npos) << message;
  // Inflating 8 MiB takes milliseconds; inflating all 200 MiB and parsing it takes seconds.
  EXPECT_LT(elapsed_s, 1.0);
}

TEST(ReadLimits, AGzipOfZeroBytesIsRefusedAtTheFirstOne) {
  const TempDir dir;
  const auto path = dir / "zeros.csv.gz";
  write_gzip_bomb(path, std::string(1, '\0'), std::size_t{64} << 20);
  const std::clock_t start = std::clock();
  const std::string message = input_error_message([&] { static_cast<void>(read_recording(path)); });
  EXPECT_LT(cpu_seconds_since(start), 0.5);  // one block inflated, not 64 MiB
  EXPECT_NE(message.find(path.string()), std::string::npos) << message;
  // The header "t_s,…\n" is 37 bytes: the first zero is byte 37 of the content.
  EXPECT_NE(message.find("binary data, not text (a zero byte at byte 37 of its content)"),
            std::string::npos)
      << message;
}

TEST(ReadLimits, TheDecompressedSizeLimitIsInclusive) {
  const TempDir dir;
  const auto path = dir / "small.csv.gz";
  const std::string text = std::string(kHeader) + "0,0,0,9.8\n0.01,0,0,9.8\n0.02,0,0,9.8\n";
  test::write_gz(path, text);
  ReadOptions options;
  options.max_decompressed_bytes = text.size();
  EXPECT_EQ(read_recording(path, options).size(), 3);
  options.max_decompressed_bytes = text.size() - 1;
  const std::string message =
      input_error_message([&] { static_cast<void>(read_recording(path, options)); });
  EXPECT_NE(message.find("inflates to more than " + std::to_string(text.size() - 1)),
            std::string::npos)
      << message;
  options.max_decompressed_bytes = 0;
  EXPECT_THROW(static_cast<void>(read_recording(path, options)), ConfigError);
}

TEST(ReadLimits, ACellLongerThanTheLimitIsRefusedAndNotEchoed) {
  const TempDir dir;
  const auto path = dir / "long.csv";
  const std::string cell(std::size_t{2} << 20, '7');  // 2 MiB of digits: a number out of range
  write_text(path, std::string(kHeader) + "0,0,0,9.8\n0.01," + cell + ",0,9.8\n");
  const std::string message = input_error_message([&] { static_cast<void>(read_recording(path)); });
  EXPECT_NE(message.find(path.string() + ":3:2"), std::string::npos) << message.substr(0, 300);
  EXPECT_NE(message.find("a cell of 2097152 bytes"), std::string::npos) << message.substr(0, 300);
  EXPECT_NE(message.find("ReadOptions::max_cell_bytes"), std::string::npos)
      << message.substr(0, 300);
  EXPECT_LT(message.size(), 600u) << message.substr(0, 300);

  // Raised, the limit lets the cell through to the number parser, whose message quotes only
  // the cell's beginning.
  ReadOptions options;
  options.max_cell_bytes = std::size_t{4} << 20;
  const std::string parsed =
      input_error_message([&] { static_cast<void>(read_recording(path, options)); });
  EXPECT_NE(parsed.find("outside the range of a double"), std::string::npos)
      << parsed.substr(0, 300);
  EXPECT_NE(parsed.find(std::string(40, '7') + "… (2097152 bytes)"), std::string::npos)
      << parsed.substr(0, 300);
  EXPECT_LT(parsed.size(), 600u) << parsed.substr(0, 300);
}

TEST(ReadLimits, AHeaderOfManyColumnsIsReadInLinearTime) {
  const TempDir dir;
  const auto path = dir / "wide.csv";
  constexpr int kColumns = 200000;
  std::string header = "t_s";
  std::string row0 = "0";
  std::string row1 = "0.01";
  for (int c = 1; c < kColumns; ++c) {
    header += ",c" + std::to_string(c);
    row0 += ",1";
    row1 += ",2";
  }
  write_text(path, header + "\n" + row0 + "\n" + row1 + "\n");
  const std::clock_t start = std::clock();
  const Recording rec = read_recording(path);
  const double elapsed_s = cpu_seconds_since(start);
  ASSERT_EQ(rec.extra.size(), static_cast<std::size_t>(kColumns - 1));
  EXPECT_EQ(rec.extra.back().name, "c199999");
  EXPECT_EQ(rec.extra.back().values(1), 2.0);
  // The pairwise duplicate check took 24 s for this header (over 20 s of processor time before
  // the fix); a hash takes 0.3 s.
  EXPECT_LT(elapsed_s, 2.0);

  // A duplicate is still found, and named with the column it repeats.
  write_text(path, header + ",C17\n" + row0 + ",1\n" + row1 + ",2\n");
  const std::string message = input_error_message([&] { static_cast<void>(read_recording(path)); });
  EXPECT_NE(message.find("duplicate column 'C17' (also column 18 'c17')"), std::string::npos)
      << message;
}

}  // namespace
}  // namespace mova::io
