// mova calibrate REC --json CAL.json: accelerometer calibration through the EKF (Paper I,
// Algorithm 1), and mova apply-calibration REC CAL.json -o OUT.csv.

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>

#include "command.hpp"
#include "input_options.hpp"
#include "mova/calibration/accelerometer.hpp"
#include "mova/calibration/calibration_file.hpp"
#include "mova/core/error.hpp"
#include "mova/io/reader.hpp"
#include "output_files.hpp"
#include "report.hpp"

namespace mova::cli {
namespace {

// "T0:T1" in seconds.
calibration::TimeSpan parse_span(const std::string& text) {
  const auto colon = text.find(':');
  try {
    if (colon == std::string::npos) throw std::invalid_argument("no colon");
    std::size_t used0 = 0, used1 = 0;
    const std::string a = text.substr(0, colon), b = text.substr(colon + 1);
    calibration::TimeSpan span{std::stod(a, &used0), std::stod(b, &used1)};
    if (used0 != a.size() || used1 != b.size()) throw std::invalid_argument("trailing text");
    return span;
  } catch (const std::exception&) {
    throw ConfigError("--stationary '" + text +
                      "' is not T0:T1 in seconds. Fix: e.g. --stationary 0.5:20");
  }
}

// Replaces the gyroscope of `rec` by that of `gyro` (same time stamps, to 1 µs).
void take_gyroscope(Recording& rec, const Recording& gyro) {
  const Location where{gyro.provenance.source, std::nullopt, std::nullopt, "gyr", std::nullopt};
  if (!gyro.imu().has_gyr())
    throw InputError(
        "the file given with --gyro has no gyroscope columns", where,
        "give a CSV with gyr_x_rad_s, gyr_y_rad_s, gyr_z_rad_s (see docs/file-formats.md)");
  if (gyro.size() != rec.size()) {
    throw InputError("the file given with --gyro has " + std::to_string(gyro.size()) +
                         " samples, the recording " + std::to_string(rec.size()),
                     where,
                     "give the gyroscope recorded with this accelerometer, sample by sample");
  }
  for (Eigen::Index k = 0; k < rec.size(); ++k) {
    if (std::abs(gyro.t_s(k) - rec.t_s(k)) > 1e-6) {
      Location at = where;
      at.sample = k;
      throw InputError("the time stamps of the file given with --gyro differ from the recording's",
                       at, "give the gyroscope recorded with this accelerometer, sample by sample");
    }
  }
  rec.imu().gyr = gyro.imu().gyr;
  rec.imu().gyr_unit = gyro.imu().gyr_unit;
  rec.provenance.notes.push_back("gyroscope taken from " + gyro.provenance.source);
}

// The library's calibration file plus what only the command knows: the recording, |g|, the
// notes and the time taken; the message names the CLI's flags.
nlohmann::json calibration_json(const calibration::AccCalibrationResult& r, const Recording& rec,
                                double gravity, double elapsed_s) {
  nlohmann::json out = to_json(r);
  out["file"] = rec.provenance.source;
  out["gravity_m_s2"] = gravity;
  out["message"] = with_cli_flags(r.message);
  out["notes"] = rec.provenance.notes;
  out["elapsed_s"] = elapsed_s;
  return out;
}

struct CalibrateCommand {
  InputOptions input;
  std::optional<std::filesystem::path> json_path;
  std::optional<std::filesystem::path> gyro_path;
  double gravity = kStandardGravity;
  std::string stationary;
  std::string samples = "auto";
  bool fd = false;
  bool from_identity = false;
  int max_iterations = 50;

