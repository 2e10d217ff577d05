// `y6sim export mcap RUN.json [--out FILE]`: the MCAP replay file of a run written after the fact
// from its files (docs/replay.md, "After the fact"): the run JSON (identity, status, segments,
// faults), its time-series CSV beside it and the resolved scenario of its folder
// (`scenarios/<name>.yaml`, which `run`, `compare` and `sweep` write), whose config hash must be
// the run's. Without a CSV (compare and sweep keep none) the run is flown again, and must give
// the file's status and metrics.
#include <cmath>
#include <filesystem>
#include <iostream>

#include "cli/batch_outputs.hpp"
#include "cli/commands.hpp"
#include "y6sim/config/config.hpp"
#include "study/json_file.hpp"
#include "y6sim/model/number_format.hpp"
#include "y6sim/scenario/scenario.hpp"
#include "y6sim/study/batch.hpp"
#include "y6sim/study/flight_mcap.hpp"
#include "y6sim/study/metrics.hpp"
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
  // The name comes from the file: one that is not a scenario's name (a slash, "..") would look
  // outside the folder.
  if (const std::string problem = outputNameProblem(name); !problem.empty()) {
    throw std::runtime_error(run_json + ": scenario: " + problem + ", got '" + printableText(name) + "'");
  }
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

/// The folder's scenario `name` (its resolved YAML at `path`) as the batch flew it: with the
/// snapshot's metadata of the folder's manifest when it has a `reproduce` object (compare, sweep:
/// the files its includes came from, so that a process controller's relative program is found
/// as rerun finds it), else the file alone (a `run` folder).
Scenario folderScenario(const std::string& path, const std::string& name, const std::vector<ConfigOverride>& overrides) {
  const std::filesystem::path manifest = std::filesystem::path(path).parent_path().parent_path() / "manifest.json";
  std::error_code ec;
  if (std::filesystem::is_regular_file(manifest, ec)) {
    const ManifestFile m = readManifestFile(manifest.string());
    if (m.has_reproduce && m.reproduce.contains("scenarios")) {
      try {
        for (const auto& s : m.reproduce.at("scenarios")) {
          if (s.at("name").get<std::string>() == name) return loadSnapshot(path, snapshotOfReproduce(s), overrides);
        }
      } catch (const nlohmann::json::exception& e) {
        throw std::runtime_error(manifest.string() + ": the 'reproduce' object is malformed: " + e.what());
      }
    }
  }
  return loadScenario(path, overrides);
}

/// "" when `again` ended as `file` did and has its metrics to the bit (NaN as NaN); else the first
/// difference.
std::string differenceFrom(const RunRecord& file, const RunRecord& again) {
  if (again.status != file.status) {
    return std::string("status ") + toString(again.status) + ", the file's " + toString(file.status);
  }
  if (again.metrics.size() != file.metrics.size()) return "another number of segments";
  const auto& defs = reportedMetricDefinitions();
  for (std::size_t s = 0; s < file.metrics.size(); ++s) {
    for (std::size_t i = 0; i < defs.size(); ++i) {
      const double a = again.metrics[s].m.at(i), b = file.metrics[s].m.at(i);
      if (!(a == b || (std::isnan(a) && std::isnan(b)))) {
        return defs[i].name + " of " + file.metrics[s].segment + " " + formatNumber(a, 17) + ", the file's " +
               formatNumber(b, 17);
      }
    }
  }
  return "";
}

int runExportMcap(const ExportOptions& o) {
  const RunFile f = readRunFile(o.run_json);
  const RunRecord& r = f.record;
  std::string stem = o.run_json;
  if (stem.size() > 5 && stem.compare(stem.size() - 5, 5, ".json") == 0) stem.resize(stem.size() - 5);
  const std::string csv = stem + ".csv";
  std::vector<ConfigOverride> overrides;  // a sweep point's values
  if (f.has_batch && f.batch.sweep_keys.size() == r.point_values.size()) {
    for (std::size_t i = 0; i < r.point_values.size(); ++i) overrides.push_back({f.batch.sweep_keys[i], r.point_values[i]});
  }
  const std::string scenario_path = o.scenario.empty() ? findScenario(o.run_json, r.scenario) : o.scenario;
  const Scenario sc = o.scenario.empty() ? folderScenario(scenario_path, r.scenario, overrides)
                                         : loadScenario(scenario_path, overrides);
  const std::string hash = configHash(sc.canonical_config, r.controller, r.seed);
  if (hash != r.config_hash) {
    throw std::runtime_error(scenario_path + ": not the scenario the run flew (config hash " + hash + ", the run's " +
                             r.config_hash + ")");
  }
  RunResult run;
  std::string source = csv;
  if (std::filesystem::exists(csv)) {
    run.series = readTimeSeriesCsv(csv);
  } else {
    // compare and sweep keep no time series: the run is flown again (same scenario, controller and
    // seed: the same flight, docs/replay.md), and must give the file's status and metrics.
    const RunRecord again = runAndMeasure(sc, r.controller, r.seed, &run, true);
    if (const std::string d = differenceFrom(r, again); !d.empty()) {
      throw std::runtime_error(o.run_json + ": no time series beside it, and flown again the run differs from the file (" +
                               d + "; the file's build " + (f.build.empty() ? "unknown" : f.build) +
                               "): export it with the build that flew it, or fly it with `y6sim run`");
    }
    source = "the run flown again (no " + std::filesystem::path(csv).filename().string() + " beside it; status and " +
             std::to_string(r.metrics.size()) + " segments' metrics equal the file's)";
  }
  const std::string out = o.out.empty() ? stem + ".mcap" : o.out;
  writeFileAtomic(out, runMcap(sc, r, run, o.zstd));
  std::cout << "wrote " << out << " (" << run.series.rows.size() << " rows of " << source << ")\n";
  return 0;
}

}  // namespace

void setupExport(CLI::App& app, int& exit_code) {
  CLI::App* sub = app.add_subcommand("export", "Write a run's files in another format after the fact");
  sub->require_subcommand(1);
  auto o = std::make_shared<ExportOptions>();
  CLI::App* m = sub->add_subcommand("mcap", "The MCAP replay file of a run from its JSON, its CSV (or the run flown again) and its folder's scenario (docs/replay.md)");
  m->add_option("run_json", o->run_json, "the run's JSON (its time-series CSV beside it; without one the run is flown again)")->required()->check(CLI::ExistingFile);
  m->add_option("--out", o->out, "the MCAP file (default: beside the JSON)");
  m->add_option("--scenario", o->scenario, "the scenario file (default: the folder's scenarios/<name>.yaml)")
      ->check(CLI::ExistingFile);
  m->add_flag("--mcap-zstd", o->zstd, "compress the file's chunks with zstd");
  m->callback([o, &exit_code] { exit_code = runExportMcap(*o); });
}

}  // namespace y6sim::cli
