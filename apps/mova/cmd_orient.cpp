// mova orient REC -o Q.csv: orientation of every sample with the EKF of docs/orientation.md
// (thesis 3.2), optionally RTS-smoothed; writes t_s,qw,qx,qy,qz.
//
// Streamed (docs/orientation.md, "Long recordings"): the recording is read block by block, a
// survey pass first (orientation::OrientationStream), then the filter pass, whose rows go
// straight into the output's temporary; --smooth keeps the forward pass in unnamed temporary
// files in the output's folder. Memory does not grow with the recording's length.

#include <algorithm>
#include <chrono>
#include <iostream>

#include "command.hpp"
#include "input_options.hpp"
#include "mova/core/error.hpp"
#include "mova/io/recording_stream.hpp"
#include "mova/io/timing.hpp"
#include "mova/orientation/estimate.hpp"
#include "mova/orientation/estimate_json.hpp"
#include "mova/orientation/stream.hpp"
#include "output_files.hpp"
#include "report.hpp"
#include "streamed_input.hpp"

namespace mova::cli {
namespace {

// Samples per block read: a few MB of a 100 Hz recording.
constexpr Eigen::Index kBlockSamples = Eigen::Index{1} << 16;
// The plausibility warnings are made on the recording's first kPlausibilitySamples (as mova
// info's): a bounded subset until check_plausibility can be fed block by block.

// Appends the time stamps and sensor samples of `block` to `to` (the same layout), at most up
// to `max` samples. The extra columns are left out: the plausibility checks do not read them.
void append_samples(Recording& to, const Recording& block, Eigen::Index max) {
  if (to.size() == 0) {
    to = io::slice_samples(block, 0, std::min(block.size(), max));
    to.extra.clear();
    return;
  }
  const Eigen::Index n = std::min(block.size(), max - to.size());
  if (n <= 0) return;
  const Eigen::Index at = to.size();
  auto grow = [&](auto& to_values, const auto& from_values) {
    if (from_values.rows() == 0) return;
    to_values.conservativeResize(at + n, Eigen::NoChange);
    to_values.bottomRows(n) = from_values.topRows(n);
  };
  grow(to.t_s, block.t_s);
  for (std::size_t i = 0; i < to.imus.size(); ++i) {
    grow(to.imus[i].acc, block.imus[i].acc);
    grow(to.imus[i].gyr, block.imus[i].gyr);
    grow(to.imus[i].mag, block.imus[i].mag);
  }
}

// The notes of the reader and of the blocks, each once, in the order they came.
void add_notes(std::vector<std::string>& notes, const std::vector<std::string>& more) {
  for (const std::string& note : more) {
    if (std::find(notes.begin(), notes.end(), note) == notes.end()) notes.push_back(note);
  }
}

struct OrientCommand {
  InputOptions input;
  std::filesystem::path output;
  bool no_mag = false;
  bool mag_init_only = false;
  bool thesis = false;
  std::string frame = "enu";
  bool smooth = false;
  bool first_pose = false;
  std::size_t imu = 1;
  std::vector<std::string> params;  // NAME=VALUE
  std::optional<std::filesystem::path> json_path;

  [[nodiscard]] orientation::OrientationOptions options() const {
    orientation::OrientationOptions o =
        thesis ? orientation::OrientationOptions::thesis() : orientation::OrientationOptions{};
    o.frame = parse_enum<NavFrame>(frame);
    if (no_mag && mag_init_only) {
      throw ConfigError("--no-mag and --mag-init-only exclude each other. Fix: give one of them");
    }
    if (no_mag) o.magnetometer = orientation::MagnetometerUse::kNone;
    if (mag_init_only) o.magnetometer = orientation::MagnetometerUse::kInitialHeading;
    o.smooth = smooth;
    if (first_pose) o.initial_pose = orientation::InitialPose::kIdentity;
    for (const std::string& p : params) {
      const auto eq = p.find('=');
      if (eq == std::string::npos) {
        throw ConfigError("--param '" + p +
                          "' is not NAME=VALUE. Fix: e.g. --param acc_lowpass_tau_s=2");
      }
      o.set(p.substr(0, eq), p.substr(eq + 1));
    }
    o.validate();
    return o;
  }

  // A block as InputOptions::read gives the whole recording: the magnetometer left out with
  // --no-mag, the samples in which a sensor is missing left out.
  [[nodiscard]] Recording prepared(Recording block) const {
    if (no_mag) {
      for (ImuSamples& samples : block.imus) samples.mag.resize(0, 3);
      std::erase_if(block.streams, [](const SensorStream& s) { return s.sensor == "mag"; });
    }
    return io::drop_incomplete_samples(block);
  }

  void check_imu(const Recording& block) const {
    if (imu < 1 || imu > block.imus.size()) {
      throw ConfigError("--imu " + std::to_string(imu) + " but the recording has " +
                        std::to_string(block.imus.size()) + " IMU(s). Fix: use --imu 1" +
                        (block.imus.size() > 1 ? " or --imu 2" : ""));
    }
  }

