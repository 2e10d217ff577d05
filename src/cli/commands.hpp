// Subcommands of the y6sim executable. Each lives in its own file with an options struct, a
// `setupXxx(CLI::App&, int& exit_code)` that registers it and a `runXxx(const XxxOptions&)`
// that does the work and returns the exit code (called from the subcommand's callback).
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace y6sim::cli {

void setupVehicleInfo(CLI::App& app, int& exit_code);
void setupControllers(CLI::App& app, int& exit_code);
void setupMetrics(CLI::App& app, int& exit_code);
void setupValidate(CLI::App& app, int& exit_code);
void setupRun(CLI::App& app, int& exit_code);
void setupCompare(CLI::App& app, int& exit_code);
void setupSweep(CLI::App& app, int& exit_code);
void setupMerge(CLI::App& app, int& exit_code);
void setupCheck(CLI::App& app, int& exit_code);
void setupRerun(CLI::App& app, int& exit_code);
void setupTrajectory(CLI::App& app, int& exit_code);
void setupExport(CLI::App& app, int& exit_code);

/// Registers every subcommand.
inline void setupCommands(CLI::App& app, int& exit_code) {
  setupRun(app, exit_code);
  setupCompare(app, exit_code);
  setupSweep(app, exit_code);
  setupMerge(app, exit_code);
  setupCheck(app, exit_code);
  setupRerun(app, exit_code);
  setupExport(app, exit_code);
  setupValidate(app, exit_code);
  setupVehicleInfo(app, exit_code);
  setupTrajectory(app, exit_code);
  setupControllers(app, exit_code);
  setupMetrics(app, exit_code);
}

/// The process's command line, kept by main() for the manifests (`invocation`).
void setCommandLine(int argc, const char* const* argv);
const std::vector<std::string>& commandLine();
/// The manifest's `invocation` object (one line of JSON): argv, working folder, version and
/// build; `shard` ("K/N") when the process flew one shard.
std::string invocationJson(const std::string& shard = "");

/// Whether `a` and `b` name the same folder, or one lies inside the other (after symlinks).
bool foldersOverlap(const std::string& a, const std::string& b);

/// Splits "a,b,c".
std::vector<std::string> splitList(const std::string& text);

/// A one-line progress display on stderr when it is a terminal ("\r[12/60] ...").
class Progress {
 public:
  explicit Progress(std::size_t total);
  void done(const std::string& what);
  void finish();

 private:
  std::size_t total_, count_ = 0;
  bool tty_;
};

}  // namespace y6sim::cli
