// Paper II's joint-centre estimators on data generated from (6.1)–(6.2): exact recovery without
// noise, the kinematic matrix against cross products, and bad input.

#include "mova/joint/joint_centre.hpp"

#include <gtest/gtest.h>

#include <random>

#include "mova/core/error.hpp"
#include "mova/core/rotation.hpp"
#include "mova/sim/simulator.hpp"
#include "mova/sim/two_link.hpp"

namespace mova::joint {
namespace {

const Eigen::Vector3d kR1(0.334, 0.0, 0.028), kR2(-0.325, 0.0, 0.028);  // thesis (6.24)–(6.25)

// Ideal excitation (thesis 6.5.2) without noise; `planar` keeps every rotation about z.
JointData simulate(int n, std::uint64_t seed, bool planar = false) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n01;
  auto vec = [&](double s) {
    return Eigen::Vector3d(planar ? 0.0 : s * n01(rng), planar ? 0.0 : s * n01(rng), s * n01(rng));
  };
  JointData d;
  for (Samples3* s : {&d.acc1, &d.gyr1, &d.gyr_dot1, &d.acc2, &d.gyr2, &d.gyr_dot2})
    s->resize(n, 3);
  d.q1.resize(n, 4);
  d.q2.resize(n, 4);
  const Eigen::Vector3d g(0.0, 0.0, 9.82);
  for (int k = 0; k < n; ++k) {
    for (int i = 0; i < 2; ++i) {
      const Eigen::Vector3d w = vec(10.0), wd = vec(10.0);
      const Eigen::Quaterniond q =
          Eigen::Quaterniond(n01(rng), n01(rng), n01(rng), n01(rng)).normalized();
      const Eigen::Vector3d r = i == 0 ? kR1 : kR2;
      (i == 0 ? d.acc1 : d.acc2).row(k) =
          (q.toRotationMatrix().transpose() * g + w.cross(w.cross(r)) + wd.cross(r)).transpose();
      (i == 0 ? d.gyr1 : d.gyr2).row(k) = w.transpose();
      (i == 0 ? d.gyr_dot1 : d.gyr_dot2).row(k) = wd.transpose();
      (i == 0 ? d.q1 : d.q2).row(k) = to_wxyz(q).transpose();
    }
  }
  return d;
}

TEST(JointCentre, KinematicMatrixIsTheRigidBodyAcceleration) {
  const Eigen::Vector3d w(1.2, -0.4, 2.5), wd(-3.0, 0.7, 0.2), r(0.1, -0.3, 0.25);
  EXPECT_LT((kinematic_matrix(w, wd) * r - (w.cross(w.cross(r)) + wd.cross(r))).norm(), 1e-14);
}

TEST(JointCentre, CentralDifferenceIsExactForAQuadraticRate) {
  const Eigen::Index n = 50;
  const Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(n, 0.0, 0.49);
  Samples3 w(n, 3);
  for (Eigen::Index k = 0; k < n; ++k) w.row(k) << 2 * t(k) * t(k), -t(k), 3.0;
  const Samples3 wd = angular_acceleration(t, w);
  for (Eigen::Index k = 1; k + 1 < n; ++k) {
    EXPECT_NEAR(wd(k, 0), 4 * t(k), 1e-9);
    EXPECT_NEAR(wd(k, 1), -1.0, 1e-9);
    EXPECT_NEAR(wd(k, 2), 0.0, 1e-12);
  }
}

TEST(JointCentre, EveryMethodRecoversTheJointWithoutNoise) {
  const JointData d = simulate(300, 3);
  for (const JointMethod m : {JointMethod::kLeastSquares, JointMethod::kSumOfSquares,
                              JointMethod::kIrls, JointMethod::kSumOfAbsolute}) {
    JointOptions o;
    o.method = m;
    const JointResult r = estimate_joint_centre(d, o);
    const double tol = m == JointMethod::kSumOfAbsolute ? 1e-5 : 1e-9;
    EXPECT_LT((r.r1 - kR1).norm(), tol) << to_string(m);
    EXPECT_LT((r.r2 - kR2).norm(), tol) << to_string(m);
    EXPECT_TRUE(r.converged) << to_string(m);
    EXPECT_TRUE(r.well_conditioned) << to_string(m);
    EXPECT_GT(r.excitation, 1.0) << to_string(m);
    EXPECT_EQ(r.joint_in_sensor1(), -r.r1);
    if (m != JointMethod::kLeastSquares) {
      EXPECT_EQ(r.start_costs.size(), 5u);
    }
  }
}

TEST(JointCentre, RotationInOnePlaneIsReportedIllConditioned) {
  const JointData d = simulate(300, 4, true);
  JointOptions o;
  const JointResult r = estimate_joint_centre(d, o);  // SS
  EXPECT_FALSE(r.well_conditioned);
  EXPECT_GT(r.condition, 1e6);
  o.method = JointMethod::kLeastSquares;
  EXPECT_FALSE(estimate_joint_centre(d, o).well_conditioned);
}

// Bad data (the measurements) is an InputError, bad settings (the options) a ConfigError
// (include/mova/core/error.hpp).
TEST(JointCentre, BadDataIsAnInputErrorAndBadOptionsAConfigError) {
  JointData d = simulate(20, 5);
  JointOptions o;
  o.method = JointMethod::kLeastSquares;
  JointData no_q = d;
  no_q.q1.resize(0, 4);
  no_q.q2.resize(0, 4);
  EXPECT_THROW((void)estimate_joint_centre(no_q, o), InputError);
  JointData short_gyr = d;
  short_gyr.gyr2.conservativeResize(10, 3);
  EXPECT_THROW((void)estimate_joint_centre(short_gyr, {}), InputError);
  d.acc1(3, 1) = std::nan("");
  try {
    (void)estimate_joint_centre(d, {});
    ADD_FAILURE() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().sample, 3);  // the sample and column of the NaN
    EXPECT_EQ(e.where().column, 2);
    EXPECT_NE(std::string(e.what()).find("JointData::acc1"), std::string::npos) << e.what();
  }
  JointOptions bad;
  bad.starts = 0;
  EXPECT_THROW(bad.validate(), ConfigError);
  try {
    bad.validate();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("JointOptions::starts must be >= 1 (got 0). Fix:"),
              std::string::npos)
        << e.what();
  }
}

