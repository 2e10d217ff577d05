// Batches of runs: one scenario x controller x seed per job, run by a worker pool, with metrics,
// per-run files, tidy CSV and the paper's tables.
//
// Jobs are numbered in a fixed order (scenario, then sweep point, then controller, then seed) and
// every output is assembled in that order after the runs, so files are byte-identical whatever
// the number of workers. Each run is independent (its own controller, noise streams and integrator). Each
// finished run writes its own metrics JSON at once (atomically), so an interrupted batch keeps
// every finished run.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "y6sim/study/metrics.hpp"
#include "y6sim/scenario/scenario.hpp"
#include "y6sim/study/simulation.hpp"

namespace y6sim {

struct RunRecord {
  bool finished = false;  ///< false: the job never ran (the batch was stopped first)
  std::string scenario;
  std::string controller;
  ControlLevel controller_level = ControlLevel::kAcceleration;  ///< where its output enters the cascade
  ControlRate controller_rate = ControlRate::kPosition;         ///< when it runs
  std::string controller_external;  ///< what runs an external controller ("process: ..."), "" when built in
  std::string controller_external_hash;  ///< externalFilesHash of what runs it ("" when built in)
  std::uint64_t seed = 0;
  std::string sweep_value;  ///< id of the sweep's point, e.g. "p0007" ("" outside sweeps)
  std::vector<std::string> point_values;  ///< the point's value of each swept key (design.hpp)
  std::string config_hash;  ///< configHash of the run (run_file.hpp)
  std::size_t run_index = 0;  ///< position in the batch's canonical order
  RunStatus status = RunStatus::kCompleted;
  std::string message;
  double end_time_s = 0.0;
  std::vector<DrawnValue> parameters;   ///< the scenario's random parameters as drawn (key path, value)
  std::string controllers_know;         ///< Scenario::knowledgeText() ("" when nothing is drawn)
  std::vector<SegmentMetrics> metrics;  ///< "whole" first, then each segment (and each fault's, by its name)
  std::vector<FaultSpec> fault_specs;   ///< the scenario's faults as flown (drawn values), in list order
  std::vector<FaultOutcome> faults;     ///< what each fault gave (docs/faults.md)
  std::vector<TrajectorySegment> segments;  ///< the trajectory's named elements and their times
  double metrics_start_s = 0.0;             ///< metrics use the truth from this time on (s)
  /// The controller's internal signals at the end of the run (RunResult::final_internals), in
  /// internalNames() order; written as the run JSON's "final_internals" when not empty.
  std::vector<std::pair<std::string, double>> final_internals;
  double controller_ms_per_update = 0.0;  ///< measured wall time per position update (not deterministic)
  double wall_s = 0.0;                    ///< wall time of the run (not deterministic)
  IntegratorStats integrator_stats;
};

/// The metrics of a fault's segment (from its onset to the end of the flight), or null.
const Metrics* faultMetrics(const RunRecord& r, const std::string& fault);

/// Copies what the record says of its controller (level, rate, external route) from `d`.
void describeController(RunRecord& r, const ControllerDefinition& d);

/// Runs one flight and computes its metrics; `result` (optional) receives the full run.
/// `definition` (optional) flies instead of the scenario's controller of that name (a controller
/// made in code: the Python module's in-process controllers); the record keeps `controller`.
RunRecord runAndMeasure(const Scenario& scenario, const std::string& controller, std::uint64_t seed,
                        RunResult* result = nullptr, bool keep_series = false,
                        const ControllerDefinition* definition = nullptr);

/// What runAndMeasure flies for a scenario already drawn for `seed` (scenarioForSeed): setupFor's
/// setup (or `definition` in place of the named controller), the time series only with
/// `keep_series`, and the online metrics of the trajectory's segments and of each fault.
SimulationSetup measuredSetup(const Scenario& drawn, const std::string& controller, std::uint64_t seed,
                              bool keep_series, const ControllerDefinition* definition = nullptr);

/// The record of a run of `setup` (measuredSetup of `drawn`, the draw of `scenario` for the
/// setup's seed) under the name `controller`; wall_s is left 0.
RunRecord recordOf(const Scenario& scenario, const Scenario& drawn, const SimulationSetup& setup,
                   const std::string& controller, const RunResult& run);

struct BatchIdentity;

/// Metrics JSON of one run (deterministic: no wall times), its numbers at round-trip precision
/// (17 significant digits), with the y6sim version, the config hash and, for a batch, `batch`
/// (run_file.hpp) so that `y6sim merge` can rebuild the batch's files from the JSONs alone.
std::string metricsJson(const RunRecord& r, const BatchIdentity* batch = nullptr);

struct BatchJob {
  const Scenario* scenario = nullptr;
  std::string controller;
  std::uint64_t seed = 0;
  std::string sweep_value;                 ///< point id ("" outside sweeps)
  std::vector<std::string> point_values = {};  ///< the point's values of the swept keys
  std::size_t index = 0;                   ///< position in the whole batch's canonical order
  /// Also write the flight as MCAP here (flight_mcap.hpp, docs/replay.md); "" for none. A file
  /// that cannot be written fails the run.
  std::string mcap_path = {};
  bool mcap_zstd = false;  ///< its chunks zstd-compressed
  /// Flies instead of the scenario's controller named `controller` (runAndMeasure's
  /// `definition`; the Python module's in-process controllers); null: the scenario's.
  const ControllerDefinition* definition = nullptr;
};

/// How a batch went besides its records.
struct BatchReport {
  unsigned workers_started = 0;  ///< fewer than asked when the system could not start more threads
  bool abandoned = false;        ///< `abandon` was raised: runs still flying were left behind
  std::vector<std::string> errors;  ///< exceptions of `on_done` (e.g. a per-run file that could not be written)
};

/// Runs the jobs on `workers` threads (0: all cores; fewer when threads cannot be started).
/// `on_done(index, record)` is called (under a lock) as each finishes. Records come back in job
/// order. A job that throws becomes a record with status `failed` and its message; the batch
/// goes on. When `stop` becomes true, no new job starts and running ones finish; the records of
/// jobs never started are not `finished` (see `finishedOnly`). When `abandon` becomes true, the
/// batch returns at once with the records finished so far, leaving the flying runs behind on
/// detached threads: the caller must then end the process (std::_Exit) without returning to
/// the owner of the jobs' scenarios.
std::vector<RunRecord> runBatch(const std::vector<BatchJob>& jobs, unsigned workers,
                                const std::function<void(std::size_t, const RunRecord&)>& on_done = {},
                                const std::atomic<bool>* stop = nullptr, const std::atomic<bool>* abandon = nullptr,
                                BatchReport* report = nullptr);

/// The records of jobs that ran, in job order.
std::vector<RunRecord> finishedOnly(std::vector<RunRecord> records);

/// Tidy CSV: scenario,controller,seed,[one column per swept key,][one column per random
/// parameter,]status,segment,metric,value.
std::string tidyCsv(const std::vector<RunRecord>& records, const std::vector<std::string>& sweep_keys = {});

/// Markdown tables laid out as the paper's Tables II and III for the scenarios present, with
/// mean, std and 95 % interval over seeds and the paper's numbers beside ours.
std::string paperTablesMarkdown(const std::vector<RunRecord>& records);

/// Markdown table of a sweep, one row per point and controller, one column per swept key
/// (Table I layout when the only key is the ANN's neuron count).
std::string sweepTableMarkdown(const std::vector<RunRecord>& records, const std::vector<std::string>& sweep_keys);

/// For every scenario (and sweep point) of `records`: a table with a row per controller (runs,
/// statuses) and a column per gated error metric (check.hpp's list), each cell mean ± std [95 %
/// interval] over the completed runs, of the whole flight and, with `segments`, of each
/// trajectory segment; for a Monte Carlo also the first error metric against each drawn key, by
/// quantile bins of the draws. Legends say what the controllers were told (Scenario::knowledgeText).
std::string summaryTablesMarkdown(const std::vector<RunRecord>& records, bool segments = false);

/// Markdown of the paired comparisons of each scenario (and sweep point): for every pair of
/// controllers A, B flown on the same seeds, the per-seed difference A - B of each gated error
/// metric of the whole flight as mean [95 % t-interval] with the exact Wilcoxon signed-rank p
/// (stats.hpp). Empty when no scenario has two controllers with common completed seeds.
std::string pairedComparisonsMarkdown(const std::vector<RunRecord>& records);

/// "1-20", "1,3,5" or "7" -> seeds: decimal, no leading zeros, no seed twice, at most
/// kMaxBatchRuns seeds (std::invalid_argument naming the fault).
constexpr std::size_t kMaxBatchRuns = 100000;
/// The points of a sweep's design (grid or Latin hypercube): each point is a whole scenario read
/// and kept before the first flight (about 5 ms and 150 kB each, measured on the build machine
/// with tests/data/scenarios/ok_base.yaml), so a design is refused at once beyond this.
constexpr std::size_t kMaxSweepPoints = 10000;
/// Runs times their segments (whole flight included) in one batch: its metrics and tables in
/// memory (about 2 KB each), e.g. 100000 runs of a trajectory of 4 elements.
constexpr std::size_t kMaxBatchSegmentRuns = 500000;
std::vector<std::uint64_t> parseSeeds(const std::string& text);
/// One seed, as `parseSeeds` reads each number ("seed: ..." in messages).
std::uint64_t parseSeed(const std::string& text);

/// The text of an RFC 4180 CSV field: quoted (and its quotes doubled) when it holds a comma, a
/// quote or a line break.
std::string csvField(const std::string& s);

/// Summary statistics over seeds.
struct SampleStats {
  double mean = 0.0, std = 0.0, ci95 = 0.0;  ///< ci95: half-width of the t-interval of the mean
  std::size_t n = 0;
};
SampleStats sampleStats(const std::vector<double>& values);

/// summary.csv: the statistics tables.md prints, machine-readable, for the scripts (REPORT.md
/// reads its intervals here instead of computing them): per scenario, sweep point, controller,
/// segment and metric of the completed runs, n, mean, sample std and the 95 % t-interval
/// (study/stats.hpp), numbers at 17 significant digits, `nan` where undefined; per fault, the
/// survival rate over every run with its exact (Clopper-Pearson) interval and the recovery time
/// over the runs that recovered.
std::string summaryCsv(const std::vector<RunRecord>& records, const std::vector<std::string>& sweep_keys = {});

/// pairs.csv: for each scenario (and sweep point) and pair of controllers A, B (A before B in
/// the batch's order), the per-seed difference A - B of every reported whole-flight metric over
/// the seeds both completed: n, mean, 95 % t-interval and the exact two-sided Wilcoxon p
/// (study/stats.hpp). What REPORT.md's agreement counts test ties with.
std::string pairsCsv(const std::vector<RunRecord>& records);

}  // namespace y6sim
