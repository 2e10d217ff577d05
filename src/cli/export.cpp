// `y6sim export mcap RUN.json [--out FILE]`: the MCAP replay file of a run written after the fact
// from its files (docs/replay.md, "After the fact"): the run JSON (identity, status, segments,
// faults), its time-series CSV beside it and the resolved scenario of its folder
// (`scenarios/<name>.yaml`, which `run`, `compare` and `sweep` write), whose config hash must be
// the run's.
#include <filesystem>
#include <iostream>

#include "cli/commands.hpp"
#include "y6sim/scenario/scenario.hpp"
#include "y6sim/study/flight_mcap.hpp"
#include "y6sim/study/output.hpp"
#include "y6sim/study/run_file.hpp"
#include "y6sim/study/simulation.hpp"

namespace y6sim::cli {
namespace {

struct ExportOptions {
  std::string run_json;  ///< the run's JSON
  std::string out;       ///< --out: the MCAP file ("": beside the JSON, .mcap for .json)
  std::string scenario;  ///< --scenario: the scenario file ("": the folder's resolved scenario)
  bool zstd = false;     ///< --mcap-zstd
};

/// The folder's resolved scenario of the run: `scenarios/<name>.yaml` one or two folders up
/// (`run`: OUT/<name>/x.json; compare and sweep: OUT/runs/<name>/x.json).
std::string findScenario(const std::string& run_json, const std::string& name) {
  namespace fs = std::filesystem;
  fs::path dir = fs::path(run_json).parent_path();
  for (int up = 0; up < 3; ++up) {
    const fs::path candidate = dir / "scenarios" / (name + ".yaml");
    std::error_code ec;
    if (fs::is_regular_file(candidate, ec)) return candidate.string();
    if (dir.empty() || dir == dir.parent_path()) break;
    dir = dir.parent_path();
  }
  throw std::runtime_error(run_json + ": no resolved scenario scenarios/" + name +
                           ".yaml in its folder or above (give the scenario with --scenario FILE)");
}

int runExportMcap(const ExportOptions& o) {
  const RunFile f = readRunFile(o.run_json);
  const RunRecord& r = f.record;
  std::string stem = o.run_json;
  if (stem.size() > 5 && stem.compare(stem.size() - 5, 5, ".json") == 0) stem.resize(stem.size() - 5);
  const std::string csv = stem + ".csv";
  if (!std::filesystem::exists(csv)) {
    throw std::runtime_error(csv + ": no time series beside the run JSON (compare and sweep keep none: fly the run with "
                                   "`y6sim run`, or give them --mcap)");
  }
  RunResult run;
  run.series = readTimeSeriesCsv(csv);
  std::vector<ConfigOverride> overrides;  // a sweep point's values
  if (f.has_batch && f.batch.sweep_keys.size() == r.point_values.size()) {
    for (std::size_t i = 0; i < r.point_values.size(); ++i) overrides.push_back({f.batch.sweep_keys[i], r.point_values[i]});
  }
  const std::string scenario_path = o.scenario.empty() ? findScenario(o.run_json, r.scenario) : o.scenario;
  const Scenario sc = loadScenario(scenario_path, overrides);
  const std::string hash = configHash(sc.canonical_config, r.controller, r.seed);
  if (hash != r.config_hash) {
    throw std::runtime_error(scenario_path + ": not the scenario the run flew (config hash " + hash + ", the run's " +
                             r.config_hash + ")");
  }
  const std::string out = o.out.empty() ? stem + ".mcap" : o.out;
  writeFileAtomic(out, runMcap(sc, r, run, o.zstd));
  std::cout << "wrote " << out << " (" << run.series.rows.size() << " rows of " << csv << ")\n";
  return 0;
}

}  // namespace

void setupExport(CLI::App& app, int& exit_code) {
  CLI::App* sub = app.add_subcommand("export", "Write a run's files in another format after the fact");
  sub->require_subcommand(1);
  auto o = std::make_shared<ExportOptions>();
  CLI::App* m = sub->add_subcommand("mcap", "The MCAP replay file of a run from its JSON, its CSV and its folder's scenario (docs/replay.md)");
  m->add_option("run_json", o->run_json, "the run's JSON (its time-series CSV beside it)")->required()->check(CLI::ExistingFile);
  m->add_option("--out", o->out, "the MCAP file (default: beside the JSON)");
  m->add_option("--scenario", o->scenario, "the scenario file (default: the folder's scenarios/<name>.yaml)")
      ->check(CLI::ExistingFile);
  m->add_flag("--mcap-zstd", o->zstd, "compress the file's chunks with zstd");
  m->callback([o, &exit_code] { exit_code = runExportMcap(*o); });
}

}  // namespace y6sim::cli
