#include "y6sim/study/check.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "y6sim/config/config.hpp"
#include "y6sim/model/number_format.hpp"
#include "y6sim/study/stats.hpp"

namespace y6sim {

// The registry's kGated metrics (src/study/metric_registry.cpp, where the choice of the primary
// set is explained) and its kSummary ones (the error metrics of the tables).
const std::vector<std::string>& gatedMetricNames() {
  static const std::vector<std::string> names = metricNamesWith(kGated);
  return names;
}

const std::vector<std::string>& errorMetricNames() {
  static const std::vector<std::string> names = metricNamesWith(kSummary);
  return names;
}

bool isGatedMetric(const MetricDefinition& d) { return (d.uses & kGated) != 0; }

bool isErrorMetric(const MetricDefinition& d) { return (d.uses & kSummary) != 0; }

namespace {
/// 2 / 2^n: the smallest two-sided exact p of n pairs (Wilcoxon: every difference one way;
/// McNemar: every discordant pair one way).
double smallestP(std::size_t n) { return std::ldexp(2.0, -static_cast<int>(std::min<std::size_t>(n, 4000))); }
}  // namespace

std::size_t minSeedsForGate(std::size_t m, double alpha) {
  std::size_t n = 1;
  while (n < 4000 && !(static_cast<double>(m) * smallestP(n) < alpha)) ++n;
  return n;
}

const char* toString(CheckVerdict v) {
  switch (v) {
    case CheckVerdict::kWorse: return "worse";
    case CheckVerdict::kBetter: return "better";
    case CheckVerdict::kReported: return "reported";
    case CheckVerdict::kSame: break;
  }
  return "same";
}

bool CheckResult::worse() const {
  if (!status_changes.empty()) return true;
  return std::any_of(rows.begin(), rows.end(), [](const CheckRow& r) { return r.verdict == CheckVerdict::kWorse; });
}

CheckOutcome CheckResult::outcome(const CheckOptions& o) const {
  const bool nothing_gated = std::none_of(rows.begin(), rows.end(), [](const CheckRow& r) { return r.gated; });
  if (nothing_gated && status_changes.empty()) return CheckOutcome::kCannotJudge;  // even with allow_blind
  if (blind() && !o.allow_blind) return CheckOutcome::kCannotJudge;
  return worse() ? CheckOutcome::kWorse : CheckOutcome::kPass;
}

std::string CheckResult::blindReason(const CheckOptions& o) const {
  if (!blind()) return "";
  if (gated_tests == 0) {
    return "nothing could be gated: no gated metric of the whole flight has a judgeable pair of completed runs (" +
           std::to_string(status_changes.size()) + " runs no longer complete)";
  }
  return "none of the " + std::to_string(gated_tests) + " gated tests can reach alpha " + formatNumber(o.alpha, 4) +
         " after Holm's correction: the most paired seeds of a test is " + std::to_string(max_seeds) + ", and " +
         std::to_string(gated_tests) + " tests need at least " + std::to_string(minSeedsForGate(gated_tests, o.alpha)) +
         " (2^n > 2 m / alpha); verdicts by the tolerance alone";
}

namespace {

using PairKey = std::tuple<std::string, std::string, std::string, std::uint64_t>;  // scenario, point, controller, seed

std::string describe(const PairKey& k) {
  return std::get<0>(k) + (std::get<1>(k).empty() ? "" : " " + std::get<1>(k)) + " / " + std::get<2>(k) + " / seed " +
         std::to_string(std::get<3>(k));
}

/// A sweep point by its id and its values ("p0001 (2.5, rtk)"): two grids pair only where they
/// hold the same values under the same id.
std::string pointOf(const RunRecord& r) {
  if (r.sweep_value.empty()) return "";
  std::string out = r.sweep_value + " (";
  for (std::size_t i = 0; i < r.point_values.size(); ++i) out += (i ? ", " : "") + r.point_values[i];
  return out + ")";
}

std::map<PairKey, const RunRecord*> index(const std::vector<RunRecord>& records, const std::string& what) {
  std::map<PairKey, const RunRecord*> out;
  for (const auto& r : records) {
    const PairKey key{r.scenario, pointOf(r), r.controller, r.seed};
    if (!out.emplace(key, &r).second) throw std::invalid_argument(what + ": run " + describe(key) + " appears twice");
  }
  return out;
}

std::string missingList(const std::vector<PairKey>& keys) {
  std::string out;
  const std::size_t shown = std::min<std::size_t>(keys.size(), 20);
  for (std::size_t i = 0; i < shown; ++i) out += (i ? ", " : "") + describe(keys[i]);
  if (keys.size() > shown) out += " and " + std::to_string(keys.size() - shown) + " more";
  return out;
}

/// Why a gated row cannot be judged (then it is worse), or "".
std::string unjudgeable(const CheckRow& r) {
  if (!r.gated) return "";
  if (r.one_sided > 0 && r.metric == "recovery_s") {
    return "recovered in the baseline, never in the current batch, for " + std::to_string(r.one_sided) + " seeds";
  }
  if (r.one_sided > 0) return "defined in one batch only for " + std::to_string(r.one_sided) + " seeds: cannot be judged";
  if (r.survival) return "";
  if (!(std::isfinite(r.baseline_mean) && std::isfinite(r.current_mean) && std::isfinite(r.mean_diff))) {
    return "means not finite: cannot be judged";
  }
  return "";
}

const Metrics* segmentOf(const RunRecord& r, const std::string& name) {
  for (const auto& s : r.metrics) {
    if (s.segment == name) return &s.m;
  }
  return nullptr;
}

/// The finite paired values of one error-like row (lower is better), seed by seed.
struct PairedValues {
  std::vector<double> diff, base, cur;
  bool all_worse = true, all_better = true;  ///< every difference beyond the tolerance, one way
  void add(double vb, double vc, double tolerance) {
    base.push_back(vb);
    cur.push_back(vc);
    diff.push_back(vc - vb);
    const double threshold = tolerance * std::fabs(vb);
    all_worse = all_worse && vc - vb > threshold;
    all_better = all_better && vb - vc > threshold;
  }
};

/// A row of the group (scenario, point, controller).
CheckRow rowOf(const std::tuple<std::string, std::string, std::string>& g, const std::string& segment,
               const std::string& metric, bool gated) {
  CheckRow row;
  row.scenario = std::get<0>(g);
  row.point = std::get<1>(g);
  row.controller = std::get<2>(g);
  row.segment = segment;
  row.metric = metric;
  row.gated = gated;
  return row;
}

/// The statistics and verdict of an error-like row (lower is better) from its paired values.
void judgeLikeAnError(CheckRow& row, const PairedValues& v) {
  const std::vector<double>& diff = v.diff;
  const bool all_worse = v.all_worse, all_better = v.all_better;
  row.n = diff.size();
  row.baseline_mean = meanInterval95(v.base).mean;
  row.current_mean = meanInterval95(v.cur).mean;
  const MeanInterval mi = meanInterval95(diff);
  row.mean_diff = mi.mean;
  row.half_width = mi.half_width;
  row.relative = row.baseline_mean != 0.0 ? row.mean_diff / std::fabs(row.baseline_mean)
                                          : (row.mean_diff == 0.0 ? 0.0 : std::copysign(INFINITY, row.mean_diff));
  const WilcoxonResult w = wilcoxonSignedRank(diff);
  row.p = row.p_holm = w.p_two_sided;
  row.every_seed_worse = row.n > 0 && all_worse;
  row.every_seed_better = row.n > 0 && all_better;
  if (!row.gated) {
    row.verdict = CheckVerdict::kReported;
  } else if (!unjudgeable(row).empty()) {
    row.verdict = CheckVerdict::kWorse;
  } else if (w.n == 0) {
    row.verdict = CheckVerdict::kSame;  // every difference is zero
  } else {
    row.tested = true;  // unless its seeds cannot reach alpha (checkBatches)
  }
}

}  // namespace

CheckResult checkBatches(const std::vector<RunRecord>& baseline, const std::vector<RunRecord>& current,
                         const CheckOptions& o) {
  const auto base = index(baseline, "baseline"), cur = index(current, "current");
  std::vector<PairKey> only_base, only_cur;
  for (const auto& [k, r] : base) {
    if (!cur.count(k)) only_base.push_back(k);
  }
  for (const auto& [k, r] : cur) {
    if (!base.count(k)) only_cur.push_back(k);
  }
  if (!only_base.empty() || !only_cur.empty()) {
    std::string msg = "the baseline and the current batch do not hold the same runs (scenario, point, controller, seed)";
    if (!only_base.empty()) msg += "; missing in the current batch: " + missingList(only_base);
    if (!only_cur.empty()) msg += "; missing in the baseline: " + missingList(only_cur);
    throw std::invalid_argument(msg);
  }
  CheckResult res;
  res.pairs = base.size();
  // Groups (scenario, point, controller) in key order, each with its seeds' pairs.
  std::map<std::tuple<std::string, std::string, std::string>, std::vector<std::pair<const RunRecord*, const RunRecord*>>>
      groups;
  // Groups (scenario, point, controller) in key order, each with its seeds' pairs.
  // Scenarios with faults: survival is judged by McNemar's exact test over the paired seeds of
  // each (scenario, point, controller), Holm-corrected with the rest (docs/faults.md); elsewhere
  // any run that no longer completes is worse.
  std::map<std::tuple<std::string, std::string, std::string>, std::pair<std::size_t, std::size_t>> survival;  // lost, gained
  std::map<std::tuple<std::string, std::string, std::string>, std::pair<std::size_t, std::size_t>> survivors;  // base, cur
  std::map<std::tuple<std::string, std::string, std::string>, std::size_t> group_pairs;
  for (const auto& [k, b] : base) {
    const RunRecord* c = cur.at(k);
    if (!b->faults.empty() || !c->faults.empty()) {
      const std::tuple<std::string, std::string, std::string> g{std::get<0>(k), std::get<1>(k), std::get<2>(k)};
      const bool sb = b->status == RunStatus::kCompleted, sc = c->status == RunStatus::kCompleted;
      auto& [lost, gained] = survival[g];
      lost += sb && !sc;
      gained += !sb && sc;
      survivors[g].first += sb;
      survivors[g].second += sc;
      ++group_pairs[g];
      if (sb && sc) groups[g].push_back({b, c});
      continue;
    }
    if (b->status == RunStatus::kCompleted && c->status != RunStatus::kCompleted) {
      res.status_changes.push_back(describe(k) + ": " + toString(c->status) + " (baseline completed)" +
                                   (c->message.empty() ? "" : ": " + c->message));
    }
    if (b->status != RunStatus::kCompleted || c->status != RunStatus::kCompleted) continue;
    groups[{std::get<0>(k), std::get<1>(k), std::get<2>(k)}].push_back({b, c});
  }
  for (const auto& [g, counts] : survival) {
    CheckRow row = rowOf(g, "whole", "survived", true);
    row.n = group_pairs[g];
    // Means are survival rates; the difference is current - baseline (negative: fewer survive).
    row.baseline_mean = static_cast<double>(survivors[g].first) / static_cast<double>(row.n);
    row.current_mean = static_cast<double>(survivors[g].second) / static_cast<double>(row.n);
    row.mean_diff = row.current_mean - row.baseline_mean;
    row.half_width = std::nan("");
    row.relative = row.baseline_mean != 0.0 ? row.mean_diff / row.baseline_mean : 0.0;
    row.p = row.p_holm = mcnemarExactP(counts.first, counts.second);
    row.survival = true;
    row.tested = counts.first + counts.second > 0;
    row.every_seed_worse = row.n > 0 && counts.first == row.n;  // every seed lost
    row.every_seed_better = row.n > 0 && counts.second == row.n;
    if (!row.tested) row.verdict = CheckVerdict::kSame;
    res.rows.push_back(row);
  }
  for (const auto& [g, pairs] : groups) {
    // The segments of the group's runs, in the order of their first appearance, with the seeds
    // that hold each in the baseline and in the current batch: one held by one batch only for
    // some seed is reported (it is not compared there), never dropped in silence.
    std::vector<std::string> seen;
    std::map<std::string, std::pair<std::size_t, std::size_t>> only;  // segment -> seeds in the baseline only, current only
    for (const auto& [b, c] : pairs) {
      for (const RunRecord* r : {b, c}) {
        for (const auto& s : r->metrics) {
          if (std::find(seen.begin(), seen.end(), s.segment) == seen.end()) seen.push_back(s.segment);
        }
      }
    }
    for (const auto& name : seen) {
      for (const auto& [b, c] : pairs) {
        const bool in_b = segmentOf(*b, name) != nullptr, in_c = segmentOf(*c, name) != nullptr;
        only[name].first += in_b && !in_c;
        only[name].second += in_c && !in_b;
      }
      const auto [ob, oc] = only[name];
      if (ob == 0 && oc == 0) continue;
      const std::size_t n_pairs = pairs.size();  // a structured binding cannot be captured before C++20
      const auto seeds = [n_pairs](std::size_t k, const char* batch) {
        return std::string("in the ") + batch + " only for " + std::to_string(k) + " of " + std::to_string(n_pairs) +
               " seeds";
      };
      std::string where = std::get<0>(g) + (std::get<1>(g).empty() ? "" : " " + std::get<1>(g)) + " / " + std::get<2>(g);
      std::string note = where + ": segment '" + name + "' ";
      if (ob) note += seeds(ob, "baseline");
      if (ob && oc) note += ", ";
      if (oc) note += seeds(oc, "current batch");
      res.one_batch_segments.push_back(note + " (not compared there)");
    }
    std::vector<std::string> segment_names = {"whole"};
    for (const auto& s : pairs.front().first->metrics) {
      const bool fault = std::any_of(pairs.front().first->faults.begin(), pairs.front().first->faults.end(),
                                     [&](const FaultOutcome& f) { return f.name == s.segment; });
      if (s.segment != "whole" && (o.segments || fault)) segment_names.push_back(s.segment);
    }
    // Each fault's recovery time, gated like an error metric over the seeds where both batches
    // recovered; a seed that recovered in the baseline only is worse (docs/faults.md).
    for (const FaultOutcome& fault : pairs.front().first->faults) {
      CheckRow row = rowOf(g, fault.name, "recovery_s", true);
      PairedValues values;
      for (const auto& [b, c] : pairs) {
        const auto find = [&](const RunRecord& r) {
          for (const FaultOutcome& f : r.faults) {
            if (f.name == fault.name) return f.recovery_s;
          }
          return std::nan("");
        };
        const double vb = find(*b), vc = find(*c);
        if (std::isfinite(vb) && !std::isfinite(vc)) ++row.one_sided;
        if (std::isfinite(vb) && std::isfinite(vc)) values.add(vb, vc, o.tolerance);
      }
      if (values.diff.empty() && row.one_sided == 0) continue;
      judgeLikeAnError(row, values);
      res.rows.push_back(row);
    }
    for (const auto& seg : segment_names) {
      for (const auto& d : reportedMetricDefinitions()) {
        if (d.name == "samples") continue;
        CheckRow row = rowOf(g, seg, d.name, isGatedMetric(d));
        PairedValues values;
        for (const auto& [b, c] : pairs) {
          const Metrics* mb = segmentOf(*b, seg);
          const Metrics* mc = segmentOf(*c, seg);
          if (!mb || !mc) continue;
          const double vb = metricValue(*mb, d.name), vc = metricValue(*mc, d.name);
          if (std::isfinite(vb) != std::isfinite(vc)) ++row.one_sided;
          if (std::isfinite(vb) && std::isfinite(vc)) values.add(vb, vc, o.tolerance);
        }
        if (values.diff.empty() && row.one_sided == 0) continue;
        judgeLikeAnError(row, values);
        res.rows.push_back(row);
      }
    }
  }
  // Holm's family: the judgeable gated rows. A row whose seeds cannot reach alpha even as the
  // smallest p of m (m x 2 / 2^n >= alpha) is judged by the tolerance alone and leaves the
  // family (decided by n alone, before any p is looked at, so the correction stays valid).
  for (const auto& r : res.rows) {
    if (!r.gated || !unjudgeable(r).empty() || r.n == 0) continue;
    ++res.gated_tests;
    res.max_seeds = std::max(res.max_seeds, r.n);
  }
  for (auto& r : res.rows) {
    if (!r.gated || !unjudgeable(r).empty() || r.n == 0) continue;
    if (static_cast<double>(res.gated_tests) * smallestP(r.n) < o.alpha) {
      ++res.reachable;
      continue;
    }
    r.tested = false;
    r.tolerance_only = true;
    r.verdict = r.every_seed_worse    ? CheckVerdict::kWorse
                : r.every_seed_better ? CheckVerdict::kBetter
                                      : CheckVerdict::kSame;
  }
  std::vector<double> p;
  for (const auto& r : res.rows) {
    if (r.tested) p.push_back(r.p);
  }
  const std::vector<double> adj = holmAdjust(p);
  std::size_t k = 0;
  for (auto& r : res.rows) {
    if (!r.tested) continue;
    r.p_holm = adj[k++];
    const bool significant = r.p_holm < o.alpha;
    if (r.survival) {  // fewer survivors is worse (higher is better)
      r.verdict = significant && r.mean_diff < 0.0   ? CheckVerdict::kWorse
                  : significant && r.mean_diff > 0.0 ? CheckVerdict::kBetter
                                                     : CheckVerdict::kSame;
      continue;
    }
    r.verdict = significant && r.relative > o.tolerance    ? CheckVerdict::kWorse
                : significant && r.relative < -o.tolerance ? CheckVerdict::kBetter
                                                           : CheckVerdict::kSame;
  }
  return res;
}

namespace {

/// Text as XML 1.0 character data or an attribute value, well-formed whatever `raw` holds: its
/// control characters and invalid UTF-8 as visible escapes (printableText: `\x1b`, `\u0085`),
/// the two non-characters U+FFFE and U+FFFF (not XML characters) as `\ufffe`, `\uffff`.
std::string xmlEscape(const std::string& raw) {
  std::string s;
  const std::string text = printableText(raw);
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text.compare(i, 2, "\xEF\xBF") == 0 && i + 2 < text.size() &&
        (text[i + 2] == '\xBE' || text[i + 2] == '\xBF')) {
      s += text[i + 2] == '\xBE' ? "\\ufffe" : "\\uffff";
      i += 2;
    } else {
      s += text[i];
    }
  }
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string rowName(const CheckRow& r) {
  return r.scenario + (r.point.empty() ? "" : "/" + r.point) + "/" + r.controller + "/" + r.segment + "/" + r.metric;
}

std::string summaryLine(const CheckRow& r) {
  std::string s = "mean " + formatNumber(r.baseline_mean, 6) + " -> " + formatNumber(r.current_mean, 6) + ", difference " +
                  formatNumber(r.mean_diff, 4);
  if (r.n > 1) {
    s += " [" + formatNumber(r.mean_diff - r.half_width, 4) + ", " + formatNumber(r.mean_diff + r.half_width, 4) + "]";
  }
  s += " (" + formatNumber(100.0 * r.relative, 3) + " %) over " + std::to_string(r.n) + " seeds";
  if (r.survival) {
    s = "survival " + formatNumber(r.baseline_mean, 4) + " -> " + formatNumber(r.current_mean, 4) + " over " +
        std::to_string(r.n) + " paired seeds; McNemar exact p " + formatNumber(r.p, 3) + ", Holm " + formatNumber(r.p_holm, 3);
  } else if (!unjudgeable(r).empty()) {
    s += "; " + unjudgeable(r);
  } else if (r.tolerance_only) {
    s += "; too few seeds to reach alpha after Holm: judged by the tolerance alone";
  } else {
    s += "; Wilcoxon p " + formatNumber(r.p, 3) + ", Holm " + formatNumber(r.p_holm, 3);
  }
  return s;
}

}  // namespace

