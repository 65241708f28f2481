// Paper I's likelihood through the EKF: the Jet derivatives against central differences of the
// value, the finite-difference variant against the exact one, and Gauss–Newton against the
// simulator's truth.

#include "mova/calibration/likelihood.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "mova/calibration/accelerometer.hpp"
#include "mova/core/error.hpp"
#include "mova/core/rotation.hpp"
#include "mova/sim/scenarios.hpp"
#include "mova/sim/simulator.hpp"
#include "mova/sim/trajectory.hpp"

namespace mova::calibration {
namespace {

// The thesis' Monte Carlo setting (5.4.3) with one fixed, strongly miscalibrated sensor: 10 s
// at rest, then a full turn about each sensor axis.
sim::SimulatedRecording miscalibrated_rotations(std::uint64_t seed) {
  sim::SimulationOptions so;
  so.with_mag = false;
  so.seed = seed;
  so.sensor = sim::SensorModel::ideal();
  so.sensor.acc.gain << 1.2, 0.1, -0.05, 0.02, 0.8, 0.15, -0.1, 0.05, 1.1;
  so.sensor.acc.bias << 0.4, -0.7, 0.2;
  so.sensor.acc.noise_density.setConstant(std::sqrt(0.01 / so.rate_hz));
  so.sensor.gyr.bias << 0.3, -0.2, 0.5;
  so.sensor.gyr.noise_density.setConstant(std::sqrt(0.003 / so.rate_hz));
  return sim::simulate(
      sim::axis_rotations(quat_from_euler<double>(Eigen::Vector3d(0.3, -0.2, 1.0))), so);
}

AccCalibrationOptions thesis_options() {
  AccCalibrationOptions o;
  o.initial_rest = TimeSpan{0.0, 9.9};
  o.gyr_midpoint = true;  // the simulator's rates are instantaneous
  return o;
}

TEST(CalibrationLikelihood, JetGradientIsTheDerivativeOfTheValue) {
  const auto sim = miscalibrated_rotations(3);
  const AccCalibrationResult r = calibrate_accelerometer(sim.recording, thesis_options());
  ASSERT_TRUE(r.ok()) << r.message;
  const CalibrationData data = calibration_data(sim.recording, r, thesis_options());
  // Away from the optimum, where the gradient is large.
  CalibrationParameters theta = pack_calibration(sim.sensor.acc.gain, sim.sensor.acc.bias);
  theta += CalibrationParameters::LinSpaced(12, -0.02, 0.03);
  const LikelihoodEvaluation e = evaluate_likelihood(data, theta, DerivativeMethod::kExact);
  EXPECT_NEAR(e.cost, negative_log_likelihood(data, theta), 1e-9 * std::abs(e.cost));
  for (int i = 0; i < 12; ++i) {
    const double h = 1e-6;
    CalibrationParameters plus = theta, minus = theta;
    plus(i) += h;
    minus(i) -= h;
    const double fd =
        (negative_log_likelihood(data, plus) - negative_log_likelihood(data, minus)) / (2 * h);
    EXPECT_NEAR(e.gradient(i), fd, 1e-5 * std::abs(fd) + 1e-3) << "parameter " << i;
  }
  ASSERT_GT(e.gradient.cwiseAbs().maxCoeff(), 100.0);  // the test point is far from the optimum
}

TEST(CalibrationLikelihood, FiniteDifferencesAgreeWithTheJets) {
  const auto sim = miscalibrated_rotations(4);
  const AccCalibrationResult r = calibrate_accelerometer(sim.recording, thesis_options());
  const CalibrationData data = calibration_data(sim.recording, r, thesis_options());
  const CalibrationParameters theta =
      pack_calibration(r.calibration.D, r.calibration.b) + CalibrationParameters::Constant(0.01);
  const LikelihoodEvaluation exact = evaluate_likelihood(data, theta, DerivativeMethod::kExact);
  const LikelihoodEvaluation fd =
      evaluate_likelihood(data, theta, DerivativeMethod::kFiniteDifference);
  EXPECT_NEAR(exact.cost, fd.cost, 1e-12 * std::abs(fd.cost));
  EXPECT_EQ(exact.updates, fd.updates);
  EXPECT_LT((exact.gradient - fd.gradient).norm(), 1e-6 * exact.gradient.norm());
  EXPECT_LT((exact.fisher - fd.fisher).norm(), 1e-6 * exact.fisher.norm());
}

// Gauss–Newton recovers the simulator's D and b within the uncertainty it reports: every
// parameter within 4.5 standard deviations of the inverse Fisher matrix, and those deviations
// small (a wrong covariance could make the first check pass alone).
TEST(CalibrationLikelihood, GaussNewtonRecoversTheTruthWithinItsCovariance) {
  const auto sim = miscalibrated_rotations(5);
  const AccCalibrationResult r = calibrate_accelerometer(sim.recording, thesis_options());
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_LE(r.iterations, 6);
  const CalibrationParameters truth = pack_calibration(sim.sensor.acc.gain, sim.sensor.acc.bias);
  const CalibrationParameters estimate = pack_calibration(r.calibration.D, r.calibration.b);
  const CalibrationParameters sigma = r.covariance.diagonal().cwiseSqrt();
  for (int i = 0; i < 12; ++i) {
    EXPECT_LT(std::abs(estimate(i) - truth(i)), 4.5 * sigma(i)) << "parameter " << i;
    EXPECT_LT(sigma(i), i < 9 ? 3e-3 : 2e-2) << "parameter " << i;
  }
}

TEST(CalibrationLikelihood, ThesisStartFromIdentityConvergesToTheSameOptimum) {
  const auto sim = miscalibrated_rotations(6);
  AccCalibrationOptions o = thesis_options();
  const AccCalibrationResult fitted = calibrate_accelerometer(sim.recording, o);
  o.initialise_from_poses = false;
  const AccCalibrationResult identity = calibrate_accelerometer(sim.recording, o);
  ASSERT_TRUE(fitted.ok() && identity.ok());
  EXPECT_EQ(identity.start, CalibrationStart::kIdentity);
  EXPECT_EQ(fitted.start, CalibrationStart::kEllipsoid);
  EXPECT_GT(identity.iterations, fitted.iterations);
  EXPECT_LT((identity.calibration.D - fitted.calibration.D).norm(), 1e-5);
  EXPECT_NEAR(identity.cost, fitted.cost, 1e-6 * std::abs(fitted.cost));
}

TEST(CalibrationLikelihood, SolverOptionsAreValidated) {
  GaussNewtonOptions o;
  o.max_iterations = 0;
  EXPECT_THROW(o.validate(), ConfigError);
  o = {};
  o.min_step = 1.0;
  EXPECT_THROW(o.validate(), ConfigError);
}

}  // namespace
}  // namespace mova::calibration
