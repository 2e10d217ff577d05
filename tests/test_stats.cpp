// Paired statistics: Student t quantiles and intervals, the exact Wilcoxon signed-rank p-value
// against published values and against brute-force enumeration of the sign flips (with ties),
// and Holm's correction against a worked example.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "y6sim/study/stats.hpp"

namespace y6sim {
namespace {

TEST(Stats, StudentQuantilesMatchTables) {
  // Two-sided 95 % critical values of Student's t, R's qt(0.975, df): qt(0.975, 1) = 12.7062047,
  // qt(0.975, 5) = 2.5705818, qt(0.975, 19) = 2.0930241, qt(0.975, 29) = 2.0452296.
  EXPECT_NEAR(studentT975(19), 2.093024054, 1e-8);
  EXPECT_NEAR(studentT975(1), 12.706204736, 1e-8);
  EXPECT_NEAR(studentT975(5), 2.570581836, 1e-8);
  EXPECT_NEAR(studentT975(29), 2.045229642, 1e-8);
  EXPECT_NEAR(studentT975(1000000), 1.959966, 1e-5);
}

TEST(Stats, MeanIntervalOfKnownSample) {
  // 1..5: mean 3, s = sqrt(2.5), half-width t(4) s / sqrt(5) = 2.776445105 * 0.707106781.
  const MeanInterval r = meanInterval95({1, 2, 3, 4, 5});
  EXPECT_DOUBLE_EQ(r.mean, 3.0);
  EXPECT_NEAR(r.half_width, 2.776445105 * std::sqrt(2.5 / 5.0), 1e-8);
  EXPECT_TRUE(std::isnan(meanInterval95({2.0}).half_width));
}

TEST(Stats, WilcoxonMatchesRsDepressionExample) {
  // R's ?wilcox.test, Hollander & Wolfe p. 29: V = 40, p-value = 0.03906 (= 2 * 10 / 512).
  const std::vector<double> x = {1.83, 0.50, 1.62, 2.48, 1.68, 1.88, 1.55, 3.06, 1.30};
  const std::vector<double> y = {0.878, 0.647, 0.598, 2.05, 1.06, 1.29, 1.06, 3.14, 1.29};
  std::vector<double> d;
  for (std::size_t i = 0; i < x.size(); ++i) d.push_back(x[i] - y[i]);
  const WilcoxonResult r = wilcoxonSignedRank(d);
  EXPECT_EQ(r.n, 9u);
  EXPECT_DOUBLE_EQ(r.w_plus, 40.0);
  EXPECT_NEAR(r.p_two_sided, 0.0390625, 1e-12);
  EXPECT_TRUE(r.exact);
}

TEST(Stats, WilcoxonSmallestPValuesBySampleSize) {
  // All differences of one sign: p = 2 / 2^n. Five pairs cannot reach 0.05, six can.
  EXPECT_NEAR(wilcoxonSignedRank({1, 2, 3, 4, 5}).p_two_sided, 0.0625, 1e-15);
  EXPECT_NEAR(wilcoxonSignedRank({-1, -2, -3, -4, -5, -6}).p_two_sided, 0.03125, 1e-15);
  // Zeros are dropped; all zero is no evidence at all.
  const WilcoxonResult zeros = wilcoxonSignedRank({0, 0, 0});
  EXPECT_EQ(zeros.n, 0u);
  EXPECT_DOUBLE_EQ(zeros.p_two_sided, 1.0);
  EXPECT_EQ(wilcoxonSignedRank({0, 1, 2, 3, 4, 5, 6}).n, 6u);
}

/// p by enumerating all 2^n sign assignments of the midranks.
double bruteForceP(const std::vector<double>& d) {
  std::vector<double> a;
  for (double x : d) {
    if (x != 0.0) a.push_back(std::fabs(x));
  }
  const std::size_t n = a.size();
  std::vector<double> rank(n);
  for (std::size_t i = 0; i < n; ++i) {
    double below = 0, equal = 0;
    for (std::size_t j = 0; j < n; ++j) {
      below += a[j] < a[i];
      equal += a[j] == a[i];
    }
    rank[i] = below + (equal + 1) / 2.0;
  }
  double w = 0;
  for (std::size_t i = 0, k = 0; i < d.size(); ++i) {
    if (d[i] != 0.0) {
      if (d[i] > 0) w += rank[k];
      ++k;
    }
  }
  double lower = 0, upper = 0;
  const std::uint64_t count = std::uint64_t{1} << n;
  for (std::uint64_t mask = 0; mask < count; ++mask) {
    double s = 0;
    for (std::size_t i = 0; i < n; ++i) s += (mask >> i & 1) ? rank[i] : 0.0;
    lower += s <= w + 1e-9;
    upper += s >= w - 1e-9;
  }
  return std::min(1.0, 2.0 * std::min(lower, upper) / static_cast<double>(count));
}

TEST(Stats, WilcoxonExactAgainstBruteForceWithTies) {
  std::mt19937_64 gen(14);
  for (int trial = 0; trial < 200; ++trial) {
    const std::size_t n = 1 + gen() % 12;
    std::vector<double> d(n);
    // Few distinct magnitudes, so ties and zeros are frequent.
    for (auto& x : d) x = static_cast<double>(static_cast<int>(gen() % 7) - 3);
    EXPECT_NEAR(wilcoxonSignedRank(d).p_two_sided, bruteForceP(d), 1e-12) << "trial " << trial;
  }
}

TEST(Stats, HolmMatchesWorkedExample) {
  // R: p.adjust(c(0.01, 0.04, 0.03, 0.005), "holm") = 0.03 0.06 0.06 0.02.
  const std::vector<double> adj = holmAdjust({0.01, 0.04, 0.03, 0.005});
  ASSERT_EQ(adj.size(), 4u);
  EXPECT_NEAR(adj[0], 0.03, 1e-15);
  EXPECT_NEAR(adj[1], 0.06, 1e-15);
  EXPECT_NEAR(adj[2], 0.06, 1e-15);
  EXPECT_NEAR(adj[3], 0.02, 1e-15);
  EXPECT_DOUBLE_EQ(holmAdjust({0.5, 0.9})[1], 1.0);
}

}  // namespace
}  // namespace y6sim
