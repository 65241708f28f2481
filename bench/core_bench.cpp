// Stationary detection and Allan deviation on one hour at 100 Hz (360 000 samples × 3), with a
// same-run baseline (one pass computing |gyr|) so that the figure to compare across machines is
// the ratio to the baseline, not the absolute time.

#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "mova/core/allan.hpp"
#include "mova/core/stationary.hpp"

namespace {

constexpr Eigen::Index kSamples = 360000;  // one hour at 100 Hz
constexpr double kRate = 100.0;

struct HourOfData {
  Eigen::VectorXd t_s;
  mova::Samples3 acc;
  mova::Samples3 gyr;
};

const HourOfData& hour_of_data() {
  static const HourOfData d = [] {
    HourOfData h;
    std::mt19937 rng(1);
    std::normal_distribution<double> normal(0.0, 1.0);
    h.t_s = Eigen::VectorXd::LinSpaced(kSamples, 0.0, (kSamples - 1) / kRate);
    h.acc.resize(kSamples, 3);
    h.gyr.resize(kSamples, 3);
    for (Eigen::Index i = 0; i < kSamples; ++i) {
      // Alternate 20 s of rest and 10 s of motion, as in a calibration or balance session.
      const double t = h.t_s[i];
      const double m = std::fmod(t, 30.0) >= 20.0 ? 1.0 : 0.0;
      for (int j = 0; j < 3; ++j) {
        h.gyr(i, j) = 0.005 * normal(rng) + m * std::sin(2.0 * M_PI * (0.5 + j) * t);
        h.acc(i, j) = 0.02 * normal(rng) + (j == 2 ? 9.81 : 0.0) + m * std::sin(3.0 * t + j);
      }
    }
    return h;
  }();
  return d;
}

void BM_Baseline_GyrNorm(benchmark::State& state) {
  const auto& d = hour_of_data();
  for (auto _ : state) {
    Eigen::VectorXd norm = d.gyr.rowwise().norm();
    benchmark::DoNotOptimize(norm.data());
  }
  state.SetItemsProcessed(state.iterations() * kSamples);
}
BENCHMARK(BM_Baseline_GyrNorm)->Unit(benchmark::kMillisecond);

void BM_DetectStationary_AccGyr(benchmark::State& state) {
  const auto& d = hour_of_data();
  for (auto _ : state) {
    const auto r = mova::detect_stationary(d.t_s, d.acc, d.gyr);
    benchmark::DoNotOptimize(r.segments.data());
  }
  state.SetItemsProcessed(state.iterations() * kSamples);
}
BENCHMARK(BM_DetectStationary_AccGyr)->Unit(benchmark::kMillisecond);

void BM_AllanDeviation_3Axes(benchmark::State& state) {
  const auto& d = hour_of_data();
  for (auto _ : state) {
    const auto a = mova::allan_deviation_per_axis(d.gyr, kRate);
    benchmark::DoNotOptimize(a[0].adev.data());
  }
  state.SetItemsProcessed(state.iterations() * kSamples);
}
BENCHMARK(BM_AllanDeviation_3Axes)->Unit(benchmark::kMillisecond);

}  // namespace
