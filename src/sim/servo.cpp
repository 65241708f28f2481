// The position servo of Paper III, 7.4: a DC motor turning a disk, the computer-implemented lead
// filter (7.17), discretised at Ts = 0.025 s as the recursion (7.18), the optional dead zone and
// saturation h of (7.19), and a multisine voltage disturbance d added at the motor input. An
// IMU sits on the disk.
//
// Timing (one controller period, t_k = k Ts):
//   read φ(t_k) → e_k = r − φ(t_k) → w_k = 0.9715 w_{k−1} + 0.5064 e_k − 0.4632 e_{k−1} (7.18)
//   → u_k = h(w_k) or w_k → V_k = clamp(u_k + d(t_k), ±voltage_limit) held on [t_k, t_{k+1}).
// The computation delay is neglected (u_k acts from t_k on), as the header specifies; the
// stability check below models the same timing.

#include "mova/sim/servo.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <sstream>
#include <string>

#include "../core/option_checks.hpp"
#include "mova/core/error.hpp"
#include "mova/core/gravity.hpp"

namespace mova::sim {
namespace {

using detail::got;
using detail::require;
using Eigen::Matrix2d;
using Eigen::Vector2d;

// (7.18): the lead filter's difference equation at Ts = 0.025 s. Its coefficients belong to that
// sample time; a different Ts runs the same recursion (the check of the loop's spectral radius
// then says whether it is still stable).
constexpr double kPole = 0.9715;
constexpr double kGainNow = 0.5064;
constexpr double kGainPrevious = 0.4632;
// [m/s²] the accelerometer reads +g along up at rest; Paper III's models use 9.81
// (core/gravity.hpp)
constexpr double kGravity = kPendulumGravity;
constexpr double kDividesTolerance = 1e-9;
// The IMU noise is a stream of its own (the phases of d use std::mt19937_64(seed) directly),
// so changing the noise variances never changes d.
constexpr std::uint32_t kNoiseStream = 7;

/// h of (7.19): zero in the dead zone |u| < u_min, the identity for u_min ≤ |u| ≤ u_max and
/// sign(u)·u_max above. The thesis writes the last branch as u_max; the sign is kept so that
/// the saturation is odd like the motor it models (a negative command stays negative).
double dead_zone_saturation(double u, double u_min, double u_max) {
  const double a = std::abs(u);
  if (a < u_min) return 0.0;
  if (a <= u_max) return u;
  return std::copysign(u_max, u);
}

/// The motor K/(s(τs+1)) with state x = (φ, φ̇): ẋ = A x + B V, A = [0 1; 0 −1/τ],
/// B = [0; K/τ] (7.4: armature inductance neglected).
Vector2d motor_rate(const Vector2d& x, double voltage, double gain, double tau) {
  return Vector2d(x(1), (gain * voltage - x(1)) / tau);
}

/// Exact zero-order-hold discretisation of the motor at Ts, with a = e^{−Ts/τ}:
/// F = [1 τ(1−a); 0 a], G = K [Ts − τ(1−a); 1 − a]. Written here in closed form (the 2×2 case
/// of control::zero_order_hold) so that the stability check has no dependency on the general
/// matrix exponential. expm1 keeps 1 − a accurate when Ts ≪ τ.
void motor_zoh(double gain, double tau, double ts, Matrix2d& f, Vector2d& g) {
  const double one_minus_a = -std::expm1(-ts / tau);
  f << 1.0, tau * one_minus_a, 0.0, 1.0 - one_minus_a;
  g << gain * (ts - tau * one_minus_a), gain * one_minus_a;
}

/// Spectral radius of the linear closed loop (no h, no voltage clamp) at Ts. State
/// z_k = (φ_k, φ̇_k, w_{k−1}, e_{k−1}); with e_k = r − φ_k and r, d as inputs (they do not
/// change the poles):
///   w_k     = kPole w_{k−1} − kGainNow φ_k − kGainPrevious e_{k−1}
///   x_{k+1} = F x_k + G w_k,   e_k = −φ_k.
double closed_loop_spectral_radius(const ServoOptions& o) {
  Matrix2d f;
  Vector2d g;
  motor_zoh(o.motor_gain_rad_s_V, o.motor_time_constant_s, o.sample_time_s, f, g);
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  const Eigen::RowVector2d c(1.0, 0.0);  // φ = C x
  m.topLeftCorner<2, 2>() = f - kGainNow * g * c;
  m.block<2, 1>(0, 2) = kPole * g;
  m.block<2, 1>(0, 3) = -kGainPrevious * g;
  m.block<1, 2>(2, 0) = -kGainNow * c;
  m(2, 2) = kPole;
  m(2, 3) = -kGainPrevious;
  m.block<1, 2>(3, 0) = -c;
  const Eigen::EigenSolver<Eigen::Matrix4d> eig(m, /*computeEigenvectors=*/false);
  return eig.eigenvalues().cwiseAbs().maxCoeff();
}

/// The two 32-bit halves of the seed and the stream tag: a seed_seq keeps 32 bits per value.
std::seed_seq noise_seed(std::uint64_t seed) {
  return std::seed_seq{static_cast<std::uint32_t>(seed & 0xffffffffULL),
                       static_cast<std::uint32_t>(seed >> 32U), kNoiseStream};
}

}  // namespace

void ServoOptions::validate() const {
  const std::string p = "ServoOptions: ";
  detail::require_positive(motor_gain_rad_s_V, p + "motor_gain_rad_s_V",
                           "give the motor's steady speed per volt K, e.g. 8 rad/(V s)");
  detail::require_positive(motor_time_constant_s, p + "motor_time_constant_s",
                           "give the mechanical time constant tau of motor + disk, e.g. 0.15 s");
  detail::require_positive(voltage_limit_V, p + "voltage_limit_V",
                           "give the motor's input range, e.g. 2.5 V");
  detail::require_non_negative(dead_zone_V, p + "dead_zone_V",
                               "use e.g. 0.02 V (0 for no dead zone)");
  require(std::isfinite(saturation_V) && saturation_V > dead_zone_V,
          p + "saturation_V must be finite and > dead_zone_V = " + detail::number(dead_zone_V) +
              got(saturation_V) + ". Fix: use e.g. 0.8 V (above the dead zone)");
  detail::require_positive(sample_time_s, p + "sample_time_s",
                           "use the controller period of (7.18), 0.025 s");
  detail::require_positive(step_s, p + "step_s", "use e.g. 0.001 s (it must divide sample_time_s)");
  const double ratio = sample_time_s / step_s;
  require(step_s <= sample_time_s && std::abs(ratio - std::round(ratio)) < kDividesTolerance,
          p + "step_s must divide sample_time_s = " + detail::number(sample_time_s) +
              " (sample_time_s / step_s = " + detail::number(ratio) + " is not an integer)" +
              got(step_s) + ". Fix: use sample_time_s / n, e.g. 0.001 s for 0.025 s");
  require(samples >= 2, p + "samples must be >= 2" + got(static_cast<double>(samples)) +
                            ". Fix: use e.g. 6802 (7.4.1)");
  require(std::isfinite(reference_rad),
          p + "reference_rad must be finite" + got(reference_rad) + ". Fix: use 0 rad (7.4.1)");
  try {
    disturbance.validate();
  } catch (const ConfigError& e) {
    throw ConfigError(p + "disturbance: " + e.what());
  }
  detail::require_non_negative(imu_radius_m, p + "imu_radius_m",
                               "give the IMU's distance from the axis, e.g. 0.05 m");
  detail::require_non_negative(acc_noise_variance_m2_s4, p + "acc_noise_variance_m2_s4",
                               "use e.g. 1e-2 m^2/s^4 (0 for no noise)");
  detail::require_non_negative(gyr_noise_variance_rad2_s2, p + "gyr_noise_variance_rad2_s2",
                               "use e.g. 1e-5 rad^2/s^2 (0 for no noise)");
  // The recursion (7.18) was designed for K = 8, tau = 0.15 s, Ts = 0.025 s; other motors can
  // make the loop unstable, and a simulation of an unstable loop only diverges.
  const double rho = closed_loop_spectral_radius(*this);
  require(std::isfinite(rho) && rho < 1.0,
          p + "unstable parameter set: the linear discrete closed loop (motor K = " +
              detail::number(motor_gain_rad_s_V) + " rad/(V s), tau = " +
              detail::number(motor_time_constant_s) + " s, Ts = " + detail::number(sample_time_s) +
              " s, controller (7.18)) has spectral radius " + detail::number(rho) +
              " >= 1. Fix: use a motor gain and time constant near the defaults (K = 8, "
              "tau = 0.15 s) or Ts = 0.025 s, for which (7.18) was designed");
}

ServoSimulation simulate_servo(const ServoOptions& options) {
  options.validate();
  const ServoOptions& o = options;
  ServoSimulation sim;
  sim.options = o;
  sim.loop_spectral_radius = closed_loop_spectral_radius(o);
  control::MultisineOptions design = o.disturbance;
  design.seed = o.seed;  // one seed for the whole experiment (phases here, noise below)
  sim.disturbance = control::design_multisine(design);

  const Eigen::Index n = o.samples;
  const double ts = o.sample_time_s;
  const auto substeps = static_cast<int>(std::lround(ts / o.step_s));
  const double h = ts / substeps;  // = step_s up to rounding; exactly Ts per period
  const double gain = o.motor_gain_rad_s_V, tau = o.motor_time_constant_s;

  sim.t_s.resize(n);
  sim.phi_rad.resize(n);
  sim.dphi_rad_s.resize(n);
  sim.u_V.resize(n);
  sim.d_V.resize(n);
  sim.r_rad = Eigen::VectorXd::Constant(n, o.reference_rad);
  Eigen::VectorXd ddphi(n);  // φ̈ at t_k (with V_k), for the accelerometer

  Vector2d x(0.0, 0.0);               // φ(0) = φ̇(0) = 0
  double w_prev = 0.0, e_prev = 0.0;  // the controller starts at rest
  for (Eigen::Index k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * ts;
    const double e = o.reference_rad - x(0);
    const double w = kPole * w_prev + kGainNow * e - kGainPrevious * e_prev;  // (7.18)
    const double u =
        o.nonlinear ? dead_zone_saturation(w, o.dead_zone_V, o.saturation_V) : w;  // (7.19)
    const double d = sim.disturbance.value(t, 0);
    // The motor's input range: the amplifier cannot give more than ±voltage_limit, whatever
    // the controller and the disturbance ask for.
    const double v = std::clamp(u + d, -o.voltage_limit_V, o.voltage_limit_V);

    sim.t_s(k) = t;
    sim.phi_rad(k) = x(0);
    sim.dphi_rad_s(k) = x(1);
    sim.u_V(k) = u;
    sim.d_V(k) = d;
    ddphi(k) = motor_rate(x, v, gain, tau)(1);
    w_prev = w;  // the filter's state is the linear w (h acts on its output only)
    e_prev = e;

    if (k + 1 == n) break;
    // Classical RK4 with V held: the ODE is linear, so the error per period is ~(h/τ)^5 and
    // far below the IMU noise; it needs no matrix exponential and would take a nonlinear
    // motor model unchanged.
    for (int s = 0; s < substeps; ++s) {
      const Vector2d k1 = motor_rate(x, v, gain, tau);
      const Vector2d k2 = motor_rate(x + 0.5 * h * k1, v, gain, tau);
      const Vector2d k3 = motor_rate(x + 0.5 * h * k2, v, gain, tau);
      const Vector2d k4 = motor_rate(x + h * k3, v, gain, tau);
      x += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
  }

  // IMU at radius ρ on the disk, q_ns = rotation about the vertical z by φ. Sensor x points
  // radially outward, y along the motion, z up the axis: the specific force is the centripetal
  // −ρφ̇² along x, the tangential ρφ̈ along y and +g along z; the gyroscope sees φ̇ about z.
  const double rho = o.imu_radius_m;
  const double sa = std::sqrt(o.acc_noise_variance_m2_s4);
  const double sg = std::sqrt(o.gyr_noise_variance_rad2_s2);
  std::seed_seq seq = noise_seed(o.seed);
  std::mt19937_64 rng(seq);
  // σ·N(0, 1) rather than N(0, σ): a zero variance is allowed and gives exact readings.
  std::normal_distribution<double> normal(0.0, 1.0);
  ImuSamples& imu = sim.imu;
  imu.acc.resize(n, 3);
  imu.gyr.resize(n, 3);
  for (Eigen::Index k = 0; k < n; ++k) {
    const double rate = sim.dphi_rad_s(k);
    imu.acc(k, 0) = -rho * rate * rate + sa * normal(rng);
    imu.acc(k, 1) = rho * ddphi(k) + sa * normal(rng);
    imu.acc(k, 2) = kGravity + sa * normal(rng);
    imu.gyr(k, 0) = sg * normal(rng);
    imu.gyr(k, 1) = sg * normal(rng);
    imu.gyr(k, 2) = rate + sg * normal(rng);
  }
  return sim;
}

Recording servo_recording(const ServoSimulation& simulation) {
  const ServoSimulation& s = simulation;
  const ServoOptions& o = s.options;
  const Eigen::Index n = s.t_s.size();
  MOVA_ENSURE(s.phi_rad.size() == n && s.dphi_rad_s.size() == n && s.u_V.size() == n &&
                  s.d_V.size() == n && s.r_rad.size() == n && s.imu.acc.rows() == n &&
                  s.imu.gyr.rows() == n,
              "servo_recording: the simulation's columns have different lengths");
  Recording rec;
  rec.t_s = s.t_s;
  rec.imus.push_back(s.imu);
  rec.extra = {{"phi_rad", s.phi_rad},
               {"dphi_rad_s", s.dphi_rad_s},
               {"u_V", s.u_V},
               {"d_V", s.d_V},
               {"r_rad", s.r_rad}};
  rec.nominal_rate_hz = 1.0 / o.sample_time_s;
  rec.provenance.source = "simulator: servo (Paper III 7.4)";
  rec.provenance.format = "simulated";
  rec.provenance.notes.push_back(
      "DC motor phi(s)/V(s) = K/(s(tau s + 1)), K = " + detail::number(o.motor_gain_rad_s_V) +
      " rad/(V s), tau = " + detail::number(o.motor_time_constant_s) + " s, input clamped to +-" +
      detail::number(o.voltage_limit_V) + " V; RK4 at " + detail::number(o.step_s) + " s");
  rec.provenance.notes.push_back(
      std::string("controller (7.18) at Ts = ") + detail::number(o.sample_time_s) + " s, " +
      (o.nonlinear
           ? "nonlinear: dead zone " + detail::number(o.dead_zone_V) + " V and saturation " +
                 detail::number(o.saturation_V) + " V on its output (7.19)"
           : std::string("linear (no dead zone or saturation)")) +
      "; linear closed-loop spectral radius " + detail::number(s.loop_spectral_radius));
  rec.provenance.notes.push_back(
      "disturbance d: multisine of " + std::to_string(s.disturbance.f_hz.size()) +
      " frequencies, amplitude " + detail::number(s.disturbance.amplitude) + " V, period " +
      detail::number(s.disturbance.period_s) + " s, seed " + std::to_string(o.seed) +
      "; u_V is the controller output, the motor gets clamp(u_V + d_V)");
  rec.provenance.notes.push_back("IMU at radius " + detail::number(o.imu_radius_m) +
                                 " m, x radial, z up the motor axis; noise variances acc " +
                                 detail::number(o.acc_noise_variance_m2_s4) + " m^2/s^4, gyr " +
                                 detail::number(o.gyr_noise_variance_rad2_s2) + " rad^2/s^2");
  return rec;
}

}  // namespace mova::sim