std::string checkMarkdown(const CheckResult& r, const CheckOptions& o, const std::string& baseline_dir,
                          const std::string& current_dir) {
  std::size_t worse = 0, better = 0, gated = 0, few = 0;
  for (const auto& row : r.rows) {
    if (!row.gated) continue;
    ++gated;
    worse += row.verdict == CheckVerdict::kWorse;
    better += row.verdict == CheckVerdict::kBetter;
    few += row.tolerance_only;
  }
  std::ostringstream s;
  const CheckOutcome outcome = r.outcome(o);
  s << "# y6sim check: "
    << (outcome == CheckOutcome::kCannotJudge ? "CANNOT JUDGE" : outcome == CheckOutcome::kWorse ? "WORSE" : "pass")
    << "\n\nBaseline `" << baseline_dir << "`, current `"
    << current_dir << "`: " << r.pairs << " paired runs, " << gated << " gated tests (" << worse << " worse, " << better
    << " better). Tolerance " << formatNumber(100.0 * o.tolerance, 4) << " % of the baseline mean, alpha "
    << formatNumber(o.alpha, 4) << " after Holm's correction.\n\n";
  s << "Difference = current − baseline (positive: worse for the error metrics). Interval: 95 % t-interval of the "
       "mean paired difference. p: exact two-sided Wilcoxon signed-rank over the paired seeds (zero differences "
       "dropped). Gated: ";
  for (std::size_t i = 0; i < gatedMetricNames().size(); ++i) s << (i ? ", " : "") << "`" << gatedMetricNames()[i] << "`";
  s << "; every other metric is reported only (the other error metrics, per-axis MAE, the `est_*` errors of the estimate, speed, "
       "acceleration, tilt, duration). Scenarios with faults (docs/faults.md): `survived` (the survival rate over the paired seeds, "
       "McNemar's exact test on the seeds that changed) and each fault's `recovery_s` are gated too.\n\n";
  if (r.gated_tests > 0) {
    s << "Seeds: " << r.gated_tests << " gated tests need at least " << minSeedsForGate(r.gated_tests, o.alpha)
      << " paired seeds each to reach alpha after Holm's correction (2^n > 2 m / alpha); the most a test has is "
      << r.max_seeds << ".\n\n";
  }
  if (r.blind()) {
    s << "**Cannot judge** (blind): " << r.blindReason(o) << ". "
      << (outcome == CheckOutcome::kCannotJudge
              ? "The check does not pass (exit 2); fly more seeds, or accept the tolerance-alone verdicts with "
                "--allow-blind."
              : "Accepted with --allow-blind: the verdicts below are the tolerance's alone.")
      << "\n\n";
  }
  if (few > 0) {
    s << "Note: " << few << " gated tests have too few paired seeds to reach alpha after Holm's correction; they are "
         "judged by the tolerance alone (worse when every paired difference is worse by more than the tolerance).\n\n";
  }
  if (!r.one_batch_segments.empty()) {
    s << "Segments present in one batch only (reported, not compared):\n\n";
    for (const auto& c : r.one_batch_segments) s << "- " << c << "\n";
    s << "\n";
  }
  if (!r.status_changes.empty()) {
    s << "Runs that completed in the baseline and not in the current batch (worse):\n\n";
    for (const auto& c : r.status_changes) s << "- " << c << "\n";
    s << "\n";
  }
  s << "| scenario | controller | segment | metric | seeds | baseline | current | difference [95 % interval] | relative "
       "| p | Holm p | verdict |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& row : r.rows) {
    s << "| " << row.scenario << (row.point.empty() ? "" : " " + row.point) << " | " << row.controller << " | "
      << row.segment << " | " << row.metric << " | " << row.n << " | " << formatNumber(row.baseline_mean, 6) << " | "
      << formatNumber(row.current_mean, 6) << " | " << formatNumber(row.mean_diff, 4);
    if (row.n > 1) {
      s << " [" << formatNumber(row.mean_diff - row.half_width, 4) << ", " << formatNumber(row.mean_diff + row.half_width, 4)
        << "]";
    }
    s << " | " << formatNumber(100.0 * row.relative, 3) << " % | " << formatNumber(row.p, 3) << " | "
      << (row.tested ? formatNumber(row.p_holm, 3) : row.tolerance_only ? std::string("(too few seeds)") : std::string("-"))
      << " | " << toString(row.verdict) << (unjudgeable(row).empty() ? "" : " (" + unjudgeable(row) + ")") << " |\n";
  }
  return s.str();
}

