// OrientationOptions: validation, the thesis preset and names.

#include "mova/orientation/options.hpp"

#include <cmath>
#include <sstream>

#include "mova/core/error.hpp"

namespace mova {
namespace {

void require(bool ok, const char* name, const char* constraint, double value) {
  if (ok) return;
  std::ostringstream s;
  s.precision(17);
  s << "OrientationOptions::" << name << " must be " << constraint << " (got " << value << ")";
  throw ConfigError(s.str());
}

void positive(double v, const char* name) { require(std::isfinite(v) && v > 0.0, name, "finite and > 0", v); }
void non_negative(double v, const char* name) {
  require(std::isfinite(v) && v >= 0.0, name, "finite and >= 0", v);
}

}  // namespace

std::string to_string(MagnetometerUse use) {
  switch (use) {
    case MagnetometerUse::kNone: return "none";
    case MagnetometerUse::kInitialHeading: return "initial-heading";
    case MagnetometerUse::kHeading: return "heading";
    case MagnetometerUse::kVector: return "vector";
  }
  return "?";
}

OrientationOptions OrientationOptions::thesis() {
  OrientationOptions o;
  o.magnetometer = MagnetometerUse::kVector;
  o.estimate_bias = false;
  o.acc_lowpass_tau_s = 0.0;
  o.acc_noise_m_s2 = 0.1;
  o.gyr_noise_density_rad_s_sqrt_hz = 1e-4;
  o.gyr_scale_uncertainty = 0.0;
  o.rest_detection = false;
  o.mag_rejection = false;
  return o;
}

void OrientationOptions::validate() const {
  positive(gravity_m_s2, "gravity_m_s2");
  non_negative(init_rest_max_start_s, "init_rest_max_start_s");
  positive(init_fallback_window_s, "init_fallback_window_s");
  stationary.validate();
  positive(gyr_noise_density_rad_s_sqrt_hz, "gyr_noise_density_rad_s_sqrt_hz");
  non_negative(gyr_scale_uncertainty, "gyr_scale_uncertainty");
  positive(bias_initial_std_rad_s, "bias_initial_std_rad_s");
  non_negative(bias_random_walk_rad_s_sqrt_s, "bias_random_walk_rad_s_sqrt_s");
  positive(acc_gate_rel, "acc_gate_rel");
  non_negative(acc_lowpass_tau_s, "acc_lowpass_tau_s");
  positive(acc_noise_m_s2, "acc_noise_m_s2");
  positive(rest_gyr_deviation_max_rad_s, "rest_gyr_deviation_max_rad_s");
  positive(rest_gyr_max_rad_s, "rest_gyr_max_rad_s");
  positive(rest_acc_deviation_max_m_s2, "rest_acc_deviation_max_m_s2");
  positive(rest_min_duration_s, "rest_min_duration_s");
  positive(rest_filter_tau_s, "rest_filter_tau_s");
  non_negative(rest_gyr_noise_floor_rad_s, "rest_gyr_noise_floor_rad_s");
  positive(mag_heading_noise_rad, "mag_heading_noise_rad");
  positive(mag_noise_uT, "mag_noise_uT");
  positive(mag_norm_tolerance_rel, "mag_norm_tolerance_rel");
  positive(mag_dip_tolerance_deg, "mag_dip_tolerance_deg");
  non_negative(mag_min_undisturbed_s, "mag_min_undisturbed_s");
  positive(mag_new_reference_s, "mag_new_reference_s");
}

}  // namespace mova
