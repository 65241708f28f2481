// Time-domain tremor signal of one movement cycle (Paper IV, thesis (8.4)-(8.13);
// docs/tremor.md, step 5): the norm invariant of the planar projection, recovery of a known
// tremor from simulated cycles (ideal and MEMS sensors), the shortest-arc correction of (8.11),
// bad input.

#include "mova/tremor/tremor_signal.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <numbers>
#include <string>

#include "mova/core/error.hpp"
#include "mova/core/rotation.hpp"
#include "mova/orientation/estimate.hpp"
#include "mova/sim/simulator.hpp"
#include "mova/sim/trajectory.hpp"

namespace mova {
namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;
constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

// The synthetic task: 2 s on the table, a 4 s cycle (lift to the ear along a curved path and
// back along the same path, with the raised-cosine progress s(τ) = (1 − cos 2πτ/4 s)/2, a single
// 0.25 Hz component, so that velocity is zero at the table and at the ear), 1 s on the table.
// During the cycle a tremor of amplitude 2 mm at 6 Hz moves the phone along a fixed direction
// perpendicular to every tangent of the path (faded in and out over 0.5 s so that the phone
// rests at both ends).
constexpr double kRate = 100.0;
constexpr double kRestBefore = 2.0;
constexpr double kCycle = 4.0;
constexpr double kRestAfter = 1.0;
constexpr double kTremorAmplitude = 2e-3;  // [m]
constexpr double kTremorHz = 6.0;
constexpr double kFade = 0.5;  // [s]

// Smooth step 0 → 1 over x ∈ [0, 1] with zero first and second derivatives at both ends.
double minimum_jerk(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * x * (10.0 - 15.0 * x + 6.0 * x * x);
}

// Progress along the path, 0 at the table, 1 at the ear; tau = time since the cycle started.
double progress(double tau) {
  if (tau <= 0.0 || tau >= kCycle) return 0.0;
  return 0.5 * (1.0 - std::cos(2.0 * kPi * tau / kCycle));
}

// Path from the table to the ear [m]: tangent [0.16 s, 0.05, 0.4], whose direction turns by 21°
// about the tremor direction below. The curvature is gentle on purpose: the cubic SG of a 1 s
// window follows s² (0.5 Hz) to ~2 %, i.e. 0.2 mm of the 10 mm 0.5 Hz part of x, which lies in
// the tremor plane and adds to the tremor in quadrature (+1 % of the RMS amplitude).
Vector3d path(double s) { return {0.08 * s * s, 0.05 * s, 0.4 * s}; }

// Perpendicular to every tangent of path(): [0, 0.4, −0.05]·[0.16 s, 0.05, 0.4] = 0.
Vector3d tremor_direction() { return Vector3d(0.0, 0.4, -0.05).normalized(); }

double tremor_envelope(double tau) {
  if (tau <= 0.0 || tau >= kCycle) return 0.0;
  return minimum_jerk(tau / kFade) * minimum_jerk((kCycle - tau) / kFade);
}

// Signed tremor displacement along tremor_direction() [m].
double tremor_displacement(double tau) {
  return kTremorAmplitude * tremor_envelope(tau) * std::sin(2.0 * kPi * kTremorHz * tau);
}

Quaterniond orientation(double t) {
  // On the table the phone lies flat (z up) with a heading of 30°; during the lift it rolls,
  // pitches and yaws smoothly with the progress s, and it returns to the table pose.
  const double s = progress(t - kRestBefore);
  const Quaterniond q0 = quat_from_angle_axis<double>(Vector3d::UnitZ(), 30.0 * kDeg);
  const Quaterniond rel =
      quat_from_euler<double>(Vector3d(0.9 * s, -0.4 * std::sin(kPi * s), 0.6 * s));
  return quat_mul(q0, rel);
}

Vector3d position(double t) {
  const double tau = t - kRestBefore;
  return path(progress(tau)) + tremor_displacement(tau) * tremor_direction();
}

sim::SimulatedRecording simulate_task(const sim::SensorModel& sensor, bool with_mag) {
  const sim::Trajectory traj = sim::from_pose_functions(
      orientation, position, kRestBefore + kCycle + kRestAfter, "tremor test: lift to the ear");
  sim::SimulationOptions o;
  o.rate_hz = kRate;
  o.sensor = sensor;
  o.with_mag = with_mag;
  o.seed = 7;
  return sim::simulate(traj, o);
}

// The cycle's samples: t in [2 s, 6 s], i.e. samples 200..600 (401 samples).
constexpr Eigen::Index kFirst = 200;
constexpr Eigen::Index kCount = 401;

struct Cycle {
  Eigen::VectorXd t_s;
  Samples3 acc_s;
  Quaternions q_ns;
};

Cycle cut_cycle(const sim::SimulatedRecording& sim, const Quaternions& q_ns) {
  return {sim.recording.t_s.segment(kFirst, kCount),
          sim.recording.imu().acc.middleRows(kFirst, kCount), q_ns.middleRows(kFirst, kCount)};
}

// Interior samples used for the amplitude comparisons: the first and last 75 samples (0.75 s)
// are left out. Within half a Savitzky-Golay window (50 samples) of either end, mode interp
// evaluates one cubic fitted to the whole first/last window, which follows neither the tremor
// nor the path; and the fade of the tremor (0.5 s) and the turn of the integration drift there
// make the relative comparison meaningless. 25 more samples keep the SG edge away from the
// interior's first samples.
constexpr Eigen::Index kEdge = 75;

// (8.5)-(8.6) integrate the acceleration as if it were constant over each sample period (zero-
// order hold), so p̂ lags the true position by half a sample; the per-sample truth is taken at
// t − T/2 (0.19 rad of the 6 Hz tremor), which the RMS comparisons do not need but the
// per-sample error does.
constexpr double kHalfSample = 0.5 / kRate;

struct AmplitudeComparison {
  double rms_recovered = 0.0;
  double rms_truth = 0.0;
  double rms_error = 0.0;  // RMS of (recovered − true amplitude), per sample
};

AmplitudeComparison compare_amplitude(const tremor::TremorSignal& ts) {
  AmplitudeComparison c;
  Eigen::Index count = 0;
  for (Eigen::Index k = kEdge; k < ts.t_s.size() - kEdge; ++k) {
    const double truth = std::abs(tremor_displacement(ts.t_s(k) - kHalfSample - kRestBefore));
    c.rms_recovered += ts.amplitude_m(k) * ts.amplitude_m(k);
    c.rms_truth += truth * truth;
    c.rms_error += (ts.amplitude_m(k) - truth) * (ts.amplitude_m(k) - truth);
    ++count;
  }
  const double inv = 1.0 / static_cast<double>(count);
  c.rms_recovered = std::sqrt(c.rms_recovered * inv);
  c.rms_truth = std::sqrt(c.rms_truth * inv);
  c.rms_error = std::sqrt(c.rms_error * inv);
  return c;
}

TEST(TremorSignal, WindowRuleGives101SamplesAt100Hz) {
  // Thesis 8.4.4: three periods of 3 Hz = 1 s = 100 samples, made odd.
  const tremor::TremorSignalOptions o;
  EXPECT_EQ(o.savgol_window(100.0), 101);
  EXPECT_EQ(o.savgol_window(50.0), 51);
  EXPECT_EQ(o.savgol_window(200.0), 201);
  tremor::TremorSignalOptions four_hz;
  four_hz.lowest_tremor_frequency_hz = 4.0;
  EXPECT_EQ(four_hz.savgol_window(100.0), 75);  // 3 · 100 / 4 = 75, already odd
}

TEST(TremorSignal, PlaneNormalsDoNotFlipWhereTheMovementReverses) {
  // At the ear (the middle of the cycle) v_v reverses. With the normal taken as v_v/|v_v|,
  // consecutive normals point apart there (n(k−1)·n(k) = −0.36 in this cycle) and the chain
  // (8.9) turns the 2-D frame by a large angle within one sample, which the curvature step
  // (8.15) would read as a tremor extremum. Keeping the normal on the side of the previous one
  // describes the same plane and removes the flip. (Near the reversal the speed passes close to
  // zero and the direction of v_v still turns by up to ~86° in a sample: a remaining limitation
  // for the curvature step, not for the amplitude.)
  const sim::SimulatedRecording sim = simulate_task(sim::SensorModel::ideal(), false);
  const Cycle c = cut_cycle(sim, sim.truth.q_ns);
  const tremor::TremorSignal ts = tremor::tremor_signal(c.t_s, c.acc_s, c.q_ns);
  double smallest_dot = 1.0;
  for (Eigen::Index k = 1; k < kCount; ++k) {
    smallest_dot = std::min(smallest_dot, ts.normals.row(k).dot(ts.normals.row(k - 1)));
  }
  EXPECT_GT(smallest_dot, 0.0);
}

TEST(TremorSignal, PlanarNormEqualsProjectedNorm) {
  // docs/tremor.md, step 5: R2d(k) n(k) = e_z, so the rotated projection has no vertical part and
  // |p_t2d(k)| equals the norm of the projection of p_t3d(k) onto the plane ⟂ n(k) (8.8).
  const sim::SimulatedRecording sim = simulate_task(sim::SensorModel::mems(), false);
  const Cycle c = cut_cycle(sim, sim.truth.q_ns);
  const tremor::TremorSignal ts = tremor::tremor_signal(c.t_s, c.acc_s, c.q_ns);
  ASSERT_EQ(ts.amplitude_m.size(), kCount);
  double worst_rel = 0.0;
  double worst_normal = 0.0;
  for (Eigen::Index k = 0; k < kCount; ++k) {
    const Vector3d n = ts.normals.row(k).transpose();
    const Vector3d p = ts.p_t3d.row(k).transpose();
    const Vector3d projected = p - p.dot(n) * n;
    const double expected = projected.norm();
    ASSERT_GT(expected, 0.0);
    worst_rel = std::max(worst_rel, std::abs(ts.p_t2d.row(k).norm() - expected) / expected);
    worst_rel = std::max(worst_rel, std::abs(ts.amplitude_m(k) - expected) / expected);
    worst_normal = std::max(worst_normal, std::abs(n.norm() - 1.0));
  }
  std::cout << "[ invariant ] max relative | |p_t2d| - |projected p_t3d| | = " << worst_rel
            << ", max | |n| - 1 | = " << worst_normal << "\n";
  EXPECT_LT(worst_rel, 1e-12);
  EXPECT_LT(worst_normal, 1e-14);
  // The definitions of the intermediate signals (8.7) and of v_v.
  EXPECT_LT((ts.p_t3d - (ts.p_v - ts.p_hat)).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_EQ(ts.p_hat.row(0).norm(), 0.0);  // p̂(1) = 0 (8.6)
}

TEST(TremorSignal, IdealCycleRecoversTheTremorAmplitude) {
  // Ideal sensor and the true orientation: the only errors are the method's (leakage of the
  // 6 Hz tremor into p_v and of the path into p_t3d, the discrete (8.5)-(8.6), the detrend).
  // Truth: |tremor_displacement(t)|, the tremor being perpendicular to the path's tangent.
  const sim::SimulatedRecording sim = simulate_task(sim::SensorModel::ideal(), false);
  const Cycle c = cut_cycle(sim, sim.truth.q_ns);
  for (const auto filter :
       {tremor::VoluntaryFilter::kSavitzkyGolay, tremor::VoluntaryFilter::kButterworth}) {
    SCOPED_TRACE(to_string(filter));
    tremor::TremorSignalOptions o;
    o.voluntary_filter = filter;
    const tremor::TremorSignal ts = tremor::tremor_signal(c.t_s, c.acc_s, c.q_ns, o);
    EXPECT_EQ(ts.savgol_window, 101);
    const AmplitudeComparison a = compare_amplitude(ts);
    std::cout << "[ ideal, " << to_string(filter) << " ] RMS amplitude recovered "
              << a.rms_recovered * 1e3 << " mm, true " << a.rms_truth * 1e3
              << " mm, per-sample RMS error " << a.rms_error * 1e3 << " mm, " << ts.held_normals
              << " held normals\n";
    // Measured, SG: 1.456 mm against 1.412 mm (+3.1 %, mostly the SG's 0.2 mm lag behind the
    // curved path, in quadrature), per-sample error 0.055 mm (3.9 %). Butterworth: 1.403 mm
    // (−0.6 %), per-sample error 0.009 mm (0.6 %): its flat pass band follows the path.
    const double tolerance = filter == tremor::VoluntaryFilter::kSavitzkyGolay ? 0.05 : 0.02;
    EXPECT_NEAR(a.rms_recovered, a.rms_truth, tolerance * a.rms_truth);
    EXPECT_LT(a.rms_error, 0.08 * a.rms_truth);
    // p_t3d = p_v − p̂ ≈ −tremor: the 3-D tremor along the tremor direction is the negated truth.
    double along = 0.0, truth2 = 0.0;
    for (Eigen::Index k = kEdge; k < kCount - kEdge; ++k) {
      const double truth = tremor_displacement(ts.t_s(k) - kRestBefore);
      along += ts.p_t3d.row(k).dot(tremor_direction().transpose()) * truth;
      truth2 += truth * truth;
    }
    EXPECT_LT(along / truth2, -0.9);  // the thesis' sign (8.7): voluntary minus estimated
  }
}

TEST(TremorSignal, MemsCycleWithEstimatedOrientationRecoversTheAmplitude) {
  // MEMS noise and biases, orientation from the EKF with the first pose as navigation frame
  // (InitialPose::kIdentity, Paper IV). The phone starts flat, so that frame's up is +z.
  const sim::SimulatedRecording sim = simulate_task(sim::SensorModel::mems(), true);
  orientation::OrientationOptions oo;
  oo.gyr_midpoint = true;  // the simulator's instantaneous rate (see the orientation tests)
  oo.initial_pose = orientation::InitialPose::kIdentity;
  const orientation::OrientationResult orient =
      orientation::estimate_orientation(sim.recording, oo);
  const Cycle c = cut_cycle(sim, orient.q_ns);
  const tremor::TremorSignal ts = tremor::tremor_signal(c.t_s, c.acc_s, c.q_ns);
  const AmplitudeComparison a = compare_amplitude(ts);
  std::cout << "[ mems ] RMS amplitude recovered " << a.rms_recovered * 1e3 << " mm, true "
            << a.rms_truth * 1e3 << " mm, per-sample RMS error " << a.rms_error * 1e3 << " mm\n";
  // Measured with the default Butterworth voluntary filter: 1.406 mm against 1.412 mm
  // (−0.4 %), per-sample error 0.024 mm (1.7 %); the thesis' SG gave +3.6 % and 7.4 %.
  EXPECT_NEAR(a.rms_recovered, a.rms_truth, 0.05 * a.rms_truth);
  EXPECT_LT(a.rms_error, 0.05 * a.rms_truth);
}

TEST(TremorSignal, ShortestArcHalvesTheThesisAngle) {
  // docs/tremor.md, step 5: the thesis' (8.11) q̃ = [n(k−1)·n(k), n(k−1)×n(k)] is
  // [cos θ, sin θ · axis] for normals θ apart, i.e. a rotation by 2θ; the shortest arc
  // normalize([1 + n(k−1)·n(k), n(k−1)×n(k)]) rotates by θ and maps n(k−1) onto n(k). (With the
  // literal (8.11) in tremor_signal(), PlanarNormEqualsProjectedNorm fails: relative error 0.82.)
  const Vector3d n_prev = Vector3d(0.3, -0.2, 1.0).normalized();
  const double theta = 25.0 * kDeg;
  const Vector3d axis = n_prev.cross(Vector3d::UnitX()).normalized();
  const Vector3d n = rotate<double>(quat_from_angle_axis<double>(axis, theta), n_prev);
  const Vector3d cross = n_prev.cross(n);

  const Quaterniond literal =
      normalize(Quaterniond(n_prev.dot(n), cross.x(), cross.y(), cross.z()));
  const Quaterniond corrected =
      normalize(Quaterniond(1.0 + n_prev.dot(n), cross.x(), cross.y(), cross.z()));
  const Quaterniond identity = Quaterniond::Identity();
  EXPECT_NEAR(angle_between(identity, literal), 2.0 * theta, 1e-12);
  EXPECT_NEAR(angle_between(identity, corrected), theta, 1e-12);
  EXPECT_NEAR(std::acos(rotate<double>(literal, n_prev).dot(n)), theta, 1e-7);  // overshoots
  EXPECT_LT((rotate<double>(corrected, n_prev) - n).norm(), 1e-15);
  // The library's shortest_arc is the corrected formula.
  EXPECT_TRUE(equal_up_to_sign(shortest_arc<double>(n_prev, n), corrected, 1e-15));
}

// A short regular cycle at 100 Hz with a resting phone, for the input checks.
Cycle resting_cycle(Eigen::Index n) {
  Cycle c;
  c.t_s = Eigen::VectorXd::LinSpaced(n, 0.0, static_cast<double>(n - 1) / kRate);
  c.acc_s = Samples3::Zero(n, 3);
  c.acc_s.col(2).setConstant(kStandardGravity);
  c.q_ns = Quaternions::Zero(n, 4);
  c.q_ns.col(0).setOnes();
  return c;
}

template <typename Exception>
std::string message_of(const Cycle& c, const tremor::TremorSignalOptions& o = {}) {
  try {
    (void)tremor::tremor_signal(c.t_s, c.acc_s, c.q_ns, o);
  } catch (const Exception& e) {
    return e.what();
  }
  return "no exception";
}

TEST(TremorSignal, BadInputGivesClearErrors) {
  // A resting phone for 2 s is accepted and gives no tremor.
  const Cycle good = resting_cycle(201);
  const tremor::TremorSignal rest = tremor::tremor_signal(good.t_s, good.acc_s, good.q_ns);
  EXPECT_LT(rest.amplitude_m.maxCoeff(), 1e-12);
  EXPECT_EQ(rest.held_normals, 201);  // never moving: every sample keeps n(0) = e_z
  EXPECT_FALSE(rest.warnings.empty());

  // Shorter than the 101-sample SG window of 3 Hz at 100 Hz.
  EXPECT_NE(message_of<InputError>(resting_cycle(100)).find("shorter than the SG window"),
            std::string::npos);
  EXPECT_NO_THROW((void)tremor::tremor_signal(resting_cycle(101).t_s, resting_cycle(101).acc_s,
                                              resting_cycle(101).q_ns));

  Cycle irregular = good;
  irregular.t_s.tail(100).array() += 0.002;  // one step of 12 ms among 10 ms steps
  EXPECT_NE(message_of<InputError>(irregular).find("irregular time steps"), std::string::npos);

  Cycle decreasing = good;
  decreasing.t_s(50) = decreasing.t_s(49);
  EXPECT_NE(message_of<InputError>(decreasing).find("time stamp"), std::string::npos);

  Cycle nan_acc = good;
  nan_acc.acc_s(30, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(message_of<InputError>(nan_acc).find("non-finite"), std::string::npos);

  Cycle nan_q = good;
  nan_q.q_ns(40, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(message_of<InputError>(nan_q).find("non-finite"), std::string::npos);

  Cycle zero_q = good;
  zero_q.q_ns.row(10).setZero();
  EXPECT_NE(message_of<InputError>(zero_q).find("zero quaternion"), std::string::npos);

  Cycle short_acc = good;
  short_acc.acc_s.conservativeResize(200, 3);
  EXPECT_NE(message_of<InputError>(short_acc).find("acc_s has 200 rows"), std::string::npos);
  Cycle short_q = good;
  short_q.q_ns.conservativeResize(202, 4);
  EXPECT_NE(message_of<InputError>(short_q).find("q_ns has 202 rows"), std::string::npos);

  tremor::TremorSignalOptions bad;
  bad.lowest_tremor_frequency_hz = 0.0;
  EXPECT_NE(message_of<ConfigError>(good, bad).find("lowest_tremor_frequency_hz"),
            std::string::npos);
  bad = {};
  bad.min_voluntary_speed_m_s = -1.0;
  EXPECT_NE(message_of<ConfigError>(good, bad).find("min_voluntary_speed_m_s"), std::string::npos);
  bad = {};
  bad.max_step_deviation_rel = 0.7;
  EXPECT_NE(message_of<ConfigError>(good, bad).find("max_step_deviation_rel"), std::string::npos);
}

}  // namespace
}  // namespace mova
