// Reading the BROAD recordings (53k rows × 15 columns, gzip): time per file and rows/s, and as a
// same-run baseline the time zlib alone needs to inflate the same file, so the parser's cost can
// be given as a ratio to decompression. And the plain-CSV parse speed in MB/s of text
// (io/plain_csv_*: a generated 10-column IMU file of ~40 MB; target ≥ 200 MB/s), whole
// (read_csv) and block by block (RecordingStream).
#include <benchmark/benchmark.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "mova/io/reader.hpp"
#include "mova/io/recording_stream.hpp"

namespace {

std::filesystem::path broad_dir() {
  const char* env = std::getenv("MOVA_DATA_DIR");
  return std::filesystem::path(env != nullptr ? env : MOVA_DEFAULT_DATA_DIR) / "broad";
}

void read_broad(benchmark::State& state, const std::filesystem::path& path) {
  Eigen::Index rows = 0;
  for (auto _ : state) {
    const mova::Recording recording = mova::io::read_recording(path);
    rows = recording.size();
    benchmark::DoNotOptimize(recording.t_s.data());
  }
  state.counters["rows"] = static_cast<double>(rows);
  state.counters["rows_per_s"] =
      benchmark::Counter(static_cast<double>(rows) * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate);
}

void inflate_only(benchmark::State& state, const std::filesystem::path& path) {
  std::vector<char> buffer(1 << 18);
  std::size_t bytes = 0;
  for (auto _ : state) {
    gzFile file = gzopen(path.c_str(), "rb");
    if (file == nullptr) {
      state.SkipWithError("cannot open the file");
      return;
    }
    bytes = 0;
    int got = 0;
    while ((got = gzread(file, buffer.data(), static_cast<unsigned>(buffer.size()))) > 0) {
      bytes += static_cast<std::size_t>(got);
    }
    gzclose(file);
    benchmark::DoNotOptimize(bytes);
  }
  state.counters["MB_text"] = static_cast<double>(bytes) / 1e6;
}

// A 100 Hz IMU recording in mova's names, written as mova's writer writes numbers (about 80
// bytes a line), once per run into the temporary folder.
const std::filesystem::path& plain_csv() {
  static const std::filesystem::path path = [] {
    auto file = std::filesystem::temp_directory_path() / "mova_io_bench_plain.csv";
    std::FILE* out = std::fopen(file.c_str(), "w");
    std::fputs(
        "t_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2,gyr_x_rad_s,gyr_y_rad_s,gyr_z_rad_s,"
        "mag_x_uT,mag_y_uT,mag_z_uT\n",
        out);
    for (int k = 0; k < 500000; ++k) {
      const double t = 0.01 * k;
      std::fprintf(out, "%.2f,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.5g,%.5g,%.5g\n", t, 0.3 * std::sin(t),
                   -0.2 * std::cos(2 * t), 9.81 + 0.1 * std::sin(3 * t), 0.5 * std::sin(1.3 * t),
                   0.02 * std::cos(t), -0.25 + 1e-3 * std::sin(7 * t), 20 + std::sin(t),
                   -3.5 + std::cos(0.1 * t), 40 - std::cos(t));
    }
    std::fclose(out);
    return file;
  }();
  return path;
}

void plain_csv_whole(benchmark::State& state) {
  const auto& path = plain_csv();
  for (auto _ : state) {
    const mova::Recording recording = mova::io::read_csv(path);
    benchmark::DoNotOptimize(recording.t_s.data());
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(std::filesystem::file_size(path)) *
                          static_cast<std::int64_t>(state.iterations()));
}

void plain_csv_stream(benchmark::State& state) {
  const auto& path = plain_csv();
  for (auto _ : state) {
    mova::io::RecordingStream stream(path);
    mova::Recording block;
    Eigen::Index n = 0;
    while (stream.next(block)) n += block.size();
    benchmark::DoNotOptimize(n);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(std::filesystem::file_size(path)) *
                          static_cast<std::int64_t>(state.iterations()));
}

BENCHMARK(plain_csv_whole)
    ->Name("io/plain_csv_whole")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(plain_csv_stream)
    ->Name("io/plain_csv_stream")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void data_missing(benchmark::State& state) {
  for (auto _ : state) {
  }
  state.SkipWithError(
      "BROAD recordings not found: set MOVA_DATA_DIR to the shared/data folder to run the io "
      "benchmark");
}

// Registered at start-up, one pair per file present.
const int registered = [] {
  std::vector<std::filesystem::path> files;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(broad_dir(), ec)) {
    if (entry.path().string().ends_with(".csv.gz")) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) {
    benchmark::RegisterBenchmark("io/read_broad/data_missing", data_missing);
    return 0;
  }
  for (const auto& path : files) {
    const std::string name = path.filename().string().substr(0, 2);
    benchmark::RegisterBenchmark(("io/read_broad/" + name).c_str(), read_broad, path)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("io/inflate_only/" + name).c_str(), inflate_only, path)
        ->Unit(benchmark::kMillisecond);
  }
  return static_cast<int>(files.size());
}();

}  // namespace
