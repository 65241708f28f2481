// Accelerometer calibration end to end (Paper I, Algorithm 1): a simulated phone in counts, the
// imu_tk Xsens recording against imu_tk's own answer, and every kind of bad input.

#include "mova/calibration/accelerometer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "mova/core/error.hpp"
#include "mova/core/rotation.hpp"
#include "mova/io/reader.hpp"
#include "mova/sim/simulator.hpp"
#include "mova/sim/trajectory.hpp"
#include "test_support.hpp"

namespace mova::calibration {
namespace {

// The twelve calibration poses (5 s each, 2 s turns between, a long first rest) of a sensor
// with the given accelerometer errors, in its own unit.
sim::SimulatedRecording poses(const Eigen::Matrix3d& D, const Eigen::Vector3d& b, double noise_std,
                              std::uint64_t seed = 1) {
  sim::SimulationOptions so;
  so.with_mag = false;
  so.seed = seed;
  so.sensor = sim::SensorModel::mems();
  so.sensor.acc.gain = D;
  so.sensor.acc.bias = b;
  so.sensor.acc.noise_density.setConstant(noise_std / std::sqrt(so.rate_hz));
  so.sensor.acc.range = std::numeric_limits<double>::infinity();  // counts would saturate ±16 g
  const std::vector<Eigen::Quaterniond> cal = sim::calibration_poses();
  std::vector<Eigen::Quaterniond> q{cal.front()};  // the first pose twice: a long rest
  q.insert(q.end(), cal.begin(), cal.end());
  return sim::simulate(sim::pose_sequence(q), so);
}

// An Xsens-like sensor in counts: ~414 counts per m/s², offsets near 2^15, 3 counts of noise.
sim::SimulatedRecording counts_sensor() {
  Eigen::Matrix3d D;
  D << 414.5, 1.4, 3.7, -0.8, 412.0, 8.8, 2.1, -1.5, 414.6;
  auto sim = poses(D, Eigen::Vector3d(33124.0, 33275.0, 32364.0), 3.0);
  sim.recording.imu().acc_unit = AccUnit::kCounts;
  return sim;
}

TEST(AccelerometerCalibration, RawCountsConvergeFromTheEllipsoidFit) {
  const auto sim = counts_sensor();
  const AccCalibrationResult r = calibrate_accelerometer(sim.recording);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.start, CalibrationStart::kEllipsoid);
  EXPECT_EQ(r.samples_used, AccSampleSelection::kStill);
  EXPECT_EQ(r.poses.size(), 12u);  // the first pose held twice is one rest
  EXPECT_LE(r.iterations, 6);
  // Against the simulator's truth. The MEMS gyroscope's own scale and misalignment errors
  // (≤ 1 %, 0.3°) turn D slightly: D itself is within 0.5 %, the rotation-invariant D Dᵀ and
  // the bias much closer (1 count = 0.0024 m/s²).
  const Eigen::Matrix3d& D = sim.sensor.acc.gain;
  EXPECT_LT((r.calibration.b - sim.sensor.acc.bias).cwiseAbs().maxCoeff(), 1.0);
  EXPECT_LT((r.calibration.D - D).cwiseAbs().maxCoeff(), 0.005 * 414.0);
  const Eigen::Matrix3d DDt = r.calibration.D * r.calibration.D.transpose();
  EXPECT_LT((DDt - D * D.transpose()).cwiseAbs().maxCoeff(), 5e-4 * 414.0 * 414.0);
  EXPECT_LT(r.static_norm_rms_error_m_s2, 0.003);
  EXPECT_LT((r.gyr_bias - sim.sensor.gyr.bias).norm(), 2e-3);
}

TEST(AccelerometerCalibration, FiniteDifferenceVariantGivesTheSameResult) {
  const auto sim = counts_sensor();
  AccCalibrationOptions o;
  const AccCalibrationResult exact = calibrate_accelerometer(sim.recording, o);
  o.solver.derivatives = DerivativeMethod::kFiniteDifference;
  const AccCalibrationResult fd = calibrate_accelerometer(sim.recording, o);
  ASSERT_TRUE(exact.ok() && fd.ok());
  EXPECT_EQ(exact.iterations, fd.iterations);
  EXPECT_LT((exact.calibration.D - fd.calibration.D).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT((exact.calibration.b - fd.calibration.b).cwiseAbs().maxCoeff(), 1e-5);
}

TEST(AccelerometerCalibration, ApplyingTheCalibrationGivesGravityAtRest) {
  const auto sim = counts_sensor();
  const AccCalibrationResult r = calibrate_accelerometer(sim.recording);
  const Recording cal = apply_calibration(sim.recording, r.calibration, r.gyr_bias);
  EXPECT_EQ(cal.imu().acc_unit, AccUnit::kMetersPerSecond2);
  // The norm against the simulator's true specific force, sample by sample: noise of 3 counts
  // is 0.0072 m/s² per axis.
  const Eigen::VectorXd error = cal.imu().acc.rowwise().norm() - sim.truth.acc.rowwise().norm();
  EXPECT_LT(std::sqrt(error.array().square().mean()), 0.009);
  EXPECT_LT(
      (cal.imu().gyr - sim.recording.imu().gyr).rowwise().norm().maxCoeff() - r.gyr_bias.norm(),
      1e-12);
  // The unit must match the calibration's.
  Recording si = sim.recording;
  si.imu().acc_unit = AccUnit::kMetersPerSecond2;
  EXPECT_THROW((void)apply_calibration(si, r.calibration, std::nullopt), InputError);
}

// imu_tk's own recording and result (Tedaldi et al. 2014; ../shared/data/calib/imu_tk_xsens).
TEST(AccelerometerCalibration, ImuTkXsensMatchesImuTk) {
  MOVA_REQUIRE_DATA("calib/imu_tk_xsens");
  const std::filesystem::path& dir = data_dir;
  Recording rec = io::read_recording(dir / "xsens_acc_gyro.csv");
  const Recording gyro = io::read_recording(dir / "xsens_gyro_radps_imutk_calibrated.csv");
  rec.imu().gyr = gyro.imu().gyr;
  rec.imu().gyr_unit = gyro.imu().gyr_unit;
  AccCalibrationOptions o;
  o.gravity_m_s2 = 9.81744;  // the authors' local gravity
  const AccCalibrationResult r = calibrate_accelerometer(rec, o);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.start, CalibrationStart::kEllipsoid);
  EXPECT_EQ(r.samples_used, AccSampleSelection::kStill);
  // imu_tk: b = (33124.2, 33275.2, 32364.4) counts, row norms of D (414.48, 412.11, 414.65),
  // D Dᵀ as in the data README; issue targets: 5 counts, 0.3 %, 0.005 m/s².
  const Eigen::Vector3d b_ref(33124.2, 33275.2, 32364.4);
  const Eigen::Vector3d norms_ref(414.48, 412.11, 414.65);
  Eigen::Matrix3d DDt_ref;
  DDt_ref << 171792.6, 606.35, 1542.93, 606.35, 169830.3, 3644.71, 1542.93, 3644.71, 171933.6;
  EXPECT_LT((r.calibration.b - b_ref).cwiseAbs().maxCoeff(), 1.0);  // measured: 0.3
  const Eigen::Vector3d norms = r.calibration.D.rowwise().norm();
  EXPECT_LT((norms.array() / norms_ref.array() - 1.0).abs().maxCoeff(), 5e-4);  // 0.01 %
  const Eigen::Matrix3d DDt = r.calibration.D * r.calibration.D.transpose();
  EXPECT_LT((DDt - DDt_ref).cwiseAbs().maxCoeff(), 1e-3 * DDt_ref(0, 0));
  EXPECT_LT(r.static_norm_rms_error_m_s2, 0.0015);  // imu_tk 0.0011
  EXPECT_LE(r.iterations, 6);
}

// --- bad input -----------------------------------------------------------------------------------

TEST(AccelerometerCalibration, NoInitialRestIsAnInputError) {
  // Turning steadily at 1 rad/s about a tilted axis from the first sample on.
  sim::SimulationOptions so;
  so.with_mag = false;
  const Eigen::Vector3d axis = Eigen::Vector3d(1.0, 2.0, 3.0).normalized();
  const auto sim = sim::simulate(
      sim::from_pose_functions([axis](double t) { return quat_from_rotvec<double>(axis * t); },
                               [](double) { return Eigen::Vector3d::Zero(); }, 20.0, "steady turn"),
      so);
  try {
    (void)calibrate_accelerometer(sim.recording);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no stationary segment"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("AccCalibrationOptions::initial_rest"), std::string::npos)
        << e.what();
  }
}

TEST(AccelerometerCalibration, RotationAboutTheVerticalOnlyIsIllConditioned) {
  // Rest, then turns about the vertical: gravity is seen in one direction only.
  sim::SimulationOptions so;
  so.with_mag = false;
  const auto sim = sim::simulate(sim::piecewise_rotations(Eigen::Quaterniond::Identity(),
                                                          {{10.0, Eigen::Vector3d::Zero()},
                                                           {8.0, Eigen::Vector3d(0.0, 0.0, 6.3)},
                                                           {3.0, Eigen::Vector3d::Zero()}}),
                                 so);
  const AccCalibrationResult r = calibrate_accelerometer(sim.recording);
  EXPECT_EQ(r.status, CalibrationStatus::kIllConditioned);
  EXPECT_FALSE(r.ok());
  EXPECT_GT(r.condition, 1e10);
  EXPECT_NE(r.message.find("condition number"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("1 well-spread direction"), std::string::npos) << r.message;
}

TEST(AccelerometerCalibration, GyroscopeInDegreesIsDetected) {
  auto sim = poses(Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), 0.01);
  sim.recording.imu().gyr *= 180.0 / 3.14159265358979323846;  // deg/s under a rad/s label
  try {
    (void)calibrate_accelerometer(sim.recording);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("probably not in rad/s"), std::string::npos) << e.what();
    ASSERT_TRUE(e.where().sample.has_value());
  }
  // Six times slower turns, so that no rate exceeds what a gyroscope measures: the rest looks
  // plausible, but the turns do not explain the poses.
  Recording slow = sim.recording;
  slow.t_s *= 6.0;
  slow.imu().gyr /= 6.0;
  AccCalibrationOptions o;
  o.solver.max_iterations = 400;
  const AccCalibrationResult r = calibrate_accelerometer(slow, o);
  EXPECT_FALSE(r.ok());
  EXPECT_GT(r.mean_normalized_innovation, 10.0);
  EXPECT_NE(r.message.find("rad/s"), std::string::npos) << r.message;
  sim.recording.imu().gyr_unit = GyrUnit::kCounts;
  EXPECT_THROW((void)calibrate_accelerometer(sim.recording), InputError);
}

