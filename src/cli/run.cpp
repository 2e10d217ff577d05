// `y6sim run SCENARIO`: one flight; writes the time-series CSV and the metrics JSON and prints
// a one-screen summary.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "cli/commands.hpp"
#include "y6sim/study/output.hpp"
#include "y6sim/study/batch.hpp"
#include "cli/batch_outputs.hpp"
#include "y6sim/study/flight_mcap.hpp"
#include "y6sim/study/paper.hpp"

namespace y6sim::cli {
namespace {

struct RunOptions {
  std::string scenario;
  std::string controller;               ///< empty: the scenario's first controller
  std::string seed;                     ///< empty: the scenario's seed
  std::string out = "y6sim-out/runs";  ///< never ./results: the main job passes --out itself
  std::string integrator;               ///< empty: the scenario's
  std::vector<std::string> sets;
  std::vector<std::string> includes;    ///< --include FILE: fragments merged into the scenario
  std::string mcap;                     ///< --mcap FILE: the flight as MCAP (docs/replay.md); "" for none
  bool mcap_zstd = false;               ///< --mcap-zstd: its chunks zstd-compressed
};

/// The folder's manifest.json, grown by this run: `run` is called once per flight into one
/// folder (results/series), so the manifest lists every scenario, controller and seed of the
/// runs in it, read back from the run JSONs already there.
void writeManifest(const std::string& out, const std::string& scenario, const ControllerSet& set,
                   const std::string& controller, std::uint64_t seed) {
  namespace fs = std::filesystem;
  ManifestBatch m;
  m.command = "run";
  auto addOnce = [](auto& list, const auto& item) {
    if (std::find(list.begin(), list.end(), item) == list.end()) list.push_back(item);
  };
  std::vector<fs::path> files;
  for (const auto& dir : fs::directory_iterator(out)) {
    if (!dir.is_directory()) continue;
    for (const auto& f : fs::directory_iterator(dir.path())) {
      if (f.path().extension() == ".json") files.push_back(f.path());
    }
  }
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    // <out>/<scenario>/<controller>_seed<N>.json
    const std::string stem = f.stem().string();
    const std::size_t at = stem.rfind("_seed");
    if (at == std::string::npos) continue;
    const std::string seed_text = stem.substr(at + 5);
    if (seed_text.empty() || seed_text.find_first_not_of("0123456789") != std::string::npos) continue;
    addOnce(m.scenarios, f.parent_path().filename().string());
    addOnce(m.controllers, stem.substr(0, at));
    addOnce(m.seeds, static_cast<std::uint64_t>(std::stoull(seed_text)));
  }
  addOnce(m.scenarios, scenario);
  addOnce(m.controllers, controller);
  addOnce(m.seeds, seed);
  std::sort(m.seeds.begin(), m.seeds.end());
  // Controllers in registry order, so the scripts draw them in the same order whatever the
  // order of the runs.
  std::vector<std::string> ordered;
  for (const auto& spec : controllerRegistry()) {
    if (std::find(m.controllers.begin(), m.controllers.end(), spec.name) != m.controllers.end()) ordered.push_back(spec.name);
  }
  // External controllers (control/external.hpp) with runs in the folder are listed after the
  // registry's, when this scenario (with its --include files) defines them.
  for (const auto& c : m.controllers) {
    if (const ControllerDefinition* d = set.find(c)) addExternal(m, *d);
  }
  for (const auto& c : m.controllers) {
    if (!findController(c)) ordered.push_back(c);
  }
  m.controllers = ordered;
  writeFileAtomic(out + "/manifest.json", manifestJson(m));
}

int runRun(const RunOptions& o) {
  std::vector<ConfigOverride> overrides;
  for (const auto& s : o.sets) overrides.push_back(parseOverride(s));
  if (!o.integrator.empty()) overrides.push_back({"integrator.method", o.integrator});
  const Scenario sc = loadScenario(o.scenario, overrides, o.includes);
  const std::string controller = o.controller.empty() ? sc.controllers.front() : o.controller;
  setupFor(sc, controller, 0);  // rejects an unknown name before flying
  const std::uint64_t seed = o.seed.empty() ? sc.seed : parseSeed(o.seed);
  const OutputLock lock(o.out);
  makeFolder(outputPath(o.out, {sc.name}));  // before flying: a folder that cannot be made costs no flight

  RunResult run;
  const RunRecord r = runAndMeasure(sc, controller, seed, &run, true);
  const std::string stem = outputPath(o.out, {sc.name, controller + "_seed" + std::to_string(seed)});
  writeFileAtomic(stem + ".csv", timeSeriesCsv(run.series));
  writeFileAtomic(stem + ".json", metricsJson(r));
  writeManifest(o.out, sc.name, sc.controller_set, controller, seed);
  writeSnapshots(o.out, {sc.name}, {snapshotOf(sc)});  // what `y6sim export` reads the scenario from
  if (!o.mcap.empty()) writeFileAtomic(o.mcap, runMcap(sc, r, run, o.mcap_zstd));

  std::printf("%s / %s / seed %llu: %s at t = %.2f s%s%s\n", sc.name.c_str(), controller.c_str(),
              static_cast<unsigned long long>(seed), toString(r.status), r.end_time_s, r.message.empty() ? "" : ": ",
              r.message.c_str());
  std::printf("%-14s %8s %8s %8s %8s %8s %8s %9s %9s %8s\n", "segment", "contour", "max_dev", "euclid", "rmse",
              "mae", "std", "max_v", "max_a", "tilt");
  for (const auto& s : r.metrics) {
    const Metrics& m = s.m;
    std::printf("%-14s %8.3f %8.3f %8.3f %8.3f %8.3f %8.3f %9.2f %9.2f %8.1f\n", s.segment.c_str(), m["contour"],
                m["max_deviation"], m["euclidean"], m["rmse"], m["mae"], m["std"], m["max_speed"], m["max_accel"],
                m["max_tilt_deg"]);
  }
  std::printf("(m, m/s, m/s^2, deg)  integrator: %ld steps, %ld RHS evaluations; %.2f s wall, %.0fx real time\n",
              r.integrator_stats.steps, r.integrator_stats.rhs_evals, r.wall_s,
              r.wall_s > 0 ? r.end_time_s / r.wall_s : 0.0);
  std::printf("wrote %s.csv and %s.json\n", stem.c_str(), stem.c_str());
  if (!o.mcap.empty()) std::printf("wrote %s\n", o.mcap.c_str());
  return 0;
}

}  // namespace

