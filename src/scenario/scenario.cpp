#include "y6sim/scenario/scenario.hpp"

#include "y6sim/config/canonical.hpp"
#include "y6sim/control/loaders.hpp"

#include <algorithm>
#include <cstdint>
#include <cmath>
#include <filesystem>
#include <mutex>
#include <set>
#include <sstream>

#include "y6sim/model/number_format.hpp"
#include "y6sim/scenario/loaders.hpp"
#include "y6sim/scenario/run_memory.hpp"
#include "y6sim/scenario/feasibility.hpp"
#include "y6sim/scenario/trajectory.hpp"

namespace y6sim {
namespace {

namespace fs = std::filesystem;

/// Records `file` as the origin of every key path under `node` (prefix `path`).
void recordOrigins(const YAML::Node& node, const std::string& path, const std::string& file, ConfigOrigins& o) {
  if (!path.empty()) o[path] = file;
  if (node.IsMap()) {
    for (const auto& kv : node) {
      const std::string k = kv.first.Scalar();
      recordOrigins(kv.second, path.empty() ? k : path + "." + k, file, o);
    }
  }
}

/// `value` at `path` replaces `old`: when `value` is a distribution, what a scale_normal in it
/// scales is the number beneath (or what lay beneath `old` when `old` was a distribution too).
void recordBeneath(const YAML::Node& value, const YAML::Node& old, const std::string& path, ValuesBeneath& beneath,
                   const ValuesBeneath* old_beneath) {
  if (!isDistributionMap(value) || beneath.count(path)) return;
  if (old.IsScalar()) {
    beneath[path] = YAML::Clone(old);  // a copy: a --set then assigns the new value through `old`
  } else if (old_beneath && isDistributionMap(old)) {
    if (const auto it = old_beneath->find(path); it != old_beneath->end()) beneath[path] = it->second;
  }
}

/// Merges `base` (from an include) under `top` (the including file): keys of `top` win, maps
/// merge recursively (a distribution replaces, as a number does). `top` is modified in place so
/// that its marks survive; keys only in `base` are linked in by reference (with their own marks).
void mergeUnder(YAML::Node top, const YAML::Node& base, const std::string& path, const ConfigOrigins& base_origins,
                ConfigOrigins& origins, const ValuesBeneath& base_beneath, ValuesBeneath& beneath) {
  for (const auto& kv : base) {
    const std::string k = kv.first.Scalar();
    const std::string p = path.empty() ? k : path + "." + k;
    const YAML::Node& const_top = top;
    YAML::Node mine = const_top[k];
    if (!mine) {
      top.force_insert(kv.first, kv.second);  // the key node too, so that it keeps its own mark
      for (auto it = base_origins.lower_bound(p); it != base_origins.end(); ++it) {
        if (it->first != p && it->first.compare(0, p.size() + 1, p + ".") != 0) break;
        origins[it->first] = it->second;
      }
      for (auto it = base_beneath.lower_bound(p); it != base_beneath.end(); ++it) {
        if (it->first != p && it->first.compare(0, p.size(), p) != 0) break;
        beneath.insert(*it);
      }
    } else if (mine.IsMap() && kv.second.IsMap() && !isDistributionMap(mine) && !isDistributionMap(kv.second)) {
      mergeUnder(mine, kv.second, p, base_origins, origins, base_beneath, beneath);
    } else {
      recordBeneath(mine, kv.second, p, beneath, &base_beneath);
    }
  }
}

/// One entry of an include list: the file as written, where (for messages) and its full path.
struct IncludeItem {
  std::string text;
  YAML::Mark mark;
  fs::path path;
  bool command_line = false;  ///< a --include FILE (messages say so)
};

void checkIncludeFile(const std::string& file, const IncludeItem& item) {
  std::error_code ec;
  const fs::file_status st = fs::status(item.path, ec);
  const std::string key = item.command_line ? "--include" : "include";
  const std::string got = "'" + item.text + "' (" + item.path.string() + ")";
  if (!fs::exists(st)) {
    if (item.command_line) throw ConfigError("--include " + item.text + ": file not found");
    throw ConfigError(formatConfigError(file, item.mark, key, "file not found", got));
  }
  if (!fs::is_regular_file(st)) {
    const std::string what = fs::is_directory(st) ? "is a directory, not a regular file" : "not a regular file";
    if (item.command_line) throw ConfigError("--include " + item.text + ": " + what);
    throw ConfigError(formatConfigError(file, item.mark, key, what, got));
  }
}

/// `extra`: the command line's --include files, merged as the last entries of this file's list.
MergedYaml loadRecursive(const std::string& path, std::vector<std::string>& stack,
                         const std::vector<std::string>& extra = {}) {
  const std::string canonical = fs::weakly_canonical(fs::path(path)).string();
  if (std::find(stack.begin(), stack.end(), canonical) != stack.end()) {
    throw ConfigError(path + ": include: circular include of " + canonical);
  }
  stack.push_back(canonical);
  MergedYaml out;
  out.root = loadYamlFile(path);
  if (out.root.IsNull()) out.root = YAML::Node(YAML::NodeType::Map);
  out.origins = std::make_shared<ConfigOrigins>();
  out.beneath = std::make_shared<ValuesBeneath>();
  if (!out.root.IsMap()) {
    throw ConfigError(formatConfigError(path, out.root.Mark(), "(top level)", "expected a map of keys",
                                        describeNode(out.root)));
  }
  recordOrigins(out.root, "", path, *out.origins);
  const YAML::Node& const_root = out.root;
  const YAML::Node includes = const_root["include"];
  std::vector<IncludeItem> items;
  if (includes) {
    std::vector<YAML::Node> nodes;
    if (includes.IsScalar()) {
      nodes.push_back(includes);
    } else if (includes.IsSequence()) {
      for (const auto& item : includes) nodes.push_back(item);
    } else {
      throw ConfigError(formatConfigError(path, includes.Mark(), "include", "expected a file name or a list of them",
                                          describeNode(includes)));
    }
    for (const auto& n : nodes) {
      if (!n.IsScalar()) {
        throw ConfigError(formatConfigError(path, n.Mark(), "include", "expected a file name", describeNode(n)));
      }
      items.push_back({n.Scalar(), n.Mark(), fs::path(path).parent_path() / n.Scalar(), false});
    }
    out.root.remove("include");
  }
  for (const auto& e : extra) items.push_back({e, YAML::Mark::null_mark(), fs::path(e), true});
  // Later includes override earlier ones; the including file overrides all.
  for (auto it = items.rbegin(); it != items.rend(); ++it) {
    checkIncludeFile(path, *it);
    const std::string target = fs::weakly_canonical(it->path).string();
    if (std::find(stack.begin(), stack.end(), target) != stack.end()) {
      if (it->command_line) throw ConfigError("--include " + it->text + ": circular include of " + target);
      throw ConfigError(formatConfigError(path, it->mark, "include", "circular include of " + target, "'" + it->text + "'"));
    }
    const MergedYaml sub = loadRecursive(it->path.string(), stack);
    mergeUnder(out.root, sub.root, "", *sub.origins, *out.origins, *sub.beneath, *out.beneath);
  }
  stack.pop_back();
  return out;
}

/// One step of a `--set` key path: a key, then any number of list indices (`elements[1]`).
struct PathStep {
  std::string key;
  std::vector<std::size_t> indices;
};

std::vector<PathStep> parseKeyPath(const std::string& key_path, const std::string& origin) {
  std::vector<PathStep> steps;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = key_path.find('.', start);
    const std::string part = key_path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    PathStep step;
    const std::size_t bracket = part.find('[');
    step.key = part.substr(0, bracket);
    if (step.key.empty()) throw ConfigError(origin + ": expected KEY.PATH with a name before every '.' and '['");
    std::size_t i = bracket;
    while (i != std::string::npos && i < part.size()) {
      const std::size_t close = part.find(']', i);
      const std::string digits = close == std::string::npos ? "" : part.substr(i + 1, close - i - 1);
      if (digits.empty() || digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos ||
          (digits.size() > 1 && digits[0] == '0')) {
        throw ConfigError(origin + ": '" + part + "': a list index is written [N] with N a whole number from 0");
      }
      step.indices.push_back(static_cast<std::size_t>(std::stoul(digits)));
      i = close + 1;
      if (i < part.size() && part[i] != '[') {
        throw ConfigError(origin + ": '" + part + "': expected '.' or '[' after ']'");
      }
    }
    steps.push_back(std::move(step));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return steps;
}

void applyOverride(MergedYaml& m, const ConfigOverride& o) {
  const std::string origin = o.option + " " + o.key_path + "=" + o.value;
  const YAML::Node value = loadYamlText(o.value, origin, o.key_path);
  // Walk the key path, creating maps as needed (unknown keys are caught by the strict reader);
  // a list index must name an existing element.
  const std::vector<PathStep> steps = parseKeyPath(o.key_path, origin);
  YAML::Node node;
  node.reset(m.root);
  std::string walked;
  for (std::size_t s = 0; s < steps.size(); ++s) {
    const PathStep& step = steps[s];
    const bool last_step = s + 1 == steps.size();
    walked += (walked.empty() ? "" : ".") + step.key;
    if (!node.IsMap()) throw ConfigError(origin + ": '" + walked + "': its parent is not a map");
    const YAML::Node& cnode = node;
    if (last_step && step.indices.empty()) {
      if (cnode[step.key]) recordBeneath(value, cnode[step.key], o.key_path, *m.beneath, nullptr);
      node[step.key] = value;
      break;
    }
    if (!cnode[step.key]) {
      if (!step.indices.empty()) throw ConfigError(origin + ": '" + walked + "': no such list to index");
      node[step.key] = YAML::Node(YAML::NodeType::Map);
      (*m.origins)[walked] = origin;  // a map the --set made: an unknown key there is the --set's
    }
    YAML::Node child = node[step.key];
    for (std::size_t k = 0; k < step.indices.size(); ++k) {
      const std::size_t idx = step.indices[k];
      if (!child.IsSequence()) throw ConfigError(origin + ": '" + walked + "' is not a list");
      if (idx >= child.size()) {
        throw ConfigError(origin + ": '" + walked + "[" + std::to_string(idx) + "]': index out of range (the list has " +
                          std::to_string(child.size()) + " elements)");
      }
      walked += "[" + std::to_string(idx) + "]";
      if (last_step && k + 1 == step.indices.size()) {
        recordBeneath(value, child[idx], o.key_path, *m.beneath, nullptr);
        child[idx] = value;
        break;
      }
      YAML::Node element = child[idx];
      child.reset(element);
    }
    if (last_step) break;
    if (!child.IsMap()) throw ConfigError(origin + ": '" + walked + "' is not a map");
    node.reset(child);  // rebind the handle (operator= would overwrite the node's content)
  }
  // The value replaces what was there: keys of the old subtree no longer name their files.
  for (auto it = m.origins->upper_bound(o.key_path); it != m.origins->end();) {
    const std::string& k = it->first;
    if (k.compare(0, o.key_path.size(), o.key_path) != 0) break;
    const char next = k.size() > o.key_path.size() ? k[o.key_path.size()] : '\0';
    it = (next == '.' || next == '[') ? m.origins->erase(it) : std::next(it);
  }
  (*m.origins)[o.key_path] = origin;
}

/// The flight must have a length, stay within kMaxFlight_s and kMaxPathLength_m, and keep every
/// reference point above the ground (z > 0 m). The reference is checked every 10 ms and at
/// every element's ends (lines between points are straight, so a corner below ground is found).
/// A check of the trajectory as a whole is reported at the `trajectory` block, or at a `--set`
/// of a key inside it when there is one (that is what changed the file's trajectory).
void checkFlight(ConfigMap& root, const ConfigOrigins& origins, const Trajectory& traj, double flown_s, double tick_s) {
  std::string set_origin;
  for (auto it = origins.lower_bound("trajectory"); it != origins.end() && it->first.rfind("trajectory", 0) == 0; ++it) {
    if (isCommandLineOrigin(it->second)) set_origin = it->second;
  }
  const std::vector<TrajectorySegment> segments = traj.segments();
  // The element `index` of a sequence written in the scenario (its map, for its line), else null.
  const auto elementNode = [&](std::size_t index) {
    const YAML::Node t = root.peek("trajectory");
    if (!t.IsMap()) return YAML::Node();
    const YAML::Node kind = t["kind"], elements = t["elements"];
    if (!kind.IsScalar() || kind.Scalar() != "sequence" || !elements.IsSequence() || elements.size() != segments.size() ||
        index >= elements.size()) {
      return YAML::Node();
    }
    return elements[index];
  };
  // Reported at the element concerned (`element`, when there is one), else at the trajectory.
  const auto failTrajectory = [&](const std::string& what, const std::string& got, std::size_t element = SIZE_MAX) {
    if (set_origin.empty()) {
      const YAML::Node e = element == SIZE_MAX ? YAML::Node() : elementNode(element);
      if (e.IsDefined() && e.IsMap()) root.failAt(e, "trajectory.elements[" + std::to_string(element) + "]", what, got);
      root.fail("trajectory", what, got);
    }
    throw ConfigError(formatConfigError(set_origin, YAML::Mark::null_mark(), "trajectory", what, got));
  };
  if (!(flown_s > 0.0)) failTrajectory("the flight must last longer than 0 s", numberText(flown_s) + " s");
  if (flown_s < tick_s) {
    const std::string what = "the flight must last at least one inner-loop tick (" + numberText(tick_s) + " s)";
    if (root.has("duration_s")) root.fail("duration_s", what, numberText(flown_s) + " s");
    failTrajectory(what, numberText(flown_s) + " s");
  }
  if (flown_s > kMaxFlight_s) {
    if (root.has("duration_s")) {
      root.fail("duration_s", "the flight must last at most " + numberText(kMaxFlight_s) + " s", numberText(flown_s) + " s");
    }
    std::size_t element = SIZE_MAX;  // the first element that ends past the bound
    for (std::size_t i = 0; i < segments.size() && element == SIZE_MAX; ++i) {
      if (segments[i].t_end_s > kMaxFlight_s) element = i;
    }
    failTrajectory("the flight must last at most " + numberText(kMaxFlight_s) + " s", numberText(flown_s) + " s", element);
  }
  if (traj.pathLength_m() > kMaxPathLength_m) {
    // The first element whose end lies beyond the bound along the path (sampled every 10 ms).
    std::size_t element = SIZE_MAX;
    double walked_m = 0.0;
    for (std::size_t i = 0; i < segments.size() && element == SIZE_MAX; ++i) {
      const double t0 = segments[i].t_start_s, t1 = std::min(segments[i].t_end_s, kMaxFlight_s);
      const auto steps = static_cast<long>(std::ceil((t1 - t0) / 0.01));
      Eigen::Vector3d last = traj.sample(t0).p_W;
      for (long k = 1; k <= steps; ++k) {
        const Eigen::Vector3d p = traj.sample(std::min(t1, t0 + static_cast<double>(k) * 0.01)).p_W;
        walked_m += (p - last).norm();
        last = p;
      }
      if (walked_m > kMaxPathLength_m) element = i;
    }
    failTrajectory("the reference path must be at most " + numberText(kMaxPathLength_m) + " m long",
                   numberText(traj.pathLength_m()) + " m", element);
  }
  std::vector<double> times;
  for (const auto& seg : segments) times.insert(times.end(), {seg.t_start_s, seg.t_end_s});
  const double step_s = 0.01;
  const auto n = static_cast<long>(std::ceil(flown_s / step_s));
  for (long k = 0; k <= n; ++k) times.push_back(std::min(flown_s, k * step_s));
  for (const double t : times) {
    if (t > flown_s) continue;
    const double z = traj.sample(t).p_W.z();
    if (z > 0.0) continue;
    std::string element;
    std::size_t index = SIZE_MAX;
    for (std::size_t i = 0; i < segments.size(); ++i) {
      if (t >= segments[i].t_start_s && t <= segments[i].t_end_s) {
        element = segments[i].name;
        index = i;
      }
    }
    failTrajectory("every reference point must be above the ground (z > 0 m)",
                   "z = " + numberText(z) + " m at t = " + numberText(t) + " s" + (element.empty() ? "" : " in '" + element + "'"),
                   index);
  }
}

/// ", a, b": the external controllers of a set, for messages after the registered names.
std::string externalNames(const ControllerSet& set) {
  std::string out;
  for (const auto& d : set.definitions) out += d.external.empty() ? "" : ", " + d.name;
  return out;
}

/// Reads the default altitude of the trajectory for the turbulence (its first point).
double trajectoryAltitude(const Trajectory& t) { return t.sample(0.0).p_W.z(); }

}  // namespace

void validateFragment(const std::string& path) {
  const MergedYaml merged = loadMergedYaml(path);
  ConfigMap root(merged.root, path, "", merged.origins);
  if (root.has("vehicle")) {
    ConfigMap v = root.map("vehicle");
    loadVehicle(v);
  }
  loadControllerSet(root);
  Scenario scratch;
  // Without a trajectory the turbulence altitude defaults to a nominal 10 m.
  loadEnvironmentBlocks(root, 10.0, scratch);
  if (root.has("metrics")) {
    ConfigMap mm = root.map("metrics");
    mm.inRange("sample_rate_hz", 1.0, scratch.setup.rates.inner_hz, scratch.metrics_rate_hz);
    mm.nonNegative("start_s", scratch.metrics_start_s);
    mm.finish();
  }
  root.finish();
}

std::string validateFile(const std::string& path, const std::vector<ConfigOverride>& overrides,
                         const std::vector<std::uint64_t>& seeds, const std::vector<std::string>& includes,
                         std::vector<std::string>* warnings) {
  const MergedYaml merged = loadMergedYaml(path, overrides, includes);
  const YAML::Node& root = merged.root;
  bool scenario = false;
  for (const char* key : {"trajectory", "name", "description", "controllers", "seed", "duration_s", "faults"}) {
    scenario = scenario || static_cast<bool>(root[key]);
  }
  if (scenario) {
    const Scenario sc = loadScenario(path, overrides, includes);
    for (const std::uint64_t seed : seeds) scenarioForSeed(sc, seed);
    if (warnings) {
      const FeasibilityReport f = checkFeasibility(*sc.setup.trajectory, sc.setup.vehicle);
      if (!f.feasible()) {
        warnings->push_back(path + ": warning: trajectory: " + f.firstViolation() + " (the reference is infeasible for the vehicle; y6sim trajectory check " + path + ")");
      }
    }
    std::ostringstream ok;
    ok << path << ": ok (scenario '" << sc.name << "', " << sc.setup.trajectory->duration_s() << " s";
    if (sc.random()) {
      ok << ", " << sc.parameters.size() << " random parameter" << (sc.parameters.size() == 1 ? "" : "s");
      if (!seeds.empty()) ok << " drawn for " << seeds.size() << " seed" << (seeds.size() == 1 ? "" : "s");
    }
    ok << ")";
    return ok.str();
  }
  if (!overrides.empty()) throw std::invalid_argument(path + ": --set applies to scenarios, not include fragments");
  if (!includes.empty()) throw std::invalid_argument(path + ": --include applies to scenarios, not include fragments");
  validateFragment(path);
  return path + ": ok (include fragment)";
}

ConfigOverride parseOverride(const std::string& text, const std::string& option) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw std::invalid_argument(option + ": expected KEY=VALUE (a dotted key path), got '" + text + "'");
  }
  return {text.substr(0, eq), text.substr(eq + 1), option};
}

