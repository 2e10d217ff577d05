// `y6sim compare SCENARIO...` and `y6sim sweep SCENARIO --set KEY=V1,V2,...`: batches of
// flights over controllers and seeds (and values), with tidy CSV and Markdown tables.
#include <algorithm>
#include <sys/resource.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <thread>

#include "y6sim/model/version.hpp"
#include "y6sim/config/config.hpp"
#include "y6sim/control/external.hpp"
#include "y6sim/model/number_format.hpp"
#include "cli/batch_outputs.hpp"
#include "cli/commands.hpp"
#include "y6sim/study/output.hpp"
#include "y6sim/study/batch.hpp"
#include "y6sim/study/design.hpp"
#include "y6sim/study/paper.hpp"
#include "y6sim/study/run_file.hpp"
#include "y6sim/scenario/scenario.hpp"
#include "study/json_file.hpp"

#include <nlohmann/json.hpp>

namespace y6sim::cli {
namespace {

// Set by SIGINT/SIGTERM/SIGHUP (a closed terminal or ssh session): the batch starts no new run, finishes the running ones and writes the
// aggregate files of the finished runs. A second signal abandons the running ones at once (the
// finished ones are still written). Lock-free atomics are async-signal-safe.
std::atomic<bool> g_interrupted{false};
std::atomic<bool> g_abandon{false};
extern "C" void onInterrupt(int) {
  if (g_interrupted.exchange(true)) {
    g_abandon.store(true);
    endControllerProcesses();  // a flight waiting on a hung controller ends at once
  }
}

/// Installs the handler for the lifetime of a batch and restores the previous one after.
class InterruptGuard {
 public:
  InterruptGuard() {
    g_interrupted.store(false);
    g_abandon.store(false);
    old_int_ = std::signal(SIGINT, onInterrupt);
    old_term_ = std::signal(SIGTERM, onInterrupt);
    old_hup_ = std::signal(SIGHUP, onInterrupt);
  }
  ~InterruptGuard() {
    std::signal(SIGINT, old_int_);
    std::signal(SIGTERM, old_term_);
    std::signal(SIGHUP, old_hup_);
  }
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;

