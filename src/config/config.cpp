#include "y6sim/config/config.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace y6sim {

std::string formatConfigError(const std::string& file, const YAML::Mark& mark, const std::string& key,
                              const std::string& what, const std::string& got) {
  std::ostringstream out;
  out << file;
  if (!mark.is_null()) out << ':' << mark.line + 1 << ':' << mark.column + 1;
  out << ": ";
  if (!key.empty()) out << key << ": ";
  out << what;
  if (!got.empty()) out << ", got " << got;
  return out.str();
}

std::string describeNode(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing";
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsSequence()) return "a list of " + std::to_string(node.size());
  if (node.IsMap()) return "a map";
  return "?";
}

YAML::Node loadYamlFile(const std::string& path) {
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw ConfigError(path + ": cannot open file");
  } catch (const YAML::ParserException& e) {
    throw ConfigError(formatConfigError(path, e.mark, "", "YAML syntax error: " + e.msg));
  }
}

ConfigMap::ConfigMap(YAML::Node node, std::string file, std::string path,
                     std::shared_ptr<const ConfigOrigins> origins)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)), origins_(std::move(origins)) {
  if (!node_.IsMap()) {
    throw ConfigError(formatConfigError(fileOf(path_), node_.Mark(), path_.empty() ? "(top level)" : path_,
                                        "expected a map of keys", describeNode(node_)));
  }
  // yaml-cpp keeps duplicate keys as separate pairs and returns the first on lookup: reject them,
  // since a duplicated key means one of the two values is silently ignored.
  std::set<std::string> seen;
  for (const auto& kv : node_) {
    const std::string k = kv.first.Scalar();
    if (!seen.insert(k).second) {
      throw ConfigError(formatConfigError(fileOf(keyPath(k)), kv.first.Mark(), keyPath(k), "duplicate key"));
    }
  }
}

bool ConfigMap::has(const std::string& key) const {
  const YAML::Node& n = node_;
  return static_cast<bool>(n[key]);
}

void ConfigMap::fail(const std::string& key, const std::string& what, const std::string& got) const {
  const YAML::Node& n = node_;
  const YAML::Node v = n[key];
  throw ConfigError(formatConfigError(fileOf(v ? keyPath(key) : path_), v ? v.Mark() : node_.Mark(), keyPath(key), what, got));
}

void ConfigMap::failAt(const YAML::Node& where, const std::string& key, const std::string& what,
                       const std::string& got) const {
  throw ConfigError(formatConfigError(fileOf(keyPath(key)), where.Mark(), keyPath(key), what, got));
}

namespace {
std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}
}  // namespace

YAML::Node ConfigMap::required(const std::string& key) {
  const YAML::Node& n = node_;
  YAML::Node v = n[key];
  if (!v) {
    // A missing key is most often a misspelt one: point at the misspelling when there is one.
    for (const auto& kv : node_) {
      const std::string k = kv.first.Scalar();
      const std::size_t dist = editDistance(k, key);
      if (!used_.count(k) && dist <= 2 && 4 * dist <= key.size()) {
        throw ConfigError(formatConfigError(fileOf(keyPath(k)), kv.first.Mark(), keyPath(k),
                                            "unknown key (did you mean '" + key + "'?)"));
      }
    }
    fail(key, "required key is missing");
  }
  used_.insert(key);
  return v;
}

YAML::Node ConfigMap::node(const std::string& key) { return required(key); }

double ConfigMap::finiteNumber(const YAML::Node& value, const std::string& key) const {
  if (!value.IsScalar()) failAt(value, key, "expected a number", describeNode(value));
  double x = 0.0;
  // yaml-cpp accepts ".nan"/".inf" as doubles: parse, then reject non-finite values explicitly.
  if (!YAML::convert<double>::decode(value, x)) failAt(value, key, "expected a number", describeNode(value));
  if (!std::isfinite(x)) failAt(value, key, "must be a finite number", describeNode(value));
  return x;
}

double ConfigMap::number(const std::string& key) { return finiteNumber(required(key), key); }

double ConfigMap::number(const std::string& key, double fallback) {
  return has(key) ? number(key) : fallback;
}

double ConfigMap::positive(const std::string& key) {
  const YAML::Node v = required(key);
  const double x = finiteNumber(v, key);
  if (!(x > 0.0)) failAt(v, key, "must be positive", describeNode(v));
  return x;
}

double ConfigMap::positive(const std::string& key, double fallback) {
  return has(key) ? positive(key) : fallback;
}

double ConfigMap::nonNegative(const std::string& key) {
  const YAML::Node v = required(key);
  const double x = finiteNumber(v, key);
  if (x < 0.0) failAt(v, key, "must not be negative", describeNode(v));
  return x;
}

double ConfigMap::nonNegative(const std::string& key, double fallback) {
  return has(key) ? nonNegative(key) : fallback;
}

double ConfigMap::inRange(const std::string& key, double lo, double hi) {
  const YAML::Node v = required(key);
  const double x = finiteNumber(v, key);
  if (x < lo || x > hi) {
    std::ostringstream what;
    what << "must be in [" << lo << ", " << hi << "]";
    failAt(v, key, what.str(), describeNode(v));
  }
  return x;
}

double ConfigMap::inRange(const std::string& key, double lo, double hi, double fallback) {
  return has(key) ? inRange(key, lo, hi) : fallback;
}

int ConfigMap::integer(const std::string& key, long lo, long hi) {
  const YAML::Node v = required(key);
  long x = 0;
  if (!v.IsScalar() || !YAML::convert<long>::decode(v, x)) failAt(v, key, "expected an integer", describeNode(v));
  if (x < lo || x > hi) {
    failAt(v, key, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]", describeNode(v));
  }
  return static_cast<int>(x);
}

