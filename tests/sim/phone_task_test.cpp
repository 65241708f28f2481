// Paper IV's task in the simulator: layout of the cycles, rest on the table, the tremor's bands,
// the projected amplitude's convention, and the consistency of the analytic ground truth.

#include "mova/sim/phone_task.hpp"

#include <gtest/gtest.h>

#include "test_support.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <complex>
#include <filesystem>
#include <initializer_list>
#include <numbers>
#include <string>
#include <vector>

#include "mova/core/error.hpp"
#include "mova/core/frames.hpp"
#include "mova/core/rotation.hpp"
#include "mova/core/stationary.hpp"
#include "mova/io/reader.hpp"
#include "mova/io/writer.hpp"
#include "mova/sim/scenarios.hpp"

namespace mova::sim {
namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;
constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

SimulationOptions ideal(double rate_hz = 100.0) {
  SimulationOptions o;
  o.sensor = SensorModel::ideal();
  o.rate_hz = rate_hz;
  return o;
}

const PhoneTaskRecording& default_ideal() {
  static const PhoneTaskRecording r = simulate_phone_task({}, ideal());
  return r;
}

Quaterniond row_quat(const GroundTruth& gt, Eigen::Index k) {
  return from_wxyz<double>(gt.q_ns.row(k).transpose());
}

// Samples whose tremor is fully faded in: at least the fade (0.3 s) inside a cycle.
bool fully_faded_in(const PhoneTaskTruth& task, double t) {
  for (const TimeInterval& c : task.cycles) {
    if (t >= c.start_s + 0.3 && t <= c.end_s - 0.3) return true;
  }
  return false;
}

TEST(PhoneTask, CyclesHandsDurationsAndRests) {
  const PhoneTaskRecording& r = default_ideal();
  const PhoneTaskTruth& task = r.task;
  // Default: 3 cycles per hand, right then left.
  ASSERT_EQ(task.cycles.size(), 6U);
  ASSERT_EQ(task.hands.size(), 6U);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(task.hands[i], i < 3 ? Hand::kRight : Hand::kLeft);
  // Durations drawn in [cycle_min_s, cycle_max_s] = [3, 6]; rests of exactly rest_s = 4 s before,
  // between and after (1e-9: rounding of sums of ~50 s).
  EXPECT_NEAR(task.cycles.front().start_s, 4.0, 1e-9);
  for (std::size_t i = 0; i < task.cycles.size(); ++i) {
    const double d = task.cycles[i].end_s - task.cycles[i].start_s;
    EXPECT_GE(d, 3.0);
    EXPECT_LE(d, 6.0);
    if (i > 0) {
      EXPECT_NEAR(task.cycles[i].start_s - task.cycles[i - 1].end_s, 4.0, 1e-9);
    }
  }
  // The recording ends 4 s after the last put-down (one sample period of rounding).
  EXPECT_NEAR(r.sim.recording.t_s(r.sim.recording.size() - 1), task.cycles.back().end_s + 4.0,
              0.01);
  // held / cycle / hand columns agree with the intervals.
  for (Eigen::Index k = 0; k < r.sim.recording.size(); ++k) {
    const double t = r.sim.recording.t_s(k);
    int inside = 0;
    for (std::size_t i = 0; i < task.cycles.size(); ++i) {
      if (task.cycles[i].contains(t)) inside = static_cast<int>(i) + 1;
    }
    ASSERT_EQ(task.cycle(k), inside) << t;
    ASSERT_EQ(task.held(k), inside > 0 ? 1.0 : 0.0);
    ASSERT_EQ(task.hand(k), inside == 0 ? 0.0 : (inside <= 3 ? 1.0 : 2.0));
  }
  // Other layouts: two left-hand cycles only.
  PhoneTaskOptions o;
  o.cycles_per_hand = 2;
  o.hand_order = {Hand::kLeft};
  const PhoneTaskRecording l = simulate_phone_task(o, ideal());
  ASSERT_EQ(l.task.cycles.size(), 2U);
  EXPECT_EQ(l.task.hands[0], Hand::kLeft);
  EXPECT_EQ(l.task.hands[1], Hand::kLeft);
}

TEST(PhoneTask, PhoneIsExactlyAtRestOnTheTable) {
  const PhoneTaskRecording& r = default_ideal();
  const GroundTruth& gt = r.sim.truth;
  const Quaterniond q0 = row_quat(gt, 0);
  // Screen up: the sensor z axis points up (ENU +z) on the table, to rounding.
  EXPECT_NEAR((rotation_matrix(q0) * Vector3d::UnitZ()).z(), 1.0, 1e-12);
  Eigen::Index table_samples = 0;
  for (Eigen::Index k = 0; k < r.sim.recording.size(); ++k) {
    if (r.task.held(k) != 0.0) continue;
    ++table_samples;
    // On the table everything is exactly still and in the same pose (the phone is put down
    // where it was lifted): zero rate, specific force = g_up in the sensor frame, zero tremor.
    ASSERT_EQ(gt.gyr.row(k).norm(), 0.0) << k;
    ASSERT_LT((gt.acc.row(k).transpose() - rotation_matrix(q0).transpose() * r.sim.g_up_n).norm(),
              1e-12)
        << k;
    ASSERT_LT(angle_between(row_quat(gt, k), q0), 1e-12) << k;
    ASSERT_EQ(gt.velocity.row(k).norm(), 0.0);
    ASSERT_EQ(r.task.tremor_n.row(k).norm(), 0.0);
    ASSERT_EQ(r.task.projected_amplitude_m(k), 0.0);
    ASSERT_EQ(r.task.tremor_frequency_hz(k), 0.0);
  }
  EXPECT_GT(table_samples, 7 * 390);  // 7 rests of 4 s at 100 Hz
  // Continuity at lift-off and put-down: σ ≈ (πτ)⁴ and the fade's minimum-jerk ramp make rate
  // and acceleration grow from zero. 1 µs inside a cycle the tremor's acceleration is
  // ẅ A = 60 x/(0.3 s)² · 5 mm with x = 1e-6/0.3 (~1e-5 m/s²) and its rate ~1e-9 rad/s; a jump
  // (a tremor not faded, a lift not starting at rest) would be ≥ 1e-2.
  std::vector<TimeInterval> cycles;
  const Trajectory traj = phone_task_trajectory({}, NavFrame::kEnu, &cycles);
  ASSERT_EQ(cycles.size(), r.task.cycles.size());
  for (const TimeInterval& c : cycles) {
    for (const double t : {c.start_s, c.start_s + 1e-6, c.end_s - 1e-6}) {
      const PoseState s = traj.state(t);
      EXPECT_LT(s.a_n.norm(), 1e-4) << t;
      EXPECT_LT(s.omega_s.norm(), 1e-4) << t;
      EXPECT_LT(s.v_n.norm(), 1e-8) << t;
    }
  }
}

TEST(PhoneTask, StationaryDetectionFindsEveryRestWithAPhoneSensor) {
  const PhoneTaskRecording r = simulate_phone_task({}, SimulationOptions{});  // mems()
  const StationaryResult st = detect_stationary(r.sim.recording);
  const std::vector<TimeInterval>& cyc = r.task.cycles;
  // One segment per rest: before, between and after the 6 cycles.
  ASSERT_EQ(st.segments.size(), cyc.size() + 1) << st.brief_report();
  const double t_end = r.sim.recording.t_s(r.sim.recording.size() - 1);
  for (std::size_t i = 0; i < st.segments.size(); ++i) {
    const double rest_start = i == 0 ? 0.0 : cyc[i - 1].end_s;
    const double rest_end = i == cyc.size() ? t_end : cyc[i].start_s;
    // The centred 0.5 s window shortens a rest by ~0.25 s at each end; the gentle start of the
    // lift (σ ≈ (πτ)⁴) and the tremor's fade may hide the first/last ~0.3 s of a cycle, so the
    // detected segment lies within 0.6 s of the true rest at both ends.
    EXPECT_NEAR(st.segments[i].begin_s, rest_start, 0.6) << i;
    EXPECT_NEAR(st.segments[i].end_s, rest_end, 0.6) << i;
  }
}

TEST(PhoneTask, EnvelopeFrequencyAndDirectionsStayInTheirBands) {
  const PhoneTaskRecording& r = default_ideal();
  const PhoneTaskTruth& task = r.task;
  const PhoneTaskOptions o;
  double env_lo[2] = {1.0, 1.0}, env_hi[2] = {0.0, 0.0}, f_lo[2] = {99, 99}, f_hi[2] = {0, 0};
  for (Eigen::Index k = 0; k < r.sim.recording.size(); ++k) {
    if (task.held(k) == 0.0) continue;
    const int h = task.hand(k) == 1.0 ? 0 : 1;
    const TremorProfile& p = h == 0 ? o.right : o.left;
    const double f = task.tremor_frequency_hz(k), env = task.tremor_envelope_m(k);
    // f = f0 + drift·g with |g| ≤ 1 by construction: inside f0 ± drift exactly.
    ASSERT_GE(f, p.frequency_hz - p.frequency_drift_hz) << k;
    ASSERT_LE(f, p.frequency_hz + p.frequency_drift_hz) << k;
    // |d| ≤ w A: the ellipse's semi-major axis is the envelope (1e-15: rounding).
    ASSERT_LE(task.tremor_n.row(k).norm(), env + 1e-15) << k;
    f_lo[h] = std::min(f_lo[h], f);
    f_hi[h] = std::max(f_hi[h], f);
    if (!fully_faded_in(task, r.sim.recording.t_s(k))) continue;
    // Fully faded in: A ∈ [amplitude_min, amplitude_max] exactly.
    ASSERT_GE(env, 1e-3 * p.amplitude_min_mm - 1e-15) << k;
    ASSERT_LE(env, 1e-3 * p.amplitude_max_mm + 1e-15) << k;
    env_lo[h] = std::min(env_lo[h], env);
    env_hi[h] = std::max(env_hi[h], env);
  }
  for (int h = 0; h < 2; ++h) {
    const TremorProfile& p = h == 0 ? o.right : o.left;
    // The slow processes do move: over ~15 s of held time per hand the envelope covers more
    // than a quarter of [min, max] and the frequency more than a quarter of the ±drift band
    // (a constant A or f would fail).
    EXPECT_GT(env_hi[h] - env_lo[h], 0.25e-3 * (p.amplitude_max_mm - p.amplitude_min_mm)) << h;
    EXPECT_GT(f_hi[h] - f_lo[h], 0.5 * p.frequency_drift_hz) << h;
  }
  // Over each period the largest |d| reaches the envelope (cos Φ = ±1 somewhere in a period;
  // at 100 Hz a sample is within π·6.5/100 rad of that peak: cos 0.2 = 0.98, and the envelope
  // changes by < 1 % in 0.2 s, so ≥ 0.95 of it).
  const auto& t = r.sim.recording.t_s;
  int checked = 0;
  for (Eigen::Index k = 0; k + 20 < t.size(); k += 20) {
    if (!fully_faded_in(task, t(k)) || !fully_faded_in(task, t(k + 20))) continue;
    double peak = 0.0, env = 1.0;
    for (Eigen::Index j = k; j < k + 20; ++j) {  // 0.2 s ≥ one period (f ≥ 5 Hz)
      peak = std::max(peak, task.tremor_n.row(j).norm());
      env = std::min(env, task.tremor_envelope_m(j));
    }
    EXPECT_GE(peak, 0.95 * env) << t(k);
    ++checked;
  }
  EXPECT_GT(checked, 100);
  // Not a single line: over the right hand's cycles the tremor's covariance has three
  // substantial axes (smallest eigenvalue > 5 % of the largest; a fixed direction gives ~0).
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (Eigen::Index k = 0; k < t.size(); ++k) {
    if (task.hand(k) == 1.0) cov += task.tremor_n.row(k).transpose() * task.tremor_n.row(k);
  }
  const Eigen::Vector3d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvalues();
  EXPECT_GT(ev(0), 0.05 * ev(2)) << ev.transpose();
}

TEST(PhoneTask, ProjectedAmplitudeFollowsThePlaneConvention) {
  const PhoneTaskRecording& r = default_ideal();
  const PhoneTaskTruth& task = r.task;
  Vector3d n = Vector3d::UnitZ();  // tremor_signal.hpp: e_z before the first normal
  int perpendicular = 0, kept = 0;
  for (Eigen::Index k = 0; k < r.sim.recording.size(); ++k) {
    const Vector3d d = task.tremor_n.row(k).transpose();
    const Vector3d v = task.voluntary_velocity_n.row(k).transpose();
    const double proj = task.projected_amplitude_m(k);
    ASSERT_LE(proj, d.norm() * (1.0 + 1e-12) + 1e-18) << k;
    if (task.held(k) == 0.0) continue;
    if (v.norm() >= 1e-3) {
      n = v.normalized();
    } else {
      ++kept;  // the previous normal below 1 mm/s of the true velocity
    }
    // Pythagoras with the normal of the convention: |d|² = proj² + (d·n)² (1e-12 relative).
    ASSERT_NEAR(proj * proj + d.dot(n) * d.dot(n), d.squaredNorm(), 1e-12 * d.squaredNorm() + 1e-24)
        << k;
    if (d.norm() > 1e-4 && std::abs(d.dot(n)) < 1e-3 * d.norm()) {
      // Tremor ⟂ velocity: the projection keeps it all (1 − √(1 − 1e-6) ≈ 5e-7).
      EXPECT_NEAR(proj, d.norm(), 1e-6 * d.norm());
      ++perpendicular;
    }
  }
  EXPECT_GT(perpendicular, 0);  // the drifting directions cross the plane
  EXPECT_GT(kept, 0);           // lift-off, the ear and put-down are slower than 1 mm/s
}

TEST(PhoneTask, SameSeedSameTaskOtherSeedOtherTask) {
  PhoneTaskOptions o;
  o.cycles_per_hand = 1;
  SimulationOptions s;  // mems, noise seed 1
  const PhoneTaskRecording a = simulate_phone_task(o, s);
  const PhoneTaskRecording b = simulate_phone_task(o, s);
  EXPECT_TRUE(a.sim.recording.imu().acc == b.sim.recording.imu().acc);
  EXPECT_TRUE(a.task.tremor_n == b.task.tremor_n);
  EXPECT_EQ(a.task.cycles.back().end_s, b.task.cycles.back().end_s);
  o.seed = 2;
  const PhoneTaskRecording c = simulate_phone_task(o, s);
  EXPECT_NE(a.task.cycles.back().end_s, c.task.cycles.back().end_s);
  // The sensor noise has its own seed: the task stays, the measurements change.
  o.seed = 1;
  s.seed = 5;
  const PhoneTaskRecording d = simulate_phone_task(o, s);
  EXPECT_TRUE(a.task.tremor_n == d.task.tremor_n);
  EXPECT_FALSE(a.sim.recording.imu().acc == d.sim.recording.imu().acc);
}

TEST(PhoneTask, InvalidOptionsGiveClearErrors) {
  auto run = [](PhoneTaskOptions o) { (void)simulate_phone_task(o, ideal()); };
  PhoneTaskOptions o;
  o.cycles_per_hand = 0;
  test::expect_config_error([&] { run(o); }, {"cycles_per_hand"});
  o = {};
  o.hand_order.clear();
  test::expect_config_error([&] { run(o); }, {"hand_order"});
  o = {};
  o.right.amplitude_min_mm = 0.0;
  test::expect_config_error([&] { run(o); }, {"right", "amplitude_min_mm"});
  o = {};
  o.left.amplitude_max_mm = 0.5;  // below min (1.5)
  test::expect_config_error([&] { run(o); }, {"left", "amplitude_max_mm"});
  o = {};
  o.left.amplitude_max_mm = 11.0;
  test::expect_config_error([&] { run(o); }, {"amplitude_max_mm"});
  o = {};
  o.right.frequency_hz = 2.0;
  test::expect_config_error([&] { run(o); }, {"frequency_hz"});
  o = {};
  o.right.frequency_hz = 11.8;  // + 0.5 drift leaves the band
  test::expect_config_error([&] { run(o); }, {"frequency_drift_hz"});
  o = {};
  o.right.rotation_deg = -1.0;
  test::expect_config_error([&] { run(o); }, {"rotation_deg"});
  o = {};
  o.cycle_min_s = 1.0;
  test::expect_config_error([&] { run(o); }, {"cycle_min_s"});
  o = {};
  o.cycle_max_s = 2.5;
  test::expect_config_error([&] { run(o); }, {"cycle_max_s"});
  o = {};
  o.rest_s = 1.0;
  test::expect_config_error([&] { run(o); }, {"rest_s"});
  o = {};
  o.duration_s = 10.0;  // shorter than the task (~50 s)
  test::expect_config_error([&] { run(o); }, {"duration_s", "shorter"});
  o = {};
  o.right.frequency_drift_hz = std::nan("");
  test::expect_config_error([&] { run(o); }, {"frequency_drift_hz"});
}

TEST(PhoneTask, AnalyticDerivativesMatchCentralDifferences) {
  std::vector<TimeInterval> cycles;
  const Trajectory traj = phone_task_trajectory({}, NavFrame::kEnu, &cycles);
  ASSERT_EQ(cycles.size(), 6U);
  // Central differences with h = 1e-5 s: truncation h²/6 · |p'''| ≈ 1.7e-11 · (2π·6.5)³ · 5 mm
  // ≈ 6e-9 m/s for v and ≈ 3e-7 m/s² for a (one more factor 2π·6.5); rounding eps·|p|/h ≈ 1e-11.
  // A missing product-rule term (e.g. 2 ẇ ḋ) is ~1e-2 m/s² and fails.
  constexpr double h = 1e-5;
  double worst_v = 0.0, worst_a = 0.0, worst_w = 0.0;
  for (double t = 0.0; t < traj.duration_s; t += 0.0137) {
    const PoseState s = traj.state(t), sp = traj.state(t + h), sm = traj.state(t - h);
    worst_v = std::max(worst_v, ((sp.p_n - sm.p_n) / (2 * h) - s.v_n).norm());
    worst_a = std::max(worst_a, ((sp.v_n - sm.v_n) / (2 * h) - s.a_n).norm());
    // ω_s from the relative rotations q(t)* q(t ± h): (ρ(h) − ρ(−h)) / 2h.
    const Quaterniond qc = conjugate(s.q_ns);
    const Vector3d w =
        (rotvec_from_quat(quat_mul(qc, sp.q_ns)) - rotvec_from_quat(quat_mul(qc, sm.q_ns))) /
        (2 * h);
    worst_w = std::max(worst_w, (w - s.omega_s).norm());
  }
  EXPECT_LT(worst_v, 1e-7);
  EXPECT_LT(worst_a, 1e-5);
  EXPECT_LT(worst_w, 1e-6);  // rounding of log_q: eps/h ≈ 1e-11; truncation ~1e-8
}

TEST(PhoneTask, IdealSpecificForceIntegratesBackToThePosition) {
  // Strapdown with the true orientation: a_n = R(q) f_s − g_up, then trapezoidal integration
  // from rest at the table. At 1 kHz the trapezoid's error on the 4–8 Hz tremor is
  // (ωT)²/12 ≈ 2.5e-4 of its ~5 mm amplitude (~1 µm) and grows ~linearly with the phase error
  // over a cycle; a wrong frame or a missing acceleration term gives centimetres. 20 µm bound.
  PhoneTaskOptions o;
  o.cycles_per_hand = 1;
  const PhoneTaskRecording r = simulate_phone_task(o, ideal(1000.0));
  const GroundTruth& gt = r.sim.truth;
  const auto& t = r.sim.recording.t_s;
  Vector3d p = gt.position.row(0).transpose(), v = Vector3d::Zero();
  Vector3d a_prev = Vector3d::Zero();
  double worst = 0.0;
  for (Eigen::Index k = 0; k < t.size(); ++k) {
    const Vector3d a = rotation_matrix(row_quat(gt, k)) * gt.acc.row(k).transpose() - r.sim.g_up_n;
    if (k > 0) {
      const double dt = t(k) - t(k - 1);
      const Vector3d v_new = v + 0.5 * dt * (a_prev + a);
      p += 0.5 * dt * (v + v_new);
      v = v_new;
    }
    a_prev = a;
    worst = std::max(worst, (p - gt.position.row(k).transpose()).norm());
  }
  EXPECT_LT(worst, 2e-5);
  // And the true gyro integrates to the true orientation (q ← q ⊙ exp_q(T/2 ω̄), second order).
  Quaterniond q = row_quat(gt, 0);
  double worst_angle = 0.0;
  for (Eigen::Index k = 1; k < t.size(); ++k) {
    const Vector3d w = 0.5 * (gt.gyr.row(k - 1) + gt.gyr.row(k)).transpose();
    q = normalize(quat_mul(q, exp_q<double>(0.5 * (t(k) - t(k - 1)) * w)));
    worst_angle = std::max(worst_angle, angle_between(q, row_quat(gt, k)));
  }
  EXPECT_LT(worst_angle, 1e-4);  // [rad]; a frame mix-up of a 90° turn gives ~1 rad
}

TEST(PhoneTask, VoluntaryMovementIsSlowAndRealistic) {
  const PhoneTaskRecording& r = default_ideal();
  const PhoneTaskTruth& task = r.task;
  const auto& t = r.sim.recording.t_s;
  // Spectrum of the voluntary velocity (DFT of the whole task, 0.02 Hz bins): sin⁴(πτ) has
  // only 1/T and 2/T (≤ 0.67 Hz) and the bow adds up to 4/T (1.3 Hz) at a few % of it; above
  // 2 Hz lies < 1e-4 of the energy (a 1 s minimum-jerk lift would put ~1e-2 there).
  const Eigen::Index n = t.size();
  double total = 0.0, above = 0.0;
  for (Eigen::Index f = 1; f < n / 2; f += 1) {
    const double hz = static_cast<double>(f) * 100.0 / static_cast<double>(n);
    if (hz > 10.0) break;  // nothing up there either; the sum below 10 Hz is enough
    for (int c = 0; c < 3; ++c) {
      std::complex<double> s = 0.0;
      for (Eigen::Index k = 0; k < n; ++k) {
        s += task.voluntary_velocity_n(k, c) *
             std::polar(1.0, -2.0 * kPi * static_cast<double>(f * k) / static_cast<double>(n));
      }
      total += std::norm(s);
      if (hz > 2.0) above += std::norm(s);
    }
  }
  EXPECT_LT(above, 1e-4 * total) << above / total;
  // At the middle of each cycle the phone is at the ear: 0.3–0.5 m from the table and turned
  // by 60–100° (roll 60–80°, pitch 25–45°, yaw ±15° combine to 63–96°, plus ≤ 1.5° of tremor).
  const Quaterniond q0 = row_quat(r.sim.truth, 0);
  for (const TimeInterval& c : task.cycles) {
    const auto k = static_cast<Eigen::Index>(std::lround(0.5 * (c.start_s + c.end_s) * 100.0));
    const double dist = (r.sim.truth.position.row(k) - r.sim.truth.position.row(0)).norm();
    EXPECT_GT(dist, 0.3);
    EXPECT_LT(dist, 0.5);
    const double angle = angle_between(row_quat(r.sim.truth, k), q0);
    EXPECT_GT(angle, 60 * kDeg);
    EXPECT_LT(angle, 100 * kDeg);
  }
}

TEST(PhoneTask, LeftHandMirrorsTheSideways) {
  // The ear is to the hand's side: right of the person for the right hand (+x of the task's
  // `right` direction), mirrored for the left. Compare the sign of the sideways offset at the
  // ear, measured along the first right-hand cycle's sideways direction.
  const PhoneTaskRecording& r = default_ideal();
  const GroundTruth& gt = r.sim.truth;
  auto ear = [&](const TimeInterval& c) -> Vector3d {
    const auto k = static_cast<Eigen::Index>(std::lround(0.5 * (c.start_s + c.end_s) * 100.0));
    Vector3d e = (gt.position.row(k) - gt.position.row(0)).transpose();
    e.z() = 0.0;  // horizontal part (ENU)
    return e;
  };
  const Vector3d r0 = ear(r.task.cycles[0]), l0 = ear(r.task.cycles[3]);
  // Both go towards the person (same forward part) but to opposite sides: the horizontal
  // offsets make an angle > 30° (0.10–0.16 m sideways against 0.10–0.18 m forward).
  EXPECT_LT(r0.normalized().dot(l0.normalized()), std::cos(30 * kDeg));
  // With forward f and right r = f × up: right ear −a f + b r, left ear −c f − d r (a..d > 0);
  // their cross product is −(ad + bc) up whatever the heading, so it points down.
  EXPECT_LT(r0.cross(l0).dot(Vector3d::UnitZ()), 0.0);
}

TEST(PhoneTask, ScenarioWritesTheTaskTruthColumns) {
  ScenarioOptions so;
  so.ideal_sensor = true;
  const SimulatedRecording s = simulate_scenario("phone-to-ear", so);
  EXPECT_GT(s.recording.duration_s(), 40.0);  // 7·4 s rest + 6 cycles of 3–6 s
  const std::vector<ExtraColumn> cols = truth_columns(s);
  auto has = [&](const std::string& name) {
    return std::any_of(cols.begin(), cols.end(),
                       [&](const ExtraColumn& c) { return c.name == name; });
  };
  for (const char* name :
       {"true_qw", "true_tremor_x_m", "true_tremor_z_m", "true_tremor_amplitude_m",
        "true_tremor_frequency_hz", "held", "cycle", "hand"}) {
    EXPECT_TRUE(has(name)) << name;
  }
  // Written and read back: the task columns return as extra columns.
  Recording rec = s.recording;
  for (auto& c : truth_columns(s)) rec.extra.push_back(std::move(c));
  const auto path = std::filesystem::temp_directory_path() / "mova_phone_task_test.csv";
  io::write_recording_csv(path, rec);
  const Recording back = io::read_csv(path);
  std::filesystem::remove(path);
  const ExtraColumn* cycle = back.find_extra("cycle");
  ASSERT_NE(cycle, nullptr);
  EXPECT_EQ(cycle->values.maxCoeff(), 6.0);
  const ExtraColumn* amp = back.find_extra("true_tremor_amplitude_m");
  ASSERT_NE(amp, nullptr);
  EXPECT_GT(amp->values.maxCoeff(), 1e-3);
  // A longer duration extends the final rest; a shorter one is refused.
  so.duration_s = 120.0;
  EXPECT_NEAR(simulate_scenario("phone-to-ear", so).recording.duration_s(), 120.0, 1e-9);
  so.duration_s = 5.0;
  test::expect_config_error([&] { (void)simulate_scenario("phone-to-ear", so); }, {"duration_s"});
}

}  // namespace
}  // namespace mova::sim
