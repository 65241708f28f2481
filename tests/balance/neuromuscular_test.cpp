// The neuromuscular controller of Paper III: the input nonlinearity (7.11)–(7.12) at points
// worked by hand, its FRF against (2.34)–(2.37) written out, and the delayed-loop stability
// check against the claims of default_balance_controller() and a time-domain run.
#include <gtest/gtest.h>

#include <cmath>

#include "mova/balance/neuromuscular.hpp"
#include "mova/core/error.hpp"
#include "mova/sim/balance.hpp"

namespace mova::balance {
namespace {

TEST(Neuromuscular, SigmoidNonlinearityAtHandWorkedPoints) {
  const SigmoidNonlinearity g;  // K = 1.2, b = 5, φ0 = 10°
  const double phi0 = 10.0 * M_PI / 180.0;
  EXPECT_NEAR(g(phi0), phi0, 1e-15);    // e^{φ'−b} = K − 1 at φ0: g = Kφ0 (K−1)/K = φ0
  EXPECT_NEAR(g(-phi0), -phi0, 1e-15);  // odd
  EXPECT_EQ(g(0.0), 0.0);
  // 1°: φ' = 0.1·(5 − ln 0.2) = 0.66094; g = 1.2·φ / (1 + e^{5 − 0.66094}).
  const double one = M_PI / 180.0;
  EXPECT_NEAR(g(one), 1.2 * one / (1.0 + std::exp(5.0 - 0.1 * (5.0 - std::log(0.2)))), 1e-15);
  EXPECT_LT(g(one), 0.02 * one);    // small angles are hardly corrected
  EXPECT_NEAR(g(1.0), 1.2, 1e-12);  // → Kφ for large angles
  SigmoidNonlinearity bad;
  bad.gain = 1.0;
  EXPECT_THROW(bad.validate(), ConfigError);
}

TEST(Neuromuscular, FrequencyResponseIsTheControllersTransferFunction) {
  const NeuromuscularController c = default_balance_controller();
  const double w = 2 * M_PI * 0.7;
  const std::complex<double> s(0, w);
  const std::complex<double> act = 16.8 * 16.8 / (s * s + 2 * 0.99 * 16.8 * s + 16.8 * 16.8);
  const Eigen::Matrix2cd H = c.frequency_response(w);
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) {
      const std::complex<double> expected =
          c.passive_gain(i, j) + s * c.passive_gain(i, j + 2) +
          std::exp(-s * 0.1) * act * (c.active_gain(i, j) + s * c.active_gain(i, j + 2));
      EXPECT_LT(std::abs(H(i, j) - expected), 1e-12 * std::abs(expected));
    }
  }
  // A PD controller: H = K + iωB (the thesis' stiffness and damping).
  const NeuromuscularController pd = pd_controller(joint_pd_gain(1000, 300, 400, 80));
  EXPECT_NEAR(pd.frequency_response(2.0)(0, 0).real(), 1000, 1e-12);
  EXPECT_NEAR(pd.frequency_response(2.0)(0, 0).imag(), 600, 1e-12);
  EXPECT_NEAR(pd.frequency_response(2.0)(1, 0).real(), -400, 1e-12);
}

TEST(Neuromuscular, DelayedLoopStabilityOfTheDefaultAndOfTheLqGain) {
  const biomech::DoublePendulum plant(biomech::winter_double_pendulum());
  const LoopStability ours = balance_loop_stability(plant, default_balance_controller());
  EXPECT_TRUE(ours.stable());
  // The header's ≥ 1 s⁻¹; 1.053 by a 0.5 ms delay line (no extrapolation), 1.058 extrapolated.
  EXPECT_NEAR(ours.decay_rate_1_s, 1.058, 0.005);
  // The LQ gain (2.39)–(2.41) for Q = diag(100, 100, 1e4, 10), R = I: stable without the
  // delay, on the edge of instability with 0.1 s of it (it decays at 0.04 s⁻¹: a push rings
  // for a minute) — why the default is not the LQ gain.
  NeuromuscularController lq = default_balance_controller();
  const control::LinearSystem lin = plant.linearise();
  const Eigen::MatrixXd A = lin.A - lin.B * lq.passive_gain;
  const control::CareSolution care = control::solve_care(
      A, lin.B, Eigen::Vector4d(100, 100, 1e4, 10).asDiagonal(), Eigen::Matrix2d::Identity());
  EXPECT_LT(care.residual, 1e-10);
  lq.active_gain = care.K;
  lq.delay_s = 0.0;
  lq.activation.enabled = false;
  EXPECT_TRUE(balance_loop_stability(plant, lq).stable());
  lq.delay_s = 0.1;
  lq.activation.enabled = true;
  const LoopStability delayed = balance_loop_stability(plant, lq);
  EXPECT_TRUE(delayed.stable());
  EXPECT_LT(delayed.decay_rate_1_s, 0.1);
  // A delay that is not a whole number of check steps.
  lq.delay_s = 0.1005;
  EXPECT_THROW((void)balance_loop_stability(plant, lq, 0.002), ConfigError);
}

TEST(Neuromuscular, DecayRateAgreesWithTheTimeDomainLoop) {
  // No disturbance, no noise, a 2° lean at t = 0: the envelope of the sway falls at the rate
  // the delayed discrete loop's eigenvalues give (its slowest mode dominates after a few s).
  sim::BalanceOptions o;
  o.disturbance.amplitude = 1e-12;
  o.internal_noise.variance = 0.0;
  o.initial_phi_rad = Eigen::Vector2d(0.035, 0.035);
  o.duration_s = 24.0;
  const sim::BalanceSimulation s = sim::simulate_balance(o);
  const auto peak = [&](double from, double to) {
    return s.phi_rad
        .middleRows(static_cast<Eigen::Index>(from * 100),
                    static_cast<Eigen::Index>((to - from) * 100))
        .cwiseAbs()
        .maxCoeff();
  };
  const double measured = std::log(peak(8, 12) / peak(20, 24)) / 12.0;
  EXPECT_NEAR(measured, s.stability.decay_rate_1_s, 0.15 * s.stability.decay_rate_1_s)
      << "time domain " << measured << " 1/s";
}

TEST(Neuromuscular, SensoryWeightingIsTheWeightedSum) {
  // (2.46): weights (0.1, 0.2, 0.7) on three estimates of the sway.
  EXPECT_NEAR(sensory_weighting({0.1, 0.2, 0.7}, {0.02, 0.03, 0.01}), 0.002 + 0.006 + 0.007, 1e-15);
}

}  // namespace
}  // namespace mova::balance