std::string checkJunitXml(const CheckResult& r, const CheckOptions& o) {
  std::size_t tests = r.status_changes.size(), failures = r.status_changes.size();
  const bool cannot_judge = r.outcome(o) == CheckOutcome::kCannotJudge;
  tests += cannot_judge;
  failures += cannot_judge;
  for (const auto& row : r.rows) {
    if (!row.gated) continue;
    ++tests;
    failures += row.verdict == CheckVerdict::kWorse;
  }
  std::ostringstream s;
  s << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites>\n<testsuite name=\"y6sim check\" tests=\"" << tests
    << "\" failures=\"" << failures << "\" errors=\"0\">\n";
  s << "  <properties><property name=\"tolerance\" value=\"" << formatNumber(o.tolerance) << "\"/><property name=\"alpha\" value=\""
    << formatNumber(o.alpha) << "\"/></properties>\n";
  if (cannot_judge) {  // a blind gate fails the CI job rather than pass it
    s << "  <testcase classname=\"gate\" name=\"blind\"><failure message=\"cannot judge\">"
      << xmlEscape(r.blindReason(o)) << "</failure></testcase>\n";
  }
  for (const auto& c : r.status_changes) {
    s << "  <testcase classname=\"status\" name=\"" << xmlEscape(c) << "\"><failure message=\"run no longer completes\"/></testcase>\n";
  }
  for (const auto& row : r.rows) {
    if (!row.gated) continue;
    s << "  <testcase classname=\"" << xmlEscape(row.scenario + "." + row.controller) << "\" name=\""
      << xmlEscape(rowName(row)) << "\">";
    if (row.verdict == CheckVerdict::kWorse) {
      s << "<failure message=\"worse\">" << xmlEscape(summaryLine(row)) << "</failure>";
    } else {
      s << "<system-out>" << toString(row.verdict) << ": " << xmlEscape(summaryLine(row)) << "</system-out>";
    }
    s << "</testcase>\n";
  }
  s << "</testsuite>\n</testsuites>\n";
  return s.str();
}

}  // namespace y6sim
