// Peak memory of the streamed tremor spectra (tremor::TremorSpectraStream, docs/tremor.md
// "Memory"): HOURS of 100 Hz accelerometer and gyroscope blocks (65 536 samples each, a 5 Hz
// tremor on gravity, generated on the fly) through both passes; prints the peak RSS, which does
// not grow with HOURS. Without a reader, so it measures the spectra alone.
//
//   build/release/bench/mova_tremor_spectra_memory 1
//   build/release/bench/mova_tremor_spectra_memory 24

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <string>

#include "mova/tremor/spectral.hpp"

namespace {

constexpr double kRateHz = 100.0;
constexpr long kBlock = 65536;

// Peak resident set size of this process [MB] (VmHWM in /proc/self/status).
double peak_rss_mb() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmHWM:", 0) == 0) return std::atof(line.c_str() + 6) / 1024.0;
  }
  return std::nan("");
}

// Samples [start, start + n): gravity on z, a 5 Hz tremor of 0.3 m/s² and 0.01 rad/s per axis,
// a slow drift.
void fill(mova::ImuSamples& block, long start, long n) {
  block.acc.resize(n, 3);
  block.gyr.resize(n, 3);
  for (long k = 0; k < n; ++k) {
    const double t = static_cast<double>(start + k) / kRateHz;
    for (int c = 0; c < 3; ++c) {
      const double phase = 2.0 * std::numbers::pi * 5.0 * t + c;
      block.acc(k, c) = (c == 2 ? 9.81 : 0.0) + 0.3 * std::sin(phase) + 1e-3 * std::sin(1e-3 * t);
      block.gyr(k, c) = 0.01 * std::cos(phase);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  const double hours = argc > 1 ? std::atof(argv[1]) : 24.0;
  if (!(hours > 0.0)) {
    std::fprintf(stderr, "usage: %s HOURS (> 0)\n", argv[0]);
    return 2;
  }
  const long n = std::lround(hours * 3600.0 * kRateHz);
  mova::tremor::TremorSpectraStream spectra(/*has_gyr=*/true);
  mova::ImuSamples block;
  for (long k = 0; k < n; k += kBlock) {
    fill(block, k, std::min(kBlock, n - k));
    spectra.add_to_trend(block);
  }
  spectra.begin_spectra(kRateHz);
  for (long k = 0; k < n; k += kBlock) {
    fill(block, k, std::min(kBlock, n - k));
    spectra.add(block);
  }
  const mova::tremor::SpectralResult r = spectra.result();
  std::printf("%g h (%ld samples at %g Hz): acc_x dominant %.3f Hz; peak RSS %.1f MB\n", hours, n,
              kRateHz, r.axes[0].dominant_frequency_hz, peak_rss_mb());
  return 0;
}
