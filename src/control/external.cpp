// External controller blocks and the plugin route (control/external.hpp); the process route is
// in external_process.cpp.
#include "y6sim/control/external.hpp"

#include <dlfcn.h>
#include <fcntl.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <mutex>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>

#include "y6sim/config/canonical.hpp"
#include "y6sim/control/loaders.hpp"
#include "y6sim/control/controller_plugin.h"
#include "y6sim/model/number_format.hpp"
#include "y6sim/model/units.hpp"

namespace y6sim {
namespace {

namespace fs = std::filesystem;

/// A YAML value as JSON: plain scalars that read as numbers become numbers, true/false become
/// booleans, null/~ become null; quoted scalars and anything else stay strings.
nlohmann::json yamlToJson(const YAML::Node& n) {
  if (n.IsMap()) {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& kv : n) j[kv.first.Scalar()] = yamlToJson(kv.second);
    return j;
  }
  if (n.IsSequence()) {
    nlohmann::json j = nlohmann::json::array();
    for (const auto& item : n) j.push_back(yamlToJson(item));
    return j;
  }
  if (!n.IsScalar()) return nullptr;
  const std::string& text = n.Scalar();
  if (n.Tag() == "!") return text;  // quoted: a string whatever it looks like
  if (text == "true" || text == "false") return text == "true";
  if (text == "null" || text == "~" || text.empty()) return nullptr;
  char* end = nullptr;
  const double x = std::strtod(text.c_str(), &end);
  if (end && *end == '\0' && std::isfinite(x)) {
    const bool integral = text.find_first_not_of("+-0123456789") == std::string::npos;
    if (integral && std::abs(x) < 9e15) return static_cast<long long>(x);
    return x;
  }
  return text;
}

bool allFinite(const double* v, int n) {
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(v[i])) return false;
  }
  return true;
}

/// While any thread is inside a plugin's code, file descriptor 1 is y6sim's stderr: what a
/// plugin prints (printf, std::cout, write(1, ...)) is a diagnostic on the terminal and never
/// mixes with the program's own machine-read stdout (--list-runs, validate, controllers). The
/// shared C stdout buffer is flushed at each switch, so each byte goes where it was meant to.
class PluginStdout {
 public:
  PluginStdout() {
    const std::lock_guard<std::mutex> lock(mutex());
    if (state().inside++ > 0) return;
    if (state().saved < 0) state().saved = fcntl(STDOUT_FILENO, F_DUPFD_CLOEXEC, 3);
    std::fflush(stdout);
    if (state().saved >= 0) dup2(STDERR_FILENO, STDOUT_FILENO);
  }
  ~PluginStdout() {
    const std::lock_guard<std::mutex> lock(mutex());
    if (--state().inside > 0) return;
    std::fflush(stdout);
    if (state().saved >= 0) dup2(state().saved, STDOUT_FILENO);
  }
  PluginStdout(const PluginStdout&) = delete;
  PluginStdout& operator=(const PluginStdout&) = delete;

 private:
  struct State {
    int inside = 0;  ///< threads inside plugin code
    int saved = -1;  ///< the program's own stdout
  };
  static State& state() {
    static State s;
    return s;
  }
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
};

/// The shared library of one plugin block, loaded once and shared by the runs that fly it.
class PluginLibrary {
 public:
  explicit PluginLibrary(const std::string& path) : path_(path) {
    const PluginStdout guard;  // a library's constructors may print
    // Always an absolute path: a name without '/' would be looked up in the system's library
    // folders instead of next to the file that names it.
    const std::string absolute = fs::absolute(path).lexically_normal().string();
    handle_ = dlopen(absolute.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle_) throw std::runtime_error(std::string("cannot load the library: ") + dlerror());
    auto entry = reinterpret_cast<y6sim_plugin_entry_fn>(dlsym(handle_, Y6SIM_PLUGIN_ENTRY));
    if (!entry) fail(std::string("the library has no function ") + Y6SIM_PLUGIN_ENTRY);
    api_ = entry();
    if (!api_) fail(std::string(Y6SIM_PLUGIN_ENTRY) + " returned no function table");
    auto check = [this](const char* what, std::uint32_t got, std::uint32_t want) {
      if (got != want) {
        fail(std::string(what) + " version " + std::to_string(got) + ", this y6sim supports " + std::to_string(want) +
             " (rebuild the plugin against this y6sim's controller_plugin.h)");
      }
    };
    check("ABI", api_->abi_version, Y6SIM_PLUGIN_ABI_VERSION);
    check("context struct", api_->context_version, Y6SIM_PLUGIN_CONTEXT_VERSION);
    check("input struct", api_->input_version, Y6SIM_PLUGIN_INPUT_VERSION);
    check("output struct", api_->output_version, Y6SIM_PLUGIN_OUTPUT_VERSION);
    if (!api_->create || !api_->update || !api_->destroy || !api_->internal_count || !api_->internal_name ||
        !api_->internals) {
      fail("the function table has a null entry (create, update, destroy and the internals are required)");
    }
  }
  ~PluginLibrary() {
    const PluginStdout guard;  // destructors may print
    if (handle_) dlclose(handle_);
  }
  PluginLibrary(const PluginLibrary&) = delete;
  PluginLibrary& operator=(const PluginLibrary&) = delete;

  const y6sim_plugin_api& api() const { return *api_; }

 private:
  [[noreturn]] void fail(const std::string& what) {
    dlclose(handle_);
    handle_ = nullptr;
    throw std::runtime_error(what);
  }
  std::string path_;
  void* handle_ = nullptr;
  const y6sim_plugin_api* api_ = nullptr;
};

}  // namespace

namespace {

y6sim_plugin_context pluginContext(const ControllerContext& ctx, ControlLevel level) {
  y6sim_plugin_context c{};
  c.struct_version = Y6SIM_PLUGIN_CONTEXT_VERSION;
  c.mass_kg = ctx.mass_kg;
  c.gravity_m_s2 = ctx.gravity_m_s2;
  for (int i = 0; i < 3; ++i) {
    c.inertia_kg_m2[i] = ctx.inertia_kg_m2[i];
    c.torque_max_N_m[i] = ctx.torque_max_N_m[i];
  }
  c.thrust_min_N = ctx.thrust_min_N;
  c.thrust_max_N = ctx.thrust_max_N;
  c.inner_hz = ctx.inner_hz;
  c.position_hz = ctx.position_hz;
  const RotorGeometry& g = ctx.geometry;
  c.rotor_count = g.count;
  for (int r = 0; r < g.count; ++r) {
    for (int k = 0; k < 3; ++k) {
      c.rotor_position_B_m[r][k] = g.position_B(k, r);
      c.rotor_axis_B[r][k] = g.axis_B(k, r);
    }
    c.rotor_spin[r] = g.spin[r];
    c.rotor_efficiency[r] = g.efficiency[r];
    c.rotor_k_f[r] = g.k_f[r];
    c.rotor_k_tau[r] = g.k_f[r] * g.torque_per_thrust_m[r];
    c.rotor_omega_min_rad_s[r] = g.omega_min_rad_s[r];
    c.rotor_omega_max_rad_s[r] = g.omega_max_rad_s[r];
  }
  c.seed = ctx.seed;
  c.scenario = ctx.scenario.c_str();
  c.level = static_cast<int32_t>(level);
  return c;
}

/// One run's instance of a plugin.
class PluginController final : public Controller {
 public:
  PluginController(std::shared_ptr<const PluginLibrary> lib, const ExternalControllerSpec& spec,
                   const ControllerContext& ctx)
      : lib_(std::move(lib)), api_(lib_->api()), name_(spec.name), level_(spec.level), rotors_(ctx.rotor_count) {
    limits_.tilt_max_rad = spec.tilt_max_deg * kDegToRad;
    const y6sim_plugin_context c = pluginContext(ctx, spec.level);
    char error[512] = {0};
    const PluginStdout guard;
    const y6sim_status st = api_.create(spec.config_json.c_str(), &c, &instance_, error, sizeof(error));
    if (st != Y6SIM_OK || !instance_) {
      error[sizeof(error) - 1] = '\0';
      fail("create returned status " + std::to_string(st) + (error[0] ? std::string(": ") + error : ""));
      instance_ = nullptr;
      return;
    }
    const std::size_t n = api_.internal_count(instance_);
    if (n > kMaxExternalInternals) {
      fail("internal_count: at most " + std::to_string(kMaxExternalInternals) + " internal signals, got " + std::to_string(n));
      return;
    }
    for (std::size_t i = 0; i < n; ++i) {
      const char* s = api_.internal_name(instance_, i);
      names_.push_back(s ? s : "internal_" + std::to_string(i));
    }
    if (const std::string problem = internalNamesProblem(names_); !problem.empty()) {
      fail("internal_name: " + problem);
      names_.clear();
      return;
    }
    values_.assign(n, std::nan(""));
    out_c_.struct_version = Y6SIM_PLUGIN_OUTPUT_VERSION;
    out_c_.q_sp_WB[0] = 1.0;
  }
  ~PluginController() override {
    const PluginStdout guard;
    if (instance_) api_.destroy(instance_);
  }

  ControllerOutput update(const ControllerInput& in, double dt) override {
    if (failure_.empty()) step(in, dt);
    ControllerOutput out;
    for (int i = 0; i < 3; ++i) {
      out.a_des_W[i] = out_c_.a_des_W[i];
      out.rate_sp_B[i] = out_c_.rate_sp_B[i];
      out.torque_B[i] = out_c_.torque_B[i];
    }
    out.q_sp_WB = Eigen::Quaterniond(out_c_.q_sp_WB[0], out_c_.q_sp_WB[1], out_c_.q_sp_WB[2], out_c_.q_sp_WB[3]);
    out.thrust_N = out_c_.thrust_N;
    out.omega_cmd_rad_s.resize(rotors_);
    for (int r = 0; r < rotors_; ++r) out.omega_cmd_rad_s[r] = out_c_.omega_cmd_rad_s[r];
    return out;
  }
  AttitudeMappingLimits mappingLimits() const override { return limits_; }
  std::vector<std::string> internalNames() const override { return names_; }
  void internals(std::vector<double>& out) const override {
    if (instance_ && failure_.empty() && !values_.empty()) {
      const PluginStdout guard;
      const y6sim_status st = api_.internals(instance_, values_.data(), values_.size());
      if (st != Y6SIM_OK) {
        const char* why = api_.last_error ? api_.last_error(instance_) : nullptr;
        fail("internals returned status " + std::to_string(st) + (why ? std::string(": ") + why : ""), last_t_s_);
      }
    }
    out = values_;
  }
  const std::string* failure() const override { return failure_.empty() ? nullptr : &failure_; }

 private:
  void step(const ControllerInput& in, double dt) {
    y6sim_plugin_input c{};
    c.struct_version = Y6SIM_PLUGIN_INPUT_VERSION;
    c.t_s = in.t_s;
    c.dt_s = dt;
    for (int i = 0; i < 3; ++i) {
      c.p_W[i] = in.p_W[i];
      c.v_W[i] = in.v_W[i];
      c.omega_B[i] = in.omega_B[i];
      c.p_ref_W[i] = in.p_ref_W[i];
      c.v_ref_W[i] = in.v_ref_W[i];
      c.a_ref_W[i] = in.a_ref_W[i];
      c.j_ref_W[i] = in.j_ref_W[i];
    }
    c.q_WB[0] = in.q_WB.w();
    c.q_WB[1] = in.q_WB.x();
    c.q_WB[2] = in.q_WB.y();
    c.q_WB[3] = in.q_WB.z();
    c.yaw_ref_rad = in.yaw_ref_rad;
    for (int i = 0; i < 3; ++i) c.specific_force_B[i] = in.specific_force_B[i];
    c.rotor_count = rotors_;
    for (int r = 0; r < rotors_ && r < in.rotor_speeds_rad_s.size(); ++r) c.rotor_speeds_rad_s[r] = in.rotor_speeds_rad_s[r];
    for (int r = 0; r < rotors_; ++r) c.rotor_health[r] = r < in.rotor_health.size() ? in.rotor_health[r] : 1.0;
    out_c_.struct_version = Y6SIM_PLUGIN_OUTPUT_VERSION;
    last_t_s_ = in.t_s;
    const PluginStdout guard;
    const y6sim_status st = api_.update(instance_, &c, &out_c_);
    if (st != Y6SIM_OK) {
      const char* why = api_.last_error ? api_.last_error(instance_) : nullptr;
      fail("update returned status " + std::to_string(st) + (why ? std::string(": ") + why : ""), in.t_s);
      return;
    }
    const char* bad = nonFiniteField();
    if (bad) fail(std::string("update returned a non-finite ") + bad, in.t_s);
  }

  /// The first non-finite output field of the level, or nullptr.
  const char* nonFiniteField() const {
    switch (level_) {
      case ControlLevel::kAcceleration: return allFinite(out_c_.a_des_W, 3) ? nullptr : "a_des_W";
      case ControlLevel::kAttitudeThrust:
        if (!allFinite(out_c_.q_sp_WB, 4)) return "q_sp_WB";
        return std::isfinite(out_c_.thrust_N) ? nullptr : "thrust_N";
      case ControlLevel::kRatesThrust:
        if (!allFinite(out_c_.rate_sp_B, 3)) return "rate_sp_B";
        return std::isfinite(out_c_.thrust_N) ? nullptr : "thrust_N";
      case ControlLevel::kThrustTorques:
        if (!allFinite(out_c_.torque_B, 3)) return "torque_B";
        return std::isfinite(out_c_.thrust_N) ? nullptr : "thrust_N";
      case ControlLevel::kRotorSpeeds: return allFinite(out_c_.omega_cmd_rad_s, rotors_) ? nullptr : "omega_cmd_rad_s";
    }
    return nullptr;
  }

  void fail(const std::string& what, double t_s = 0.0) const {
    failure_ = "plugin controller '" + name_ + "': " + what + " at t = " + numberText(t_s) + " s";
  }

  std::shared_ptr<const PluginLibrary> lib_;
  const y6sim_plugin_api& api_;
  std::string name_;
  ControlLevel level_;
  int rotors_ = 0;  ///< the vehicle's rotor count N
  AttitudeMappingLimits limits_;
  void* instance_ = nullptr;
  y6sim_plugin_output out_c_{};
  std::vector<std::string> names_;
  mutable std::vector<double> values_;
  mutable std::string failure_;  ///< set by internals() too
  double last_t_s_ = 0.0;        ///< the time of the last update (what a failure of internals names)
};

/// `path` relative to the folder of `defining_file` (absolute paths as they are).
std::string relativeTo(const std::string& defining_file, const std::string& path) {
  const fs::path p(path);
  if (p.is_absolute()) return path;
  return (fs::path(defining_file).parent_path() / p).lexically_normal().string();
}

ExternalControllerSpec readSpec(ConfigMap& root, const std::string& name) {
  ConfigMap m = root.map(name);
  // The block is read once per loaded scenario (its plugin or pool of processes serves every
  // seed), so a value drawn per seed would be recorded in the run but never flown: refused, at
  // any depth (`config` included, which is handed over as written).
  const std::function<void(const YAML::Node&, const std::string&)> refuseDistributions = [&](const YAML::Node& n,
                                                                                             const std::string& key) {
    if (isDistributionMap(n)) {
      m.failAt(n, key, "an external controller's block is read once, not per seed: a distribution here would be "
                       "recorded but not flown; give a number", describeNode(n));
    }
    if (n.IsMap()) {
      for (const auto& kv : n) refuseDistributions(kv.second, key + "." + (kv.first.IsScalar() ? kv.first.Scalar() : "?"));
    } else if (n.IsSequence()) {
      for (std::size_t i = 0; i < n.size(); ++i) refuseDistributions(n[i], key + "[" + std::to_string(i) + "]");
    }
  };
  for (const auto& kv : root.peek(name)) refuseDistributions(kv.second, kv.first.Scalar());
  // The config is handed over as JSON, whose strings are UTF-8: a key or a value that is not
  // is this file's error, at its line (JSON would refuse it when the message is written).
  const std::function<void(const YAML::Node&, const std::string&)> refuseNonUtf8 = [&](const YAML::Node& n,
                                                                                       const std::string& key) {
    if (n.IsScalar() && !isValidUtf8(n.Scalar())) m.failAt(n, key, "expected UTF-8 text (it is handed over as JSON)");
    if (n.IsMap()) {
      for (const auto& kv : n) {
        const std::string k = kv.first.IsScalar() ? kv.first.Scalar() : std::string();
        if (!isValidUtf8(k)) m.failAt(kv.first, key, "expected UTF-8 text in a key (it is handed over as JSON)");
        refuseNonUtf8(kv.second, key + "." + k);
      }
    } else if (n.IsSequence()) {
      for (std::size_t i = 0; i < n.size(); ++i) refuseNonUtf8(n[i], key + "[" + std::to_string(i) + "]");
    }
  };
  const YAML::Node block = root.peek(name);
  if (const YAML::Node c = static_cast<const YAML::Node&>(block)["config"]) refuseNonUtf8(c, "config");
  ExternalControllerSpec spec;
  spec.name = name;
  const std::string file = m.fileOf(m.keyPath(m.has("plugin") ? "plugin" : "process"));
  if (m.has("plugin") && m.has("process")) m.fail("process", "give either plugin or process, not both");
  std::vector<std::string> levels, rates;
  for (auto l : {ControlLevel::kAcceleration, ControlLevel::kAttitudeThrust, ControlLevel::kRatesThrust,
                 ControlLevel::kThrustTorques, ControlLevel::kRotorSpeeds}) {
    levels.push_back(toString(l));
  }
  for (auto r : {ControlRate::kPosition, ControlRate::kInner}) rates.push_back(toString(r));
  spec.level = *parseControlLevel(m.choice("level", levels));
  spec.rate = *parseControlRate(m.choice("rate", rates, "position"));
  if (m.has("config")) {
    const YAML::Node c = m.node("config");
    if (!c.IsMap()) m.fail("config", "expected a map (handed to the controller as JSON)", describeNode(c));
    spec.config_json = yamlToJson(c).dump();
  }
  if (spec.level == ControlLevel::kAcceleration) spec.tilt_max_deg = m.inRange("tilt_max_deg", 1.0, 89.0, 50.0);
  if (m.has("plugin")) {
    spec.plugin_path = relativeTo(file, m.string("plugin"));
    std::error_code ec;
    if (!fs::is_regular_file(spec.plugin_path, ec)) {
      m.fail("plugin", "library not found", "'" + spec.plugin_path + "'");
    }
    spec.files_hash = filesHash({spec.plugin_path});
  } else {
    const YAML::Node argv = m.node("process");
    if (!argv.IsSequence() || argv.size() == 0) {
      m.fail("process", "expected a non-empty list: the program and its arguments", describeNode(argv));
    }
    for (const auto& a : argv) {
      if (!a.IsScalar() || a.Scalar().empty()) m.failAt(a, "process", "expected a program or argument text", describeNode(a));
      spec.argv.push_back(a.Scalar());
    }
    spec.working_dir = fs::path(file).parent_path().string();
    if (spec.working_dir.empty()) spec.working_dir = ".";
    std::vector<std::string> files;  // hashed: the program, then each argument naming a file
    if (spec.argv[0].find('/') != std::string::npos) {
      std::error_code ec;
      const std::string exe = relativeTo(file, spec.argv[0]);
      if (!fs::is_regular_file(exe, ec)) m.fail("process", "program not found", "'" + exe + "'");
      files.push_back(exe);
    } else {
      // Looked up in PATH as posix_spawnp will: found now, or every run would fail.
      const char* path_env = std::getenv("PATH");
      std::stringstream dirs(path_env ? path_env : "/usr/local/bin:/usr/bin:/bin");
      std::string dir;
      bool found = false;
      while (!found && std::getline(dirs, dir, ':')) {
        const fs::path candidate = fs::path(dir.empty() ? "." : dir) / spec.argv[0];
        std::error_code ec;
        found = fs::is_regular_file(candidate, ec) && ::access(candidate.c_str(), X_OK) == 0;
        if (found) files.push_back(candidate.string());
      }
      if (!found) m.fail("process", "program not found in PATH", "'" + spec.argv[0] + "'");
    }
    for (std::size_t i = 1; i < spec.argv.size(); ++i) {
      const fs::path arg = fs::path(spec.working_dir) / spec.argv[i];  // an absolute argument stays itself
      std::error_code ec;
      if (fs::is_regular_file(arg, ec)) files.push_back(arg.string());
    }
    spec.files_hash = filesHash(files);
    spec.timeout_s = m.inRange("timeout_s", 1e-3, 3600.0, spec.timeout_s);
    spec.init_timeout_s = m.inRange("init_timeout_s", 1e-3, 3600.0, spec.init_timeout_s);
    spec.json_framing = m.choice("framing", {"binary", "json"}, "binary") == "json";
  }
  m.finish();
  return spec;
}

}  // namespace

std::string filesHash(const std::vector<std::string>& files) {
  // Each file's bytes after its place and size, so that the same bytes split otherwise differ.
  std::string text;
  for (std::size_t i = 0; i < files.size(); ++i) {
    std::ifstream in(files[i], std::ios::binary);
    std::ostringstream bytes;
    bytes << in.rdbuf();
    const std::string b = in ? bytes.str() : std::string();
    text += std::to_string(i) + ":" + std::to_string(b.size()) + ":" + b;
  }
  return fnv1aHex(text);
}

std::string internalNamesProblem(const std::vector<std::string>& names) {
  if (names.size() > kMaxExternalInternals) {
    return "at most " + std::to_string(kMaxExternalInternals) + " internal signals, got " + std::to_string(names.size());
  }
  std::set<std::string> seen;
  for (const auto& n : names) {
    const bool plain = !n.empty() && n.size() <= 64 &&
                       n.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_.-") ==
                           std::string::npos;
    if (!plain) {
      return "a name of 1 to 64 letters, digits, '_', '.' or '-' is expected (it is a column of the time series), got '" +
             n.substr(0, 80) + "'";
    }
    if (!seen.insert(n).second) return "'" + n + "' is named twice";
  }
  return "";
}

ControllerFactory makePluginFactory(const ExternalControllerSpec& spec) {
  auto lib = std::make_shared<const PluginLibrary>(spec.plugin_path);
  return [lib, spec](const ControllerContext& ctx) { return std::make_unique<PluginController>(lib, spec, ctx); };
}

std::vector<ControllerDefinition> loadExternalControllers(ConfigMap& root) {
  std::vector<ControllerDefinition> out;
  for (const std::string& key : root.unreadKeys()) {
    const YAML::Node block = root.peek(key);  // not marked read: other keys stay the strict reader's
    if (!block.IsMap() || !(block["plugin"] || block["process"])) continue;
    if (findController(key)) root.fail(key, "is a registered controller's name; give the external controller another");
    if (const std::string problem = outputNameProblem(key); !problem.empty()) {
      root.fail(key, "external controller name: " + problem, "'" + key + "'");
    }
    const ExternalControllerSpec spec = readSpec(root, key);
    ControllerDefinition d;
    d.name = spec.name;
    d.level = spec.level;
    d.rate = spec.rate;
    d.external_hash = spec.files_hash;
    if (!spec.plugin_path.empty()) {
      try {
        d.make = makePluginFactory(spec);
      } catch (const std::runtime_error& e) {
        ConfigMap m = root.map(key);
        m.fail("plugin", e.what(), "'" + spec.plugin_path + "'");
      }
      d.external = "plugin: " + spec.plugin_path;
    } else {
      d.make = makeProcessFactory(spec);
      std::string cmd;
      for (const auto& a : spec.argv) cmd += (cmd.empty() ? "" : " ") + a;
      d.external = "process: " + cmd;
    }
    out.push_back(std::move(d));
  }
  return out;
}

}  // namespace y6sim
