// Orientation EKF (docs/orientation.md): accuracy against the simulator's ground truth, statistical
// consistency (NEES/NIS against χ² bounds), the smoother, frames, bad input, and real BROAD
// trials against their optical reference.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <numbers>
#include <string>

#include "../../src/orientation/ekf_likelihood.hpp"
#include "mova/core/error.hpp"
#include "mova/core/rotation.hpp"
#include "mova/io/reader.hpp"
#include "mova/orientation/ekf.hpp"
#include "mova/orientation/estimate.hpp"
#include "mova/sim/scenarios.hpp"
#include "mova/sim/simulator.hpp"
#include "mova/sim/trajectory.hpp"
#include "test_support.hpp"

namespace mova::orientation {
namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;
constexpr double kDeg = std::numbers::pi / 180.0;

sim::ScenarioOptions scenario(double rate_hz = 100.0, std::uint64_t seed = 1) {
  sim::ScenarioOptions o;
  o.rate_hz = rate_hz;
  o.seed = seed;
  return o;
}

// The defaults, but integrating the simulator's instantaneous rate with the mid-point rule
// (OrientationOptions::gyr_midpoint explains why real sensors are better served without it).
OrientationOptions for_simulator() {
  OrientationOptions o;
  o.gyr_midpoint = true;
  return o;
}

// BROAD-style errors of an estimate against the simulator's truth, over samples [from, N).
OrientationErrors errors_against_truth(const OrientationResult& r, const sim::GroundTruth& truth,
                                       Eigen::Index from = 0) {
  std::vector<bool> mask(static_cast<std::size_t>(r.q_ns.rows()), false);
  for (Eigen::Index k = from; k < r.q_ns.rows(); ++k) mask[static_cast<std::size_t>(k)] = true;
  return orientation_errors(r.q_ns, truth.q_ns, mask);
}

TEST(OrientationErrors, KnownRotationsGiveTheirAngles) {
  // q_est = Rz(10°) ⊙ q_ref: a pure heading error in the earth frame; Rx(10°): pure inclination.
  Quaternions ref(3, 4), heading(3, 4), tilt(3, 4);
  const Quaterniond rz = quat_from_angle_axis<double>(Vector3d::UnitZ(), 10 * kDeg);
  const Quaterniond rx = quat_from_angle_axis<double>(Vector3d::UnitX(), 10 * kDeg);
  for (int k = 0; k < 3; ++k) {
    const Quaterniond q = quat_from_angle_axis<double>(Vector3d(1, k, 2), 0.3 + k);
    ref.row(k) = to_wxyz(q).transpose();
    heading.row(k) = to_wxyz(quat_mul(rz, q)).transpose();
    tilt.row(k) = to_wxyz(quat_mul(rx, q)).transpose();
  }
  ref(1, 0) = std::nan("");  // occluded reference: skipped
  const OrientationErrors h = orientation_errors(heading, ref);
  EXPECT_EQ(h.samples, 2u);
  EXPECT_NEAR(h.heading_rmse_deg, 10.0, 1e-9);
  EXPECT_NEAR(h.inclination_rmse_deg, 0.0, 1e-9);
  EXPECT_NEAR(h.total_rmse_deg, 10.0, 1e-9);
  const OrientationErrors t = orientation_errors(tilt, ref);
  EXPECT_NEAR(t.inclination_rmse_deg, 10.0, 1e-9);
  EXPECT_NEAR(t.heading_rmse_deg, 0.0, 1e-9);
  EXPECT_THROW((void)orientation_errors(tilt, ref, {false, false, false}), InputError);
}

TEST(OrientationEkf, StaticSensorWithBiasConvergesToTheTruth) {
  // MEMS model: ~1°/s gyro bias, 10 mg acc bias, hard iron; 60 s at rest.
  sim::ScenarioOptions so = scenario();
  so.duration_s = 60.0;
  const sim::SimulatedRecording sim = sim::simulate_scenario("static", so);
  const OrientationResult r = estimate_orientation(sim.recording, for_simulator());
  const Eigen::Index n = r.q_ns.rows();
  const OrientationErrors e = errors_against_truth(r, sim.truth, n - 100);
  // Inclination: an acc bias of 10 mg tilts the vertical by up to atan(0.01·√2) ≈ 0.8°; heading:
  // hard iron of ~10 µT on a 21 µT horizontal field turns it by up to ~25° (what TRIAD sees),
  // so only the inclination is checked tightly here.
  EXPECT_LT(e.inclination_rmse_deg, 1.0);
  // The bias is the rest mean of the gyroscope (3.30), refined at rest.
  const Vector3d bias_error =
      r.gyr_bias.row(n - 1).transpose() - sim.truth.gyr_bias.row(n - 1).transpose();
  EXPECT_LT(bias_error.norm(), 3e-4) << bias_error.transpose();
  EXPECT_GT(r.count(kAtRest), static_cast<std::size_t>(0.9 * static_cast<double>(n)));
}

TEST(OrientationEkf, IdealSensorRotationsAreTrackedExactly) {
  // No sensor errors, and the simulator's gyroscope gives the instantaneous rate: with the
  // mid-point integration the filter follows the three full turns (up to 2.9 rad/s) exactly.
  sim::ScenarioOptions so = scenario(200.0);
  so.ideal_sensor = true;
  const sim::SimulatedRecording sim = sim::simulate_scenario("rotations", so);
  for (const MagnetometerUse use : {MagnetometerUse::kNone, MagnetometerUse::kInitialHeading,
                                    MagnetometerUse::kHeading, MagnetometerUse::kVector}) {
    OrientationOptions o;
    o.magnetometer = use;
    o.gyr_midpoint = true;
    o.rest_detection = false;
    OrientationErrors e = errors_against_truth(estimate_orientation(sim.recording, o), sim.truth);
    // 6D: the heading is relative to the start and only the inclination is defined.
    EXPECT_LT(use == MagnetometerUse::kNone ? e.inclination_rmse_deg : e.total_rmse_deg, 1e-3)
        << to_string(use);
    // Rest detection costs a little: the first samples of each turn still count as rest.
    o.rest_detection = true;
    e = errors_against_truth(estimate_orientation(sim.recording, o), sim.truth);
    EXPECT_LT(e.inclination_rmse_deg, 0.05) << to_string(use);
    // The thesis' first-order step lags by ω·T/2 ≈ 0.4° at the peak rate.
    o.gyr_midpoint = false;
    o.rest_detection = false;
    e = errors_against_truth(estimate_orientation(sim.recording, o), sim.truth);
    EXPECT_GT(e.inclination_rmse_deg, 0.05) << to_string(use);
    EXPECT_LT(e.inclination_rmse_deg, 0.4) << to_string(use);
  }
}

// MEMS noise and gyroscope bias, but calibrated accelerometer and magnetometer (Paper I's job):
// a 10 mg accelerometer bias tilts the vertical by ~0.8° and hard iron turns the heading by tens
// of degrees, errors no orientation filter can see.
sim::SimulationOptions calibrated_mems(const sim::ScenarioOptions& so) {
  sim::SimulationOptions o = sim::base_simulation_options(so);
  o.sensor.acc.bias.setZero();
  o.sensor.acc.gain.setIdentity();
  o.sensor.mag.bias.setZero();
  o.sensor.mag.gain.setIdentity();
  return o;
}

Quaterniond tilted_pose() { return quat_from_angle_axis<double>(Vector3d(0.3, -0.5, 1.0), 0.7); }

TEST(OrientationEkf, MemsRotationsWithinAFewTenthsOfADegree) {
  const sim::ScenarioOptions so = scenario(100.0, 3);
  const sim::SimulatedRecording sim =
      sim::simulate(sim::axis_rotations(tilted_pose()), calibrated_mems(so));
  const OrientationResult r = estimate_orientation(sim.recording, for_simulator());
  const OrientationErrors e = errors_against_truth(r, sim.truth);
  // Gyroscope integration alone (bias ~1°/s) drifts by tens of degrees over the 31 s.
  EXPECT_LT(e.inclination_rmse_deg, 0.5);
  EXPECT_LT(e.total_rmse_deg, 1.5);
}

sim::RandomMotionOptions hand_motion(double duration_s) {
  sim::RandomMotionOptions m;
  m.duration_s = duration_s;
  m.initial_rest_s = 5.0;
  m.position_amplitude_m = 0.2;
  m.max_frequency_hz = 1.0;
  return m;
}

TEST(OrientationEkf, MagneticDisturbanceIsRejectedAndTheHeadingHolds) {
  // 30 µT added in the navigation frame for 20 s (a steel cabinet), during random motion: the
  // norm grows by ~50 % and the horizontal field turns by ~26°.
  sim::SimulationOptions o = calibrated_mems(scenario(100.0, 5));
  o.disturbances.push_back({{40.0, 60.0}, Vector3d(15.0, 10.0, -20.0)});
  const sim::SimulatedRecording sim =
      sim::simulate(sim::random_motion(tilted_pose(), hand_motion(90.0), 11), o);
  OrientationOptions with = for_simulator();
  OrientationOptions without = for_simulator();
  without.mag_rejection = false;
  const OrientationResult a = estimate_orientation(sim.recording, with);
  const OrientationResult b = estimate_orientation(sim.recording, without);
  std::size_t disturbed = 0, flagged = 0, false_alarms = 0;
  for (Eigen::Index k = 0; k < sim.truth.q_ns.rows(); ++k) {
    const bool truly = sim.truth.mag_disturbed(k) > 0.5;
    const bool seen = (a.flags[static_cast<std::size_t>(k)] & kMagDisturbed) != 0;
    disturbed += truly ? 1 : 0;
    flagged += truly && seen ? 1 : 0;
    false_alarms += !truly && seen ? 1 : 0;
  }
  EXPECT_GT(static_cast<double>(flagged), 0.95 * static_cast<double>(disturbed))
      << a.brief_report();
  // After the disturbance, updates resume once the field agrees again for mag_min_undisturbed_s.
  EXPECT_LT(static_cast<double>(false_alarms), 0.05 * static_cast<double>(sim.truth.q_ns.rows()));
  // Over the disturbance and the 30 s after it, rejection keeps the heading; without it the
  // filter follows the disturbed field.
  std::vector<bool> window(static_cast<std::size_t>(sim.truth.q_ns.rows()), false);
  for (Eigen::Index k = 0; k < sim.truth.q_ns.rows(); ++k) {
    window[static_cast<std::size_t>(k)] = sim.recording.t_s(k) >= 40.0;
  }
  const OrientationErrors ea = orientation_errors(a.q_ns, sim.truth.q_ns, window);
  const OrientationErrors eb = orientation_errors(b.q_ns, sim.truth.q_ns, window);
  EXPECT_LT(ea.heading_rmse_deg, 2.0);
  EXPECT_GT(eb.heading_rmse_deg, 2.0 * ea.heading_rmse_deg);
  // Resuming at once after the field agrees again still rejects the disturbed samples.
  with.mag_min_undisturbed_s = 0.0;
  const OrientationResult c = estimate_orientation(sim.recording, with);
  EXPECT_GT(static_cast<double>(c.count(kMagDisturbed)), 0.95 * static_cast<double>(disturbed));
  EXPECT_LT(orientation_errors(c.q_ns, sim.truth.q_ns, window).heading_rmse_deg, 2.0);
}

TEST(OrientationEkf, ANewHomogeneousFieldBecomesTheReference) {
  // From 20 s on, the vertical field is 15 µT stronger for good (another building). After
  // 20 s of turning in it the filter adopts it: norm and dip from the new field, north kept.
  sim::SimulationOptions o = calibrated_mems(scenario(100.0, 6));
  o.disturbances.push_back({{20.0, 1e9}, Vector3d(0.0, 0.0, -15.0)});
  const sim::SimulatedRecording sim =
      sim::simulate(sim::random_motion(tilted_pose(), hand_motion(120.0), 12), o);
  for (const MagnetometerUse use : {MagnetometerUse::kHeading, MagnetometerUse::kVector}) {
    OrientationOptions f = for_simulator();
    f.magnetometer = use;
    const OrientationResult r = estimate_orientation(sim.recording, f);
    const std::size_t late = static_cast<std::size_t>(9000);  // 90 s
    std::size_t rejected_late = 0;
    for (std::size_t k = late; k < r.flags.size(); ++k)
      rejected_late += (r.flags[k] & kMagDisturbed) ? 1 : 0;
    EXPECT_EQ(rejected_late, 0u) << to_string(use);
    std::vector<bool> window(r.flags.size(), false);
    for (std::size_t k = late; k < r.flags.size(); ++k) window[k] = true;
    const OrientationErrors e = orientation_errors(r.q_ns, sim.truth.q_ns, window);
    EXPECT_LT(e.inclination_rmse_deg, 0.8) << to_string(use);
    EXPECT_LT(e.heading_rmse_deg, 2.0) << to_string(use);
  }
}

TEST(OrientationEkf, SmootherIsBetterThanTheFilter) {
  // Rotation without translation: the errors are those of noise and gyroscope bias, which the
  // smoother averages from both sides. (With strong translation the low-passed accelerometer's
  // residual dominates; it is coloured and neither pass removes it.)
  sim::RandomMotionOptions m = hand_motion(60.0);
  m.position_amplitude_m = 0.0;
  const sim::SimulatedRecording sim =
      sim::simulate(sim::random_motion(tilted_pose(), m, 21), calibrated_mems(scenario(100.0, 7)));
  OrientationOptions o = for_simulator();
  const OrientationResult online = estimate_orientation(sim.recording, o);
  o.smooth = true;
  const OrientationResult offline = estimate_orientation(sim.recording, o);
  EXPECT_TRUE(offline.smoothed);
  const OrientationErrors e_on = errors_against_truth(online, sim.truth);
  const OrientationErrors e_off = errors_against_truth(offline, sim.truth);
  EXPECT_LT(e_off.total_rmse_deg, 0.8 * e_on.total_rmse_deg)
      << e_off.total_rmse_deg << " vs " << e_on.total_rmse_deg;
  // The smoothed covariance is never larger than the filtered one.
  for (Eigen::Index k = 0; k < online.q_ns.rows(); k += 97) {
    for (int a = 0; a < 3; ++a) {
      EXPECT_LE(offline.orientation_std_rad(k, a), online.orientation_std_rad(k, a) * (1 + 1e-9));
    }
  }
}

TEST(OrientationEkf, EveryNavigationFrameMatchesItsTruth) {
  for (const NavFrame frame : {NavFrame::kEnu, NavFrame::kNwu, NavFrame::kNed}) {
    sim::ScenarioOptions so = scenario(100.0, 2);
    so.frame = frame;
    const sim::SimulatedRecording sim =
        sim::simulate(sim::axis_rotations(tilted_pose()), calibrated_mems(so));
    OrientationOptions o = for_simulator();
    o.frame = frame;
    const OrientationResult r = estimate_orientation(sim.recording, o);
    // BROAD's heading is about z, which is ±up in all three frames.
    EXPECT_LT(errors_against_truth(r, sim.truth).total_rmse_deg, 1.5) << to_string(frame);
  }
}

TEST(OrientationEkf, FirstPoseFrameIsTheRelativeRotation) {
  // R(1) = I (Paper IV): q_k relative to the first sample, q_ns(0)* ⊙ q_ns(k).
  const sim::SimulatedRecording sim =
      sim::simulate(sim::axis_rotations(tilted_pose()), calibrated_mems(scenario(100.0, 2)));
  OrientationOptions o = for_simulator();
  const OrientationResult absolute = estimate_orientation(sim.recording, o);
  o.initial_pose = InitialPose::kIdentity;
  const OrientationResult relative = estimate_orientation(sim.recording, o);
  EXPECT_TRUE(equal_up_to_sign<double>(from_wxyz<double>(relative.q_ns.row(0).transpose()),
                                       Quaterniond::Identity(), 1e-12));
  const Quaterniond q0 = from_wxyz<double>(absolute.q_ns.row(0).transpose());
  const Quaterniond true0 = from_wxyz<double>(sim.truth.q_ns.row(0).transpose());
  double worst = 0.0;
  for (Eigen::Index k = 0; k < sim.recording.size(); k += 10) {
    const Quaterniond rel = from_wxyz<double>(relative.q_ns.row(k).transpose());
    const Quaterniond expected =
        quat_mul(conjugate(q0), from_wxyz<double>(absolute.q_ns.row(k).transpose()));
    EXPECT_LT(angle_between<double>(rel, expected), 1e-9);
    const Quaterniond truth =
        quat_mul(conjugate(true0), from_wxyz<double>(sim.truth.q_ns.row(k).transpose()));
    worst = std::max(worst, angle_between<double>(rel, truth));
  }
  EXPECT_LT(worst, 3.0 * kDeg);  // against the true relative rotation
}

// Consistency: with the thesis' filter (raw accelerometer, no low-pass) on a sensor whose only
// errors are the white noises the filter assumes, the normalised innovation squared (NIS) of the
// accelerometer update is χ²(3), and the normalised estimation error squared (NEES) of the
// inclination (the horizontal components of η; the heading of a 6D filter is not observable and
// keeps its one initial draw) is χ²(2).
TEST(OrientationEkf, ThesisFilterIsConsistentOnWhiteNoise) {
  sim::ScenarioOptions so = scenario(200.0, 9);
  sim::SimulationOptions o = sim::base_simulation_options(so);
  o.sensor = sim::SensorModel::ideal();
  const double acc_density = 3e-3, gyr_density = 2e-4;
  o.sensor.acc.noise_density.setConstant(acc_density);
  o.sensor.gyr.noise_density.setConstant(gyr_density);
  o.with_mag = false;
  sim::RandomMotionOptions m = hand_motion(120.0);
  m.position_amplitude_m = 0.0;  // no translation: the accelerometer measures gravity only
  m.angle_amplitude_rad = 0.4;
  m.max_frequency_hz = 0.3;
  const sim::SimulatedRecording sim = sim::simulate(sim::random_motion(tilted_pose(), m, 4), o);

  OrientationOptions f = OrientationOptions::thesis();
  f.magnetometer = MagnetometerUse::kNone;
  f.acc_noise_density_m_s2_sqrt_hz = acc_density;
  f.gyr_noise_density_rad_s_sqrt_hz = gyr_density;
  f.acc_gate_rel = 1.0;   // the gate would cut the tails of the noise and bias the NIS
  f.gyr_midpoint = true;  // the simulator's rate is instantaneous
  OrientationEkf<double> ekf(f);
  const Eigen::Index n = sim.recording.size();
  Eigen::Matrix<double, 6, 6> P0 = Eigen::Matrix<double, 6, 6>::Zero();
  P0.topLeftCorner<3, 3>().diagonal().setConstant(std::pow(0.5 * kDeg, 2));
  // Start from the truth perturbed by a draw from P0, so that the start is consistent too.
  const Quaterniond q0 = quat_mul(exp_q<double>(Vector3d(0.3, -0.4, 0.2) * 0.5 * kDeg),
                                  from_wxyz<double>(sim.truth.q_ns.row(0).transpose()));
  ekf.initialize(q0, Vector3d::Zero(), P0);
  double nis = 0.0, nees = 0.0, lag1 = 0.0, var = 0.0;
  Vector3d previous = Vector3d::Zero();
  Eigen::Index updates = 0;
  const Eigen::Index skip = 200;  // the first second, while P settles
  for (Eigen::Index k = 0; k < n; ++k) {
    const double dt = k == 0 ? 0.0 : sim.recording.t_s(k) - sim.recording.t_s(k - 1);
    ekf.update(sim.recording.imu().gyr.row(k).transpose(),
               sim.recording.imu().acc.row(k).transpose(), dt);
    if (k < skip || !ekf.last().acc_used) continue;
    const auto& innovations = last_innovations(ekf);
    // Whitened innovation (S^{-1/2} e via Cholesky), for NIS and its lag-1 correlation.
    const Vector3d w = innovations.acc_cov.llt().matrixL().solve(innovations.acc);
    nis += w.squaredNorm();
    lag1 += w.dot(previous);
    var += w.squaredNorm();
    previous = w;
    const Vector3d eta =
        2.0 * log_q<double>(quat_mul(from_wxyz<double>(sim.truth.q_ns.row(k).transpose()),
                                     conjugate(ekf.q_ns())));
    const Eigen::Vector2d tilt = eta.head<2>();  // ENU: x, y horizontal
    nees += tilt.dot(ekf.covariance().topLeftCorner<2, 2>().ldlt().solve(tilt));
    ++updates;
  }
  ASSERT_GT(updates, n / 2) << updates << " of " << n;
  const double mean_nis = nis / static_cast<double>(updates);
  const double mean_nees = nees / static_cast<double>(updates);
  // E[χ²(3)] = 3. The innovations are independent, so the mean of ~23 800 has std
  // √(6/23 800) ≈ 0.016: ±0.1 is 6σ. The NEES of successive samples is strongly correlated
  // (the error changes slowly), so its band is wider: ±20 % of E[χ²(2)] = 2.
  std::cout << "NIS " << mean_nis << ", inclination NEES " << mean_nees << ", lag-1 " << lag1 / var
            << " over " << updates << " updates\n";
  EXPECT_NEAR(mean_nis, 3.0, 0.1);
  EXPECT_NEAR(mean_nees, 2.0, 0.4);
  // White innovations: lag-1 correlation of the whitened sequence near 0 (±5/√N).
  EXPECT_LT(std::abs(lag1 / var), 5.0 / std::sqrt(static_cast<double>(updates)));
}

TEST(OrientationEkf, StreamingSkipsNonFiniteSamplesWithoutThrowing) {
  OrientationEkf<double> ekf;
  ekf.initialize(Quaterniond::Identity(), Vector3d::Zero(),
                 Eigen::Matrix<double, 6, 6>::Identity() * 1e-4);
  const Vector3d g(0, 0, kStandardGravity), nan3 = Vector3d::Constant(std::nan(""));
  ekf.update(Vector3d::Zero(), nan3, 0.01);
  EXPECT_FALSE(ekf.last().acc_used);
  EXPECT_TRUE(ekf.last().gyr_valid);
  ekf.update(nan3, g, 0.01);
  EXPECT_FALSE(ekf.last().gyr_valid);
  ekf.update(Vector3d::Zero(), Vector3d::Zero(), 0.01);  // a dropout reading all zeros
  EXPECT_FALSE(ekf.last().acc_used);
  // Time steps that are not: NaN, infinite, negative. The sample is used, nothing propagates.
  for (const double dt : {std::nan(""), std::numeric_limits<double>::infinity(), -0.01}) {
    ekf.update(Vector3d(0.1, 0, 0), g, dt);
  }
  ekf.reset_filters(nan3);
  for (int k = 0; k < 100; ++k) ekf.update(Vector3d::Zero(), g, 0.01);
  EXPECT_TRUE(ekf.last().acc_used);
  EXPECT_TRUE(ekf.q_ns().coeffs().allFinite());
  EXPECT_TRUE(ekf.covariance().allFinite());
  EXPECT_LT(angle_between<double>(ekf.q_ns(), Quaterniond::Identity()), 1e-3);
}

TEST(OrientationEkf, BatchEqualsTheStreamingFilter) {
  const sim::SimulatedRecording sim = sim::simulate_scenario("rotations", scenario());
  const OrientationResult r = estimate_orientation(sim.recording);
  OrientationEkf<double> ekf(r.options);
  Eigen::Matrix<double, 6, 6> P0 = Eigen::Matrix<double, 6, 6>::Zero();
  // Replay: the same initial state as the batch, from its report.
  const double tilt = 1.0 * kDeg, heading = 5.0 * kDeg;
  P0.topLeftCorner<3, 3>().diagonal() << tilt * tilt, tilt * tilt, heading * heading;
  const auto& seg = *r.init.rest;
  const Samples3 g = sim.recording.imu().gyr.middleRows(seg.begin, seg.count());
  for (int a = 0; a < 3; ++a) {
    const double mean = g.col(a).mean();
    const double v =
        (g.col(a).array() - mean).square().sum() / static_cast<double>(seg.count() - 1);
    P0(3 + a, 3 + a) = v / static_cast<double>(seg.count()) + 1e-6;
  }
  ekf.initialize(from_wxyz<double>(r.init.q_ns), r.init.gyr_bias, P0, r.init.mag_ref);
  const auto& imu = sim.recording.imu();
  ekf.reset_filters(imu.acc.row(0).transpose());
  for (Eigen::Index k = 0; k < sim.recording.size(); ++k) {
    const double dt = k == 0 ? 0.0 : sim.recording.t_s(k) - sim.recording.t_s(k - 1);
    ekf.update(imu.gyr.row(k).transpose(), imu.acc.row(k).transpose(), imu.mag.row(k).transpose(),
               dt);
  }
  EXPECT_TRUE(equal_up_to_sign<double>(
      ekf.q_ns(), from_wxyz<double>(r.q_ns.bottomRows<1>().transpose()), 1e-12));
}

// --- checkpoints: state() / set_state() ------------------------------------------------------

// 90 s of hand motion with a 30 µT disturbance over 40–60 s, the magnetometer's vector used:
// at the half (45 s) the low-pass, the rest detector and the disturbance timers are all in use.
struct Checkpointed {
  sim::SimulatedRecording sim;
  OrientationOptions options;
};

Checkpointed disturbed_motion() {
  sim::SimulationOptions o = calibrated_mems(scenario(100.0, 5));
  o.disturbances.push_back({{40.0, 60.0}, Vector3d(15.0, 10.0, -20.0)});
  OrientationOptions f = for_simulator();
  f.magnetometer = MagnetometerUse::kVector;
  return {sim::simulate(sim::random_motion(tilted_pose(), hand_motion(90.0), 11), o), f};
}

void feed(OrientationEkf<double>& ekf, const Recording& rec, Eigen::Index k) {
  const ImuSamples& imu = rec.imu();
  const double dt = k == 0 ? 0.0 : rec.t_s(k) - rec.t_s(k - 1);
  ekf.update(imu.gyr.row(k).transpose(), imu.acc.row(k).transpose(), imu.mag.row(k).transpose(),
             dt);
}

void start(OrientationEkf<double>& ekf, const Checkpointed& c) {
  const Vector3d& m = c.sim.m_n;  // ENU: up = +z
  const MagneticReference ref{m, m.norm(), std::asin(-m.z() / m.norm())};
  ekf.initialize(from_wxyz<double>(c.sim.truth.q_ns.row(0).transpose()), Vector3d::Zero(),
                 Eigen::Matrix<double, 6, 6>::Identity() * 1e-4, ref);
}

TEST(OrientationEkfState, CheckpointAndRestoreContinuesBitForBit) {
  const Checkpointed c = disturbed_motion();
  const Recording& rec = c.sim.recording;
  const Eigen::Index n = rec.size(), half = n / 2;
  OrientationEkf<double> straight(c.options), first(c.options);
  start(straight, c);
  start(first, c);
  for (Eigen::Index k = 0; k < half; ++k) {
    feed(straight, rec, k);
    feed(first, rec, k);
  }
  const OrientationEkf<double>::State checkpoint = first.state();  // a copy, kept
  ASSERT_GT(checkpoint.mag_candidate_s + checkpoint.rest_time_s + checkpoint.lp_dt_s, 0.0);
  // A fresh filter from the checkpoint, and, for contrast, one started from the checkpoint's
  // estimate alone (orientation, bias, covariance, reference): the latter loses the low-pass,
  // the rest detector and the disturbance timers, and so drifts away from the straight run.
  OrientationEkf<double> restored(c.options), estimate_only(c.options);
  restored.set_state(checkpoint);
  estimate_only.initialize(checkpoint.q_ns, checkpoint.gyr_bias, checkpoint.covariance,
                           checkpoint.mag_reference);
  std::size_t mismatches = 0;
  double estimate_only_gap = 0.0;
  for (Eigen::Index k = half; k < n; ++k) {
    feed(straight, rec, k);
    feed(restored, rec, k);
    feed(estimate_only, rec, k);
    const bool same = straight.q_ns().coeffs() == restored.q_ns().coeffs() &&
                      straight.gyr_bias() == restored.gyr_bias() &&
                      straight.covariance() == restored.covariance() &&
                      straight.last().acc_used == restored.last().acc_used &&
                      straight.last().mag_used == restored.last().mag_used &&
                      straight.last().mag_disturbed == restored.last().mag_disturbed &&
                      straight.last().at_rest == restored.last().at_rest;
    mismatches += same ? 0 : 1;
    estimate_only_gap = std::max(estimate_only_gap,
                                 (straight.q_ns().coeffs() - estimate_only.q_ns().coeffs()).norm());
  }
  EXPECT_EQ(mismatches, 0u) << "of " << n - half << " samples after the checkpoint";
  EXPECT_GT(estimate_only_gap, 1e-6);  // the rest of the state matters: the test can fail
}

TEST(OrientationEkfState, AStateNoFilterCanBeInIsRejectedNamingTheMember) {
  const Checkpointed c = disturbed_motion();
  OrientationEkf<double> ekf(c.options);
  start(ekf, c);
  for (Eigen::Index k = 0; k < 500; ++k) feed(ekf, c.sim.recording, k);
  const OrientationEkf<double>::State good = ekf.state();
  const auto expect_rejected = [&](OrientationEkf<double>& filter,
                                   const OrientationEkf<double>::State& bad,
                                   const std::string& member) {
    try {
      filter.set_state(bad);
      ADD_FAILURE() << "no InputError for " << member;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("State::" + member), std::string::npos) << e.what();
      EXPECT_FALSE(e.fix().empty());
    }
  };
  OrientationEkf<double>::State bad = good;
  bad.q_ns.coeffs() *= 2.0;
  expect_rejected(ekf, bad, "q_ns");
  bad = good;
  bad.covariance(1, 1) = std::nan("");
  expect_rejected(ekf, bad, "covariance");
  bad = good;
  bad.covariance(0, 1) += 1e-3;  // not symmetric
  expect_rejected(ekf, bad, "covariance");
  bad = good;
  bad.rest_time_s = -1.0;
  expect_rejected(ekf, bad, "rest_time_s");
  bad = good;
  bad.acc_lp(2) = std::numeric_limits<double>::infinity();
  expect_rejected(ekf, bad, "acc_lp");
  // The filter was left as it was.
  EXPECT_EQ(ekf.state().q_ns.coeffs(), good.q_ns.coeffs());
  EXPECT_EQ(ekf.state().covariance, good.covariance);
  // A filter without bias states cannot take a covariance with bias blocks.
  OrientationOptions no_bias = c.options;
  no_bias.estimate_bias = false;
  OrientationEkf<double> six(no_bias);
  expect_rejected(six, good, "covariance");
  OrientationEkf<double>::State level = good;
  level.covariance.bottomRows<3>().setZero();
  level.covariance.rightCols<3>().setZero();
  EXPECT_NO_THROW(six.set_state(level));
}

