#include "report.hpp"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string_view>
#include <utility>

#include "command.hpp"
#include "mova/core/error.hpp"
#include "mova/core/format.hpp"

namespace mova::cli {

std::string unit_label(AccUnit unit) { return unit == AccUnit::kCounts ? "counts" : "m/s^2"; }
std::string unit_label(GyrUnit unit) { return unit == GyrUnit::kCounts ? "counts" : "rad/s"; }
std::string unit_label(MagUnit unit) {
  return unit == MagUnit::kArbitrary ? "arbitrary units" : "uT";
}

std::vector<std::string> split_commas(const std::string& list) {
  std::vector<std::string> out;
  std::stringstream s(list);
  for (std::string item; std::getline(s, item, ',');) out.push_back(item);
  return out;
}

std::string indent(const std::string& text, const std::string& prefix) {
  std::string out;
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t end = text.find('\n', start);
    const std::size_t stop = end == std::string::npos ? text.size() : end + 1;
    out += prefix + text.substr(start, stop - start);
    start = stop;
  }
  return out;
}

std::string fixed(double value, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, value);
  return buffer;
}

std::string number(double value) { return format_number(value, 6); }

std::string shortened(const std::string& text) {
  constexpr std::size_t kShown = 40;
  if (text.size() <= kShown) return text;
  std::size_t cut = kShown;
  // Do not cut a UTF-8 sequence in two.
  while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) --cut;
  return text.substr(0, cut) + "… (" + std::to_string(text.size()) + " bytes)";
}

namespace {

// Library messages name an option by its member ("ReadOptions::rate_hz"); a CLI user sets it by
// a flag. The one table of which flag sets which member (a member a CLI user cannot set stays as
// it is).
constexpr std::pair<std::string_view, std::string_view> kFlagOfMember[] = {
    {"ReadOptions::rate_hz", "--rate"},
    {"ReadOptions::rename", "--column"},
    {"ReadOptions::acc_unit", "--acc-unit"},
    {"ReadOptions::gyr_unit", "--gyr-unit"},
    {"ReadOptions::mag_unit", "--mag-unit"},
    {"ReadOptions::allow_gaps", "--allow-gaps"},
    {"ReadOptions::resample", "--resample"},
    {"ReadOptions::max_decompressed_bytes", "--max-decompressed-bytes"},
    {"ReadOptions::max_cell_bytes", "--max-cell-bytes"},
    {"ReadOptions::from_s", "--from"},
    {"ReadOptions::to_s", "--to"},
    {"SplitOptions::every_s", "--every"},
    {"SplitOptions::at_gaps", "--at-gaps"},
    {"io::split", "mova split --at-gaps"},
    {"io::analyse_timing", "mova info"},
    {"OrientationOptions::restart_after_gap_s", "--param restart_after_gap_s"},
    {"OrientationOptions::magnetometer = none", "--no-mag"},
    {"ReadOptions::accept_linear_acceleration", "mova info and mova stats do"},
    {"JointDataOptions::threshold_rad_s", "--threshold"},
    {"IdentificationOptions::basis_functions", "--M"},
    {"IdentificationOptions::latent_lags", "--latent-lags"},
    {"IdentificationOptions::basis = none", "--basis none"},
    {"IdentificationOptions::domain_scale", "--domain-scale"},
    {"ArxOrders::na", "--na"},
    {"ArxOrders::nb", "--nb"},
    {"AccCalibrationOptions::gravity_m_s2", "--gravity"},
    {"BootstrapOptions::resamples", "--bootstrap"},
    {"TremorOptions::resample_rate_hz", "--rate"},
    {"sysid::simulate(init)", "--init"},
    {"AccCalibrationOptions::initial_rest empty", "--stationary out"},
    {"AccCalibrationOptions::initial_rest", "--stationary T0:T1"},
    {"AccCalibrationOptions::initialise_from_poses = true", "without --from-identity"},
    {"GaussNewtonOptions::max_iterations", "--max-iterations"},
    {"TremorOptions::cycle_ranges", "--cycles START:END,…"},
    {"TremorOptions::hands", "--hand"},
    {"SpectralOptions::band_high_hz", "--band"},
    {"calibration::calibrate_accelerometer", "mova calibrate"},
    {"calibration::to_json", "mova calibrate --json"},
    {"core::detect_stationary", "mova info"},
    {"sim::simulate_balance", "mova simulate balance"},
    {"io::resample", "mova resample"},
    {"core::estimate_gyroscope_bias", "mova stats measures it over the longest rest"},
    {"sysid::identify", "mova identify"},
};

// A CLI11 check: `accept(value)` for a finite number, `requirement` in the message otherwise.
CLI::Validator number_check(const std::string& name, const std::string& requirement,
                            bool (*accept)(double)) {
  return CLI::Validator(
      [requirement, accept](std::string& input) -> std::string {
        const char* begin = input.c_str();
        char* end = nullptr;
        const double value = std::strtod(begin, &end);
        const bool parsed = end != begin && *end == '\0';  // an underflow reads as 0 or subnormal
        if (parsed && std::isfinite(value) && accept(value)) return {};
        return "'" + shortened(input) + "' is not " + requirement;
      },
      name);
}

}  // namespace

