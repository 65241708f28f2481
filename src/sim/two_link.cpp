#include "mova/sim/two_link.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <numbers>
#include <random>
#include <string>
#include <utility>

#include "../core/option_checks.hpp"
#include "mova/core/error.hpp"
#include "mova/core/frames.hpp"
#include "mova/core/rotation.hpp"

namespace mova::sim {
namespace {

using detail::require;
using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;
constexpr double kPi = std::numbers::pi;

constexpr double kRampS = 2.0;             // [s] fade-in of the motion after the rest
constexpr double kMaxLeverM = 5.0;         // [m] |r_i| bound
constexpr double kMaxFrequencyHz = 5.0;    // from_pose_functions() is accurate below ~5 Hz
constexpr double kMaxStaStd = 0.1;         // [m/rad] 17× the thesis' value
constexpr double kJointAmplitudeM = 0.03;  // [m] bound of each joint-translation component
constexpr double kJointMinHz = 0.1;        // joint translation band
constexpr double kJointMaxHz = 0.5;
constexpr double kCircleSwing = 0.2;  // link 1's swing in kCircles, relative to A
constexpr std::uint64_t kStaStream = 0x5851f42d4c957f2dULL;  // H draws: a stream of their own

/// Quintic fade 10τ³ − 15τ⁴ + 6τ⁵, clamped to [0, 1].
double fade(double t, double rest) {
  const double tau = std::clamp((t - rest) / kRampS, 0.0, 1.0);
  const double t2 = tau * tau;
  return t2 * tau * (10.0 - 15.0 * tau + 6.0 * t2);
}

/// A sum of sinusoids Σ a_j sin(ω_j t + φ_j).
struct SineSum {
  std::array<double, 3> amp{}, omega{}, phase{};
  int n = 0;
  [[nodiscard]] double operator()(double t) const {
    double f = 0.0;
    for (int j = 0; j < n; ++j) f += amp[j] * std::sin(omega[j] * t + phase[j]);
    return f;
  }
};

/// n sinusoids with frequencies uniform in [f_lo, f_hi] Hz and amplitudes summing to `total`.
SineSum draw_sum(std::mt19937_64& rng, int n, double total, double f_lo, double f_hi) {
  std::uniform_real_distribution<double> freq(f_lo, f_hi);
  std::uniform_real_distribution<double> phase(0.0, 2.0 * kPi);
  std::uniform_real_distribution<double> weight(0.5, 1.0);
  SineSum s;
  s.n = n;
  double sum = 0.0;
  for (int j = 0; j < n; ++j) {
    s.amp[j] = weight(rng);
    sum += s.amp[j];
    s.omega[j] = 2.0 * kPi * freq(rng);
    s.phase[j] = phase(rng);
  }
  for (int j = 0; j < n; ++j) s.amp[j] *= total / sum;
  return s;
}

/// The closed-form pose of both links.
struct Model {
  TwoLinkOptions o;
  Quaterniond q10;                              // link 1 at rest, sensor 1 → nav
  Vector3d pj0 = Vector3d::Zero();              // joint at rest, nav [m]
  std::array<SineSum, 3> phi1, phi_rel, joint;  // kRandom rotation vectors; joint translation
  double alpha = 0.0, beta = 0.0;               // swing phases
  bool planar_joint = false;                    // joint moves only ⟂ link 1's y axis

  [[nodiscard]] Quaterniond q1(double t) const {
    const double w = fade(t, o.initial_rest_s);
    const double a = o.amplitude_rad, om = 2.0 * kPi * o.max_frequency_hz;
    Vector3d phi = Vector3d::Zero();
    switch (o.motion) {
      case TwoLinkMotion::kRandom:
        for (int k = 0; k < 3; ++k) phi(k) = w * phi1[k](t);
        break;
      case TwoLinkMotion::kSwingPlane:
        phi.y() = w * a * std::sin(om * t + alpha);
        break;
      case TwoLinkMotion::kCircles:
        phi.y() = kCircleSwing * w * a * std::sin(0.5 * om * t + alpha);
        break;
    }
    return quat_mul(q10, quat_from_rotvec<double>(phi));
  }

  [[nodiscard]] Quaterniond q_rel(double t) const {
    const double w = fade(t, o.initial_rest_s);
    const double a = o.amplitude_rad, om = 2.0 * kPi * o.max_frequency_hz;
    switch (o.motion) {
      case TwoLinkMotion::kRandom: {
        Vector3d phi;
        for (int k = 0; k < 3; ++k) phi(k) = w * phi_rel[k](t);
        return quat_from_rotvec<double>(phi);
      }
      case TwoLinkMotion::kSwingPlane:
        return quat_from_rotvec<double>(Vector3d(0.0, w * a * std::sin(om * t + beta), 0.0));
      case TwoLinkMotion::kCircles: {
        // Cone without twist: tilt by wA about y, conjugated by the turn ψ about x.
        const Quaterniond spin = quat_from_rotvec<double>(Vector3d(om * t, 0.0, 0.0));
        const Quaterniond tilt = quat_from_rotvec<double>(Vector3d(0.0, w * a, 0.0));
        return quat_mul(quat_mul(spin, tilt), conjugate(spin));
      }
    }
    return Quaterniond::Identity();
  }