  void run() const {
    const orientation::OrientationOptions o = options();
    OutputFiles outputs;
    outputs.add_input(input.path);
    outputs.add_output(output, "-o");
    outputs.add_output(json_path, "--json");
    outputs.check();
    const io::ReadOptions read_options = input.read_options();
    const std::string cause =
        "the sample period is too small or too large for the filter (the rate, --rate, or the "
        "time stamps), or a tuning value (--param) is extreme";
    const auto start = std::chrono::steady_clock::now();

    OutputFiles::StreamedTable* table = nullptr;
    const std::filesystem::path folder =
        output.has_parent_path() ? output.parent_path() : std::filesystem::path(".");
    orientation::OrientationStream estimate(
        o, imu - 1,
        [&](const orientation::OrientationRows& rows) {
          if (table == nullptr) {
            table = &outputs.stream_table(output, {"t_s", "qw", "qx", "qy", "qz"}, cause);
          }
          Eigen::MatrixXd block(rows.size(), 5);
          block.col(0) = rows.t_s;
          block.rightCols<4>() = rows.q_ns;
          table->write(block);
        },
        folder);
    Recording first;  // the start of the recording: plausibility, provenance
    std::vector<std::string> notes;
    Recording block;
    bool surveyed = false;
    for (int pass = 0; !surveyed; ++pass) {
      io::RecordingStream stream(input.path, read_options, kBlockSamples);
      while (stream.next(block)) {
        block = prepared(std::move(block));
        if (pass == 0) {
          check_imu(block);
          append_samples(first, block, kPlausibilitySamples);
          add_notes(notes, block.provenance.notes);
        }
        estimate.survey(block);
      }
      if (pass == 0) add_notes(notes, stream.notes());
      surveyed = estimate.end_survey();
    }
    {
      io::RecordingStream stream(input.path, read_options, kBlockSamples);
      while (stream.next(block)) estimate.filter(prepared(std::move(block)));
    }
    const orientation::OrientationResult r = estimate.finish();
    if (table == nullptr)
      table = &outputs.stream_table(output, {"t_s", "qw", "qx", "qy", "qz"}, cause);
    const double elapsed_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

    first.provenance.notes = notes;
    std::vector<Warning> warnings = plausibility_warnings(first);
    const bool bias_flagged = std::any_of(warnings.begin(), warnings.end(), [](const Warning& w) {
      return w.code == "gyr_bias_large";
    });
    if (auto w =
            check_gyroscope_bias(r.final_gyr_bias, "the filter's final gyroscope bias estimate");
        w && !bias_flagged) {
      warnings.push_back(*w);
    }
    if (json_path) {
      nlohmann::json out = orientation::summary_to_json(r);
      out["file"] = first.provenance.source;
      out["output"] = output.string();
      if (first_pose) out["frame"] = "first-pose";
      out["thesis_filter"] = thesis;
      add_warnings_json(out, warnings, "orientation");
      out["notes"] = first.provenance.notes;
      out["elapsed_s"] = elapsed_s;
      outputs.stage_json(json_path, out, cause);
    }
    outputs.commit();
    std::cout << with_cli_flags(r.brief_report());
    if (r.segments.size() > 1) {
      std::cout << r.segments.size() << " contiguous segments: the filter restarted after each "
                << "gap; samples inside a gap of any sensor have no row\n";
    }
    std::cout << "wrote " << output.string() << " (" << r.row_count << " rows, q rotates sensor "
              << "coordinates into " << to_string(o.frame) << ") in " << fixed(elapsed_s, 3)
              << " s\n";
    print_notes(first);
    print_warnings(warnings);
  }
};

}  // namespace

void add_orient_command(CLI::App& app) {
  auto command = std::make_shared<OrientCommand>();
  CLI::App* sub = app.add_subcommand(
      "orient",
      "Orientation of every sample (EKF with orientation-deviation states, thesis 3.2): "
      "writes t_s,qw,qx,qy,qz, q rotating sensor coordinates into the navigation frame");
  command->input.add_to(sub);
  sub->add_option("-o,--output", command->output, "quaternion CSV to write")->required();
  sub->add_flag("--no-mag", command->no_mag,
                "6D: ignore the magnetometer (heading relative to the start)");
  sub->add_flag("--mag-init-only", command->mag_init_only,
                "magnetometer for the initial heading only (Paper II), then 6D");
  sub->add_option("--frame", command->frame, "navigation frame: enu (default), nwu or ned")
      ->check(CLI::IsMember(enum_printed_names<NavFrame>()));
  sub->add_flag("--smooth", command->smooth,
                "offline: RTS smoother after the filter (uses the samples after each one)");
  sub->add_flag(
      "--first-pose", command->first_pose,
      "express q relative to the first sample: the navigation frame is the sensor's first "
      "pose, R(1) = I (Paper IV)");
  sub->add_flag("--thesis", command->thesis,
                "the plain filter of thesis 3.2 (raw accelerometer with the 5 % gate, 3 states, "
                "full magnetometer vector), for comparison");
  sub->add_option("--param", command->params,
                  "set a tuning option NAME=VALUE (repeatable; units in the name), one of: " +
                      orientation::OrientationOptions::settable_names());
  sub->add_option("--imu", command->imu, "which IMU of a two-IMU recording (1 or 2)");
  sub->add_option("--json", command->json_path, "write a summary as JSON to this file");
  sub->callback([command] { command->run(); });
}

}  // namespace mova::cli
