// `y6sim compare SCENARIO...` and `y6sim sweep SCENARIO --set KEY=V1,V2,...`: batches of
// flights over controllers and seeds (and values), with tidy CSV and Markdown tables.
#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <set>
#include <thread>

#include "y6sim/config/config.hpp"
#include "cli/commands.hpp"
#include "y6sim/study/output.hpp"
#include "y6sim/study/batch.hpp"
#include "y6sim/study/paper.hpp"

namespace y6sim::cli {
namespace {

// Set by SIGINT/SIGTERM: the batch starts no new run, finishes the running ones and writes the
// aggregate files of the finished runs. A second signal abandons the running ones at once (the
// finished ones are still written). Lock-free atomics are async-signal-safe.
std::atomic<bool> g_interrupted{false};
std::atomic<bool> g_abandon{false};
extern "C" void onInterrupt(int) {
  if (g_interrupted.exchange(true)) g_abandon.store(true);
}

/// Installs the handler for the lifetime of a batch and restores the previous one after.
class InterruptGuard {
 public:
  InterruptGuard() {
    g_interrupted.store(false);
    g_abandon.store(false);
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

struct BatchOptions {
  std::vector<std::string> scenarios;
  std::string controllers;  ///< comma list; empty: each scenario's own list
  std::string seeds;        ///< empty: each scenario's seed
  unsigned jobs = 0;        ///< 0: all cores
  std::string out = "results";
  std::vector<std::string> sets;  ///< fixed overrides
  std::vector<std::string> includes;  ///< --include FILE: fragments merged into every scenario
  std::string sweep;              ///< sweep: KEY=V1,V2,...
};

/// The metrics JSON of one run, under `out/runs/`.
std::string runJsonPath(const std::string& out, const std::string& scenario, const std::string& controller,
                        const std::string& sweep_value, std::uint64_t seed) {
  std::string file = controller;
  if (!sweep_value.empty()) file += "_" + sweep_value;
  return outputPath(out, {"runs", scenario, file + "_seed" + std::to_string(seed) + ".json"});
}

/// Writes each finished run's metrics JSON at once, so an interrupted batch keeps them.
std::function<void(std::size_t, const RunRecord&)> perRunWriter(const std::string& out, Progress& progress) {
  return [&out, &progress](std::size_t, const RunRecord& r) {
    progress.done(r.scenario + " " + r.controller + (r.sweep_value.empty() ? "" : " " + r.sweep_value) + " seed " +
                  std::to_string(r.seed) + ": " + toString(r.status));
    writeFileAtomic(runJsonPath(out, r.scenario, r.controller, r.sweep_value, r.seed), metricsJson(r));
  };
}

/// Checks every output name of the jobs before any flight: plain components, no run twice.
void checkJobs(const std::string& out, const std::vector<BatchJob>& jobs) {
  if (jobs.size() > kMaxBatchRuns) {
    throw std::invalid_argument("a batch holds at most " + std::to_string(kMaxBatchRuns) + " runs, got " +
                                std::to_string(jobs.size()));
  }
  std::set<std::string> paths;
  for (const auto& j : jobs) {
    if (!paths.insert(runJsonPath(out, j.scenario->name, j.controller, j.sweep_value, j.seed)).second) {
      throw std::invalid_argument("scenario '" + j.scenario->name + "' / " + j.controller +
                                  (j.sweep_value.empty() ? "" : " / " + j.sweep_value) + " / seed " +
                                  std::to_string(j.seed) + " appears twice in the batch (a scenario name given twice?)");
    }
  }
}

/// Refuses a name listed twice ("controllers: pid_pos is listed twice").
void refuseDuplicates(const std::string& what, const std::vector<std::string>& names) {
  std::set<std::string> seen;
  for (const auto& n : names) {
    if (!seen.insert(n).second) throw std::invalid_argument(what + ": '" + n + "' is listed twice");
  }
}

/// Runs the jobs, writes the aggregate files of the finished runs through `write_aggregates`
/// (each failure reported, the others still written), and returns the exit code: 130 when
/// interrupted, 1 when a run failed or a file could not be written, else 0.
int runJobs(const BatchOptions& o, const std::vector<BatchJob>& jobs, OutputLock& lock,
            const std::function<void(const std::vector<RunRecord>&, std::vector<std::string>&)>& write_aggregates) {
  Progress progress(jobs.size());
  InterruptGuard guard;
  BatchReport report;
  const std::vector<RunRecord> records =
      finishedOnly(runBatch(jobs, o.jobs, perRunWriter(o.out, progress), &g_interrupted, &g_abandon, &report));
  progress.finish();
  std::vector<std::string> errors = report.errors;
  write_aggregates(records, errors);
  const unsigned asked = o.jobs == 0 ? std::max(1u, std::thread::hardware_concurrency()) : o.jobs;
  if (report.workers_started < std::min<std::size_t>(asked, jobs.size())) {
    std::cerr << "warning: started " << report.workers_started << " of " << asked << " worker threads\n";
  }
  std::size_t failed = 0;
  for (const auto& r : records) {
    if (r.status != RunStatus::kFailed) continue;
    if (failed++ == 0) std::cerr << "run " << r.scenario << " / " << r.controller << " / seed " << r.seed << " failed: " << r.message << '\n';
  }
  if (failed > 1) std::cerr << failed << " runs failed (see status and message in their JSON files)\n";
  for (const auto& e : errors) std::cerr << "error: " << e << '\n';
  if (records.size() < jobs.size()) {
    std::cerr << "interrupted: " << records.size() << " of " << jobs.size()
              << " runs finished; their files are written\n";
    if (report.abandoned) {
      // Runs still flying on detached threads use this function's callers' scenarios: end here.
      std::cout.flush();
      std::cerr.flush();
      lock.release();
      std::_Exit(130);
    }
    return 130;
  }
  return failed > 0 || !errors.empty() ? 1 : 0;
}

/// Writes a file, or records why it could not be written.
void tryWrite(const std::string& path, const std::string& content, std::vector<std::string>& errors) {
  try {
    writeFileAtomic(path, content);
  } catch (const std::exception& e) {
    errors.push_back(e.what());
  }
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
    addExternal(m, j.scenario->controller_set.get(j.controller));
    addOnce(m.seeds, j.seed);
    if (!j.sweep_value.empty()) addOnce(m.sweep_values, j.sweep_value);
  }
  return m;
}

int runCompare(const BatchOptions& o) {
  OutputLock lock(o.out);
  std::vector<ConfigOverride> overrides;
  for (const auto& s : o.sets) overrides.push_back(parseOverride(s));
  std::vector<std::unique_ptr<Scenario>> scenarios;
  std::vector<BatchJob> jobs;
  std::vector<std::string> names;
  for (const auto& f : o.scenarios) {
    scenarios.push_back(std::make_unique<Scenario>(loadScenario(f, overrides, o.includes)));
    names.push_back(scenarios.back()->name);
  }
  refuseDuplicates("scenarios: scenario name", names);
  for (const auto& sc : scenarios) {
    const std::vector<std::string> controllers = controllersFor(o, *sc);
    refuseDuplicates("--controllers", controllers);
    for (const auto& c : controllers) {
      setupFor(*sc, c, 0);  // unknown names fail before any flight
      for (const auto seed : seedsFor(o, *sc)) jobs.push_back({sc.get(), c, seed, ""});
    }
  }
  checkJobs(o.out, jobs);
  writeFileAtomic(outputPath(o.out, {"manifest.json"}), manifestJson(manifestOf("compare", jobs)));
  return runJobs(o, jobs, lock, [&o](const std::vector<RunRecord>& records, std::vector<std::string>& errors) {
    tryWrite(outputPath(o.out, {"compare.csv"}), tidyCsv(records), errors);
    tryWrite(outputPath(o.out, {"tables.md"}), paperTablesMarkdown(records), errors);
    std::cout << paperTablesMarkdown(records);
    std::size_t not_completed = 0;
    for (const auto& r : records) not_completed += r.status == RunStatus::kCompleted ? 0 : 1;
    std::cout << records.size() << " runs (" << not_completed << " not completed); wrote " << o.out
              << "/compare.csv, " << o.out << "/tables.md and " << o.out << "/runs/\n";
  });
}

int runSweep(const BatchOptions& o) {
  OutputLock lock(o.out);
  const ConfigOverride sweep = parseOverride(o.sweep);
  const std::vector<std::string> values = splitList(sweep.value);
  if (values.empty()) throw std::invalid_argument("--set " + sweep.key_path + ": no values");
  refuseDuplicates("--set " + sweep.key_path + ": value", values);
  for (const auto& v : values) {
    if (const std::string problem = fileNameComponentProblem(v); !problem.empty()) {
      throw std::invalid_argument("--set " + sweep.key_path + ": value '" + v + "' " + problem);
    }
  }
  std::vector<ConfigOverride> fixed;
  for (const auto& s : o.sets) fixed.push_back(parseOverride(s));
  std::vector<std::unique_ptr<Scenario>> scenarios;
  std::vector<BatchJob> jobs;
  for (const auto& v : values) {
    std::vector<ConfigOverride> ov = fixed;
    ov.push_back({sweep.key_path, v});
    scenarios.push_back(std::make_unique<Scenario>(loadScenario(o.scenarios.front(), ov, o.includes)));
    const Scenario& sc = *scenarios.back();
    const std::vector<std::string> controllers = controllersFor(o, sc);
    refuseDuplicates("--controllers", controllers);
    for (const auto& c : controllers) {
      setupFor(sc, c, 0);
      for (const auto seed : seedsFor(o, sc)) jobs.push_back({&sc, c, seed, v});
    }
  }
  checkJobs(o.out, jobs);
  ManifestBatch manifest = manifestOf("sweep", jobs);
  manifest.sweep_key = sweep.key_path;
  writeFileAtomic(outputPath(o.out, {"manifest.json"}), manifestJson(manifest));
  const std::string base = outputPath(o.out, {"sweep_" + scenarios.front()->name});
  return runJobs(o, jobs, lock, [&](const std::vector<RunRecord>& records, std::vector<std::string>& errors) {
    tryWrite(base + ".csv", tidyCsv(records, sweep.key_path), errors);
    // Measured compute time per position-controller update: wall-clock, so not deterministic,
    // kept out of the CSV above (which is byte-identical run to run).
    std::string timing = "scenario,controller,seed," + csvField(sweep.key_path) + ",controller_ms_per_update\n";
    for (const auto& r : records) {
      timing += csvField(r.scenario) + "," + csvField(r.controller) + "," + std::to_string(r.seed) + "," +
                csvField(r.sweep_value) + "," + formatNumber(r.controller_ms_per_update, 4) + "\n";
    }
    tryWrite(base + "_timing.csv", timing, errors);
    const std::string table = sweepTableMarkdown(records, sweep.key_path);
    tryWrite(base + ".md", table, errors);
    std::cout << table << "wrote " << base << ".csv, " << base << "_timing.csv and " << base << ".md\n";
  });
}

void addBatchOptions(CLI::App* sub, BatchOptions& o) {
  sub->add_option("--controllers", o.controllers,
                  "comma list of " + controllerNameList() + " (default: the scenario's controllers)");
  sub->add_option("--seeds", o.seeds, "seeds: N, A-B or a comma list (default: the scenario's seed)");
  sub->add_option("--jobs", o.jobs, "worker threads (default: all cores)");
  sub->add_option("--out", o.out, "output folder")->capture_default_str();
  sub->add_option("--include", o.includes,
                  "a YAML fragment merged into every scenario (e.g. an external controller's block; repeatable)")
      ->check(CLI::ExistingFile);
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