  [[nodiscard]] Quaterniond q2(double t) const { return quat_mul(q1(t), q_rel(t)); }

  [[nodiscard]] Vector3d p_joint(double t) const {
    const double w = fade(t, o.initial_rest_s);
    Vector3d d(joint[0](t), joint[1](t), joint[2](t));
    if (planar_joint) {
      d.y() = 0.0;  // in link 1's rest frame: no motion along the common y axis
      d = rotate(q10, d);
    }
    return pj0 + w * d;
  }
};

std::shared_ptr<const Model> build_model(const TwoLinkOptions& link, NavFrame frame) {
  link.validate();
  auto m = std::make_shared<Model>();
  m->o = link;
  // Sensor 1's x axis up (a thigh above the knee), then turned about the vertical; in NED up
  // is −z, so the tilt about y changes sign.
  const double up = up_n(frame).z();
  const Quaterniond x_up = quat_from_rotvec<double>(Vector3d(0.0, -up * kPi / 2.0, 0.0));
  m->q10 = quat_mul(quat_from_rotvec<double>(Vector3d(0.0, 0.0, 0.4)), x_up);
  m->pj0 = 0.5 * up_n(frame);
  std::mt19937_64 rng(link.seed);
  const double f = link.max_frequency_hz;
  // Fixed draw order (φ_1, φ_rel, joint, phases), used or not, so that every motion draws the
  // same joint translation for the same seed.
  for (auto& s : m->phi1) s = draw_sum(rng, 3, link.amplitude_rad, 0.1 * f, f);
  for (auto& s : m->phi_rel) s = draw_sum(rng, 3, link.amplitude_rad, 0.1 * f, f);
  for (auto& s : m->joint) s = draw_sum(rng, 2, kJointAmplitudeM, kJointMinHz, kJointMaxHz);
  std::uniform_real_distribution<double> phase(0.0, 2.0 * kPi);
  m->alpha = phase(rng);
  m->beta = phase(rng);
  m->planar_joint = link.motion == TwoLinkMotion::kSwingPlane;
  return m;
}

/// ω̇ by central differences of the gyroscope samples (one-sided at the ends), thesis (6.8).
Samples3 angular_acceleration(const Samples3& gyr, double dt) {
  const Eigen::Index n = gyr.rows();
  Samples3 out = Samples3::Zero(n, 3);
  if (n < 2) return out;
  for (Eigen::Index k = 1; k + 1 < n; ++k)
    out.row(k) = (gyr.row(k + 1) - gyr.row(k - 1)) / (2 * dt);
  out.row(0) = (gyr.row(1) - gyr.row(0)) / dt;
  out.row(n - 1) = (gyr.row(n - 1) - gyr.row(n - 2)) / dt;
  return out;
}

void require_lever(const Vector3d& r, const char* name) {
  require(r.allFinite() && r.norm() <= kMaxLeverM,
          std::string("TwoLinkOptions: ") + name +
              " must be finite with norm <= 5 m (the joint centre -> sensor vector)" +
              detail::got(r.norm()) + ". Fix: give the lever arm in m, e.g. [0.334 0 0.028]");
}

}  // namespace

void TwoLinkOptions::validate() const {
  require_lever(r1_m, "r1_m");
  require_lever(r2_m, "r2_m");
  require(motion == TwoLinkMotion::kRandom || motion == TwoLinkMotion::kSwingPlane ||
              motion == TwoLinkMotion::kCircles,
          "TwoLinkOptions: motion must be kRandom, kSwingPlane or kCircles (got " +
              std::to_string(static_cast<int>(motion)) + "). Fix: use one of the enumerators");
  detail::require_non_negative(initial_rest_s, "TwoLinkOptions: initial_rest_s",
                               "use e.g. 5 s of rest (0 for none)");
  require(std::isfinite(duration_s) && duration_s > initial_rest_s,
          "TwoLinkOptions: duration_s must be finite and > initial_rest_s" +
              detail::got(duration_s) +
              ". Fix: make the recording longer than the initial rest, "
              "e.g. 60 s");
  require(std::isfinite(amplitude_rad) && amplitude_rad >= 0.0 && amplitude_rad <= kPi,
          "TwoLinkOptions: amplitude_rad must be in [0, pi]" + detail::got(amplitude_rad) +
              ". Fix: use e.g. 1 rad (0 for no rotation)");
  require(std::isfinite(max_frequency_hz) && max_frequency_hz > 0.0 &&
              max_frequency_hz <= kMaxFrequencyHz,
          "TwoLinkOptions: max_frequency_hz must be in (0, 5] Hz" + detail::got(max_frequency_hz) +
              ". Fix: use e.g. 1.5 Hz (human movement is slower than 5 Hz)");
  require(std::isfinite(sta_std_m_per_rad) && sta_std_m_per_rad >= 0.0 &&
              sta_std_m_per_rad <= kMaxStaStd,
          "TwoLinkOptions: sta_std_m_per_rad must be in [0, 0.1] m/rad" +
              detail::got(sta_std_m_per_rad) +
              ". Fix: use 0 for no soft-tissue artefact or the thesis' 18/pi mm/rad = 0.0057");
}

std::vector<Trajectory> two_link_trajectories(const TwoLinkOptions& link, NavFrame frame) {
  std::shared_ptr<const Model> m = build_model(link, frame);
  const std::string what =
      std::string("two links on a spherical joint (") + to_string(link.motion) + ")";
  const Vector3d r1 = link.r1_m, r2 = link.r2_m;
  return {
      from_pose_functions(
          [m](double t) { return m->q1(t); },
          [m, r1](double t) { return Vector3d(m->p_joint(t) + rotate(m->q1(t), r1)); },
          link.duration_s, what + ", sensor 1"),
      from_pose_functions(
          [m](double t) { return m->q2(t); },
          [m, r2](double t) { return Vector3d(m->p_joint(t) + rotate(m->q2(t), r2)); },
          link.duration_s, what + ", sensor 2"),
  };
}

TwoLinkRecording simulate_two_link(const TwoLinkOptions& link, const SimulationOptions& sim) {
  link.validate();
  sim.validate();
  require(sim.dropouts.empty() && sim.dropout_probability == 0.0,
          "simulate_two_link: SimulationOptions must have no dropouts (got " +
              std::to_string(sim.dropouts.size()) + " intervals, dropout_probability " +
              detail::number(sim.dropout_probability) +
              "). Fix: clear dropouts and set dropout_probability = 0 (both IMUs share the time "
              "stamps)");
  const std::vector<Trajectory> traj = two_link_trajectories(link, sim.frame);
  SimulationOptions sim2 = sim;
  sim2.seed = sim.seed + 1;  // a different noise for sensor 2
  SimulatedRecording s1 = simulate(traj[0], sim);
  SimulatedRecording s2 = simulate(traj[1], sim2);
  MOVA_ENSURE(s1.recording.size() == s2.recording.size(),
              "simulate_two_link: the sensors have different sample counts");

  TwoLinkRecording out;
  out.r1_m = link.r1_m;
  out.r2_m = link.r2_m;
  // thesis (6.29): H's elements N(0, std²); drawn as std · N(0, 1) from a stream of their own.
  std::mt19937_64 rng(link.seed ^ kStaStream);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (Matrix3d* h : {&out.H1, &out.H2}) {
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) (*h)(r, c) = link.sta_std_m_per_rad * normal(rng);
    }
  }
  const double dt = 1.0 / sim.rate_hz;
  if (link.sta_std_m_per_rad > 0.0) {
    s1.recording.imus[0].acc += angular_acceleration(s1.truth.gyr, dt) * out.H1.transpose();
    s2.recording.imus[0].acc += angular_acceleration(s2.truth.gyr, dt) * out.H2.transpose();
  }

  out.recording = std::move(s1.recording);
  out.recording.imus.push_back(std::move(s2.recording.imus[0]));
  out.recording.provenance.source = std::string("simulator: two links on a spherical joint (") +
                                    to_string(link.motion) +
                                    "), imus[0] = sensor 1, imus[1] = "
                                    "sensor 2";
  out.recording.provenance.format = "simulated";
  out.recording.provenance.notes.push_back("sensor 2: noise seed " + std::to_string(sim2.seed) +
                                           "; trajectory seed " + std::to_string(link.seed) +
                                           "; r_i = joint centre -> sensor i in sensor i's frame");
  if (link.sta_std_m_per_rad > 0.0) {
    out.recording.provenance.notes.push_back(
        "soft-tissue artefact H_i * dw_i/dt added to acc (thesis (6.29)), elements ~ N(0, (" +
        detail::number(link.sta_std_m_per_rad) + " m/rad)^2)");
  }
  out.truth1 = std::move(s1.truth);
  out.truth2 = std::move(s2.truth);
  return out;
}

std::vector<ExtraColumn> two_link_columns(const TwoLinkRecording& rec) {
  std::vector<ExtraColumn> cols;
  const char* q_names[] = {"true2_qw", "true2_qx", "true2_qy", "true2_qz"};
  for (int i = 0; i < 4; ++i) cols.push_back({q_names[i], rec.truth2.q_ns.col(i)});
  const Eigen::Index n = rec.recording.size();
  const char* axes[] = {"x", "y", "z"};
  for (int s = 0; s < 2; ++s) {
    const Vector3d& r = s == 0 ? rec.r1_m : rec.r2_m;
    for (int i = 0; i < 3; ++i) {
      cols.push_back({"true_r" + std::to_string(s + 1) + "_" + axes[i] + "_m",
                      Eigen::VectorXd::Constant(n, r(i))});
    }
  }
  return cols;
}

}  // namespace mova::sim
