// `y6sim compare SCENARIO...` and `y6sim sweep SCENARIO --set KEY=V1,V2,...`: batches of
// flights over controllers and seeds (and values), with tidy CSV and Markdown tables.
#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <memory>

#include "cli/commands.hpp"
#include "y6sim/study/output.hpp"
#include "y6sim/study/batch.hpp"
#include "y6sim/study/paper.hpp"

namespace y6sim::cli {
namespace {

// Set by SIGINT/SIGTERM: the batch starts no new run, finishes the running ones and writes the
// aggregate files of the finished runs. Lock-free atomics are async-signal-safe.
std::atomic<bool> g_interrupted{false};
extern "C" void onInterrupt(int) { g_interrupted.store(true); }

/// Installs the handler for the lifetime of a batch and restores the previous one after.
class InterruptGuard {
 public:
  InterruptGuard() {
    g_interrupted.store(false);
    old_int_ = std::signal(SIGINT, onInterrupt);
    old_term_ = std::signal(SIGTERM, onInterrupt);
  }
  ~InterruptGuard() {
    std::signal(SIGINT, old_int_);
    std::signal(SIGTERM, old_term_);
  }
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;

 private:
  void (*old_int_)(int) = SIG_DFL;
  void (*old_term_)(int) = SIG_DFL;
};

/// Exit code and message of a batch that was interrupted (130, as a shell reports SIGINT).
int reportInterrupted(std::size_t done, std::size_t total) {
  std::cerr << "interrupted: " << done << " of " << total << " runs finished; their files are written\n";
  return 130;
}

struct BatchOptions {
  std::vector<std::string> scenarios;
  std::string controllers;  ///< comma list; empty: each scenario's own list
  std::string seeds;        ///< empty: each scenario's seed
  unsigned jobs = 0;        ///< 0: all cores
  std::string out = "results";
  std::vector<std::string> sets;  ///< fixed overrides
  std::string sweep;              ///< sweep: KEY=V1,V2,...
};

/// Writes each finished run's metrics JSON at once, so an interrupted batch keeps them.
std::function<void(std::size_t, const RunRecord&)> perRunWriter(const std::string& out, Progress& progress) {
  return [&out, &progress](std::size_t, const RunRecord& r) {
    std::string stem = out + "/runs/" + r.scenario + "/" + r.controller;
    if (!r.sweep_value.empty()) stem += "_" + r.sweep_value;
    writeFileAtomic(stem + "_seed" + std::to_string(r.seed) + ".json", metricsJson(r));
    progress.done(r.scenario + " " + r.controller + (r.sweep_value.empty() ? "" : " " + r.sweep_value) + " seed " +
                  std::to_string(r.seed) + ": " + toString(r.status));
  };
}

std::vector<std::string> controllersFor(const BatchOptions& o, const Scenario& sc) {
  if (o.controllers.empty()) return sc.controllers;
  return splitList(o.controllers);
}

std::vector<std::uint64_t> seedsFor(const BatchOptions& o, const Scenario& sc) {
  if (o.seeds.empty()) return {sc.seed};
  return parseSeeds(o.seeds);
}

/// The manifest of a batch: what it holds, the registry and the paper's numbers (study/paper.hpp).
ManifestBatch manifestOf(const std::string& command, const std::vector<BatchJob>& jobs) {
  ManifestBatch m;
  m.command = command;
  auto addOnce = [](auto& list, const auto& item) {
    if (std::find(list.begin(), list.end(), item) == list.end()) list.push_back(item);
  };
  for (const auto& j : jobs) {
    addOnce(m.scenarios, j.scenario->name);
    addOnce(m.controllers, j.controller);
    addOnce(m.seeds, j.seed);
    if (!j.sweep_value.empty()) addOnce(m.sweep_values, j.sweep_value);
  }
  return m;
}

int runCompare(const BatchOptions& o) {
  std::vector<ConfigOverride> overrides;
  for (const auto& s : o.sets) overrides.push_back(parseOverride(s));
  std::vector<std::unique_ptr<Scenario>> scenarios;
  std::vector<BatchJob> jobs;
  for (const auto& f : o.scenarios) scenarios.push_back(std::make_unique<Scenario>(loadScenario(f, overrides)));
  for (const auto& sc : scenarios) {
    for (const auto& c : controllersFor(o, *sc)) {
      setupFor(*sc, c, 0);  // unknown names fail before any flight
      for (const auto seed : seedsFor(o, *sc)) jobs.push_back({sc.get(), c, seed, ""});
    }
  }
  writeFileAtomic(o.out + "/manifest.json", manifestJson(manifestOf("compare", jobs)));
  Progress progress(jobs.size());
  InterruptGuard guard;
  const std::vector<RunRecord> records =
      finishedOnly(runBatch(jobs, o.jobs, perRunWriter(o.out, progress), &g_interrupted));
  progress.finish();
  writeFileAtomic(o.out + "/compare.csv", tidyCsv(records));
  writeFileAtomic(o.out + "/tables.md", paperTablesMarkdown(records));
  std::cout << paperTablesMarkdown(records);
  std::size_t failed = 0;
  for (const auto& r : records) failed += r.status == RunStatus::kCompleted ? 0 : 1;
  std::cout << records.size() << " runs (" << failed << " not completed); wrote " << o.out << "/compare.csv, "
            << o.out << "/tables.md and " << o.out << "/runs/\n";
  return records.size() < jobs.size() ? reportInterrupted(records.size(), jobs.size()) : 0;
}

int runSweep(const BatchOptions& o) {
  const ConfigOverride sweep = parseOverride(o.sweep);
  const std::vector<std::string> values = splitList(sweep.value);
  if (values.empty()) throw std::invalid_argument("--set " + sweep.key_path + ": no values");
  std::vector<ConfigOverride> fixed;
  for (const auto& s : o.sets) fixed.push_back(parseOverride(s));
  std::vector<std::unique_ptr<Scenario>> scenarios;
  std::vector<BatchJob> jobs;
  for (const auto& v : values) {
    std::vector<ConfigOverride> ov = fixed;
    ov.push_back({sweep.key_path, v});
    scenarios.push_back(std::make_unique<Scenario>(loadScenario(o.scenarios.front(), ov)));
    const Scenario& sc = *scenarios.back();
    for (const auto& c : controllersFor(o, sc)) {
      setupFor(sc, c, 0);
      for (const auto seed : seedsFor(o, sc)) jobs.push_back({&sc, c, seed, v});
    }
  }
  ManifestBatch manifest = manifestOf("sweep", jobs);
  manifest.sweep_key = sweep.key_path;
  writeFileAtomic(o.out + "/manifest.json", manifestJson(manifest));
  Progress progress(jobs.size());
  InterruptGuard guard;
  const std::vector<RunRecord> records =
      finishedOnly(runBatch(jobs, o.jobs, perRunWriter(o.out, progress), &g_interrupted));
  progress.finish();
  const std::string base = o.out + "/sweep_" + scenarios.front()->name;
  writeFileAtomic(base + ".csv", tidyCsv(records, sweep.key_path));
  // Measured compute time per position-controller update: wall-clock, so not deterministic,
  // kept out of the CSV above (which is byte-identical run to run).
  std::string timing = "scenario,controller,seed," + sweep.key_path + ",controller_ms_per_update\n";
  for (const auto& r : records) {
    timing += r.scenario + "," + r.controller + "," + std::to_string(r.seed) + "," + r.sweep_value + "," +
              formatNumber(r.controller_ms_per_update, 4) + "\n";
  }
  writeFileAtomic(base + "_timing.csv", timing);
  const std::string table = sweepTableMarkdown(records, sweep.key_path);
  writeFileAtomic(base + ".md", table);
  std::cout << table << "wrote " << base << ".csv, " << base << "_timing.csv and " << base << ".md\n";
  return records.size() < jobs.size() ? reportInterrupted(records.size(), jobs.size()) : 0;
}

void addBatchOptions(CLI::App* sub, BatchOptions& o) {
  sub->add_option("--controllers", o.controllers,
                  "comma list of " + controllerNameList() + " (default: the scenario's controllers)");
  sub->add_option("--seeds", o.seeds, "seeds: N, A-B or a comma list (default: the scenario's seed)");
  sub->add_option("--jobs", o.jobs, "worker threads (default: all cores)");
  sub->add_option("--out", o.out, "output folder")->capture_default_str();
}

}  // namespace

void setupCompare(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<BatchOptions>();
  CLI::App* sub = app.add_subcommand("compare", "Every controller on every scenario and seed, with the paper's tables");
  sub->add_option("scenarios", opt->scenarios, "scenario YAML files")->required()->check(CLI::ExistingFile);
  addBatchOptions(sub, *opt);
  sub->add_option("--set", opt->sets, "override a scenario key in every scenario: KEY.PATH=VALUE (repeatable)");
  sub->callback([opt, &exit_code]() { exit_code = runCompare(*opt); });
}

void setupSweep(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<BatchOptions>();
  CLI::App* sub = app.add_subcommand("sweep", "A scenario flown for each value of one key (e.g. Table I's neurons)");
  sub->add_option("scenario", opt->scenarios, "scenario YAML file")->required()->expected(1)->check(CLI::ExistingFile);
  sub->add_option("--set", opt->sweep, "KEY.PATH=V1,V2,... the swept key and its values")->required();
  sub->add_option("--fix", opt->sets, "a fixed override KEY.PATH=VALUE (repeatable)");
  addBatchOptions(sub, *opt);
  sub->callback([opt, &exit_code]() { exit_code = runSweep(*opt); });
}

}  // namespace y6sim::cli
