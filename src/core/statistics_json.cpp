// Core results as JSON (see mova/core/statistics_json.hpp): the one place their keys live.

#include "mova/core/statistics_json.hpp"

#include <nlohmann/json.hpp>
#include <optional>

#include "json_arrays.hpp"
#include "mova/core/error.hpp"

namespace mova {

using detail::json_array;

nlohmann::json to_json(const AxisStatistics& stats) {
  return {{"samples", stats.count},
          {"first_sample", stats.begin},
          {"end_sample", stats.end},
          {"mean", json_array(stats.mean)},
          {"variance", json_array(stats.variance)},
          {"std", json_array(stats.std)},
          {"covariance", json_array(stats.covariance)}};
}

nlohmann::json to_json(const StationarySegment& segment) {
  return {{"begin_sample", segment.begin},
          {"end_sample", segment.end},
          {"begin_s", segment.begin_s},
          {"end_s", segment.end_s}};
}

StationarySegment stationary_segment_from_json(const nlohmann::json& j, const std::string& source) {
  const Location where{source, std::nullopt, std::nullopt, {}, std::nullopt};
  StationarySegment s;
  try {
    s.begin = j.at("begin_sample").get<Eigen::Index>();
    s.end = j.at("end_sample").get<Eigen::Index>();
    s.begin_s = j.at("begin_s").get<double>();
    s.end_s = j.at("end_s").get<double>();
  } catch (const nlohmann::json::exception& e) {
    throw InputError(
        std::string("the stationary segment lacks a field or has a wrong type: ") + e.what(), where,
        "give begin_sample, end_sample (whole numbers), begin_s and end_s [s]");
  }
  if (s.end < s.begin) {
    throw InputError("the stationary segment ends (end_sample " + std::to_string(s.end) +
                         ") before it begins (begin_sample " + std::to_string(s.begin) + ")",
                     where, "give end_sample >= begin_sample (samples [begin, end))");
  }
  return s;
}

nlohmann::json to_json(const AllanDeviation& adev) {
  auto optional = [](const std::optional<double>& v) -> nlohmann::json {
    return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
  };
  return {{"tau_s", json_array(adev.tau_s)},
          {"adev", json_array(adev.adev)},
          {"adev_sigma", json_array(adev.adev_sigma)},
          {"noise_density", optional(adev.noise_density)},
          {"bias_instability", optional(adev.bias_instability)},
          {"tau_at_minimum_s", adev.tau_at_minimum_s},
          {"rate_random_walk", optional(adev.rate_random_walk)}};
}

}  // namespace mova
