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

namespace {

// The linear closed loop with its delay must decay, or the simulation would only show it grow.
struct StabilityCheck {
  balance::LoopStability stability;
};

StabilityCheck check_stability(const biomech::DoublePendulum& plant,
                               const balance::NeuromuscularController& ctrl) {
  StabilityCheck out;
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
  return out;
}

// The integration grid: steps of h, every per_sample-th of them a recorded sample.
struct TimeGrid {
  double h = 0;                 ///< [s] integration step
  Eigen::Index per_sample = 0;  ///< steps per recorded sample
  Eigen::Index samples = 0;     ///< recorded samples, t = 0 included
  Eigen::Index steps = 0;       ///< integration steps
};

TimeGrid time_grid(const BalanceOptions& options) {
  TimeGrid grid;
  const double Ts = options.sample_time_s;
  grid.h = options.step_s;
  grid.per_sample = whole_steps(Ts, grid.h);
  grid.samples = static_cast<Eigen::Index>(std::floor(options.duration_s / Ts + 1e-9)) + 1;
  grid.steps = (grid.samples - 1) * grid.per_sample;
  return grid;
}

// d at every half step (the RK4 stages). Each component is a phasor turned by e^{iωh/2}
// per half step (and re-set from the exact value every 1000), which costs a complex
// multiply instead of a sine.
std::vector<Eigen::Vector2d> disturbance_at_half_steps(const control::Multisine& ms, double h,
                                                       Eigen::Index steps) {
  std::vector<Eigen::Vector2d> d_half(static_cast<std::size_t>(2 * steps + 1));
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
          phasor[static_cast<std::size_t>(2 * k + c)] = std::polar(1.0, w * t + ms.phase_rad(k, c));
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
  return d_half;
}

// The closed loop's dynamics: plant, delayed reflexive controller and activation.
class ClosedLoop {
 public:
  ClosedLoop(const BalanceOptions& options, const biomech::DoublePendulum& plant)
      : options_(options),
        ctrl_(options.controller),
        plant_(plant),
        lin_(plant.linearise()),
        h_(options.step_s),
        capacity_(static_cast<Eigen::Index>(std::ceil(options.max_delay_s / h_)) + 2),
        history_(static_cast<std::size_t>(capacity_), Eigen::Vector4d::Zero()) {}

  // What the reflexive part senses, y = [g(φ + v), φ̇].
  [[nodiscard]] Eigen::Vector4d sensed(const Vec8& z, const Eigen::Vector2d& v) const {
    Eigen::Vector4d y;
    for (int i = 0; i < 2; ++i) {
      const double angle = z(i) + v(i);
      y(i) = ctrl_.nonlinear ? ctrl_.nonlinearity(angle) : angle;  // (7.11)
    }
    y.tail<2>() = z.segment<2>(2);
    return y;
  }

  // Keeps y of step k in the ring buffer one sample per step: the delay line. Before t = 0 the
  // body stood still and upright (y = 0).
  void remember(Eigen::Index k, const Vec8& z, const Eigen::Vector2d& v) {
    history_[static_cast<std::size_t>(k % capacity_)] = sensed(z, v);
    newest_ = k;
  }

  // The reflexive torque before activation, `command` = −K_a y(t − τ).
  [[nodiscard]] Eigen::Vector2d command_at(double t, const Vec8& z,
                                           const Eigen::Vector2d& v) const {
    const Eigen::Vector4d y = ctrl_.delay_s > 0.0 ? delayed(t) : sensed(z, v);
    return Eigen::Vector2d(-ctrl_.active_gain * y);
  }

  [[nodiscard]] Eigen::Vector2d torque(const Vec8& z, const Eigen::Vector2d& command) const {
    const Eigen::Vector2d reflex =
        ctrl_.activation.enabled ? Eigen::Vector2d(z.segment<2>(4)) : command;
    return -ctrl_.passive_gain * z.head<4>() + reflex;
  }

