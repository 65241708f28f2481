// The orientation summary as JSON (see mova/orientation/estimate_json.hpp): the one place its
// keys live.

#include "mova/orientation/estimate_json.hpp"

#include <nlohmann/json.hpp>
#include <numbers>
#include <string>

#include "../core/json_arrays.hpp"
#include "mova/core/statistics_json.hpp"

namespace mova::orientation {

using detail::json_array;

nlohmann::json summary_to_json(const OrientationResult& r) {
  nlohmann::json out;
  out["samples"] = r.row_count;
  out["frame"] = std::string(to_string(r.options.frame));
  out["magnetometer"] = to_string(r.options.magnetometer);
  out["smoothed"] = r.smoothed;
  nlohmann::json init;
  init["q_ns"] = json_array(r.init.q_ns);
  init["gyr_bias_rad_s"] = json_array(r.init.gyr_bias);
  init["rest"] = r.init.rest ? to_json(*r.init.rest) : nlohmann::json(nullptr);
  if (r.init.mag_ref.valid()) {
    init["mag_norm"] = r.init.mag_ref.norm_uT;
    init["mag_dip_deg"] = r.init.mag_ref.dip_rad * 180.0 / std::numbers::pi;
  }
  out["init"] = init;
  const auto share = [&r](OrientationFlag f) {
    return static_cast<double>(r.count(f)) / static_cast<double>(r.row_count);
  };
  out["share_acc_used"] = share(kAccUsed);
  out["share_mag_used"] = share(kMagUsed);
  out["share_mag_disturbed"] = share(kMagDisturbed);
  out["share_at_rest"] = share(kAtRest);
  out["final_gyr_bias_rad_s"] = json_array(r.final_gyr_bias);
  auto segments = nlohmann::json::array();
  for (std::size_t i = 0; i < r.segments.size(); ++i) {
    const io::SampleSpan& span = r.segments[i];
    segments.push_back({{"first_row", span.begin},
                        {"rows", span.size()},
                        {"t_begin_s", r.segment_times_s[i][0]},
                        {"t_end_s", r.segment_times_s[i][1]}});
  }
  out["segments"] = segments;
  out["warnings"] = r.warnings;
  return out;
}

}  // namespace mova::orientation
