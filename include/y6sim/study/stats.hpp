// Paired statistics of a study: the 95 % t-interval of a mean, the exact Wilcoxon signed-rank
// test and Holm's step-down correction (docs/metrics.md, "Paired comparisons and the regression
// gate").
//
// Inputs are plain vectors of finite numbers (paired differences, p-values); outputs are plain
// structs. The Student t quantile comes from Boost.Math; the Wilcoxon null distribution is
// counted exactly by dynamic programming over the (mid)ranks, so ties are handled exactly too.
#pragma once

#include <cstddef>
#include <vector>

namespace y6sim {

/// Mean of `values`, their sample standard deviation s (n - 1 in the denominator) and the
/// half-width of the mean's two-sided 95 % Student t-interval (t_{0.975, n-1} * s / sqrt(n), the
/// exact quantile); NaN s and half-width for fewer than two values, NaN mean for none. The one
/// interval of the project: tables.md, summary.csv, check and (through summary.csv) REPORT.md.
struct MeanInterval {
  double mean = 0.0;
  double half_width = 0.0;
  std::size_t n = 0;
  double std = 0.0;
};
MeanInterval meanInterval95(const std::vector<double>& values);

/// The two-sided 97.5 % quantile of Student's t with `dof` >= 1 degrees of freedom.
double studentT975(std::size_t dof);

/// Wilcoxon signed-rank test of paired differences against a symmetric distribution about 0.
struct WilcoxonResult {
  std::size_t n = 0;        ///< non-zero differences used (zeros are dropped)
  double w_plus = 0.0;      ///< sum of the (mid)ranks of |d| over the positive differences
  double p_two_sided = 1.0; ///< exact: 2 min(P(W+ <= w), P(W+ >= w)), at most 1; 1 when n = 0
  bool exact = true;        ///< false above kWilcoxonExactMax: normal approximation with tie correction
};
constexpr std::size_t kWilcoxonExactMax = 1000;  ///< largest n counted exactly (O(n^3) work)
WilcoxonResult wilcoxonSignedRank(const std::vector<double>& differences);

/// McNemar's exact test of paired binary outcomes: `b` pairs changed one way (e.g. survived in
/// the baseline, not in the current batch) and `c` the other. Under the null the b + c
/// discordant pairs split as Binomial(b + c, 1/2): p = min(1, 2 P(X <= min(b, c))); 1 when
/// b + c = 0. (R: binom.test(min(b, c), b + c)$p.value.)
double mcnemarExactP(std::size_t b, std::size_t c);

/// The exact (Clopper-Pearson) two-sided 95 % interval of a binomial proportion with `k`
/// successes in `n` >= 1 trials: [Beta_0.025(k, n - k + 1), Beta_0.975(k + 1, n - k)], 0 and 1
/// at the ends.
struct Proportion {
  double rate = 0.0, lo = 0.0, hi = 1.0;
};
Proportion clopperPearson95(std::size_t k, std::size_t n);

/// Holm's step-down adjustment of `p` (same order): the i-th smallest p times (m - i + 1),
/// made non-decreasing in that order and capped at 1.
std::vector<double> holmAdjust(const std::vector<double>& p);

}  // namespace y6sim
