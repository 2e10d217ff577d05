// Seeded random streams. Every noise model owns one `Rng`; there is no global RNG.
//
// The generator is xoshiro256** seeded through SplitMix64, and normals come from the polar
// Box-Muller method written here, so a seed gives the same sequence on every platform and
// standard library (std::normal_distribution is implementation-defined). `deriveSeed` makes
// independent sub-stream seeds from a scenario seed and a fixed stream name, so that, e.g.,
// the wind of seed 7 does not depend on whether GPS noise is enabled.
#pragma once

#include <cstdint>
#include <string_view>

namespace y6sim {

class Rng final {
 public:
  explicit Rng(std::uint64_t seed);

  std::uint64_t nextU64();
  /// Uniform in [0, 1) with 53 random bits.
  double uniform();
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Standard normal N(0, 1).
  double normal();

 private:
  std::uint64_t s_[4];
  double spare_ = 0.0;
  bool has_spare_ = false;
};

/// Seed of the named sub-stream of `seed` (FNV-1a of the name mixed with SplitMix64).
std::uint64_t deriveSeed(std::uint64_t seed, std::string_view stream);

}  // namespace y6sim