// --- bad input ------------------------------------------------------------------------------

sim::SimulatedRecording moving(double rate_hz = 100.0, std::uint64_t seed = 3) {
  return sim::simulate(sim::random_motion(tilted_pose(), hand_motion(60.0), seed),
                       calibrated_mems(scenario(rate_hz, seed)));
}

bool has_warning(const OrientationResult& r, const std::string& text) {
  for (const std::string& w : r.warnings) {
    if (w.find(text) != std::string::npos) return true;
  }
  return false;
}

TEST(OrientationBadInput, ZeroAndClippedAccelerometerSamplesAreLeftOut) {
  sim::RandomMotionOptions m = hand_motion(60.0);
  m.position_amplitude_m = 0.6;  // vigorous: peaks above 2 g
  sim::SimulatedRecording sim =
      sim::simulate(sim::random_motion(tilted_pose(), m, 3), calibrated_mems(scenario()));
  Samples3& acc = sim.recording.imu().acc;
  acc.middleRows(1000, 5).setZero();            // a dropout that reads zeros
  const double range = 2.0 * kStandardGravity;  // a ±2 g accelerometer
  ASSERT_GT(acc.cwiseAbs().maxCoeff(), range);
  acc = acc.cwiseMax(-range).cwiseMin(range);
  const OrientationResult r = estimate_orientation(sim.recording, for_simulator());
  EXPECT_TRUE(has_warning(r, "accelerometer clips at 19.613")) << r.brief_report();
  EXPECT_GT(r.count(kAccSaturated), 0u);
  for (int k = 1000; k < 1005; ++k) EXPECT_FALSE(r.flags[k] & kAccUsed);
  EXPECT_LT(errors_against_truth(r, sim.truth).total_rmse_deg, 3.0);
}

TEST(OrientationBadInput, CoarselyQuantisedSamplesAreNotClipping) {
  sim::SimulatedRecording sim = sim::simulate_scenario("static", scenario());
  Samples3& acc = sim.recording.imu().acc;
  Samples3& gyr = sim.recording.imu().gyr;
  acc = (acc / 0.2).array().round() * 0.2;  // an export with one decimal of m/s² (and less)
  gyr = (gyr / 0.02).array().round() * 0.02;
  const OrientationResult r = estimate_orientation(sim.recording, for_simulator());
  EXPECT_EQ(r.count(kAccSaturated), 0u) << r.brief_report();
  EXPECT_EQ(r.count(kGyrSaturated), 0u) << r.brief_report();
  EXPECT_GT(r.count(kAccUsed),
            static_cast<std::size_t>(0.99 * static_cast<double>(r.flags.size())));
}

TEST(OrientationBadInput, MagnetometerZeroAtTheStartRunsSixDAndNaNIsIgnoredWithoutIt) {
  sim::SimulatedRecording sim = moving();
  sim.recording.imu().mag.topRows(700).setZero();  // the magnetometer starts after 7 s
  const OrientationResult r = estimate_orientation(sim.recording, for_simulator());
  EXPECT_EQ(r.options.magnetometer, MagnetometerUse::kNone);
  EXPECT_TRUE(has_warning(r, "magnetometer reads zero")) << r.brief_report();
  EXPECT_LT(errors_against_truth(r, sim.truth).inclination_rmse_deg, 1.0);
  // A NaN magnetometer sample is an error only when the magnetometer is used.
  sim.recording.imu().mag(2000, 0) = std::nan("");
  EXPECT_THROW((void)estimate_orientation(sim.recording, for_simulator()), InputError);
  OrientationOptions six = for_simulator();
  six.magnetometer = MagnetometerUse::kNone;
  EXPECT_NO_THROW((void)estimate_orientation(sim.recording, six));
}

TEST(OrientationBadInput, ConstantOrAbsentMagnetometerRunsSixD) {
  sim::SimulatedRecording sim = moving();
  sim.recording.imu().mag.rowwise() = Eigen::RowVector3d(10, 20, -30);
  const OrientationResult r = estimate_orientation(sim.recording);
  EXPECT_EQ(r.options.magnetometer, MagnetometerUse::kNone);
  EXPECT_TRUE(has_warning(r, "constant")) << r.brief_report();
  sim.recording.imu().mag.resize(0, 3);
  const OrientationResult r2 = estimate_orientation(sim.recording);
  EXPECT_EQ(r2.options.magnetometer, MagnetometerUse::kNone);
  EXPECT_TRUE(has_warning(r2, "no magnetometer"));
  EXPECT_LT(errors_against_truth(r2, sim.truth).inclination_rmse_deg, 1.0);
}

TEST(OrientationBadInput, IrregularTimeStepsUseTheirOwnDt) {
  // A third of the samples lost at random: steps of 5, 10, 15 ms... The filter must use each
  // step's dt; with a fixed dt it would integrate the wrong angles.
  sim::SimulationOptions o = calibrated_mems(scenario(200.0, 8));
  o.dropout_probability = 0.3;
  const sim::SimulatedRecording sim =
      sim::simulate(sim::random_motion(tilted_pose(), hand_motion(60.0), 8), o);
  const OrientationResult r = estimate_orientation(sim.recording, for_simulator());
  EXPECT_LT(errors_against_truth(r, sim.truth).total_rmse_deg, 1.5);
}

TEST(OrientationBadInput, NoInitialRestWarnsAndConverges) {
  sim::RandomMotionOptions m = hand_motion(60.0);
  m.initial_rest_s = 0.0;
  const sim::SimulatedRecording sim =
      sim::simulate(sim::random_motion(tilted_pose(), m, 5), calibrated_mems(scenario()));
  const OrientationResult r = estimate_orientation(sim.recording, for_simulator());
  EXPECT_TRUE(has_warning(r, "no rest within")) << r.brief_report();
  EXPECT_FALSE(r.init.rest.has_value());
  // After 30 s the filter has converged, bias included.
  EXPECT_LT(errors_against_truth(r, sim.truth, 3000).total_rmse_deg, 3.0);
}

TEST(OrientationBadInput, NonFiniteCountsAndTooShortAreClearErrors) {
  sim::SimulatedRecording sim = moving();
  Recording rec = sim.recording;
  rec.imu().gyr(123, 1) = std::nan("");
  try {
    (void)estimate_orientation(rec);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("gyr_y"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("123"), std::string::npos) << e.what();
  }
  rec = sim.recording;
  rec.imu().acc_unit = AccUnit::kCounts;
  EXPECT_THROW((void)estimate_orientation(rec), InputError);
  rec = sim.recording;
  rec.t_s.conservativeResize(1);
  rec.imu().acc.conservativeResize(1, 3);
  rec.imu().gyr.conservativeResize(1, 3);
  rec.imu().mag.conservativeResize(1, 3);
  EXPECT_THROW((void)estimate_orientation(rec), InputError);
  OrientationOptions bad;
  bad.acc_lowpass_tau_s = -1.0;
  EXPECT_THROW((void)estimate_orientation(sim.recording, bad), ConfigError);
}

TEST(OrientationOptions, SetByNameAndRefuseUnknownNames) {
  OrientationOptions o;
  o.set("acc_lowpass_tau_s", "2.5");
  o.set("estimate_bias", "false");
  EXPECT_EQ(o.acc_lowpass_tau_s, 2.5);
  EXPECT_FALSE(o.estimate_bias);
  EXPECT_THROW(o.set("acc_lowpass", "1"), ConfigError);
  EXPECT_THROW(o.set("acc_lowpass_tau_s", "2s"), ConfigError);
  EXPECT_THROW(o.set("estimate_bias", "yes"), ConfigError);
}

// --- real data: BROAD trials against their optical reference -----------------------------------

struct BroadCase {
  const char* file;
  double vqf_total_deg;  // reference_results.csv, vqf_9d
  double bound_total_deg;
  double vqf_inclination_6d_deg;  // reference_results.csv, vqf_6d
  double bound_inclination_6d_deg;
};

class BroadTrial : public ::testing::TestWithParam<BroadCase> {};

TEST_P(BroadTrial, OnlineNineDWithinItsBound) {
  MOVA_REQUIRE_DATA("broad");
  const BroadCase c = GetParam();
  const Recording rec = io::read_recording((data_dir / c.file).string());
  const test::BroadReference ref = test::broad_reference(rec);
  const OrientationResult r = estimate_orientation(rec);
  const OrientationErrors e = orientation_errors(r.q_ns, ref.q_ref, ref.moving);
  EXPECT_LT(e.total_rmse_deg, c.bound_total_deg) << "VQF 9D: " << c.vqf_total_deg;
  OrientationOptions six;
  six.magnetometer = MagnetometerUse::kNone;
  const OrientationErrors e6 =
      orientation_errors(estimate_orientation(rec, six).q_ns, ref.q_ref, ref.moving);
  EXPECT_LT(e6.inclination_rmse_deg, c.bound_inclination_6d_deg)
      << "VQF 6D: " << c.vqf_inclination_6d_deg;
}

// Bounds: 1.2× what the default measured (2026-12: 1.17/0.39, 3.09/0.57, 1.78/0.56), so a
// real regression fails; VQF's figures (reference_results.csv) for scale.
INSTANTIATE_TEST_SUITE_P(
    Broad, BroadTrial,
    ::testing::Values(BroadCase{"02_undisturbed_slow_rotation_B.csv.gz", 1.38, 1.40, 0.43, 0.47},
                      BroadCase{"15_undisturbed_fast_translation_A.csv.gz", 2.31, 3.70, 0.47, 0.68},
                      BroadCase{"32_disturbed_attached_magnet_1cm.csv.gz", 7.67, 2.15, 0.56,
                                0.67}));

}  // namespace
}  // namespace mova::orientation