int ConfigMap::integer(const std::string& key, long lo, long hi, int fallback) {
  return has(key) ? integer(key, lo, hi) : fallback;
}

std::uint64_t ConfigMap::seed(const std::string& key, std::uint64_t fallback) {
  if (!has(key)) return fallback;
  const YAML::Node v = required(key);
  unsigned long long x = 0;
  if (!v.IsScalar() || v.Scalar().empty() || v.Scalar()[0] == '-' ||
      !YAML::convert<unsigned long long>::decode(v, x)) {
    failAt(v, key, "expected a non-negative integer seed", describeNode(v));
  }
  return static_cast<std::uint64_t>(x);
}

bool ConfigMap::boolean(const std::string& key, bool fallback) {
  if (!has(key)) return fallback;
  const YAML::Node v = required(key);
  bool b = false;
  if (!v.IsScalar() || !YAML::convert<bool>::decode(v, b)) failAt(v, key, "expected true or false", describeNode(v));
  return b;
}

std::string ConfigMap::string(const std::string& key) {
  const YAML::Node v = required(key);
  if (!v.IsScalar()) failAt(v, key, "expected a string", describeNode(v));
  return v.Scalar();
}

std::string ConfigMap::string(const std::string& key, const std::string& fallback) {
  return has(key) ? string(key) : fallback;
}

std::string ConfigMap::choice(const std::string& key, const std::vector<std::string>& choices) {
  const std::string s = string(key);
  for (const auto& c : choices) {
    if (s == c) return s;
  }
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
  fail(key, "must be one of " + list, "'" + s + "'");
}

std::string ConfigMap::choice(const std::string& key, const std::vector<std::string>& choices,
                              const std::string& fallback) {
  return has(key) ? choice(key, choices) : fallback;
}

std::vector<double> ConfigMap::numbers(const std::string& key, std::size_t min_size) {
  const YAML::Node v = required(key);
  if (!v.IsSequence()) failAt(v, key, "expected a list of numbers", describeNode(v));
  if (v.size() < min_size) {
    failAt(v, key, "expected at least " + std::to_string(min_size) + " numbers", describeNode(v));
  }
  std::vector<double> out;
  for (const auto& item : v) out.push_back(finiteNumber(item, key));
  return out;
}

Eigen::Vector3d ConfigMap::vec3(const std::string& key) {
  const YAML::Node v = required(key);
  if (!v.IsSequence() || v.size() != 3) failAt(v, key, "expected a list of 3 numbers", describeNode(v));
  Eigen::Vector3d out;
  for (int i = 0; i < 3; ++i) out[i] = finiteNumber(v[i], key);
  return out;
}

Eigen::Vector3d ConfigMap::vec3(const std::string& key, const Eigen::Vector3d& fallback) {
  return has(key) ? vec3(key) : fallback;
}

namespace {
std::string vec3Text(const Eigen::Vector3d& v) {
  return "[" + numberText(v[0]) + ", " + numberText(v[1]) + ", " + numberText(v[2]) + "]";
}
}  // namespace

Eigen::Vector3d ConfigMap::vec3NonNegative(const std::string& key) {
  const Eigen::Vector3d v = vec3(key);
  if ((v.array() < 0.0).any()) fail(key, "no entry may be negative", vec3Text(v));
  return v;
}

Eigen::Vector3d ConfigMap::vec3NonNegative(const std::string& key, const Eigen::Vector3d& fallback) {
  return has(key) ? vec3NonNegative(key) : fallback;
}

Eigen::Vector3d ConfigMap::vec3Positive(const std::string& key) {
  const Eigen::Vector3d v = vec3(key);
  if (!(v.array() > 0.0).all()) fail(key, "every entry must be positive", vec3Text(v));
  return v;
}

ConfigMap ConfigMap::map(const std::string& key) { return ConfigMap(required(key), file_, keyPath(key), origins_); }

ConfigMap ConfigMap::mapOrEmpty(const std::string& key) {
  if (has(key)) return map(key);
  YAML::Node empty(YAML::NodeType::Map);
  return ConfigMap(empty, file_, keyPath(key), origins_);
}

const std::string& ConfigMap::fileOf(const std::string& key_path) const {
  if (!origins_) return file_;
  // Longest recorded prefix that ends at a path boundary ('.' or '[').
  std::string p = key_path;
  while (true) {
    const auto it = origins_->find(p);
    if (it != origins_->end()) return it->second;
    const std::size_t cut = p.find_last_of(".[");
    if (cut == std::string::npos || cut == 0) break;
    p.resize(cut);
  }
  return file_;
}

std::vector<ConfigMap> ConfigMap::mapList(const std::string& key, std::size_t min_size) {
  const YAML::Node v = required(key);
  if (!v.IsSequence()) failAt(v, key, "expected a list of maps", describeNode(v));
  if (v.size() < min_size) {
    failAt(v, key, "expected at least " + std::to_string(min_size) + (min_size == 1 ? " item" : " items"), describeNode(v));
  }
  std::vector<ConfigMap> out;
  for (std::size_t i = 0; i < v.size(); ++i) {
    out.emplace_back(v[i], file_, keyPath(key) + "[" + std::to_string(i) + "]", origins_);
  }
  return out;
}

void ConfigMap::finish() const {
  for (const auto& kv : node_) {
    const std::string k = kv.first.Scalar();
    if (!used_.count(k)) {
      throw ConfigError(formatConfigError(fileOf(keyPath(k)), kv.first.Mark(), keyPath(k), "unknown key"));
    }
  }
}

}  // namespace y6sim
