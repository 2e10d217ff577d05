#include "y6sim/study/run_file.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <stdexcept>
#include <nlohmann/json.hpp>

#include "study/json_file.hpp"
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

using Json = nlohmann::ordered_json;  // keeps the file's key order (parameters, sweep_values)

[[noreturn]] void bad(const std::string& path, const std::string& what, const std::string& kind = "run file") {
  throw std::runtime_error(path + ": not a complete y6sim " + kind + ": " + what);
}

/// A key as messages show it: at most 80 characters.
std::string shown(const std::string& key) { return key.size() <= 80 ? key : key.substr(0, 80) + "..."; }

const Json& need(const std::string& path, const Json& parent, const std::string& key) {
  const auto it = parent.find(key);
  if (it == parent.end()) bad(path, "no '" + key + "'");
  return *it;
}

const Json* find(const Json& parent, const std::string& key) {
  const auto it = parent.find(key);
  return it == parent.end() ? nullptr : &*it;
}

std::string text(const std::string& path, const Json& parent, const std::string& key) {
  const Json& n = need(path, parent, key);
  if (!n.is_string()) bad(path, "'" + key + "' has the wrong type (a string is expected)");
  return n.get<std::string>();
}

bool flag(const std::string& path, const Json& parent, const std::string& key) {
  const Json& n = need(path, parent, key);
  if (!n.is_boolean()) bad(path, "'" + key + "' has the wrong type (true or false is expected)");
  return n.get<bool>();
}

/// A whole number in [0, max].
std::uint64_t count(const std::string& path, const Json& parent, const std::string& key,
                    std::uint64_t max = std::numeric_limits<std::uint64_t>::max()) {
  const Json& n = need(path, parent, key);
  if (!n.is_number_unsigned()) bad(path, "'" + key + "' has the wrong type (a whole number >= 0 is expected)");
  const std::uint64_t v = n.get<std::uint64_t>();
  if (v > max) bad(path, "'" + key + "' is out of range (at most " + std::to_string(max) + ")");
  return v;
}

/// A metric value: a number, or null for NaN.
double numberOf(const std::string& path, const Json& n, const std::string& key) {
  if (n.is_null()) return std::nan("");
  if (!n.is_number()) bad(path, "'" + shown(key) + "' is not a number");
  return n.get<double>();
}
double number(const std::string& path, const Json& parent, const std::string& key) {
  return numberOf(path, need(path, parent, key), key);
}

const Json& object(const std::string& path, const Json& parent, const std::string& key) {
  const Json& n = need(path, parent, key);
  if (!n.is_object()) bad(path, "'" + key + "' is not an object");
  return n;
}

/// A list of at most `max` entries.
const Json& list(const std::string& path, const Json& parent, const std::string& key, std::size_t max) {
  const Json& n = need(path, parent, key);
  if (!n.is_array()) bad(path, "'" + key + "' is not a list");
  if (n.size() > max) bad(path, "'" + key + "' has " + std::to_string(n.size()) + " entries, at most " + std::to_string(max));
  return n;
}

std::vector<std::string> strings(const std::string& path, const Json& parent, const std::string& key) {
  std::vector<std::string> out;
  for (const Json& item : list(path, parent, key, kRunFileMaxEntries)) {
    if (!item.is_string()) bad(path, "an entry of '" + key + "' is not a string");
    out.push_back(item.get<std::string>());
  }
  return out;
}

RunStatus statusOf(const std::string& path, const std::string& text) {
  if (const RunStatus* s = parseRunStatus(text)) return *s;
  std::string known;
  for (const RunStatus s : allRunStatuses()) known += (known.empty() ? "" : ", ") + std::string(toString(s));
  bad(path, "unknown status '" + shown(text) + "' (one of " + known + ")");
}

/// The file's bytes: a regular file (a FIFO or a device would block or never end) of at most
/// kRunFileMaxBytes, checked before reading and while reading.
std::string readBounded(const std::string& path, const std::string& kind) {
  const auto bad = [&kind](const std::string& p, const std::string& what) { y6sim::bad(p, what, kind); };
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) bad(path, "cannot be read (no such file)");
  if (!fs::is_regular_file(st)) bad(path, "not a regular file");
  const std::uintmax_t size = fs::file_size(path, ec);
  const std::string too_big = "larger than " + std::to_string(kRunFileMaxBytes) + " bytes";
  if (!ec && size > kRunFileMaxBytes) bad(path, too_big);
  std::ifstream in(path, std::ios::binary);
  if (!in) bad(path, "cannot be read");
  std::string bytes;
  std::array<char, 65536> buf{};
  while (in) {
    in.read(buf.data(), buf.size());
    bytes.append(buf.data(), static_cast<std::size_t>(in.gcount()));
    if (bytes.size() > kRunFileMaxBytes) bad(path, too_big);  // grew since the check
  }
  if (in.bad()) bad(path, "cannot be read");
  return bytes;
}

