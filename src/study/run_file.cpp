#include "y6sim/study/run_file.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <yaml-cpp/yaml.h>

#include "y6sim/config/canonical.hpp"
#include "y6sim/study/metrics.hpp"

namespace fs = std::filesystem;

namespace y6sim {

std::string configHash(const std::string& canonical_scenario, const std::string& controller, std::uint64_t seed) {
  return fnv1aHex(canonical_scenario + "\ncontroller=" + controller + "\nseed=" + std::to_string(seed));
}

std::string batchHash(const std::string& command, const std::vector<std::string>& sweep_keys,
                      const std::vector<std::string>& config_hashes) {
  std::string text = command;
  for (const auto& k : sweep_keys) text += "\nkey=" + k;
  for (const auto& h : config_hashes) text += "\n" + h;
  return fnv1aHex(text);
}

namespace {

[[noreturn]] void bad(const std::string& path, const std::string& what) {
  throw std::runtime_error(path + ": not a complete y6sim run file: " + what);
}

YAML::Node need(const std::string& path, const YAML::Node& parent, const std::string& key) {
  const YAML::Node n = parent[key];
  if (!n) bad(path, "no '" + key + "'");
  return n;
}

template <class T>
T as(const std::string& path, const YAML::Node& parent, const std::string& key) {
  const YAML::Node n = need(path, parent, key);
  try {
    return n.as<T>();
  } catch (const YAML::Exception&) {
    bad(path, "'" + key + "' has the wrong type");
  }
}

/// How many of the reported metrics existed before mae_x/y/z, max_tangential_accel and the est_
/// metrics: files written earlier lack the later ones.
constexpr std::size_t kMetricsBeforeIssue10 = 11;

/// A metric value: a number, or null for NaN.
double number(const std::string& path, const YAML::Node& parent, const std::string& key) {
  const YAML::Node n = need(path, parent, key);
  if (n.IsNull()) return std::nan("");
  if (!n.IsScalar()) bad(path, "'" + key + "' is not a number");
  const std::string& text = n.Scalar();
  std::istringstream in(text);
  in.imbue(std::locale::classic());
  double v = 0.0;
  in >> v;
  if (in.fail() || !in.eof()) bad(path, "'" + key + "' is not a number, got '" + text + "'");
  return v;
}

std::vector<std::string> strings(const std::string& path, const YAML::Node& parent, const std::string& key) {
  const YAML::Node n = need(path, parent, key);
  if (!n.IsSequence()) bad(path, "'" + key + "' is not a list");
  std::vector<std::string> out;
  for (const auto& item : n) out.push_back(item.Scalar());
  return out;
}

RunStatus statusOf(const std::string& path, const std::string& text) {
  for (const RunStatus s : {RunStatus::kCompleted, RunStatus::kCrashed, RunStatus::kDiverged, RunStatus::kSolverError,
                            RunStatus::kControllerError, RunStatus::kFailed}) {
    if (text == toString(s)) return s;
  }
  bad(path, "unknown status '" + text + "'");
}

}  // namespace

RunFile readRunFile(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    bad(path, e.what());
  }
  if (!root.IsMap()) bad(path, "not a JSON object");
  RunFile f;
  RunRecord& r = f.record;
  f.version = as<std::string>(path, root, "y6sim_version");
  r.config_hash = as<std::string>(path, root, "config_hash");
  r.scenario = as<std::string>(path, root, "scenario");
  r.controller = as<std::string>(path, root, "controller");
  r.seed = as<std::uint64_t>(path, root, "seed");
  const YAML::Node info = root["controller_info"];
  if (info && info.IsMap() && info["external"]) {  // an external controller: what merge's manifest lists
    r.controller_external = as<std::string>(path, info, "external");
    const auto level = parseControlLevel(as<std::string>(path, info, "level"));
    const auto rate = parseControlRate(as<std::string>(path, info, "rate"));
    if (!level || !rate) bad(path, "'controller_info' has an unknown level or rate");
    r.controller_level = *level;
    r.controller_rate = *rate;
  }
  if (root["batch"]) {
    const YAML::Node b = root["batch"];
    f.has_batch = true;
    f.batch.command = as<std::string>(path, b, "command");
    r.run_index = as<std::size_t>(path, b, "run_index");
    f.batch.runs = as<std::size_t>(path, b, "runs");
    f.batch.hash = as<std::string>(path, b, "hash");
    f.batch.scenarios = strings(path, b, "scenarios");
    f.batch.controllers = strings(path, b, "controllers");
    f.batch.sweep_keys = strings(path, b, "sweep_keys");
    f.batch.sweep_scenario = as<std::string>(path, b, "sweep_scenario");
    f.batch.version = f.version;
  }
  if (root["sweep_point"]) {
    r.sweep_value = as<std::string>(path, root, "sweep_point");
    const YAML::Node values = need(path, root, "sweep_values");
    if (!values.IsMap()) bad(path, "'sweep_values' is not an object");
    if (f.has_batch) {
      for (const auto& k : f.batch.sweep_keys) r.point_values.push_back(as<std::string>(path, values, k));
    } else {
      for (const auto& kv : values) r.point_values.push_back(kv.second.Scalar());
    }
  }
  r.status = statusOf(path, as<std::string>(path, root, "status"));
  r.message = as<std::string>(path, root, "message");
  r.end_time_s = number(path, root, "end_time_s");
  const YAML::Node integ = need(path, root, "integrator");
  r.integrator_stats.steps = as<decltype(r.integrator_stats.steps)>(path, integ, "steps");
  r.integrator_stats.rhs_evals = as<decltype(r.integrator_stats.rhs_evals)>(path, integ, "rhs_evals");
  r.integrator_stats.resets = as<decltype(r.integrator_stats.resets)>(path, integ, "resets");
  r.metrics_start_s = number(path, root, "metrics_start_s");
  if (root["parameters"]) {
    const YAML::Node params = root["parameters"];
    if (!params.IsMap()) bad(path, "'parameters' is not an object");
    for (const auto& kv : params) {  // yaml-cpp keeps the file's key order
      const std::string key = kv.first.Scalar();
      r.parameters.push_back({key, number(path, params, key)});
    }
    if (root["controllers_know"]) r.controllers_know = as<std::string>(path, root, "controllers_know");
  }
  if (root["faults"]) {
    const YAML::Node faults = root["faults"];
    if (!faults.IsSequence()) bad(path, "'faults' is not a list");
    for (const auto& f : faults) {
      if (!f.IsMap()) bad(path, "an entry of 'faults' is not an object");
      FaultSpec spec;
      FaultOutcome out;
      spec.name = out.name = as<std::string>(path, f, "name");
      spec.target = as<std::string>(path, f, "target");
      spec.mode = as<std::string>(path, f, "mode");
      spec.description = as<std::string>(path, f, "description");
      spec.start_s = number(path, f, "t_s");
      spec.end_s = number(path, f, "end_s");
      if (std::isnan(spec.end_s)) spec.end_s = std::numeric_limits<double>::infinity();  // null: to the end
      spec.recovery_band_m = number(path, f, "recovery_band_m");
      spec.recovery_hold_s = number(path, f, "recovery_hold_s");
      out.survived = as<bool>(path, f, "survived");
      out.recovery_s = number(path, f, "recovery_s");
      r.fault_specs.push_back(spec);
      r.faults.push_back(out);
    }
  }
  for (const auto& seg : need(path, root, "trajectory_segments")) {
    TrajectorySegment t;
    t.name = as<std::string>(path, seg, "name");
    t.t_start_s = number(path, seg, "t_start_s");
    t.t_end_s = number(path, seg, "t_end_s");
    r.segments.push_back(t);
  }
  const YAML::Node segments = need(path, root, "segments");
  if (!segments.IsSequence()) bad(path, "'segments' is not a list");
  for (const auto& seg : segments) {
    SegmentMetrics s;
    s.segment = as<std::string>(path, seg, "segment");
    // The metrics added by issue 10 (after the first 11: mae_x/y/z, max_tangential_accel, est_*)
    // read as NaN from a file written before them.
    const auto& defs = reportedMetricDefinitions();
    for (std::size_t i = 0; i < defs.size(); ++i) {
      const std::string& name = defs[i].name;
      const bool optional = i >= kMetricsBeforeIssue10;
      setMetricValue(s.m, name, optional && !seg[name] ? std::nan("") : number(path, seg, name));
    }
    r.metrics.push_back(s);
  }
  r.finished = true;
  return f;
}

