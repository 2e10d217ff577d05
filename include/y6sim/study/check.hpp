// The regression gate `y6sim check`: a current batch against a baseline batch, run by run
// (README, "Regression gate"; docs/metrics.md, "Paired comparisons and the regression gate").
//
// Runs are paired by scenario, sweep point, controller and seed; the seed sets must match. For
// each (scenario, point, controller, segment, metric) the paired differences d = current -
// baseline give the mean, its 95 % t-interval and the exact Wilcoxon signed-rank p; the
// p-values of the gated tests are Holm-corrected together. The gated metrics are the list
// gatedMetricNames() (truth error metrics, lower is better); every other metric of the run files
// (the per-axis MAE, the est_* errors of the estimate, speed, acceleration, tilt, duration) is
// reported only.
// Verdicts: worse (relative mean difference above the tolerance and Holm p < alpha), better
// (the mirror image), same; with fewer than 6 paired seeds (where p < 0.05 is out of reach)
// by the tolerance alone: worse when every paired difference exceeds tolerance x |baseline|.
// A gated metric defined (finite) in one batch and not the other for some seed, or whose means
// overflow, cannot be judged and is worse.
#pragma once

#include <string>
#include <vector>

#include "y6sim/study/batch.hpp"
#include "y6sim/study/metrics.hpp"

namespace y6sim {

/// The metrics the gate judges, in table order: the one list (README and docs/metrics.md
/// repeat it, tests/test_check.cpp pins it).
const std::vector<std::string>& gatedMetricNames();
/// Whether `d` is one of gatedMetricNames().
bool isGatedMetric(const MetricDefinition& d);

struct CheckOptions {
  double tolerance = 0.02;  ///< relative change that matters (fraction of the baseline mean)
  double alpha = 0.05;      ///< significance level after Holm's correction
  bool segments = false;    ///< each trajectory segment too, not only "whole"
};

/// Fewer paired seeds than this cannot reach p < 0.05 (exact two-sided Wilcoxon: 2 / 2^n).
constexpr std::size_t kMinSeedsForTest = 6;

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
  bool tolerance_only = false;        ///< fewer than kMinSeedsForTest: judged by the tolerance alone
  /// Seeds whose value is defined (finite) in one batch only: a gated metric that appears or
  /// disappears is worse whatever the others say, as is one whose means are not finite.
  std::size_t one_sided = 0;
  /// The survival row of a scenario with faults: means are survival rates, p is McNemar's exact
  /// test over the seeds whose status changed (docs/faults.md).
  bool survival = false;
  CheckVerdict verdict = CheckVerdict::kSame;
};

struct CheckResult {
  std::vector<CheckRow> rows;
  std::vector<std::string> status_changes;  ///< pairs completed in the baseline, not in the current (worse)
  std::size_t pairs = 0;
  bool worse() const;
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
