#include "mova/sim/balance.hpp"

#include <cmath>
#include <complex>
#include <random>
#include <string>
#include <vector>

#include "../core/option_checks.hpp"
#include "mova/core/error.hpp"

namespace mova::sim {
namespace {

using detail::number;
using detail::require;
using Vec8 = Eigen::Matrix<double, 8, 1>;  // [φ1 φ2 φ̇1 φ̇2 a1 a2 ȧ1 ȧ2]

// Steps of h in T when h divides T, else −1.
Eigen::Index whole_steps(double T, double h) {
  const double n = T / h;
  const double r = std::round(n);
  return std::abs(n - r) < 1e-9 * std::max(1.0, n) ? static_cast<Eigen::Index>(r) : -1;
}

}  // namespace

void BalanceOptions::validate() const {
  body.validate();
  controller.validate();
  disturbance.validate();
  require(disturbance.channels == 2,
          "the balance disturbance needs 2 channels, one per joint (got " +
              std::to_string(disturbance.channels) + "). Fix: set disturbance.channels = 2");
  internal_noise.validate();
  detail::require_positive(duration_s, "balance duration_s", "use e.g. 80 s (Paper III)");
  detail::require_positive(sample_time_s, "balance sample_time_s", "use 0.01 s (Paper III)");
  detail::require_positive(step_s, "balance step_s", "use 0.001 s (RK4 at 1 kHz)");
  require(whole_steps(sample_time_s, step_s) > 0,
          "balance step_s " + number(step_s) + " s does not divide the sample time " +
              number(sample_time_s) + " s. Fix: use a step of Ts/n, e.g. 0.001 s for 0.01 s");
  const double tau = controller.delay_s;
  require(tau == 0.0 || tau >= step_s,
          "controller delay " + number(tau) + " s is shorter than the integration step " +
              number(step_s) + " s. Fix: use delay 0 or at least one step, or a smaller step_s");
  require(std::isfinite(max_delay_s) && max_delay_s > 0.0 && max_delay_s <= 10.0,
          "max_delay_s must lie in (0, 10] s" + detail::got(max_delay_s) +
              ". Fix: use 0.5 s, or the longest delay the controller needs");
  detail::require_positive(internal_noise_sample_time_s, "internal_noise_sample_time_s",
                           "use 0.01 s (Paper III)");
  require(whole_steps(internal_noise_sample_time_s, step_s) > 0,
          "balance step_s " + number(step_s) + " s does not divide the internal noise's period " +
              number(internal_noise_sample_time_s) + " s. Fix: use a step of that period / n");
  require(tau <= max_delay_s,
          "controller delay " + number(tau) + " s is longer than the delay buffer max_delay_s = " +
              number(max_delay_s) + " s. Fix: raise max_delay_s or shorten the delay");
  detail::require_non_negative(acc_noise_variance_m2_s4, "acc_noise_variance_m2_s4", "use 1e-2");
  detail::require_non_negative(gyr_noise_variance_rad2_s2, "gyr_noise_variance_rad2_s2",
                               "use 1e-5");
  detail::require_positive(fall_angle_rad, "fall_angle_rad", "use pi/2 rad");
  require(initial_phi_rad.allFinite() && initial_phi_rad.cwiseAbs().maxCoeff() < fall_angle_rad,
          "initial_phi_rad must be finite and within fall_angle_rad. Fix: use a small lean");
  for (const auto* mount : {&imu_legs, &imu_trunk}) {
    require(std::isfinite(mount->along_m) && mount->along_m >= 0 && std::isfinite(mount->normal_m),
            "IMU mount must be finite with along_m >= 0. Fix: e.g. {0.45, 0.06}");
  }
}

BalanceSimulation simulate_balance(const BalanceOptions& options) {
  options.validate();
  const biomech::DoublePendulum plant(options.body);
  const balance::NeuromuscularController& ctrl = options.controller;

  BalanceSimulation out;
  // The check's cost grows with the cube of the delay line's length: a step of ≤ 5 ms that
  // divides the delay (balance_loop_stability extrapolates its decay rate to step → 0).
  const double check_step =
      ctrl.delay_s > 0 ? ctrl.delay_s / std::ceil(ctrl.delay_s / 0.005 - 1e-9) : 0.005;
  out.stability = balance::balance_loop_stability(plant, ctrl, check_step);
  if (!out.stability.stable()) {
    throw ConfigError("unstable parameter set: the linear closed loop with its " +
                      number(ctrl.delay_s) + " s delay grows at " +
                      number(-out.stability.decay_rate_1_s) + " 1/s (spectral radius " +
                      number(out.stability.spectral_radius) +
                      "). Fix: lower the delay, or change the active gains (the default "
                      "controller decays at 1.06 1/s)");
  }

  const double Ts = options.sample_time_s, h = options.step_s;
  const Eigen::Index per_sample = whole_steps(Ts, h);
  const Eigen::Index samples =
      static_cast<Eigen::Index>(std::floor(options.duration_s / Ts + 1e-9)) + 1;
  const Eigen::Index steps = (samples - 1) * per_sample;

  control::MultisineOptions d_options = options.disturbance;
  d_options.seed = options.seed;
  out.disturbance = control::design_multisine(d_options);
  std::seed_seq seq{options.seed, std::uint64_t{2}};
  std::mt19937_64 rng(seq);
  // v is drawn on its own grid (Paper III's 0.01 s): its variance per sample is only the thesis'
  // 5e-3 rad² at that period, whatever the recording's rate.
  const double Tv = options.internal_noise_sample_time_s;
  const Eigen::Index per_noise = whole_steps(Tv, h);
  const Eigen::MatrixXd noise = control::lowpass_noise(
      static_cast<Eigen::Index>(std::floor(options.duration_s / Tv + 1e-9)) + 1, 2, Tv,
      options.internal_noise, rng);
  out.internal_noise_rad.resize(samples, 2);

  // d at every half step (the RK4 stages). Each component is a phasor turned by e^{iωh/2}
  // per half step (and re-set from the exact value every 1000), which costs a complex
  // multiply instead of a sine.
  std::vector<Eigen::Vector2d> d_half(static_cast<std::size_t>(2 * steps + 1));
  {
    const control::Multisine& ms = out.disturbance;
    const Eigen::Index K = ms.f_hz.size();
    using C = std::complex<double>;
    std::vector<C> phasor(static_cast<std::size_t>(2 * K)), turn(static_cast<std::size_t>(K));
    for (std::size_t j = 0; j < d_half.size(); ++j) {
      const double t = 0.5 * h * static_cast<double>(j);
      if (j % 1000 == 0) {
        for (Eigen::Index k = 0; k < K; ++k) {
          const double w = 2.0 * M_PI * ms.f_hz(k);
          turn[static_cast<std::size_t>(k)] = std::polar(1.0, 0.5 * w * h);
          for (int c = 0; c < 2; ++c) {
            phasor[static_cast<std::size_t>(2 * k + c)] =
                std::polar(1.0, w * t + ms.phase_rad(k, c));
          }
        }
      }
      Eigen::Vector2d value = Eigen::Vector2d::Zero();
      for (Eigen::Index k = 0; k < K; ++k) {
        for (int c = 0; c < 2; ++c) {
          C& p = phasor[static_cast<std::size_t>(2 * k + c)];
          value(c) += p.imag();
          p *= turn[static_cast<std::size_t>(k)];
        }
      }
      value *= ms.amplitude;
      // The multiple-experiment sign of channels ≥ 2 (7.3), as Multisine::value applies it.
      if (ms.invert_after_periods > 0 && t >= ms.invert_after_periods * ms.period_s)
        value(1) = -value(1);
      d_half[j] = value;
    }
  }

  // What the reflexive part senses, y = [g(φ + v), φ̇], kept in a ring buffer one sample per
  // step: the delay line. Before t = 0 the body stood still and upright (y = 0).
  const bool act = ctrl.activation.enabled;
  const double tau = ctrl.delay_s;
  const auto capacity = static_cast<Eigen::Index>(std::ceil(options.max_delay_s / h)) + 2;
  std::vector<Eigen::Vector4d> history(static_cast<std::size_t>(capacity), Eigen::Vector4d::Zero());
  const auto sensed = [&](const Vec8& z, const Eigen::Vector2d& v) {
    Eigen::Vector4d y;
    for (int i = 0; i < 2; ++i) {
      const double angle = z(i) + v(i);
      y(i) = ctrl.nonlinear ? ctrl.nonlinearity(angle) : angle;  // (7.11)
    }
    y.tail<2>() = z.segment<2>(2);
    return y;
  };
  Eigen::Index newest = 0;                                 // the last step whose y is in `history`
  const auto delayed = [&](double t) -> Eigen::Vector4d {  // y(t − τ), t − τ ≤ the last step
    const double p = (t - tau) / h;
    if (p <= 0.0) return Eigen::Vector4d::Zero();
    const auto k0 = static_cast<Eigen::Index>(std::floor(p));
    const double w = p - static_cast<double>(k0);
    const Eigen::Vector4d& y0 = history[static_cast<std::size_t>(k0 % capacity)];
    if (w < 1e-12 || k0 + 1 > newest) return y0;  // never past the last step written
    const Eigen::Vector4d& y1 = history[static_cast<std::size_t>((k0 + 1) % capacity)];
    return (1.0 - w) * y0 + w * y1;
  };

  const control::LinearSystem lin = plant.linearise();
  const double w0 = ctrl.activation.natural_frequency_rad_s, zeta = ctrl.activation.damping;
  // ż of the whole loop; `command` = −K_a y(t − τ), the reflexive torque before activation.
  const auto torque = [&](const Vec8& z, const Eigen::Vector2d& command) -> Eigen::Vector2d {
    const Eigen::Vector2d reflex = act ? Eigen::Vector2d(z.segment<2>(4)) : command;
    return -ctrl.passive_gain * z.head<4>() + reflex;
  };
  const auto derivative = [&](const Vec8& z, const Eigen::Vector2d& command,
                              const Eigen::Vector2d& d) -> Vec8 {
    const Eigen::Vector2d u = torque(z, command) + d;  // plant input T + d (7.3)
    Vec8 dz = Vec8::Zero();
    dz.head<2>() = z.segment<2>(2);
    if (options.linear_plant) {
      dz.segment<2>(2) = (lin.A * z.head<4>() + lin.B * u).tail<2>();
    } else {
      dz.segment<2>(2) = plant.acceleration(z.head<2>(), z.segment<2>(2), u);
    }
    if (act) {  // (2.37)
      dz.segment<2>(4) = z.segment<2>(6);
      dz.segment<2>(6) = w0 * w0 * (command - z.segment<2>(4)) - 2.0 * zeta * w0 * z.segment<2>(6);
    }
    return dz;
  };
  const auto command_at = [&](double t, const Vec8& z, const Eigen::Vector2d& v) {
    const Eigen::Vector4d y = tau > 0.0 ? delayed(t) : sensed(z, v);
    return Eigen::Vector2d(-ctrl.active_gain * y);
  };

  out.t_s.resize(samples);
  out.phi_rad.resize(samples, 2);
  out.dphi_rad_s.resize(samples, 2);
  out.torque_Nm.resize(samples, 2);
  out.disturbance_Nm.resize(samples, 2);
  for (auto* imu : {&out.imu_legs, &out.imu_trunk}) {
    imu->acc.resize(samples, 3);
    imu->gyr.resize(samples, 3);
  }
  std::normal_distribution<double> normal;
  const double acc_std = std::sqrt(options.acc_noise_variance_m2_s4);
  const double gyr_std = std::sqrt(options.gyr_noise_variance_rad2_s2);
  const double g = options.body.gravity_m_s2;
  const double l1 = options.body.legs.length_m;

  Vec8 z = Vec8::Zero();
  z.head<2>() = options.initial_phi_rad;
  const auto record = [&](Eigen::Index i, double t, const Eigen::Vector2d& v) {
    const Eigen::Vector2d command = command_at(t, z, v);
    const Eigen::Vector2d d = d_half[static_cast<std::size_t>(2 * i * per_sample)];
    const Vec8 dz = derivative(z, command, d);
    out.t_s(i) = t;
    out.phi_rad.row(i) = z.head<2>().transpose();
    out.dphi_rad_s.row(i) = z.segment<2>(2).transpose();
    out.torque_Nm.row(i) = torque(z, command).transpose();
    out.disturbance_Nm.row(i) = d.transpose();
    out.internal_noise_rad.row(i) = v.transpose();
    const Eigen::Vector3d hip_acc =
        balance::joint_acceleration(z(0), z(2), dz(2), l1, Eigen::Vector3d::Zero());
    const Eigen::Matrix<double, 3, 2> legs = balance::segment_imu_signals(
        z(0), z(2), dz(2), options.imu_legs, Eigen::Vector3d::Zero(), g);
    const Eigen::Matrix<double, 3, 2> trunk =
        balance::segment_imu_signals(z(1), z(3), dz(3), options.imu_trunk, hip_acc, g);
    for (int a = 0; a < 3; ++a) {
      out.imu_legs.acc(i, a) = legs(a, 0) + acc_std * normal(rng);
      out.imu_legs.gyr(i, a) = legs(a, 1) + gyr_std * normal(rng);
      out.imu_trunk.acc(i, a) = trunk(a, 0) + acc_std * normal(rng);
      out.imu_trunk.gyr(i, a) = trunk(a, 1) + gyr_std * normal(rng);
    }
  };

  Eigen::Vector2d v = noise.row(0).transpose();
  history[0] = sensed(z, v);
  record(0, 0.0, v);
  for (Eigen::Index k = 0; k < steps; ++k) {
    const double t = h * static_cast<double>(k);
    const auto j = static_cast<std::size_t>(2 * k);
    // Classic RK4; the delayed command is read at each stage's own time.
    const Eigen::Vector2d c0 = command_at(t, z, v);
    const Vec8 k1 = derivative(z, c0, d_half[j]);
    const Vec8 z2 = z + 0.5 * h * k1;
    const Eigen::Vector2d c1 = command_at(t + 0.5 * h, z2, v);
    const Vec8 k2 = derivative(z2, c1, d_half[j + 1]);
    const Vec8 z3 = z + 0.5 * h * k2;
    const Eigen::Vector2d c2 = command_at(t + 0.5 * h, z3, v);
    const Vec8 k3 = derivative(z3, c2, d_half[j + 1]);
    const Vec8 z4 = z + h * k3;
    const Eigen::Vector2d c3 = command_at(t + h, z4, v);
    const Vec8 k4 = derivative(z4, c3, d_half[j + 2]);
    z += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);

    const double t_next = t + h;
    if (!z.allFinite() || z.head<2>().cwiseAbs().maxCoeff() > options.fall_angle_rad) {
      throw ConfigError("the simulated body fell at t = " + number(t_next) + " s (phi = [" +
                        number(z(0)) + ", " + number(z(1)) +
                        "] rad, beyond fall_angle_rad = " + number(options.fall_angle_rad) +
                        "): this controller cannot hold this disturbance. Fix: lower the "
                        "disturbance amplitude or raise the controller's gains");
    }
    if ((k + 1) % per_noise == 0) v = noise.row((k + 1) / per_noise).transpose();
    history[static_cast<std::size_t>((k + 1) % capacity)] = sensed(z, v);
    newest = k + 1;
    if ((k + 1) % per_sample == 0) record((k + 1) / per_sample, t_next, v);
  }
  return out;
}

