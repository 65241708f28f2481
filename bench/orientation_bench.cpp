// Orientation EKF throughput (issue target: ≥ 5 million samples/s per core for the 6D online
// filter). Ten minutes of the "random-motion" scenario at 100 Hz (60 001 samples) with MEMS
// errors, fed sample by sample. The baseline, measured in the same run, is plain gyroscope
// strapdown integration q ← q ⊙ exp_q(T/2 · ω) of the same samples: the counter "x_strapdown"
// is how many strapdown integrations one filter step costs.

#include <benchmark/benchmark.h>

#include <ctime>

#include "mova/orientation/ekf.hpp"
#include "mova/orientation/estimate.hpp"
#include "mova/sim/scenarios.hpp"

namespace {

const mova::sim::SimulatedRecording& recording() {
  static const mova::sim::SimulatedRecording sim = mova::sim::simulate_scenario(
      "random-motion", {.seed = 1, .rate_hz = 100.0, .duration_s = 600.0});
  return sim;
}

// CPU seconds per sample of the baseline (CPU time: the machine is shared), measured first.
double g_strapdown_s_per_sample = 0.0;

double cpu_s() { return double(std::clock()) / CLOCKS_PER_SEC; }

void BM_BaselineStrapdown(benchmark::State& state) {
  const mova::Samples3& gyr = recording().recording.imu().gyr;
  const double dt = 0.01;
  double seconds = 0.0;
  for (auto _ : state) {
    const double t0 = cpu_s();
    Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
    for (Eigen::Index k = 0; k < gyr.rows(); ++k) {
      const Eigen::Vector3d w = gyr.row(k).transpose();
      q = mova::normalize(mova::quat_mul(q, mova::exp_q<double>(w * (dt / 2))));
    }
    benchmark::DoNotOptimize(q.coeffs().data());
    seconds += cpu_s() - t0;
  }
  g_strapdown_s_per_sample = seconds / double(state.iterations() * gyr.rows());
  state.SetItemsProcessed(state.iterations() * gyr.rows());
}
BENCHMARK(BM_BaselineStrapdown)->Unit(benchmark::kMillisecond);

// The streaming filter, 6D (arg 0) or 9D with heading updates (arg 1).
void BM_StreamingFilter(benchmark::State& state) {
  const bool nine_d = state.range(0) == 1;
  const mova::sim::SimulatedRecording& sim = recording();
  const mova::ImuSamples& imu = sim.recording.imu();
  mova::orientation::OrientationOptions options;
  options.magnetometer = nine_d ? mova::orientation::MagnetometerUse::kHeading
                                : mova::orientation::MagnetometerUse::kNone;
  mova::orientation::MagneticReference ref{sim.m_n, sim.m_n.norm(),
                                           65.0 * 3.14159265358979 / 180.0};
  double seconds = 0.0;
  for (auto _ : state) {
    mova::orientation::OrientationEkf<double> ekf(options);
    ekf.initialize(Eigen::Quaterniond(mova::from_wxyz<double>(sim.truth.q_ns.row(0).transpose())),
                   Eigen::Vector3d::Zero(), Eigen::Matrix<double, 6, 6>::Identity() * 1e-4, ref);
    const double t0 = cpu_s();
    for (Eigen::Index k = 0; k < imu.gyr.rows(); ++k) {
      if (nine_d) {
        ekf.update(imu.gyr.row(k).transpose(), imu.acc.row(k).transpose(),
                   imu.mag.row(k).transpose(), 0.01);
      } else {
        ekf.update(imu.gyr.row(k).transpose(), imu.acc.row(k).transpose(), 0.01);
      }
    }
    seconds += cpu_s() - t0;
    benchmark::DoNotOptimize(ekf.q_ns().coeffs().data());
  }
  const double per_sample = seconds / double(state.iterations() * imu.gyr.rows());
  state.SetItemsProcessed(state.iterations() * imu.gyr.rows());
  state.counters["Msamples_per_s"] = 1e-6 / per_sample;
  if (g_strapdown_s_per_sample > 0.0) {
    state.counters["x_strapdown"] = per_sample / g_strapdown_s_per_sample;
  }
}
BENCHMARK(BM_StreamingFilter)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// The batch estimator (initialisation, flags, per-sample output), online (arg 0) or smoothed (1).
void BM_EstimateOrientation(benchmark::State& state) {
  mova::orientation::OrientationOptions options;
  options.smooth = state.range(0) == 1;
  const mova::Recording& rec = recording().recording;
  double seconds = 0.0;
  for (auto _ : state) {
    const double t0 = cpu_s();
    const mova::orientation::OrientationResult r =
        mova::orientation::estimate_orientation(rec, options);
    seconds += cpu_s() - t0;
    benchmark::DoNotOptimize(r.q_ns.data());
  }
  const double per_sample = seconds / double(state.iterations() * rec.size());
  state.SetItemsProcessed(state.iterations() * rec.size());
  state.counters["Msamples_per_s"] = 1e-6 / per_sample;
  if (g_strapdown_s_per_sample > 0.0) {
    state.counters["x_strapdown"] = per_sample / g_strapdown_s_per_sample;
  }
}
BENCHMARK(BM_EstimateOrientation)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace
