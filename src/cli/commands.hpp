// Subcommands of the y6sim executable. Each lives in its own file with an options struct, a
// `setupXxx(CLI::App&, int& exit_code)` that registers it and a `runXxx(const XxxOptions&)`
// that does the work and returns the exit code (called from the subcommand's callback).
#pragma once

#include <CLI/CLI.hpp>

namespace y6sim::cli {

void setupVehicleInfo(CLI::App& app, int& exit_code);

/// Registers every subcommand.
inline void setupCommands(CLI::App& app, int& exit_code) { setupVehicleInfo(app, exit_code); }

}  // namespace y6sim::cli
