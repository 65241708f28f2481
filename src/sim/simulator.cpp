#include "mova/sim/simulator.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>
#include <string>

#include "../core/option_checks.hpp"
#include "mova/core/error.hpp"
#include "mova/core/rotation.hpp"

namespace mova::sim {
namespace {

using detail::got;
using detail::require;
using detail::require_positive;
using Eigen::Matrix3d;
using Eigen::Vector3d;

bool in_any(const std::vector<TimeInterval>& intervals, double t) {
  return std::any_of(intervals.begin(), intervals.end(),
                     [t](const TimeInterval& iv) { return iv.contains(t); });
}

void require_interval(const TimeInterval& iv, const std::string& name) {
  require(std::isfinite(iv.start_s) && std::isfinite(iv.end_s) && iv.end_s > iv.start_s,
          name + " needs finite start_s < end_s (got [" + detail::number(iv.start_s) + ", " +
              detail::number(iv.end_s) +
              ")). Fix: give the interval in s from the start of the recording");
}

/// State of one sensor channel while sampling: current bias and the per-sample constants.
struct Channel {
  const TriadErrors& err;
  Vector3d bias;
  Vector3d noise_std;
  Vector3d step_std;

  Channel(const TriadErrors& e, double rate_hz)
      : err(e),
        bias(e.bias),
        noise_std(e.noise_std(rate_hz)),
        step_std(e.bias_random_walk / std::sqrt(rate_hz)) {}

