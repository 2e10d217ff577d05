// Scenario files: everything one study needs, read strictly from YAML with includes.
//
// A scenario is a YAML map with the blocks `vehicle`, `inner_loop`, one block per registered
// controller (its gains, e.g. `pid_fcu`, `ann_pd`; control/registry.hpp), `wind`, `gps`,
// `estimator`, `trajectory`, `rates`, `integrator`, `metrics` and the keys `name`,
// `description`, `controllers` (default: every registered controller that flies a reference),
// `seed`, `duration_s`. `include:` lists files
// (paths relative to the including file) whose maps are merged first, in order; the scenario's
// own keys then override them key by key (maps merge recursively, anything else replaces), so a
// scenario can include the default vehicle and change only its mass. Errors name the file each
// key came from. `--set key.path=value` overrides (the sweep command) apply last.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "y6sim/config/drawn_value.hpp"
#include "y6sim/control/registry.hpp"
#include "y6sim/scenario/simulation_setup.hpp"

namespace y6sim {


/// Upper bounds of what a scenario may ask for (README, "What validate guarantees").
constexpr double kMaxFlight_s = 7200.0;         ///< flight duration (s)
constexpr double kMaxPathLength_m = 100000.0;   ///< length of the reference path (m)
constexpr double kMaxRate_hz = 10000.0;         ///< any rate: inner loop, turbulence, GPS, log, metrics (Hz)
constexpr double kMinLogRate_hz = 1.0;          ///< a time series is logged at >= 1 Hz (or not at all)

/// One `key.path=value` override; the value is parsed as YAML (a number, a string, [a, b]...).
struct ConfigOverride {
  std::string key_path;
  std::string value;
  /// The command-line option that gave it (`--set`, sweep's `--fix` or `--range`): what its
  /// errors name (config.hpp, isCommandLineOrigin).
  std::string option = "--set";
};

/// Parses "key.path=value" (std::invalid_argument when there is no '=' or the key is empty),
/// as given by `option`.
ConfigOverride parseOverride(const std::string& text, const std::string& option = "--set");

struct ScenarioSource;  // the merged tree of a scenario (scenario.cpp)

struct Scenario {
  std::string file;                      ///< the scenario file
  std::string name;                      ///< `name:` (default: file stem)
  std::string description;
  std::vector<std::string> controllers;  ///< default controller set of compare and run
  std::uint64_t seed = 1;                ///< default seed
  ControllerSet controller_set;          ///< the inner loop and every controller it can fly
  SimulationSetup setup;                 ///< everything but the controller (see setupFor)
  double metrics_rate_hz = 50.0;         ///< metric sampling rate (Hz)
  /// Metrics use the truth from this time on (s): the vehicle starts in trim hover without wind
  /// compensation, and the first seconds of settling into the wind are not part of the study.
  double metrics_start_s = 0.0;
  /// Every key written as a distribution (README, "Random parameters"), with the value read: its
  /// nominal value in a scenario as loaded, its draw in one from `scenarioForSeed`. Empty: the
  /// scenario has no random parameters.
  std::vector<DrawnValue> parameters;
  bool random() const { return !parameters.empty(); }
  /// `controller_model.knows: truth`: the controllers are built for each seed's drawn vehicle;
  /// false (the default): for the nominal vehicle, the draws being unknown to them. A swept value
  /// changes the nominal vehicle, so the controllers always know it.
  bool controllers_know_truth = false;
  /// What the controllers were told, for the tables' legends ("" when nothing is drawn).
  std::string knowledgeText() const;
  /// The merged tree the scenario was read from (kept to draw it again for each seed).
  std::shared_ptr<const ScenarioSource> source;
  /// The merged tree (after includes and --set) as config/canonical.hpp's canonical text: what
  /// the config hash of a run is taken over (never the file's path).
  std::string canonical_config;
};

/// Loads, merges and validates a scenario file (ConfigError on any problem). Distributions read
/// as their nominal values.
/// `includes` (the command line's --include FILE) are merged as if they were the last entries of
/// the scenario's own `include:` list (paths as given, relative to the working directory).
Scenario loadScenario(const std::string& path, const std::vector<ConfigOverride>& overrides = {},
                      const std::vector<std::string>& includes = {});

/// A scenario's merged tree as a study folder keeps it, so that the batch can be flown again
/// without its source files (`y6sim rerun`; README, "A results folder that reproduces itself").
struct ScenarioSnapshot {
  std::string yaml;  ///< the merged tree (includes and --set applied) as block YAML; validate reads it
  /// The numbers its distributions replaced (what a `scale_normal` scales), as a fragment that
  /// `yaml` includes from `nominal/<name>.yaml` beside it ("" when there are none; a value
  /// inside a list cannot be written so and is in `beneath` only).
  std::string nominal_yaml;
  /// Key path -> the file (absolute) or `--set` it came from: relative paths in the tree (an
  /// external program, an open-loop CSV) resolve against it, and errors blame it, as first read.
  std::vector<std::pair<std::string, std::string>> origins;
  /// Key path -> what a distribution replaced (one-line YAML): what a `scale_normal` scales.
  std::vector<std::pair<std::string, std::string>> beneath;
  /// Key path -> the distribution written there (one-line YAML), one per random parameter.
  std::vector<std::pair<std::string, std::string>> distributions;
  /// Whether `yaml` reads back to the same tree (the same canonical text, so the same config
  /// hashes); false for a tree the YAML emitter cannot write faithfully (then rerun refuses).
  bool faithful = false;
};

/// The snapshot of a loaded scenario (its merged tree, before any draw).
ScenarioSnapshot snapshotOf(const Scenario& scenario);

/// snapshotOf(scenario).yaml alone, without the rest of the snapshot (the read-back check, the
/// origins, the distributions): what the replay file attaches (study/flight_mcap.hpp), a
/// fraction of the cost.
std::string snapshotYaml(const Scenario& scenario);

/// Loads a scenario from a snapshot's YAML file with the snapshot's origins and what its
/// distributions replaced, then `overrides` (a sweep point's keys) as loadScenario does.
Scenario loadSnapshot(const std::string& yaml_path, const ScenarioSnapshot& meta,
                      const std::vector<ConfigOverride>& overrides = {});

/// The scenario as flown at `seed`: a random scenario read again from its tree with every
/// distribution drawn from the seed's streams (ConfigError, naming the key and the draw, when a
/// draw leaves its key's valid range); any other scenario unchanged. Safe to call from several
/// threads at once.
Scenario scenarioForSeed(const Scenario& scenario, std::uint64_t seed);

/// Validates a file meant for `include:` (vehicle, gains and environment blocks, no trajectory).
void validateFragment(const std::string& path);

/// What `y6sim validate` checks: a file with any scenario-level key is a scenario, loaded as
/// `run` would load it (with `overrides`); any other is an include fragment. Returns the "ok"
/// line; throws ConfigError (or std::invalid_argument for a bad override) otherwise. The random
/// parameters of a scenario are checked at their nominal values, and drawn for each of `seeds`.
/// `warnings` (optional) receives what is accepted but suspect: a reference the vehicle cannot fly
/// (scenario/feasibility.hpp, at the default limits), as "PATH: warning: trajectory: ...".
std::string validateFile(const std::string& path, const std::vector<ConfigOverride>& overrides = {},
                         const std::vector<std::uint64_t>& seeds = {}, const std::vector<std::string>& includes = {},
                         std::vector<std::string>* warnings = nullptr);

/// The simulation setup of one controller and seed of a scenario as read (a random scenario is
/// first drawn by scenarioForSeed). `controller` is one of the scenario's controller set
/// (open_loop needs the scenario's `open_loop:` block); std::invalid_argument otherwise.
/// `definition` (optional) flies instead of the named controller (a controller made in code).
SimulationSetup setupFor(const Scenario& scenario, const std::string& controller, std::uint64_t seed,
                         const ControllerDefinition* definition = nullptr);

}  // namespace y6sim