MergedYaml loadMergedYaml(const std::string& path, const std::vector<ConfigOverride>& overrides,
                          const std::vector<std::string>& includes) {
  std::vector<std::string> stack;
  MergedYaml m = loadRecursive(path, stack, includes);
  for (const auto& o : overrides) applyOverride(m, o);
  return m;
}

struct ScenarioSource {
  std::string path;
  MergedYaml merged;
  /// The tree's distributions, parsed by the first read (at the nominal values) and only drawn
  /// from by the reads for each seed (config/distribution.hpp).
  std::shared_ptr<ParsedDistributions> distributions = std::make_shared<ParsedDistributions>();
  /// yaml-cpp trees are not safe to read from several threads at once: the reads for each seed
  /// (the loaders, which derive and check values from the draws) walk the tree under it.
  mutable std::mutex mutex;
};

namespace {

/// Reads a scenario from its merged tree; `draws` decides how distributions read.
Scenario readScenario(const std::string& path, const MergedYaml& merged, const std::shared_ptr<ParameterDraws>& draws) {
  draws->beneath = *merged.beneath;
  ConfigMap root(merged.root, path, "", merged.origins, draws);
  Scenario sc;
  sc.file = path;
  sc.canonical_config = canonicalText(merged.root);
  sc.name = root.string("name", fs::path(path).stem().string());
  if (const std::string problem = outputNameProblem(sc.name); !problem.empty()) {
    root.fail("name", problem, "'" + sc.name + "'");
  }
  sc.description = root.string("description", "");
  sc.seed = root.seed("seed", 1);

  {
    ConfigMap v = root.map("vehicle");
    sc.setup.vehicle = loadVehicle(v);
  }
  // The controller-side model defaults to the nominal vehicle: the vehicle block read with every
  // distribution at its nominal value, whatever this read draws for the truth; with
  // `controller_model.knows: truth` the draw itself (loadControllerModel checks the value).
  {
    const YAML::Node cm = root.peek("controller_model");
    const YAML::Node knows = cm && cm.IsMap() ? cm["knows"] : YAML::Node();
    sc.controllers_know_truth = knows && knows.IsScalar() && knows.Scalar() == "truth";
  }
  VehicleParams nominal = sc.setup.vehicle;
  if (draws->seeded() && !sc.controllers_know_truth) {
    auto nominal_draws = std::make_shared<ParameterDraws>();
    nominal_draws->beneath = draws->beneath;
    nominal_draws->parsed = draws->parsed;
    ConfigMap nominal_root(merged.root, path, "", merged.origins, nominal_draws);
    ConfigMap v = nominal_root.map("vehicle");
    nominal = loadVehicle(v);
  }
  sc.controller_set = loadControllerSet(root, &nominal);
  sc.setup.inner_loop = sc.controller_set.inner_loop;
  if (root.has("controllers")) {
    const YAML::Node list = root.node("controllers");
    if (!list.IsSequence() || list.size() == 0) root.fail("controllers", "expected a non-empty list of controller names", describeNode(list));
    for (const auto& item : list) {
      const std::string n = item.IsScalar() ? item.Scalar() : "";
      if (!findController(n) && !sc.controller_set.find(n)) {
        root.failAt(item, "controllers", "unknown controller (expected " + controllerNameList() + externalNames(sc.controller_set) + ")",
                    describeNode(item));
      }
      if (std::find(sc.controllers.begin(), sc.controllers.end(), n) != sc.controllers.end()) {
        root.failAt(item, "controllers", "controller listed twice", describeNode(item));
      }
      sc.controllers.push_back(n);
    }
    for (const auto& n : sc.controllers) {
      if (!sc.controller_set.find(n)) root.fail("controllers", n + " needs " + findController(n)->needs);
    }
  } else {
    sc.controllers = referenceControllerNames();
  }

  {
    ConfigMap t = root.map("trajectory");
    sc.setup.trajectory = loadTrajectory(t);
  }
  loadEnvironmentBlocks(root, trajectoryAltitude(*sc.setup.trajectory), sc);
  sc.setup.duration_s = root.has("duration_s") ? root.positive("duration_s") : -1.0;
  const double flown_s = sc.setup.duration_s > 0.0 ? sc.setup.duration_s : sc.setup.trajectory->duration_s();
  checkFlight(root, *merged.origins, *sc.setup.trajectory, flown_s, 1.0 / sc.setup.rates.inner_hz);
  loadFaults(root, flown_s, sc);
  {
    ConfigMap mm = root.mapOrEmpty("metrics");
    sc.metrics_rate_hz = mm.inRange("sample_rate_hz", 1.0, sc.setup.rates.inner_hz, sc.metrics_rate_hz);
    sc.metrics_start_s = mm.nonNegative("start_s", 0.0);
    if (sc.metrics_start_s >= flown_s) {
      std::ostringstream what;
      what << "must be before the end of the flight (" << flown_s << " s)";
      mm.fail("start_s", what.str(), describeNode(mm.node("start_s")));
    }
    mm.finish();
  }
  root.finish();
  const double bytes = predictedRunBytes(sc.setup, flown_s, sc.metrics_rate_hz, sc.setup.trajectory->pathLength_m());
  if (bytes > static_cast<double>(kMaxRunBytes)) {
    std::ostringstream what;
    what << "a run would need about " << std::llround(bytes / (1 << 20)) << " MiB, above the limit of "
         << (kMaxRunBytes >> 20) << " MiB (flight " << flown_s << " s, rates.inner_hz " << sc.setup.rates.inner_hz
         << " Hz, rates.log_hz " << sc.setup.rates.log_hz << " Hz, path " << sc.setup.trajectory->pathLength_m() << " m)";
    throw ConfigError(formatConfigError(path, YAML::Mark::null_mark(), "", what.str()));
  }
  sc.parameters = draws->values();
  sc.setup.parameters = sc.parameters;
  return sc;
}

/// The draws of a scenario's first read: nominal values, every distribution parsed kept.
std::shared_ptr<ParameterDraws> firstDraws(const ScenarioSource& source) {
  auto draws = std::make_shared<ParameterDraws>();
  draws->parsed = source.distributions;
  draws->adds_parsed = true;
  return draws;
}

}  // namespace

