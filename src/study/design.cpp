#include "y6sim/study/design.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <regex>
#include <set>
#include <stdexcept>


#include "y6sim/config/canonical.hpp"
#include "y6sim/config/config.hpp"
#include "y6sim/model/number_format.hpp"
#include "y6sim/model/random.hpp"

namespace y6sim {

namespace {
std::string trim(const std::string& s) {
  const std::size_t a = s.find_first_not_of(" \t");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t") - a + 1);
}

/// What a swept value means, so that two spellings of one value (`1` and `1.0`) are one point:
/// a plain number by its value, anything else by its canonical YAML text (its own text when it
/// does not parse; loading the point reports that).
std::string valueIdentity(const std::string& text) {
  try {
    const YAML::Node node = loadYamlText(text, "--set");  // bounded: no alias bombs or cycles
    double x = 0.0;
    if (node.IsScalar() && node.Tag() != "!" && YAML::convert<double>::decode(node, x) && std::isfinite(x)) {
      return "number " + formatNumber(x, 17);
    }
    return "yaml " + canonicalText(node);
  } catch (const std::exception&) {
    return "text " + text;
  }
}
}  // namespace

std::vector<std::string> splitTopLevel(const std::string& text) {
  std::vector<std::string> parts;
  std::string current;
  std::vector<char> open;  ///< the closing brackets expected
  char quote = 0;
  auto push = [&]() {
    const std::string t = trim(current);
    if (t.empty()) throw std::invalid_argument("empty value in '" + text + "'");
    parts.push_back(t);
    current.clear();
  };
  for (const char c : text) {
    if (quote) {
      if (c == quote) quote = 0;
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '[' || c == '{') {
      open.push_back(c == '[' ? ']' : '}');
    } else if (c == ']' || c == '}') {
      if (open.empty() || open.back() != c) throw std::invalid_argument("unbalanced '" + std::string(1, c) + "' in '" + text + "'");
      open.pop_back();
    } else if (c == ',' && open.empty()) {
      push();
      continue;
    }
    current += c;
  }
  if (quote) throw std::invalid_argument("unclosed quote in '" + text + "'");
  if (!open.empty()) throw std::invalid_argument("unclosed '" + std::string(1, open.back() == ']' ? '[' : '{') + "' in '" + text + "'");
  push();
  return parts;
}

namespace {
/// A key swept inside another swept key (`wind.speed_m_s` and `wind`): the outer value, applied
/// after, would replace the inner at every point. `keys` pairs each key with its option.
void refuseNestedKeys(const std::vector<std::pair<std::string, std::string>>& keys) {
  for (const auto& [outer, outer_option] : keys) {
    for (const auto& [inner, inner_option] : keys) {
      const bool inside = inner.size() > outer.size() && inner.compare(0, outer.size(), outer) == 0 &&
                          (inner[outer.size()] == '.' || inner[outer.size()] == '[');
      if (inside) {
        throw std::invalid_argument(inner_option + " " + inner + ": the key lies inside " + outer_option + " " + outer +
                                    ", whose value would replace it at every point (the axis would be lost)");
      }
    }
  }
}
}  // namespace

Design gridDesign(const std::vector<std::pair<std::string, std::vector<std::string>>>& axes, std::size_t max_points) {
  Design d;
  std::size_t count = 1;
  for (const auto& [key, values] : axes) {
    if (std::find(d.keys.begin(), d.keys.end(), key) != d.keys.end()) {
      throw std::invalid_argument("--set " + key + ": the key is swept twice");
    }
    if (values.empty()) throw std::invalid_argument("--set " + key + ": no values");
    std::map<std::string, std::string> seen;  ///< by the value's identity: its first spelling
    for (const auto& v : values) {
      const auto [it, fresh] = seen.emplace(valueIdentity(v), v);
      if (!fresh) {
        throw std::invalid_argument("--set " + key + ": value: '" + v + "' is listed twice" +
                                    (it->second == v ? "" : " (as '" + it->second + "')"));
      }
    }
    d.keys.push_back(key);
    if (count > max_points / values.size()) {
      throw std::invalid_argument("the grid has more than " + std::to_string(max_points) + " points");
    }
    count *= values.size();
  }
  std::vector<std::pair<std::string, std::string>> keys;
  for (const auto& k : d.keys) keys.push_back({k, "--set"});
  refuseNestedKeys(keys);
  for (std::size_t i = 0; i < count; ++i) {
    DesignPoint p;
    p.values.resize(axes.size());
    std::size_t rest = i;
    for (std::size_t k = axes.size(); k-- > 0;) {
      p.values[k] = axes[k].second[rest % axes[k].second.size()];
      rest /= axes[k].second.size();
    }
    d.points.push_back(std::move(p));
  }
  return d;
}

DesignRange parseRange(const std::string& text) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0) throw std::invalid_argument("--range: expected KEY=LO:HI, got '" + text + "'");
  DesignRange r;
  r.key = text.substr(0, eq);
  const std::string bounds = text.substr(eq + 1);
  const std::size_t colon = bounds.find(':');
  // A plain decimal number: no blanks around it, no hex (0x1p3), inf or nan, which std::stod
  // would take.
  auto number = [&](const std::string& s) {
    static const std::regex decimal("[+-]?([0-9]+[.]?[0-9]*|[.][0-9]+)([eE][+-]?[0-9]+)?");
    double v = 0.0;
    bool ok = std::regex_match(s, decimal);
    if (ok) {
      try {
        v = std::stod(s);
      } catch (const std::exception&) {
        ok = false;  // out of the range of a double
      }
    }
    if (!ok || !std::isfinite(v)) {
      throw std::invalid_argument("--range " + r.key + ": expected LO:HI with finite decimal numbers, got '" + bounds + "'");
    }
    return v;
  };
  if (colon == std::string::npos) throw std::invalid_argument("--range " + r.key + ": expected LO:HI, got '" + bounds + "'");
  r.lo = number(bounds.substr(0, colon));
  r.hi = number(bounds.substr(colon + 1));
  if (!(r.lo < r.hi)) throw std::invalid_argument("--range " + r.key + ": LO must be below HI, got '" + bounds + "'");
  if (!std::isfinite(r.hi - r.lo)) {
    throw std::invalid_argument("--range " + r.key + ": the width HI - LO must be a finite number, got '" + bounds + "'");
  }
  return r;
}

