// Random parameters (README, "Random parameters"): a distribution written in place of a number,
// as a typed description (one struct per kind) and the sampler that draws from it.
//
// The strict reader (ConfigMap, config/config.hpp) parses a distribution's YAML once into a
// `Distribution`, checking every rule with a located error; the description is then drawn per
// seed without its YAML (ParameterDraws keeps the parsed descriptions of a scenario by key path).
// Plain data, without yaml-cpp. A draw depends on the seed and the key path alone
// (`parameterStream`), so a key gets the same value at a seed whatever else is random.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace y6sim {

class Rng;

/// `{normal: [mean, std]}`.
struct NormalDistribution {
  double mean = 0.0;
  double std = 0.0;
};
/// `{uniform: [lo, hi]}`; for an integer key, a whole number in [lo, hi], each equally likely.
struct UniformDistribution {
  double lo = 0.0;
  double hi = 0.0;
};
/// `{lognormal: [mu, sigma]}`: exp of N(mu, sigma).
struct LognormalDistribution {
  double mu = 0.0;
  double sigma = 0.0;
};
/// `{scale_normal: std}`: the nominal value times N(1, std).
struct ScaleNormalDistribution {
  double std = 0.0;
};
/// `{choice: [a, b, ...]}`: one of the values, each equally likely.
struct ChoiceDistribution {
  std::vector<double> values;
};

/// Truncation must keep at least this share of a normal-family distribution (drawing is then by
/// rejection, which gives up after kMaxRejections draws).
constexpr double kMinTruncatedMass = 0.01;
constexpr int kMaxRejections = 100000;

/// One distribution, parsed and checked (ConfigMap), with what it needs to be drawn.
struct Distribution {
  std::variant<NormalDistribution, UniformDistribution, LognormalDistribution, ScaleNormalDistribution,
               ChoiceDistribution>
      law;
  /// The value the scenario describes without randomness: the mean of a normal, the middle of a
  /// uniform (rounded half up for an integer key), exp(mu) of a lognormal, the value beneath a
  /// scale_normal, the first of a choice.
  double nominal = 0.0;
  bool integer = false;  ///< read by an integer key (choice or uniform only)
  /// `truncate: [lo, hi]` (infinite ends without it): draws outside are rejected, a choice keeps
  /// the values inside.
  bool truncated = false;
  double truncate_lo = -std::numeric_limits<double>::infinity();
  double truncate_hi = std::numeric_limits<double>::infinity();

  /// The kind's YAML name: normal, uniform, lognormal, scale_normal or choice.
  const char* kindName() const;
  /// The share of the distribution its truncation keeps, for the kinds drawn by rejection
  /// (normal, lognormal and scale_normal with a positive spread); 1 otherwise.
  double keptMass() const;

  /// Every value it can give lies in [lo, hi] (after truncation); `open_at_zero`: lo is 0 and
  /// not reached (a lognormal).
  struct Support {
    double lo = -std::numeric_limits<double>::infinity();
    double hi = std::numeric_limits<double>::infinity();
    bool open_at_zero = false;
  };
  Support support() const;

  /// One draw from `rng`; nothing when rejection found no value inside the truncation in
  /// kMaxRejections tries.
  std::optional<double> draw(Rng& rng) const;
};

/// The seed of the stream a key's distribution draws from at a run's seed.
std::uint64_t parameterStream(std::uint64_t seed, const std::string& key_path);

}  // namespace y6sim
