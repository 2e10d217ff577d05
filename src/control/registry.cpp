#include "y6sim/control/registry.hpp"

#include <algorithm>
#include <stdexcept>

#include "y6sim/control/loaders.hpp"

namespace y6sim {

// Generated at build time from the files of src/control/controllers/ (CMakeLists.txt).
std::vector<const RegisteredController*> generatedControllerSpecs();

const std::vector<const RegisteredController*>& registeredControllers() {
  static const std::vector<const RegisteredController*> table = [] {
    std::vector<const RegisteredController*> t = generatedControllerSpecs();
    std::sort(t.begin(), t.end(), [](const RegisteredController* a, const RegisteredController* b) {
      return a->order != b->order ? a->order < b->order : a->name < b->name;
    });
    return t;
  }();
  return table;
}

const std::vector<ControllerSpec>& controllerRegistry() {
  static const std::vector<ControllerSpec> table = [] {
    std::vector<ControllerSpec> t;
    for (const RegisteredController* s : registeredControllers()) t.push_back(*s);  // the description alone
    return t;
  }();
  return table;
}

const ControllerSpec* findController(const std::string& name) {
  for (const auto& s : controllerRegistry()) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

std::string controllerNameList() {
  const auto& t = controllerRegistry();
  std::string out;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (i > 0) out += i + 1 == t.size() ? " or " : ", ";
    out += t[i].name;
  }
  return out;
}

std::vector<std::string> referenceControllerNames() {
  std::vector<std::string> out;
  for (const auto& s : controllerRegistry()) {
    if (s.flies_reference) out.push_back(s.name);
  }
  return out;
}

const ControllerDefinition* ControllerSet::find(const std::string& name) const {
  for (const auto& d : definitions) {
    if (d.name == name) return &d;
  }
  return nullptr;
}

const ControllerDefinition& ControllerSet::get(const std::string& name) const {
  if (const ControllerDefinition* d = find(name)) return *d;
  std::string external;
  for (const auto& d : definitions) external += d.external.empty() ? "" : ", " + d.name;
  if (const ControllerSpec* spec = findController(name)) {
    throw std::invalid_argument("controller '" + name + "' is not available here: it needs " + spec->needs);
  }
  throw std::invalid_argument("unknown controller '" + name + "' (expected " + controllerNameList() + external +
                              "; an external controller is defined in the scenario or a --include file)");
}

namespace {

/// The shared keys of one controller's block, read here; the controller's own strict loader
/// counts them as read (ConfigMap::readElsewhere; the tree is not changed, so a scenario read
/// again for another seed still has them).
struct SharedKeys {
  SetpointOptions setpoint;
  std::optional<ControllerModel> model;
};

SharedKeys readSharedKeys(ConfigMap& root, const ControllerSpec& spec, const ControllerModel& top, bool keep_model) {
  SharedKeys k;
  k.setpoint.feedforward = spec.default_feedforward;
  if (keep_model) k.model = top;
  if (!spec.flies_reference || !root.has(spec.name)) return k;
  ConfigMap block = root.map(spec.name);
  k.setpoint = loadSetpointOptions(block, k.setpoint);
  if (block.has("controller_model")) {
    ConfigMap cm = block.map("controller_model");
    const ControllerModel m = loadControllerModel(cm, top);
    if (keep_model) k.model = m;
  }
  root.readElsewhere(spec.name, {"feedforward", "feedforward_cutoff_hz", "authors_odometry", "controller_model"});
  return k;
}

}  // namespace

ControllerSet loadControllerSet(ConfigMap& root, const VehicleParams* nominal) {
  ControllerSet set;
  if (root.has("inner_loop")) {
    ConfigMap m = root.map("inner_loop");
    set.inner_loop = loadInnerLoop(m);
  }
  // A placeholder vehicle lets a fragment's controller_model be checked without a vehicle.
  VehicleParams placeholder;
  placeholder.mass_kg = 1.0;
  const ControllerModel nominal_model = nominalControllerModel(nominal ? *nominal : placeholder);
  ControllerModel top = nominal_model;
  const bool has_top = root.has("controller_model");
  if (has_top) {
    ConfigMap cm = root.map("controller_model");
    top = loadControllerModel(cm, nominal_model, true);
  }
  std::vector<SharedKeys> shared;
  for (const auto& spec : controllerRegistry()) shared.push_back(readSharedKeys(root, spec, top, nominal != nullptr));
  const auto& table = registeredControllers();
  for (std::size_t i = 0; i < table.size(); ++i) {
    const RegisteredController& spec = *table[i];
    if (auto make = spec.load(root)) {
      set.definitions.push_back({spec.name, spec.level, spec.rate, std::move(*make), {}, shared[i].setpoint, shared[i].model, {}});
    }
  }
  for (auto& d : loadExternalControllers(root)) set.definitions.push_back(std::move(d));
  return set;
}

}  // namespace y6sim