void setupRun(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<RunOptions>();
  CLI::App* sub = app.add_subcommand("run", "Fly one scenario with one controller and seed");
  sub->add_option("scenario", opt->scenario, "scenario YAML file")->required()->check(CLI::ExistingFile);
  sub->add_option("--controller", opt->controller, "one of the registered controllers: " + controllerNameList() + " (default: the scenario's first)");
  sub->add_option("--seed", opt->seed, "seed of wind and sensor noise (default: the scenario's)");
  sub->add_option("--out", opt->out, "output folder")->capture_default_str();
  sub->add_option("--integrator", opt->integrator, "cvode or rk4 (default: the scenario's)")
      ->check(CLI::IsMember({"cvode", "rk4"}));
  sub->add_option("--set", opt->sets, "override a scenario key: KEY.PATH=VALUE (repeatable)");
  sub->add_option("--include", opt->includes,
                  "a YAML fragment merged into the scenario (e.g. an external controller's block; repeatable)")
      ->check(CLI::ExistingFile);
  CLI::Option* mcap = sub->add_option("--mcap", opt->mcap, "also write the flight as an MCAP file for Foxglove (docs/replay.md)");
  sub->add_flag("--mcap-zstd", opt->mcap_zstd, "with --mcap: compress the file's chunks with zstd (about eight times smaller)")->needs(mcap);
  sub->callback([opt, &exit_code]() { exit_code = runRun(*opt); });
}

}  // namespace y6sim::cli
