// The balance closed loop (Paper III 7.3) against its own equations, the controller's analytic
// frequency response, and the inverse-dynamics torque estimate against the simulator's truth.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "mova/balance/torque.hpp"
#include "mova/control/frf.hpp"
#include "mova/core/error.hpp"
#include "mova/sim/balance.hpp"
#include "mova/sysid/metrics.hpp"

namespace mova::sim {
namespace {

double rms(const Eigen::Ref<const Eigen::MatrixXd>& x) {
  return std::sqrt(x.squaredNorm() / static_cast<double>(x.size()));
}

const BalanceSimulation& default_run() {
  static const BalanceSimulation sim = simulate_balance({});
  return sim;
}

TEST(Balance, DefaultLoopIsStableAndItsSamplesObeyTheModel) {
  const BalanceSimulation& s = default_run();
  ASSERT_EQ(s.t_s.size(), 8001);
  EXPECT_NEAR(s.t_s(8000), 80.0, 1e-9);
  EXPECT_GT(s.stability.decay_rate_1_s, 0.9);
  // d as recorded (phasor recurrence) against the multisine's own sum of sines.
  const Eigen::MatrixXd d = s.disturbance.sample(s.t_s);
  EXPECT_LT((d - s.disturbance_Nm).cwiseAbs().maxCoeff(), 1e-9);
  // φ̇(k+1) − φ̇(k−1) against Simpson's integral of the linearised plant's (2.25) φ̈ driven by
  // the recorded T + d: the samples obey the model they were simulated with.
  const biomech::DoublePendulum plant(biomech::winter_double_pendulum());
  const control::LinearSystem lin = plant.linearise();
  const auto accel = [&](Eigen::Index k) {
    Eigen::Vector4d x;
    x << s.phi_rad.row(k).transpose(), s.dphi_rad_s.row(k).transpose();
    const Eigen::Vector2d u = (s.torque_Nm.row(k) + s.disturbance_Nm.row(k)).transpose();
    return Eigen::Vector2d((lin.A * x + lin.B * u).tail<2>());
  };
  double err = 0, scale = 0;
  for (Eigen::Index k = 1; k + 1 < s.t_s.size(); ++k) {
    if (std::abs(k - 4000) <= 1) continue;  // d2 changes sign at 40 s: φ̈ jumps there
    const Eigen::Vector2d model = 0.01 / 3 * (accel(k - 1) + 4 * accel(k) + accel(k + 1));
    const Eigen::Vector2d change = (s.dphi_rad_s.row(k + 1) - s.dphi_rad_s.row(k - 1)).transpose();
    err += (model - change).squaredNorm();
    scale += change.squaredNorm();
  }
  std::cout << "relative mismatch of the samples and the model " << std::sqrt(err / scale) << "\n";
  EXPECT_LT(std::sqrt(err / scale), 1e-4);
  // The IMUs: the gyroscope's y axis is φ̇ plus noise of variance 1e-5 (7.3).
  const Eigen::VectorXd e = s.imu_legs.gyr.col(1) - s.dphi_rad_s.col(0);
  EXPECT_NEAR(e.squaredNorm() / static_cast<double>(e.size()), 1e-5, 1e-6);
  // Along the trunk the accelerometer reads g cos φ2 plus the small centripetal terms.
  EXPECT_NEAR(s.imu_trunk.acc.col(2).mean(), 9.81 * s.phi_rad.col(1).array().cos().mean(), 0.1);
}

TEST(Balance, SwayAndTorquesAreOfPaperIIIsSize) {
  // Paper III's Table 7.1: RMSE 8.7 Nm at FIT 94.3 % ⇒ ankle torque rms ≈ 8.7 / 0.057 ≈ 150 Nm;
  // hip 6.7 / 0.05 ≈ 130 Nm. Ours must be of that order (a factor 2 either way).
  const BalanceSimulation& s = default_run();
  std::cout << "sway rms [deg] " << rms(s.phi_rad.col(0)) * 57.2958 << ", "
            << rms(s.phi_rad.col(1)) * 57.2958 << "; torque rms [Nm] " << rms(s.torque_Nm.col(0))
            << ", " << rms(s.torque_Nm.col(1)) << "\n";
  EXPECT_GT(rms(s.torque_Nm.col(0)), 75.0);
  EXPECT_LT(rms(s.torque_Nm.col(0)), 300.0);
  EXPECT_GT(rms(s.torque_Nm.col(1)), 65.0);
  EXPECT_LT(rms(s.torque_Nm.col(1)), 260.0);
  EXPECT_NEAR(rms(s.disturbance_Nm.col(0)), 10.0 * std::sqrt(27.0 / 2.0), 0.5);
}

// Largest |estimated H_ij| / |H_ij| − 1 over the excited frequencies, the loop's true signals
// in periods 2 and 4 (after the start-up and the sign change of d2 at 40 s, 7.3).
double worst_frf_error(const BalanceOptions& o, const BalanceSimulation& s) {
  control::FrfOptions frf_options;
  frf_options.skip_s = 20.0;
  frf_options.settle_after_s = {o.disturbance.invert_after_periods * o.disturbance.period_s};
  const control::FrequencyResponse frf = control::estimate_frf(
      s.disturbance_Nm, s.torque_Nm, s.phi_rad, 100.0, s.disturbance.f_hz, 2000, frf_options);
  double worst = 0;
  for (Eigen::Index k = 0; k < frf.f_hz.size(); ++k) {
    const Eigen::Matrix2cd h = o.controller.frequency_response(2 * M_PI * frf.f_hz(k));
    for (int i = 0; i < 2; ++i) {
      for (int j = 0; j < 2; ++j) {
        if (std::abs(h(i, j)) < 1e-9) continue;
        worst = std::max(
            worst,
            std::abs(std::abs(frf.H[static_cast<std::size_t>(k)](i, j)) / std::abs(h(i, j)) - 1.0));
      }
    }
  }
  return worst;
}

TEST(Balance, FrfOfAPdControllerMatchesItsAnalyticResponse) {
  // Issue target: within 5 % in magnitude over the excited band (27 lines, 0.05–5 Hz).
  BalanceOptions o;
  o.controller = balance::pd_controller(balance::joint_pd_gain(1500, 400, 600, 150));
  const double worst = worst_frf_error(o, simulate_balance(o));
  std::cout << "PD FRF: worst magnitude error " << worst << "\n";
  EXPECT_LT(worst, 1e-3);
}

TEST(Balance, FrfOfTheDelayedControllerAndTheInternalNoise) {
  // Without v the joint input–output estimate is exact (4e-5 measured); v (7.3) is what the
  // controller senses but the FRF cannot see, so with it the estimate needs many periods:
  // 2 steady periods give up to ~50 % error at 5 Hz, 18 periods 9 % (measured).
  BalanceOptions o;
  o.internal_noise.variance = 0.0;
  EXPECT_LT(worst_frf_error(o, simulate_balance(o)), 1e-3);
  o = {};
  o.duration_s = 400.0;
  o.disturbance.invert_after_periods = 10;
  const double noisy = worst_frf_error(o, simulate_balance(o));
  std::cout << "delayed controller with v, 18 periods: worst magnitude error " << noisy << "\n";
  EXPECT_LT(noisy, 0.10);
}

TEST(Balance, TorqueFromTheImusAgainstTheTruth) {
  const BalanceOptions o;
  const Recording rec = balance_recording(default_run(), o);
  const balance::BalanceTorqueResult r = balance::estimate_balance_torque(rec);
  const Eigen::Index n = rec.size() - 1;
  const sysid::FitMetrics fit =
      sysid::fit_metrics(default_run().torque_Nm.topRows(n), r.estimate.torque.topRows(n));
  std::cout << "torque RMSE [Nm] " << fit.rmse.transpose() << ", FIT [%] "
            << fit.fit_pct.transpose() << "\n";
  // Measured 87.5 / 94.6 % (14.6 / 5.4 Nm): the EKF's leg angle is 0.48° off (its
  // accelerometer sees the legs' own acceleration), and λ = 1e-4 smooths the 5 Hz components.
  EXPECT_GT(fit.fit_pct(0), 85.0);
  EXPECT_GT(fit.fit_pct(1), 92.0);
  // The thesis' windows of 1000 / 50 agree with the whole-record solution.
  balance::BalanceTorqueOptions windowed;
  windowed.solver.window_samples = 1000;
  const balance::BalanceTorqueResult w = balance::estimate_balance_torque(rec, windowed);
  EXPECT_EQ(w.estimate.windows, 8);  // 0, 950, …, 6650: the rest joins the last
  const sysid::FitMetrics fit_w =
      sysid::fit_metrics(default_run().torque_Nm.topRows(n), w.estimate.torque.topRows(n));
  EXPECT_NEAR(fit_w.fit_pct(0), fit.fit_pct(0), 1.0);
}

TEST(Balance, BadParameters) {
  const auto message = [](const BalanceOptions& o) {
    try {
      (void)simulate_balance(o);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  BalanceOptions o;
  o.step_s = 0.003;
  EXPECT_NE(message(o).find("does not divide"), std::string::npos) << message(o);
  o = {};
  o.max_delay_s = 0.05;
  EXPECT_NE(message(o).find("longer than the delay buffer"), std::string::npos) << message(o);
  o = {};
  o.controller.delay_s = 0.0005;
  EXPECT_NE(message(o).find("shorter than the integration step"), std::string::npos);
  o = {};
  o.controller.active_gain *= 0.3;  // below the gravitational stiffness
  EXPECT_NE(message(o).find("unstable parameter set"), std::string::npos) << message(o);
  o = {};
  o.disturbance.channels = 1;
  EXPECT_NE(message(o).find("2 channels"), std::string::npos) << message(o);
  o = {};
  o.linear_plant = false;
  o.disturbance.amplitude = 40.0;
  EXPECT_NE(message(o).find("fell"), std::string::npos) << message(o);
}

}  // namespace
}  // namespace mova::sim
