// The orientation EKF with Ceres Jets: Paper I maximises the likelihood of the accelerometer
// innovations over the calibration parameters, differentiating through the filter. Here the
// Jet derivative of that likelihood is checked against central finite differences.

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>

#include "../../src/orientation/ekf_jet.hpp"
#include "../../src/orientation/ekf_likelihood.hpp"
#include "mova/orientation/ekf.hpp"
#include "mova/sim/scenarios.hpp"

namespace mova::orientation {
namespace {

using Jet = ceres::Jet<double, 2>;

// −2 log-likelihood of the accelerometer innovations, Σ eᵀS⁻¹e + log det S, when the
// accelerometer is corrected as y = (1 + scale) · y_x-axis, + offset on x.
template <typename T>
T neg2_log_likelihood(const sim::SimulatedRecording& sim, const T& scale, const T& offset) {
  OrientationOptions o = OrientationOptions::thesis();
  o.magnetometer = MagnetometerUse::kNone;
  o.acc_gate_rel = 1.0;  // keep the set of updates fixed while the parameters change
  OrientationEkf<T> ekf(o);
  Eigen::Matrix<T, 6, 6> P0 = Eigen::Matrix<T, 6, 6>::Zero();
  P0.template topLeftCorner<3, 3>().diagonal().setConstant(T(1e-4));
  const Eigen::Quaterniond q0 = from_wxyz<double>(sim.truth.q_ns.row(0).transpose());
  ekf.initialize(q0.cast<T>(), Eigen::Matrix<T, 3, 1>::Zero(), P0);
  const auto& imu = sim.recording.imu();
  T sum(0);
  for (Eigen::Index k = 0; k < sim.recording.size(); ++k) {
    const double dt = k == 0 ? 0.0 : sim.recording.t_s(k) - sim.recording.t_s(k - 1);
    Eigen::Matrix<T, 3, 1> acc = imu.acc.row(k).transpose().cast<T>();
    acc(0) = acc(0) * (T(1) + scale) + offset;
    ekf.update(imu.gyr.row(k).transpose().cast<T>(), acc, dt);
    if (!ekf.last().acc_used) continue;
    const auto& e = last_innovations(ekf).acc;
    const auto& S = last_innovations(ekf).acc_cov;
    sum += e.dot(S.inverse() * e) + log(S.determinant());
  }
  return sum;
}

TEST(OrientationEkfJet, LikelihoodGradientMatchesFiniteDifferences) {
  sim::ScenarioOptions so;
  so.rate_hz = 50.0;
  const sim::SimulatedRecording sim = sim::simulate_scenario("rotations", so);
  const double s0 = 0.01, b0 = 0.05;
  const Jet value = neg2_log_likelihood(sim, Jet(s0, 0), Jet(b0, 1));
  const double h = 1e-6;
  const double ds =
      (neg2_log_likelihood(sim, s0 + h, b0) - neg2_log_likelihood(sim, s0 - h, b0)) / (2 * h);
  const double db =
      (neg2_log_likelihood(sim, s0, b0 + h) - neg2_log_likelihood(sim, s0, b0 - h)) / (2 * h);
  EXPECT_NEAR(value.a, neg2_log_likelihood(sim, s0, b0), 1e-9 * std::abs(value.a));
  ASSERT_GT(std::abs(ds), 1.0);  // the likelihood does depend on the parameters
  EXPECT_NEAR(value.v(0), ds, 1e-5 * std::abs(ds));
  EXPECT_NEAR(value.v(1), db, 1e-5 * std::abs(db));
}

}  // namespace
}  // namespace mova::orientation
