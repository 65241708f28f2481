// Simulator throughput: one hour of the "random-motion" scenario at 100 Hz (360 001 samples,
// 9 noise + 9 bias-step normals each), against a same-run baseline that only draws the same
// number of Gaussian samples. The reported ratio (counter "x_baseline", set on the simulate
// run) is the cost of the trajectory, rotation and sensor model over the raw noise generation.

#include <benchmark/benchmark.h>

#include <ctime>
#include <random>

#include "mova/sim/scenarios.hpp"

namespace {

constexpr double kHourS = 3600.0;
constexpr double kRateHz = 100.0;
constexpr long kSamples = 360001;
constexpr long kNormalsPerSample = 18;
// CPU seconds of one baseline iteration (CPU time: the machine is shared), measured first.
double g_baseline_s = 0.0;

void BM_BaselineGaussianDraws(benchmark::State& state) {
  std::mt19937_64 rng(1);
  std::normal_distribution<double> n(0.0, 1.0);
  for (auto _ : state) {
    const std::clock_t t0 = std::clock();
    double sum = 0.0;
    for (long i = 0; i < kSamples * kNormalsPerSample; ++i) sum += n(rng);
    benchmark::DoNotOptimize(sum);
    g_baseline_s = double(std::clock() - t0) / CLOCKS_PER_SEC;
  }
  state.SetItemsProcessed(state.iterations() * kSamples);
}
BENCHMARK(BM_BaselineGaussianDraws)->Unit(benchmark::kMillisecond);

void BM_SimulateOneHourRandomMotion(benchmark::State& state) {
  double last_s = 0.0;
  for (auto _ : state) {
    const std::clock_t t0 = std::clock();
    const mova::sim::SimulatedRecording sim = mova::sim::simulate_scenario(
        "random-motion", {.seed = 1, .rate_hz = kRateHz, .duration_s = kHourS});
    benchmark::DoNotOptimize(sim.recording.t_s.data());
    last_s = double(std::clock() - t0) / CLOCKS_PER_SEC;
  }
  state.SetItemsProcessed(state.iterations() * kSamples);
  if (g_baseline_s > 0.0) state.counters["x_baseline"] = last_s / g_baseline_s;
}
BENCHMARK(BM_SimulateOneHourRandomMotion)->Unit(benchmark::kMillisecond);

}  // namespace