  void run() const {
    calibration::AccCalibrationOptions o;
    o.gravity_m_s2 = gravity;
    if (!stationary.empty()) o.initial_rest = parse_span(stationary);
    o.samples = parse_enum<calibration::AccSampleSelection>(samples);
    o.initialise_from_poses = !from_identity;
    o.solver.derivatives = fd ? calibration::DerivativeMethod::kFiniteDifference
                              : calibration::DerivativeMethod::kExact;
    o.solver.max_iterations = max_iterations;
    if (isatty(STDERR_FILENO)) {
      o.solver.progress = [](int it, double cost, double decrement) {
        std::cerr << "\riteration " << it << ": cost " << cost << ", predicted decrease "
                  << decrement << "        " << std::flush;
      };
    }
    o.validate();
    OutputFiles outputs;
    outputs.add_input(input.path);
    if (gyro_path) outputs.add_input(*gyro_path);
    outputs.add_output(json_path, "--json");
    outputs.check();
    Recording rec = input.read(InputOptions::Mag::kLeaveOut);  // Paper I uses acc and gyr only
    if (gyro_path) {
      io::ReadOptions ro = input.read_options();
      take_gyroscope(rec, io::read_recording(*gyro_path, ro));
    }
    const auto start = std::chrono::steady_clock::now();
    const calibration::AccCalibrationResult r = calibration::calibrate_accelerometer(rec, o);
    const double elapsed_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (o.solver.progress) std::cerr << "\n";
    if (r.status == calibration::CalibrationStatus::kIllConditioned)
      throw CommandFailure(r.message);
    std::cout << with_cli_flags(r.brief_report()) << "\n";
    std::cout << "in " << fixed(elapsed_s, 2) << " s (" << to_string(o.solver.derivatives)
              << " derivatives)\n";
    print_notes(rec);
    // Raw counts cannot be checked: the checks look at the recording as calibrated.
    std::vector<Warning> warnings;
    if (r.ok()) {
      warnings =
          plausibility_warnings(calibration::apply_calibration(rec, r.calibration, std::nullopt));
    }
    print_warnings(warnings);
    nlohmann::json out = calibration_json(r, rec, gravity, elapsed_s);
    add_warnings_json(out, warnings);
    // A result that is not trustworthy is written for inspection, with its status and message.
    outputs.stage_json(json_path, out,
                       "the accelerometer values are far too large or too small for --gravity "
                       "(check the unit, --acc-unit)",
                       /*allow_non_finite=*/!r.ok());
    outputs.commit();
    if (!r.ok()) throw CommandFailure(r.message);
  }
};

struct ApplyCalibrationCommand {
  InputOptions input;
  std::filesystem::path calibration_path;
  std::filesystem::path output;
  bool keep_gyro_bias = false;

  void run() const {
    OutputFiles outputs;
    outputs.add_input(calibration_path);
    outputs.add_input(input.path);
    outputs.add_output(output, "-o");
    outputs.check();
    const calibration::CalibrationFile f = calibration::read_calibration_file(calibration_path);
    if (f.status != "ok") {
      throw ConfigError("the calibration in " + calibration_path.string() + " is '" + f.status +
                        "', not usable. Fix: calibrate again (mova calibrate) and apply a result "
                        "whose status is ok");
    }
    const Recording rec = input.read();
    const Recording out = calibration::apply_calibration(
        rec, f.calibration, keep_gyro_bias ? std::nullopt : std::optional(f.gyro_bias));
    outputs.stage_recording(output, out,
                            "the calibration's D is nearly singular or its values are far too "
                            "large for this recording");
    outputs.commit();
    std::cout << "wrote " << output.string() << " (" << out.size()
              << " samples, accelerometer in m/s²"
              << (keep_gyro_bias ? "" : ", gyroscope bias removed") << ")\n";
    print_notes(out);
  }
};

}  // namespace

void add_calibrate_command(CLI::App& app) {
  auto command = std::make_shared<CalibrateCommand>();
  CLI::App* sub = app.add_subcommand(
      "calibrate",
      "Accelerometer calibration (D, b) by maximum likelihood through the EKF (Paper I): the "
      "sensor at rest first, then turned into different orientations");
  command->input.add_to(sub);
  sub->add_option("--json", command->json_path, "write the calibration as JSON to this file");
  sub->add_option("--gyro", command->gyro_path,
                  "take the gyroscope (rad/s) from this file, with the same time stamps");
  sub->add_option("--gravity", command->gravity, "local |g| [m/s²] (default 9.80665)");
  sub->add_option("--stationary", command->stationary,
                  "the initial rest T0:T1 [s] (default: the first still segment found)");
  sub->add_option("--samples", command->samples,
                  "accelerometer samples in the likelihood: auto (still poses when there are "
                  "six or more, else all), all (the thesis), still")
      ->check(CLI::IsMember(enum_printed_names<calibration::AccSampleSelection>()));
  sub->add_flag("--fd", command->fd,
                "finite-difference derivatives (the thesis) instead of exact ones (Jets)");
  sub->add_flag("--from-identity", command->from_identity,
                "start from D = I, b = 0 (Algorithm 1) instead of the ellipsoid fit of the poses");
  sub->add_option("--max-iterations", command->max_iterations, "Gauss-Newton iterations at most")
      ->check(positive_number());
  sub->callback([command] { command->run(); });

  auto apply = std::make_shared<ApplyCalibrationCommand>();
  CLI::App* sub_apply = app.add_subcommand(
      "apply-calibration",
      "Apply a calibration of mova calibrate: accelerometer D^-1 (y - b) in m/s², gyroscope bias "
      "removed");
  apply->input.add_to(sub_apply);
  sub_apply->add_option("CAL", apply->calibration_path, "calibration JSON of mova calibrate")
      ->required();
  sub_apply->add_option("-o,--output", apply->output, "calibrated recording CSV to write")
      ->required();
  sub_apply->add_flag("--keep-gyro-bias", apply->keep_gyro_bias,
                      "leave the gyroscope as it is (its bias may have changed since)");
  sub_apply->callback([apply] { apply->run(); });
}

}  // namespace mova::cli
