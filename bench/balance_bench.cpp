// Paper III's closed loops and torque estimation. Issue figure: an 80 s balance simulation in
// < 1 s. Each result carries its time as a ratio to a baseline measured in the same run:
//   x_rk4   balance simulation / a bare RK4 of the same 8-state linear loop over as many steps
//           (no delay line, disturbance, noise or IMUs): the cost of everything else;
//   x_sim   torque estimation (EKF of both IMUs + inverse dynamics) / the simulation itself.
#include <benchmark/benchmark.h>

#include <chrono>

#include "mova/balance/torque.hpp"
#include "mova/sim/balance.hpp"
#include "mova/sim/servo.hpp"

namespace {

double g_rk4_s = 0, g_sim_s = 0;

template <typename F>
double seconds_of(F&& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void BM_BalanceBaselineRk4(benchmark::State& state) {
  // 80 000 RK4 steps of ż = A z for the plant with a PD loop closed: the floor of any
  // fixed-step simulation of this size.
  const mova::biomech::DoublePendulum plant(mova::biomech::winter_double_pendulum());
  const mova::control::LinearSystem lin = plant.linearise();
  Eigen::Matrix<double, 8, 8> A = Eigen::Matrix<double, 8, 8>::Zero();
  A.topLeftCorner<4, 4>() = lin.A - lin.B * mova::balance::joint_pd_gain(1500, 400, 600, 150);
  A.block<2, 2>(4, 6).setIdentity();
  A.block<2, 2>(6, 4) = -100.0 * Eigen::Matrix2d::Identity();
  double total = 0;
  for (auto _ : state) {
    total += seconds_of([&] {
      Eigen::Matrix<double, 8, 1> z = Eigen::Matrix<double, 8, 1>::Constant(0.01);
      const double h = 0.001;
      for (int k = 0; k < 80000; ++k) {
        const Eigen::Matrix<double, 8, 1> k1 = A * z, k2 = A * (z + 0.5 * h * k1),
                                          k3 = A * (z + 0.5 * h * k2), k4 = A * (z + h * k3);
        z += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
      }
      benchmark::DoNotOptimize(z);
    });
  }
  g_rk4_s = total / static_cast<double>(state.iterations());
}
BENCHMARK(BM_BalanceBaselineRk4)->Unit(benchmark::kMillisecond);

void BM_SimulateBalance(benchmark::State& state) {
  mova::sim::BalanceOptions o;
  o.controller.nonlinear = state.range(0) == 1;
  double total = 0;
  for (auto _ : state) {
    total += seconds_of([&] { benchmark::DoNotOptimize(mova::sim::simulate_balance(o)); });
  }
  const double per_run = total / static_cast<double>(state.iterations());
  if (state.range(0) == 0) g_sim_s = per_run;
  state.counters["realtime_factor"] = o.duration_s / per_run;
  if (g_rk4_s > 0) state.counters["x_rk4"] = per_run / g_rk4_s;
}
BENCHMARK(BM_SimulateBalance)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_BalanceTorque(benchmark::State& state) {
  const mova::sim::BalanceOptions o;
  const mova::Recording rec = mova::sim::balance_recording(mova::sim::simulate_balance(o), o);
  mova::balance::BalanceTorqueOptions t;
  t.solver.window_samples = state.range(0);
  double total = 0;
  for (auto _ : state) {
    total += seconds_of(
        [&] { benchmark::DoNotOptimize(mova::balance::estimate_balance_torque(rec, t)); });
  }
  if (g_sim_s > 0)
    state.counters["x_sim"] = total / static_cast<double>(state.iterations()) / g_sim_s;
}
BENCHMARK(BM_BalanceTorque)->Arg(0)->Arg(1000)->Unit(benchmark::kMillisecond);

void BM_SimulateServo(benchmark::State& state) {
  const mova::sim::ServoOptions o;
  double total = 0;
  for (auto _ : state) {
    total += seconds_of([&] { benchmark::DoNotOptimize(mova::sim::simulate_servo(o)); });
  }
  if (g_rk4_s > 0)
    state.counters["x_rk4"] = total / static_cast<double>(state.iterations()) / g_rk4_s;
}
BENCHMARK(BM_SimulateServo)->Unit(benchmark::kMillisecond);

}  // namespace
