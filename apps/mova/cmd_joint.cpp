// mova joint REC --json OUT.json: the joint centre between two IMUs on two links (Paper II).

#include <iostream>

#include "command.hpp"
#include "input_options.hpp"
#include "mova/core/error.hpp"
#include "mova/io/reader.hpp"
#include "mova/joint/joint_centre.hpp"
#include "output_files.hpp"
#include "report.hpp"

namespace mova::cli {
namespace {

constexpr const char* kSignConvention =
    "r_i points from the joint centre to sensor i's origin, in sensor i's frame "
    "(a_i = a0_i + w x (w x r_i) + wdot x r_i); the joint centre in sensor i's frame is -r_i";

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
    const Recording rec = second_path
                              ? joint::merge_sensors(input.read(),
                                                     io::read_recording(*second_path,
                                                                        input.read_options()))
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
    int other_minima = 0;
    for (double c : r.start_costs) other_minima += c > 1.01 * r.cost + 1e-12 ? 1 : 0;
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
    std::cout << "  " << kSignConvention << "\n";
    print_notes(rec);
    const std::vector<Warning> warnings = plausibility_warnings(rec);
    print_warnings(warnings);
    if (json_path) {
      nlohmann::json out;
      out["file"] = rec.provenance.source;
      out["method"] = joint::to_string(r.method);
      out["r1"] = to_json(r.r1);
      out["r2"] = to_json(r.r2);
      out["joint_in_sensor1"] = to_json(r.joint_in_sensor1());
      out["joint_in_sensor2"] = to_json(r.joint_in_sensor2());
      out["unit"] = "m";
      out["sign_convention"] = kSignConvention;
      out["cost"] = r.cost;
      out["samples_used"] = r.samples_used;
      out["threshold_rad_s"] = threshold;
      out["excitation"] = r.excitation;
      out["excitation_sensor1"] = r.excitation1;
      out["excitation_sensor2"] = r.excitation2;
      out["condition"] = r.condition;
      out["r1_std"] = to_json(Eigen::Vector3d(r.r_std_m.head<3>()));
      out["r2_std"] = to_json(Eigen::Vector3d(r.r_std_m.tail<3>()));
      out["worst_std"] = r.worst_std_m;
      out["converged"] = r.converged;
      out["iterations"] = r.iterations;
      out["start_costs"] = r.start_costs;
      out["other_minima"] = other_minima;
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