  /// y = D x + b + e, clipped; draws three normals for e and three for the bias step.
  Vector3d measure(const Vector3d& x, std::mt19937_64& rng, std::normal_distribution<double>& n) {
    Vector3d e;
    for (int i = 0; i < 3; ++i) e(i) = noise_std(i) * n(rng);
    const Vector3d y = (err.gain * x + bias + e).cwiseMax(-err.range).cwiseMin(err.range);
    return y;
  }
  void step_bias(std::mt19937_64& rng, std::normal_distribution<double>& n) {
    for (int i = 0; i < 3; ++i) bias(i) += step_std(i) * n(rng);
  }
};

Matrix3d near_identity(double d0, double d1, double d2, double m01, double m02, double m12,
                       bool symmetric) {
  Matrix3d m;
  m << d0, m01, m02, symmetric ? m01 : -m01, d1, m12, symmetric ? m02 : -m02,
      symmetric ? m12 : -m12, d2;
  return m;
}

}  // namespace

Eigen::Vector3d TriadErrors::noise_std(double rate_hz) const {
  // White noise of density N [unit/√Hz] sampled at fs has per-sample std N·√fs (the convention
  // under which the Allan deviation at τ = 1 s equals N).
  return noise_density * std::sqrt(rate_hz);
}

void TriadErrors::validate(std::string_view sensor) const {
  const std::string s(sensor);
  require(gain.allFinite() && std::abs(gain.determinant()) > 1e-6,
          s + ": gain D must be finite and invertible (|det D| > 1e-6). Fix: use a matrix near "
              "the identity");
  require(bias.allFinite(), s + ": bias must be finite. Fix: give the bias in the sensor's unit");
  require(noise_density.allFinite() && (noise_density.array() >= 0.0).all(),
          s + ": noise_density must be finite and >= 0 per axis. Fix: 0 for no noise");
  require(bias_random_walk.allFinite() && (bias_random_walk.array() >= 0.0).all(),
          s + ": bias_random_walk must be finite and >= 0 per axis. Fix: 0 for a constant bias");
  require(range > 0.0, s + ": range must be > 0" + got(range) +
                           ". Fix: use the sensor's full scale, or infinity for no saturation");
}

SensorModel SensorModel::ideal() { return {}; }

SensorModel SensorModel::mems() {
  constexpr double kDeg = 3.14159265358979323846 / 180.0;
  SensorModel m;
  m.acc.gain = near_identity(1.008, 0.993, 1.004, 0.004, -0.003, 0.005, false);
  m.acc.bias = Vector3d(0.08, -0.12, 0.15);                             // ~10 mg
  m.acc.noise_density = Vector3d::Constant(300e-6 * kStandardGravity);  // 300 µg/√Hz
  m.acc.bias_random_walk = Vector3d::Constant(5e-5);
  m.acc.range = 16.0 * kStandardGravity;
  m.gyr.gain = near_identity(1.003, 0.997, 1.002, 0.002, -0.001, 0.0015, false);
  m.gyr.bias = Vector3d(0.012, -0.018, 0.008);            // ~1 °/s
  m.gyr.noise_density = Vector3d::Constant(0.01 * kDeg);  // 0.01 °/s/√Hz
  m.gyr.bias_random_walk = Vector3d::Constant(2e-5);
  m.gyr.range = 2000.0 * kDeg;
  m.mag.gain = near_identity(1.02, 0.98, 1.01, 0.01, -0.005, 0.008, true);  // soft iron
  m.mag.bias = Vector3d(12.0, -8.0, 5.0);                                   // hard iron
  m.mag.noise_density = Vector3d::Constant(0.015);
  m.mag.range = 4900.0;
  return m;
}

void SensorModel::validate() const {
  acc.validate("sensor.acc");
  gyr.validate("sensor.gyr");
  mag.validate("sensor.mag");
}

void SimulationOptions::validate() const {
  // The message keeps "rate_hz must be > 0" as its start: callers and tests look for it.
  require(std::isfinite(rate_hz) && rate_hz > 0.0,
          "SimulationOptions: rate_hz must be > 0 and finite" + got(rate_hz) +
              ". Fix: use the sensor's sampling rate, e.g. 100");
  require_positive(gravity_m_s2, "SimulationOptions: gravity_m_s2", "use kStandardGravity");
  require_positive(field_strength_uT, "SimulationOptions: field_strength_uT",
                   "use the local field, e.g. 50 uT");
  require(dip_deg >= -90.0 && dip_deg <= 90.0, "SimulationOptions: dip_deg must be in [-90, 90]" +
                                                   got(dip_deg) +
                                                   ". Fix: use the local inclination, e.g. 65");
  require(dropout_probability >= 0.0 && dropout_probability < 1.0,
          "SimulationOptions: dropout_probability must be in [0, 1)" + got(dropout_probability) +
              ". Fix: 0 for no random dropouts");
  for (std::size_t i = 0; i < dropouts.size(); ++i) {
    require_interval(dropouts[i], "SimulationOptions: dropouts[" + std::to_string(i) + "]");
  }
  for (std::size_t i = 0; i < disturbances.size(); ++i) {
    const std::string name = "SimulationOptions: disturbances[" + std::to_string(i) + "]";
    require_interval(disturbances[i].interval, name + ".interval");
    require(disturbances[i].field_n_uT.allFinite(),
            name + ".field_n_uT must be finite. Fix: give the added field in uT");
  }
  sensor.validate();
}

SimulatedRecording describe_simulation(const SimulationOptions& options) {
  SimulatedRecording out;
  out.sensor = options.sensor;
  out.frame = options.frame;
  out.seed = options.seed;
  out.g_up_n = g_up_n(options.frame, options.gravity_m_s2);
  out.m_n = magnetic_field_n(options.frame, options.field_strength_uT, options.dip_deg);
  out.acc_noise_std = options.sensor.acc.noise_std(options.rate_hz);
  out.gyr_noise_std = options.sensor.gyr.noise_std(options.rate_hz);
  out.mag_noise_std = options.sensor.mag.noise_std(options.rate_hz);
  return out;
}

SimulatedRecording simulate(const Trajectory& trajectory, const SimulationOptions& options) {
  options.validate();
  require(static_cast<bool>(trajectory.state),
          "simulate: the trajectory has no state function. Fix: build it with one of the "
          "trajectory functions (static_pose, random_motion, ...)");
  require_positive(trajectory.duration_s, "simulate: the trajectory's duration_s",
                   "give the trajectory a length in s");
  const double dt = 1.0 / options.rate_hz;
  // floor with a little slack so that durations that are whole multiples of T keep the last
  // sample. The count is checked as a double, before any conversion to an integer.
  const double n_double = std::floor(trajectory.duration_s * options.rate_hz + 1e-9) + 1.0;
  require(n_double <= kMaxSimulationSamples,
          "simulate: duration_s * rate_hz gives " + detail::number(n_double) +
              " samples, more than the cap kMaxSimulationSamples = 1e9. Fix: shorten the "
              "trajectory or lower rate_hz");
  const auto n_total = static_cast<Eigen::Index>(n_double);

  SimulatedRecording out = describe_simulation(options);
  Recording& rec = out.recording;
  GroundTruth& gt = out.truth;
  rec.t_s.resize(n_total);
  rec.imus.resize(1);
  ImuSamples& imu = rec.imus[0];
  imu.acc.resize(n_total, 3);
  imu.gyr.resize(n_total, 3);
  if (options.with_mag) imu.mag.resize(n_total, 3);
  gt.q_ns.resize(n_total, 4);
  gt.gyr.resize(n_total, 3);
  gt.acc.resize(n_total, 3);
  gt.mag.resize(n_total, 3);
  gt.position.resize(n_total, 3);
  gt.velocity.resize(n_total, 3);
  gt.acc_bias.resize(n_total, 3);
  gt.gyr_bias.resize(n_total, 3);
  gt.mag_bias.resize(n_total, 3);
  gt.mag_disturbed.resize(n_total);

  std::mt19937_64 rng(options.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  Channel acc(options.sensor.acc, options.rate_hz);
  Channel gyr(options.sensor.gyr, options.rate_hz);
  Channel mag(options.sensor.mag, options.rate_hz);

  Eigen::Index kept = 0;
  for (Eigen::Index k = 0; k < n_total; ++k) {
    const double t = static_cast<double>(k) * dt;
    const PoseState s = trajectory.state(t);
    const double q_norm = to_wxyz(s.q_ns).norm();
    require(to_wxyz(s.q_ns).allFinite() && q_norm > 0.0 && s.omega_s.allFinite() &&
                s.p_n.allFinite() && s.v_n.allFinite() && s.a_n.allFinite(),
            "simulate: the trajectory's state at sample " + std::to_string(k) +
                " (t = " + detail::number(t) +
                " s) is not finite or has a zero quaternion. Fix: check the functions the "
                "trajectory was built from");
    const Eigen::Quaterniond q_ns = normalize(s.q_ns);
    const Matrix3d r_sn = rotation_matrix(q_ns).transpose();
    Vector3d field_n = out.m_n;
    bool disturbed = false;
    for (const MagneticDisturbance& d : options.disturbances) {
      if (d.interval.contains(t)) {
        field_n += d.field_n_uT;
        disturbed = true;
      }
    }
    // Thesis (3.6) with R^{SG} = R(q_ns)ᵀ: f_s = R(q_ns)ᵀ (a_n + g_up).
    const Vector3d f_s = r_sn * (s.a_n + out.g_up_n);
    const Vector3d m_s = r_sn * field_n;
    const Vector3d b_a = acc.bias, b_g = gyr.bias, b_m = mag.bias;
    // thesis (3.31): y = D x + b + e. Draw order is fixed (acc, gyr, mag, bias steps, dropout).
    const Vector3d y_a = acc.measure(f_s, rng, normal);
    const Vector3d y_g = gyr.measure(s.omega_s, rng, normal);
    const Vector3d y_m = mag.measure(m_s, rng, normal);
    acc.step_bias(rng, normal);
    gyr.step_bias(rng, normal);
    mag.step_bias(rng, normal);
    const bool lost_at_random = uniform(rng) < options.dropout_probability;
    if (lost_at_random || in_any(options.dropouts, t)) continue;

    rec.t_s(kept) = t;
    imu.acc.row(kept) = y_a.transpose();
    imu.gyr.row(kept) = y_g.transpose();
    if (options.with_mag) imu.mag.row(kept) = y_m.transpose();
    gt.q_ns.row(kept) = to_wxyz(q_ns).transpose();
    gt.gyr.row(kept) = s.omega_s.transpose();
    gt.acc.row(kept) = f_s.transpose();
    gt.mag.row(kept) = m_s.transpose();
    gt.position.row(kept) = s.p_n.transpose();
    gt.velocity.row(kept) = s.v_n.transpose();
    gt.acc_bias.row(kept) = b_a.transpose();
    gt.gyr_bias.row(kept) = b_g.transpose();
    gt.mag_bias.row(kept) = b_m.transpose();
    gt.mag_disturbed(kept) = disturbed ? 1.0 : 0.0;
    ++kept;
  }
  MOVA_ENSURE(kept >= 0 && kept <= n_total, "simulate: sample count out of range");
  rec.t_s.conservativeResize(kept);
  imu.acc.conservativeResize(kept, 3);
  imu.gyr.conservativeResize(kept, 3);
  if (options.with_mag) imu.mag.conservativeResize(kept, 3);
  gt.q_ns.conservativeResize(kept, 4);
  for (Samples3* m : {&gt.gyr, &gt.acc, &gt.mag, &gt.position, &gt.velocity, &gt.acc_bias,
                      &gt.gyr_bias, &gt.mag_bias}) {
    m->conservativeResize(kept, 3);
  }
  gt.mag_disturbed.conservativeResize(kept);

  rec.nominal_rate_hz = options.rate_hz;
  rec.resampled = false;
  rec.provenance.source = "simulator: " + trajectory.description;
  rec.provenance.format = "simulated";
  std::ostringstream note;
  note << "navigation frame " << to_string(options.frame) << ", |g| = " << options.gravity_m_s2
       << " m/s^2, |m| = " << options.field_strength_uT << " uT, dip " << options.dip_deg
       << " deg, seed " << options.seed;
  rec.provenance.notes.push_back(note.str());
  if (kept < n_total) {
    rec.provenance.notes.push_back(std::to_string(n_total - kept) +
                                   " samples dropped (gaps left in the time stamps)");
  }
  return out;
}

std::vector<ExtraColumn> truth_columns(const SimulatedRecording& sim) {
  const GroundTruth& gt = sim.truth;
  std::vector<ExtraColumn> cols;
  const char* q_names[] = {"true_qw", "true_qx", "true_qy", "true_qz"};
  for (int i = 0; i < 4; ++i) cols.push_back({q_names[i], gt.q_ns.col(i)});
  const std::pair<const char*, const Samples3*> triads[] = {
      {"true_gyr", &gt.gyr},           {"true_acc", &gt.acc},
      {"true_mag", &gt.mag},           {"true_pos", &gt.position},
      {"true_vel", &gt.velocity},      {"true_acc_bias", &gt.acc_bias},
      {"true_gyr_bias", &gt.gyr_bias}, {"true_mag_bias", &gt.mag_bias}};
  const char* axes[] = {"_x", "_y", "_z"};
  for (const auto& [name, m] : triads) {
    for (int i = 0; i < 3; ++i) cols.push_back({std::string(name) + axes[i], m->col(i)});
  }
  cols.push_back({"true_mag_disturbed", gt.mag_disturbed});
  cols.insert(cols.end(), sim.extra_truth.begin(), sim.extra_truth.end());
  return cols;
}

}  // namespace mova::sim
