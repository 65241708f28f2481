// mova stats REC: per-axis sample statistics (thesis 3.10–3.12), gyroscope bias (3.30) and,
// with --allan, the Allan deviation with the noise figures read off it.

#include <iostream>
#include <limits>

#include "command.hpp"
#include "input_options.hpp"
#include "mova/core/allan.hpp"
#include "mova/core/error.hpp"
#include "mova/core/stationary.hpp"
#include "mova/core/stationary_detector.hpp"
#include "mova/core/statistics.hpp"
#include "mova/core/statistics_accumulator.hpp"
#include "mova/io/timing.hpp"
#include "output_files.hpp"
#include "report.hpp"
#include "streamed_input.hpp"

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
    // Read block by block (memory does not grow with the length, see docs): the per-axis sums,
    // the timing and the rest detection are accumulated; --allan keeps the samples (the
    // Allan deviation needs all of them), else the plausibility checks look at the first
    // kPlausibilitySamples samples.
    CompleteBlocks blocks(accepting.read_options(), accepting.path);
    Recording rec = blocks.first();  // the header: IMUs, units, extra columns, provenance
    std::vector<std::vector<AxisStatisticsAccumulator>> sums(rec.imus.size());
    for (std::size_t i = 0; i < rec.imus.size(); ++i) {
      sums[i].resize(channels_of(rec.imus[i]).size());
    }
    std::vector<std::optional<StationaryDetector>> rests(rec.imus.size());
    io::TimingAccumulator timing_accumulator;
    Recording kept = io::slice_samples(rec, 0, 0);  // the prefix, or with --allan all
    double first_s = 0.0, last_s = 0.0;
    Recording block;
    while (blocks.next(block)) {
      if (block.size() == 0) continue;
      if (timing_accumulator.samples() == 0) {
        first_s = block.t_s(0);
        if (block.size() >= 2) start_rest_detection(block, blocks.first_is_whole(), rests);
      }
      last_s = block.t_s(block.size() - 1);
      timing_accumulator.add(block);
      for (std::size_t i = 0; i < block.imus.size(); ++i) {
        const std::vector<Channel> channels = channels_of(block.imus[i]);
        for (std::size_t c = 0; c < channels.size(); ++c) sums[i][c].add(*channels[c].samples);
        if (rests[i]) rests[i]->add(block.t_s, block.imus[i].acc, block.imus[i].gyr);
      }
      if (allan) {
        append_samples(kept, block);
      } else {
        add_to_prefix(kept, block);
      }
    }
    const Eigen::Index samples = timing_accumulator.samples();
    rec.provenance.notes = blocks.notes();
    if (samples > kept.size()) rec.provenance.notes.push_back(prefix_note(kept));
    if (samples < 2) {
      // As axis_statistics refuses it.
      (void)AxisStatisticsAccumulator().result();
    }
    const io::SampleSpan range{0, samples};  // cropped by --from/--to on reading
    nlohmann::json out;
    out["file"] = rec.provenance.source;
    out["from_s"] = first_s;
    out["to_s"] = last_s;
    std::cout << rec.provenance.source << ": samples " << range.begin << "–" << range.end - 1
              << " (" << fixed(first_s, 3) << "–" << fixed(last_s, 3) << " s)\n";

    auto imus = nlohmann::json::array();
    for (std::size_t i = 0; i < rec.imus.size(); ++i) {
      nlohmann::json imu_json;
      std::cout << "IMU " << i + 1 << " — mean, std per axis (x, y, z), thesis (3.10)–(3.12):\n";
      const std::vector<Channel> channels = channels_of(rec.imus[i]);
      for (std::size_t c = 0; c < channels.size(); ++c) {
        const AxisStatistics stats = sums[i][c].result();
        std::cout << "  " << channels[c].name << ": " << stats.brief_report(channels[c].unit)
                  << "\n";
        imu_json[channels[c].name] = to_json(stats);
      }
      imu_json["gyroscope_bias"] = gyroscope_bias_json(rec.imus[i], rests[i]);
      imus.push_back(imu_json);
    }
    out["imus"] = imus;
    if (allan) out["allan"] = allan_json(kept, range, timing_accumulator.finish());
    out["notes"] = rec.provenance.notes;
    print_notes(rec);
    std::vector<Warning> warnings = plausibility_warnings(kept);
    if (allan) {
      for (Warning& w : check_allan_input(kept, range.begin, range.end)) warnings.push_back(w);
    }
    print_warnings(warnings);
    add_warnings_json(out, warnings);
    outputs.stage_json(json_path, out,
                       "the samples or time stamps are too large or too small for the sums "
                       "(check the units, --acc-unit/--gyr-unit, and the rate, --rate)");
    outputs.commit();
  }

  // Rest detection for the gyroscope bias of each IMU with a gyroscope in SI units, its window
  // set from the rate of the first block (the whole recording's mean rate when it is one
  // block, as detect_stationary has it).
  static void start_rest_detection(const Recording& first, bool whole,
                                   std::vector<std::optional<StationaryDetector>>& rests) {
    const Eigen::Index n = first.size();
    const double rate_hz = static_cast<double>(n - 1) / (first.t_s(n - 1) - first.t_s(0));
    for (std::size_t i = 0; i < first.imus.size(); ++i) {
      const ImuSamples& imu = first.imus[i];
      if (!imu.has_gyr() || imu.gyr_unit == GyrUnit::kCounts ||
          (imu.has_acc() && imu.acc_unit == AccUnit::kCounts)) {
        continue;
      }
      rests[i].emplace(StationaryOptions{}, rate_hz, imu.has_acc(), true, whole ? n : 0,
                       /*keep_per_sample=*/false, /*track_gyr_statistics=*/true);
    }
  }

  // Gyroscope bias (3.30) over the longest stationary segment of the range.
  static nlohmann::json gyroscope_bias_json(const ImuSamples& imu,
                                            std::optional<StationaryDetector>& rest_detector) {
    if (!imu.has_gyr()) return nullptr;
    if (!rest_detector) {
      std::cout << "  gyroscope bias: not estimated: raw counts cannot be tested for rest\n";
      return nullptr;
    }
    const StationaryResult rest = rest_detector->finish();
    auto longest = rest.longest();
    if (!longest) {
      std::cout << "  gyroscope bias: not estimated: no stationary segment of at least 1 s\n";
      return nullptr;
    }
    const AxisStatistics& bias = *rest_detector->longest_gyr_statistics();
    std::cout << "  gyroscope bias (3.30) over the rest at " << fixed(longest->begin_s, 2) << "–"
              << fixed(longest->end_s, 2) << " s: " << bias.brief_report("rad/s") << "\n";
    nlohmann::json json = to_json(bias);
    json["segment"] = to_json(*longest);
    return json;
  }

  static nlohmann::json allan_json(const Recording& rec, const io::SampleSpan& range,
                                   const io::TimingReport& timing) {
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
