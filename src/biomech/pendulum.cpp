#include "mova/biomech/pendulum.hpp"

#include <Eigen/LU>
#include <cmath>
#include <sstream>
#include <string>

#include "../core/option_checks.hpp"
#include "mova/core/error.hpp"

namespace mova::biomech {
namespace {

using mova::detail::number;

void validate_segment(const Segment& s, const std::string& name) {
  const std::string fix =
      "give the segment's mass, length, CoM distance and inertia in SI units "
      "(biomech::winter_double_pendulum() gives a typical adult)";
  detail::require_option(std::isfinite(s.mass_kg) && s.mass_kg > 0, name + ": mass_kg", "> 0",
                         s.mass_kg, fix);
  detail::require_option(std::isfinite(s.length_m) && s.length_m > 0, name + ": length_m", "> 0",
                         s.length_m, fix);
  detail::require(std::isfinite(s.com_m) && s.com_m > 0 && s.com_m <= s.length_m,
                  name + ": com_m must lie in (0, length_m] (got " + number(s.com_m) + " for a " +
                      number(s.length_m) + " m segment). Fix: " + fix);
  detail::require_option(std::isfinite(s.inertia_kg_m2) && s.inertia_kg_m2 >= 0,
                         name + ": inertia_kg_m2", ">= 0", s.inertia_kg_m2, fix);
}

void validate_gravity(double g) {
  detail::require_option(std::isfinite(g) && g > 0, "gravity_m_s2", "> 0", g, "use 9.81");
}

}  // namespace

void SinglePendulumParameters::validate() const {
  validate_segment(body, "single pendulum body");
  validate_gravity(gravity_m_s2);
}

void DoublePendulumParameters::validate() const {
  validate_segment(legs, "double pendulum legs (link 1)");
  validate_segment(trunk, "double pendulum trunk (link 2)");
  validate_gravity(gravity_m_s2);
}

DoublePendulumParameters winter_double_pendulum(double body_mass_kg, double height_m) {
  if (!(std::isfinite(body_mass_kg) && body_mass_kg > 0 && std::isfinite(height_m) &&
        height_m > 0)) {
    throw ConfigError("body mass and height must be > 0 (got " + number(body_mass_kg) + " kg, " +
                      number(height_m) + " m). Fix: e.g. 75 kg, 1.80 m");
  }
  const double M = body_mass_kg;
  const double H = height_m;
  // Winter (2009), Table 4.1: joint heights as fractions of H.
  const double ankle = 0.039 * H, knee = 0.285 * H, hip = 0.530 * H, shoulder = 0.818 * H;
  const double thigh_l = hip - knee, shank_l = knee - ankle;
  const double thigh_m = 0.100 * M, shank_m = 0.0465 * M;
  const double thigh_com = hip - 0.433 * thigh_l;  // heights above the floor
  const double shank_com = knee - 0.433 * shank_l;
  const double leg_m = thigh_m + shank_m;
  const double leg_com = (thigh_m * thigh_com + shank_m * shank_com) / leg_m;
  // Each part's own inertia about its CoM plus the parallel-axis shift to the legs' CoM.
  const double leg_inertia =
      thigh_m * (std::pow(0.323 * thigh_l, 2) + std::pow(thigh_com - leg_com, 2)) +
      shank_m * (std::pow(0.302 * shank_l, 2) + std::pow(shank_com - leg_com, 2));

  DoublePendulumParameters p;
  p.legs = {2 * leg_m, hip - ankle, leg_com - ankle, 2 * leg_inertia};
  const double hat_l = shoulder - hip;
  p.trunk = {0.678 * M, hat_l, 0.626 * hat_l, 0.678 * M * std::pow(0.496 * hat_l, 2)};
  return p;
}

SinglePendulumParameters typical_single_pendulum() {
  SinglePendulumParameters p;
  const double m = 75.0, c = 0.83, J = 66.0;  // J about the ankle
  // The length only places IMUs; 1.60 m is ankle to vertex for a 1.70 m adult.
  p.body = {m, 1.60, c, J - m * c * c};
  return p;
}

SinglePendulum::SinglePendulum(const SinglePendulumParameters& parameters) : p_(parameters) {
  p_.validate();
}

double SinglePendulum::acceleration(double phi_rad, double torque_Nm) const {
  const Segment& s = p_.body;
  // thesis (2.7) with the ankle torque on the right-hand side (D = 1).
  return (torque_Nm + s.mass_kg * p_.gravity_m_s2 * s.com_m * std::sin(phi_rad)) /
         (s.mass_kg * s.com_m * s.com_m + s.inertia_kg_m2);
}

control::LinearSystem SinglePendulum::linearise(double phi0_rad) const {
  const Segment& s = p_.body;
  const double J = s.mass_kg * s.com_m * s.com_m + s.inertia_kg_m2;
  control::LinearSystem sys{Eigen::MatrixXd::Zero(2, 2), Eigen::MatrixXd::Zero(2, 1)};
  sys.A(0, 1) = 1.0;
  sys.A(1, 0) = s.mass_kg * p_.gravity_m_s2 * s.com_m * std::cos(phi0_rad) / J;  // −f_φ/f_φ̈
  sys.B(1, 0) = 1.0 / J;                                                         // −f_T/f_φ̈
  return sys;
}

DoublePendulum::DoublePendulum(const DoublePendulumParameters& parameters) : p_(parameters) {
  p_.validate();
  const Segment& l = p_.legs;
  const Segment& t = p_.trunk;
  a_ = l.mass_kg * l.com_m * l.com_m + t.mass_kg * l.length_m * l.length_m + l.inertia_kg_m2;
  b_ = t.mass_kg * l.length_m * t.com_m;
  e_ = t.mass_kg * t.com_m * t.com_m + t.inertia_kg_m2;
  g1_ = (l.mass_kg * l.com_m + t.mass_kg * l.length_m) * p_.gravity_m_s2;
  g2_ = t.mass_kg * t.com_m * p_.gravity_m_s2;
}

Eigen::Matrix2d DoublePendulum::mass_matrix(const Eigen::Vector2d& phi) const {
  const double off = b_ * std::cos(phi(0) - phi(1));
  return (Eigen::Matrix2d() << a_, off, off, e_).finished();
}

Eigen::Matrix2d DoublePendulum::coriolis_matrix(const Eigen::Vector2d& phi,
                                                const Eigen::Vector2d& dphi) const {
  const double s = b_ * std::sin(phi(0) - phi(1));
  return (Eigen::Matrix2d() << 0.0, s * dphi(1), -s * dphi(0), 0.0).finished();
}

Eigen::Vector2d DoublePendulum::gravity_torque(const Eigen::Vector2d& phi) const {
  return {-g1_ * std::sin(phi(0)), -g2_ * std::sin(phi(1))};
}

Eigen::Matrix2d DoublePendulum::input_matrix() {
  return (Eigen::Matrix2d() << 1.0, -1.0, 0.0, 1.0).finished();  // thesis (2.18)
}

Eigen::Vector2d DoublePendulum::acceleration(const Eigen::Vector2d& phi,
                                             const Eigen::Vector2d& dphi,
                                             const Eigen::Vector2d& torque) const {
  const Eigen::Vector2d rhs =
      input_matrix() * torque - coriolis_matrix(phi, dphi) * dphi - gravity_torque(phi);
  return mass_matrix(phi).inverse() * rhs;  // 2×2: the closed-form inverse
}

control::LinearSystem DoublePendulum::linearise(const Eigen::Vector2d& phi0,
                                                const Eigen::Vector2d& dphi0,
                                                const Eigen::Vector2d& ddphi0) const {
  const double delta = phi0(0) - phi0(1);
  const double s = b_ * std::sin(delta), c = b_ * std::cos(delta);
  // (2.29): ∂/∂φ of M(φ)φ̈0 + C(φ, φ̇0)φ̇0 + G(φ); every term depends on φ1 − φ2 except G.
  Eigen::Matrix2d f_phi;
  const double m1 = -s * ddphi0(1) + c * dphi0(1) * dphi0(1);  // row 1, ∂/∂φ1
  const double m2 = -s * ddphi0(0) - c * dphi0(0) * dphi0(0);  // row 2, ∂/∂φ1
  f_phi << m1 - g1_ * std::cos(phi0(0)), -m1, m2, -m2 - g2_ * std::cos(phi0(1));
  // (2.28): ∂/∂φ̇ of C(φ0, φ̇)φ̇ = [s φ̇2², −s φ̇1²].
  Eigen::Matrix2d f_dphi;
  f_dphi << 0.0, 2 * s * dphi0(1), -2 * s * dphi0(0), 0.0;
  const Eigen::Matrix2d m_inv = mass_matrix(phi0).inverse();  // (2.27) f_φ̈ = M(φ0)

  control::LinearSystem sys{Eigen::MatrixXd::Zero(4, 4), Eigen::MatrixXd::Zero(4, 2)};
  sys.A.topRightCorner<2, 2>().setIdentity();
  sys.A.bottomLeftCorner<2, 2>() = -m_inv * f_phi;  // (2.26)
  sys.A.bottomRightCorner<2, 2>() = -m_inv * f_dphi;
  sys.B.bottomRows<2>() = m_inv * input_matrix();  // f_T = −D (2.30)
  return sys;
}

}  // namespace mova::biomech