// Degenerate data: one sample has no angular acceleration and no joint centre.
TEST(JointCentre, DegenerateDataIsAnInputError) {
  const JointData one = simulate(1, 7);
  EXPECT_THROW((void)estimate_joint_centre(one, {}), InputError);
  const Eigen::VectorXd t = Eigen::VectorXd::Zero(1);
  EXPECT_THROW((void)angular_acceleration(t, Samples3::Zero(1, 3)), InputError);
  EXPECT_THROW(
      (void)angular_acceleration(Eigen::VectorXd::LinSpaced(5, 0.0, 0.04), Samples3::Zero(4, 3)),
      InputError);
}

// --- on the two-link simulator (MEMS sensors: noise, biases, 1 % gyroscope gain errors) ------

namespace sim_cases {

struct Case {
  double rate_hz;
  double max_frequency_hz;
};

sim::TwoLinkRecording two_link(double rate_hz, double max_frequency_hz, sim::TwoLinkMotion motion,
                               double sta = 0.0, std::uint64_t seed = 7) {
  sim::TwoLinkOptions link;
  link.motion = motion;
  link.max_frequency_hz = max_frequency_hz;
  link.sta_std_m_per_rad = sta;
  link.seed = seed;
  sim::SimulationOptions so;
  so.rate_hz = rate_hz;
  so.seed = seed;
  return sim::simulate_two_link(link, so);
}

}  // namespace sim_cases

