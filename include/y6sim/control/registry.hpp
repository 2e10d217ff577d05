// The controller registry: the one table of built-in controllers, each with its name, its
// display name, its YAML loader and its factory.
//
// Each built-in controller lives in one file, src/control/controllers/<name>.cpp, which defines
// `const RegisteredController& y6sim::registered::<name>()`: the ControllerSpec below and the
// loader of the controller's YAML block (control/loaders.hpp, not installed, as no YAML reader
// is). The build generates the table from the files in that folder (an explicit list the linker
// cannot drop, unlike self-registering static objects in a static library), so adding a
// controller is one C++ file and one YAML block of gains; nothing else lists controllers.
// Everything that needs the set of controllers reads this table: scenario validation, the CLI's
// help and errors, the run manifest the scripts read, and the tests parametrised over it.
// docs/controllers.md ("Adding a controller") has a worked example.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "y6sim/control/controller.hpp"
#include "y6sim/control/controller_model.hpp"
#include "y6sim/control/inner_loop.hpp"

namespace y6sim {

/// Makes a fresh controller for one run (each run has its own state); holds the config.
using ControllerFactory = std::function<std::unique_ptr<Controller>(const ControllerContext&)>;

/// A controller as one scenario configures it: level, rate, and a factory holding its config.
struct ControllerDefinition {
  std::string name;
  ControlLevel level = ControlLevel::kAcceleration;
  ControlRate rate = ControlRate::kPosition;
  ControllerFactory make;
  /// External controllers only (control/external.hpp): what runs it ("process: ..." or
  /// "plugin: ..."); empty for a registered one.
  std::string external;
  SetpointOptions setpoint;              ///< the feed-forward it sees (controller_model.hpp)
  std::optional<ControllerModel> model;  ///< the vehicle it assumes; absent: the nominal vehicle
  /// External controllers only: filesHash (control/external.hpp) of the plugin file, or
  /// of the program and the arguments naming files (a script), when it was loaded.
  std::string external_hash;
};

/// One built-in controller, as the registry describes it (its YAML loader: control/loaders.hpp).
struct ControllerSpec {
  std::string name;             ///< YAML block and `--controllers` name
  std::string display_name;     ///< name in tables and figures (e.g. "PID_FCU")
  std::string summary;          ///< one line: what it is (CLI help, manifest)
  int order = 0;                ///< place in tables and default lists (lower first, then by name)
  ControlLevel level = ControlLevel::kAcceleration;  ///< where its output enters the cascade
  ControlRate rate = ControlRate::kPosition;         ///< when it runs
  bool flies_reference = true;  ///< false: ignores the reference (open_loop); not in default lists
  /// `feedforward:` when the block does not say (pid_fcu: none, the others: reference).
  Feedforward default_feedforward = Feedforward::kReference;
  std::string needs;            ///< what a scenario must give when its loader can return nothing
};

/// Every built-in controller, ordered by (`order`, name).
const std::vector<ControllerSpec>& controllerRegistry();
/// The entry named `name`, or nullptr.
const ControllerSpec* findController(const std::string& name);
/// "pid_fcu, pid_pos, ann_pd, se3 or open_loop": every registered name, for messages.
std::string controllerNameList();
/// The registered controllers that fly a reference, in registry order.
std::vector<std::string> referenceControllerNames();

/// The shared inner loop and every controller a scenario can fly.
struct ControllerSet {
  InnerLoopParams inner_loop;
  std::vector<ControllerDefinition> definitions;  ///< registry order; open_loop only when configured

  const ControllerDefinition* find(const std::string& name) const;
  /// The definition of `name`; std::invalid_argument naming the known ones otherwise.
  const ControllerDefinition& get(const std::string& name) const;
};

}  // namespace y6sim