 private:
  void (*old_int_)(int) = SIG_DFL;
  void (*old_term_)(int) = SIG_DFL;
  void (*old_hup_)(int) = SIG_DFL;
};

struct BatchOptions {
  std::vector<std::string> scenarios;
  std::string controllers;  ///< comma list; empty: each scenario's own list
  std::string seeds;        ///< empty: each scenario's seed
  unsigned jobs = 0;        ///< 0: all cores
  std::string out = "y6sim-out";  ///< never ./results: the main job passes --out itself
  std::vector<std::string> sets;    ///< fixed overrides
  std::vector<std::string> includes;  ///< --include FILE: fragments merged into every scenario
  std::vector<std::string> sweeps;  ///< sweep: KEY=V1,V2,... (repeatable: a full grid)
  std::string lhs;                  ///< sweep: points of a Latin hypercube ("": a grid)
  std::vector<std::string> ranges;  ///< sweep --lhs: KEY=LO:HI
  std::string design_seed = "1";    ///< sweep --lhs: seed of the design (decimal, as --seed)
  std::string shard;                ///< K/N ("" : from Slurm's variables, else the whole batch)
  bool resume = false;              ///< skip runs whose JSON is there, complete and of the same config
  bool list_runs = false;           ///< print the batch's runs and stop
  bool segments = false;            ///< summary tables per trajectory segment too
  bool mcap = false;                ///< --mcap: each run's flight as MCAP beside its JSON (docs/replay.md)
  std::string mcap_seeds;           ///< --mcap-seeds: only these seeds' runs ("": every run)
  bool mcap_zstd = false;           ///< --mcap-zstd: their chunks zstd-compressed
  // `y6sim rerun` (rerun.cpp): the scenarios are the folder's snapshots, loaded with these
  // (one per scenario file), and the manifest keeps the original batch's description.
  std::vector<ScenarioSnapshot> snapshots;
  std::string reproduce_json;       ///< the original's `reproduce` object ("" : describe this batch)
  std::string original_invocation;  ///< the original's `invocation` object
};

/// The metrics JSON of one run, under `out/runs/`.
std::string runJsonPath(const std::string& out, const std::string& scenario, const std::string& controller,
                        const std::string& sweep_value, std::uint64_t seed) {
  std::string file = controller;
  if (!sweep_value.empty()) file += "_" + sweep_value;
  return outputPath(out, {"runs", scenario, file + "_seed" + std::to_string(seed) + ".json"});
}

/// Writes each finished run's metrics JSON at once, so an interrupted batch keeps them.
std::function<void(std::size_t, const RunRecord&)> perRunWriter(const std::string& out, const BatchIdentity& batch,
                                                                Progress& progress) {
  return [&out, &batch, &progress](std::size_t, const RunRecord& r) {
    progress.done(r.scenario + " " + r.controller + (r.sweep_value.empty() ? "" : " " + r.sweep_value) + " seed " +
                  std::to_string(r.seed) + ": " + toString(r.status));
    writeFileAtomic(runJsonPath(out, r.scenario, r.controller, r.sweep_value, r.seed), metricsJson(r, &batch));
  };
}

/// Checks every output name of the jobs before any flight: plain components, no run twice.
void checkJobs(const std::string& out, const std::vector<BatchJob>& jobs) {
  if (jobs.size() > kMaxBatchRuns) {
    throw std::invalid_argument("a batch holds at most " + std::to_string(kMaxBatchRuns) + " runs, got " +
                                std::to_string(jobs.size()));
  }
  // The batch keeps every run's metrics per segment (whole flight included) for its tables, and
  // compare.csv holds a row per segment and metric: bounded so that it fits in memory.
  std::size_t segment_rows = 0;
  for (const auto& j : jobs) segment_rows += j.scenario->setup.trajectory->segments().size() + 1;
  if (segment_rows > kMaxBatchSegmentRuns) {
    throw std::invalid_argument("a batch holds at most " + std::to_string(kMaxBatchSegmentRuns) +
                                " run segments (runs x trajectory segments, the whole flight included), got " +
                                std::to_string(segment_rows));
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

/// The part of a batch this process flies: its shard, less the runs `--resume` finds done.
struct BatchPlan {
  BatchIdentity identity;
  std::vector<BatchJob> to_run;
  std::vector<RunRecord> resumed;  ///< read back from their JSON files
  std::size_t in_shard = 0;
  Shard shard;
};

/// `--resume` into a folder of another batch would mix two batches: refused, with both hashes and
/// what differs. A run file of another version is not refused (planBatch flies it again).
void refuseOtherBatch(const std::string& out, const BatchIdentity& id) {
  for (const auto& path : runFilesUnder(out)) {
    RunFile f;
    try {
      f = readRunFile(path);
    } catch (const std::exception&) {
      continue;  // incomplete: flown again
    }
    if (!f.has_batch || f.version != Y6SIM_VERSION || f.batch.hash == id.hash) continue;
    std::string what;
    const auto differ = [&what](const std::string& name, const std::vector<std::string>& a, const std::vector<std::string>& b) {
      if (a == b) return;
      const auto text = [](const std::vector<std::string>& v) {
        std::string s;
        for (const auto& x : v) s += (s.empty() ? "" : ",") + x;
        return s;
      };
      what += (what.empty() ? "" : "; ") + name + " " + text(a) + " there, " + text(b) + " here";
    };
    if (f.batch.command != id.command) what = "command " + f.batch.command + " there, " + id.command + " here";
    differ("scenarios", f.batch.scenarios, id.scenarios);
    differ("controllers", f.batch.controllers, id.controllers);
    differ("sweep keys", f.batch.sweep_keys, id.sweep_keys);
    if (f.batch.runs != id.runs) {
      what += (what.empty() ? "" : "; ") + std::to_string(f.batch.runs) + " runs there, " + std::to_string(id.runs) + " here";
    }
    if (what.empty()) what = "the same scenarios, controllers and run count, so a scenario's content, a --set, an --include or the seeds";
    throw std::invalid_argument("--resume: " + out + " holds another batch (" + path + ": batch " + f.batch.hash +
                                "; this batch: " + id.hash + "): " + what + "; use another --out");
  }
}

/// Numbers the jobs in canonical order and picks this process's share (see BatchPlan).
BatchPlan planBatch(const BatchOptions& o, const std::string& command, std::vector<BatchJob>& all,
                    const std::vector<std::string>& sweep_keys) {
  BatchPlan plan;
  std::vector<std::string> hashes;
  for (std::size_t i = 0; i < all.size(); ++i) {
    all[i].index = i;
    hashes.push_back(configHash(all[i].scenario->canonical_config, all[i].controller, all[i].seed));
  }
  BatchIdentity& id = plan.identity;
  id.command = command;
  id.sweep_keys = sweep_keys;
  id.runs = all.size();
  id.hash = batchHash(command, sweep_keys, hashes);
  id.version = Y6SIM_VERSION;
  for (const auto& j : all) {
    if (std::find(id.scenarios.begin(), id.scenarios.end(), j.scenario->name) == id.scenarios.end()) {
      id.scenarios.push_back(j.scenario->name);
    }
    if (std::find(id.controllers.begin(), id.controllers.end(), j.controller) == id.controllers.end()) {
      id.controllers.push_back(j.controller);
    }
  }
  if (command == "sweep" && !all.empty()) id.sweep_scenario = all.front().scenario->name;
  plan.shard = o.shard.empty() ? shardFromSlurm([](const char* n) { return std::getenv(n); }) : parseShard(o.shard);
  const Shard& shard = plan.shard;
  if (o.resume) refuseOtherBatch(o.out, id);
  std::size_t other_version = 0;
  // Run files of another build (or whose external controller's files changed since): flown again.
  std::map<std::string, std::size_t> other_builds;  // the other build -> its run files
  std::size_t other_external = 0;
  for (std::size_t i = 0; i < all.size(); ++i) {
    const BatchJob& j = all[i];
    if (!shard.holds(i)) continue;
    ++plan.in_shard;
    if (o.resume) {
      const std::string path = runJsonPath(o.out, j.scenario->name, j.controller, j.sweep_value, j.seed);
      std::error_code ec;
      if (std::filesystem::is_regular_file(path, ec)) {
        try {
          RunFile f = readRunFile(path);
          other_version += f.version != Y6SIM_VERSION;
          const bool this_build = f.build == buildId();
          if (f.version == Y6SIM_VERSION && !this_build) ++other_builds[f.build.empty() ? "(none recorded)" : f.build];
          const ControllerDefinition* d = j.scenario->controller_set.find(j.controller);
          const bool same_external = !d || d->external.empty() || d->external_hash == f.record.controller_external_hash;
          if (f.version == Y6SIM_VERSION && this_build && !same_external) ++other_external;
          // The file must be this run's in every field that names it (a tampered file that says
          // seed 1 at seed 2's place is flown again, not counted as seed 2).
          const bool names_this_run = f.record.scenario == j.scenario->name && f.record.controller == j.controller &&
                                      f.record.seed == j.seed && f.record.sweep_value == j.sweep_value &&
                                      f.record.point_values == j.point_values;
          if (f.record.config_hash == hashes[i] && f.version == Y6SIM_VERSION && this_build && same_external &&
              f.has_batch && f.batch.hash == id.hash && f.record.run_index == i && names_this_run) {
            f.record.controller_ms_per_update = std::nan("");  // not measured in this process
            plan.resumed.push_back(std::move(f.record));
            continue;
          }
        } catch (const std::exception&) {
          // Incomplete or foreign: flown again (and overwritten).
        }
      }
    }
    plan.to_run.push_back(j);
  }
  if (other_version > 0) {
    std::cerr << "resume: " << other_version << " run files were written by another y6sim version than "
              << Y6SIM_VERSION << ": flown again\n";
  }
  for (const auto& [build, n] : other_builds) {
    std::cerr << "resume: re-flying " << n << " run" << (n == 1 ? "" : "s") << " written by build " << build
              << " (this build " << buildId() << ")\n";
  }
  if (other_external > 0) {
    std::cerr << "resume: re-flying " << other_external << " run" << (other_external == 1 ? "" : "s")
              << " whose external controller's files changed since (controller_info's external_hash)\n";
  }
  return plan;
}

/// The simulated duration of a job (s).
double simulatedSeconds(const BatchJob& j) {
  const SimulationSetup& s = j.scenario->setup;
  return s.duration_s >= 0.0 ? s.duration_s : s.trajectory->duration_s();
}

/// `--list-runs`: one line per run of the batch (of its shard with --shard or Slurm's
/// variables), tab-separated: index, shard-free run id fields (scenario, point or '-',
/// controller, seed) and the run's JSON path; then on stderr the shard's simulated time and an
/// estimate of its compute time (the first run flown for up to 2 s of simulated time and timed)
/// and of its memory (the peak resident size of this process after that flight, plus 4 kB per
/// run segment the batch keeps for its tables) -- what scripts/slurm/submit.sh puts in --time
/// and --mem.
int listRuns(const BatchOptions& o, const std::vector<BatchJob>& all) {
  const Shard shard = o.shard.empty() ? shardFromSlurm([](const char* n) { return std::getenv(n); }) : parseShard(o.shard);
  double simulated = 0.0;
  std::size_t count = 0, segment_rows = 0;
  const BatchJob* first = nullptr;
  for (const auto& j : all) {
    if (!shard.holds(j.index)) continue;
    std::cout << j.index << '\t' << j.scenario->name << '\t' << (j.sweep_value.empty() ? "-" : j.sweep_value) << '\t'
              << j.controller << '\t' << j.seed << '\t'
              << runJsonPath(o.out, j.scenario->name, j.controller, j.sweep_value, j.seed) << '\n';
    simulated += simulatedSeconds(j);
    segment_rows += j.scenario->setup.trajectory->segments().size() + 1;
    ++count;
    if (!first) first = &j;
  }
  if (!first) return 0;
  double factor = std::nan("");
  try {
    const Scenario drawn = scenarioForSeed(*first->scenario, first->seed);
    SimulationSetup setup = setupFor(drawn, first->controller, first->seed);
    setup.rates.log_hz = 0.0;
    setup.duration_s = std::min(2.0, simulatedSeconds(*first));
    const auto t0 = std::chrono::steady_clock::now();
    runSimulation(setup);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (wall > 0.0) factor = setup.duration_s / wall;
  } catch (const std::exception&) {
    // no estimate: the line below says so
  }
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  const double memory_mb = static_cast<double>(usage.ru_maxrss) / 1024.0 + 4.0 * static_cast<double>(segment_rows) / 1024.0;
  std::cout.flush();
  std::cerr << "estimate: " << count << " runs, " << formatNumber(simulated, 6) << " s simulated";
  if (std::isfinite(factor)) {
    std::cerr << "; at " << formatNumber(factor, 3) << " x real time (run " << first->index
              << " flown for up to 2 s and timed on this machine) about " << formatNumber(simulated / factor, 3)
              << " s of one core";
  } else {
    std::cerr << "; no real-time factor (the probe flight failed)";
  }
  std::cerr << "; memory about " << formatNumber(std::ceil(memory_mb), 6) << " MB\n";
  return 0;
}

/// Runs the plan's jobs, writes the aggregate files of the finished runs (with the resumed ones,
/// in canonical order) through `write_aggregates` (each failure reported, the others still
/// written), and returns the exit code: 130 when interrupted, 1 when a run failed or a file
/// could not be written, else 0.
int runJobs(const BatchOptions& o, const BatchPlan& plan, OutputLock& lock,
            const std::function<void(const std::vector<RunRecord>&, std::vector<std::string>&)>& write_aggregates) {
  std::vector<BatchJob> jobs = plan.to_run;
  std::vector<std::uint64_t> mcap_seeds;
  try {
    if (!o.mcap_seeds.empty()) mcap_seeds = parseSeeds(o.mcap_seeds);
  } catch (const std::invalid_argument& e) {  // named as typed, not as --seeds
    throw std::invalid_argument("--mcap-seeds" + std::string(e.what()).substr(std::string("seeds").size()));
  }
  for (auto& j : jobs) {
    const bool seed_wanted = mcap_seeds.empty() || std::find(mcap_seeds.begin(), mcap_seeds.end(), j.seed) != mcap_seeds.end();
    if (o.mcap && seed_wanted) {
      std::string path = runJsonPath(o.out, j.scenario->name, j.controller, j.sweep_value, j.seed);
      j.mcap_path = path.substr(0, path.size() - 5) + ".mcap";  // beside the run's JSON
      j.mcap_zstd = o.mcap_zstd;
    }
  }
  for (const auto& j : jobs) makeFolder(outputPath(o.out, {"runs", j.scenario->name}));
  if (!plan.resumed.empty()) {
    std::cerr << "resume: " << plan.resumed.size() << " of " << plan.in_shard << " runs already done\n";
  }
  Progress progress(jobs.size());
  InterruptGuard guard;
  BatchReport report;
  std::vector<RunRecord> records = finishedOnly(
      runBatch(jobs, o.jobs, perRunWriter(o.out, plan.identity, progress), &g_interrupted, &g_abandon, &report));
  progress.finish();
  const std::size_t flown = records.size();
  records.insert(records.end(), plan.resumed.begin(), plan.resumed.end());
  std::stable_sort(records.begin(), records.end(),
                   [](const RunRecord& a, const RunRecord& b) { return a.run_index < b.run_index; });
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
  if (flown < jobs.size()) {
    std::cerr << "interrupted: " << flown << " of " << jobs.size()
              << " runs finished; their files are written\n";
    if (report.abandoned) {
      // Runs still flying on detached threads use this function's callers' scenarios: end here.
      std::cout.flush();
      std::cerr.flush();
      lock.release();
      endControllerProcesses();  // the abandoned flights' processes, and whatever they forked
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

}  // namespace

ManifestBatch manifestOf(const std::string& command, const std::vector<RunRecord>& records,
                         const std::vector<std::string>& sweep_keys) {
  ManifestBatch m;
  m.command = command;
  auto addOnce = [](auto& list, const auto& item) {
    if (std::find(list.begin(), list.end(), item) == list.end()) list.push_back(item);
  };
  for (const auto& r : records) {
    addOnce(m.scenarios, r.scenario);
    addOnce(m.controllers, r.controller);
    addOnce(m.seeds, r.seed);
    addExternal(m, r);
    if (!r.sweep_value.empty()) addOnce(m.sweep_values, sweep_keys.size() == 1 ? r.point_values.front() : r.sweep_value);
  }
  if (!sweep_keys.empty()) {
    std::string k;
    for (std::size_t i = 0; i < sweep_keys.size(); ++i) k += (i ? "," : "") + sweep_keys[i];
    m.sweep_key = k;
  }
  return m;
}

void writeCompareAggregates(const std::string& out_dir, const std::vector<RunRecord>& records, bool segments,
                            std::vector<std::string>& errors, const std::string& shown) {
  const std::string& out = out_dir;
  const std::string& named = shown.empty() ? out_dir : shown;
  const std::string tables =
      paperTablesMarkdown(records) + summaryTablesMarkdown(records, segments) + pairedComparisonsMarkdown(records);
  tryWrite(outputPath(out, {"compare.csv"}), tidyCsv(records), errors);
  tryWrite(outputPath(out, {"tables.md"}), tables, errors);
  tryWrite(outputPath(out, {"summary.csv"}), summaryCsv(records), errors);
  tryWrite(outputPath(out, {"pairs.csv"}), pairsCsv(records), errors);
  std::cout << printableText(tables, true);  // names read back from run files (merge) reach the terminal
  std::size_t not_completed = 0;
  for (const auto& r : records) not_completed += r.status == RunStatus::kCompleted ? 0 : 1;
  std::cout << records.size() << " runs (" << not_completed << " not completed); ";
  if (errors.empty()) {
    std::cout << "wrote " << named << "/compare.csv, " << named << "/tables.md, " << named << "/summary.csv, " << named
              << "/pairs.csv and " << named << "/runs/\n";
  } else {
    std::cout << "not every file could be written (the errors follow)\n";
  }
}

std::string sweepTimingRowKey(const RunRecord& r) {
  std::string line = csvField(r.scenario) + "," + csvField(r.controller) + "," + std::to_string(r.seed) + ",";
  for (const auto& v : r.point_values) line += csvField(v) + ",";
  return line;
}

void writeSweepAggregates(const std::string& out, const std::string& scenario, const std::vector<std::string>& keys,
                          const std::vector<RunRecord>& records, bool segments, std::vector<std::string>& errors,
                          const std::string& shown) {
  const std::string base = outputPath(out, {"sweep_" + scenario});
  const std::string named = outputPath(shown.empty() ? out : shown, {"sweep_" + scenario});
  tryWrite(base + ".csv", tidyCsv(records, keys), errors);
  // Measured compute time per position-controller update: wall-clock, so not deterministic,
  // kept out of the CSV above (which is byte-identical run to run).
  std::string timing = "scenario,controller,seed,";
  for (const auto& k : keys) timing += csvField(k) + ",";
  timing += "controller_ms_per_update\n";
  for (const auto& r : records) timing += sweepTimingRowKey(r) + formatNumber(r.controller_ms_per_update, 4) + "\n";
  tryWrite(base + "_timing.csv", timing, errors);
  const std::string table = sweepTableMarkdown(records, keys) + "\n" + summaryTablesMarkdown(records, segments);
  tryWrite(base + ".md", table, errors);
  std::cout << printableText(table, true);
  if (errors.empty()) {
    std::cout << "wrote " << named << ".csv, " << named << "_timing.csv and " << named << ".md\n";
  } else {
    std::cout << "not every file could be written (the errors follow)\n";
  }
}

namespace {

/// The `reproduce` object of the manifest: what defines the batch, from which `y6sim rerun`
/// flies it again (not --out, --jobs, --shard or --resume, which do not change a run).
std::string reproduceJson(const std::string& command, const BatchOptions& o, const std::vector<std::string>& names,
                          const std::vector<ScenarioSnapshot>& snapshots) {
  if (!o.reproduce_json.empty()) return o.reproduce_json;
  nlohmann::json j;
  j["command"] = command;
  nlohmann::json list = nlohmann::json::array();
  for (std::size_t i = 0; i < names.size(); ++i) {
    nlohmann::json s;
    s["name"] = names[i];
    s["file"] = o.scenarios[i];
    s["resolved"] = "scenarios/" + names[i] + ".yaml";
    s["faithful"] = snapshots[i].faithful;
    for (const auto& [k, v] : snapshots[i].origins) s["origins"][k] = v;
    for (const auto& [k, v] : snapshots[i].beneath) s["beneath"][k] = v;
    for (const auto& [k, v] : snapshots[i].distributions) s["distributions"][k] = v;
    list.push_back(s);
  }
  j["scenarios"] = list;
  j["sets"] = o.sets;
  j["includes"] = o.includes;
  j["controllers"] = o.controllers;
  j["seeds"] = o.seeds;
  j["sweeps"] = o.sweeps;
  j["lhs"] = o.lhs;
  j["ranges"] = o.ranges;
  j["design_seed"] = o.design_seed;
  j["segments"] = o.segments;
  return j.dump();
}

}  // namespace

ScenarioSnapshot snapshotOfReproduce(const nlohmann::ordered_json& entry) {
  ScenarioSnapshot snap;
  for (const char* key : {"origins", "beneath", "distributions"}) {
    if (!entry.contains(key)) continue;
    auto& list = std::string(key) == "origins" ? snap.origins : std::string(key) == "beneath" ? snap.beneath : snap.distributions;
    for (const auto& [k, v] : entry.at(key).items()) list.push_back({k, v.get<std::string>()});
  }
  return snap;
}

void writeSnapshots(const std::string& out, const std::vector<std::string>& names,
                    const std::vector<ScenarioSnapshot>& snapshots) {
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (!snapshots[i].faithful) {
      std::cerr << "warning: the resolved scenario " << out << "/scenarios/" << names[i]
                << ".yaml does not read back to the same tree (a value the YAML emitter cannot write as read): "
                   "y6sim rerun will refuse this folder\n";
    }
    writeFileAtomic(outputPath(out, {"scenarios", names[i] + ".yaml"}), snapshots[i].yaml);
    if (!snapshots[i].nominal_yaml.empty()) {
      writeFileAtomic(outputPath(out, {"scenarios", "nominal", names[i] + ".yaml"}), snapshots[i].nominal_yaml);
    }
  }
}

namespace {

/// The manifest of a compare or sweep, with its invocation and reproduce objects.
ManifestBatch studyManifest(const std::string& command, const BatchOptions& o, const BatchPlan& plan,
                            const std::vector<RunRecord>& planned, const std::vector<std::string>& sweep_keys,
                            const std::vector<std::string>& names, const std::vector<ScenarioSnapshot>& snapshots) {
  ManifestBatch m = manifestOf(command, planned, sweep_keys);
  const std::string shard = plan.shard.n > 0 ? std::to_string(plan.shard.k) + "/" + std::to_string(plan.shard.n) : "";
  if (o.reproduce_json.empty()) {
    m.invocation_json = invocationJson(shard);
  } else {
    m.invocation_json = o.original_invocation;
    m.rerun_json = invocationJson(shard);
  }
  m.reproduce_json = reproduceJson(command, o, names, snapshots);
  return m;
}

/// Placeholders of the runs of this process's shard, in order: what its manifest lists.
std::vector<RunRecord> plannedRecords(const BatchPlan& plan, const std::vector<BatchJob>& jobs) {
  std::vector<RunRecord> out;
  for (const auto& j : jobs) {
    if (!plan.shard.holds(j.index)) continue;
    RunRecord r;
    r.scenario = j.scenario->name;
    r.controller = j.controller;
    if (const ControllerDefinition* d = j.scenario->controller_set.find(j.controller)) describeController(r, *d);
    r.seed = j.seed;
    r.sweep_value = j.sweep_value;
    r.point_values = j.point_values;
    out.push_back(r);
  }
  return out;
}

/// A batch's manifest records its command line and options as JSON, whose strings are UTF-8: an
/// argument that is not is refused before anything is read, naming its option.
void refuseNonUtf8(const BatchOptions& o, const std::string& fixed_option) {
  const auto check = [](const std::string& option, const std::string& text) {
    if (isValidUtf8(text)) return;
    const std::size_t eq = text.find('=');
    throw std::invalid_argument(option + (eq == std::string::npos ? "" : " " + text.substr(0, eq)) +
                                ": expected UTF-8 text (the batch's manifest.json records it)");
  };
  for (const auto& s : o.scenarios) check("scenario", s);
  for (const auto& s : o.sets) check(fixed_option, s);
  for (const auto& s : o.sweeps) check("--set", s);
  for (const auto& s : o.ranges) check("--range", s);
  for (const auto& s : o.includes) check("--include", s);
  for (const auto& [option, text] : {std::pair<const char*, const std::string&>{"--controllers", o.controllers},
                                     {"--seeds", o.seeds}, {"--out", o.out}, {"--shard", o.shard},
                                     {"--mcap-seeds", o.mcap_seeds}, {"--lhs", o.lhs}, {"--design-seed", o.design_seed}}) {
    check(option, text);
  }
}

int runCompare(const BatchOptions& o) {
  refuseNonUtf8(o, "--set");
  std::vector<ConfigOverride> overrides;
  for (const auto& s : o.sets) overrides.push_back(parseOverride(s));
  std::vector<std::unique_ptr<Scenario>> scenarios;
  std::vector<BatchJob> jobs;
  std::vector<std::string> names;
  std::vector<ScenarioSnapshot> snapshots;
  for (std::size_t i = 0; i < o.scenarios.size(); ++i) {
    scenarios.push_back(std::make_unique<Scenario>(o.snapshots.empty() ? loadScenario(o.scenarios[i], overrides, o.includes)
                                                                        : loadSnapshot(o.scenarios[i], o.snapshots[i])));
    names.push_back(scenarios.back()->name);
    snapshots.push_back(snapshotOf(*scenarios.back()));
  }
  refuseDuplicates("scenarios: scenario name", names);
  for (const auto& sc : scenarios) {
    const std::vector<std::string> controllers = controllersFor(o, *sc);
    refuseDuplicates("--controllers", controllers);
    for (const auto& c : controllers) {
      setupFor(*sc, c, 0);  // unknown names fail before any flight
      for (const auto seed : seedsFor(o, *sc)) jobs.push_back({sc.get(), c, seed, "", {}});
    }
  }
  checkJobs(o.out, jobs);
  for (std::size_t i = 0; i < jobs.size(); ++i) jobs[i].index = i;
  if (o.list_runs) return listRuns(o, jobs);
  const BatchPlan plan = planBatch(o, "compare", jobs, {});
  OutputLock lock(o.out);
  writeSnapshots(o.out, names, snapshots);
  writeFileAtomic(outputPath(o.out, {"manifest.json"}),
                  manifestJson(studyManifest("compare", o, plan, plannedRecords(plan, jobs), {}, names, snapshots)));
  return runJobs(o, plan, lock, [&o](const std::vector<RunRecord>& records, std::vector<std::string>& errors) {
    writeCompareAggregates(o.out, records, o.segments, errors);
  });
}

/// The sweep's design: a grid of the --set axes, or a Latin hypercube of the --range ones.
Design sweepDesign(const BatchOptions& o) {
  if (!o.lhs.empty()) {
    if (!o.sweeps.empty()) throw std::invalid_argument("sweep: --lhs takes --range KEY=LO:HI, not --set KEY=V1,V2,...");
    const std::string& n = o.lhs;
    if (n.find_first_not_of("0123456789") != std::string::npos || n[0] == '0' || n.size() > 6 ||
        std::stoul(n) > kMaxSweepPoints) {
      throw std::invalid_argument("--lhs: expected a number of points from 1 to " + std::to_string(kMaxSweepPoints) +
                                  " in decimal, got '" + n + "'");
    }
    std::uint64_t design_seed = 0;
    try {
      design_seed = parseSeed(o.design_seed);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("--design-seed" + std::string(e.what()).substr(std::string("seed").size()));
    }
    std::vector<DesignRange> ranges;
    for (const auto& r : o.ranges) ranges.push_back(parseRange(r));
    return latinHypercube(ranges, std::stoul(n), design_seed);
  }
  if (!o.ranges.empty()) throw std::invalid_argument("sweep: --range needs --lhs N");
  if (o.sweeps.empty()) throw std::invalid_argument("sweep: give --set KEY=V1,V2,... (repeatable) or --lhs N --range KEY=LO:HI");
  std::vector<std::pair<std::string, std::vector<std::string>>> axes;
  for (const auto& text : o.sweeps) {
    const ConfigOverride sweep = parseOverride(text);
    std::vector<std::string> values;
    try {
      values = splitTopLevel(sweep.value);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("--set " + sweep.key_path + ": " + e.what());
    }
    axes.push_back({sweep.key_path, values});
  }
  return gridDesign(axes, kMaxSweepPoints);
}

/// The batch's size refused before any point is loaded (a point is a whole scenario read): the
/// runs and run segments of the base scenario times the points. A swept key that changes the
/// controllers, the seed or the trajectory may change a point's count: such a count is then
/// taken as one controller, seed or segment (a lower bound); checkJobs checks the exact count.
void refuseOversizedDesign(const BatchOptions& o, const Design& design, const Scenario& base) {
  const auto swept = [&design](const std::string& top) {
    for (const auto& k : design.keys) {
      if (k == top || k.rfind(top + ".", 0) == 0 || k.rfind(top + "[", 0) == 0) return true;
    }
    return false;
  };
  const std::size_t points = design.points.size();
  const std::size_t controllers = swept("controllers") && o.controllers.empty() ? 1 : controllersFor(o, base).size();
  const std::size_t seeds = swept("seed") && o.seeds.empty() ? 1 : seedsFor(o, base).size();
  const std::size_t segments = swept("trajectory") ? 1 : base.setup.trajectory->segments().size() + 1;
  const double runs = static_cast<double>(points) * static_cast<double>(controllers) * static_cast<double>(seeds);
  if (runs > static_cast<double>(kMaxBatchRuns)) {
    throw std::invalid_argument("a batch holds at most " + std::to_string(kMaxBatchRuns) + " runs, got " +
                                std::to_string(points) + " points x " + std::to_string(controllers) + " controllers x " +
                                std::to_string(seeds) + " seeds");
  }
  if (runs * static_cast<double>(segments) > static_cast<double>(kMaxBatchSegmentRuns)) {
    throw std::invalid_argument("a batch holds at most " + std::to_string(kMaxBatchSegmentRuns) +
                                " run segments (runs x trajectory segments, the whole flight included), got " +
                                formatNumber(runs * static_cast<double>(segments)) + " (" + std::to_string(points) +
                                " points x " + std::to_string(controllers) + " controllers x " + std::to_string(seeds) +
                                " seeds x " + std::to_string(segments) + " segments)");
  }
}

int runSweep(const BatchOptions& o) {
  refuseNonUtf8(o, "--fix");
  const Design design = sweepDesign(o);
  std::vector<ConfigOverride> fixed;
  for (const auto& s : o.sets) fixed.push_back(parseOverride(s, "--fix"));
  const std::string point_option = o.lhs.empty() ? "--set" : "--range";  // what gives each point's values
  // A swept key is applied after the fixed ones: a --fix of it, or of a key inside it, would be
  // silently lost at every point.
  for (const auto& f : fixed) {
    for (const auto& k : design.keys) {
      const bool inside = f.key_path.size() > k.size() && f.key_path.compare(0, k.size(), k) == 0 &&
                          (f.key_path[k.size()] == '.' || f.key_path[k.size()] == '[');
      if (f.key_path == k || inside) {
        throw std::invalid_argument("--fix " + f.key_path + ": the key is swept (" + k + "), so the sweep's values would replace it");
      }
    }
  }
  std::vector<std::unique_ptr<Scenario>> scenarios;
  std::vector<BatchJob> jobs;
  // The snapshot is the scenario under the fixed overrides; each point applies its keys on top.
  const Scenario base = o.snapshots.empty() ? loadScenario(o.scenarios.front(), fixed, o.includes)
                                            : loadSnapshot(o.scenarios.front(), o.snapshots.front());
  const std::vector<ScenarioSnapshot> snapshots = {snapshotOf(base)};
  refuseOversizedDesign(o, design, base);
  for (std::size_t p = 0; p < design.points.size(); ++p) {
    std::vector<ConfigOverride> ov = o.snapshots.empty() ? fixed : std::vector<ConfigOverride>{};
    for (std::size_t k = 0; k < design.keys.size(); ++k) {
      ov.push_back({design.keys[k], design.points[p].values[k], point_option});
    }
    scenarios.push_back(std::make_unique<Scenario>(o.snapshots.empty() ? loadScenario(o.scenarios.front(), ov, o.includes)
                                                                        : loadSnapshot(o.scenarios.front(), o.snapshots.front(), ov)));
    const Scenario& sc = *scenarios.back();
    const std::vector<std::string> controllers = controllersFor(o, sc);
    refuseDuplicates("--controllers", controllers);
    for (const auto& c : controllers) {
      setupFor(sc, c, 0);
      for (const auto seed : seedsFor(o, sc)) jobs.push_back({&sc, c, seed, pointId(p), design.points[p].values});
    }
  }
  checkJobs(o.out, jobs);
  for (std::size_t i = 0; i < jobs.size(); ++i) jobs[i].index = i;
  if (o.list_runs) return listRuns(o, jobs);
  const BatchPlan plan = planBatch(o, "sweep", jobs, design.keys);
  OutputLock lock(o.out);
  writeSnapshots(o.out, {base.name}, snapshots);
  writeFileAtomic(outputPath(o.out, {"manifest.json"}),
                  manifestJson(studyManifest("sweep", o, plan, plannedRecords(plan, jobs), design.keys, {base.name}, snapshots)));
  const std::string name = scenarios.front()->name;
  return runJobs(o, plan, lock, [&](const std::vector<RunRecord>& records, std::vector<std::string>& errors) {
    writeSweepAggregates(o.out, name, design.keys, records, o.segments, errors);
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
  sub->add_option("--shard", o.shard,
                  "fly only shard K of N: run i of the batch's order goes to shard (i mod N) + 1 (default: from "
                  "SLURM_ARRAY_TASK_ID/MIN/STEP/COUNT when set, else the whole batch)")
      // An empty value (`--shard "$K/$N"`'s unset variables give "/", `--shard "$S"` gives "")
      // is a mistake, never "the whole batch": refused like any other malformed K/N.
      ->check(CLI::Validator(
          [](std::string& v) {
            return v.empty() ? std::string("expected K/N with whole numbers, got an empty value (an unset variable?); "
                                           "leave --shard out to fly the whole batch")
                             : std::string();
          },
          "K/N"));
  sub->add_flag("--segments", o.segments, "summary tables of each trajectory segment too, not only the whole flight");
  CLI::Option* mcap = sub->add_flag("--mcap", o.mcap, "also write each run's flight as MCAP beside its JSON, for Foxglove (docs/replay.md)");
  sub->add_option("--mcap-seeds", o.mcap_seeds, "with --mcap: only the runs of these seeds (N, A-B or a comma list)")->needs(mcap);
  sub->add_flag("--mcap-zstd", o.mcap_zstd, "with --mcap: compress the files' chunks with zstd (about eight times smaller)")->needs(mcap);
  sub->add_flag("--resume", o.resume, "skip runs whose JSON in --out is complete and of the same config hash");
  sub->add_flag("--list-runs", o.list_runs, "print the batch's runs, one line each (index, scenario, point, "
                                            "controller, seed, JSON path), and fly none");
}

}  // namespace

namespace {

struct RerunOptions {
  std::string dir, out;
  unsigned jobs = 0;
};

/// `y6sim rerun DIR --out NEW`: the batch of DIR flown again from DIR alone: its manifest's
/// `reproduce` object and its scenarios/*.yaml snapshots (the source files may be gone).
int runRerun(const RerunOptions& r) {
  const std::string path = outputPath(r.dir, {"manifest.json"});
  ManifestFile m;
  try {
    m = readManifestFile(path);  // bounded like the run files: a regular file, size, depth, values
  } catch (const std::runtime_error& e) {
    throw std::invalid_argument(std::string("rerun: ") + e.what());
  }
  if (!m.has_reproduce) {
    throw std::invalid_argument("rerun: " + path + " has no 'reproduce' object (a folder of y6sim compare or sweep, "
                                "written by a version that records it)");
  }
  if (foldersOverlap(r.dir, r.out)) {
    throw std::invalid_argument("rerun: --out " + r.out + " is " + r.dir + " or lies inside it (or holds it)");
  }
  const nlohmann::ordered_json& rep = m.reproduce;
  try {
    BatchOptions o;
    o.reproduce_json = rep.dump();
    o.original_invocation = m.invocation_json;
    for (const auto& s : rep.at("scenarios")) {
      const std::string name = s.at("name").get<std::string>();
      if (!outputNameProblem(name).empty() || s.at("resolved").get<std::string>() != "scenarios/" + name + ".yaml") {
        throw std::invalid_argument("scenario '" + name + "': not a scenario name of a study folder");
      }
      if (!s.at("faithful").get<bool>()) {
        throw std::invalid_argument("scenario '" + name + "': its resolved YAML does not read back to the tree that was "
                                    "flown (see the warning the batch printed), so a rerun would not fly the same runs");
      }
      o.scenarios.push_back(outputPath(r.dir, {"scenarios", name + ".yaml"}));
      o.snapshots.push_back(snapshotOfReproduce(s));
    }
    o.controllers = rep.at("controllers").get<std::string>();
    o.seeds = rep.at("seeds").get<std::string>();
    o.sweeps = rep.at("sweeps").get<std::vector<std::string>>();
    o.lhs = rep.at("lhs").get<std::string>();
    o.ranges = rep.at("ranges").get<std::vector<std::string>>();
    o.design_seed = rep.at("design_seed").get<std::string>();
    o.segments = rep.at("segments").get<bool>();
    o.shard = m.shard;  // a shard's folder flies its shard again
    o.out = r.out;
    o.jobs = r.jobs;
    const std::string command = rep.at("command").get<std::string>();
    if (o.scenarios.empty()) throw std::invalid_argument("no scenario");
    if (command == "compare") return runCompare(o);
    if (command == "sweep" && o.scenarios.size() == 1) return runSweep(o);
    throw std::invalid_argument("unknown command '" + command + "'");
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument("rerun: " + path + ": the 'reproduce' object is malformed: " + e.what());
  }
}

}  // namespace

void setupRerun(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<RerunOptions>();
  CLI::App* sub = app.add_subcommand("rerun", "Fly a compare or sweep folder's batch again from the folder alone");
  sub->add_option("dir", opt->dir, "the batch's folder (its manifest.json and scenarios/)")->required()->check(CLI::ExistingDirectory);
  sub->add_option("--out", opt->out, "the new folder")->required();
  sub->add_option("--jobs", opt->jobs, "worker threads (default: all cores)");
  sub->callback([opt, &exit_code]() { exit_code = runRerun(*opt); });
}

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
  CLI::App* sub = app.add_subcommand("sweep", "A scenario flown at each point of a grid or Latin hypercube of keys (e.g. Table I's neurons)");
  sub->add_option("scenario", opt->scenarios, "scenario YAML file")->required()->expected(1)->check(CLI::ExistingFile);
  sub->add_option("--set", opt->sweeps,
                  "KEY.PATH=V1,V2,... a swept key and its values, split at top-level commas (repeatable: a full grid)");
  sub->add_option("--lhs", opt->lhs, "a Latin hypercube of N points over the --range keys instead of a grid");
  sub->add_option("--range", opt->ranges, "KEY.PATH=LO:HI a numeric range of the Latin hypercube (repeatable)");
  sub->add_option("--design-seed", opt->design_seed, "seed of the Latin hypercube")->capture_default_str();
  sub->add_option("--fix", opt->sets, "a fixed override KEY.PATH=VALUE (repeatable)");
  addBatchOptions(sub, *opt);
  sub->callback([opt, &exit_code]() { exit_code = runSweep(*opt); });
}

}  // namespace y6sim::cli
