// OrientationOptions: validation, the thesis preset and names.

#include "mova/orientation/options.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "../core/option_checks.hpp"
#include "mova/core/error.hpp"

namespace mova::orientation {
namespace {

void require(bool ok, const char* name, const char* constraint, double value) {
  mova::detail::require_option(ok, std::string("OrientationOptions::") + name, constraint, value,
                               "use the default (OrientationOptions{}) or the thesis preset");
}

void positive(double v, const char* name) {
  require(std::isfinite(v) && v > 0.0, name, "finite and > 0", v);
}
void non_negative(double v, const char* name) {
  require(std::isfinite(v) && v >= 0.0, name, "finite and >= 0", v);
}

struct Member {
  const char* name;
  double OrientationOptions::*number;
  bool OrientationOptions::*flag;
};

// The tuning members, by name; the enums and the stationary detector have their own options.
constexpr Member kMembers[] = {
    {"gravity_m_s2", &OrientationOptions::gravity_m_s2, nullptr},
    {"init_rest_max_start_s", &OrientationOptions::init_rest_max_start_s, nullptr},
    {"init_fallback_window_s", &OrientationOptions::init_fallback_window_s, nullptr},
    {"restart_after_gap_s", &OrientationOptions::restart_after_gap_s, nullptr},
    {"gyr_noise_density_rad_s_sqrt_hz", &OrientationOptions::gyr_noise_density_rad_s_sqrt_hz,
     nullptr},
    {"gyr_scale_uncertainty", &OrientationOptions::gyr_scale_uncertainty, nullptr},
    {"gyr_midpoint", nullptr, &OrientationOptions::gyr_midpoint},
    {"estimate_bias", nullptr, &OrientationOptions::estimate_bias},
    {"bias_initial_std_rad_s", &OrientationOptions::bias_initial_std_rad_s, nullptr},
    {"bias_random_walk_rad_s_sqrt_s", &OrientationOptions::bias_random_walk_rad_s_sqrt_s, nullptr},
    {"acc_gate_rel", &OrientationOptions::acc_gate_rel, nullptr},
    {"acc_lowpass_tau_s", &OrientationOptions::acc_lowpass_tau_s, nullptr},
    {"acc_noise_density_m_s2_sqrt_hz", &OrientationOptions::acc_noise_density_m_s2_sqrt_hz,
     nullptr},
    {"rest_detection", nullptr, &OrientationOptions::rest_detection},
    {"rest_gyr_deviation_max_rad_s", &OrientationOptions::rest_gyr_deviation_max_rad_s, nullptr},
    {"rest_gyr_max_rad_s", &OrientationOptions::rest_gyr_max_rad_s, nullptr},
    {"rest_acc_deviation_max_m_s2", &OrientationOptions::rest_acc_deviation_max_m_s2, nullptr},
    {"rest_min_duration_s", &OrientationOptions::rest_min_duration_s, nullptr},
    {"rest_filter_tau_s", &OrientationOptions::rest_filter_tau_s, nullptr},
    {"rest_gyr_noise_floor_rad_s", &OrientationOptions::rest_gyr_noise_floor_rad_s, nullptr},
    {"mag_heading_noise_density_rad_sqrt_hz",
     &OrientationOptions::mag_heading_noise_density_rad_sqrt_hz, nullptr},
    {"mag_noise_density_uT_sqrt_hz", &OrientationOptions::mag_noise_density_uT_sqrt_hz, nullptr},
    {"mag_rejection", nullptr, &OrientationOptions::mag_rejection},
    {"mag_norm_tolerance_rel", &OrientationOptions::mag_norm_tolerance_rel, nullptr},
    {"mag_dip_tolerance_deg", &OrientationOptions::mag_dip_tolerance_deg, nullptr},
    {"mag_min_undisturbed_s", &OrientationOptions::mag_min_undisturbed_s, nullptr},
    {"mag_new_reference_s", &OrientationOptions::mag_new_reference_s, nullptr},
    {"mag_new_reference_min_rate_rad_s", &OrientationOptions::mag_new_reference_min_rate_rad_s,
     nullptr},
};

}  // namespace

std::string OrientationOptions::settable_names() {
  std::string names;
  for (const Member& m : kMembers) names += (names.empty() ? "" : ", ") + std::string(m.name);
  return names;
}

void OrientationOptions::set(std::string_view name, std::string_view value) {
  for (const Member& m : kMembers) {
    if (name != m.name) continue;
    const std::string text(value);
    if (m.flag != nullptr) {
      if (text == "true" || text == "1") {
        this->*m.flag = true;
      } else if (text == "false" || text == "0") {
        this->*m.flag = false;
      } else {
        throw ConfigError("option " + std::string(name) + " takes true or false, not '" + text +
                          "'");
      }
      return;
    }
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(text, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != text.size() || text.empty()) {
      throw ConfigError("option " + std::string(name) + " takes a number, not '" + text + "'");
    }
    this->*m.number = v;
    return;
  }
  throw ConfigError("unknown orientation option '" + std::string(name) + "'. Fix: use one of " +
                    settable_names());
}

OrientationOptions OrientationOptions::thesis() {
  OrientationOptions o;
  o.magnetometer = MagnetometerUse::kVector;
  o.estimate_bias = false;
  o.acc_lowpass_tau_s = 0.0;
  o.acc_noise_density_m_s2_sqrt_hz = 0.01;  // 0.1 m/s² per sample at 100 Hz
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
  positive(restart_after_gap_s, "restart_after_gap_s");
  stationary.validate();
  positive(gyr_noise_density_rad_s_sqrt_hz, "gyr_noise_density_rad_s_sqrt_hz");
  non_negative(gyr_scale_uncertainty, "gyr_scale_uncertainty");
  positive(bias_initial_std_rad_s, "bias_initial_std_rad_s");
  non_negative(bias_random_walk_rad_s_sqrt_s, "bias_random_walk_rad_s_sqrt_s");
  positive(acc_gate_rel, "acc_gate_rel");
  non_negative(acc_lowpass_tau_s, "acc_lowpass_tau_s");
  positive(acc_noise_density_m_s2_sqrt_hz, "acc_noise_density_m_s2_sqrt_hz");
  positive(rest_gyr_deviation_max_rad_s, "rest_gyr_deviation_max_rad_s");
  positive(rest_gyr_max_rad_s, "rest_gyr_max_rad_s");
  positive(rest_acc_deviation_max_m_s2, "rest_acc_deviation_max_m_s2");
  positive(rest_min_duration_s, "rest_min_duration_s");
  positive(rest_filter_tau_s, "rest_filter_tau_s");
  non_negative(rest_gyr_noise_floor_rad_s, "rest_gyr_noise_floor_rad_s");
  positive(mag_heading_noise_density_rad_sqrt_hz, "mag_heading_noise_density_rad_sqrt_hz");
  positive(mag_noise_density_uT_sqrt_hz, "mag_noise_density_uT_sqrt_hz");
  positive(mag_norm_tolerance_rel, "mag_norm_tolerance_rel");
  positive(mag_dip_tolerance_deg, "mag_dip_tolerance_deg");
  non_negative(mag_min_undisturbed_s, "mag_min_undisturbed_s");
  positive(mag_new_reference_s, "mag_new_reference_s");
  non_negative(mag_new_reference_min_rate_rad_s, "mag_new_reference_min_rate_rad_s");
}

}  // namespace mova::orientation
