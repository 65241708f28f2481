// mova orient REC -o Q.csv: orientation of every sample with the EKF of docs/orientation.md
// (thesis 3.2), optionally RTS-smoothed; writes t_s,qw,qx,qy,qz.

#include <algorithm>
#include <chrono>
#include <iostream>

#include "command.hpp"
#include "input_options.hpp"
#include "mova/core/error.hpp"
#include "mova/io/timing.hpp"
#include "mova/orientation/estimate.hpp"
#include "mova/orientation/estimate_json.hpp"
#include "output_files.hpp"
#include "report.hpp"

namespace mova::cli {
namespace {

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

  void run() const {
    const orientation::OrientationOptions o = options();
    OutputFiles outputs;
    outputs.add_input(input.path);
    outputs.add_output(output, "-o");
    outputs.add_output(json_path, "--json");
    outputs.check();
    const Recording rec =
        input.read(no_mag ? InputOptions::Mag::kLeaveOut : InputOptions::Mag::kUse);
    if (imu < 1 || imu > rec.imus.size()) {
      throw ConfigError("--imu " + std::to_string(imu) + " but the recording has " +
                        std::to_string(rec.imus.size()) + " IMU(s). Fix: use --imu 1" +
                        (rec.imus.size() > 1 ? " or --imu 2" : ""));
    }
    const auto start = std::chrono::steady_clock::now();
    const orientation::OrientationResult r = orientation::estimate_orientation(rec, o, imu - 1);
    const double elapsed_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

    Eigen::MatrixXd table(r.q_ns.rows(), 5);
    table.col(0) = r.t_s;
    table.rightCols<4>() = r.q_ns;
    std::vector<Warning> warnings = plausibility_warnings(rec);
    const bool bias_flagged = std::any_of(warnings.begin(), warnings.end(), [](const Warning& w) {
      return w.code == "gyr_bias_large";
    });
    if (auto w = check_gyroscope_bias(r.gyr_bias.bottomRows<1>().transpose(),
                                      "the filter's final gyroscope bias estimate");
        w && !bias_flagged) {
      warnings.push_back(*w);
    }
    const std::string cause =
        "the sample period is too small or too large for the filter (the rate, --rate, or the "
        "time stamps), or a tuning value (--param) is extreme";
    outputs.stage_table(output, {"t_s", "qw", "qx", "qy", "qz"}, table, cause);
    if (json_path) {
      nlohmann::json out = orientation::summary_to_json(r);
      out["file"] = rec.provenance.source;
      out["output"] = output.string();
      if (first_pose) out["frame"] = "first-pose";
      out["thesis_filter"] = thesis;
      add_warnings_json(out, warnings, "orientation");
      out["notes"] = rec.provenance.notes;
      out["elapsed_s"] = elapsed_s;
      outputs.stage_json(json_path, out, cause);
    }
    outputs.commit();
    std::cout << with_cli_flags(r.brief_report());
    if (r.segments.size() > 1) {
      std::cout << r.segments.size() << " contiguous segments: the filter restarted after each "
                << "gap; samples inside a gap of any sensor have no row\n";
    }
    std::cout << "wrote " << output.string() << " (" << r.q_ns.rows() << " rows, q rotates sensor "
              << "coordinates into " << to_string(o.frame) << ") in " << fixed(elapsed_s, 3)
              << " s\n";
    print_notes(rec);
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