// `message` with every member of the table named by its flag, and "member = value" as
// "flag value". A member name that is longer than another and begins with it ("…rate_hz_max")
// is not a match of the shorter.
std::string with_cli_flags(std::string message) {
  constexpr std::string_view kAssign = " = ";
  for (const auto& [member, flag] : kFlagOfMember) {
    for (std::size_t at = message.find(member); at != std::string::npos;
         at = message.find(member, at)) {
      std::size_t end = at + member.size();
      const char next = end < message.size() ? message[end] : ' ';
      if (std::isalnum(static_cast<unsigned char>(next)) || next == '_') {
        at = end;
        continue;
      }
      if (message.compare(end, kAssign.size(), kAssign) == 0) end += kAssign.size() - 1;
      message.replace(at, end - at, flag);
      at += flag.size();
    }
  }
  return message;
}

CLI::Validator finite_number() {
  return number_check("NUMBER", "a finite number", [](double) { return true; });
}

CLI::Validator positive_number() {
  return number_check("POSITIVE", "a finite number > 0", [](double v) { return v > 0.0; });
}

CLI::Validator non_negative_number() {
  return number_check("NONNEGATIVE", "a finite number >= 0", [](double v) { return v >= 0.0; });
}

// ---- Plausibility warnings (docs/file-formats.md, Plausibility warnings) ----

std::string flag_for_option(const std::string& member) {
  for (const auto& [name, flag] : kFlagOfMember) {
    if (name == member) return std::string(flag);
  }
  return "";
}

std::vector<Warning> plausibility_warnings(const Recording& rec) { return check_plausibility(rec); }

namespace {
std::string cli_fix(const Warning& w) {
  const std::string flag = flag_for_option(w.option);
  if (flag.empty()) return "";
  return w.value.empty() ? " (see " + flag + ")" : " (fix: " + flag + " " + w.value + ")";
}
}  // namespace

void print_warnings(const std::vector<Warning>& warnings) {
  if (warnings.empty()) return;
  std::cout << "warnings:\n";
  for (const Warning& w : warnings) {
    const std::string text = with_cli_flags(w.message);
    const std::string flag = flag_for_option(w.option);
    // The fix is appended unless the message gives it already.
    const bool named = !flag.empty() && text.find(flag) != std::string::npos;
    std::cout << "  - [" << w.code << "] " << text << (named ? "" : cli_fix(w)) << "\n";
  }
}

void add_warnings_json(nlohmann::json& out, const std::vector<Warning>& warnings,
                       const std::string& plain_code) {
  auto list = nlohmann::json::array();
  if (out.contains("warnings")) {
    for (const auto& item : out["warnings"]) {
      list.push_back(item.is_string()
                         ? nlohmann::json{{"code", plain_code},
                                          {"message", with_cli_flags(item.get<std::string>())}}
                         : item);
    }
  }
  for (const Warning& w : warnings) {
    nlohmann::json j = to_json(w);
    j["message"] = with_cli_flags(w.message);
    const std::string flag = flag_for_option(w.option);
    if (!flag.empty()) j["flag"] = flag;
    list.push_back(j);
  }
  out["warnings"] = list;
}

std::vector<Warning> as_warnings(const std::vector<std::string>& messages,
                                 const std::string& code) {
  std::vector<Warning> out;
  for (const std::string& m : messages) out.push_back({code, m, "", ""});
  return out;
}

}  // namespace mova::cli
