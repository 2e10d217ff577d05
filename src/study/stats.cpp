#include "y6sim/study/stats.hpp"

#include <algorithm>
#include <boost/math/distributions/beta.hpp>
#include <boost/math/distributions/binomial.hpp>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <numeric>

namespace y6sim {

double mcnemarExactP(std::size_t b, std::size_t c) {
  const std::size_t n = b + c;
  if (n == 0) return 1.0;
  const boost::math::binomial dist(static_cast<double>(n), 0.5);
  return std::min(1.0, 2.0 * boost::math::cdf(dist, static_cast<double>(std::min(b, c))));
}

Proportion clopperPearson95(std::size_t k, std::size_t n) {
  Proportion p;
  if (n == 0) {
    p.rate = p.lo = p.hi = std::nan("");
    return p;
  }
  const double kk = static_cast<double>(k), nn = static_cast<double>(n);
  p.rate = kk / nn;
  p.lo = k == 0 ? 0.0 : boost::math::quantile(boost::math::beta_distribution<double>(kk, nn - kk + 1.0), 0.025);
  p.hi = k == n ? 1.0 : boost::math::quantile(boost::math::beta_distribution<double>(kk + 1.0, nn - kk), 0.975);
  return p;
}

double studentT975(std::size_t dof) {
  const boost::math::students_t dist(static_cast<double>(dof));
  return boost::math::quantile(dist, 0.975);
}

MeanInterval meanInterval95(const std::vector<double>& values) {
  MeanInterval r;
  r.n = values.size();
  if (values.empty()) {
    r.mean = r.half_width = std::nan("");
    return r;
  }
  r.mean = std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(r.n);
  if (r.n < 2) {
    r.half_width = r.std = std::nan("");
    return r;
  }
  double ss = 0.0;
  for (const double x : values) ss += (x - r.mean) * (x - r.mean);
  const double s = std::sqrt(ss / static_cast<double>(r.n - 1));
  r.std = s;
  r.half_width = studentT975(r.n - 1) * s / std::sqrt(static_cast<double>(r.n));
  return r;
}

WilcoxonResult wilcoxonSignedRank(const std::vector<double>& differences) {
  WilcoxonResult r;
  std::vector<double> d;
  for (const double x : differences) {
    if (x != 0.0) d.push_back(x);
  }
  r.n = d.size();
  if (d.empty()) return r;
  // Midranks of |d|, doubled so that they are whole numbers (a tie of k values at ranks
  // a..a+k-1 has midrank a + (k-1)/2).
  std::vector<std::size_t> order(d.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return std::fabs(d[a]) < std::fabs(d[b]); });
  std::vector<long> rank2(d.size());
  double tie_term = 0.0;  ///< sum of t^3 - t over tie groups (normal approximation)
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j + 1 < order.size() && std::fabs(d[order[j + 1]]) == std::fabs(d[order[i]])) ++j;
    const long twice_midrank = static_cast<long>(i + 1 + j + 1);  // (i+1) + (j+1) = 2 * midrank
    for (std::size_t k = i; k <= j; ++k) rank2[order[k]] = twice_midrank;
    const double t = static_cast<double>(j - i + 1);
    tie_term += t * t * t - t;
    i = j + 1;
  }
  long w2 = 0;  ///< 2 W+
  long total2 = 0;
  for (std::size_t i = 0; i < d.size(); ++i) {
    total2 += rank2[i];
    if (d[i] > 0) w2 += rank2[i];
  }
  r.w_plus = 0.5 * static_cast<double>(w2);
  const double n = static_cast<double>(r.n);
  if (r.n > kWilcoxonExactMax) {
    r.exact = false;
    const double mean = n * (n + 1) / 4.0;
    const double var = n * (n + 1) * (2 * n + 1) / 24.0 - tie_term / 48.0;
    if (var <= 0.0) return r;
    const double z = (std::fabs(r.w_plus - mean) - 0.5) / std::sqrt(var);  // continuity correction
    const boost::math::normal standard;
    r.p_two_sided = std::min(1.0, 2.0 * boost::math::cdf(boost::math::complement(standard, std::max(0.0, z))));
    return r;
  }
  // Under H0 each sign is + or - with probability 1/2 independently: count the ways to reach each
  // value of 2 W+ (probabilities, scaled by 1/2 at each step so they never overflow).
  std::vector<double> dist(static_cast<std::size_t>(total2) + 1, 0.0);
  dist[0] = 1.0;
  long reach = 0;
  for (const long r2 : rank2) {
    reach += r2;
    for (long s = reach; s >= 0; --s) {
      const double without = dist[static_cast<std::size_t>(s)];
      const double with = s >= r2 ? dist[static_cast<std::size_t>(s - r2)] : 0.0;
      dist[static_cast<std::size_t>(s)] = 0.5 * (without + with);
    }
  }
  double lower = 0.0, upper = 0.0;
  for (long s = 0; s <= total2; ++s) {
    if (s <= w2) lower += dist[static_cast<std::size_t>(s)];
    if (s >= w2) upper += dist[static_cast<std::size_t>(s)];
  }
  r.p_two_sided = std::min(1.0, 2.0 * std::min(lower, upper));
  return r;
}

std::vector<double> holmAdjust(const std::vector<double>& p) {
  const std::size_t m = p.size();
  std::vector<std::size_t> order(m);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return p[a] < p[b]; });
  std::vector<double> out(m);
  double running = 0.0;
  for (std::size_t i = 0; i < m; ++i) {
    running = std::max(running, std::min(1.0, static_cast<double>(m - i) * p[order[i]]));
    out[order[i]] = running;
  }
  return out;
}

}  // namespace y6sim