  // ż of the whole loop.
  [[nodiscard]] Vec8 derivative(const Vec8& z, const Eigen::Vector2d& command,
                                const Eigen::Vector2d& d) const {
    const Eigen::Vector2d u = torque(z, command) + d;  // plant input T + d (7.3)
    Vec8 dz = Vec8::Zero();
    dz.head<2>() = z.segment<2>(2);
    if (options_.linear_plant) {
      dz.segment<2>(2) = (lin_.A * z.head<4>() + lin_.B * u).tail<2>();
    } else {
      dz.segment<2>(2) = plant_.acceleration(z.head<2>(), z.segment<2>(2), u);
    }
    if (ctrl_.activation.enabled) {  // (2.37)
      const double w0 = ctrl_.activation.natural_frequency_rad_s, zeta = ctrl_.activation.damping;
      dz.segment<2>(4) = z.segment<2>(6);
      dz.segment<2>(6) = w0 * w0 * (command - z.segment<2>(4)) - 2.0 * zeta * w0 * z.segment<2>(6);
    }
    return dz;
  }

  // Classic RK4 from step k (time t, disturbance at d_half[2k…2k+2]); the delayed command is
  // read at each stage's own time.
  [[nodiscard]] Vec8 rk4_step(const Vec8& z, double t, const Eigen::Vector2d& v,
                              const std::vector<Eigen::Vector2d>& d_half, std::size_t j) const {
    const double h = h_;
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
    return z + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }

 private:
  // y(t − τ), t − τ ≤ the last step
  [[nodiscard]] Eigen::Vector4d delayed(double t) const {
    const double p = (t - ctrl_.delay_s) / h_;
    if (p <= 0.0) return Eigen::Vector4d::Zero();
    const auto k0 = static_cast<Eigen::Index>(std::floor(p));
    const double w = p - static_cast<double>(k0);
    const Eigen::Vector4d& y0 = history_[static_cast<std::size_t>(k0 % capacity_)];
    if (w < 1e-12 || k0 + 1 > newest_) return y0;  // never past the last step written
    const Eigen::Vector4d& y1 = history_[static_cast<std::size_t>((k0 + 1) % capacity_)];
    return (1.0 - w) * y0 + w * y1;
  }

  const BalanceOptions& options_;
  const balance::NeuromuscularController& ctrl_;
  const biomech::DoublePendulum& plant_;
  control::LinearSystem lin_;
  double h_;
  Eigen::Index capacity_;
  std::vector<Eigen::Vector4d> history_;
  Eigen::Index newest_ = 0;  // the last step whose y is in `history_`
};

// The simulation's output arrays, sized for the grid.
void allocate(BalanceSimulation& out, Eigen::Index samples) {
  out.internal_noise_rad.resize(samples, 2);
  out.t_s.resize(samples);
  out.phi_rad.resize(samples, 2);
  out.dphi_rad_s.resize(samples, 2);
  out.torque_Nm.resize(samples, 2);
  out.disturbance_Nm.resize(samples, 2);
  for (auto* imu : {&out.imu_legs, &out.imu_trunk}) {
    imu->acc.resize(samples, 3);
    imu->gyr.resize(samples, 3);
  }
}

// Writes sample i: the state, torque and disturbance, and the two IMUs' noisy signals.
class SampleRecorder {
 public:
  SampleRecorder(const BalanceOptions& options, const ClosedLoop& loop,
                 const std::vector<Eigen::Vector2d>& d_half, Eigen::Index per_sample,
                 std::mt19937_64& rng, BalanceSimulation& out)
      : options_(options),
        loop_(loop),
        d_half_(d_half),
        per_sample_(per_sample),
        rng_(rng),
        out_(out),
        acc_std_(std::sqrt(options.acc_noise_variance_m2_s4)),
        gyr_std_(std::sqrt(options.gyr_noise_variance_rad2_s2)) {}