TEST(AccelerometerCalibration, NonFiniteSampleIsNamed) {
  auto sim = poses(Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), 0.01);
  sim.recording.imu().acc(4321, 1) = std::nan("");
  try {
    (void)calibrate_accelerometer(sim.recording);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().sample, 4321);
    EXPECT_EQ(e.where().column_name, "acc_y");
  }
}

TEST(AccelerometerCalibration, GapsAndSaturationAreRefusedWithTheSample) {
  sim::SimulationOptions so;
  so.with_mag = false;
  so.dropouts.push_back({30.0, 31.0});
  const std::vector<Eigen::Quaterniond> cal = sim::calibration_poses();
  std::vector<Eigen::Quaterniond> q{cal.front()};
  q.insert(q.end(), cal.begin(), cal.end());
  const auto gap = sim::simulate(sim::pose_sequence(q), so);
  try {
    (void)calibrate_accelerometer(gap.recording);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("gap"), std::string::npos) << e.what();
    EXPECT_NEAR(gap.recording.t_s(*e.where().sample), 31.0, 0.011);
  }
  so.dropouts.clear();
  so.sensor.acc.range = 9.7;  // clips gravity along each axis that points up
  auto clipped = sim::simulate(sim::pose_sequence(q), so);
  // In raw counts (1000 per g, the unit Paper I calibrates): a physical unit's floor of 1.9 g
  // (io::clipping_levels) would hide a range this small, which no real accelerometer has.
  clipped.recording.imu().acc *= 1000.0 / 9.80665;
  clipped.recording.imu().acc_unit = AccUnit::kCounts;
  try {
    (void)calibrate_accelerometer(clipped.recording);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("saturates"), std::string::npos) << e.what();
    EXPECT_TRUE(e.where().sample.has_value());
  }
}

