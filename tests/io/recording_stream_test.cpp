// io::RecordingStream: the blocks of a CSV file read as it goes, put together, are what
// read_recording gives for the same file (the reference), for the layouts the CSV reader knows,
// for block sizes from 1 sample and text chunks from 1 byte (which split gzip output and lines
// anywhere); errors in a late block name the file's line; gaps and time order are checked
// across chunks; resampling on the fly equals resample() of the whole recording.
#include "mova/io/recording_stream.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "io_test_support.hpp"
#include "mova/io/reader.hpp"
#include "mova/io/timing.hpp"
#include "test_support.hpp"

namespace mova::io {
namespace {

using test::input_error_message;
using test::TempDir;

// Every block of the stream, put together; checks the contract's per-block promises.
Recording read_all(const std::filesystem::path& path, const ReadOptions& options,
                   Eigen::Index block_samples, std::size_t chunk_bytes,
                   std::vector<std::string>* notes = nullptr) {
  RecordingStream stream(path, options, block_samples, chunk_bytes);
  std::vector<Recording> blocks;
  Recording block;
  Eigen::Index total = 0;
  while (stream.next(block)) {
    EXPECT_GT(block.size(), 0);
    EXPECT_LE(block.size(), block_samples);
    total += block.size();
    EXPECT_EQ(stream.samples_read(), total);
    blocks.push_back(block);
  }
  EXPECT_EQ(block.size(), 0);
  if (notes != nullptr) *notes = stream.notes();
  if (blocks.empty()) return {};
  Recording all = blocks.front();
  all.t_s.resize(total);
  for (std::size_t i = 0; i < all.imus.size(); ++i) {
    for (auto [part, whole] : {std::pair{&blocks.front().imus[i].acc, &all.imus[i].acc},
                               std::pair{&blocks.front().imus[i].gyr, &all.imus[i].gyr},
                               std::pair{&blocks.front().imus[i].mag, &all.imus[i].mag}}) {
      if (part->rows() > 0) whole->resize(total, 3);
    }
  }
  for (auto& column : all.extra) column.values.resize(total);
  Eigen::Index at = 0;
  for (const Recording& b : blocks) {
    const Eigen::Index n = b.size();
    EXPECT_EQ(b.imus.size(), all.imus.size());
    EXPECT_EQ(b.extra.size(), all.extra.size());
    EXPECT_EQ(b.provenance.source, all.provenance.source);
    EXPECT_EQ(b.provenance.format, all.provenance.format);
    all.t_s.segment(at, n) = b.t_s;
    for (std::size_t i = 0; i < all.imus.size(); ++i) {
      if (all.imus[i].acc.rows() > 0) all.imus[i].acc.middleRows(at, n) = b.imus[i].acc;
      if (all.imus[i].gyr.rows() > 0) all.imus[i].gyr.middleRows(at, n) = b.imus[i].gyr;
      if (all.imus[i].mag.rows() > 0) all.imus[i].mag.middleRows(at, n) = b.imus[i].mag;
    }
    for (std::size_t c = 0; c < all.extra.size(); ++c) {
      all.extra[c].values.segment(at, n) = b.extra[c].values;
    }
    at += n;
  }
  return all;
}

// Equal element by element (NaN equal to NaN), or within `tolerance`.
template <typename A, typename B>
void expect_same(const A& got, const B& want, double tolerance, const std::string& what) {
  ASSERT_EQ(got.rows(), want.rows()) << what;
  ASSERT_EQ(got.cols(), want.cols()) << what;
  for (Eigen::Index r = 0; r < got.rows(); ++r) {
    for (Eigen::Index c = 0; c < got.cols(); ++c) {
      const double a = got(r, c);
      const double b = want(r, c);
      if (std::isnan(a) && std::isnan(b)) continue;
      if (tolerance == 0.0) {
        ASSERT_EQ(a, b) << what << " row " << r << " column " << c;
      } else {
        ASSERT_NEAR(a, b, tolerance) << what << " row " << r << " column " << c;
      }
    }
  }
}

void expect_same_recording(const Recording& got, const Recording& want, double tolerance) {
  expect_same(got.t_s, want.t_s, 0.0, "t_s");
  ASSERT_EQ(got.imus.size(), want.imus.size());
  for (std::size_t i = 0; i < want.imus.size(); ++i) {
    expect_same(got.imus[i].acc, want.imus[i].acc, tolerance, "acc");
    expect_same(got.imus[i].gyr, want.imus[i].gyr, tolerance, "gyr");
    expect_same(got.imus[i].mag, want.imus[i].mag, tolerance, "mag");
    EXPECT_EQ(got.imus[i].acc_unit, want.imus[i].acc_unit);
    EXPECT_EQ(got.imus[i].gyr_unit, want.imus[i].gyr_unit);
    EXPECT_EQ(got.imus[i].mag_unit, want.imus[i].mag_unit);
  }
  ASSERT_EQ(got.extra.size(), want.extra.size());
  for (std::size_t c = 0; c < want.extra.size(); ++c) {
    EXPECT_EQ(got.extra[c].name, want.extra[c].name);
    expect_same(got.extra[c].values, want.extra[c].values, tolerance, want.extra[c].name);
  }
  EXPECT_EQ(got.resampled, want.resampled);
  EXPECT_EQ(got.provenance.time_from_file, want.provenance.time_from_file);
  EXPECT_EQ(got.provenance.format, want.provenance.format);
  // The stream's rate is the first chunk's median rate: equal on a regular recording up to the
  // rounding of the decimal time stamps.
  EXPECT_NEAR(got.nominal_rate_hz, want.nominal_rate_hz, 1e-6 * want.nominal_rate_hz);
}

// Block sizes and text chunks: one sample, a few, more than a chunk; 7 bytes (lines and gzip
// output split anywhere), 301 and 4096 bytes (mid-line), 4 MiB (the default: the file in one
// chunk). The first chunk holds at least 1000 samples, so the files have more.
const std::vector<Eigen::Index> kBlocks{1, 7, 5000};
const std::vector<std::size_t> kChunks{7, 301, 4096, std::size_t{4} << 20};

void expect_stream_equals_whole(const std::filesystem::path& path, const ReadOptions& options = {},
                                double tolerance = 0.0) {
  const Recording whole = read_recording(path, options);
  for (const Eigen::Index block : kBlocks) {
    for (const std::size_t chunk : kChunks) {
      SCOPED_TRACE(path.filename().string() + ", block " + std::to_string(block) + ", chunk " +
                   std::to_string(chunk));
      std::vector<std::string> notes;
      const Recording streamed = read_all(path, options, block, chunk, &notes);
      expect_same_recording(streamed, whole, tolerance);
      EXPECT_EQ(notes, whole.provenance.notes);
    }
  }
}

// A regular 100 Hz recording of `n` lines in mova's names, a slow sinusoid on every axis.
std::string mova_csv(int n, const std::string& extra_header = "",
                     const std::function<std::string(int)>& extra = {}) {
  std::string text = "t_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2,gyr_x_rad_s,gyr_y_rad_s,gyr_z_rad_s," +
                     std::string("mag_x_uT,mag_y_uT,mag_z_uT") + extra_header + "\n";
  char line[400];
  for (int k = 0; k < n; ++k) {
    const double t = 0.01 * k;
    std::snprintf(line, sizeof line, "%.2f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.4f,%.4f,%.4f", t,
                  0.3 * std::sin(t), -0.2 * std::cos(2 * t), 9.81 + 0.1 * std::sin(3 * t),
                  0.5 * std::sin(1.3 * t), 0.01 * (k % 7), -0.25, 20 + std::sin(t), -3.5,
                  40 - std::cos(t));
    text += line;
    if (extra) text += extra(k);
    text += "\n";
  }
  return text;
}

TEST(RecordingStream, MovaNamesPlainAndGzipEqualTheWholeRead) {
  const TempDir dir;
  const std::string text = mova_csv(2500);
  test::write_text(dir / "plain.csv", text);
  test::write_gz(dir / "packed.csv.gz", text);
  expect_stream_equals_whole(dir / "plain.csv");
  expect_stream_equals_whole(dir / "packed.csv.gz");
}

TEST(RecordingStream, ExtraColumnsWithNanAndBlankLinesEqualTheWholeRead) {
  const TempDir dir;
  std::string text = mova_csv(1800, ",temp_c,label_id", [](int k) {
    return "," + std::string(k % 11 == 0 ? "nan" : std::to_string(20 + k % 5)) + "," +
           std::to_string(k / 50);
  });
  text.insert(text.find('\n', 2000) + 1, "\n  \n");  // blank lines count as lines
  test::write_text(dir / "extra.csv", text);
  expect_stream_equals_whole(dir / "extra.csv");
}

TEST(RecordingStream, TimestampNanosecondsStayExactIntegers) {
  const TempDir dir;
  // Epoch nanoseconds beyond 2^53: made relative to the first as 64-bit integers.
  std::string text = "timestamp_ns,acc_x_g,acc_y_g,acc_z_g\n";
  for (int k = 0; k < 2400; ++k) {
    text += std::to_string(1700000000123456789LL + 10000003LL * k) + ",0.01," +
            std::to_string(0.001 * (k % 13)) + ",1.0\n";
  }
  test::write_text(dir / "ns.csv", text);
  expect_stream_equals_whole(dir / "ns.csv");
  const Recording streamed = read_all(dir / "ns.csv", {}, 64, 37);
  // k · 10000003 ns exactly, divided once by 1e9 (correctly rounded).
  EXPECT_EQ(streamed.t_s(2399), static_cast<double>(2399LL * 10000003LL) / 1e9);
}

TEST(RecordingStream, DecimalCommaWithSemicolonsEqualsTheWholeRead) {
  const TempDir dir;
  std::string text = "t_s;acc_x_m_s2;acc_y_m_s2;acc_z_m_s2;note\n";
  for (int k = 0; k < 2350; ++k) {
    char line[200];
    std::snprintf(line, sizeof line, "%d,%02d;0,%03d;-1,5;9,%d;%d\n", k / 100, k % 100, k % 1000,
                  800 + k % 20, k % 3);
    text += line;
  }
  test::write_text(dir / "comma.csv", text);
  expect_stream_equals_whole(dir / "comma.csv");
}

TEST(RecordingStream, TwoImusEqualTheWholeRead) {
  const TempDir dir;
  std::string text =
      "t_s,acc1_x_g,acc1_y_g,acc1_z_g,gyr1_x_deg_s,gyr1_y_deg_s,gyr1_z_deg_s,"
      "acc2_x_g,acc2_y_g,acc2_z_g,gyr2_x_deg_s,gyr2_y_deg_s,gyr2_z_deg_s\n";
  for (int k = 0; k < 1320; ++k) {
    const double t = 0.005 * k;
    char line[300];
    std::snprintf(line, sizeof line, "%.3f,0.01,%.5f,0.99,%.3f,1,2,-0.02,0.03,%.5f,3,%.3f,5\n", t,
                  0.1 * std::sin(t), 10 * std::cos(t), 1.0 + 0.01 * std::sin(5 * t), 4 * t);
    text += line;
  }
  test::write_text(dir / "two.csv", text);
  expect_stream_equals_whole(dir / "two.csv");
}

TEST(RecordingStream, PhyphoxAndLoggerNamesAndInferredUnitsEqualTheWholeRead) {
  // phyphox's single-file names; an AccX-style logger whose accelerometer unit is inferred from
  // the median norm and whose time column "Time (ms)" has its unit in the name.
  expect_stream_equals_whole(test::io_fixture_dir() / "phyphox_style_g_deg_s.csv");
  expect_stream_equals_whole(test::io_fixture_dir() / "accel_x_style.csv");
  expect_stream_equals_whole(test::io_fixture_dir() / "coremotion_device_motion.csv");
}

TEST(RecordingStream, NoTimeColumnWithAStatedRate) {
  const TempDir dir;
  std::string text = "acc_x_m_s2,acc_y_m_s2,acc_z_m_s2\n";
  for (int k = 0; k < 200; ++k) text += std::to_string(0.01 * k) + ",0,9.81\n";
  test::write_text(dir / "norate.csv", text);
  ReadOptions options;
  options.rate_hz = 50.0;
  expect_stream_equals_whole(dir / "norate.csv", options);
}

TEST(RecordingStream, CropEqualsTheWholeRead) {
  const TempDir dir;
  test::write_text(dir / "crop.csv", mova_csv(2500));
  ReadOptions options;
  options.from_s = 12.345;
  options.to_s = 20.5;
  expect_stream_equals_whole(dir / "crop.csv", options);
  // A range outside the recording: the crop's error, after the whole file was read.
  options.from_s = 100.0;
  options.to_s = 200.0;
  const std::string message =
      input_error_message([&] { static_cast<void>(read_all(dir / "crop.csv", options, 7, 301)); });
  EXPECT_NE(message.find("holds 0 sample(s); the recording spans 0 .. 24.99 s"), std::string::npos)
      << message;
}

TEST(RecordingStream, ResamplingAsItGoesEqualsResamplingTheWholeRecording) {
  const TempDir dir;
  // Jittered stamps (±1 ms around 100 Hz) and an extra column: interpolation does something.
  std::string text =
      "t_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2,gyr_x_rad_s,gyr_y_rad_s,gyr_z_rad_s,"
      "pressure\n";
  for (int k = 0; k < 2600; ++k) {
    const double t = 0.01 * k + 0.001 * std::sin(1.7 * k);
    char line[300];
    std::snprintf(line, sizeof line, "%.6f,%.6f,%.6f,9.81,%.6f,0.1,-0.1,%.3f\n", t,
                  std::sin(2.0 * t), std::cos(3.0 * t), 0.2 * std::sin(7.0 * t),
                  1000.0 + std::sin(t));
    text += line;
  }
  test::write_text(dir / "jitter.csv", text);
  ReadOptions options;
  options.resample = true;
  // The median rate rounded to 100 Hz; a stated 73 Hz; and cropped first.
  expect_stream_equals_whole(dir / "jitter.csv", options, 1e-12);
  options.rate_hz = 73.0;
  expect_stream_equals_whole(dir / "jitter.csv", options, 1e-12);
  options.from_s = 10.5;
  options.to_s = 24.0;
  expect_stream_equals_whole(dir / "jitter.csv", options, 1e-12);
}

TEST(RecordingStream, TimeStampsOnlyResampleToo) {
  // A fuzz finding (fuzz/corpus/csv_reader/finding_stream_resample_no_channels): a table of
  // time stamps without any other column took a row of an empty matrix when resampled.
  const TempDir dir;
  std::string text = "t_s\n";
  for (int k = 0; k < 1500; ++k) text += std::to_string(0.01 * k + 0.002 * (k % 3)) + "\n";
  test::write_text(dir / "times.csv", text);
  ReadOptions options;
  options.resample = true;
  expect_stream_equals_whole(dir / "times.csv", options, 1e-12);
}

TEST(RecordingStream, MultiRateFileIsReadWholeAndHandedOutInBlocks) {
  const TempDir dir;
  std::string text = "t_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2,gyr_x_rad_s,gyr_y_rad_s,gyr_z_rad_s\n";
  for (int k = 0; k < 200; ++k) {
    text += std::to_string(0.01 * k) + ",0.1,0.2,9.8,,,\n";
    if (k % 2 == 0) text += std::to_string(0.01 * k + 0.005) + ",,,,0.01,0.02,0.03\n";
  }
  test::write_text(dir / "multi.csv", text);
  expect_stream_equals_whole(dir / "multi.csv");
}

TEST(RecordingStream, AnExportFolderIsReadWholeAndHandedOutInBlocks) {
  expect_stream_equals_whole(test::io_fixture_dir() / "phyphox_comma");
}

// The error of the stream and of read_recording: the same line, column and sample.
void expect_same_error(const std::filesystem::path& path, const ReadOptions& options,
                       std::int64_t line, const std::string& part) {
  Location whole;
  const std::string whole_message =
      input_error_message([&] { static_cast<void>(read_recording(path, options)); }, &whole);
  EXPECT_EQ(whole.line, line) << whole_message;
  for (const std::size_t chunk : kChunks) {
    Location where;
    const std::string message =
        input_error_message([&] { static_cast<void>(read_all(path, options, 5, chunk)); }, &where);
    EXPECT_NE(message.find(part), std::string::npos) << message;
    EXPECT_EQ(where.line, line) << message;
    EXPECT_EQ(where.sample, whole.sample) << message;
    EXPECT_EQ(where.column, whole.column) << message;
  }
}

TEST(RecordingStream, ErrorsInALateBlockNameTheFilesLine) {
  const TempDir dir;
  std::string text = mova_csv(2400);
  // Line 2351 (the header is line 1): sample 2349's gyr_y is not a number.
  const auto at = [&](int line) {
    std::size_t pos = 0;
    for (int i = 1; i < line; ++i) pos = text.find('\n', pos) + 1;
    return pos;
  };
  std::string bad = text;
  const std::size_t line_start = at(2351);
  std::size_t comma = line_start;
  for (int i = 0; i < 5; ++i) comma = bad.find(',', comma) + 1;
  bad.replace(comma, bad.find(',', comma) - comma, "abc");
  test::write_text(dir / "bad.csv", bad);
  expect_same_error(dir / "bad.csv", {}, 2351, "non-numeric value 'abc'");

  // A ragged line late in a gzip file.
  std::string ragged = text;
  ragged.insert(at(2000) - 1, ",1");
  test::write_gz(dir / "ragged.csv.gz", ragged);
  expect_same_error(dir / "ragged.csv.gz", {}, 1999, "the line has 11 fields, the header has 10");

  // A time stamp that goes back, at line 2380.
  std::string back = text;
  back.replace(at(2380), 5, "23.00");
  test::write_text(dir / "back.csv", back);
  expect_same_error(dir / "back.csv", {}, 2380, "decreasing time stamp (23 s after 23.77 s)");
}

TEST(RecordingStream, GapsAcrossChunkBoundariesAreCaught) {
  const TempDir dir;
  std::string text = "t_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2\n";
  for (int k = 0; k < 3000; ++k) {
    const double t = 0.01 * k + (k >= 2600 ? 0.5 : 0.0);  // 0.51 s: lines 2601, 2602
    text += std::to_string(t) + ",0,0,9.81\n";
  }
  test::write_text(dir / "gap.csv", text);
  // With 7-byte and 301-byte chunks the gap falls between two chunks.
  expect_same_error(dir / "gap.csv", {}, 2602, "a gap of 0.51 s in the time stamps");
  ReadOptions allow;
  allow.allow_gaps = true;
  expect_stream_equals_whole(dir / "gap.csv", allow);
  // Resampling never bridges a gap, accepted or not.
  allow.resample = true;
  for (const std::size_t chunk : kChunks) {
    const std::string message =
        input_error_message([&] { static_cast<void>(read_all(dir / "gap.csv", allow, 9, chunk)); });
    EXPECT_NE(message.find("cannot resample across a gap of 0.51 s"), std::string::npos) << message;
  }
}

TEST(RecordingStream, DamagedGzipIsReportedAfterTheBlocksBeforeIt) {
  const TempDir dir;
  test::write_gz(dir / "whole.csv.gz", mova_csv(20000));
  const std::string bytes = test::read_bytes(dir / "whole.csv.gz");
  test::write_text(dir / "cut.csv.gz", bytes.substr(0, bytes.size() * 2 / 3));
  RecordingStream stream(dir / "cut.csv.gz", {}, 1000, 64 << 10);
  Recording block;
  Eigen::Index samples = 0;
  const std::string message = input_error_message([&] {
    while (stream.next(block)) samples += block.size();
  });
  EXPECT_NE(message.find("truncated .gz"), std::string::npos) << message;
  EXPECT_GT(samples, 1000);  // blocks before the damage were handed out
}

TEST(RecordingStream, BadSettingsAreConfigErrors) {
  const TempDir dir;
  test::write_text(dir / "ok.csv", mova_csv(10));
  EXPECT_THROW(RecordingStream(dir / "ok.csv", {}, 0), ConfigError);
  EXPECT_THROW(RecordingStream(dir / "ok.csv", {}, 10, 0), ConfigError);
  ReadOptions options;
  options.max_gap_periods = 0.5;
  EXPECT_THROW(RecordingStream(dir / "ok.csv", options), ConfigError);
}

}  // namespace
}  // namespace mova::io
