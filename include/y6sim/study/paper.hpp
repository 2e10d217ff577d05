// The paper's published numbers, read from scenarios/paper/paper_tables.yaml, which the build
// compiles into the binary (so an installed y6sim and the scripts need no source tree), and the
// manifest that tells the scripts what a batch holds.
//
// `paperData()` parses the embedded file once. `manifestJson()` is the manifest.json that
// compare, sweep and run write into their output folder: the y6sim version, every registered
// controller (name, display name, summary, level, rate), the batch (command, scenarios,
// controllers, seeds), the sweep (key and values, or null) and the paper's numbers as JSON.
// docs/metrics.md ("Outputs") documents the format.
#pragma once

#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "y6sim/control/registry.hpp"

namespace y6sim {

struct RunRecord;  // study/batch.hpp

/// One column of a paper table: its heading, our metric, and the paper's value per controller.
struct PaperColumn {
  std::string title;              ///< heading as the paper prints it, with its unit
  std::string metric;             ///< the metric of ours it is compared with
  bool higher_is_better = false;
  std::string note;               ///< the definition, for the table's legend
  std::map<std::string, double> paper;  ///< controller -> published value (absent: none)
};

struct PaperTable {
  std::string id, title;
  std::string scenario;  ///< our scenario name
  std::string label;     ///< the paper's row label
  std::vector<PaperColumn> columns;
};

struct PaperSweepRow {
  std::string value;  ///< the swept value as text (e.g. "3")
  double time_ms = 0.0, error_m = 0.0;
};

struct PaperSweep {
  std::string id, title, key, scenario, controller, note;
  std::vector<PaperSweepRow> rows;
};

/// One of the paper's central claims (paper_tables.yaml `claims`), checked by the report in both
/// pipelines. kind "relative_difference": controller a against b on the paper column `metric` of
/// table `table` (the paper's value comes from that table); "final_hover": `controller`'s motion
/// in segment `segment` of `scenario` after the reference ends; "flat_sweep": the error column of
/// sweep `sweep` is flat in the swept value. Keys a kind does not use are empty.
struct PaperClaim {
  std::string id, kind, text;
  std::string table, metric, a, b;                ///< relative_difference
  std::string scenario, segment, controller;      ///< final_hover
  std::string sweep;                              ///< flat_sweep
};

/// One of the paper's statements on its figures (paper_tables.yaml `figure_statements`), checked on
/// the plotted flights: `check` names the check, `segment` the segment it reads, `radius_m` the
/// distance of first_near_end (NaN for the others).
struct PaperStatement {
  std::string check, segment, text;
  double radius_m = std::numeric_limits<double>::quiet_NaN();
};

struct PaperData {
  std::string source;
  std::vector<PaperClaim> claims;
  std::string statements_scenario;            ///< the scenario whose plotted flights the statements are checked on
  std::vector<PaperStatement> statements;
  std::vector<PaperTable> tables;
  std::vector<PaperSweep> sweeps;
  std::string max_deviation_scenario;
  std::map<std::string, std::map<std::string, double>> max_deviation;  ///< segment -> controller -> m
};

/// The embedded paper_tables.yaml, parsed (once).
const PaperData& paperData();
/// The embedded file's text.
const char* paperTablesYaml();

/// What a batch holds, for the manifest.
struct ManifestBatch {
  std::string command;  ///< "compare", "sweep" or "run"
  std::vector<std::string> scenarios, controllers;
  std::vector<std::uint64_t> seeds;
  std::optional<std::string> sweep_key;
  std::vector<std::string> sweep_values;
  /// External controllers of the batch (control/external.hpp), listed after the registry's.
  std::vector<ControllerDefinition> external;
  /// One-line JSON objects, each written when not empty (README, "A results folder that
  /// reproduces itself"): how this process was started, what defines the batch (rerun reads
  /// it), and for a rerun its own start.
  std::string invocation_json, reproduce_json, rerun_json;
};

/// Adds `d` to `batch.external` when it is an external controller not listed yet.
void addExternal(ManifestBatch& batch, const ControllerDefinition& d);

std::string manifestJson(const ManifestBatch& batch);

/// Adds the external controller a run record names (its route, level and rate; merge.cpp
/// rebuilds a manifest from run files this way); nothing for a registered controller.
void addExternal(ManifestBatch& batch, const RunRecord& r);

/// The JSON object of a run's controller: its registry entry ({"name", "display_name", "level",
/// "rate"}), or for an external controller the same keys from the record plus "external" (what
/// runs it); null when neither is known.
std::string controllerInfoJson(const RunRecord& r);

}  // namespace y6sim
