// The pendulum models against what does not depend on their code: the anthropometric table
// worked by hand, energy conservation of the Lagrangian (2.12), and numerical differentiation.
#include <gtest/gtest.h>

#include <cmath>

#include "mova/biomech/pendulum.hpp"
#include "mova/core/error.hpp"

namespace mova::biomech {
namespace {

TEST(Pendulum, WinterSegmentsOfTheDefaultSubject) {
  // Winter (2009) Table 4.1 for 75 kg, 1.80 m, worked by hand (see the header's formulas).
  const DoublePendulumParameters p = winter_double_pendulum();
  EXPECT_NEAR(p.legs.mass_kg, 21.975, 1e-9);
  EXPECT_NEAR(p.legs.length_m, 0.8838, 1e-9);
  EXPECT_NEAR(p.legs.com_m, 0.55262, 1e-4);
  EXPECT_NEAR(p.legs.inertia_kg_m2, 1.3583, 1e-3);
  EXPECT_NEAR(p.trunk.mass_kg, 50.85, 1e-9);
  EXPECT_NEAR(p.trunk.length_m, 0.5184, 1e-9);
  EXPECT_NEAR(p.trunk.com_m, 0.32452, 1e-4);
  EXPECT_NEAR(p.trunk.inertia_kg_m2, 3.3619, 1e-3);
  EXPECT_THROW((void)winter_double_pendulum(-1.0, 1.8), ConfigError);
}

double energy(const DoublePendulum& m, const Eigen::Vector2d& phi, const Eigen::Vector2d& dphi) {
  const auto& p = m.parameters();
  const double g = p.gravity_m_s2;
  const double potential =
      p.legs.mass_kg * g * p.legs.com_m * std::cos(phi(0)) +
      p.trunk.mass_kg * g * (p.legs.length_m * std::cos(phi(0)) + p.trunk.com_m * std::cos(phi(1)));
  return 0.5 * dphi.dot(m.mass_matrix(phi) * dphi) + potential;
}

TEST(Pendulum, FreeMotionConservesTheLagrangiansEnergy) {
  // With T = 0 the EoM (2.16) must conserve the energy of (2.12); a wrong C or G breaks it.
  const DoublePendulum m(winter_double_pendulum());
  Eigen::Vector2d phi(0.3, -0.4), dphi(0.5, 1.5);
  const double e0 = energy(m, phi, dphi);
  const double h = 1e-4;
  for (int k = 0; k < 10000; ++k) {  // 1 s of RK4
    const auto f = [&](const Eigen::Vector2d& q, const Eigen::Vector2d& dq) {
      return m.acceleration(q, dq, Eigen::Vector2d::Zero());
    };
    const Eigen::Vector2d a1 = f(phi, dphi), v1 = dphi;
    const Eigen::Vector2d a2 = f(phi + 0.5 * h * v1, dphi + 0.5 * h * a1), v2 = dphi + 0.5 * h * a1;
    const Eigen::Vector2d a3 = f(phi + 0.5 * h * v2, dphi + 0.5 * h * a2), v3 = dphi + 0.5 * h * a2;
    const Eigen::Vector2d a4 = f(phi + h * v3, dphi + h * a3), v4 = dphi + h * a3;
    phi += h / 6 * (v1 + 2 * v2 + 2 * v3 + v4);
    dphi += h / 6 * (a1 + 2 * a2 + 2 * a3 + a4);
  }
  EXPECT_GT(std::abs(phi(0) - 0.3), 0.05);  // it did move
  EXPECT_NEAR(energy(m, phi, dphi), e0, 1e-8 * std::abs(e0));
}

TEST(Pendulum, LinearisationMatchesNumericalDifferentiation) {
  const DoublePendulum m(winter_double_pendulum());
  const Eigen::Vector2d phi0(0.1, -0.2), dphi0(0.3, -0.5), T0(50.0, -20.0);
  const Eigen::Vector2d ddphi0 = m.acceleration(phi0, dphi0, T0);
  for (const bool upright : {true, false}) {
    const Eigen::Vector2d p0 = upright ? Eigen::Vector2d::Zero() : phi0;
    const Eigen::Vector2d v0 = upright ? Eigen::Vector2d::Zero() : dphi0;
    const Eigen::Vector2d t0 = upright ? Eigen::Vector2d::Zero() : T0;
    const control::LinearSystem lin = upright ? m.linearise() : m.linearise(phi0, dphi0, ddphi0);
    const double h = 1e-6;
    for (int j = 0; j < 6; ++j) {
      Eigen::Matrix<double, 6, 1> z0, zp, zm;
      z0 << p0, v0, t0;
      zp = z0;
      zm = z0;
      zp(j) += h;
      zm(j) -= h;
      const Eigen::Vector2d numeric =
          (m.acceleration(zp.head<2>(), zp.segment<2>(2), zp.tail<2>()) -
           m.acceleration(zm.head<2>(), zm.segment<2>(2), zm.tail<2>())) /
          (2 * h);
      const Eigen::Vector2d analytic = j < 4 ? Eigen::Vector2d(lin.A.block(2, j, 2, 1))
                                             : Eigen::Vector2d(lin.B.block(2, j - 4, 2, 1));
      EXPECT_LT((numeric - analytic).norm(), 1e-6 * std::max(1.0, analytic.norm()))
          << "upright " << upright << " column " << j;
    }
  }
}

TEST(Pendulum, SinglePendulumLinearisation) {
  // (2.7): A = [[0, 1], [m g c / J, 0]], B = [0, 1/J] with J = 66 kg m² about the ankle.
  const SinglePendulum s(typical_single_pendulum());
  const control::LinearSystem lin = s.linearise();
  EXPECT_NEAR(lin.A(1, 0), 75.0 * 9.81 * 0.83 / 66.0, 1e-12);
  EXPECT_NEAR(lin.B(1, 0), 1.0 / 66.0, 1e-12);
  EXPECT_NEAR(s.acceleration(0.0, 66.0), 1.0, 1e-12);
}

}  // namespace
}  // namespace mova::biomech
