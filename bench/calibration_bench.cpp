// Accelerometer calibration (Paper I): the exact-derivative solver against the finite-difference
// one on the same data, in one run. Data: the imu_tk Xsens recording (51 175 samples, 37 still
// poses; ../shared/data/calib/imu_tk_xsens) when present, and always the simulated "poses"
// scenario (100 Hz MEMS phone, 12 poses). Counters:
//   x_value  one likelihood evaluation with derivatives, in units of one evaluation of the value
//            alone (a single filter run in double, measured in the same run);
//   x_fd     the finite-difference solver's time over the exact solver's (> 1: exact is faster).

#include <benchmark/benchmark.h>

#include <ctime>
#include <filesystem>
#include <map>
#include <string>

#include "mova/calibration/accelerometer.hpp"
#include "mova/io/reader.hpp"
#include "mova/sim/scenarios.hpp"

namespace {

double cpu_s() { return double(std::clock()) / CLOCKS_PER_SEC; }

const mova::Recording* imu_tk() {
  static const std::optional<mova::Recording> rec = []() -> std::optional<mova::Recording> {
    const char* env = std::getenv("MOVA_DATA_DIR");
    const std::filesystem::path dir =
        std::filesystem::path(env ? env : MOVA_DEFAULT_DATA_DIR) / "calib" / "imu_tk_xsens";
    if (!std::filesystem::exists(dir / "xsens_acc_gyro.csv")) return std::nullopt;
    mova::Recording r = mova::io::read_recording(dir / "xsens_acc_gyro.csv");
    const mova::Recording g =
        mova::io::read_recording(dir / "xsens_gyro_radps_imutk_calibrated.csv");
    r.imu().gyr = g.imu().gyr;
    r.imu().gyr_unit = g.imu().gyr_unit;
    return r;
  }();
  return rec ? &*rec : nullptr;
}

const mova::Recording& simulated() {
  static const mova::Recording rec = mova::sim::simulate_scenario("poses").recording;
  return rec;
}

const mova::Recording* data(int which) { return which == 0 ? imu_tk() : &simulated(); }
const char* name(int which) { return which == 0 ? "imu_tk" : "simulated"; }
double gravity(int which) { return which == 0 ? 9.81744 : mova::kStandardGravity; }

std::map<int, double> g_value_s, g_fd_solve_s;

// The likelihood's data and starting point as the calibration builds them.
struct Problem {
  mova::calibration::CalibrationData data;
  mova::calibration::CalibrationParameters theta;
};
const Problem& problem(int which) {
  static std::map<int, Problem> cache;
  if (auto it = cache.find(which); it != cache.end()) return it->second;
  mova::calibration::AccCalibrationOptions o;
  o.gravity_m_s2 = gravity(which);
  const mova::calibration::AccCalibrationResult r =
      mova::calibration::calibrate_accelerometer(*data(which), o);
  Problem pr{mova::calibration::calibration_data(*data(which), r, o),
             mova::calibration::pack_calibration(r.initial.D, r.initial.b)};
  return cache.emplace(which, std::move(pr)).first->second;
}

void BM_LikelihoodValue(benchmark::State& state) {
  const int which = static_cast<int>(state.range(0));
  if (!data(which)) return state.SkipWithError("../shared/data/calib/imu_tk_xsens is absent");
  const Problem& p = problem(which);
  double seconds = 0.0;
  for (auto _ : state) {
    const double t0 = cpu_s();
    benchmark::DoNotOptimize(mova::calibration::negative_log_likelihood(p.data, p.theta));
    seconds += cpu_s() - t0;
  }
  g_value_s[which] = seconds / double(state.iterations());
  state.SetLabel(name(which));
}

void BM_LikelihoodDerivatives(benchmark::State& state) {
  const int which = static_cast<int>(state.range(0));
  if (!data(which)) return state.SkipWithError("../shared/data/calib/imu_tk_xsens is absent");
  const auto method = state.range(1) == 0 ? mova::calibration::DerivativeMethod::kExact
                                          : mova::calibration::DerivativeMethod::kFiniteDifference;
  const Problem& p = problem(which);
  double seconds = 0.0;
  for (auto _ : state) {
    const double t0 = cpu_s();
    const mova::calibration::LikelihoodEvaluation e =
        mova::calibration::evaluate_likelihood(p.data, p.theta, method);
    benchmark::DoNotOptimize(e.fisher.data());
    seconds += cpu_s() - t0;
  }
  if (g_value_s.count(which) && g_value_s[which] > 0)
    state.counters["x_value"] = seconds / double(state.iterations()) / g_value_s[which];
  state.SetLabel(std::string(name(which)) +
                 (state.range(1) == 0 ? " exact" : " finite-difference"));
}

// The whole calibration; the finite-difference run is registered first, so that the exact one
// can report the ratio.
void BM_Calibrate(benchmark::State& state) {
  const int which = static_cast<int>(state.range(0));
  if (!data(which)) return state.SkipWithError("../shared/data/calib/imu_tk_xsens is absent");
  const bool exact = state.range(1) == 0;
  mova::calibration::AccCalibrationOptions o;
  o.gravity_m_s2 = gravity(which);
  o.solver.derivatives = exact ? mova::calibration::DerivativeMethod::kExact
                               : mova::calibration::DerivativeMethod::kFiniteDifference;
  double seconds = 0.0;
  int iterations = 0;
  for (auto _ : state) {
    const double t0 = cpu_s();
    const mova::calibration::AccCalibrationResult r =
        mova::calibration::calibrate_accelerometer(*data(which), o);
    seconds += cpu_s() - t0;
    iterations = r.iterations;
  }
  const double per_run = seconds / double(state.iterations());
  if (!exact) g_fd_solve_s[which] = per_run;
  if (exact && g_fd_solve_s.count(which)) state.counters["x_fd"] = g_fd_solve_s[which] / per_run;
  state.counters["gn_iterations"] = iterations;
  state.SetLabel(std::string(name(which)) + (exact ? " exact" : " finite-difference"));
}

BENCHMARK(BM_LikelihoodValue)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LikelihoodDerivatives)
    ->Args({0, 0})
    ->Args({0, 1})
    ->Args({1, 0})
    ->Args({1, 1})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Calibrate)
    ->Args({0, 1})
    ->Args({0, 0})
    ->Args({1, 1})
    ->Args({1, 0})
    ->Unit(benchmark::kMillisecond);

}  // namespace
