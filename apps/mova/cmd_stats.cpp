// mova stats REC: per-axis sample statistics (thesis 3.10–3.12), gyroscope bias (3.30) and,
// with --allan, the Allan deviation with the noise figures read off it.

#include <iostream>
#include <limits>

#include "command.hpp"
#include "input_options.hpp"
#include "mova/core/allan.hpp"
#include "mova/core/error.hpp"
#include "mova/core/stationary.hpp"
#include "mova/core/statistics.hpp"
#include "mova/io/timing.hpp"
#include "output_files.hpp"
#include "report.hpp"

namespace mova::cli {
namespace {

struct Channel {
  std::string name;  // "acc", "gyr", "mag"
  std::string unit;
  const Samples3* samples;
};

std::vector<Channel> channels_of(const ImuSamples& imu) {
  std::vector<Channel> channels;
  if (imu.has_acc()) channels.push_back({"acc", unit_label(imu.acc_unit), &imu.acc});
  if (imu.has_gyr()) channels.push_back({"gyr", unit_label(imu.gyr_unit), &imu.gyr});
  if (imu.has_mag()) channels.push_back({"mag", unit_label(imu.mag_unit), &imu.mag});
  return channels;
}

struct StatsCommand {
  InputOptions input;
  bool allan = false;
  std::optional<std::filesystem::path> json_path;

  void run() const {
    OutputFiles outputs;
    outputs.add_input(input.path);
    outputs.add_output(json_path, "--json");
    outputs.check();
    // Statistics need no specific force: gravity-removed acceleration is read as the extra
    // columns linear_acc_* (noted), and the gyroscope and magnetometer as usual.
    InputOptions accepting = input;
    accepting.accept_linear_acceleration = true;
    Recording rec = accepting.read();
    const io::SampleSpan range{0, rec.size()};  // cropped by --from/--to on reading
    nlohmann::json out;
    out["file"] = rec.provenance.source;
    out["from_s"] = rec.t_s(range.begin);
    out["to_s"] = rec.t_s(range.end - 1);
    std::cout << rec.provenance.source << ": samples " << range.begin << "–" << range.end - 1
              << " (" << fixed(rec.t_s(range.begin), 3) << "–" << fixed(rec.t_s(range.end - 1), 3)
              << " s)\n";

    auto imus = nlohmann::json::array();
    for (std::size_t i = 0; i < rec.imus.size(); ++i) {
      nlohmann::json imu_json;
      std::cout << "IMU " << i + 1 << " — mean, std per axis (x, y, z), thesis (3.10)–(3.12):\n";
      for (const Channel& channel : channels_of(rec.imus[i])) {
        const AxisStatistics stats = axis_statistics(*channel.samples, range.begin, range.end);
        std::cout << "  " << channel.name << ": " << stats.brief_report(channel.unit) << "\n";
        imu_json[channel.name] = to_json(stats);
      }
      imu_json["gyroscope_bias"] = gyroscope_bias_json(rec, i, range);
      imus.push_back(imu_json);
    }
    out["imus"] = imus;
    if (allan) out["allan"] = allan_json(rec, range);
    out["notes"] = rec.provenance.notes;
    print_notes(rec);
    std::vector<Warning> warnings = plausibility_warnings(rec);
    if (allan) {
      for (Warning& w : check_allan_input(rec, range.begin, range.end)) warnings.push_back(w);
    }
    print_warnings(warnings);
    add_warnings_json(out, warnings);
    outputs.stage_json(json_path, out,
                       "the samples or time stamps are too large or too small for the sums "
                       "(check the units, --acc-unit/--gyr-unit, and the rate, --rate)");
    outputs.commit();
  }

  // Gyroscope bias (3.30) over the longest stationary segment inside the range.
  static nlohmann::json gyroscope_bias_json(const Recording& rec, std::size_t i,
                                            const io::SampleSpan& range) {
    const ImuSamples& imu = rec.imus[i];
    if (!imu.has_gyr()) return nullptr;
    if (imu.gyr_unit == GyrUnit::kCounts || (imu.has_acc() && imu.acc_unit == AccUnit::kCounts)) {
      std::cout << "  gyroscope bias: not estimated: raw counts cannot be tested for rest\n";
      return nullptr;
    }
    const Eigen::Index count = range.end - range.begin;
    const Samples3 acc =
        imu.has_acc() ? Samples3(imu.acc.middleRows(range.begin, count)) : Samples3(0, 3);
    const StationaryResult rest = detect_stationary(rec.t_s.segment(range.begin, count), acc,
                                                    imu.gyr.middleRows(range.begin, count));
    auto longest = rest.longest();
    if (!longest) {
      std::cout << "  gyroscope bias: not estimated: no stationary segment of at least 1 s\n";
      return nullptr;
    }
    longest->begin += range.begin;  // sample indices of the whole recording
    longest->end += range.begin;
    const AxisStatistics bias = gyroscope_bias(imu.gyr, longest->begin, longest->end);
    std::cout << "  gyroscope bias (3.30) over the rest at " << fixed(longest->begin_s, 2) << "–"
              << fixed(longest->end_s, 2) << " s: " << bias.brief_report("rad/s") << "\n";
    nlohmann::json json = to_json(bias);
    json["segment"] = to_json(*longest);
    return json;
  }

  static nlohmann::json allan_json(const Recording& rec, const io::SampleSpan& range) {
    const io::TimingReport timing = io::analyse_timing(rec);
    const double rate_hz = timing.median_rate_hz;
    if (!timing.gaps.empty()) {
      io::require_contiguous(rec, "the Allan deviation");
    }
    if (!timing.regular) {
      throw ConfigError(
          "the Allan deviation needs regular sampling, but the time steps of '" +
          rec.provenance.source + "' vary from " + fixed(timing.min_dt_s * 1e3, 3) + " to " +
          fixed(timing.max_dt_s * 1e3, 3) +
          " ms. Fix: add --resample (linear interpolation onto a regular grid), or write a "
          "resampled copy with mova resample");
    }
    nlohmann::json out;
    std::cout << "Allan deviation (overlapping), rate " << fixed(rate_hz, 3) << " Hz:\n";
    for (std::size_t i = 0; i < rec.imus.size(); ++i) {
      for (const Channel& channel : channels_of(rec.imus[i])) {
        const auto per_axis = allan_deviation_per_axis(
            channel.samples->middleRows(range.begin, range.end - range.begin), rate_hz);
        static constexpr const char* kAxes[] = {"x", "y", "z"};
        for (int a = 0; a < 3; ++a) {
          const std::string key = channel.name +
                                  (rec.imus.size() > 1 ? std::to_string(i + 1) : std::string()) +
                                  "_" + kAxes[a];
          std::cout << "  " << key << ": " << per_axis[a].brief_report(channel.unit) << "\n";
          out[key] = to_json(per_axis[a]);
        }
      }
    }
    return out;
  }
};

}  // namespace

void add_stats_command(CLI::App& app) {
  auto command = std::make_shared<StatsCommand>();
  CLI::App* sub = app.add_subcommand(
      "stats", "Per-axis mean, variance and covariance, gyroscope bias, Allan deviation");
  command->input.add_to(sub);
  sub->add_flag("--allan", command->allan,
                "also compute the overlapping Allan deviation per axis, with noise density, "
                "bias instability and rate random walk");
  sub->add_option("--json", command->json_path, "write the result as JSON to this file");
  sub->callback([command] { command->run(); });
}

}  // namespace mova::cli
