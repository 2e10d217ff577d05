// The aggregate files of a batch (compare.csv and tables.md; a sweep's CSV, timing CSV and
// table) and its manifest, written by `compare`/`sweep` after their runs and by `merge` from
// the per-run JSONs, with the same functions so that both give the same bytes.
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "y6sim/scenario/scenario.hpp"
#include "y6sim/study/batch.hpp"
#include "y6sim/study/paper.hpp"

namespace y6sim::cli {

/// What the manifest lists for these records (order of first appearance).
ManifestBatch manifestOf(const std::string& command, const std::vector<RunRecord>& records,
                         const std::vector<std::string>& sweep_keys);

/// compare.csv and tables.md (paper tables, then paired comparisons); printed too. Write
/// failures are added to `errors`. `shown`: the folder the "wrote" line names ("" : `out`; merge
/// writes into a staging folder that becomes `shown`).
void writeCompareAggregates(const std::string& out, const std::vector<RunRecord>& records, bool segments,
                            std::vector<std::string>& errors, const std::string& shown = "");

/// sweep_<scenario>.csv, _timing.csv (wall-clock: not deterministic) and .md.
void writeSweepAggregates(const std::string& out, const std::string& scenario, const std::vector<std::string>& keys,
                          const std::vector<RunRecord>& records, bool segments, std::vector<std::string>& errors,
                          const std::string& shown = "");

/// Writes each scenario's snapshot as `out/scenarios/<name>.yaml` (and its nominal fragment as
/// `out/scenarios/nominal/<name>.yaml`), before flying: `rerun` and `export` read them.
void writeSnapshots(const std::string& out, const std::vector<std::string>& names,
                    const std::vector<ScenarioSnapshot>& snapshots);

/// The snapshot's metadata (origins, values beneath, distributions) of one scenario entry of a
/// manifest's `reproduce.scenarios`: with the folder's scenarios/<name>.yaml, what `rerun` and
/// `export` load (loadSnapshot) to fly that scenario as the batch did. nlohmann's exceptions
/// when the entry is malformed.
ScenarioSnapshot snapshotOfReproduce(const nlohmann::ordered_json& entry);

/// The leading fields of a run's row in the sweep timing CSV ("scenario,controller,seed,values...,").
std::string sweepTimingRowKey(const RunRecord& r);

}  // namespace y6sim::cli
