// mova joint REC --json OUT.json: the joint centre between two IMUs on two links (Paper II).

#include <iostream>

#include "command.hpp"
#include "input_options.hpp"
#include "mova/core/error.hpp"
#include "mova/io/reader.hpp"
#include "mova/joint/joint_centre.hpp"
#include "mova/joint/joint_centre_json.hpp"
#include "output_files.hpp"
#include "report.hpp"

namespace mova::cli {
namespace {

std::string mm(const Eigen::Vector3d& v) {
  return "[" + fixed(1e3 * v(0), 1) + ", " + fixed(1e3 * v(1), 1) + ", " + fixed(1e3 * v(2), 1) +
         "] mm";
}

struct JointCommand {
  InputOptions input;
  std::optional<std::filesystem::path> json_path;
  std::string method = "irls";
  double threshold = 1.2;
  int starts = 5;
  std::uint64_t seed = 1;
  std::optional<std::filesystem::path> second_path;

  void run() const {
    joint::JointOptions o;
    o.method = parse_enum<joint::JointMethod>(method);
    o.starts = starts;
    o.seed = seed;
    o.validate();
    joint::JointDataOptions d_opt;
    d_opt.threshold_rad_s = threshold;
    d_opt.orientations = o.method == joint::JointMethod::kLeastSquares;
    OutputFiles outputs;
    outputs.add_input(input.path);
    if (second_path) outputs.add_input(*second_path);
    outputs.add_output(json_path, "--json");
    outputs.check();
    const Recording rec =
        second_path ? joint::merge_sensors(input.read(),
                                           io::read_recording(*second_path, input.read_options()))
                    : input.read();
    const joint::JointData data = joint::joint_data(rec, d_opt);
    const joint::JointResult r = joint::estimate_joint_centre(data, o);
    if (!r.well_conditioned) {
      const double weaker = std::min(r.excitation1, r.excitation2);
      const std::string which =
          weaker < 0.1 * std::max(r.excitation1, r.excitation2)
              ? std::string(" Sensor ") + (r.excitation1 < r.excitation2 ? "1" : "2") +
                    " hardly turned (excitation " + fixed(weaker, 4) + " against " +
                    fixed(std::max(r.excitation1, r.excitation2), 4) + ")."
              : std::string(" The links turned in one plane.");
      throw CommandFailure(
          "the joint centre is not determined by this motion: along its worst direction r is "
          "uncertain by " +
          fixed(1e3 * r.worst_std_m, 1) + " mm (limit " + fixed(1e3 * o.max_std_m, 1) +
          " mm; condition number " + fixed(r.condition, 0) + ")." + which +
          " Fix: move both links about all their axes (swings in two planes, and circles).");
    }
    // Starts that ended at a clearly higher cost found other minima (thesis 6.5.5).
    const int other_minima = joint::other_minima(r);
    std::cout << "joint centre (" << joint::to_string(r.method) << ", " << r.samples_used
              << " samples over " << fixed(threshold, 2) << " rad/s):\n"
              << "  r1 " << mm(r.r1) << "  (joint in sensor 1: " << mm(r.joint_in_sensor1())
              << ")\n"
              << "  r2 " << mm(r.r2) << "  (joint in sensor 2: " << mm(r.joint_in_sensor2())
              << ")\n"
              << "  std " << mm(r.r_std_m.head<3>()) << " and " << mm(r.r_std_m.tail<3>())
              << " (statistical; worst direction " << fixed(1e3 * r.worst_std_m, 2) << " mm)\n"
              << "  cost " << r.cost << ", " << r.iterations << " iterations, excitation "
              << fixed(r.excitation, 3) << ", condition " << fixed(r.condition, 1) << "\n";
    if (other_minima > 0)
      std::cout << "  note: " << other_minima << " of " << r.start_costs.size()
                << " starts ended in another minimum with a higher cost; the lowest is kept\n";
    std::cout << "  " << joint::kSignConvention << "\n";
    print_notes(rec);
    const std::vector<Warning> warnings = plausibility_warnings(rec);
    print_warnings(warnings);
    if (json_path) {
      nlohmann::json out = joint::to_json(r);
      out["file"] = rec.provenance.source;
      out["threshold_rad_s"] = threshold;
      out["notes"] = rec.provenance.notes;
      add_warnings_json(out, warnings);
      // A result that did not converge is written for inspection, whatever its numbers.
      outputs.stage_json(json_path, out,
                         "the gyroscope or accelerometer values are far too large (check the "
                         "units, --acc-unit/--gyr-unit)",
                         /*allow_non_finite=*/!r.converged);
      outputs.commit();
    }
    if (!r.converged)
      throw CommandFailure("the solver did not converge in " + std::to_string(r.iterations) +
                           " iterations. Fix: check the recording (two rigid links), or try "
                           "another --method");
  }
};

}  // namespace

void add_joint_command(CLI::App& app) {
  auto command = std::make_shared<JointCommand>();
  CLI::App* sub = app.add_subcommand(
      "joint",
      "Joint centre between two IMUs on two links joined by a spherical joint (Paper II): r1, r2 "
      "from the joint centre to each sensor");
  command->input.add_to(sub);
  sub->add_option("--json", command->json_path, "write the result as JSON to this file");
  sub->add_option("--method", command->method,
                  "ls (needs magnetometers), ss (Gauss-Newton), sa (sub-gradient, the thesis), "
                  "irls (SA by reweighted Gauss-Newton; default)")
      ->check(CLI::IsMember(enum_printed_names<joint::JointMethod>()));
  sub->add_option("--threshold", command->threshold,
                  "[rad/s] keep samples where a gyroscope turns faster (default 1.2)")
      ->check(non_negative_number());
  sub->add_option("--starts", command->starts, "random starts, the best kept (default 5)")
      ->check(positive_number());
  sub->add_option("--seed", command->seed, "seed of the random starts");
  sub->add_option("--second", command->second_path,
                  "sensor 2 from this file (one sensor per file): interpolated onto REC's time "
                  "stamps");
  sub->callback([command] { command->run(); });
}

}  // namespace mova::cli
