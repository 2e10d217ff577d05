// Designs of a sweep: the points of a full grid over several keys, or of a Latin hypercube over
// numeric ranges, each point a list of `key.path=value` overrides (README, "Sweeps").
//
// Points are numbered in a fixed order (the grid varies its last key fastest) and named by their
// index (`p0007`), never by their values, so any value (a list, a distribution) is allowed.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace y6sim {

/// "a,[1, 2],{normal: [2.2, 0.1]}" -> "a", "[1, 2]", "{normal: [2.2, 0.1]}": splits at commas
/// outside brackets, braces and quotes; each part trimmed. std::invalid_argument for an
/// unbalanced bracket or quote or an empty part.
std::vector<std::string> splitTopLevel(const std::string& text);

/// One point of a design: its values in the order of the design's keys.
struct DesignPoint {
  std::vector<std::string> values;
};

struct Design {
  std::vector<std::string> keys;   ///< swept key paths
  std::vector<DesignPoint> points;
};

/// The full grid of `axes` (key, values): the last axis varies fastest. std::invalid_argument
/// for a key given twice, no values, a value listed twice, or more than `max_points` points.
Design gridDesign(const std::vector<std::pair<std::string, std::vector<std::string>>>& axes, std::size_t max_points);

/// A numeric range of a Latin hypercube.
struct DesignRange {
  std::string key;
  double lo = 0.0, hi = 0.0;
};
/// "key.path=LO:HI" (finite, LO < HI); std::invalid_argument naming the fault.
DesignRange parseRange(const std::string& text);

/// `n` points of a Latin hypercube over the ranges: each range cut into n equal strata, point i
/// takes one uniformly drawn value from stratum perm_k(i) of range k, with an independent
/// random permutation per range; all from `design_seed` (y6sim::Rng, so every platform gives
/// the same design). Values are written with 17 significant digits.
Design latinHypercube(const std::vector<DesignRange>& ranges, std::size_t n, std::uint64_t design_seed);

/// "p0007": the file-name id of point `index`.
std::string pointId(std::size_t index);

}  // namespace y6sim