/// A first pass over the text that builds nothing (nlohmann's SAX interface): nesting at most
/// kRunFileMaxDepth deep, at most kRunFileMaxValues values, no key twice in one object. Only
/// then is the text parsed into a tree. (A parser callback would do the same in one pass, but
/// nlohmann 3.11's callback parser walks the parent at each object's end: quadratic in a list
/// of objects.)
struct BoundsCheck {
  std::size_t depth = 0, values = 0;
  std::vector<std::set<std::string>> keys;  // of each open object
  std::vector<bool> in_object;  // of each open object or list: which it is
  std::vector<std::size_t> entries;  // of each open list: its entries so far
  std::string problem;

  bool value() {
    if (++values > kRunFileMaxValues) {
      problem = "more than " + std::to_string(kRunFileMaxValues) + " values";
      return false;
    }
    if (!in_object.empty() && !in_object.back() && ++entries.back() > kRunFileMaxEntries) {
      problem = "a list of more than " + std::to_string(kRunFileMaxEntries) + " entries";
      return false;
    }
    return true;
  }
  bool open(bool object) {
    if (!value()) return false;
    if (++depth > static_cast<std::size_t>(kRunFileMaxDepth)) {
      problem = "nested more than " + std::to_string(kRunFileMaxDepth) + " deep";
      return false;
    }
    in_object.push_back(object);
    if (object) {
      keys.emplace_back();
    } else {
      entries.push_back(0);
    }
    return true;
  }
  bool close() {
    --depth;
    if (in_object.back()) {
      keys.pop_back();
    } else {
      entries.pop_back();
    }
    in_object.pop_back();
    return true;
  }
  bool null() { return value(); }
  bool boolean(bool) { return value(); }
  bool number_integer(Json::number_integer_t) { return value(); }
  bool number_unsigned(Json::number_unsigned_t) { return value(); }
  bool number_float(Json::number_float_t, const std::string&) { return value(); }
  bool string(std::string&) { return value(); }
  bool binary(Json::binary_t&) { return value(); }
  bool start_object(std::size_t) { return open(true); }
  bool end_object() { return close(); }
  bool start_array(std::size_t) { return open(false); }
  bool end_array() { return close(); }
  bool key(std::string& k) {
    if (!keys.back().insert(k).second) {
      problem = "the key '" + shown(k) + "' twice in one object";
      return false;
    }
    if (keys.back().size() > kRunFileMaxKeys) {  // the tree's objects keep their order: a linear search per key
      problem = "an object of more than " + std::to_string(kRunFileMaxKeys) + " keys";
      return false;
    }
    return true;
  }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception& e) {
    problem = std::string("not valid JSON (") + e.what() + ")";
    return false;
  }
};

Json parseBounded(const std::string& path, const std::string& bytes, const std::string& kind) {
  BoundsCheck check;
  if (!Json::sax_parse(bytes, &check)) bad(path, check.problem.empty() ? "not valid JSON" : check.problem, kind);
  try {
    return Json::parse(bytes);
  } catch (const Json::exception& e) {
    bad(path, std::string("not valid JSON (") + e.what() + ")", kind);
  }
}

}  // namespace

nlohmann::ordered_json readJsonFile(const std::string& path, const std::string& what) {
  return parseBounded(path, readBounded(path, what), what);
}

ManifestFile readManifestFile(const std::string& path) {
  const Json root = readJsonFile(path, "manifest");
  const auto wrong = [&path](const std::string& what) { bad(path, what, "manifest"); };
  if (!root.is_object()) wrong("not a JSON object");
  ManifestFile m;
  if (const Json* rep = find(root, "reproduce")) {
    if (!rep->is_object()) wrong("'reproduce' is not an object");
    m.has_reproduce = true;
    m.reproduce = *rep;
  }
  if (const Json* inv = find(root, "invocation")) {
    if (!inv->is_object() && !inv->is_null()) wrong("'invocation' is not an object");
    m.invocation_json = inv->dump();
    if (inv->is_object()) {
      if (const Json* shard = find(*inv, "shard")) {
        if (!shard->is_string() && !shard->is_null()) wrong("'invocation' has a 'shard' that is not a string");
        if (shard->is_string()) m.shard = shard->get<std::string>();
      }
    }
  }
  return m;
}

