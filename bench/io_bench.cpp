// Reading the BROAD recordings (53k rows × 15 columns, gzip): time per file and rows/s, and as a
// same-run baseline the time zlib alone needs to inflate the same file, so the parser's cost can
// be given as a ratio to decompression.
#include <benchmark/benchmark.h>
#include <zlib.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "mova/io/reader.hpp"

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
