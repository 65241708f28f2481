// mova info REC: what a recording holds and whether it is fit for analysis.

#include <iostream>

#include "command.hpp"
#include "input_options.hpp"
#include "mova/core/stationary.hpp"
#include "mova/core/stationary_detector.hpp"
#include "mova/io/timing.hpp"
#include "mova/io/timing_json.hpp"
#include "output_files.hpp"
#include "report.hpp"
#include "streamed_input.hpp"

namespace mova::cli {
namespace {

// Rest detection of the IMUs with SI units, its window set from the rate of the first block
// (the whole recording's mean rate when it is one block, as detect_stationary has it).
void start_detectors(const Recording& first, bool whole,
                     std::vector<std::optional<StationaryDetector>>& detectors) {
  const Eigen::Index n = first.size();
  const double rate_hz = static_cast<double>(n - 1) / (first.t_s(n - 1) - first.t_s(0));
  for (std::size_t i = 0; i < first.imus.size(); ++i) {
    const ImuSamples& imu = first.imus[i];
    const bool counts = (imu.has_acc() && imu.acc_unit == AccUnit::kCounts) ||
                        (imu.has_gyr() && imu.gyr_unit == GyrUnit::kCounts);
    if (counts || (!imu.has_acc() && !imu.has_gyr())) continue;
    detectors[i].emplace(StationaryOptions{}, rate_hz, imu.has_acc(), imu.has_gyr(), whole ? n : 0);
  }
}

struct InfoCommand {
  InputOptions input;
  std::optional<std::filesystem::path> json_path;

  void run() const {
    // Gaps are listed, not refused: saying where they are is the point of `info`. Samples in
    // which a sensor has a gap of its own are left out of the statistics below (noted).
    InputOptions lenient = input;
    lenient.allow_gaps = true;
    OutputFiles outputs;
    outputs.add_input(input.path);
    outputs.add_output(json_path, "--json");
    outputs.check();
    // Nor does it need the specific force: gravity-removed acceleration is listed as extra
    // columns (linear_acc_*) with a note.
    lenient.accept_linear_acceleration = true;
    // Read block by block (memory does not grow with the length, see docs): the timing, the
    // rest detection and the sample count are accumulated; the plausibility checks look at the
    // first kPlausibilitySamples samples.
    CompleteBlocks blocks(lenient.read_options(), lenient.path);
    Recording rec = blocks.first();  // the header: IMUs, units, extra columns, provenance
    io::TimingAccumulator timing_accumulator;
    std::vector<std::optional<StationaryDetector>> detectors(rec.imus.size());
    Recording prefix = io::slice_samples(rec, 0, 0);
    double first_s = 0.0, last_s = 0.0;
    Recording block;
    while (blocks.next(block)) {
      if (block.size() == 0) continue;
      if (timing_accumulator.samples() == 0) {
        first_s = block.t_s(0);
        if (block.size() >= 2) start_detectors(block, blocks.first_is_whole(), detectors);
      }
      last_s = block.t_s(block.size() - 1);
      timing_accumulator.add(block);
      for (std::size_t i = 0; i < detectors.size(); ++i) {
        if (!detectors[i]) continue;
        const ImuSamples& imu = block.imus[i];
        detectors[i]->add(block.t_s, imu.acc, imu.gyr);
      }
      add_to_prefix(prefix, block);
    }
    const io::TimingReport timing = timing_accumulator.finish();
    rec.provenance.notes = blocks.notes();
    if (timing.samples > prefix.size()) rec.provenance.notes.push_back(prefix_note(prefix));
    const Eigen::Index samples = timing.samples;
    const double duration_s = samples < 2 ? 0.0 : last_s - first_s;

    nlohmann::json out;
    out["file"] = rec.provenance.source;
    out["format"] = rec.provenance.format;
    out["samples"] = samples;
    out["duration_s"] = duration_s;
    out["nominal_rate_hz"] = rec.nominal_rate_hz;
    out["notes"] = rec.provenance.notes;

    std::cout << rec.provenance.source << " (" << rec.provenance.format << ")\n"
              << "  " << samples << " samples over " << fixed(duration_s, 3) << " s\n";
    auto sensors = nlohmann::json::array();
    for (std::size_t i = 0; i < rec.imus.size(); ++i) {
      const ImuSamples& imu = rec.imus[i];
      nlohmann::json sensor;
      std::cout << "  IMU " << i + 1 << ":";
      if (imu.has_acc()) {
        sensor["acc_unit"] = enum_name(imu.acc_unit);
        std::cout << " accelerometer [" << unit_label(imu.acc_unit) << "]";
      }
      if (imu.has_gyr()) {
        sensor["gyr_unit"] = enum_name(imu.gyr_unit);
        std::cout << " gyroscope [" << unit_label(imu.gyr_unit) << "]";
      }
      if (imu.has_mag()) {
        sensor["mag_unit"] = enum_name(imu.mag_unit);
        std::cout << " magnetometer [" << unit_label(imu.mag_unit) << "]";
      }
      std::cout << "\n";
      sensors.push_back(sensor);
    }
    out["imus"] = sensors;
    auto extra = nlohmann::json::array();
    for (const auto& column : rec.extra) extra.push_back(column.name);
    out["extra_columns"] = extra;
    if (!rec.extra.empty()) {
      std::cout << "  other columns:";
      for (const auto& column : rec.extra) std::cout << " " << column.name;
      std::cout << "\n";
    }

    std::cout << indent(timing.brief_report());
    out["timing"] = io::to_json(timing);

    auto segments_json = nlohmann::json::array();
    for (std::size_t i = 0; i < rec.imus.size(); ++i) {
      const ImuSamples& imu = rec.imus[i];
      const bool counts = (imu.has_acc() && imu.acc_unit == AccUnit::kCounts) ||
                          (imu.has_gyr() && imu.gyr_unit == GyrUnit::kCounts);
      if (counts || (!imu.has_acc() && !imu.has_gyr())) {
        const std::string why = counts ? "the sensor values are raw counts (calibrate first, "
                                         "or give --acc-unit/--gyr-unit)"
                                       : "there is no accelerometer or gyroscope";
        std::cout << "  stationary segments of IMU " << i + 1 << ": not detected: " << why << "\n";
        segments_json.push_back({{"imu", i + 1}, {"segments", nullptr}, {"reason", why}});
        continue;
      }
      const StationaryResult rest = detectors[i]->finish();
      std::cout << "  stationary segments of IMU " << i + 1 << " (" << rest.segments.size() << ", "
                << fixed(rest.stationary_duration_s(), 1) << " s in all):\n"
                << indent(rest.brief_report(), "    ");
      auto list = nlohmann::json::array();
      for (const auto& segment : rest.segments) list.push_back(to_json(segment));
      segments_json.push_back({{"imu", i + 1}, {"segments", list}});
    }
    out["stationary"] = segments_json;
    print_notes(rec);
    const std::vector<Warning> warnings = plausibility_warnings(prefix);
    print_warnings(warnings);
    add_warnings_json(out, warnings);
    outputs.stage_json(json_path, out,
                       "the time stamps or the rate (--rate) give no finite sample period");
    outputs.commit();
  }
};

}  // namespace

void add_info_command(CLI::App& app) {
  auto command = std::make_shared<InfoCommand>();
  CLI::App* sub = app.add_subcommand(
      "info", "Columns, units, rate, duration, timing gaps, saturation and stationary segments");
  command->input.add_to(sub, /*with_allow_gaps_flag=*/false);
  sub->add_option("--json", command->json_path, "write the result as JSON to this file");
  sub->callback([command] { command->run(); });
}

}  // namespace mova::cli
