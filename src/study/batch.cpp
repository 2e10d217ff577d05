#include "y6sim/model/version.hpp"
#include "y6sim/study/batch.hpp"

#include "y6sim/control/external.hpp"
#include "y6sim/study/flight_mcap.hpp"

#include <algorithm>
#include <limits>
#include <chrono>
#include <condition_variable>
#include <memory>
#include <system_error>
#include <cmath>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "study/json_writer.hpp"
#include "y6sim/study/output.hpp"
#include "y6sim/study/paper.hpp"
#include "y6sim/study/check.hpp"
#include "y6sim/study/run_file.hpp"
#include "y6sim/study/stats.hpp"

namespace y6sim {

void describeController(RunRecord& r, const ControllerDefinition& d) {
  r.controller_level = d.level;
  r.controller_rate = d.rate;
  r.controller_external = d.external;
  r.controller_external_hash = d.external_hash;
}

SimulationSetup measuredSetup(const Scenario& drawn, const std::string& controller, std::uint64_t seed,
                              bool keep_series, const ControllerDefinition* definition) {
  SimulationSetup setup = setupFor(drawn, controller, seed, definition);
  if (!keep_series) setup.rates.log_hz = 0.0;
  const Trajectory& traj = *setup.trajectory;
  // Metrics online from metrics_start_s on (the settling into the wind at the start is excluded).
  MetricsSetup ms;
  ms.segments = traj.segments();
  // Each fault's metrics: a segment from its onset to the end of the flight (docs/faults.md).
  for (const FaultSpec& f : setup.faults) {
    ms.segments.push_back({f.name, f.start_s, std::numeric_limits<double>::infinity()});
  }
  ms.path_polyline = traj.pathPolyline(0.05);
  ms.sample_rate_hz = drawn.metrics_rate_hz;
  ms.start_s = drawn.metrics_start_s;
  setup.metrics = std::move(ms);
  return setup;
}

RunRecord recordOf(const Scenario& scenario, const Scenario& drawn, const SimulationSetup& setup,
                   const std::string& controller, const RunResult& run) {
  RunRecord r;
  r.scenario = scenario.name;
  r.controller = controller;
  describeController(r, setup.controller);
  r.seed = setup.seed;
  r.status = run.status;
  r.message = run.message;
  r.end_time_s = run.end_time_s;
  r.integrator_stats = run.integrator_stats;
  r.controller_ms_per_update = run.controller_updates > 0 ? run.controller_wall_ns * 1e-6 / run.controller_updates : 0.0;
  r.metrics = run.metrics;
  r.final_internals = run.final_internals;
  r.fault_specs = setup.faults;
  r.faults = run.faults;
  r.segments = setup.trajectory->segments();
  r.metrics_start_s = drawn.metrics_start_s;
  r.parameters = drawn.parameters;
  r.controllers_know = scenario.knowledgeText();
  r.config_hash = configHash(scenario.canonical_config, controller, setup.seed);
  return r;
}

RunRecord runAndMeasure(const Scenario& scenario, const std::string& controller, std::uint64_t seed,
                        RunResult* result, bool keep_series, const ControllerDefinition* definition) {
  // A random scenario is drawn for the seed first (a draw out of its key's range throws).
  const Scenario drawn = scenarioForSeed(scenario, seed);
  const SimulationSetup setup = measuredSetup(drawn, controller, seed, keep_series, definition);
  const auto t0 = std::chrono::steady_clock::now();
  RunResult run = runSimulation(setup);
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  RunRecord r = recordOf(scenario, drawn, setup, controller, run);
  r.wall_s = wall_s;
  if (result) *result = std::move(run);
  return r;
}

const Metrics* faultMetrics(const RunRecord& r, const std::string& fault) {
  for (const SegmentMetrics& s : r.metrics) {
    if (s.segment == fault) return &s.m;
  }
  return nullptr;
}

std::string metricsJson(const RunRecord& r, const BatchIdentity* batch) {
  // Round-trip precision: `y6sim merge` rebuilds the CSV and tables from these numbers. JSON has
  // no NaN or infinity: a value that is not finite (a run that failed before flying) is null,
  // which the reader takes back as NaN (json_writer.hpp writes every float so).
  Json o;
  o["y6sim_version"] = Y6SIM_VERSION;
  o["y6sim_build"] = buildId();
  o["config_hash"] = r.config_hash;
  o["scenario"] = r.scenario;
  o["controller"] = r.controller;
  o["controller_info"] = controllerInfo(r);
  o["seed"] = r.seed;
  if (!r.sweep_value.empty()) {
    o["sweep_point"] = r.sweep_value;
    Json values = Json::object();
    for (std::size_t i = 0; i < r.point_values.size(); ++i) {
      const std::string key = batch && i < batch->sweep_keys.size() ? batch->sweep_keys[i] : std::to_string(i);
      values[key] = r.point_values[i];
    }
    o["sweep_values"] = std::move(values);
  }
  if (batch) {
    o["batch"] = {{"command", batch->command},
                  {"run_index", r.run_index},
                  {"runs", batch->runs},
                  {"hash", batch->hash},
                  {"scenarios", batch->scenarios},
                  {"controllers", batch->controllers},
                  {"sweep_keys", batch->sweep_keys},
                  {"sweep_scenario", batch->sweep_scenario}};
  }
  o["status"] = toString(r.status);
  o["message"] = r.message;
  o["end_time_s"] = r.end_time_s;
  o["integrator"] = {{"steps", r.integrator_stats.steps},
                     {"rhs_evals", r.integrator_stats.rhs_evals},
                     {"resets", r.integrator_stats.resets}};
  o["metrics_start_s"] = r.metrics_start_s;
  if (!r.final_internals.empty()) {
    Json internals = Json::object();
    for (const auto& [name, value] : r.final_internals) internals[name] = value;
    o["final_internals"] = std::move(internals);
  }
  if (!r.parameters.empty()) {
    // Round-trip precision: the drawn value itself, not a rounding of it.
    Json p = Json::object();
    for (const DrawnValue& d : r.parameters) p[d.key_path] = d.value;
    o["parameters"] = std::move(p);
    o["controllers_know"] = r.controllers_know;
  }
  if (!r.faults.empty()) {
    Json faults = Json::array();
    for (std::size_t i = 0; i < r.faults.size(); ++i) {
      const FaultOutcome& f = r.faults[i];
      const FaultSpec* spec = i < r.fault_specs.size() ? &r.fault_specs[i] : nullptr;
      const Metrics* after = faultMetrics(r, f.name);
      Json e;
      e["name"] = f.name;
      if (spec) {
        e["target"] = spec->target;
        e["mode"] = spec->mode;
        e["description"] = spec->description;
        e["t_s"] = spec->start_s;
        e["end_s"] = spec->end_s;
        e["recovery_band_m"] = spec->recovery_band_m;
        e["recovery_hold_s"] = spec->recovery_hold_s;
      }
      e["survived"] = f.survived;
      e["recovery_s"] = f.recovery_s;
      e["max_deviation_after_m"] = after ? (*after)["max_deviation"] : std::nan("");
      e["mae_after_m"] = after ? (*after)["mae"] : std::nan("");
      faults.push_back(std::move(e));
    }
    o["faults"] = std::move(faults);
  }
  Json trajectory = Json::array();
  for (const auto& seg : r.segments) {
    trajectory.push_back({{"name", seg.name}, {"t_start_s", seg.t_start_s}, {"t_end_s", seg.t_end_s}});
  }
  o["trajectory_segments"] = std::move(trajectory);
  Json segments = Json::array();
  for (const SegmentMetrics& s : r.metrics) {
    Json e;
    e["segment"] = s.segment;
    for (const auto& d : reportedMetricDefinitions()) e[d.name] = metricValue(s.m, d.name);
    segments.push_back(std::move(e));
  }
  o["segments"] = std::move(segments);
  return writeJsonFile(o, {"faults", "segments"});
}

std::vector<RunRecord> finishedOnly(std::vector<RunRecord> records) {
  records.erase(std::remove_if(records.begin(), records.end(), [](const RunRecord& r) { return !r.finished; }),
                records.end());
  return records;
}

namespace {

/// What the workers share. Held by shared_ptr so that workers left behind by an abandoned batch
/// never touch a dead stack frame.
struct BatchState {
  std::vector<BatchJob> jobs;
  std::function<void(std::size_t, const RunRecord&)> on_done;
  const std::atomic<bool>* stop = nullptr;
  std::vector<RunRecord> out;
  std::atomic<std::size_t> next{0};
  std::mutex mutex;               ///< guards out, done, running, abandoned, errors
  std::condition_variable changed;
  std::size_t running = 0;        ///< workers still in their loop
  bool abandoned = false;
  std::vector<std::string> errors;
};

void batchWorker(const std::shared_ptr<BatchState>& st) {
  while (true) {
    if (st->stop && st->stop->load()) break;
    const std::size_t i = st->next.fetch_add(1);
    if (i >= st->jobs.size()) break;
    const BatchJob& job = st->jobs[i];
    RunRecord r;
    try {
      if (job.mcap_path.empty()) {
        r = runAndMeasure(*job.scenario, job.controller, job.seed, nullptr, false, job.definition);
      } else {
        RunResult run;
        r = runAndMeasure(*job.scenario, job.controller, job.seed, &run, true, job.definition);
        writeFileAtomic(job.mcap_path, runMcap(*job.scenario, r, run, job.mcap_zstd));
      }
    } catch (const std::exception& e) {
      r = RunRecord{};
      r.scenario = job.scenario->name;
      r.controller = job.controller;
      const ControllerDefinition* d = job.definition ? job.definition : job.scenario->controller_set.find(job.controller);
      if (d) describeController(r, *d);
      r.seed = job.seed;
      r.controllers_know = job.scenario->knowledgeText();
      r.status = RunStatus::kFailed;
      r.message = e.what();
    }
    r.sweep_value = job.sweep_value;
    r.point_values = job.point_values;
    r.config_hash = configHash(job.scenario->canonical_config, job.controller, job.seed);
    r.run_index = job.index;
    r.finished = true;
    std::lock_guard<std::mutex> lock(st->mutex);
    if (st->abandoned) return;
    st->out[i] = std::move(r);
    if (st->on_done) {
      try {
        st->on_done(i, st->out[i]);
      } catch (const std::exception& e) {
        st->errors.push_back(e.what());
      }
    }
    st->changed.notify_all();
  }
  std::lock_guard<std::mutex> lock(st->mutex);
  --st->running;
  st->changed.notify_all();
}

}  // namespace

std::vector<RunRecord> runBatch(const std::vector<BatchJob>& jobs, unsigned workers,
                                const std::function<void(std::size_t, const RunRecord&)>& on_done,
                                const std::atomic<bool>* stop, const std::atomic<bool>* abandon,
                                BatchReport* report) {
  if (workers == 0) workers = std::max(1u, std::thread::hardware_concurrency());
  workers = static_cast<unsigned>(std::min<std::size_t>(workers, std::max<std::size_t>(1, jobs.size())));
  // As many controller processes as flights at once: a sweep's points each have a pool of their
  // own, and idle processes of other points are ended before a new one starts.
  setControllerProcessLimit(workers);
  auto st = std::make_shared<BatchState>();
  st->jobs = jobs;
  st->on_done = on_done;
  st->stop = stop;
  st->out.resize(jobs.size());
  std::vector<std::thread> pool;
  for (unsigned w = 0; w < workers; ++w) {
    std::lock_guard<std::mutex> lock(st->mutex);
    try {
      pool.emplace_back(batchWorker, st);
      ++st->running;
    } catch (const std::system_error&) {
      break;  // the system cannot start more threads: go on with those started
    }
  }
  BatchReport rep;
  rep.workers_started = static_cast<unsigned>(pool.size());
  if (pool.empty()) {
    // Not even one thread: run the jobs on this one.
    st->running = 1;
    batchWorker(st);
    rep.workers_started = 1;
  }
  std::vector<RunRecord> out;
  {
    std::unique_lock<std::mutex> lock(st->mutex);
    while (st->running > 0) {
      if (abandon && abandon->load()) {
        st->abandoned = true;
        rep.abandoned = true;
        break;
      }
      st->changed.wait_for(lock, std::chrono::milliseconds(50));
    }
    out = st->out;
    rep.errors = st->errors;
  }
  for (auto& t : pool) {
    if (rep.abandoned) {
      t.detach();
    } else {
      t.join();
    }
  }
  if (report) *report = rep;
  return out;
}

std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::string tidyCsv(const std::vector<RunRecord>& records, const std::vector<std::string>& sweep_keys) {
  // One column per random parameter of any run, by key path (empty where a run has none).
  std::set<std::string> parameter_keys;
  for (const auto& r : records) {
    for (const auto& p : r.parameters) parameter_keys.insert(p.key_path);
  }
  // A header names each column once: a swept key named as a fixed column (`seed`) is written
  // `swept:KEY`, and a drawn key named as a column before it (a swept value that is a
  // distribution) `drawn:KEY` (docs/outputs.md).
  std::set<std::string> taken = {"scenario", "controller", "seed", "status", "segment", "metric", "value"};
  std::string out = "scenario,controller,seed,";
  for (const auto& k : sweep_keys) {
    const std::string name = taken.count(k) ? "swept:" + k : k;
    taken.insert(name);
    out += csvField(name) + ",";
  }
  for (const auto& k : parameter_keys) out += csvField(taken.count(k) ? "drawn:" + k : k) + ",";
  out += "status,segment,metric,value\n";
  for (const auto& r : records) {
    std::string parameters;
    for (const auto& k : parameter_keys) {
      const auto it = std::find_if(r.parameters.begin(), r.parameters.end(), [&](const DrawnValue& p) { return p.key_path == k; });
      parameters += (it == r.parameters.end() ? "" : formatNumber(it->value, 17)) + ",";
    }
    for (const auto& s : r.metrics) {
      for (const auto& d : reportedMetricDefinitions()) {
        out += csvField(r.scenario) + "," + csvField(r.controller) + "," + std::to_string(r.seed) + ",";
        for (std::size_t k = 0; k < sweep_keys.size(); ++k) {
          out += csvField(k < r.point_values.size() ? r.point_values[k] : "") + ",";
        }
        out += parameters;
        out += std::string(toString(r.status)) + "," + csvField(s.segment) + "," + d.name + "," +
               formatNumber(metricValue(s.m, d.name)) + "\n";
      }
    }
    // Each fault's survival and recovery, as two more metrics of its segment (docs/faults.md).
    for (const FaultOutcome& f : r.faults) {
      for (const auto& [name, value] : {std::pair<const char*, double>{"survived", f.survived ? 1.0 : 0.0},
                                        std::pair<const char*, double>{"recovery_s", f.recovery_s}}) {
        out += csvField(r.scenario) + "," + csvField(r.controller) + "," + std::to_string(r.seed) + ",";
        for (std::size_t k = 0; k < sweep_keys.size(); ++k) {
          out += csvField(k < r.point_values.size() ? r.point_values[k] : "") + ",";
        }
        out += parameters;
        out += std::string(toString(r.status)) + "," + csvField(f.name) + "," + name + "," + formatNumber(value) + "\n";
      }
    }
  }
  return out;
}

std::uint64_t parseSeed(const std::string& s) {
  if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos) {
    throw std::invalid_argument("seed: expected a non-negative decimal integer, got '" + s + "'");
  }
  if (s.size() > 1 && s[0] == '0') {
    throw std::invalid_argument("seed: expected a decimal integer without a leading zero, got '" + s + "'");
  }
  if (s.size() > 19) throw std::invalid_argument("seed: must be below 10^19, got '" + s + "'");
  return static_cast<std::uint64_t>(std::stoull(s));
}

