#include "mova/sim/held_phone.hpp"

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "../core/option_checks.hpp"
#include "mova/core/error.hpp"
#include "mova/sim/trajectory.hpp"

namespace mova::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

void require_range(double value, double low, double high, const char* name, const char* unit) {
  detail::require_option(std::isfinite(value) && value >= low && value <= high,
                         std::string("HeldPhoneOptions::") + name,
                         "in [" + detail::number(low) + ", " + detail::number(high) + "] " + unit,
                         value, "give a value in that range");
}

// One slow sinusoid of the sway: amplitude (a fraction of the largest), frequency, phase and a
// random unit direction (or rotation axis).
struct SwayComponent {
  double weight = 0.0;
  double omega = 0.0;
  double phase = 0.0;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();
};

std::array<SwayComponent, 3> draw_sway(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> weight(0.5, 1.0);
  std::uniform_real_distribution<double> freq(0.1, 0.5);
  std::uniform_real_distribution<double> phase(0.0, 2.0 * kPi);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::array<SwayComponent, 3> out;
  for (SwayComponent& c : out) {
    c.weight = weight(rng);
    c.omega = 2.0 * kPi * freq(rng);
    c.phase = phase(rng);
    c.axis = Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
  }
  return out;
}

Eigen::Vector3d sway_at(const std::array<SwayComponent, 3>& sway, double scale, double t) {
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  for (const SwayComponent& c : sway)
    v += scale * c.weight * std::sin(c.omega * t + c.phase) * c.axis;
  return v;
}

}  // namespace

void HeldPhoneOptions::validate() const {
  require_range(duration_s, 2.0, 3600.0, "duration_s", "s");
  require_range(tremor_amplitude_mm, 0.0, 20.0, "tremor_amplitude_mm", "mm");
  require_range(tremor_frequency_hz, 3.0, 12.0, "tremor_frequency_hz", "Hz");
  require_range(rotation_deg, 0.0, 5.0, "rotation_deg", "deg");
  require_range(sway_amplitude_m, 0.0, 0.2, "sway_amplitude_m", "m");
  require_range(sway_rotation_deg, 0.0, 45.0, "sway_rotation_deg", "deg");
  detail::require_option(tremor_direction_n.allFinite() && tremor_direction_n.norm() >= 1e-9,
                         "HeldPhoneOptions::tremor_direction_n", "a finite non-zero vector",
                         tremor_direction_n.norm(),
                         "give the direction of the tremor displacement in the navigation frame");
}

SimulatedRecording simulate_held_phone(const HeldPhoneOptions& options,
                                       const SimulationOptions& sim) {
  options.validate();
  sim.validate();
  std::mt19937_64 rng(options.seed);
  const std::array<SwayComponent, 3> position_sway = draw_sway(rng);
  const std::array<SwayComponent, 3> rotation_sway = draw_sway(rng);
  std::normal_distribution<double> normal(0.0, 1.0);
  const Eigen::Vector3d tremor_axis =
      Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
  const double tremor_phase_lag = std::uniform_real_distribution<double>(0.0, 2.0 * kPi)(rng);

  const double amplitude_m = 1e-3 * options.tremor_amplitude_mm;
  const double omega0 = 2.0 * kPi * options.tremor_frequency_hz;
  const Eigen::Vector3d u = options.tremor_direction_n.normalized();
  const double sway_m = options.sway_amplitude_m;
  const double sway_rad = options.sway_rotation_deg * kPi / 180.0;
  const double tremor_rad = options.rotation_deg * kPi / 180.0;
  // Held upright in front of the user, the screen tilted 60° back from vertical.
  const Eigen::Quaterniond q0(Eigen::AngleAxisd(kPi / 3.0, Eigen::Vector3d::UnitX()));
  const Eigen::Vector3d p0(0.0, 0.3, 1.2);

  const auto tremor_at = [amplitude_m, omega0, u](double t) {
    return Eigen::Vector3d(amplitude_m * std::sin(omega0 * t) * u);
  };
  const auto position = [=](double t) -> Eigen::Vector3d {
    return p0 + sway_at(position_sway, sway_m, t) + tremor_at(t);
  };
  const auto orientation = [=](double t) -> Eigen::Quaterniond {
    const Eigen::Vector3d theta =
        sway_at(rotation_sway, sway_rad, t) +
        tremor_rad * std::sin(omega0 * t + tremor_phase_lag) * tremor_axis;
    const double angle = theta.norm();
    if (angle < 1e-15) return q0;
    return q0 * Eigen::Quaterniond(Eigen::AngleAxisd(angle, theta / angle));
  };
  char description[160];
  std::snprintf(description, sizeof description,
                "held phone, no rest: %.2f mm tremor at %.2f Hz on slow sway, %.0f s",
                options.tremor_amplitude_mm, options.tremor_frequency_hz, options.duration_s);
  SimulatedRecording out =
      simulate(from_pose_functions(orientation, position, options.duration_s, description), sim);

  const Eigen::VectorXd& t = out.recording.t_s;
  const Eigen::Index n = t.size();
  std::array<ExtraColumn, 5> truth{
      ExtraColumn{"true_tremor_x_m", Eigen::VectorXd(n)},
      ExtraColumn{"true_tremor_y_m", Eigen::VectorXd(n)},
      ExtraColumn{"true_tremor_z_m", Eigen::VectorXd(n)},
      ExtraColumn{"true_tremor_amplitude_m", Eigen::VectorXd::Constant(n, amplitude_m)},
      ExtraColumn{"true_tremor_frequency_hz",
                  Eigen::VectorXd::Constant(n, options.tremor_frequency_hz)}};
  // The tremor in the recording's navigation frame: the position above is in `sim.frame`.
  for (Eigen::Index k = 0; k < n; ++k) {
    const Eigen::Vector3d d = tremor_at(t(k));
    for (int axis = 0; axis < 3; ++axis) truth[static_cast<std::size_t>(axis)].values(k) = d(axis);
  }
  for (ExtraColumn& c : truth) out.extra_truth.push_back(std::move(c));
  return out;
}

}  // namespace mova::sim
