#include "report.hpp"

#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <sstream>

#include "command.hpp"
#include "mova/core/error.hpp"
#include "mova/io/writer.hpp"

namespace mova::cli {

nlohmann::json to_json(const AxisStatistics& stats) {
  return {{"samples", stats.count},
          {"first_sample", stats.begin},
          {"end_sample", stats.end},
          {"mean", to_json(stats.mean)},
          {"variance", to_json(stats.variance)},
          {"std", to_json(stats.std)},
          {"covariance", to_json(stats.covariance)}};
}

nlohmann::json to_json(const StationarySegment& segment) {
  return {{"begin_sample", segment.begin},
          {"end_sample", segment.end},
          {"begin_s", segment.begin_s},
          {"end_s", segment.end_s}};
}

nlohmann::json to_json(const AllanDeviation& adev) {
  auto optional = [](const std::optional<double>& v) -> nlohmann::json {
    return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
  };
  return {{"tau_s", to_json(adev.tau_s)},
          {"adev", to_json(adev.adev)},
          {"adev_sigma", to_json(adev.adev_sigma)},
          {"noise_density", optional(adev.noise_density)},
          {"bias_instability", optional(adev.bias_instability)},
          {"tau_at_minimum_s", adev.tau_at_minimum_s},
          {"rate_random_walk", optional(adev.rate_random_walk)}};
}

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

void require_writable(std::initializer_list<const std::optional<std::filesystem::path>*> paths) {
  for (const auto* path : paths) {
    if (path == nullptr || !path->has_value()) continue;
    const std::filesystem::path folder =
        (*path)->has_parent_path() ? (*path)->parent_path() : std::filesystem::path(".");
    std::error_code error;
    if (!std::filesystem::is_directory(folder, error) || ::access(folder.c_str(), W_OK) != 0) {
      throw ConfigError("cannot write '" + (*path)->string() + "': the folder '" + folder.string() +
                        "' does not exist or is not writable. Fix: create it "
                        "or choose another path");
    }
  }
}

void write_json_if_requested(const std::optional<std::filesystem::path>& path,
                             const nlohmann::json& result) {
  if (path) io::write_json(*path, result);
}

// ---- Plausibility warnings (issue 17) ----

std::string flag_for_option(const std::string& member) {
  if (member == "ReadOptions::acc_unit") return "--acc-unit";
  if (member == "ReadOptions::gyr_unit") return "--gyr-unit";
  if (member == "ReadOptions::mag_unit") return "--mag-unit";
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
    std::cout << "  - [" << w.code << "] " << w.message << cli_fix(w) << "\n";
  }
}

void add_warnings_json(nlohmann::json& out, const std::vector<Warning>& warnings,
                       const std::string& plain_code) {
  auto list = nlohmann::json::array();
  if (out.contains("warnings")) {
    for (const auto& item : out["warnings"]) {
      list.push_back(item.is_string() ? nlohmann::json{{"code", plain_code}, {"message", item}}
                                      : item);
    }
  }
  for (const Warning& w : warnings) {
    nlohmann::json j = to_json(w);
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
