// y6sim command-line entry point. Each subcommand registers itself (options struct + run
// function, src/cli/); the chosen one runs from its CLI11 callback during parsing.
#include <CLI/CLI.hpp>

#include <exception>
#include <iostream>

#include "cli/commands.hpp"
#include "y6sim/model/version.hpp"

int main(int argc, char** argv) {
  CLI::App app{"y6sim: closed-loop flight simulator for a coaxial hexacopter (Y6)"};
  app.set_version_flag("--version", std::string("y6sim ") + Y6SIM_VERSION);
  app.require_subcommand(1);
  int exit_code = 0;
  y6sim::cli::setupCommands(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 1;
  }
  return exit_code;
}