Design latinHypercube(const std::vector<DesignRange>& ranges, std::size_t n, std::uint64_t design_seed) {
  if (n == 0) throw std::invalid_argument("--lhs: the number of points must be at least 1");
  if (ranges.empty()) throw std::invalid_argument("--lhs: needs at least one --range KEY=LO:HI");
  Design d;
  for (const auto& r : ranges) {
    if (std::find(d.keys.begin(), d.keys.end(), r.key) != d.keys.end()) {
      throw std::invalid_argument("--range " + r.key + ": the key is given twice");
    }
    d.keys.push_back(r.key);
  }
  std::vector<std::pair<std::string, std::string>> keys;
  for (const auto& k : d.keys) keys.push_back({k, "--range"});
  refuseNestedKeys(keys);
  d.points.assign(n, DesignPoint{std::vector<std::string>(ranges.size())});
  for (std::size_t k = 0; k < ranges.size(); ++k) {
    Rng rng(deriveSeed(design_seed, "lhs/" + ranges[k].key));
    // Fisher-Yates with the project's RNG (std::shuffle is implementation-defined).
    std::vector<std::size_t> perm(n);
    for (std::size_t i = 0; i < n; ++i) perm[i] = i;
    for (std::size_t i = n; i-- > 1;) std::swap(perm[i], perm[static_cast<std::size_t>(rng.nextU64() % (i + 1))]);
    for (std::size_t i = 0; i < n; ++i) {
      const double u = (static_cast<double>(perm[i]) + rng.uniform()) / static_cast<double>(n);
      const double v = ranges[k].lo + u * (ranges[k].hi - ranges[k].lo);
      d.points[i].values[k] = formatNumber(std::min(v, ranges[k].hi), 17);
    }
    // A range of a few representable numbers gives several points one value: not N points.
    std::set<std::string> distinct;
    for (std::size_t i = 0; i < n; ++i) distinct.insert(d.points[i].values[k]);
    if (distinct.size() < n) {
      throw std::invalid_argument("--range " + ranges[k].key + ": the range " + formatNumber(ranges[k].lo, 17) + ":" +
                                  formatNumber(ranges[k].hi, 17) + " is too narrow for " + std::to_string(n) +
                                  " distinct values");
    }
  }
  return d;
}

std::string pointId(std::size_t index) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "p%04zu", index);
  return buf;
}

}  // namespace y6sim
