// Benchmarks of the signal area on one hour of 100 Hz data (360 000 samples). Each algorithm
// has a same-run baseline on the same data, so the figures to quote are ratios:
//   Welch / one FFT of the whole record, Welch / sum, Savitzky–Golay / sum.
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <complex>
#include <unsupported/Eigen/FFT>
#include <vector>

#include "mova/signal/savgol.hpp"
#include "mova/signal/welch.hpp"

namespace {

constexpr Eigen::Index kSamples = 360000;  // 1 h at 100 Hz
constexpr double kFs = 100.0;

const Eigen::VectorXd& hour_of_data() {
  static const Eigen::VectorXd x = [] {
    Eigen::VectorXd v = Eigen::VectorXd::Random(kSamples);
    for (Eigen::Index k = 0; k < kSamples; ++k) {
      v(k) += std::sin(2.0 * 3.141592653589793 * 5.3 * static_cast<double>(k) / kFs);
    }
    return v;
  }();
  return x;
}

void BM_BaselineSum(benchmark::State& state) {
  const Eigen::VectorXd& x = hour_of_data();
  for (auto _ : state) benchmark::DoNotOptimize(x.sum());
  state.SetItemsProcessed(state.iterations() * kSamples);
}
BENCHMARK(BM_BaselineSum)->Unit(benchmark::kMicrosecond);

void BM_BaselineOneFft(benchmark::State& state) {
  const Eigen::VectorXd& x = hour_of_data();
  std::vector<double> in(x.data(), x.data() + x.size());
  std::vector<std::complex<double>> out;
  Eigen::FFT<double> fft;
  fft.SetFlag(Eigen::FFT<double>::HalfSpectrum);
  for (auto _ : state) {
    fft.fwd(out, in);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations() * kSamples);
}
BENCHMARK(BM_BaselineOneFft)->Unit(benchmark::kMicrosecond);

void BM_WelchThesisDefaults(benchmark::State& state) {
  const Eigen::VectorXd& x = hour_of_data();
  for (auto _ : state) {
    const mova::signal::PowerSpectrum s = mova::signal::welch(x, kFs);
    benchmark::DoNotOptimize(s.psd.data());
  }
  state.SetItemsProcessed(state.iterations() * kSamples);
}
BENCHMARK(BM_WelchThesisDefaults)->Unit(benchmark::kMicrosecond);

void BM_SavgolCubic101(benchmark::State& state) {
  const Eigen::VectorXd& x = hour_of_data();
  const mova::signal::SavitzkyGolay filter(mova::signal::SavgolOptions{});  // 101 samples, cubic
  for (auto _ : state) {
    const Eigen::VectorXd y = filter.apply(x);
    benchmark::DoNotOptimize(y.data());
  }
  state.SetItemsProcessed(state.iterations() * kSamples);
}
BENCHMARK(BM_SavgolCubic101)->Unit(benchmark::kMicrosecond);

}  // namespace
