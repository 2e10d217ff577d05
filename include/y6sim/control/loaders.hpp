// Readers of the control layer's YAML blocks: `inner_loop:`, every controller's block, the shared
// `feedforward` and `controller_model` keys, the external controller blocks, and the controller
// registry's loaders.
//
// Not installed (cmake/install.cmake), like every header that names the strict YAML reader
// ConfigMap (config/config.hpp): the installed headers hold the parameter structs these fill
// (inner_loop.hpp, position_pid.hpp, ann.hpp, controller_model.hpp, external.hpp) and the
// registry's description of each controller (registry.hpp), none of which names ConfigMap
// (tests/check_installed_headers.cmake checks it). Each reader takes values strictly (every key
// read, unknown keys rejected) and reports `file:line:col: key: what is wrong, got X`.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "y6sim/config/config.hpp"
#include "y6sim/control/ann.hpp"
#include "y6sim/control/controller_model.hpp"
#include "y6sim/control/inner_loop.hpp"
#include "y6sim/control/position_pid.hpp"
#include "y6sim/control/registry.hpp"

namespace y6sim {

/// Reads the controller's block of the scenario root (absent: its defaults) and returns a factory
/// holding the config, or nothing when it cannot fly this scenario (open_loop without commands;
/// ControllerSpec::needs says what it needs). ConfigError on bad input.
using ControllerLoader = std::function<std::optional<ControllerFactory>(ConfigMap& root)>;

/// One built-in controller as its file registers it: its description and its loader.
struct RegisteredController : ControllerSpec {
  ControllerLoader load;
};

/// Every built-in controller with its loader, in the order of controllerRegistry().
const std::vector<const RegisteredController*>& registeredControllers();

/// Reads `inner_loop:`, the top-level `controller_model:`, every registered controller's block
/// of `root` (each optional) and every external controller block (a map with `process:` or
/// `plugin:`; control/external.hpp). The keys every reference-flying controller's block shares
/// (`feedforward`, `feedforward_cutoff_hz`, `controller_model`) are read here, before the
/// controller's own loader. `nominal` is the scenario's vehicle, the fallback of every
/// controller_model key (null when validating a fragment without a vehicle: the models are then
/// checked against a placeholder and left absent).
ControllerSet loadControllerSet(ConfigMap& root, const VehicleParams* nominal = nullptr);

/// Reads an `inner_loop:` block (every key optional, defaults of InnerLoopParams).
InnerLoopParams loadInnerLoop(ConfigMap& m);

/// Reads `feedforward:` and `feedforward_cutoff_hz:` of a controller block (absent: `fallback`).
SetpointOptions loadSetpointOptions(ConfigMap& block, const SetpointOptions& fallback);

/// Reads a `controller_model:` block over `base` (every numeric key through ConfigMap's numeric
/// readers with base's value as the fallback) and calls finish(). `top_level`: the scenario's
/// own block, the only one where `knows` may be given.
ControllerModel loadControllerModel(ConfigMap& m, const ControllerModel& base, bool top_level = false);

/// Reads a gains block over `base` (absent keys keep base's values) and calls `finish()`.
PositionPidConfig loadPositionPid(ConfigMap& m, const PositionPidConfig& base);

/// A per-axis gain given as `<xy_key>` (x and y) and `<z_key>` (z), absent keys keeping
/// `fallback`'s; each >= 0, or > 0 when `positive`.
Eigen::Vector3d loadXyzGain(ConfigMap& m, const std::string& xy_key, const std::string& z_key,
                            const Eigen::Vector3d& fallback, bool positive = false);

/// Reads an `ann:` block (the map passed in), validates it and calls `finish()`. Every key is
/// optional; absent keys take the AnnParams defaults (docs/ann.md).
AnnParams loadAnnParams(ConfigMap& m);

/// The external controller blocks of `root`: every key not read yet whose value is a map with
/// `process:` or `plugin:`. ConfigError (located) on a bad block, a name that is a registered
/// controller's, a missing plugin library or a plugin of another ABI version.
std::vector<ControllerDefinition> loadExternalControllers(ConfigMap& root);

}  // namespace y6sim
