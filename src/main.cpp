// y6sim command-line entry point. Each subcommand registers itself (options struct + run
// function, src/cli/); the chosen one runs from its CLI11 callback during parsing.
#include <CLI/CLI.hpp>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <exception>
#include <iostream>

#include "cli/commands.hpp"
#include "y6sim/config/config.hpp"
#include "y6sim/control/external.hpp"
#include "y6sim/model/version.hpp"

namespace {
/// SIGINT, SIGTERM or SIGHUP outside a batch (a batch installs its own handler, which finishes
/// the running flights first): the controller processes' groups are ended, then the signal
/// takes its default course. Each controller runs in its own process group, which the
/// terminal's Ctrl-C does not reach: without this they would outlive y6sim.
extern "C" void onFatalSignal(int sig) {
  y6sim::endControllerProcesses();
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"y6sim: closed-loop flight simulator for a coaxial hexacopter (Y6)"};
  app.set_version_flag("--version", std::string("y6sim ") + Y6SIM_VERSION);
  app.require_subcommand(1);
  int exit_code = 0;
  y6sim::cli::setCommandLine(argc, argv);
  y6sim::cli::setupCommands(app, exit_code);
  // A closed pipe on stdout (`y6sim compare ... | head`) is a write error reported below, not a
  // SIGPIPE that would end a batch before its files are written. External processes get the
  // default dispositions back (control/external_process.cpp).
  std::signal(SIGPIPE, SIG_IGN);
  for (const int sig : {SIGINT, SIGTERM, SIGHUP}) std::signal(sig, onFatalSignal);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    // A message may quote an input's bytes (a run file's names): no ESC sequence reaches the terminal.
    std::cerr << "error: " << y6sim::printableText(e.what()) << '\n';
    return 1;
  }
  // What a command printed (a list of runs, the controllers' names) must not be lost silently
  // on a full disk or a closed pipe.
  errno = 0;
  std::cout.flush();
  if (!std::cout || std::fflush(stdout) != 0 || std::ferror(stdout)) {
    std::cerr << "error: cannot write standard output" << (errno ? std::string(": ") + std::strerror(errno) : "") << '\n';
    return exit_code != 0 ? exit_code : 1;
  }
  return exit_code;
}