  void record(Eigen::Index i, double t, const Vec8& z, const Eigen::Vector2d& v) {
    const double g = options_.body.gravity_m_s2;
    const double l1 = options_.body.legs.length_m;
    const Eigen::Vector2d command = loop_.command_at(t, z, v);
    const Eigen::Vector2d d = d_half_[static_cast<std::size_t>(2 * i * per_sample_)];
    const Vec8 dz = loop_.derivative(z, command, d);
    out_.t_s(i) = t;
    out_.phi_rad.row(i) = z.head<2>().transpose();
    out_.dphi_rad_s.row(i) = z.segment<2>(2).transpose();
    out_.torque_Nm.row(i) = loop_.torque(z, command).transpose();
    out_.disturbance_Nm.row(i) = d.transpose();
    out_.internal_noise_rad.row(i) = v.transpose();
    const Eigen::Vector3d hip_acc =
        balance::joint_acceleration(z(0), z(2), dz(2), l1, Eigen::Vector3d::Zero());
    const Eigen::Matrix<double, 3, 2> legs = balance::segment_imu_signals(
        z(0), z(2), dz(2), options_.imu_legs, Eigen::Vector3d::Zero(), g);
    const Eigen::Matrix<double, 3, 2> trunk =
        balance::segment_imu_signals(z(1), z(3), dz(3), options_.imu_trunk, hip_acc, g);
    for (int a = 0; a < 3; ++a) {
      out_.imu_legs.acc(i, a) = legs(a, 0) + acc_std_ * normal_(rng_);
      out_.imu_legs.gyr(i, a) = legs(a, 1) + gyr_std_ * normal_(rng_);
      out_.imu_trunk.acc(i, a) = trunk(a, 0) + acc_std_ * normal_(rng_);
      out_.imu_trunk.gyr(i, a) = trunk(a, 1) + gyr_std_ * normal_(rng_);
    }
  }

 private:
  const BalanceOptions& options_;
  const ClosedLoop& loop_;
  const std::vector<Eigen::Vector2d>& d_half_;
  Eigen::Index per_sample_;
  std::mt19937_64& rng_;
  BalanceSimulation& out_;
  std::normal_distribution<double> normal_;
  double acc_std_, gyr_std_;
};

// A fallen body (or a diverged integration) ends the simulation with the reason.
void check_standing(const Vec8& z, double t_next, const BalanceOptions& options) {
  if (!z.allFinite() || z.head<2>().cwiseAbs().maxCoeff() > options.fall_angle_rad) {
    throw ConfigError("the simulated body fell at t = " + number(t_next) + " s (phi = [" +
                      number(z(0)) + ", " + number(z(1)) +
                      "] rad, beyond fall_angle_rad = " + number(options.fall_angle_rad) +
                      "): this controller cannot hold this disturbance. Fix: lower the "
                      "disturbance amplitude or raise the controller's gains");
  }
}

}  // namespace

BalanceSimulation simulate_balance(const BalanceOptions& options) {
  options.validate();
  const biomech::DoublePendulum plant(options.body);

  BalanceSimulation out;
  out.stability = check_stability(plant, options.controller).stability;
  const TimeGrid grid = time_grid(options);
  const double h = grid.h;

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
  const std::vector<Eigen::Vector2d> d_half =
      disturbance_at_half_steps(out.disturbance, h, grid.steps);

  ClosedLoop loop(options, plant);
  allocate(out, grid.samples);
  SampleRecorder recorder(options, loop, d_half, grid.per_sample, rng, out);

  Vec8 z = Vec8::Zero();
  z.head<2>() = options.initial_phi_rad;
  Eigen::Vector2d v = noise.row(0).transpose();
  loop.remember(0, z, v);
  recorder.record(0, 0.0, z, v);
  for (Eigen::Index k = 0; k < grid.steps; ++k) {
    const double t = h * static_cast<double>(k);
    z = loop.rk4_step(z, t, v, d_half, static_cast<std::size_t>(2 * k));
    const double t_next = t + h;
    check_standing(z, t_next, options);
    if ((k + 1) % per_noise == 0) v = noise.row((k + 1) / per_noise).transpose();
    loop.remember(k + 1, z, v);
    if ((k + 1) % grid.per_sample == 0) recorder.record((k + 1) / grid.per_sample, t_next, z, v);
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