RunFile readRunFile(const std::string& path) {
  const Json root = readJsonFile(path, "run file");
  if (!root.is_object()) bad(path, "not a JSON object");
  RunFile f;
  RunRecord& r = f.record;
  f.version = text(path, root, "y6sim_version");
  if (find(root, "y6sim_build")) f.build = text(path, root, "y6sim_build");
  r.config_hash = text(path, root, "config_hash");
  r.scenario = text(path, root, "scenario");
  r.controller = text(path, root, "controller");
  r.seed = count(path, root, "seed");
  const Json* info = find(root, "controller_info");
  if (info && info->is_object() && find(*info, "external")) {  // an external controller: what merge's manifest lists
    r.controller_external = text(path, *info, "external");
    const auto level = parseControlLevel(text(path, *info, "level"));
    const auto rate = parseControlRate(text(path, *info, "rate"));
    if (!level || !rate) bad(path, "'controller_info' has an unknown level or rate");
    r.controller_level = *level;
    r.controller_rate = *rate;
    if (find(*info, "external_hash")) r.controller_external_hash = text(path, *info, "external_hash");
  }
  if (find(root, "batch")) {
    const Json& b = object(path, root, "batch");
    f.has_batch = true;
    f.batch.command = text(path, b, "command");
    f.batch.runs = count(path, b, "runs", std::numeric_limits<std::size_t>::max());
    r.run_index = count(path, b, "run_index", std::numeric_limits<std::size_t>::max());
    f.batch.hash = text(path, b, "hash");
    f.batch.scenarios = strings(path, b, "scenarios");
    f.batch.controllers = strings(path, b, "controllers");
    f.batch.sweep_keys = strings(path, b, "sweep_keys");
    if (f.batch.sweep_keys.size() > kRunFileMaxKeys) bad(path, "'sweep_keys' names more keys than an object holds");
    const std::set<std::string> distinct(f.batch.sweep_keys.begin(), f.batch.sweep_keys.end());
    if (distinct.size() != f.batch.sweep_keys.size()) bad(path, "'sweep_keys' names a key twice");
    f.batch.sweep_scenario = text(path, b, "sweep_scenario");
    f.batch.version = f.version;
  }
  if (find(root, "sweep_point")) {
    r.sweep_value = text(path, root, "sweep_point");
    const Json& values = object(path, root, "sweep_values");
    if (f.has_batch) {
      for (const auto& k : f.batch.sweep_keys) r.point_values.push_back(text(path, values, k));  // <= kRunFileMaxKeys
    } else {
      for (const auto& kv : values.items()) {
        if (!kv.value().is_string()) bad(path, "'" + shown(kv.key()) + "' has the wrong type (a string is expected)");
        r.point_values.push_back(kv.value().get<std::string>());
      }
    }
  }
  r.status = statusOf(path, text(path, root, "status"));
  r.message = text(path, root, "message");
  r.end_time_s = number(path, root, "end_time_s");
  const Json& integ = object(path, root, "integrator");
  constexpr auto kLong = static_cast<std::uint64_t>(std::numeric_limits<long>::max());
  r.integrator_stats.steps = static_cast<long>(count(path, integ, "steps", kLong));
  r.integrator_stats.rhs_evals = static_cast<long>(count(path, integ, "rhs_evals", kLong));
  r.integrator_stats.resets = static_cast<long>(count(path, integ, "resets", kLong));
  r.metrics_start_s = number(path, root, "metrics_start_s");
  if (find(root, "final_internals")) {  // absent: a controller without internals, or a file from before
    const Json& internals = object(path, root, "final_internals");
    for (const auto& kv : internals.items()) r.final_internals.emplace_back(kv.key(), numberOf(path, kv.value(), kv.key()));
  }
  if (find(root, "parameters")) {
    const Json& params = object(path, root, "parameters");
    for (const auto& kv : params.items()) r.parameters.push_back({kv.key(), numberOf(path, kv.value(), kv.key())});
    if (find(root, "controllers_know")) r.controllers_know = text(path, root, "controllers_know");
  }
  if (find(root, "faults")) {
    for (const Json& fault : list(path, root, "faults", kRunFileMaxEntries)) {
      if (!fault.is_object()) bad(path, "an entry of 'faults' is not an object");
      FaultSpec spec;
      FaultOutcome out;
      spec.name = out.name = text(path, fault, "name");
      spec.target = text(path, fault, "target");
      spec.mode = text(path, fault, "mode");
      spec.description = text(path, fault, "description");
      spec.start_s = number(path, fault, "t_s");
      spec.end_s = number(path, fault, "end_s");
      if (std::isnan(spec.end_s)) spec.end_s = std::numeric_limits<double>::infinity();  // null: to the end
      spec.recovery_band_m = number(path, fault, "recovery_band_m");
      spec.recovery_hold_s = number(path, fault, "recovery_hold_s");
      out.survived = flag(path, fault, "survived");
      out.recovery_s = number(path, fault, "recovery_s");
      r.fault_specs.push_back(spec);
      r.faults.push_back(out);
    }
  }
  for (const Json& seg : list(path, root, "trajectory_segments", kRunFileMaxEntries)) {
    if (!seg.is_object()) bad(path, "an entry of 'trajectory_segments' is not an object");
    TrajectorySegment t;
    t.name = text(path, seg, "name");
    t.t_start_s = number(path, seg, "t_start_s");
    t.t_end_s = number(path, seg, "t_end_s");
    r.segments.push_back(t);
  }
  for (const Json& seg : list(path, root, "segments", kRunFileMaxEntries)) {
    if (!seg.is_object()) bad(path, "an entry of 'segments' is not an object");
    SegmentMetrics s;
    s.segment = text(path, seg, "segment");
    // Each metric by its name; one the file lacks (written before the metric existed) reads as
    // NaN, as null does.
    for (const auto& d : reportedMetricDefinitions()) {
      const Json* v = find(seg, d.name);
      setMetricValue(s.m, d.name, v ? numberOf(path, *v, d.name) : std::nan(""));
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
