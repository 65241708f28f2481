// Paper II's two links on a spherical joint in the simulator: the rigid-body relations the
// joint-centre estimators rely on (thesis (6.1)–(6.5), (6.15)), the planar and conical motions,
// the soft-tissue artefact (6.29), validation, determinism and the "two-link" scenario.

#include "mova/sim/two_link.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "mova/core/error.hpp"
#include "mova/core/rotation.hpp"
#include "mova/io/reader.hpp"
#include "mova/io/writer.hpp"
#include "mova/sim/scenarios.hpp"

namespace mova::sim {
namespace {

using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;

SimulationOptions ideal(double rate_hz) {
  SimulationOptions o;
  o.sensor = SensorModel::ideal();
  o.rate_hz = rate_hz;
  return o;
}

TwoLinkOptions short_link(TwoLinkMotion motion, double duration_s = 20.0) {
  TwoLinkOptions o;
  o.motion = motion;
  o.duration_s = duration_s;
  return o;
}

Matrix3d rot(const GroundTruth& gt, Eigen::Index k) {
  return rotation_matrix(from_wxyz<double>(gt.q_ns.row(k).transpose()));
}

/// ω̇ at an interior sample by the central difference of the true gyroscope, thesis (6.8).
Vector3d wdot(const GroundTruth& gt, Eigen::Index k, double dt) {
  return (gt.gyr.row(k + 1) - gt.gyr.row(k - 1)).transpose() / (2.0 * dt);
}

/// K(ω, ω̇) r = ω × (ω × r) + ω̇ × r, thesis (6.5).
Vector3d k_times(const Vector3d& w, const Vector3d& dw, const Vector3d& r) {
  return w.cross(w.cross(r)) + dw.cross(r);
}

struct Residuals {
  double norm_diff = 0.0;  // max | |a1 − K1 r1| − |a2 − K2 r2| |
  double nav_diff = 0.0;   // max |R1 (a1 − K1 r1) − R2 (a2 − K2 r2)|
  double max_k = 0.0;      // max |K1 r1|: the size of the term the relation removes
};

Residuals rigid_body_residuals(const TwoLinkRecording& rec, double rate_hz, double from_s) {
  Residuals out;
  const double dt = 1.0 / rate_hz;
  const ImuSamples& s1 = rec.recording.imus[0];
  const ImuSamples& s2 = rec.recording.imus[1];
  for (Eigen::Index k = 1; k + 1 < rec.recording.size(); ++k) {
    if (rec.recording.t_s(k) < from_s) continue;
    const Vector3d k1 = k_times(s1.gyr.row(k).transpose(), wdot(rec.truth1, k, dt), rec.r1_m);
    const Vector3d k2 = k_times(s2.gyr.row(k).transpose(), wdot(rec.truth2, k, dt), rec.r2_m);
    const Vector3d a0_1 = s1.acc.row(k).transpose() - k1;
    const Vector3d a0_2 = s2.acc.row(k).transpose() - k2;
    out.norm_diff = std::max(out.norm_diff, std::abs(a0_1.norm() - a0_2.norm()));
    out.nav_diff =
        std::max(out.nav_diff, (rot(rec.truth1, k) * a0_1 - rot(rec.truth2, k) * a0_2).norm());
    out.max_k = std::max(out.max_k, k1.norm());
  }
  return out;
}

// The default random motion, ideal sensors, 1 kHz. The relation is exact for the true ω̇
// (thesis (6.2)); the residual is the error of the central difference, (h²/6) ω⃛ × r: with
// the sinusoids of this 1.5 Hz motion and |r| = 0.33 m it is ~1e-4 m/s² at h = 1 ms (measured
// 0.95e-4 for the norms, 1.5e-4 in the nav frame) and 100× more at 100 Hz (next test), hence
// the tolerance 1e-3. A wrong sign of r, a swapped composition q1 ⊙ q_rel or a missing ω̇ term
// leaves errors of the order of |K r|, which peaks at 4.5 m/s² here (checked > 3 so that the
// test is not vacuous).
TEST(TwoLinkSim, RigidBodyRelationHoldsSampleBySample) {
  constexpr double kRate = 1000.0;
  const TwoLinkRecording rec = simulate_two_link(short_link(TwoLinkMotion::kRandom), ideal(kRate));
  ASSERT_EQ(rec.recording.imus.size(), 2u);
  const Residuals r = rigid_body_residuals(rec, kRate, 0.0);
  EXPECT_GT(r.max_k, 3.0);
  EXPECT_LT(r.norm_diff, 1e-3);  // |a1 − K1 r1| = |a2 − K2 r2|, thesis (6.15)
  EXPECT_LT(r.nav_diff, 1e-3);  // R1 (a1 − K1 r1) = R2 (a2 − K2 r2): the joint's specific force
}

// At the 100 Hz of the thesis' recordings the same relation holds to the central-difference
// error (h²/6) ω⃛ × r, now 100× larger (h = 10 ms). Measured with the default amplitude 1 rad
// at 1.5 Hz: random 1.5e-2, swing 0.13 (one sinusoid of the full amplitude per link: |ω| up to
// ~19 rad/s, |K r| up to 30 m/s²), circles 0.046 m/s². The tolerances are ~2.5× those: still
// well below the |K r| (1.5–30 m/s²) that a kinematic error would leave.
TEST(TwoLinkSim, RigidBodyRelationAt100Hz) {
  constexpr double kRate = 100.0;
  struct Case {
    TwoLinkMotion motion;
    double tolerance;  // [m/s²]
  };
  for (const Case& c : {Case{TwoLinkMotion::kRandom, 4e-2}, Case{TwoLinkMotion::kSwingPlane, 0.3},
                        Case{TwoLinkMotion::kCircles, 0.12}}) {
    const TwoLinkRecording rec = simulate_two_link(short_link(c.motion), ideal(kRate));
    const Residuals r = rigid_body_residuals(rec, kRate, 0.0);
    const int m = static_cast<int>(c.motion);
    EXPECT_GT(r.max_k, 1.0) << m;
    EXPECT_LT(r.norm_diff, c.tolerance) << m;
    EXPECT_LT(r.nav_diff, c.tolerance) << m;
  }
}

// The joint centre computed from either sensor's true pose is the same point:
// p1 − R1 r1 = p2 − R2 r2 (docs/joint.md: r_i points from the joint to sensor i). Exact to
// rounding (~1e-15 m); a sign error in r_i would give ~0.6 m.
TEST(TwoLinkSim, BothSensorsAgreeOnTheJointCentre) {
  const TwoLinkRecording rec = simulate_two_link(short_link(TwoLinkMotion::kCircles), ideal(100));
  double worst = 0.0;
  for (Eigen::Index k = 0; k < rec.recording.size(); ++k) {
    const Vector3d j1 = rec.truth1.position.row(k).transpose() - rot(rec.truth1, k) * rec.r1_m;
    const Vector3d j2 = rec.truth2.position.row(k).transpose() - rot(rec.truth2, k) * rec.r2_m;
    worst = std::max(worst, (j1 - j2).norm());
  }
  EXPECT_LT(worst, 1e-12);
}

// During the initial rest both links stand still: the ideal gyroscopes read 0 and the
// accelerometers |g| (3.6); after the fade-in both gyroscopes move (> 1 rad/s, the
// thesis' selection threshold 6.5.3, is reached).
TEST(TwoLinkSim, RestThenMotion) {
  TwoLinkOptions o = short_link(TwoLinkMotion::kRandom);
  const SimulationOptions sim = ideal(100);
  const TwoLinkRecording rec = simulate_two_link(o, sim);
  for (int i = 0; i < 2; ++i) {
    const ImuSamples& imu = rec.recording.imus[static_cast<std::size_t>(i)];
    double rest_gyr = 0.0, rest_acc = 0.0, moving_gyr = 0.0;
    for (Eigen::Index k = 0; k < rec.recording.size(); ++k) {
      const double t = rec.recording.t_s(k);
      if (t < o.initial_rest_s - 0.01) {
        rest_gyr = std::max(rest_gyr, imu.gyr.row(k).norm());
        rest_acc = std::max(rest_acc, std::abs(imu.acc.row(k).norm() - sim.gravity_m_s2));
      } else {
        moving_gyr = std::max(moving_gyr, imu.gyr.row(k).norm());
      }
    }
    EXPECT_LT(rest_gyr, 1e-9) << i;  // numerical differentiation of a constant: rounding only
    EXPECT_LT(rest_acc, 1e-6) << i;  // a five-point second difference of a constant position
    EXPECT_GT(moving_gyr, 1.2) << i;
  }
}

// kSwingPlane: both links turn about the common sensor y axis only (thesis Table 6.3 S3), so
// both gyroscopes read x = z = 0 up to the rounding of from_pose_functions() (~1e-12 rad/s),
// while y swings by more than 1 rad/s.
TEST(TwoLinkSim, SwingPlaneKeepsGyroInPlane) {
  const TwoLinkRecording rec =
      simulate_two_link(short_link(TwoLinkMotion::kSwingPlane), ideal(100));
  for (std::size_t i = 0; i < 2; ++i) {
    const Samples3& g = rec.recording.imus[i].gyr;
    EXPECT_LT(g.col(0).cwiseAbs().maxCoeff(), 1e-9) << i;
    EXPECT_LT(g.col(2).cwiseAbs().maxCoeff(), 1e-9) << i;
    EXPECT_GT(g.col(1).cwiseAbs().maxCoeff(), 1.0) << i;
  }
}

// kCircles: once faded in (rest 5 s + fade 2 s), link 2's x axis stays at the cone's
// half-angle amplitude_rad from link 1's x axis (R1ᵀ R2 e_x · e_x = cos A) while it goes round
// it; its azimuth about link 1's x axis covers the full circle.
TEST(TwoLinkSim, CirclesMoveOnACone) {
  TwoLinkOptions o = short_link(TwoLinkMotion::kCircles);
  o.amplitude_rad = 0.6;
  const TwoLinkRecording rec = simulate_two_link(o, ideal(100));
  double worst = 0.0, min_az = 10.0, max_az = -10.0;
  for (Eigen::Index k = 0; k < rec.recording.size(); ++k) {
    if (rec.recording.t_s(k) < o.initial_rest_s + 2.0) continue;
    const Vector3d x2_in_1 =
        rot(rec.truth1, k).transpose() * rot(rec.truth2, k) * Vector3d::UnitX();
    worst = std::max(worst, std::abs(std::acos(std::clamp(x2_in_1.x(), -1.0, 1.0)) - 0.6));
    const double az = std::atan2(x2_in_1.z(), x2_in_1.y());
    min_az = std::min(min_az, az);
    max_az = std::max(max_az, az);
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_LT(min_az, -3.0);
  EXPECT_GT(max_az, 3.0);
}

// Soft-tissue artefact (thesis (6.29)): with the same seeds the accelerometers differ by exactly
// H_i ω̇_i (ω̇ by central differences of the true gyroscope, one-sided at the ends), up to
// rounding; the gyroscopes and the truth are unchanged. H scales with sta_std_m_per_rad (the
// draws are std · N(0, 1)), and its elements have roughly that std (18 draws).
TEST(TwoLinkSim, SoftTissueArtefactAddsHTimesWdot) {
  TwoLinkOptions o = short_link(TwoLinkMotion::kRandom, 10.0);
  const SimulationOptions sim = ideal(100);
  const TwoLinkRecording clean = simulate_two_link(o, sim);
  o.sta_std_m_per_rad = 18.0 / std::numbers::pi * 1e-3;
  const TwoLinkRecording sta = simulate_two_link(o, sim);
  EXPECT_TRUE(clean.H1.isZero(0.0));
  EXPECT_FALSE(sta.H1.isZero(1e-6));
  EXPECT_FALSE(sta.H1.isApprox(sta.H2));
  const double dt = 1.0 / sim.rate_hz;
  const Eigen::Index n = sta.recording.size();
  for (int i = 0; i < 2; ++i) {
    const GroundTruth& gt = i == 0 ? sta.truth1 : sta.truth2;
    const Matrix3d& h = i == 0 ? sta.H1 : sta.H2;
    const ImuSamples& a = sta.recording.imus[static_cast<std::size_t>(i)];
    const ImuSamples& b = clean.recording.imus[static_cast<std::size_t>(i)];
    double worst = 0.0;
    for (Eigen::Index k = 0; k < n; ++k) {
      Vector3d dw;
      if (k == 0) {
        dw = (gt.gyr.row(1) - gt.gyr.row(0)).transpose() / dt;
      } else if (k == n - 1) {
        dw = (gt.gyr.row(n - 1) - gt.gyr.row(n - 2)).transpose() / dt;
      } else {
        dw = wdot(gt, k, dt);
      }
      const Vector3d diff = (a.acc.row(k) - b.acc.row(k)).transpose();
      worst = std::max(worst, (diff - h * dw).norm());
    }
    EXPECT_LT(worst, 1e-12) << i;
    EXPECT_EQ(a.gyr, b.gyr) << i;
    EXPECT_TRUE((a.acc - b.acc).cwiseAbs().maxCoeff() > 1e-3) << i;  // the artefact is there
  }
  EXPECT_EQ(sta.truth1.acc, clean.truth1.acc);
  o.sta_std_m_per_rad *= 2.0;
  const TwoLinkRecording twice = simulate_two_link(o, sim);
  EXPECT_TRUE(twice.H1.isApprox(2.0 * sta.H1, 1e-15));
  Eigen::Matrix<double, 18, 1> all;
  all << Eigen::Map<const Eigen::VectorXd>(sta.H1.data(), 9),
      Eigen::Map<const Eigen::VectorXd>(sta.H2.data(), 9);
  const double rms = std::sqrt(all.squaredNorm() / 18.0);
  // the sample std of 18 N(0, s²) draws lies in [0.5 s, 1.5 s] with probability > 0.999
  EXPECT_GT(rms, 0.5 * o.sta_std_m_per_rad / 2.0);
  EXPECT_LT(rms, 1.5 * o.sta_std_m_per_rad / 2.0);
}

void expect_config_error(const TwoLinkOptions& o, const std::string& needle) {
  try {
    o.validate();
    ADD_FAILURE() << "no ConfigError for " << needle;
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(needle), std::string::npos) << what;
    EXPECT_NE(what.find("Fix:"), std::string::npos) << what;
  }
}

TEST(TwoLinkSim, ValidateNamesTheOption) {
  EXPECT_NO_THROW(TwoLinkOptions{}.validate());
  TwoLinkOptions o;
  o.r1_m.x() = std::nan("");
  expect_config_error(o, "r1_m");
  o = {};
  o.r2_m = Vector3d(10.0, 0.0, 0.0);
  expect_config_error(o, "r2_m");
  o = {};
  o.duration_s = o.initial_rest_s;
  expect_config_error(o, "duration_s");
  o = {};
  o.initial_rest_s = -1.0;
  expect_config_error(o, "initial_rest_s");
  o = {};
  o.amplitude_rad = 4.0;
  expect_config_error(o, "amplitude_rad");
  o = {};
  o.max_frequency_hz = 0.0;
  expect_config_error(o, "max_frequency_hz");
  o = {};
  o.sta_std_m_per_rad = -1e-3;
  expect_config_error(o, "sta_std_m_per_rad");
  o = {};
  o.motion = static_cast<TwoLinkMotion>(7);
  expect_config_error(o, "motion");
  // simulate_two_link validates too, and refuses dropouts (the IMUs share time stamps).
  o = {};
  o.amplitude_rad = -1.0;
  EXPECT_THROW((void)simulate_two_link(o, ideal(100)), ConfigError);
  SimulationOptions sim = ideal(100);
  sim.dropout_probability = 0.1;
  EXPECT_THROW((void)simulate_two_link(short_link(TwoLinkMotion::kRandom, 6.0), sim), ConfigError);
  sim = ideal(100);
  sim.dropouts.push_back({1.0, 2.0});
  try {
    (void)simulate_two_link(short_link(TwoLinkMotion::kRandom, 6.0), sim);
    ADD_FAILURE() << "no ConfigError for dropouts";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("dropout"), std::string::npos) << e.what();
  }
}

// Same seeds, same options: bit-identical recordings (simulator.hpp's determinism). Another
// TwoLinkOptions::seed changes the trajectory; sensor 2's noise (seed + 1) differs from
// sensor 1's.
TEST(TwoLinkSim, Deterministic) {
  SimulationOptions sim;  // MEMS sensor: noise and biases
  const TwoLinkOptions o = short_link(TwoLinkMotion::kRandom, 8.0);
  const TwoLinkRecording a = simulate_two_link(o, sim);
  const TwoLinkRecording b = simulate_two_link(o, sim);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(a.recording.imus[i].acc, b.recording.imus[i].acc);
    EXPECT_EQ(a.recording.imus[i].gyr, b.recording.imus[i].gyr);
    EXPECT_EQ(a.recording.imus[i].mag, b.recording.imus[i].mag);
  }
  EXPECT_EQ(a.recording.t_s, b.recording.t_s);
  EXPECT_EQ(a.truth2.q_ns, b.truth2.q_ns);
  // sensor noise: the measured minus the true rate differs between the two sensors
  const Samples3 e1 = a.recording.imus[0].gyr - a.truth1.gyr - a.truth1.gyr_bias;
  const Samples3 e2 = a.recording.imus[1].gyr - a.truth2.gyr - a.truth2.gyr_bias;
  EXPECT_GT((e1 - e2).cwiseAbs().maxCoeff(), 1e-4);
  TwoLinkOptions other = o;
  other.seed = 2;
  const TwoLinkRecording c = simulate_two_link(other, sim);
  EXPECT_GT((c.truth1.gyr - a.truth1.gyr).cwiseAbs().maxCoeff(), 0.1);
}

