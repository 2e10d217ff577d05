#include "y6sim/config/distribution.hpp"

#include <algorithm>
#include <cmath>

#include "y6sim/model/random.hpp"

namespace y6sim {

namespace {

/// Probability that N(0, 1) lies in [a, b].
double normalMass(double a, double b) { return 0.5 * (std::erfc(-b / std::sqrt(2.0)) - std::erfc(-a / std::sqrt(2.0))); }

template <class... F>
struct Overload : F... {
  using F::operator()...;
};
template <class... F>
Overload(F...) -> Overload<F...>;

}  // namespace

const char* Distribution::kindName() const {
  return std::visit(Overload{[](const NormalDistribution&) { return "normal"; },
                             [](const UniformDistribution&) { return "uniform"; },
                             [](const LognormalDistribution&) { return "lognormal"; },
                             [](const ScaleNormalDistribution&) { return "scale_normal"; },
                             [](const ChoiceDistribution&) { return "choice"; }},
                    law);
}

double Distribution::keptMass() const {
  if (!truncated) return 1.0;
  const double lo = truncate_lo, hi = truncate_hi;
  return std::visit(
      Overload{[&](const NormalDistribution& d) {
                 return d.std > 0.0 ? normalMass((lo - d.mean) / d.std, (hi - d.mean) / d.std) : 1.0;
               },
               [&](const LognormalDistribution& d) {
                 if (!(d.sigma > 0.0)) return 1.0;
                 return normalMass(lo > 0.0 ? (std::log(lo) - d.mu) / d.sigma : -INFINITY,
                                   hi > 0.0 ? (std::log(hi) - d.mu) / d.sigma : -INFINITY);
               },
               [&](const ScaleNormalDistribution& d) {
                 if (!(d.std > 0.0 && nominal != 0.0)) return 1.0;
                 const double f1 = (lo / nominal - 1.0) / d.std, f2 = (hi / nominal - 1.0) / d.std;
                 return normalMass(std::min(f1, f2), std::max(f1, f2));
               },
               [](const UniformDistribution&) { return 1.0; }, [](const ChoiceDistribution&) { return 1.0; }},
      law);
}

Distribution::Support Distribution::support() const {
  constexpr double inf = std::numeric_limits<double>::infinity();
  Support s;
  std::visit(Overload{[&](const NormalDistribution& d) {
                        if (d.std == 0.0) s.lo = s.hi = d.mean;
                      },
                      [&](const UniformDistribution& d) { s.lo = d.lo, s.hi = d.hi; },
                      [&](const LognormalDistribution& d) {
                        s.lo = d.sigma == 0.0 ? std::exp(d.mu) : 0.0;
                        s.hi = d.sigma == 0.0 ? std::exp(d.mu) : inf;
                        s.open_at_zero = d.sigma != 0.0;
                      },
                      [&](const ScaleNormalDistribution& d) {
                        if (d.std == 0.0) s.lo = s.hi = nominal;
                      },
                      [&](const ChoiceDistribution& d) {
                        s.lo = *std::min_element(d.values.begin(), d.values.end());
                        s.hi = *std::max_element(d.values.begin(), d.values.end());
                      }},
             law);
  if (truncated) {
    if (truncate_lo > s.lo) s.lo = truncate_lo, s.open_at_zero = false;
    s.hi = std::min(s.hi, truncate_hi);
  }
  return s;
}

std::optional<double> Distribution::draw(Rng& rng) const {
  const double lo = truncate_lo, hi = truncate_hi;
  // The normal family, by rejection outside the truncation.
  auto rejecting = [&](auto value) -> std::optional<double> {
    for (int tries = 0; tries < kMaxRejections; ++tries) {
      const double x = value(rng.normal());
      if (!(x < lo || x > hi)) return x;
    }
    return std::nullopt;
  };
  return std::visit(
      Overload{[&](const UniformDistribution& d) -> std::optional<double> {
                 const double l = std::max(d.lo, lo), h = std::min(d.hi, hi);
                 if (integer) {
                   const double cl = std::ceil(l), ch = std::floor(h);
                   return std::min(cl + std::floor(rng.uniform() * (ch - cl + 1.0)), ch);
                 }
                 const double u = rng.uniform();
                 return l * (1.0 - u) + h * u;  // not l + (h - l) u, which overflows for [-1e308, 1e308]
               },
               [&](const ChoiceDistribution& d) -> std::optional<double> {
                 std::vector<double> kept;
                 for (const double c : d.values) {
                   if (c >= lo && c <= hi) kept.push_back(c);
                 }
                 const auto n = static_cast<double>(kept.size());  // >= 1: the nominal is kept
                 return kept[std::min(kept.size() - 1, static_cast<std::size_t>(rng.uniform() * n))];
               },
               [&](const NormalDistribution& d) { return rejecting([&](double z) { return d.mean + d.std * z; }); },
               [&](const LognormalDistribution& d) {
                 return rejecting([&](double z) { return std::exp(d.mu + d.sigma * z); });
               },
               [&](const ScaleNormalDistribution& d) {
                 return rejecting([&](double z) { return nominal * (1.0 + d.std * z); });
               }},
      law);
}

std::uint64_t parameterStream(std::uint64_t seed, const std::string& key_path) {
  return deriveSeed(seed, "parameter " + key_path);
}

}  // namespace y6sim