TEST(AccelerometerCalibration, StoppedSolverIsReportedNotConverged) {
  const auto sim = counts_sensor();
  AccCalibrationOptions o;
  o.solver.max_iterations = 1;
  const AccCalibrationResult r = calibrate_accelerometer(sim.recording, o);
  EXPECT_EQ(r.status, CalibrationStatus::kNotConverged);
  EXPECT_EQ(r.termination, Termination::kMaxIterations);
  EXPECT_NE(r.message.find("did not converge"), std::string::npos);
}

TEST(AccelerometerCalibration, CountsWithTooFewPosesCannotStart) {
  // Counts, rest and one turn about x: no scale for the counts.
  sim::SimulationOptions so;
  so.with_mag = false;
  so.sensor.acc.gain = 400.0 * Eigen::Matrix3d::Identity();
  so.sensor.acc.bias.setConstant(32768.0);
  auto sim = sim::simulate(sim::piecewise_rotations(Eigen::Quaterniond::Identity(),
                                                    {{10.0, Eigen::Vector3d::Zero()},
                                                     {4.0, Eigen::Vector3d(1.5, 0.0, 0.0)},
                                                     {3.0, Eigen::Vector3d::Zero()}}),
                           so);
  sim.recording.imu().acc_unit = AccUnit::kCounts;
  EXPECT_THROW((void)calibrate_accelerometer(sim.recording), InputError);
}

TEST(AccelerometerCalibration, OptionsAreValidated) {
  AccCalibrationOptions o;
  o.gravity_m_s2 = -1.0;
  EXPECT_THROW(o.validate(), ConfigError);
  o = {};
  o.initial_rest = TimeSpan{5.0, 2.0};
  EXPECT_THROW(o.validate(), ConfigError);
}

}  // namespace
}  // namespace mova::calibration