// The "two-link" scenario: two IMUs, sensor 1's truth, sensor 2's orientation and the true
// vectors as extra truth, and a CSV that reads back as two IMUs (acc1_…, gyr2_… columns).
TEST(TwoLinkSim, ScenarioWritesTwoImus) {
  ScenarioOptions so;
  so.duration_s = 8.0;
  SimulatedRecording sim = simulate_scenario("two-link", so);
  ASSERT_EQ(sim.recording.imus.size(), 2u);
  EXPECT_EQ(sim.truth.q_ns.rows(), sim.recording.size());
  const char* names[] = {"true2_qw",    "true2_qx",    "true2_qy",    "true2_qz",    "true_r1_x_m",
                         "true_r1_y_m", "true_r1_z_m", "true_r2_x_m", "true_r2_y_m", "true_r2_z_m"};
  ASSERT_EQ(sim.extra_truth.size(), 10u);
  for (std::size_t i = 0; i < 10; ++i) EXPECT_EQ(sim.extra_truth[i].name, names[i]);
  EXPECT_DOUBLE_EQ(sim.extra_truth[4].values(0), 0.334);   // thesis (6.24)
  EXPECT_DOUBLE_EQ(sim.extra_truth[7].values(0), -0.325);  // thesis (6.25)
  Recording rec = sim.recording;
  for (auto& c : truth_columns(sim)) rec.extra.push_back(std::move(c));
  const auto path = std::filesystem::temp_directory_path() / "mova_two_link_test.csv";
  io::write_recording_csv(path, rec);
  const Recording back = io::read_csv(path);
  std::filesystem::remove(path);
  ASSERT_EQ(back.imus.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_LT((back.imus[i].acc - rec.imus[i].acc).cwiseAbs().maxCoeff(), 1e-9) << i;
    EXPECT_LT((back.imus[i].gyr - rec.imus[i].gyr).cwiseAbs().maxCoeff(), 1e-9) << i;
    EXPECT_TRUE(back.imus[i].has_mag()) << i;
  }
  const ExtraColumn* q2 = back.find_extra("true2_qw");
  ASSERT_NE(q2, nullptr);
  EXPECT_LT((q2->values - sim.extra_truth[0].values).cwiseAbs().maxCoeff(), 1e-9);
}

}  // namespace
}  // namespace mova::sim
