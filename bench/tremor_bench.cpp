// Tremor analysis throughput (issue target: one hour of 100 Hz phone data analysed in < 1 s).
// One hour of the simulated task (sim/phone_task.hpp): 400 lifts to the ear, alternating blocks
// of 100 cycles per hand, with the MEMS phone sensor and magnetometer (360 001 samples). The
// baseline, measured in the same run, is the orientation filter alone over the same samples:
// the counter "x_orientation" says what the whole analysis costs in units of it.

#include <benchmark/benchmark.h>

#include <ctime>

#include "mova/orientation/estimate.hpp"
#include "mova/sim/phone_task.hpp"
#include "mova/tremor/analysis.hpp"

namespace {

const mova::Recording& one_hour() {
  static const mova::Recording rec = [] {
    mova::sim::PhoneTaskOptions task;
    task.cycles_per_hand = 100;
    task.hand_order = {mova::sim::Hand::kRight, mova::sim::Hand::kLeft, mova::sim::Hand::kRight,
                       mova::sim::Hand::kLeft};
    task.duration_s = 3600.0;
    return mova::sim::simulate_phone_task(task, {}).sim.recording;
  }();
  return rec;
}

double cpu_s() { return double(std::clock()) / CLOCKS_PER_SEC; }
double g_orientation_s = 0.0;

void BM_BaselineOrientation(benchmark::State& state) {
  const mova::Recording& rec = one_hour();
  double seconds = 0.0;
  for (auto _ : state) {
    const double t0 = cpu_s();
    const mova::orientation::OrientationResult r = mova::orientation::estimate_orientation(rec);
    benchmark::DoNotOptimize(r.q_ns.data());
    seconds += cpu_s() - t0;
  }
  g_orientation_s = seconds / double(state.iterations());
  state.SetItemsProcessed(state.iterations() * rec.size());
}
BENCHMARK(BM_BaselineOrientation)->Unit(benchmark::kMillisecond);

// The whole analysis: spectra, cycles, orientation, tremor signals, frequency, and the chain
// with 1000 bootstrap resamples for all cycles and for each hand (CLI defaults).
void BM_AnalyseTremorOneHour(benchmark::State& state) {
  const mova::Recording& rec = one_hour();
  mova::tremor::TremorOptions options;
  options.hands = {mova::tremor::Hand::kRight, mova::tremor::Hand::kLeft,
                   mova::tremor::Hand::kRight, mova::tremor::Hand::kLeft};
  double seconds = 0.0;
  for (auto _ : state) {
    const double t0 = cpu_s();
    const mova::tremor::TremorAnalysis a = mova::tremor::analyse_tremor(rec, options);
    benchmark::DoNotOptimize(a.signals.data());
    seconds += cpu_s() - t0;
  }
  const double per_run = seconds / double(state.iterations());
  state.counters["cpu_s_per_hour"] = per_run;
  if (g_orientation_s > 0.0) state.counters["x_orientation"] = per_run / g_orientation_s;
  state.SetItemsProcessed(state.iterations() * rec.size());
}
BENCHMARK(BM_AnalyseTremorOneHour)->Unit(benchmark::kMillisecond);

}  // namespace
