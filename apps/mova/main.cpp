#include <CLI/CLI.hpp>
#include <iostream>

#include "mova/version.hpp"

int main(int argc, char** argv) {
  CLI::App app{"mova: clinically useful measurements of human movement from inertial sensors"};
  app.set_version_flag("--version", mova::kVersion);
  app.require_subcommand(0, 1);
  CLI11_PARSE(app, argc, argv);
  if (app.get_subcommands().empty()) std::cout << app.help();
  return 0;
}
