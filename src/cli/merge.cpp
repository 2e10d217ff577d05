// `y6sim merge DIR... --out DIR`: the folders of a batch's shards (compare/sweep --shard K/N)
// joined into one, with compare.csv and the tables rebuilt from the per-run JSONs: byte-identical
// to the same batch flown in one process, wall-clock timing excepted (README, "Running a study on
// a cluster").
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

#include "cli/batch_outputs.hpp"
#include "cli/commands.hpp"
#include "cli/staged_folder.hpp"
#include "study/json_file.hpp"
#include "y6sim/config/config.hpp"
#include "y6sim/study/batch.hpp"
#include "y6sim/study/output.hpp"
#include "y6sim/study/run_file.hpp"

namespace fs = std::filesystem;

namespace y6sim::cli {
namespace {

struct MergeOptions {
  std::vector<std::string> dirs;
  std::string out;
  bool segments = false;  ///< summary tables per segment too (the batch's --segments)
};

std::string readWhole(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  if (!in) throw std::runtime_error("cannot read " + path);
  return ss.str();
}

/// The measured time per update of each run, from the shards' sweep timing CSVs.
std::map<std::string, double> sweepTimings(const std::vector<std::string>& dirs, const std::string& scenario) {
  std::map<std::string, double> out;
  for (const auto& d : dirs) {
    std::ifstream in(fs::path(d) / ("sweep_" + scenario + "_timing.csv"));
    std::string line;
    if (!std::getline(in, line)) continue;  // a shard without the file (interrupted): no times
    while (std::getline(in, line)) {
      const std::size_t comma = line.rfind(',');
      if (comma == std::string::npos) continue;
      try {
        out[line.substr(0, comma + 1)] = std::stod(line.substr(comma + 1));
      } catch (const std::exception&) {
        // "nan" or damaged: no time for that run
      }
    }
  }
  return out;
}

/// The shards' `reproduce` object (manifest.json) and resolved scenarios (scenarios/*.yaml):
/// the same in every shard of a batch, so the merged folder reproduces itself as the one-machine
/// batch's does. Shards without a manifest (an older version) give none.
struct StudyFiles {
  std::string reproduce_json;
  std::map<std::string, std::string> scenarios;  ///< path below scenarios/ -> content
};
StudyFiles studyFiles(const std::vector<std::string>& dirs) {
  StudyFiles f;
  std::string from;
  for (const auto& d : dirs) {
    const fs::path manifest = fs::path(d) / "manifest.json";
    std::error_code ec;
    if (!fs::exists(fs::symlink_status(manifest, ec))) continue;
    ManifestFile m;
    try {
      m = readManifestFile(manifest.string());  // bounded, like the run files
    } catch (const std::runtime_error& e) {
      throw std::invalid_argument(std::string("merge: ") + e.what());
    }
    if (!m.has_reproduce) continue;
    const std::string rep = m.reproduce.dump();
    if (from.empty()) {
      f.reproduce_json = rep;
      from = manifest.string();
      for (const char* sub : {"", "nominal"}) {
        for (const auto& e : fs::directory_iterator(fs::path(d) / "scenarios" / sub, ec)) {
          if (e.is_regular_file() && e.path().extension() == ".yaml") {
            f.scenarios[(fs::path(sub) / e.path().filename()).string()] = readWhole(e.path().string());
          }
        }
      }
    } else if (rep != f.reproduce_json) {
      throw std::invalid_argument("merge: the shards describe their batch differently: the 'reproduce' object of " +
                                  manifest.string() + " differs from that of " + from);
    }
  }
  return f;
}

/// Whether `inner` is `outer` or lies inside it (after symlinks).
bool within(const std::string& outer, const std::string& inner) {
  const fs::path rel = fs::weakly_canonical(inner).lexically_relative(fs::weakly_canonical(outer));
  return !rel.empty() && *rel.begin() != "..";
}

int runMerge(const MergeOptions& o) {
  // A signal before the swap leaves --out as it was (the staging folder and the lock removed).
  const SignalFlag signals;
  struct Entry {
    RunFile file;
    std::string path;
    std::vector<std::string> components;  ///< below runs/
  };
  std::vector<Entry> entries;
  for (const auto& d : o.dirs) {
    // --out must not be an input or lie inside one (the merge would be written into a shard and
    // read as part of it next time); an input may lie inside --out, outside what a merge replaces.
    if (within(d, o.out)) {
      throw std::invalid_argument("merge: --out " + o.out + " is the input folder " + d + " or lies inside it");
    }
    for (const char* replaced : {"runs", "scenarios"}) {
      if (within((fs::path(o.out) / replaced).string(), d)) {
        throw std::invalid_argument("merge: the input folder " + d + " lies inside " + o.out + "/" + replaced +
                                    ", which the merge replaces");
      }
    }
    const std::vector<std::string> files = runFilesUnder(d);
    if (files.empty()) {
      // A shard of an array with more shards than runs flies nothing: its folder holds the
      // manifest and no run file, and is merged as the empty shard it is.
      std::error_code ec;
      if (fs::is_regular_file(fs::path(d) / "manifest.json", ec)) continue;
      throw std::invalid_argument("merge: " + d + " holds no run JSON under runs/ and no manifest.json (not a shard's folder)");
    }
    for (const auto& f : files) {
      Entry e{readRunFile(f), f, {}};
      if (!e.file.has_batch) throw std::invalid_argument("merge: " + f + " is not part of a compare or sweep batch");
      for (const auto& c : fs::path(f).lexically_relative(fs::path(d) / "runs")) e.components.push_back(c.string());
      entries.push_back(std::move(e));
    }
  }
  if (entries.empty()) throw std::invalid_argument("merge: none of the input folders holds a run JSON under runs/");
  const Entry& first = entries.front();
  std::map<std::string, const Entry*> external;  // an external controller -> the first file of it
  for (const auto& e : entries) {
    if (e.file.version != first.file.version) {
      throw std::invalid_argument("merge: refusing a mix of y6sim versions: " + first.path + " was written by y6sim " +
                                  first.file.version + ", " + e.path + " by y6sim " + e.file.version);
    }
    if (e.file.build != first.file.build) {
      const auto shown = [](const std::string& b) { return b.empty() ? std::string("(none recorded)") : b; };
      throw std::invalid_argument("merge: refusing a mix of builds: " + first.path + " was written by build " +
                                  shown(first.file.build) + ", " + e.path + " by build " + shown(e.file.build) +
                                  " (fly the other shards again with this build, or all with one)");
    }
    if (!e.file.record.controller_external.empty()) {
      const Entry*& seen = external[e.file.record.controller];
      if (!seen) seen = &e;
      if (seen->file.record.controller_external_hash != e.file.record.controller_external_hash) {
        throw std::invalid_argument("merge: refusing a mix of external controller files: " + seen->path + " flew " +
                                    e.file.record.controller + " with files of hash " +
                                    seen->file.record.controller_external_hash + ", " + e.path + " with " +
                                    e.file.record.controller_external_hash + " (controller_info's external_hash)");
      }
    }
    if (e.file.batch.hash != first.file.batch.hash) {
      throw std::invalid_argument("merge: refusing a mix of batches: " + first.path + " belongs to batch " +
                                  first.file.batch.hash + ", " + e.path + " to batch " + e.file.batch.hash +
                                  " (other scenarios, --set, controllers, seeds or sweep points)");
    }
  }
  const BatchIdentity& batch = first.file.batch;
  if (batch.runs > kMaxBatchRuns) {
    throw std::invalid_argument("merge: " + first.path + ": a batch holds at most " + std::to_string(kMaxBatchRuns) +
                                " runs, got " + std::to_string(batch.runs));
  }
  std::vector<const Entry*> by_index(batch.runs, nullptr);
  for (const auto& e : entries) {
    const std::size_t i = e.file.record.run_index;
    // A run file names its batch's run: its folder and name must be those of its scenario,
    // controller and seed, and both must be the batch's (a tampered or misplaced file is refused).
    const RunRecord& r = e.file.record;
    const std::string name = e.components.empty() ? "" : e.components.back();
    const std::string suffix = "_seed" + std::to_string(r.seed) + ".json";
    const auto listed = [](const std::vector<std::string>& list, const std::string& x) {
      return std::find(list.begin(), list.end(), x) != list.end();
    };
    if (e.file.batch.runs != batch.runs || e.components.size() != 2 || e.components[0] != r.scenario ||
        name.rfind(r.controller + "_", 0) != 0 || name.size() < suffix.size() ||
        name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0 ||
        !listed(batch.scenarios, r.scenario) || !listed(batch.controllers, r.controller)) {
      throw std::invalid_argument("merge: " + e.path + ": not the run file of its batch's run " + std::to_string(i) +
                                  " (scenario '" + r.scenario + "', controller '" + r.controller + "', seed " +
                                  std::to_string(r.seed) + ")");
    }
    if (i >= batch.runs) throw std::invalid_argument("merge: " + e.path + ": run index " + std::to_string(i) + " out of range");
    if (by_index[i] && by_index[i]->file.record.config_hash != e.file.record.config_hash) {
      throw std::invalid_argument("merge: run " + std::to_string(i) + " differs between " + by_index[i]->path + " and " + e.path);
    }
    if (!by_index[i]) by_index[i] = &e;
  }
  std::vector<std::size_t> missing;
  for (std::size_t i = 0; i < batch.runs; ++i) {
    if (!by_index[i]) missing.push_back(i);
  }
  if (!missing.empty()) {
    std::string list;
    for (std::size_t k = 0; k < std::min<std::size_t>(missing.size(), 20); ++k) list += (k ? ", " : "") + std::to_string(missing[k]);
    throw std::invalid_argument("merge: " + std::to_string(missing.size()) + " of " + std::to_string(batch.runs) +
                                " runs of the batch are missing (run indices " + list +
                                (missing.size() > 20 ? ", ..." : "") + "; see --list-runs; fly them with --resume)");
  }
  // A tampered index (seed 1's run under two indices, seed 2's under none) is refused: each
  // run of the batch once, and the files' config hashes in index order make the batch's hash.
  std::map<std::string, std::size_t> run_of;
  std::vector<std::string> hashes;
  for (std::size_t i = 0; i < batch.runs; ++i) {
    const RunRecord& r = by_index[i]->file.record;
    const std::string key = r.scenario + " / " + (r.sweep_value.empty() ? "" : r.sweep_value + " / ") + r.controller +
                            " / seed " + std::to_string(r.seed);
    const auto [it, fresh] = run_of.emplace(key, i);
    if (!fresh) {
      throw std::invalid_argument("merge: runs " + std::to_string(it->second) + " (" + by_index[it->second]->path +
                                  ") and " + std::to_string(i) + " (" + by_index[i]->path + ") are both " + key +
                                  ": a tampered or misplaced run file");
    }
    hashes.push_back(r.config_hash);
  }
  if (batchHash(batch.command, batch.sweep_keys, hashes) != batch.hash) {
    throw std::invalid_argument("merge: the run files' config hashes, in run-index order, do not make their batch's hash " +
                                batch.hash + " (a run file edited, or copied from another batch)");
  }
  const StudyFiles study = studyFiles(o.dirs);
  OutputLock lock(o.out);
  // Everything is written into a staging folder inside --out and swapped in at the end, so that
  // a signal, a full disk or a failed write leaves an earlier merge there whole.
  StagedFolder stage(o.out);
  const std::string& to = stage.path();
  for (const auto& [name, content] : study.scenarios) {
    std::vector<std::string> components = {"scenarios"};
    for (const auto& c : fs::path(name)) components.push_back(c.string());
    writeFileAtomic(outputPath(to, components), content);
  }
  std::vector<RunRecord> records;
  for (const Entry* e : by_index) {
    signals.throwIfRaised("merge");
    std::vector<std::string> components = {"runs"};
    components.insert(components.end(), e->components.begin(), e->components.end());
    writeFileAtomic(outputPath(to, components), readWhole(e->path));
    records.push_back(e->file.record);
  }
  std::vector<std::string> errors;
  ManifestBatch manifest = manifestOf(batch.command, records, batch.sweep_keys);
  manifest.invocation_json = invocationJson();
  manifest.reproduce_json = study.reproduce_json;
  writeFileAtomic(outputPath(to, {"manifest.json"}), manifestJson(manifest));
  if (batch.command == "sweep") {
    const std::map<std::string, double> times = sweepTimings(o.dirs, batch.sweep_scenario);
    for (auto& r : records) {
      const auto it = times.find(sweepTimingRowKey(r));
      r.controller_ms_per_update = it != times.end() ? it->second : std::nan("");
    }
    writeSweepAggregates(to, batch.sweep_scenario, batch.sweep_keys, records, o.segments, errors, o.out);
  } else {
    writeCompareAggregates(to, records, o.segments, errors, o.out);
  }
  if (!errors.empty()) {
    for (const auto& e : errors) std::cerr << "error: " << printableText(e) << '\n';
    std::cerr << "merge: nothing replaced in " << o.out << " (the errors above)\n";
    return 1;
  }
  signals.throwIfRaised("merge");
  stage.commit();
  std::cerr << "merged " << records.size() << " runs from " << o.dirs.size() << " folders into " << o.out << '\n';
  return 0;
}



}  // namespace

void setupMerge(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<MergeOptions>();
  CLI::App* sub = app.add_subcommand("merge", "Join the shard folders of one batch and rebuild its CSV and tables");
  sub->add_option("dirs", opt->dirs, "the shards' --out folders")->required()->check(CLI::ExistingDirectory);
  sub->add_option("--out", opt->out, "the merged folder")->required();
  sub->add_flag("--segments", opt->segments, "summary tables of each trajectory segment too (as the batch's --segments)");
  sub->callback([opt, &exit_code]() {
    try {
      exit_code = runMerge(*opt);
    } catch (const std::runtime_error& e) {
      // Interrupted, or a write that failed: the folder is as it was, the lock removed.
      const std::string what = e.what();
      std::cerr << "error: " << printableText(what) << '\n';
      exit_code = what.find("interrupted by a signal") != std::string::npos ? 130 : 1;
    }
  });
}

}  // namespace y6sim::cli
