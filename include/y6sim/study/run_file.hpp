// Per-run JSON files of a batch and what `y6sim merge`, `--resume` and `y6sim check` need from
// them (README, "Running a study on a cluster").
//
// A batch's canonical order is scenario, then sweep point, then controller, then seed; run i
// of it goes to shard (i mod N) + 1. Each run's JSON names its place in that order and the
// batch it belongs to (BatchIdentity), carries its numbers at 17 significant digits and its
// config hash: a hash of the canonical merged scenario (config/canonical.hpp; after includes
// and --set, independent of file paths), the controller and the seed. Reading a JSON back
// gives the RunRecord the batch's CSV and tables were built from, bit for bit.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "y6sim/study/batch.hpp"

namespace y6sim {

/// What every run JSON of one batch shares.
struct BatchIdentity {
  std::string command;                   ///< "compare" or "sweep"
  std::vector<std::string> scenarios;    ///< in batch order
  std::vector<std::string> controllers;  ///< in order of first appearance
  std::vector<std::string> sweep_keys;   ///< swept keys (sweep only)
  std::string sweep_scenario;            ///< the swept scenario's name (sweep only)
  std::size_t runs = 0;                  ///< runs in the whole batch (all shards)
  std::string hash;                      ///< batchHash of the whole batch's config hashes
  std::string version;                   ///< y6sim version that wrote it
};

/// Config hash of one run (16 hex digits).
std::string configHash(const std::string& canonical_scenario, const std::string& controller, std::uint64_t seed);

/// Hash of a batch: of the command, the swept keys and every run's config hash in order.
std::string batchHash(const std::string& command, const std::vector<std::string>& sweep_keys,
                      const std::vector<std::string>& config_hashes);

/// What readRunFile accepts at most: the file's size (checked before reading), the nesting
/// of its objects and lists, its values in all, the entries of one list (segments, faults, a
/// batch's scenarios, controllers and swept keys) and the keys of one object (parameters, sweep
/// values, a segment's metrics).
constexpr std::uintmax_t kRunFileMaxBytes = std::uintmax_t{64} << 20;
constexpr int kRunFileMaxDepth = 16;
constexpr std::size_t kRunFileMaxValues = 8'000'000;
constexpr std::size_t kRunFileMaxEntries = 100'000;
constexpr std::size_t kRunFileMaxKeys = 10'000;

/// A run JSON read back (metricsJson's format) with nlohmann's JSON parser within the bounds
/// above; a metric the file lacks (written before it existed) reads as NaN. std::runtime_error naming the file and the
/// problem when it cannot be read, is incomplete or is not a run JSON of this format.
struct RunFile {
  RunRecord record;
  bool has_batch = false;
  BatchIdentity batch;
  std::string version;
  std::string build;  ///< `y6sim_build`, the buildId() that wrote it ("" in files written before builds were recorded)
};
RunFile readRunFile(const std::string& path);

/// Every `*.json` under `dir/runs/`, sorted by path ("" list when there is none).
std::vector<std::string> runFilesUnder(const std::string& dir);

/// Shard K of N (1 <= K <= N); N = 0: the whole batch.
struct Shard {
  std::size_t k = 0, n = 0;
  bool holds(std::size_t run_index) const { return n == 0 || run_index % n + 1 == k; }
};
/// "K/N" with whole numbers 1 <= K <= N (std::invalid_argument naming the fault).
Shard parseShard(const std::string& text);
/// The shard of a Slurm array task: K = (SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN) /
/// SLURM_ARRAY_TASK_STEP + 1 (STEP 1 when unset), N = SLURM_ARRAY_TASK_COUNT, read through
/// `env` (e.g. std::getenv); the whole batch when SLURM_ARRAY_TASK_ID is unset.
/// std::invalid_argument when a variable is missing or not a whole number, or K is not a whole
/// number in 1..N.
Shard shardFromSlurm(const std::function<const char*(const char*)>& env);

}  // namespace y6sim
