// Recursive LAVA's cost per sample against the number of latent functions nγ: N = 10^5 samples
// of a synthetic nonlinear system in four variables (the size of Paper III's balance model:
// φ = [x1 … x4, 1], nφ = 5, one output), the Laplace basis with M per variable, nγ = M^4.
// M = 0 is the baseline without a latent part (plain recursive least squares), M = 3 gives
// nγ = 81 and M = 5 nγ = 625 (the target: 10^5 samples in < 10 s), with the default 3
// coordinate-descent sweeps per sample and with 1 (on Silverbox the sweeps do not change the
// model, see mova_sysid_benchmarks). One iteration is the whole record on a fresh estimator;
// the basis is evaluated inside the loop (O(nγ), small against the O(nγ²) update of V).

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "mova/sim/servo.hpp"
#include "mova/sysid/lava.hpp"
#include "mova/sysid/model.hpp"
#include "mova/sysid/regressors.hpp"

namespace {

using Eigen::Index;

// x_k(t): two sinusoids per variable plus white noise (|x_k| < 1.3); y a smooth nonlinear
// function of x plus noise.
void synthetic_sample(std::mt19937_64& rng, Index t, Eigen::VectorXd& x, double& y) {
  std::normal_distribution<double> noise(0.0, 1.0);
  for (Index k = 0; k < 4; ++k) {
    const double tk = static_cast<double>(t);
    const double w1 = 0.011 * static_cast<double>(k + 1), w2 = 0.137 / static_cast<double>(k + 1);
    x(k) = 0.6 * std::sin(w1 * tk + static_cast<double>(k)) + 0.4 * std::sin(w2 * tk) +
           0.1 * std::clamp(noise(rng), -3.0, 3.0);
  }
  y = 0.5 * x(0) - 0.3 * x(1) * x(2) + std::tanh(2 * x(3)) + 0.2 * x(1) * x(1) + 0.01 * noise(rng);
}

void BM_LavaUpdate(benchmark::State& state) {
  const int m = static_cast<int>(state.range(0));
  const Index n = state.range(1);
  mova::sysid::LavaOptions options;
  options.sweeps = static_cast<int>(state.range(2));
  const Eigen::VectorXd centre = Eigen::VectorXd::Zero(4);
  const Eigen::VectorXd half = Eigen::VectorXd::Constant(4, 1.3 * 1.3);
  const mova::sysid::LatentBasis basis =
      m > 0 ? mova::sysid::LatentBasis(mova::sysid::BasisKind::kLaplace, m, centre, half)
            : mova::sysid::LatentBasis();
  const Index n_gamma = basis.size();
  Index nonzero = 0;
  for (auto _ : state) {
    std::mt19937_64 rng(1);
    mova::sysid::Lava lava(5, n_gamma, 1, options);
    Eigen::VectorXd x(4), phi(5), gamma(n_gamma), y(1);
    for (Index t = 0; t < n; ++t) {
      synthetic_sample(rng, t, x, y(0));
      phi << x, 1.0;
      if (n_gamma > 0) basis.evaluate(x, gamma);
      lava.update(phi, gamma, y);
    }
    nonzero = (lava.z().array() != 0.0).count();
    benchmark::DoNotOptimize(lava.z().data());
  }
  state.counters["n_gamma"] = static_cast<double>(n_gamma);
  state.counters["nonzero"] = static_cast<double>(nonzero);
  state.counters["V_MB"] = static_cast<double>(n_gamma * n_gamma) * 8.0 / 1e6;
  state.SetItemsProcessed(state.iterations() * n);
}

BENCHMARK(BM_LavaUpdate)
    ->ArgNames({"M", "N", "sweeps"})
    ->Args({0, 100000, 3})
    ->Args({3, 100000, 3})
    ->Args({5, 100000, 3})
    ->Args({5, 100000, 1})
    ->Iterations(1)
    ->Unit(benchmark::kSecond);

// The realistic case: Table 7.4's nonlinear servo controller, (na, nb) = (0, 2) with M = 5
// (nγ = 625 on [φ(t), φ̇(t), φ(t−1), φ̇(t−1)]), identified from 10^5 samples (2500 s) of the
// simulated servo. Its Z is sparse (the thesis: 36 of 625 non-zero), so the coordinate descent
// reads few columns of V.
void BM_LavaServo(benchmark::State& state) {
  mova::sim::ServoOptions o;
  o.nonlinear = true;
  o.samples = state.range(0);
  const mova::sim::ServoSimulation s = mova::sim::simulate_servo(o);
  mova::sysid::IdentificationData data;
  data.input.resize(s.phi_rad.size(), 2);
  data.input << s.phi_rad, s.dphi_rad_s;
  data.output = s.u_V;
  mova::sysid::IdentificationOptions options;
  options.orders = {0, 2, 0, true};
  options.basis_functions = 5;
  options.latent_lags = 2;
  Eigen::Index nonzero = 0;
  for (auto _ : state) {
    const mova::sysid::IdentifiedModel model = mova::sysid::identify({data}, options);
    nonzero = model.nonzero();
    benchmark::DoNotOptimize(model.z.data());
  }
  state.counters["n_gamma"] = 625;
  state.counters["nonzero"] = static_cast<double>(nonzero);
  state.SetItemsProcessed(state.iterations() * state.range(0));
}

BENCHMARK(BM_LavaServo)->ArgNames({"N"})->Arg(100000)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace
