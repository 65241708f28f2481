// Simulator: ground truth against analytic values, sensor errors applied as stated, statistics
// of the noise against their χ² bounds.

#include "mova/sim/simulator.hpp"

#include <gtest/gtest.h>

#include "test_support.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "mova/core/error.hpp"
#include "mova/core/rotation.hpp"
#include "mova/sim/scenarios.hpp"
#include "mova/sim/trajectory.hpp"

namespace mova::sim {
namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;
constexpr double kPi = std::numbers::pi;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

Quaterniond row_quat(const GroundTruth& gt, Eigen::Index k) {
  return from_wxyz<double>(gt.q_ns.row(k).transpose());
}

// Integrate the true gyro with the thesis increment q ← q ⊙ exp_q(T/2 · ω); ω over a step is
// the mean of its end samples (second order in T). Returns the largest angle to the truth.
// nav_frame = true integrates R(q) ω instead, the navigation-frame rate a frame mix-up in the
// simulator would produce: the tests check that this gives an O(1) error, so that they can see
// such a mix-up.
double max_integration_error(const SimulatedRecording& sim, bool nav_frame = false) {
  const GroundTruth& gt = sim.truth;
  Quaterniond q = row_quat(gt, 0);
  double worst = 0.0;
  auto rate = [&](Eigen::Index k) -> Vector3d {
    const Vector3d w = gt.gyr.row(k).transpose();
    return nav_frame ? Vector3d(row_quat(gt, k) * w) : w;  // Eigen's own rotation
  };
  for (Eigen::Index k = 1; k < gt.gyr.rows(); ++k) {
    const double dt = sim.recording.t_s(k) - sim.recording.t_s(k - 1);
    const Vector3d w = 0.5 * (rate(k - 1) + rate(k));
    q = normalize(quat_mul(q, exp_q<double>(dt / 2 * w)));
    worst = std::max(worst, angle_between(q, row_quat(gt, k)));
  }
  return worst;
}

// A tilted, turned pose: with q0 = identity many frame mix-ups (R vs Rᵀ, sensor vs navigation
// rate) give the same numbers.
Quaterniond tilted_pose() { return quat_from_euler<double>(Vector3d(0.3, -0.5, 1.1)); }

SimulationOptions ideal_options(double rate_hz = 100.0) {
  SimulationOptions o;
  o.sensor = SensorModel::ideal();
  o.rate_hz = rate_hz;
  return o;
}

TEST(Simulator, SpecificForceAtRestIsGUpInEachFrame) {
  const Quaterniond q = quat_from_euler<double>(Vector3d(0.3, -0.5, 1.1));
  for (NavFrame f : {NavFrame::kEnu, NavFrame::kNwu, NavFrame::kNed}) {
    SimulationOptions o = ideal_options();
    o.frame = f;
    o.sensor.acc.noise_density = SensorModel::mems().acc.noise_density;
    const SimulatedRecording sim = simulate(static_pose(q, 60.0), o);
    // docs/conventions.md: g_up = +|g| along up; up = +z in ENU/NWU, −z in NED.
    const Vector3d g_up(0, 0, f == NavFrame::kNed ? -kStandardGravity : kStandardGravity);
    const Vector3d expected = rotation_matrix(q).transpose() * g_up;
    EXPECT_LT((sim.truth.acc.row(0).transpose() - expected).norm(), 1e-12);
    const Vector3d mean = sim.recording.imu().acc.colwise().mean().transpose();
    // 5σ of the mean of N = 6001 samples of std 0.0294 m/s²: 1.9e-3 m/s².
    const double bound = 5.0 * sim.acc_noise_std(0) / std::sqrt(double(sim.recording.size()));
    EXPECT_LT((mean - expected).cwiseAbs().maxCoeff(), bound) << to_string(f);
    EXPECT_NEAR(sim.g_up_n.dot(g_up), kStandardGravity * kStandardGravity, 1e-9);
  }
}

TEST(Simulator, IntegratedTrueGyroReproducesTrueOrientation) {
  // Random motion has no closed-form q from ω, so the consistency of q and ω is the test: with
  // the trapezoidal rate the integration error is O(T²), so halving T must quarter it.
  RandomMotionOptions ro;
  ro.duration_s = 20.0;
  const Trajectory traj = random_motion(tilted_pose(), ro, 7);
  const SimulatedRecording s1000 = simulate(traj, ideal_options(1000.0));
  const double e1000 = max_integration_error(s1000);
  const double e500 = max_integration_error(simulate(traj, ideal_options(500.0)));
  EXPECT_LT(e1000, 2e-4);  // [rad] measured ~1e-5
  EXPECT_NEAR(e500 / e1000, 4.0, 0.6);
  EXPECT_GT(max_integration_error(s1000, true), 0.1);  // a navigation-frame ω would be seen
}

TEST(Simulator, IntegratedTrueGyroOfPiecewiseRotations) {
  // Partial turns about oblique sensor-frame axes from a tilted pose: after the first segment
  // the orientation is far from q0, so a sensor/navigation-frame mix-up of ω (or of the
  // composition order) changes the result by O(1) rad.
  const Quaterniond q0 = tilted_pose();
  const std::vector<RotationSegment> segs{{1.0, Vector3d::Zero()},
                                          {2.0, Vector3d(1.1, 0.0, 0.0)},
                                          {1.5, Vector3d(0.0, -0.8, 0.5)},
                                          {2.0, Vector3d(0.4, 0.9, -1.3)},
                                          {0.5, Vector3d::Zero()}};
  const SimulatedRecording sim = simulate(piecewise_rotations(q0, segs), ideal_options());
  // Each segment has a fixed axis, so only the trapezoid error in the angle θ(t) = s(τ) |φ|
  // remains: T²/12 · max|θ''| mid-segment (it cancels at the ends, where s'' = 0). The largest is
  // the last turn, |φ| = 1.63 rad over 2 s with max|s''| = 10/√3: 1e-4/12 · 1.63 · 5.77 / 4
  // = 2.0e-5 rad; measured 2.02e-5.
  EXPECT_LT(max_integration_error(sim), 2.5e-5);
  EXPECT_GT(max_integration_error(sim, true), 0.1);
  // The end pose against the product of the segments with Eigen's angle-axis (independent):
  // q0 · R(φ1) · R(φ2) · R(φ3), each applied about the current sensor axes.
  Quaterniond expected = q0;
  for (const RotationSegment& s : segs) {
    if (s.rotvec_s.norm() > 0) {
      expected =
          expected * Quaterniond(Eigen::AngleAxisd(s.rotvec_s.norm(), s.rotvec_s.normalized()));
    }
  }
  const Eigen::Index n = sim.truth.q_ns.rows();
  EXPECT_EQ(n, 701);  // 7 s at 100 Hz, both ends
  EXPECT_LT(angle_between(row_quat(sim.truth, n - 1), expected), 1e-14);
  // And the rate of the second segment, mid-way, is along sensor x with ṡ(½) |φ| / T.
  EXPECT_LT((sim.truth.gyr.row(200).transpose() - Vector3d(1.875 * 1.1 / 2.0, 0, 0)).norm(), 1e-12);
}

TEST(Simulator, RotationScenarioEndsWhereItStarted) {
  const SimulatedRecording sim = simulate_scenario("rotations", {.ideal_sensor = true});
  const GroundTruth& gt = sim.truth;
  const Eigen::Index n = gt.q_ns.rows();
  EXPECT_LT(angle_between(row_quat(gt, 0), row_quat(gt, n - 1)), 1e-12);
  EXPECT_EQ(n, 3101);  // 10 s rest + 3 × (4 s turn + 3 s pause) = 31 s at 100 Hz, both ends
  // Each turn is 2π: the integral of |ω| over the run is 6π (trapezoid, smooth ⇒ ~1e-6).
  double total = 0.0;
  for (Eigen::Index k = 1; k < n; ++k) {
    total += 0.5 * (gt.gyr.row(k).norm() + gt.gyr.row(k - 1).norm()) * 0.01;
  }
  EXPECT_NEAR(total, 6.0 * kPi, 1e-4);
  // Zero rate at the ends of every segment: the first and last samples are at rest.
  EXPECT_EQ(gt.gyr.row(0).norm(), 0.0);
  EXPECT_LT(gt.gyr.row(n - 1).norm(), 1e-15);
}

TEST(Simulator, NoiseVarianceMatchesConfiguredWithinChiSquareBound) {
  SimulationOptions o = ideal_options();
  o.sensor.acc.noise_density = Vector3d(1e-3, 2e-3, 3e-3);
  o.sensor.gyr.noise_density = Vector3d(1e-4, 2e-4, 3e-4);
  o.sensor.mag.noise_density = Vector3d(0.01, 0.02, 0.03);
  const SimulatedRecording sim = simulate(static_pose(Quaterniond::Identity(), 600.0), o);
  const double n = double(sim.recording.size());
  // (n−1) s²/σ² ~ χ²(n−1): s²/σ² within 1 ± 4.5 √(2/(n−1)) (a 4.5σ band, ±2.6 % for n = 60001).
  const double band = 4.5 * std::sqrt(2.0 / (n - 1.0));
  auto check = [&](const Samples3& y, const Samples3& truth, const Vector3d& std_used,
                   const Vector3d& density) {
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(std_used(i), density(i) * 10.0, 1e-15);  // σ = N √fs, fs = 100 Hz
      const Eigen::VectorXd e = y.col(i) - truth.col(i);
      const double s2 = (e.array() - e.mean()).square().sum() / (n - 1.0);
      EXPECT_NEAR(s2 / (std_used(i) * std_used(i)), 1.0, band) << i;
    }
  };
  check(sim.recording.imu().acc, sim.truth.acc, sim.acc_noise_std, o.sensor.acc.noise_density);
  check(sim.recording.imu().gyr, sim.truth.gyr, sim.gyr_noise_std, o.sensor.gyr.noise_density);
  check(sim.recording.imu().mag, sim.truth.mag, sim.mag_noise_std, o.sensor.mag.noise_density);
}

TEST(Simulator, GainAndBiasAppliedAsStated) {
  SimulationOptions o = ideal_options();
  const SensorModel m = SensorModel::mems();
  for (TriadErrors* t : {&o.sensor.acc, &o.sensor.gyr, &o.sensor.mag}) {
    *t = TriadErrors{};
  }
  o.sensor.acc.gain = m.acc.gain;
  o.sensor.acc.bias = m.acc.bias;
  o.sensor.gyr.gain = m.gyr.gain;
  o.sensor.gyr.bias = m.gyr.bias;
  o.sensor.mag.gain = m.mag.gain;
  o.sensor.mag.bias = m.mag.bias;
  RandomMotionOptions ro;
  ro.duration_s = 10.0;
  const SimulatedRecording sim = simulate(random_motion(Quaterniond::Identity(), ro, 3), o);
  const ImuSamples& imu = sim.recording.imu();
  // thesis (3.31): y = D x + b row by row (rows are samples, so y = x Dᵀ + bᵀ).
  auto err = [](const Samples3& y, const Samples3& x, const TriadErrors& t) {
    return ((x * t.gain.transpose()).rowwise() + t.bias.transpose() - y).cwiseAbs().maxCoeff();
  };
  EXPECT_LT(err(imu.acc, sim.truth.acc, o.sensor.acc), 1e-13);
  EXPECT_LT(err(imu.gyr, sim.truth.gyr, o.sensor.gyr), 1e-13);
  EXPECT_LT(err(imu.mag, sim.truth.mag, o.sensor.mag), 1e-12);
  EXPECT_GT((imu.acc - sim.truth.acc).cwiseAbs().maxCoeff(), 0.05);  // errors were applied
}

TEST(Simulator, BiasRandomWalkHasStatedIncrementVariance) {
  SimulationOptions o = ideal_options();
  o.sensor.gyr.bias_random_walk = Vector3d::Constant(1e-3);
  const SimulatedRecording sim = simulate(static_pose(Quaterniond::Identity(), 600.0), o);
  const Samples3& b = sim.truth.gyr_bias;
  const Eigen::Index n = b.rows();
  const Samples3 d = b.bottomRows(n - 1) - b.topRows(n - 1);
  // Increment std = rw √T = 1e-4 rad/s; χ² band as above.
  const double s2 = d.col(0).squaredNorm() / double(n - 1);
  EXPECT_NEAR(s2 / 1e-8, 1.0, 4.5 * std::sqrt(2.0 / double(n - 1)));
  // The measurement carries the bias of its own sample.
  EXPECT_LT((sim.recording.imu().gyr - sim.truth.gyr - b).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(Simulator, SaturationClipsToRange) {
  SimulationOptions o = ideal_options();
  o.sensor.gyr.range = 1.0;  // [rad/s]; a 2π turn in 4 s peaks at 1.875 · 2π / 4 ≈ 2.95 rad/s
  const SimulatedRecording sim = simulate(axis_rotations(Quaterniond::Identity()), o);
  // The peak is at mid-turn, τ = ½ (t = 12 s, a sample), where ṡ = 1.875 exactly: exact to
  // rounding.
  EXPECT_NEAR(sim.truth.gyr.cwiseAbs().maxCoeff(), 1.875 * 2 * kPi / 4, 1e-12);
  EXPECT_EQ(sim.recording.imu().gyr.cwiseAbs().maxCoeff(), 1.0);
  // Below the range nothing changes.
  const Eigen::Array<bool, Eigen::Dynamic, 3> small = sim.truth.gyr.array().abs() < 1.0;
  EXPECT_EQ((small && (sim.recording.imu().gyr.array() != sim.truth.gyr.array())).count(), 0);
}

TEST(Simulator, DropoutsLeaveGapsInTheTimeStamps) {
  SimulationOptions o = ideal_options();
  o.dropouts = {{1.0, 1.5}};
  const SimulatedRecording sim = simulate(static_pose(Quaterniond::Identity(), 10.0), o);
  const Eigen::VectorXd& t = sim.recording.t_s;
  EXPECT_EQ(t.size(), 1001 - 50);  // samples at 1.00 … 1.49 s removed
  Eigen::Index gaps = 0;
  for (Eigen::Index k = 1; k < t.size(); ++k) {
    if (t(k) - t(k - 1) > 0.015) {
      ++gaps;
      EXPECT_NEAR(t(k - 1), 0.99, 1e-12);
      EXPECT_NEAR(t(k), 1.5, 1e-12);
    }
  }
  EXPECT_EQ(gaps, 1);
  EXPECT_EQ(sim.truth.q_ns.rows(), t.size());
  // Random dropouts: the kept fraction is Binomial(n, 0.9): within 5σ.
  o.dropouts.clear();
  o.dropout_probability = 0.1;
  const SimulatedRecording r = simulate(static_pose(Quaterniond::Identity(), 100.0), o);
  const double n = 10001, lost = n - double(r.recording.size());
  EXPECT_NEAR(lost, 0.1 * n, 5.0 * std::sqrt(n * 0.1 * 0.9));
}

TEST(Simulator, SameSeedIsBitIdenticalOtherSeedDiffers) {
  const SimulatedRecording a = simulate_scenario("random-motion", {.seed = 42, .duration_s = 20});
  const SimulatedRecording b = simulate_scenario("random-motion", {.seed = 42, .duration_s = 20});
  const SimulatedRecording c = simulate_scenario("random-motion", {.seed = 43, .duration_s = 20});
  EXPECT_TRUE(a.recording.imu().acc == b.recording.imu().acc);
  EXPECT_TRUE(a.recording.imu().gyr == b.recording.imu().gyr);
  EXPECT_TRUE(a.recording.imu().mag == b.recording.imu().mag);
  EXPECT_TRUE(a.truth.q_ns == b.truth.q_ns);
  EXPECT_FALSE(a.recording.imu().acc == c.recording.imu().acc);
  EXPECT_FALSE(a.truth.q_ns == c.truth.q_ns);
}

TEST(Simulator, MagneticFieldStrengthDipAndDisturbance) {
  SimulationOptions o = ideal_options();
  o.field_strength_uT = 48.0;
  o.dip_deg = 67.0;
  o.disturbances = {{{2.0, 3.0}, Vector3d(20.0, 0.0, 0.0)}};
  // A tilted start and a sample in the middle of the x-axis turn (t = 11.5 s, 3/8 of the way
  // through 10…14 s), so that R(q) and R(q)ᵀ differ and a mix-up shows.
  const SimulatedRecording sim = simulate(axis_rotations(tilted_pose()), o);
  // Analytic m_n in ENU: 48 µT towards north (+y), dipping 67° below the horizontal (−z).
  const Vector3d m_n(0.0, 48.0 * std::cos(67.0 * kPi / 180), -48.0 * std::sin(67.0 * kPi / 180));
  const Eigen::Index k = 1150;
  const Quaterniond q = row_quat(sim.truth, k);
  ASSERT_GT(angle_between(q, tilted_pose()), 0.5);  // mid-rotation indeed
  const Vector3d m = sim.truth.mag.row(k).transpose();
  // (3.8): m_s = R(q_ns)ᵀ m_n; Eigen's conjugate rotation is the independent reference.
  EXPECT_LT((m - q.conjugate() * m_n).norm(), 1e-12);
  EXPECT_GT((m - q * m_n).norm(), 10.0);  // what R instead of Rᵀ would give: far off
  // The dip, measured in the sensor frame against the true up direction R(q)ᵀ e_up.
  const Vector3d up_s = q.conjugate() * Vector3d::UnitZ();
  EXPECT_NEAR(m.norm(), 48.0, 1e-12);
  EXPECT_NEAR(std::asin(-m.normalized().dot(up_s)) * 180 / kPi, 67.0, 1e-10);
  EXPECT_EQ(sim.truth.mag_disturbed(250), 1.0);
  EXPECT_EQ(sim.truth.mag_disturbed(300), 0.0);  // interval is half-open
  // During the disturbance (t = 2.5 s, at rest in q0) the added field is in the navigation frame.
  EXPECT_LT((sim.truth.mag.row(250).transpose() -
             tilted_pose().conjugate() * (m_n + Vector3d(20.0, 0.0, 0.0)))
                .norm(),
            1e-12);
}

TEST(Simulator, NumericalDerivativesOfPoseFunctionsMatchAnalytic) {
  RandomMotionOptions ro;
  ro.duration_s = 10.0;
  const Trajectory analytic = random_motion(Quaterniond::Identity(), ro, 11);
  const Trajectory numeric =
      from_pose_functions([&](double t) { return analytic.state(t).q_ns; },
                          [&](double t) { return analytic.state(t).p_n; }, 10.0, "numeric");
  double w_err = 0.0, a_err = 0.0, v_err = 0.0;
  for (double t = 0.01; t < 10.0; t += 0.37) {
    const PoseState x = analytic.state(t), y = numeric.state(t);
    w_err = std::max(w_err, (x.omega_s - y.omega_s).norm());
    v_err = std::max(v_err, (x.v_n - y.v_n).norm());
    a_err = std::max(a_err, (x.a_n - y.a_n).norm());
  }
  // The documented accuracy: 1e-9 rad/s and 1e-8 m/s² truncation plus rounding.
  EXPECT_LT(w_err, 1e-8);
  EXPECT_LT(v_err, 1e-9);
  EXPECT_LT(a_err, 1e-7);
}

TEST(Simulator, CalibrationPosesAreWellSpread) {
  // Paper I needs ≥ 6 orientations with gravity along every sensor axis direction.
  const std::vector<Quaterniond> poses = calibration_poses();
  ASSERT_GE(poses.size(), 6U);
  Eigen::Matrix<double, Eigen::Dynamic, 3> ups(poses.size(), 3);
  for (std::size_t i = 0; i < poses.size(); ++i) {
    ups.row(Eigen::Index(i)) =
        (rotation_matrix(poses[i]).transpose() * Vector3d::UnitZ()).transpose();
  }
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(ups.col(i).maxCoeff(), 1.0, 1e-12);
    EXPECT_NEAR(ups.col(i).minCoeff(), -1.0, 1e-12);
  }
  // The poses scenario holds each of them: 13 holds (the first twice) of 5 s + 12 × 2 s.
  const SimulatedRecording sim = simulate_scenario("poses", {.ideal_sensor = true});
  EXPECT_NEAR(sim.recording.duration_s(), 89.0, 1e-9);
  EXPECT_LT(angle_between(row_quat(sim.truth, 8800), poses.back()), 1e-9);
}

TEST(Simulator, BadOptionsThrowConfigErrorsNamingTheConstraint) {
  SimulationOptions o;
  o.rate_hz = -1.0;
  EXPECT_THROW(
      {
        try {
          static_cast<void>(simulate(static_pose(Quaterniond::Identity(), 1.0), o));
        } catch (const ConfigError& e) {
          EXPECT_NE(std::string(e.what()).find("rate_hz must be > 0"), std::string::npos);
          throw;
        }
      },
      ConfigError);
  o = SimulationOptions{};
  o.sensor.gyr.gain.setZero();
  EXPECT_THROW(static_cast<void>(simulate(static_pose(Quaterniond::Identity(), 1.0), o)),
               ConfigError);
  EXPECT_THROW(static_cast<void>(simulate_scenario("rotations", {.duration_s = 5.0})), ConfigError);
}

TEST(Simulator, MagnetometerBiasRandomWalkIsInTheGroundTruth) {
  SimulationOptions o = ideal_options();
  o.sensor.mag.gain = SensorModel::mems().mag.gain;
  o.sensor.mag.bias = Vector3d(12.0, -8.0, 5.0);
  o.sensor.mag.bias_random_walk = Vector3d::Constant(0.1);  // [µT/√s]
  const SimulatedRecording sim = simulate(static_pose(tilted_pose(), 600.0), o);
  const Samples3& b = sim.truth.mag_bias;
  const Eigen::Index n = b.rows();
  ASSERT_EQ(n, 60001);
  EXPECT_EQ(b.row(0).transpose(), o.sensor.mag.bias);  // b(0) is the configured bias
  // Increment std = rw √T = 0.01 µT; s²/σ² within the 4.5σ χ² band 1 ± 4.5 √(2/(n−1)).
  const Samples3 d = b.bottomRows(n - 1) - b.topRows(n - 1);
  const double s2 = d.col(1).squaredNorm() / double(n - 1);
  EXPECT_NEAR(s2 / 1e-4, 1.0, 4.5 * std::sqrt(2.0 / double(n - 1)));
  // thesis (3.31): y_m = D_m m_s + b_m(k), with the bias of its own sample (no noise here).
  const Samples3 pred = (sim.truth.mag * o.sensor.mag.gain.transpose()) + b;
  EXPECT_LT((sim.recording.imu().mag - pred).cwiseAbs().maxCoeff(), 1e-12);
  // The columns written with a recording carry it too.
  const std::vector<ExtraColumn> cols = truth_columns(sim);
  const auto it = std::find_if(cols.begin(), cols.end(),
                               [](const ExtraColumn& c) { return c.name == "true_mag_bias_y"; });
  ASSERT_NE(it, cols.end());
  EXPECT_EQ(it->values, b.col(1));
}

TEST(Simulator, NonFiniteOrHugeOptionsAreConfigErrors) {
  const Quaterniond q = Quaterniond::Identity();
  const Trajectory one_s = static_pose(q, 1.0);
  auto sim_with = [&](auto change) {
    return [&one_s, change] {
      SimulationOptions o = ideal_options();
      change(o);
      static_cast<void>(simulate(one_s, o));
    };
  };
  // Sample count: duration × rate beyond the documented cap (1e9), finite or not, is refused
  // before any conversion to an integer (it was UB, bad_alloc or an internal error).
  test::expect_config_error(
      [&] { static_cast<void>(simulate(static_pose(q, 1e300), ideal_options())); },
      {"samples", "kMaxSimulationSamples"});
  test::expect_config_error(
      [&] { static_cast<void>(simulate(static_pose(q, 1e7), ideal_options())); },  // 1e9 + 1
      {"kMaxSimulationSamples"});
  test::expect_config_error(sim_with([](SimulationOptions& o) { o.rate_hz = 1e300; }),
                            {"kMaxSimulationSamples"});
  test::expect_config_error(sim_with([](SimulationOptions& o) { o.rate_hz = kInf; }), {"rate_hz"});
  test::expect_config_error(sim_with([](SimulationOptions& o) { o.rate_hz = kNan; }), {"rate_hz"});
  test::expect_config_error(
      [&] {
        Trajectory t = one_s;
        t.duration_s = kInf;
        static_cast<void>(simulate(t, ideal_options()));
      },
      {"duration_s"});
  test::expect_config_error([&] { static_cast<void>(static_pose(q, kInf)); }, {"duration_s"});
  test::expect_config_error(sim_with([](SimulationOptions& o) { o.gravity_m_s2 = kInf; }),
                            {"gravity_m_s2"});
  test::expect_config_error(sim_with([](SimulationOptions& o) { o.field_strength_uT = kNan; }),
                            {"field_strength_uT"});
  test::expect_config_error(sim_with([](SimulationOptions& o) { o.dip_deg = kNan; }), {"dip_deg"});
  test::expect_config_error(sim_with([](SimulationOptions& o) {
                              o.dropouts = {{0.5, kInf}};
                            }),
                            {"dropouts[0]"});
  test::expect_config_error(sim_with([](SimulationOptions& o) {
                              o.disturbances = {{{0.0, 1.0}, Vector3d(kNan, 0, 0)}};
                            }),
                            {"disturbances[0].field_n_uT"});
  test::expect_config_error(sim_with([](SimulationOptions& o) { o.sensor.acc.range = kNan; }),
                            {"sensor.acc", "range"});
  test::expect_config_error(
      sim_with([](SimulationOptions& o) { o.sensor.gyr.noise_density(1) = kInf; }),
      {"sensor.gyr", "noise_density"});
  // Scenarios.
  test::expect_config_error(
      [] { static_cast<void>(simulate_scenario("static", {.duration_s = 1e300})); },
      {"kMaxSimulationSamples"});
  test::expect_config_error(
      [] { static_cast<void>(simulate_scenario("static", {.duration_s = kInf})); }, {"duration_s"});
  test::expect_config_error(
      [] { static_cast<void>(simulate_scenario("static", {.rate_hz = kNan})); }, {"rate_hz"});
  // Trajectory options.
  auto random_with = [&](auto change) {
    return [&q, change] {
      RandomMotionOptions ro;
      change(ro);
      static_cast<void>(random_motion(q, ro, 1));
    };
  };
  test::expect_config_error(random_with([](RandomMotionOptions& r) { r.duration_s = kInf; }),
                            {"duration_s"});
  test::expect_config_error(
      random_with([](RandomMotionOptions& r) { r.angle_amplitude_rad = kInf; }),
      {"angle_amplitude_rad"});
  test::expect_config_error(
      random_with([](RandomMotionOptions& r) { r.position_amplitude_m = kNan; }),
      {"position_amplitude_m"});
  test::expect_config_error(random_with([](RandomMotionOptions& r) { r.min_frequency_hz = kNan; }),
                            {"min_frequency_hz"});
  test::expect_config_error(random_with([](RandomMotionOptions& r) { r.max_frequency_hz = kInf; }),
                            {"max_frequency_hz"});
  test::expect_config_error(random_with([](RandomMotionOptions& r) { r.ramp_s = kInf; }),
                            {"ramp_s"});
  test::expect_config_error(random_with([](RandomMotionOptions& r) { r.components = 1000000; }),
                            {"components"});
  test::expect_config_error(
      [&] {
        static_cast<void>(piecewise_rotations(q, {{1.0, Vector3d(kNan, 0, 0)}}));
      },
      {"segment 0", "rotvec_s"});
  test::expect_config_error(
      [&] {
        static_cast<void>(
            piecewise_rotations(q, {{1.0, Vector3d::Zero()}, {kInf, Vector3d::Zero()}}));
      },
      {"segment 1", "duration_s"});
  test::expect_config_error([&] { static_cast<void>(axis_rotations(q, {.rotation_s = kInf})); },
                            {"rotation_s"});
  test::expect_config_error([&] { static_cast<void>(pose_sequence({q}, {.hold_s = kNan})); },
                            {"hold_s"});
  // Quaternions: zero or non-finite ones are rejected, others normalised.
  const Quaterniond zero(0, 0, 0, 0), nan(kNan, 0, 0, 0);
  test::expect_config_error([&] { static_cast<void>(static_pose(zero, 1.0)); },
                            {"static_pose: q_ns"});
  test::expect_config_error([&] { static_cast<void>(static_pose(nan, 1.0)); }, {"q_ns"});
  test::expect_config_error([&] { static_cast<void>(axis_rotations(zero)); }, {"q0_ns"});
  test::expect_config_error([&] { static_cast<void>(random_motion(nan, {}, 1)); }, {"q0_ns"});
  test::expect_config_error([&] { static_cast<void>(pose_sequence({q, zero})); }, {"poses_ns[1]"});
  const SimulatedRecording scaled =
      simulate(static_pose(Quaterniond(0.0, 0.0, 0.0, 3.0), 1.0), ideal_options());
  EXPECT_EQ(scaled.truth.q_ns.row(0), Eigen::RowVector4d(0, 0, 0, 1));  // normalised, exactly
  // A user trajectory that produces NaN is named with its sample.
  const Trajectory bad = from_pose_functions(
      [](double t) { return t < 0.5 ? Quaterniond::Identity() : Quaterniond(kNan, 0, 0, 0); },
      [](double) { return Vector3d::Zero(); }, 1.0, "bad");
  test::expect_config_error([&] { static_cast<void>(simulate(bad, ideal_options())); },
                            {"sample", "not finite"});
}

TEST(Scenarios, RegistryListsBuiltInsAndRejectsUnknownNames) {
  const std::vector<ScenarioInfo> names = scenario_names();
  for (const char* n : {"static", "rotations", "poses", "random-motion"}) {
    EXPECT_TRUE(std::any_of(names.begin(), names.end(), [&](const ScenarioInfo& s) {
      return s.name == n && !s.description.empty();
    })) << n;
  }
  try {
    static_cast<void>(simulate_scenario("nope"));
    FAIL() << "no exception";
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("unknown scenario 'nope'"), std::string::npos);
    EXPECT_NE(msg.find("random-motion"), std::string::npos);
  }
  register_scenario("test-short-static", "2 s at rest", [](const ScenarioOptions& o) {
    return simulate(static_pose(Quaterniond::Identity(), 2.0), base_simulation_options(o));
  });
  EXPECT_EQ(simulate_scenario("test-short-static", {.rate_hz = 50}).recording.size(), 101);
  EXPECT_THROW(register_scenario("static", "dup",
                                 [](const ScenarioOptions&) { return SimulatedRecording{}; }),
               ConfigError);
}

TEST(Scenarios, DefaultSensorIsTheDocumentedMems) {
  const SimulatedRecording sim = simulate_scenario("static", {.duration_s = 1.0});
  // 300 µg/√Hz at 100 Hz → 2.94e-2 m/s²; 0.01 °/s/√Hz → 1.745e-3 rad/s.
  EXPECT_NEAR(sim.acc_noise_std(0), 300e-6 * kStandardGravity * 10, 1e-15);
  EXPECT_NEAR(sim.gyr_noise_std(0), 0.01 * kPi / 180 * 10, 1e-15);
  EXPECT_EQ(sim.recording.provenance.format, "simulated");
  const std::vector<ExtraColumn> cols = truth_columns(sim);
  ASSERT_EQ(cols.size(), 4U + 8U * 3U + 1U);  // q, 8 triads (with true_mag_bias), disturbed
  EXPECT_EQ(cols[0].name, "true_qw");
  EXPECT_EQ(cols[4 + 7 * 3].name, "true_mag_bias_x");
  EXPECT_EQ(cols.back().name, "true_mag_disturbed");
  EXPECT_EQ(cols[0].values.size(), sim.recording.size());
  EXPECT_DOUBLE_EQ(cols[0].values(0), sim.truth.q_ns(0, 0));
}

// The demo's experiments (mova demo, stages 4, 5, 6 and 9) hold the settings their documentation
// in scenarios.hpp gives; the expected numbers are those settings.
TEST(Scenarios, DemoExperimentsHoldTheirDocumentedSettings) {
  const SimulatedRecording hand = disturbed_hand_motion(7);
  EXPECT_NEAR(hand.recording.duration_s(), 90.0, 0.02);
  // The cabinet is near the sensor from 40 to 60 s: 20 s of disturbed samples at 100 Hz.
  EXPECT_NEAR(hand.truth.mag_disturbed.sum() / 100.0, 20.0, 0.05);
  for (Eigen::Index k = 0; k < hand.recording.size(); ++k) {
    const double t = hand.recording.t_s(k);
    if (t < 39.9 || t > 60.1) {
      EXPECT_EQ(hand.truth.mag_disturbed(k), 0.0) << "t = " << t;
    } else if (t > 40.1 && t < 59.9) {
      EXPECT_EQ(hand.truth.mag_disturbed(k), 1.0) << "t = " << t;
    }
  }

  const MiscalibratedPhone phone = miscalibrated_phone(7);
  EXPECT_FALSE(phone.options.with_mag);
  EXPECT_NEAR(phone.options.sensor.acc.gain(0, 0), 1.03, 1e-12);  // 3 % gain
  EXPECT_NEAR(phone.options.sensor.acc.bias(2), 0.40, 1e-12);     // 0.4 m/s² bias
  EXPECT_NEAR(phone.use.recording.duration_s(), 60.0, 0.02);
  EXPECT_FALSE(phone.routine.recording.imu().has_mag());

  const std::vector<TherapySession> sessions = therapy_sessions(7);
  ASSERT_EQ(sessions.size(), 2u);
  EXPECT_EQ(sessions[0].label, "DBS off");
  EXPECT_EQ(sessions[1].label, "DBS on");
  // DBS on: a smaller tremor in both hands (the profiles' amplitudes: right 4.0 -> 2.0 mm,
  // left 6.0 -> 2.5 mm), so the true held displacement is smaller.
  for (const Hand hand_side : {Hand::kRight, Hand::kLeft}) {
    double off = 0, on = 0;
    for (const Eigen::VectorXd& a : sessions[0].recording.task.held_amplitudes(hand_side))
      off = std::max(off, a.maxCoeff());
    for (const Eigen::VectorXd& a : sessions[1].recording.task.held_amplitudes(hand_side))
      on = std::max(on, a.maxCoeff());
    EXPECT_LT(on, 0.8 * off);
  }

  const std::vector<BalanceRun> runs = balance_identification_runs(7);
  ASSERT_EQ(runs.size(), 2u);
  for (const BalanceRun& run : runs) {
    EXPECT_NEAR(run.simulation.t_s(run.simulation.t_s.size() - 1), 40.0, 1e-9);
  }
  // Different seeds: different disturbance phases.
  EXPECT_GT((runs[0].simulation.disturbance.phase_rad - runs[1].simulation.disturbance.phase_rad)
                .cwiseAbs()
                .maxCoeff(),
            0.1);
}

}  // namespace
}  // namespace mova::sim
