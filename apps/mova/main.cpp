// mova: the command-line tool. Human summaries go to stdout, errors to stderr, machine-readable
// results to the file named by --json.

#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "command.hpp"
#include "mova/core/error.hpp"
#include "mova/version.hpp"
#include "report.hpp"

int main(int argc, char** argv) {
  using namespace mova::cli;
  CLI::App app{"mova: clinically useful measurements of human movement from inertial sensors"};
  app.footer(
      "Units are SI (m/s^2, rad/s, s, Hz, m); quaternions are [w x y z].\n"
      "Exit codes: 0 ok; 1 the method could not give a trustworthy result; 2 bad input, bad\n"
      "option or usage (nothing was written); 3 internal error (please report it).\n"
      "Run 'mova COMMAND --help' for the options of a command.");
  app.set_version_flag("--version", mova::kVersion);
  app.require_subcommand(1);
  add_info_command(app);
  add_stats_command(app);
  add_resample_command(app);
  add_split_command(app);
  add_orient_command(app);
  add_tremor_command(app);
  add_calibrate_command(app);
  add_joint_command(app);
  add_torque_command(app);
  add_frf_command(app);
  add_identify_command(app);
  add_simulate_command(app);
  add_demo_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::RequiredError& e) {
    if (argc == 1) {  // plain `mova`: show what it can do
      std::cout << app.help();
      return kExitBadInput;
    }
    app.exit(e);
    return kExitBadInput;
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitBadInput;
  } catch (const CommandFailure& e) {
    std::cerr << "mova: " << with_cli_flags(e.what()) << "\n";
    return kExitFailure;
  } catch (const mova::Error& e) {
    std::cerr << "mova: error: " << with_cli_flags(e.what()) << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "mova: internal error: " << e.what() << "\n";
    return kExitInternal;
  }
  return kExitOk;
}