std::vector<std::uint64_t> parseSeeds(const std::string& text) {
  std::vector<std::uint64_t> seeds;
  std::set<std::uint64_t> seen;
  std::stringstream ss(text);
  std::string part;
  auto number = [&](const std::string& s) {
    if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos) {
      throw std::invalid_argument("seeds: expected N, A-B or a comma list, got '" + text + "'");
    }
    try {
      return parseSeed(s);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("seeds: " + std::string(e.what()).substr(6));
    }
  };
  auto add = [&](std::uint64_t s) {
    if (!seen.insert(s).second) throw std::invalid_argument("seeds: seed " + std::to_string(s) + " is listed twice");
    if (seeds.size() >= kMaxBatchRuns) {
      throw std::invalid_argument("seeds: at most " + std::to_string(kMaxBatchRuns) + " seeds in a batch");
    }
    seeds.push_back(s);
  };
  while (std::getline(ss, part, ',')) {
    const std::size_t dash = part.find('-');
    if (dash == std::string::npos) {
      add(number(part));
    } else {
      const std::uint64_t a = number(part.substr(0, dash)), b = number(part.substr(dash + 1));
      if (b < a || b - a >= kMaxBatchRuns) throw std::invalid_argument("seeds: bad range '" + part + "'");
      for (std::uint64_t s = a; s <= b; ++s) add(s);
    }
  }
  if (seeds.empty()) throw std::invalid_argument("seeds: none given");
  return seeds;
}