Recording balance_recording(const BalanceSimulation& sim, const BalanceOptions& options) {
  Recording rec;
  rec.t_s = sim.t_s;
  rec.imus = {sim.imu_legs, sim.imu_trunk};
  rec.nominal_rate_hz = 1.0 / options.sample_time_s;
  const auto add = [&](const char* name, const Eigen::VectorXd& values) {
    rec.extra.push_back({name, values});
  };
  add("phi1_rad", sim.phi_rad.col(0));
  add("phi2_rad", sim.phi_rad.col(1));
  add("dphi1_rad_s", sim.dphi_rad_s.col(0));
  add("dphi2_rad_s", sim.dphi_rad_s.col(1));
  add("T1_Nm", sim.torque_Nm.col(0));
  add("T2_Nm", sim.torque_Nm.col(1));
  add("d1_Nm", sim.disturbance_Nm.col(0));
  add("d2_Nm", sim.disturbance_Nm.col(1));
  add("v1_rad", sim.internal_noise_rad.col(0));
  add("v2_rad", sim.internal_noise_rad.col(1));
  rec.provenance.source =
      "simulator: balance (Paper III 7.3), seed " + std::to_string(options.seed);
  rec.provenance.format = "simulated";
  rec.provenance.notes.push_back(
      std::string(options.controller.nonlinear ? "nonlinear" : "linear") + " controller, " +
      (options.linear_plant ? "linearised" : "nonlinear") + " double pendulum, delay " +
      number(options.controller.delay_s) + " s; IMU 1 on the legs, IMU 2 on the trunk");
  return rec;
}

}  // namespace mova::sim