TEST(JointCentreSimulated, RecoversTheJointAt100And40Hz) {
  for (const auto& [rate, fmax] :
       {std::pair{100.0, 1.5}, std::pair{40.0, 1.5}, std::pair{100.0, 2.5}, std::pair{40.0, 2.0}}) {
    const auto two = sim_cases::two_link(rate, fmax, sim::TwoLinkMotion::kRandom);
    double max_rate = 0.0;
    for (const auto& imu : two.recording.imus)
      max_rate = std::max(max_rate, imu.gyr.rowwise().norm().maxCoeff());
    const JointData d = joint_data(two.recording);
    for (const JointMethod m : {JointMethod::kSumOfSquares, JointMethod::kIrls}) {
      JointOptions o;
      o.method = m;
      const JointResult r = estimate_joint_centre(d, o);
      SCOPED_TRACE(to_string(m) + " at " + std::to_string(rate) + " Hz, max |w| " +
                   std::to_string(max_rate) + " rad/s");
      EXPECT_TRUE(r.well_conditioned);
      // The simulator's MEMS gyroscope gains are off by up to 1 %, which moves r by about 1 % of
      // its 0.33 m (measured 2.7-4.9 mm at 100 Hz); at 40 Hz the central difference (6.8) adds
      // to it at 16 rad/s (measured 5.7 mm). A wrong sign, axis or factor fails by far.
      const double tol = rate < 50.0 ? 0.008 : 0.006;
      EXPECT_LT((r.r1 - two.r1_m).norm(), tol);
      EXPECT_LT((r.r2 - two.r2_m).norm(), tol);
      EXPECT_LT(r.worst_std_m, 0.001);
    }
  }
}

TEST(JointCentreSimulated, OnePlaneSwingIsRefusedAsUndetermined) {
  const auto two = sim_cases::two_link(100.0, 1.5, sim::TwoLinkMotion::kSwingPlane);
  const JointResult r = estimate_joint_centre(joint_data(two.recording), {});
  EXPECT_FALSE(r.well_conditioned);
  EXPECT_GT(r.worst_std_m, 0.005);
}

TEST(JointCentreSimulated, CostSurfaceShowsTheFlatValleyOfOneSensorTurning) {
  // Thesis 6.5.5, Fig. 6.5: when mostly sensor 2 turns, the cost is nearly flat along r_1.
  const auto circles = sim_cases::two_link(100.0, 1.5, sim::TwoLinkMotion::kCircles);
  JointVector truth;
  truth << circles.r1_m, circles.r2_m;
  const CostSurface flat = cost_surface(joint_data(circles.recording), truth, 0.04, 21);
  EXPECT_LT(flat.ss_curvature_ratio, 0.02);  // measured 0.004
  const auto random = sim_cases::two_link(100.0, 1.5, sim::TwoLinkMotion::kRandom);
  truth << random.r1_m, random.r2_m;
  const CostSurface bowl = cost_surface(joint_data(random.recording), truth, 0.04, 21);
  EXPECT_EQ(bowl.ss_minima, 1);
  EXPECT_EQ(bowl.sa_minima, 1);
  EXPECT_GT(bowl.ss_curvature_ratio, 0.05);  // measured 0.1
  EXPECT_THROW((void)cost_surface(joint_data(random.recording), truth, 0.04, 20), ConfigError);
}

TEST(JointCentre, MergeSensorsInterpolatesTheSecondOntoTheFirst) {
  Recording a, b;
  a.t_s = Eigen::VectorXd::LinSpaced(301, 0.0, 3.0);  // 100 Hz
  b.t_s = Eigen::VectorXd::LinSpaced(121, 0.5, 3.5);  // 40 Hz, later start
  a.imus.resize(1);
  b.imus.resize(1);
  a.imu().acc = Samples3::Ones(301, 3);
  a.imu().gyr = Samples3::Zero(301, 3);
  b.imu().acc.resize(121, 3);
  b.imu().gyr.resize(121, 3);
  for (Eigen::Index k = 0; k < 121; ++k) {
    b.imu().acc.row(k).setConstant(2.0 * b.t_s(k));  // linear: interpolation is exact
    b.imu().gyr.row(k).setConstant(-b.t_s(k));
  }
  const Recording m = merge_sensors(a, b);
  ASSERT_EQ(m.imus.size(), 2u);
  EXPECT_NEAR(m.t_s(0), 0.5, 1e-12);
  EXPECT_NEAR(m.t_s(m.size() - 1), 3.0, 1e-12);
  for (Eigen::Index k = 0; k < m.size(); ++k) {
    EXPECT_NEAR(m.imus[1].acc(k, 0), 2.0 * m.t_s(k), 1e-12);
    EXPECT_NEAR(m.imus[1].gyr(k, 2), -m.t_s(k), 1e-12);
  }
  b.t_s.array() += 10.0;  // no overlap
  EXPECT_THROW((void)merge_sensors(a, b), InputError);
}

}  // namespace
}  // namespace mova::joint