SampleStats sampleStats(const std::vector<double>& values) {
  std::vector<double> v;
  for (double x : values) {
    if (std::isfinite(x)) v.push_back(x);
  }
  // The one interval of the project (stats.hpp).
  const MeanInterval mi = meanInterval95(v);
  SampleStats st;
  st.n = mi.n;
  st.mean = mi.mean;
  st.std = v.empty() ? std::nan("") : mi.std;
  st.ci95 = v.empty() ? std::nan("") : mi.half_width;
  return st;
}

namespace {

/// Median (a run preempted by the OS inflates a mean of wall times).
double median(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string cell(const SampleStats& s) {
  if (s.n == 0) return "-";
  std::string out = formatNumber(s.mean, 4);
  if (s.n > 1) out += " ± " + formatNumber(s.std, 2) + " [" + formatNumber(s.mean - s.ci95, 4) + ", " +
                      formatNumber(s.mean + s.ci95, 4) + "]";
  return out;
}

std::vector<double> valuesOf(const std::vector<RunRecord>& records, const std::string& scenario,
                             const std::string& controller, const std::string& metric, const std::string& sweep = "",
                             bool match_sweep = false) {
  std::vector<double> v;
  for (const auto& r : records) {
    if (r.scenario != scenario || r.controller != controller) continue;
    if (match_sweep && r.sweep_value != sweep) continue;
    if (r.metrics.empty() || r.status != RunStatus::kCompleted) continue;
    v.push_back(metricValue(r.metrics.front().m, metric));
  }
  return v;
}

std::size_t countRuns(const std::vector<RunRecord>& records, const std::string& scenario, const std::string& controller,
                      RunStatus status) {
  return static_cast<std::size_t>(std::count_if(records.begin(), records.end(), [&](const RunRecord& r) {
    return r.scenario == scenario && r.controller == controller && r.status == status;
  }));
}

}  // namespace

std::string paperTablesMarkdown(const std::vector<RunRecord>& records) {
  std::set<std::string> scenarios;
  std::vector<std::string> controllers;
  for (const auto& r : records) {
    scenarios.insert(r.scenario);
    if (std::find(controllers.begin(), controllers.end(), r.controller) == controllers.end()) {
      controllers.push_back(r.controller);
    }
  }
  std::ostringstream o;
  const bool any_paper = std::any_of(paperData().tables.begin(), paperData().tables.end(),
                                     [&](const PaperTable& t) { return scenarios.count(t.scenario) > 0; });
  if (any_paper) {
    o << "Cells: mean ± standard deviation [95 % interval of the mean] over seeds, whole flight, completed runs "
         "only; 'paper' is the published value. pid_fcu receives position setpoints only; pid_pos and ann_pd also "
         "see the reference velocity through de/dt = v_ref - v.\n\n";
  }
  o << "Controllers (level of the output, rate):";
  for (std::size_t i = 0; i < controllers.size(); ++i) {
    o << (i ? "; " : " ") << controllers[i];
    if (const ControllerSpec* spec = findController(controllers[i])) {
      o << " (" << toString(spec->level) << ", " << toString(spec->rate) << " rate)";
      continue;
    }
    const auto r = std::find_if(records.begin(), records.end(), [&](const RunRecord& x) {
      return x.controller == controllers[i] && !x.controller_external.empty();
    });
    if (r != records.end()) {
      o << " (" << toString(r->controller_level) << ", " << toString(r->controller_rate) << " rate, external)";
    }
  }
  o << ".\n\n";
  for (const auto& t : paperData().tables) {
    if (!scenarios.count(t.scenario)) continue;
    o << "### " << t.title << " — scenario `" << t.scenario << "`\n\n| Controller | runs |";
    for (const auto& c : t.columns) o << " " << c.title << " | paper |";
    o << "\n|---|---|";
    for (std::size_t i = 0; i < t.columns.size(); ++i) o << "---|---|";
    o << "\n";
    for (const auto& ctrl : controllers) {
      const std::size_t done = countRuns(records, t.scenario, ctrl, RunStatus::kCompleted);
      std::size_t total = 0;
      for (const auto& r : records) total += (r.scenario == t.scenario && r.controller == ctrl) ? 1 : 0;
      o << "| " << ctrl << " | " << done << "/" << total << " |";
      for (std::size_t i = 0; i < t.columns.size(); ++i) {
        const auto it = t.columns[i].paper.find(ctrl);
        const double pv = it != t.columns[i].paper.end() ? it->second : std::nan("");
        o << " " << cell(sampleStats(valuesOf(records, t.scenario, ctrl, t.columns[i].metric))) << " | "
          << (std::isfinite(pv) ? formatNumber(pv, 4) : "-") << " |";
      }
      o << "\n";
    }
    o << "\nColumns:";
    for (const auto& c : t.columns) o << "\n- " << c.title << " (`" << c.metric << "`): " << c.note;
    o << "\n\n";
  }
  return o.str();
}

namespace {

/// The groups (scenario, sweep point) and the controllers of `records`, in order of first appearance.
std::pair<std::vector<std::pair<std::string, std::string>>, std::vector<std::string>> groupsAndControllers(
    const std::vector<RunRecord>& records) {
  std::vector<std::pair<std::string, std::string>> groups;
  std::vector<std::string> controllers;
  for (const auto& r : records) {
    const std::pair<std::string, std::string> g{r.scenario, r.sweep_value};
    if (std::find(groups.begin(), groups.end(), g) == groups.end()) groups.push_back(g);
    if (std::find(controllers.begin(), controllers.end(), r.controller) == controllers.end()) {
      controllers.push_back(r.controller);
    }
  }
  return {groups, controllers};
}

/// "18 completed, 2 diverged": the statuses of `runs`, in the enum's order.
std::string statusCounts(const std::vector<const RunRecord*>& runs) {
  std::string out;
  for (const RunStatus s : allRunStatuses()) {
    const auto n = std::count_if(runs.begin(), runs.end(), [s](const RunRecord* r) { return r->status == s; });
    if (n > 0) out += (out.empty() ? "" : ", ") + std::to_string(n) + " " + toString(s);
  }
  return out.empty() ? "-" : out;
}

const Metrics* segmentMetrics(const RunRecord& r, const std::string& segment) {
  for (const auto& s : r.metrics) {
    if (s.segment == segment) return &s.m;
  }
  return nullptr;
}

/// The whole flight's `metric` of the completed runs, finite values only.
std::vector<double> completedValuesFinite(const std::vector<const RunRecord*>& runs, const std::string& metric);

/// A metric of the completed runs' `segment`, one value per run (NaN kept out by sampleStats).
std::vector<double> completedValues(const std::vector<const RunRecord*>& runs, const std::string& segment,
                                    const std::string& metric) {
  std::vector<double> v;
  for (const RunRecord* r : runs) {
    if (r->status != RunStatus::kCompleted) continue;
    if (const Metrics* m = segmentMetrics(*r, segment)) v.push_back(metricValue(*m, metric));
  }
  return v;
}

std::vector<double> completedValuesFinite(const std::vector<const RunRecord*>& runs, const std::string& metric) {
  std::vector<double> v;
  for (const double x : completedValues(runs, "whole", metric)) {
    if (std::isfinite(x)) v.push_back(x);
  }
  return v;
}

std::string unitOf(const std::string& metric) {
  for (const auto& d : reportedMetricDefinitions()) {
    if (d.name == metric) return d.unit;
  }
  return "";
}

/// The draws' bins of one key: up to 4 by quantile, or one per value when there are at most 4.
struct DrawBin {
  double lo = 0.0, hi = 0.0;
  bool single = false;  ///< one value (a choice)
};
std::vector<DrawBin> drawBins(std::vector<double> draws) {
  std::sort(draws.begin(), draws.end());
  draws.erase(std::unique(draws.begin(), draws.end()), draws.end());
  std::vector<DrawBin> bins;
  if (draws.size() <= 4) {
    for (const double x : draws) bins.push_back({x, x, true});
    return bins;
  }
  const std::size_t n = draws.size();
  std::size_t start = 0;
  for (std::size_t k = 1; k <= 4; ++k) {
    const std::size_t end = k * n / 4;  // exclusive
    if (end > start) bins.push_back({draws[start], draws[end - 1], false});
    start = end;
  }
  return bins;
}

}  // namespace

std::string summaryTablesMarkdown(const std::vector<RunRecord>& records, bool segments) {
  const auto [groups, controllers] = groupsAndControllers(records);
  const std::vector<std::string>& columns = errorMetricNames();
  const std::string& binned_metric = columns.front();
  std::ostringstream o;
  for (const auto& g : groups) {
    std::map<std::string, std::vector<const RunRecord*>> by_controller;
    const RunRecord* first = nullptr;
    for (const auto& r : records) {
      if (r.scenario != g.first || r.sweep_value != g.second) continue;
      by_controller[r.controller].push_back(&r);
      if (!first) first = &r;
    }
    std::string point;
    if (!g.second.empty()) {
      point = ", point " + g.second + " (";
      for (std::size_t i = 0; i < first->point_values.size(); ++i) point += (i ? ", " : "") + first->point_values[i];
      point += ")";
    }
    std::vector<std::string> segment_names = {"whole"};
    if (segments) {
      for (const auto& s : first->metrics) {
        if (s.segment != "whole") segment_names.push_back(s.segment);
      }
    }
    for (const auto& seg : segment_names) {
      o << "### Summary — scenario `" << g.first << "`" << point
        << (seg == "whole" ? ", whole flight" : ", segment `" + seg + "`") << "\n\n"
        << "Cells: mean ± standard deviation [95 % t-interval of the mean] over the completed runs' seeds; columns "
           "are the error metrics of docs/metrics.md.";
      o << " Vehicle: "
        << (first->controllers_know.empty() ? "the controllers know the vehicle as flown (no value is drawn)"
                                            : first->controllers_know)
        << ".";
      if (!g.second.empty()) o << " The swept values are the nominal vehicle's: the controllers know them.";
      o << "\n\n| controller | runs | statuses |";
      for (const auto& m : columns) o << " " << m << " (" << unitOf(m) << ") |";
      o << "\n|---|---|---|";
      for (std::size_t i = 0; i < columns.size(); ++i) o << "---|";
      o << "\n";
      for (const auto& c : controllers) {
        const auto it = by_controller.find(c);
        if (it == by_controller.end()) continue;
        const auto& runs = it->second;
        const auto completed = std::count_if(runs.begin(), runs.end(), [](const RunRecord* r) {
          return r->status == RunStatus::kCompleted;
        });
        o << "| " << c << " | " << completed << "/" << runs.size() << " | " << statusCounts(runs) << " |";
        for (const auto& m : columns) o << " " << cell(sampleStats(completedValues(runs, seg, m))) << " |";
        o << "\n";
      }
      o << "\n";
    }
    // Faults (docs/faults.md): survival with its exact interval, recovery, and the errors after.
    for (std::size_t k = 0; k < first->faults.size(); ++k) {
      const std::string& fault = first->faults[k].name;
      const bool drawn = std::any_of(first->parameters.begin(), first->parameters.end(), [k](const DrawnValue& p) {
        return p.key_path.rfind("faults[" + std::to_string(k) + "]", 0) == 0;
      });
      o << "### Fault `" << fault << "` — scenario `" << g.first << "`" << point << "\n\n"
        << (k < first->fault_specs.size() ? first->fault_specs[k].description : std::string("")) << " ("
        << (drawn ? "values drawn per seed, shown here for the first run; compare.csv has each draw" : "every seed")
        << "). Survived: the run completed; rate with its exact (Clopper-Pearson) 95 % interval. Recovery: from the "
           "onset until |p - p_ref| stays within "
        << (k < first->fault_specs.size() ? formatNumber(first->fault_specs[k].recovery_band_m, 4) : std::string("?"))
        << " m for " << (k < first->fault_specs.size() ? formatNumber(first->fault_specs[k].recovery_hold_s, 4) : std::string("?"))
        << " s, over the runs that recovered. Errors of the segment from the onset to the end, completed runs.\n\n"
        << "| controller | survived | survival rate [95 % exact] | recovered | recovery_s (s) | max_deviation after (m) | "
           "mae after (m) |\n|---|---|---|---|---|---|---|\n";
      for (const auto& c : controllers) {
        const auto it = by_controller.find(c);
        if (it == by_controller.end()) continue;
        const auto& runs = it->second;
        std::size_t survived = 0, recovered = 0;
        std::vector<double> recovery;
        for (const RunRecord* r : runs) {
          if (k >= r->faults.size()) continue;
          survived += r->faults[k].survived;
          if (std::isfinite(r->faults[k].recovery_s)) {
            ++recovered;
            recovery.push_back(r->faults[k].recovery_s);
          }
        }
        const Proportion rate = clopperPearson95(survived, runs.size());
        o << "| " << c << " | " << survived << "/" << runs.size() << " | " << formatNumber(rate.rate, 3) << " ["
          << formatNumber(rate.lo, 3) << ", " << formatNumber(rate.hi, 3) << "] | " << recovered << "/" << runs.size() << " | "
          << cell(sampleStats(recovery)) << " | " << cell(sampleStats(completedValues(runs, fault, "max_deviation"))) << " | "
          << cell(sampleStats(completedValues(runs, fault, "mae"))) << " |\n";
      }
      o << "\n";
    }
    // A Monte Carlo: the first error metric against each drawn key, by quantile bins of the draws.
    std::vector<std::string> keys;
    for (const auto& r : records) {
      if (r.scenario != g.first || r.sweep_value != g.second) continue;
      for (const auto& p : r.parameters) {
        if (std::find(keys.begin(), keys.end(), p.key_path) == keys.end()) keys.push_back(p.key_path);
      }
    }
    for (const auto& key : keys) {
      auto drawOf = [&key](const RunRecord& r) {
        for (const auto& p : r.parameters) {
          if (p.key_path == key) return p.value;
        }
        return std::nan("");
      };
      std::vector<double> draws;
      for (const auto& [c, runs] : by_controller) {
        for (const RunRecord* r : runs) {
          if (std::isfinite(drawOf(*r))) draws.push_back(drawOf(*r));
        }
      }
      const std::vector<DrawBin> bins = drawBins(draws);
      if (bins.size() < 2) continue;
      o << "### `" << binned_metric << "` against the draw of `" << key << "` — scenario `" << g.first << "`" << point
        << "\n\nCells: mean [95 % t-interval] (completed runs) of the whole flight's `" << binned_metric << "` ("
        << unitOf(binned_metric) << ") over the seeds whose draw falls in the column's range (quartiles of the draws, "
           "or one column per value when at most 4 are drawn).\n\n| controller |";
      for (const auto& b : bins) {
        o << " " << (b.single ? formatNumber(b.lo, 4) : "[" + formatNumber(b.lo, 4) + ", " + formatNumber(b.hi, 4) + "]")
          << " |";
      }
      o << "\n|---|";
      for (std::size_t i = 0; i < bins.size(); ++i) o << "---|";
      o << "\n";
      for (const auto& c : controllers) {
        const auto it = by_controller.find(c);
        if (it == by_controller.end()) continue;
        o << "| " << c << " |";
        for (const auto& b : bins) {
          std::vector<const RunRecord*> in;
          for (const RunRecord* r : it->second) {
            const double x = drawOf(*r);
            if (x >= b.lo && x <= b.hi) in.push_back(r);
          }
          const MeanInterval mi = meanInterval95(completedValuesFinite(in, binned_metric));
          o << " " << (mi.n == 0 ? std::string("-")
                                 : formatNumber(mi.mean, 4) +
                                       (mi.n > 1 ? " [" + formatNumber(mi.mean - mi.half_width, 4) + ", " +
                                                       formatNumber(mi.mean + mi.half_width, 4) + "]"
                                                 : std::string()) +
                                       " (n = " + std::to_string(mi.n) + ")")
            << " |";
        }
        o << "\n";
      }
      o << "\n";
    }
  }
  return o.str();
}

std::string summaryCsv(const std::vector<RunRecord>& records, const std::vector<std::string>& sweep_keys) {
  const auto [groups, controllers] = groupsAndControllers(records);
  std::string out = "scenario,";
  for (const auto& k : sweep_keys) out += csvField(k) + ",";
  out += "controller,runs,completed,segment,metric,n,mean,std,ci95_lo,ci95_hi\n";
  const auto num = [](double x) { return std::isfinite(x) ? formatNumber(x, 17) : std::string("nan"); };
  for (const auto& g : groups) {
    for (const auto& c : controllers) {
      std::vector<const RunRecord*> runs;
      for (const auto& r : records) {
        if (r.scenario == g.first && r.sweep_value == g.second && r.controller == c) runs.push_back(&r);
      }
      if (runs.empty()) continue;
      const std::size_t completed = static_cast<std::size_t>(
          std::count_if(runs.begin(), runs.end(), [](const RunRecord* r) { return r->status == RunStatus::kCompleted; }));
      std::string lead = csvField(g.first) + ",";
      for (std::size_t k = 0; k < sweep_keys.size(); ++k) {
        lead += csvField(k < runs.front()->point_values.size() ? runs.front()->point_values[k] : "") + ",";
      }
      lead += csvField(c) + "," + std::to_string(runs.size()) + "," + std::to_string(completed) + ",";
      const auto row = [&](const std::string& segment, const std::string& metric, std::size_t n, double mean, double sd,
                           double lo, double hi) {
        out += lead + csvField(segment) + "," + metric + "," + std::to_string(n) + "," + num(mean) + "," + num(sd) + "," +
               num(lo) + "," + num(hi) + "\n";
      };
      // Every segment of the first run (whole, the trajectory's, each fault's), every metric.
      for (const auto& seg : runs.front()->metrics) {
        for (const auto& d : reportedMetricDefinitions()) {
          std::vector<double> v;
          for (const double x : completedValues(runs, seg.segment, d.name)) {
            if (std::isfinite(x)) v.push_back(x);
          }
          const MeanInterval mi = meanInterval95(v);
          row(seg.segment, d.name, mi.n, mi.mean, mi.std, mi.mean - mi.half_width, mi.mean + mi.half_width);
        }
      }
      // The controller's internal signals at the end of the run (final_internals, e.g. ann_pd's
      // alpha_x), by the names of the first run that has them, over the completed runs: segment
      // `final_internals`, metric the signal's name.
      const RunRecord* named = nullptr;
      for (const RunRecord* r : runs) {
        if (!r->final_internals.empty()) {
          named = r;
          break;
        }
      }
      if (named) {
        for (const auto& signal : named->final_internals) {
          const std::string& name = signal.first;
          std::vector<double> v;
          for (const RunRecord* r : runs) {
            if (r->status != RunStatus::kCompleted) continue;
            for (const auto& [n, x] : r->final_internals) {
              if (n == name && std::isfinite(x)) v.push_back(x);
            }
          }
          const MeanInterval mi = meanInterval95(v);
          row("final_internals", csvField(name), mi.n, mi.mean, mi.std, mi.mean - mi.half_width, mi.mean + mi.half_width);
        }
      }
      // Each fault's survival rate (exact interval over every run) and recovery (the runs that recovered).
      for (std::size_t k = 0; k < runs.front()->faults.size(); ++k) {
        const std::string& name = runs.front()->faults[k].name;
        std::size_t survived = 0;
        std::vector<double> recovery;
        for (const RunRecord* r : runs) {
          if (k >= r->faults.size()) continue;
          survived += r->faults[k].survived;
          if (std::isfinite(r->faults[k].recovery_s)) recovery.push_back(r->faults[k].recovery_s);
        }
        const Proportion p = clopperPearson95(survived, runs.size());
        row(name, "survived", runs.size(), p.rate, std::nan(""), p.lo, p.hi);
        const MeanInterval mi = meanInterval95(recovery);
        row(name, "recovery_s", mi.n, mi.mean, mi.std, mi.mean - mi.half_width, mi.mean + mi.half_width);
      }
    }
  }
  return out;
}

std::string sweepTableMarkdown(const std::vector<RunRecord>& records, const std::vector<std::string>& sweep_keys) {
  std::vector<std::string> points, controllers;
  std::vector<std::vector<std::string>> point_values;
  std::string scenario;
  for (const auto& r : records) {
    if (std::find(points.begin(), points.end(), r.sweep_value) == points.end()) {
      points.push_back(r.sweep_value);
      point_values.push_back(r.point_values);
    }
    if (std::find(controllers.begin(), controllers.end(), r.controller) == controllers.end()) {
      controllers.push_back(r.controller);
    }
    scenario = r.scenario;
  }
  // The paper's sweep of this key (Table I for the ANN's neuron count), if it has one.
  const PaperSweep* paper_sweep = nullptr;
  for (const auto& ps : paperData().sweeps) {
    if (sweep_keys.size() == 1 && ps.key == sweep_keys.front()) paper_sweep = &ps;
  }
  const bool table1 = paper_sweep != nullptr;
  std::string keys_text;
  for (std::size_t k = 0; k < sweep_keys.size(); ++k) keys_text += (k ? "`, `" : "") + sweep_keys[k];
  std::ostringstream o;
  o << "### Sweep of `" << keys_text << "` on scenario `" << scenario << "`"
    << (table1 ? " (the paper's " + paper_sweep->title + ")" : std::string()) << "\n\n";
  o << "Cells: mean ± std [95 % interval] over seeds of the whole flight. Error columns: `contour` (mean distance "
       "to the reference path) and `euclidean` (mean |p - p_ref(t)|). Time: median over seeds of the measured "
       "wall time per position-controller update on this machine (not deterministic; the paper timed one ANN loop "
       "on an Odroid XU4).\n\n";
  o << "|";
  for (const auto& k : sweep_keys) o << " " << k << " |";
  o << (sweep_keys.size() > 1 ? " point |" : "") << " controller | contour (m) | euclidean (m) | time per update (ms) |";
  if (table1) o << " paper time (ms) | paper error (m) |";
  o << "\n|";
  for (std::size_t k = 0; k < sweep_keys.size() + (sweep_keys.size() > 1 ? 1 : 0); ++k) o << "---|";
  o << "---|---|---|---|" << (table1 ? "---|---|" : "") << "\n";
  for (std::size_t p = 0; p < points.size(); ++p) {
    const std::string& v = points[p];
    for (const auto& c : controllers) {
      std::vector<double> times;
      for (const auto& r : records) {
        if (r.sweep_value == v && r.controller == c) times.push_back(r.controller_ms_per_update);
      }
      o << "|";
      for (std::size_t k = 0; k < sweep_keys.size(); ++k) {
        o << " " << (k < point_values[p].size() ? point_values[p][k] : "") << " |";
      }
      if (sweep_keys.size() > 1) o << " " << v << " |";
      o << " " << c << " | " << cell(sampleStats(valuesOf(records, scenario, c, "contour", v, true)))
        << " | " << cell(sampleStats(valuesOf(records, scenario, c, "euclidean", v, true))) << " | "
        << formatNumber(median(times), 3) << " |";
      if (table1) {
        const PaperSweepRow* row = nullptr;
        for (const auto& pr : paper_sweep->rows) {
          if (!point_values[p].empty() && pr.value == point_values[p].front()) row = &pr;
        }
        if (row && c == paper_sweep->controller) {
          o << " " << formatNumber(row->time_ms, 3) << " | " << formatNumber(row->error_m, 3) << " |";
        } else {
          o << " - | - |";
        }
      }
      o << "\n";
    }
  }
  return o.str();
}

std::string pairsCsv(const std::vector<RunRecord>& records) {
  const auto [groups, controllers] = groupsAndControllers(records);
  std::string out = "scenario,point,controller_a,controller_b,metric,n,mean_diff,ci95_lo,ci95_hi,wilcoxon_p\n";
  const auto num = [](double x) { return std::isfinite(x) ? formatNumber(x, 17) : std::string("nan"); };
  for (const auto& g : groups) {
    std::vector<std::map<std::uint64_t, const Metrics*>> by_seed;
    for (const auto& c : controllers) {
      std::map<std::uint64_t, const Metrics*> m;
      for (const auto& r : records) {
        if (r.scenario == g.first && r.sweep_value == g.second && r.controller == c && r.status == RunStatus::kCompleted &&
            !r.metrics.empty()) {
          m[r.seed] = &r.metrics.front().m;
        }
      }
      by_seed.push_back(std::move(m));
    }
    for (std::size_t a = 0; a < controllers.size(); ++a) {
      for (std::size_t b = a + 1; b < controllers.size(); ++b) {
        for (const auto& d : reportedMetricDefinitions()) {
          if (d.name == "samples" || d.name == "duration") continue;
          std::vector<double> diff;
          for (const auto& [seed, m] : by_seed[a]) {
            const auto it = by_seed[b].find(seed);
            if (it == by_seed[b].end()) continue;
            const double x = metricValue(*m, d.name) - metricValue(*it->second, d.name);
            if (std::isfinite(x)) diff.push_back(x);
          }
          if (diff.empty()) continue;
          const MeanInterval mi = meanInterval95(diff);
          const WilcoxonResult w = wilcoxonSignedRank(diff);
          out += csvField(g.first) + "," + csvField(g.second) + "," + csvField(controllers[a]) + "," +
                 csvField(controllers[b]) + "," + d.name + "," + std::to_string(diff.size()) + "," + num(mi.mean) + "," +
                 num(mi.mean - mi.half_width) + "," + num(mi.mean + mi.half_width) + "," + num(w.p_two_sided) + "\n";
        }
      }
    }
  }
  return out;
}

std::string pairedComparisonsMarkdown(const std::vector<RunRecord>& records) {
  const auto [groups, controllers] = groupsAndControllers(records);
  /// seed -> whole-flight metrics of the completed runs of one group and controller.
  auto bySeed = [&](const std::pair<std::string, std::string>& g, const std::string& c) {
    std::map<std::uint64_t, const Metrics*> out;
    for (const auto& r : records) {
      if (r.scenario == g.first && r.sweep_value == g.second && r.controller == c && r.status == RunStatus::kCompleted &&
          !r.metrics.empty()) {
        out[r.seed] = &r.metrics.front().m;
      }
    }
    return out;
  };
  std::ostringstream o;
  for (const auto& g : groups) {
    std::ostringstream rows;
    for (std::size_t a = 0; a < controllers.size(); ++a) {
      const auto ma = bySeed(g, controllers[a]);
      for (std::size_t b = a + 1; b < controllers.size(); ++b) {
        const auto mb = bySeed(g, controllers[b]);
        for (const auto& d : metricDefinitions()) {
          if (!isErrorMetric(d)) continue;
          std::vector<double> diff;
          for (const auto& [seed, m] : ma) {
            const auto it = mb.find(seed);
            if (it == mb.end()) continue;
            const double x = metricValue(*m, d.name) - metricValue(*it->second, d.name);
            if (std::isfinite(x)) diff.push_back(x);
          }
          if (diff.empty()) continue;
          const MeanInterval mi = meanInterval95(diff);
          const WilcoxonResult w = wilcoxonSignedRank(diff);
          rows << "| " << controllers[a] << " − " << controllers[b] << " | " << d.name << " | " << diff.size() << " | "
               << formatNumber(mi.mean, 4);
          if (diff.size() > 1) {
            rows << " [" << formatNumber(mi.mean - mi.half_width, 4) << ", " << formatNumber(mi.mean + mi.half_width, 4) << "]";
          }
          rows << " | " << formatNumber(w.p_two_sided, 3) << " |\n";
        }
      }
    }
    if (rows.str().empty()) continue;
    o << "### Paired comparisons — scenario `" << g.first << "`" << (g.second.empty() ? "" : ", point " + g.second)
      << "\n\nPer seed, A − B of the whole-flight error metric (m; negative: A is better), over the seeds both "
         "completed: mean [95 % t-interval] and the exact two-sided Wilcoxon signed-rank p (zero differences "
         "dropped; fewer than 6 seeds cannot reach p < 0.05).\n\n| A − B | metric | seeds | mean difference (m) "
         "[95 % interval] | Wilcoxon p |\n|---|---|---|---|---|\n"
      << rows.str() << "\n";
  }
  return o.str();
}

}  // namespace y6sim
