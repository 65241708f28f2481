#pragma once
// The CLI's commands: each file cmd_<name>.cpp adds one subcommand through add_<name>_command.
// A command's callback throws mova::Error for bad input; main() turns that into a message and
// exit code 2.

#include <CLI/CLI.hpp>
#include <stdexcept>

namespace mova::cli {

/// Exit codes of the mova command (also listed in `mova --help`).
enum ExitCode : int {
  kExitOk = 0,
  kExitFailure = 1,   ///< the method ran but could not give a trustworthy result
  kExitBadInput = 2,  ///< bad input file, bad option or usage error: nothing was written
  kExitInternal = 3,  ///< a bug in mova
};

/// Thrown by a command whose method ran but could not give a trustworthy result (exit code 1).
class CommandFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

void add_info_command(CLI::App& app);
void add_stats_command(CLI::App& app);
void add_simulate_command(CLI::App& app);
void add_resample_command(CLI::App& app);
void add_split_command(CLI::App& app);
void add_demo_command(CLI::App& app);
void add_orient_command(CLI::App& app);
void add_tremor_command(CLI::App& app);
void add_calibrate_command(CLI::App& app);
void add_joint_command(CLI::App& app);
void add_torque_command(CLI::App& app);
void add_frf_command(CLI::App& app);
void add_identify_command(CLI::App& app);  ///< identify and simulate-model

}  // namespace mova::cli
