// The timing report as JSON (see mova/io/timing_json.hpp): the one place its keys live.

#include "mova/io/timing_json.hpp"

#include <nlohmann/json.hpp>

namespace mova::io {
namespace {

nlohmann::json gaps_json(const std::vector<TimeGap>& gaps) {
  auto list = nlohmann::json::array();
  for (const TimeGap& gap : gaps) {
    list.push_back({{"sample", gap.sample},
                    {"t_s", gap.end_s},
                    {"t_begin_s", gap.begin_s},
                    {"duration_s", gap.duration_s}});
  }
  return list;
}

}  // namespace

nlohmann::json to_json(const TimingReport& timing) {
  auto streams = nlohmann::json::array();
  for (const StreamTiming& stream : timing.streams) {
    streams.push_back({{"sensor", stream.sensor},
                       {"source", stream.source},
                       {"samples", stream.samples},
                       {"first_s", stream.first_s},
                       {"last_s", stream.last_s},
                       {"median_rate_hz", stream.median_rate_hz},
                       {"min_dt_s", stream.min_dt_s},
                       {"max_dt_s", stream.max_dt_s},
                       {"regular", stream.regular},
                       {"gap_count", stream.gaps.size()},
                       {"longest_gap_s", stream.longest_gap_s()},
                       {"total_gap_s", stream.total_gap_s()},
                       {"gaps", gaps_json(stream.gaps)}});
  }
  auto saturation = nlohmann::json::array();
  for (const SaturationRun& run : timing.saturation) {
    saturation.push_back({{"imu", run.imu + 1},
                          {"channel", run.channel},
                          {"first_sample", run.first_sample},
                          {"samples", run.length},
                          {"value", run.value}});
  }
  return {{"median_dt_s", timing.median_dt_s},
          {"min_dt_s", timing.min_dt_s},
          {"max_dt_s", timing.max_dt_s},
          {"median_rate_hz", timing.median_rate_hz},
          {"regular", timing.regular},
          {"gaps", gaps_json(timing.gaps)},
          {"streams", streams},
          {"saturation", saturation}};
}

}  // namespace mova::io
