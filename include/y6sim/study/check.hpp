// The regression gate `y6sim check`: a current batch against a baseline batch, run by run
// (README, "Regression gate"; docs/metrics.md, "Paired comparisons and the regression gate").
//
// Runs are paired by scenario, sweep point, controller and seed; the seed sets must match. For
// each (scenario, point, controller, segment, metric) the paired differences d = current -
// baseline give the mean, its 95 % t-interval and the exact Wilcoxon signed-rank p; the
// p-values of the gated tests are Holm-corrected together. The gated metrics are the primary
// list gatedMetricNames() (two truth error metrics, lower is better, so that 10 seeds suffice
// for up to 12 scenario x controller groups); the other error metrics (errorMetricNames()) and
// every other metric of the run files (the per-axis MAE, the est_* errors of the estimate,
// speed, acceleration, tilt, duration) are reported only.
// Verdicts: worse (relative mean difference above the tolerance and Holm p < alpha), better
// (the mirror image), same. A gated test whose seeds cannot reach alpha after Holm's correction
// (m x 2 / 2^n >= alpha, m the gated tests of the check) is judged by the tolerance alone:
// worse when every paired difference exceeds tolerance x |baseline|. A check none of whose
// gated tests can reach alpha is blind: it cannot pass (CheckOutcome::kCannotJudge) unless the
// blind verdicts are accepted (CheckOptions::allow_blind); one with nothing gated never passes.
// A gated metric defined (finite) in one batch and not the other for some seed, or whose means
// overflow, cannot be judged and is worse.
#pragma once

#include <string>
#include <vector>

#include "y6sim/study/batch.hpp"
#include "y6sim/study/metrics.hpp"

namespace y6sim {

/// The metrics the gate judges (its primary set), in table order: the one list (README and
/// docs/metrics.md repeat it, tests/test_check.cpp pins it). A subset of errorMetricNames().
const std::vector<std::string>& gatedMetricNames();
/// Whether `d` is one of gatedMetricNames().
bool isGatedMetric(const MetricDefinition& d);
/// The truth's error metrics in table order (the summary tables' columns and the paired
/// comparisons of tables.md): the gated ones and those reported beside them.
const std::vector<std::string>& errorMetricNames();
bool isErrorMetric(const MetricDefinition& d);

struct CheckOptions {
  double tolerance = 0.02;  ///< relative change that matters (fraction of the baseline mean)
  double alpha = 0.05;      ///< significance level after Holm's correction
  bool segments = false;    ///< each trajectory segment too, not only "whole"
  bool allow_blind = false; ///< a blind check (no gated test can reach alpha) is judged by the tolerance alone
};

/// The fewest paired seeds n with which m Holm-corrected gated tests can reach `alpha`: the
/// smallest n with m x 2 / 2^n < alpha (2 / 2^n: the smallest exact two-sided Wilcoxon or
/// McNemar p of n pairs).
std::size_t minSeedsForGate(std::size_t m, double alpha);

enum class CheckVerdict { kSame, kWorse, kBetter, kReported };
const char* toString(CheckVerdict v);

struct CheckRow {
  std::string scenario, point, controller, segment, metric;
  bool gated = false;
  std::size_t n = 0;                  ///< paired seeds with finite values in both
  double baseline_mean = 0.0, current_mean = 0.0;
  double mean_diff = 0.0, half_width = 0.0;  ///< current - baseline, 95 % t half-width
  double relative = 0.0;              ///< mean_diff / |baseline_mean|
  double p = 1.0, p_holm = 1.0;       ///< Wilcoxon, and after Holm (gated tests only)
  bool tested = false;                ///< counted in Holm's correction
  bool tolerance_only = false;        ///< its n cannot reach alpha after Holm: judged by the tolerance alone
  bool every_seed_worse = false, every_seed_better = false;  ///< each paired difference beyond the tolerance, one way
  /// Seeds whose value is defined (finite) in one batch only: a gated metric that appears or
  /// disappears is worse whatever the others say, as is one whose means are not finite.
  std::size_t one_sided = 0;
  /// The survival row of a scenario with faults: means are survival rates, p is McNemar's exact
  /// test over the seeds whose status changed (docs/faults.md).
  bool survival = false;
  CheckVerdict verdict = CheckVerdict::kSame;
};

/// What a check says: exit codes 0, 1 and 2 of `y6sim check`.
enum class CheckOutcome { kPass, kWorse, kCannotJudge };

struct CheckResult {
  std::vector<CheckRow> rows;
  std::vector<std::string> status_changes;  ///< pairs completed in the baseline, not in the current (worse)
  /// Segments of a (scenario, point, controller) present in one batch only for some seeds (not compared).
  std::vector<std::string> one_batch_segments;
  std::size_t pairs = 0;
  std::size_t gated_tests = 0;  ///< m: the judgeable gated rows (Holm's family at most)
  std::size_t reachable = 0;    ///< of them, those whose seeds can reach alpha after Holm
  std::size_t max_seeds = 0;    ///< the most paired seeds of a gated row
  bool worse() const;
  /// No gated test can reach alpha (or nothing could be gated at all): the tolerance alone judged.
  bool blind() const { return reachable == 0; }
  CheckOutcome outcome(const CheckOptions& o) const;
  /// Why the check is blind, one sentence ("" when it is not).
  std::string blindReason(const CheckOptions& o) const;
};

/// Compares the records; std::invalid_argument naming the unpaired runs when the two batches do
/// not hold the same (scenario, point, controller, seed) set, or a run twice.
CheckResult checkBatches(const std::vector<RunRecord>& baseline, const std::vector<RunRecord>& current,
                         const CheckOptions& options);

/// check.md and check.junit.xml.
std::string checkMarkdown(const CheckResult& r, const CheckOptions& o, const std::string& baseline_dir,
                          const std::string& current_dir);
std::string checkJunitXml(const CheckResult& r, const CheckOptions& o);

}  // namespace y6sim