std::vector<std::string> runFilesUnder(const std::string& dir) {
  std::vector<std::string> out;
  const fs::path runs = fs::path(dir) / "runs";
  std::error_code ec;
  if (!fs::is_directory(runs, ec)) return out;
  for (fs::recursive_directory_iterator it(runs, ec), end; it != end && !ec; it.increment(ec)) {
    if (it->is_regular_file(ec) && it->path().extension() == ".json") out.push_back(it->path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

namespace {
/// A whole number written in decimal (optionally negative), or nullopt.
bool wholeNumber(const std::string& text, long long& out) {
  if (text.empty() || text.size() > 18) return false;
  const std::size_t start = text[0] == '-' ? 1 : 0;
  if (start == text.size() || text.find_first_not_of("0123456789", start) != std::string::npos) return false;
  out = std::stoll(text);
  return true;
}
}  // namespace

Shard parseShard(const std::string& text) {
  const std::size_t slash = text.find('/');
  long long k = 0, n = 0;
  if (slash == std::string::npos || !wholeNumber(text.substr(0, slash), k) || !wholeNumber(text.substr(slash + 1), n)) {
    throw std::invalid_argument("--shard: expected K/N with whole numbers, got '" + text + "'");
  }
  if (n < 1 || k < 1 || k > n) {
    throw std::invalid_argument("--shard: K must be a whole number in 1..N, got '" + text + "'");
  }
  return {static_cast<std::size_t>(k), static_cast<std::size_t>(n)};
}

Shard shardFromSlurm(const std::function<const char*(const char*)>& env) {
  const char* id = env("SLURM_ARRAY_TASK_ID");
  if (!id) return {};
  auto read = [&](const char* name, const char* fallback) {
    const char* v = env(name);
    if (!v) v = fallback;
    long long x = 0;
    if (!v) throw std::invalid_argument(std::string("SLURM_ARRAY_TASK_ID is set but ") + name + " is not");
    if (!wholeNumber(v, x)) throw std::invalid_argument(std::string(name) + ": expected a whole number, got '" + v + "'");
    return x;
  };
  const long long task = read("SLURM_ARRAY_TASK_ID", nullptr), min = read("SLURM_ARRAY_TASK_MIN", nullptr);
  const long long step = read("SLURM_ARRAY_TASK_STEP", "1"), count = read("SLURM_ARRAY_TASK_COUNT", nullptr);
  const std::string from = "shard from Slurm (SLURM_ARRAY_TASK_ID=" + std::to_string(task) + ", MIN=" +
                           std::to_string(min) + ", STEP=" + std::to_string(step) + ", COUNT=" + std::to_string(count) + ")";
  if (step < 1 || count < 1) throw std::invalid_argument(from + ": STEP and COUNT must be at least 1");
  if ((task - min) % step != 0) throw std::invalid_argument(from + ": K = (ID - MIN) / STEP + 1 is not a whole number");
  const long long k = (task - min) / step + 1;
  if (k < 1 || k > count) {
    throw std::invalid_argument(from + ": K = " + std::to_string(k) + " is not in 1.." + std::to_string(count));
  }
  return {static_cast<std::size_t>(k), static_cast<std::size_t>(count)};
}

}  // namespace y6sim