std::string Scenario::knowledgeText() const {
  if (parameters.empty()) return "";
  if (controllers_know_truth) return "the controllers are told each seed's draw (controller_model.knows: truth)";
  std::string list;
  for (const auto& p : parameters) list += (list.empty() ? "" : ", ") + p.key_path + " " + formatNumber(p.value, 4);
  return "the controllers know the nominal values (" + list + "); each seed's truth is drawn and unknown to them";
}

Scenario loadScenario(const std::string& path, const std::vector<ConfigOverride>& overrides,
                      const std::vector<std::string>& includes) {
  auto source = std::make_shared<ScenarioSource>();
  source->path = path;
  source->merged = loadMergedYaml(path, overrides, includes);
  Scenario sc = readScenario(path, source->merged, firstDraws(*source));
  sc.source = std::move(source);
  return sc;
}

namespace {

/// The node at a key path "a.b[2].c" of `root` (an undefined node when absent).
YAML::Node nodeAt(const YAML::Node& root, const std::string& key_path) {
  YAML::Node n = YAML::Clone(root);
  std::size_t i = 0;
  while (i < key_path.size() && n) {
    if (key_path[i] == '.') ++i;
    if (key_path[i] == '[') {
      const std::size_t end = key_path.find(']', i);
      if (end == std::string::npos || !n.IsSequence()) return YAML::Node();
      const std::size_t index = std::stoul(key_path.substr(i + 1, end - i - 1));
      if (index >= n.size()) return YAML::Node();
      n = n[index];
      i = end + 1;
      continue;
    }
    const std::size_t end = key_path.find_first_of(".[", i);
    const std::string key = key_path.substr(i, end == std::string::npos ? std::string::npos : end - i);
    if (!n.IsMap() || !n[key]) return YAML::Node();
    n = n[key];
    i = end == std::string::npos ? key_path.size() : end;
  }
  return n;
}

std::string oneLine(const YAML::Node& n) {
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

}  // namespace

namespace {

/// What the distributions replaced, as the tree of the fragment a snapshot includes (a value
/// inside a list is left out: it cannot be written so).
YAML::Node nominalTree(const MergedYaml& merged) {
  YAML::Node nominal(YAML::NodeType::Map);
  for (const auto& [key, node] : *merged.beneath) {
    if (key.find('[') != std::string::npos) continue;
    YAML::Node at = nominal;
    std::size_t start = 0;
    for (std::size_t dot = key.find('.'); dot != std::string::npos; start = dot + 1, dot = key.find('.', start)) {
      at.reset(at[key.substr(start, dot - start)]);
    }
    at[key.substr(start)] = YAML::Clone(node);
  }
  return nominal;
}

/// The snapshot's YAML text: its header, the include of its nominal fragment when it has one
/// (`has_nominal`), the merged tree.
std::string snapshotText(const Scenario& scenario, bool has_nominal) {
  const std::string include = has_nominal ? "include: [nominal/" + scenario.name + ".yaml]\n" : "";
  YAML::Emitter e;
  e << scenario.source->merged.root;
  return std::string("# The scenario '") + scenario.name +
         "' as this folder's batch flew it: its includes, --include and --set applied (y6sim rerun reads it;\n"
         "# paths in it resolve against the files recorded in ../manifest.json).\n" + include + e.c_str() + "\n";
}

}  // namespace

ScenarioSnapshot snapshotOf(const Scenario& scenario) {
  if (!scenario.source) throw std::logic_error("snapshotOf: the scenario has no merged tree");
  const MergedYaml& merged = scenario.source->merged;
  ScenarioSnapshot s;
  // What the distributions replaced, as a fragment the snapshot includes: then the snapshot alone
  // reads as the batch read it (validate, run), the include leaving no key of its own.
  const YAML::Node nominal = nominalTree(merged);
  if (nominal.size() > 0) {
    YAML::Emitter n;
    n << nominal;
    s.nominal_yaml = "# The numbers the distributions of ../" + scenario.name +
                     ".yaml replaced in the batch's includes and --set: what a scale_normal scales.\n" + n.c_str() + "\n";
  }
  s.yaml = snapshotText(scenario, nominal.size() > 0);
  YAML::Node back = YAML::Load(s.yaml);
  back.remove("include");
  s.faithful = canonicalText(back) == scenario.canonical_config;
  for (const auto& [key, origin] : *merged.origins) {
    const bool file = origin.rfind("--", 0) != 0;
    s.origins.push_back({key, file ? fs::absolute(origin).lexically_normal().string() : origin});
  }
  for (const auto& [key, node] : *merged.beneath) s.beneath.push_back({key, oneLine(node)});
  for (const auto& p : scenario.parameters) {
    const YAML::Node n = nodeAt(merged.root, p.key_path);
    s.distributions.push_back({p.key_path, n ? oneLine(n) : std::string()});
  }
  return s;
}

std::string snapshotYaml(const Scenario& scenario) {
  if (!scenario.source) throw std::logic_error("snapshotYaml: the scenario has no merged tree");
  bool has_nominal = false;  // nominalTree(...).size() > 0 without building it
  for (const auto& entry : *scenario.source->merged.beneath) has_nominal = has_nominal || entry.first.find('[') == std::string::npos;
  return snapshotText(scenario, has_nominal);
}

Scenario loadSnapshot(const std::string& yaml_path, const ScenarioSnapshot& meta,
                      const std::vector<ConfigOverride>& overrides) {
  auto source = std::make_shared<ScenarioSource>();
  source->path = yaml_path;
  source->merged = loadMergedYaml(yaml_path);
  ConfigOrigins& origins = *source->merged.origins;
  origins.clear();
  for (const auto& [key, origin] : meta.origins) origins[key] = origin;
  ValuesBeneath& beneath = *source->merged.beneath;
  beneath.clear();
  for (const auto& [key, text] : meta.beneath) beneath[key] = YAML::Load(text);
  for (const auto& o : overrides) applyOverride(source->merged, o);
  Scenario sc = readScenario(yaml_path, source->merged, firstDraws(*source));
  sc.source = std::move(source);
  return sc;
}

Scenario scenarioForSeed(const Scenario& scenario, std::uint64_t seed) {
  if (!scenario.random() || !scenario.source) return scenario;
  Scenario drawn;
  const auto draws = std::make_shared<ParameterDraws>(seed);
  draws->parsed = scenario.source->distributions;  // only drawn from (adds_parsed false)
  try {
    const std::lock_guard<std::mutex> lock(scenario.source->mutex);
    drawn = readScenario(scenario.source->path, scenario.source->merged, draws);
  } catch (const ConfigError& e) {
    // A check on a value derived from draws (the vehicle cannot hover, say) names the draws.
    const std::string what = e.what();
    if (what.find("(drawn from") != std::string::npos || draws->values().empty()) throw;
    std::string list;
    for (const auto& d : draws->values()) list += (list.empty() ? "" : ", ") + d.key_path + " = " + numberText(d.value);
    throw ConfigError(what + " (random parameters drawn for seed " + std::to_string(seed) + ": " + list + ")");
  }
  drawn.source = scenario.source;
  // External controllers keep the loaded scenario's factories: its plugin library and its pool
  // of processes, reused by every seed (their config is passed as written, never drawn).
  for (auto& d : drawn.controller_set.definitions) {
    const ControllerDefinition* loaded = d.external.empty() ? nullptr : scenario.controller_set.find(d.name);
    if (loaded) d.make = loaded->make;
  }
  // The flight controller is built for the vehicle as the scenario describes it, not the draw
  // (unless the scenario hands the controllers the truth).
  if (!drawn.controllers_know_truth) drawn.setup.nominal_vehicle = scenario.setup.vehicle;
  return drawn;
}

void loadEnvironmentBlocks(ConfigMap& root, double altitude, Scenario& sc) {
  {
    ConfigMap w = root.mapOrEmpty("wind");
    sc.setup.wind = loadWind(w, altitude);
    if (sc.setup.wind.turbulence_rate_hz > kMaxRate_hz) {
      w.fail("turbulence_rate_hz", "must be at most " + formatNumber(kMaxRate_hz) + " Hz",
             formatNumber(sc.setup.wind.turbulence_rate_hz));
    }
  }
  {
    ConfigMap g = root.mapOrEmpty("gps");
    sc.setup.gps = loadGps(g);
    ConfigMap e = root.mapOrEmpty("estimator");
    sc.setup.estimator = loadEstimator(e, sc.setup.gps, &g);
  }
  {
    ConfigMap r = root.mapOrEmpty("rates");
    SimulationRates& rates = sc.setup.rates;
    // A distribution on a rate must draw whole numbers only (a choice of whole numbers, or a
    // uniform with whole bounds), so that validate sees what every run will fly.
    const auto wholeHz = [&r](const char* key, double lo, double hi, double fallback) {
      const YAML::Node v = r.peek(key);
      if (v && v.IsMap()) return static_cast<double>(r.integer(key, std::lround(lo), std::lround(hi)));
      return r.inRange(key, lo, hi, fallback);
    };
    rates.inner_hz = wholeHz("inner_hz", 50.0, kMaxRate_hz, rates.inner_hz);
    rates.position_hz = wholeHz("position_hz", 1.0, rates.inner_hz, rates.position_hz);
    // The closed loop counts whole inner ticks: a controller's j-th update is at the first tick
    // k with k * position_hz >= j * inner_hz, in integers (study/simulation.hpp).
    for (const auto& [key, hz] : {std::pair<const char*, double>{"inner_hz", rates.inner_hz},
                                  std::pair<const char*, double>{"position_hz", rates.position_hz}}) {
      if (hz != std::round(hz)) r.fail(key, "must be a whole number of Hz (the schedule counts whole inner ticks)", numberText(hz));
    }
    rates.log_hz = r.inRange("log_hz", 0.0, rates.inner_hz, rates.log_hz);
    if (rates.log_hz > 0.0 && rates.log_hz < kMinLogRate_hz) {
      r.fail("log_hz", "must be 0 (no time series) or at least " + formatNumber(kMinLogRate_hz) + " Hz",
             formatNumber(rates.log_hz));
    }
    if (rates.log_hz > 0.0) {
      const double ratio = rates.inner_hz / rates.log_hz;
      if (std::abs(ratio - std::round(ratio)) > 1e-9 * ratio) {
        // Blame the rate that was changed: inner_hz when log_hz is its default or when only
        // inner_hz came from a --set.
        const auto fromSet = [&r](const char* key) { return isCommandLineOrigin(r.fileOf(r.keyPath(key))); };
        if (!r.has("log_hz") || (fromSet("inner_hz") && !fromSet("log_hz"))) {
          r.fail("inner_hz", "must be a whole multiple of rates.log_hz (" + formatNumber(rates.log_hz) + " Hz)",
                 formatNumber(rates.inner_hz));
        }
        r.fail("log_hz", "must divide inner_hz (" + formatNumber(rates.inner_hz) + " Hz) evenly",
               formatNumber(rates.log_hz));
      }
    }
    r.finish();
  }
  if (sc.setup.gps.rate_hz > sc.setup.rates.inner_hz) {
    ConfigMap g = root.mapOrEmpty("gps");
    g.fail("rate_hz", "must not exceed rates.inner_hz (fixes are polled at inner-loop ticks)",
           formatNumber(sc.setup.gps.rate_hz));
  }
  {
    ConfigMap i = root.mapOrEmpty("integrator");
    IntegratorOptions& io = sc.setup.integrator;
    io.method = parseIntegratorMethod(i.choice("method", {"cvode", "rk4"}, "cvode"));
    const IntegratorOptions defaults;
    io.rel_tol = i.inRange("rel_tol", 1e-14, 1e-2, defaults.rel_tol);
    io.abs_tol = i.inRange("abs_tol", 1e-16, 1e-2, defaults.abs_tol);
    // RK4 is stable for h |lambda| < 2.8; the fastest mode is the 12.5 ms motor lag.
    io.rk4_step_s = i.inRange("rk4_step_s", 1e-6, std::min(1.0 / sc.setup.rates.inner_hz, 0.01), defaults.rk4_step_s);
    io.max_steps = i.integer("max_steps", 10, 100000000, static_cast<int>(defaults.max_steps));
    i.finish();
  }
}

SimulationSetup setupFor(const Scenario& scenario, const std::string& controller, std::uint64_t seed,
                         const ControllerDefinition* definition) {
  SimulationSetup s = scenario.setup;
  s.controller = definition ? *definition : scenario.controller_set.get(controller);
  s.seed = seed;
  s.scenario_name = scenario.name;
  return s;
}

}  // namespace y6sim
