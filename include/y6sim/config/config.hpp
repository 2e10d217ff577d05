// Strict YAML reading for every config block (vehicle, wind, gps, estimator, controller, ...).
//
// A `ConfigMap` wraps one YAML mapping together with the file it came from and its dotted key
// path (e.g. `vehicle.motor`). Readers take values by key; each read marks the key as used, and
// `finish()` rejects any key that was never read, so a typo is an error rather than a silent
// default. Every failure is a `ConfigError` whose message has the form
// `file:line:col: key: what is wrong, got X` (line and column 1-based). yaml-cpp marks carry line
// and column but not the file; a missing key has no mark of its own, so it is reported at the
// mark of the parent map.
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "y6sim/config/distribution.hpp"
#include "y6sim/config/drawn_value.hpp"
#include "y6sim/model/number_format.hpp"

namespace y6sim {

/// The one exception type for bad configuration input.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Whether a map is a distribution written in place of a number (ParameterDraws): a map with a
/// key of a distribution kind (normal, uniform, lognormal, scale_normal, choice) or truncate.
bool isDistributionMap(const YAML::Node& n);

/// Whether an origin (ConfigOrigins) is a command-line override rather than a file:
/// `--set KEY=VALUE`, or sweep's `--fix KEY=VALUE` or `--range KEY=VALUE` (one point's value).
bool isCommandLineOrigin(const std::string& origin);

/// Formats `file:line:col: key: what, got X` (the `, got X` part only when `got` is non-empty).
std::string formatConfigError(const std::string& file, const YAML::Mark& mark, const std::string& key,
                              const std::string& what, const std::string& got = {});

/// Renders a scalar or a short flow form of a node for "got X" in messages.
std::string describeNode(const YAML::Node& node);

/// Limits of every YAML file read (README, "What validate guarantees").
constexpr std::size_t kYamlMaxFileBytes = 4u << 20;  ///< file size (bytes)
constexpr std::size_t kYamlMaxDepth = 32;            ///< nesting of maps and lists
constexpr std::size_t kYamlMaxNodes = 200000;        ///< nodes, each alias counted as the nodes it repeats

/// The bytes of a regular file of at most `max_bytes` (ConfigError naming the path otherwise:
/// missing, a directory, a device such as /dev/zero, or too large).
std::string readRegularFile(const std::string& path, std::size_t max_bytes);

/// Parses the YAML text of `file`; syntax errors become ConfigError with the parser's line and
/// column. Refused, each with its own message: a second document, a key that is not a plain
/// name, a duplicate key in any map, nesting deeper than kYamlMaxDepth, more than kYamlMaxNodes
/// nodes after alias expansion, and an alias inside its own anchor. `root_path` is the key path
/// that messages give the document's root (a `--set` value's key).
YAML::Node loadYamlText(const std::string& text, const std::string& file, const std::string& root_path = "");

/// readRegularFile + loadYamlText.
YAML::Node loadYamlFile(const std::string& path);

/// Why `name` cannot be one component of a file name, or "" when it can: it must be valid UTF-8,
/// 1 to 255 bytes, not "." or "..", with no '/', no control character (C0, DEL or C1) and no comma.
std::string fileNameComponentProblem(const std::string& name);

/// Longest name that becomes part of output file names (bytes): 255 less room for the longest
/// suffix y6sim adds (`_p99999_seed18446744073709551615.json.tmp.4194304`, `sweep_..._timing.csv`).
constexpr std::size_t kMaxNameBytes = 200;

/// Why `name` cannot name outputs, or "": a scenario's or an external controller's name must be
/// a file-name component (fileNameComponentProblem) of at most kMaxNameBytes bytes, and not the
/// name of a file y6sim writes into --out (`.y6sim.lock`, `manifest.json`, ...).
std::string outputNameProblem(const std::string& name);

/// `text` with every control character written as an escape (`\x1b`, `\n`, `\t`, a C1 control
/// as `\u0085`), so that no byte of an input (a terminal's ESC sequence, a NUL) reaches the
/// terminal or a one-line message raw; with `keep_line_breaks` a '\n' stays a line break (tables).
std::string printableText(const std::string& text, bool keep_line_breaks = false);

/// Whether `text` is valid UTF-8 (no overlong forms, no surrogates, at most U+10FFFF).
bool isValidUtf8(const std::string& text);

/// Which file each dotted key path came from, when a tree was merged from several files
/// (scenario includes). A key's file is that of its longest recorded prefix.
using ConfigOrigins = std::map<std::string, std::string>;

/// The number a distribution replaced in an include or a `--set`, by key path (what a
/// `scale_normal` scales).
using ValuesBeneath = std::map<std::string, YAML::Node>;

/// A distribution of a tree as first parsed (config/distribution.hpp), by key path
/// (ParameterDraws::parsed): the description, and for a scale_normal whose nominal value was the
/// reader's fallback (nothing beneath it), that fallback.
struct ParsedDistribution {
  Distribution distribution;
  bool nominal_from_fallback = false;
  double fallback = 0.0;
};
using ParsedDistributions = std::map<std::string, ParsedDistribution>;

/// How the numeric readers of ConfigMap treat a distribution written in place of a number
/// (README, "Random parameters"): `{normal: [mean, std]}`, `{uniform: [lo, hi]}`,
/// `{lognormal: [mu, sigma]}` (of the log), `{scale_normal: std}` (a factor N(1, std) on the
/// nominal value), `{choice: [a, b, ...]}`, each with an optional `truncate: [lo, hi]`.
///
/// Nominal (default-constructed): each distribution reads as its nominal value, the value the
/// scenario describes without randomness (the mean of a normal, the middle of a uniform,
/// exp(mu) of a lognormal, the value beneath a scale_normal, the first of a choice). Seeded:
/// each reads as a draw from its own stream, seeded from the run's seed and the key path, so a
/// key gets the same value at a seed whatever else is random and in whatever order keys are read
/// (every controller meets the same vehicle at a seed). Every value read is recorded.
///
/// A distribution's YAML is parsed (and checked) once per tree: `parsed`, shared by every read of
/// one tree, holds the descriptions by key path; a read draws from the description found there,
/// and a read that `adds_parsed` (a scenario's first read, at its nominal values) adds each one
/// it parses. The reads for each seed then only draw.
class ParameterDraws {
 public:
  ParameterDraws() = default;
  explicit ParameterDraws(std::uint64_t seed) : seeded_(true), seed_(seed) {}

  bool seeded() const { return seeded_; }
  std::uint64_t seed() const { return seed_; }
  /// The values read, in the order first read (a key read twice is recorded once).
  const std::vector<DrawnValue>& values() const { return values_; }
  void record(const std::string& key_path, double value);

  /// What a `scale_normal` scales: the node it replaced in an include or a `--set`, by key path.
  ValuesBeneath beneath;
  /// The distributions of the tree parsed so far (null: each read parses its own).
  std::shared_ptr<ParsedDistributions> parsed;
  bool adds_parsed = false;  ///< whether a distribution parsed by this read is added to `parsed`

 private:
  bool seeded_ = false;
  std::uint64_t seed_ = 0;
  std::vector<DrawnValue> values_;
};

/// The values a numeric key accepts, which the support of a distribution in its place must lie
/// in: [lo, hi], open at lo when `lo_open` (a `positive` key).
struct ValidRange {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
};

/// One YAML mapping being read strictly. Not copyable into two readers of the same keys.
class ConfigMap {
 public:
  /// `node` must be a map (else ConfigError at its mark); `path` is its dotted key ("" for root).
  /// `origins` (optional) names the file of merged-in subtrees; `file` is the default.
  /// `draws` (optional) decides how distributions read (nominal when absent) and records them.
  ConfigMap(YAML::Node node, std::string file, std::string path,
            std::shared_ptr<const ConfigOrigins> origins = nullptr,
            std::shared_ptr<ParameterDraws> draws = nullptr);

  bool has(const std::string& key) const;

  // Numbers. `positive` means > 0, `nonNegative` means >= 0; all reject NaN and infinity. Each
  // accepts a distribution (ParameterDraws) in place of the number; a fallback is then the
  // nominal value a `scale_normal` scales when nothing lies beneath it.
  double number(const std::string& key);
  double number(const std::string& key, double fallback);
  double positive(const std::string& key);
  double positive(const std::string& key, double fallback);
  double nonNegative(const std::string& key);
  double nonNegative(const std::string& key, double fallback);
  /// A finite number in [lo, hi].
  double inRange(const std::string& key, double lo, double hi);
  double inRange(const std::string& key, double lo, double hi, double fallback);
  int integer(const std::string& key, long lo, long hi);
  int integer(const std::string& key, long lo, long hi, int fallback);
  std::uint64_t seed(const std::string& key, std::uint64_t fallback);
  bool boolean(const std::string& key, bool fallback);
  std::string string(const std::string& key);
  std::string string(const std::string& key, const std::string& fallback);
  /// A string that must be one of `choices`.
  std::string choice(const std::string& key, const std::vector<std::string>& choices);
  std::string choice(const std::string& key, const std::vector<std::string>& choices,
                     const std::string& fallback);
  /// A sequence of exactly three finite numbers.
  Eigen::Vector3d vec3(const std::string& key);
  Eigen::Vector3d vec3(const std::string& key, const Eigen::Vector3d& fallback);
  /// Three numbers, each >= 0 (or each > 0 for the `Positive` form).
  Eigen::Vector3d vec3NonNegative(const std::string& key);
  Eigen::Vector3d vec3NonNegative(const std::string& key, const Eigen::Vector3d& fallback);
  Eigen::Vector3d vec3Positive(const std::string& key);
  /// A sequence of finite numbers (any length >= min_size).
  std::vector<double> numbers(const std::string& key, std::size_t min_size = 0);
  /// A number (or a distribution) found inside a value of this map, e.g. one coordinate of a
  /// waypoint list; `key` is its path below this map (`points[2][1]`).
  double numberAt(const YAML::Node& value, const std::string& key) const;

  /// A nested map, read strictly by the returned reader.
  ConfigMap map(const std::string& key);
  /// Nested map or an empty one if absent (reported, if ever needed, at this map's mark).
  ConfigMap mapOrEmpty(const std::string& key);
  /// `keys` of the nested map `child` are read by another reader (the keys every controller
  /// block shares): every later map(child) / mapOrEmpty(child) reader counts them as read, so
  /// its finish() does not refuse them. The tree is not changed.
  void readElsewhere(const std::string& child, const std::vector<std::string>& keys);
  /// The raw node of a key (marked as used); throws if missing.
  YAML::Node node(const std::string& key);

  /// Throws for the first key that was never read.
  void finish() const;
  /// The keys not read so far, in file order (e.g. to find named blocks such as external
  /// controllers, whose names are not known in advance).
  std::vector<std::string> unreadKeys() const;
  /// The raw node of a key without marking it read (null when absent).
  YAML::Node peek(const std::string& key) const;

  /// Throws a ConfigError located at `key` (or at the map if the key is absent).
  [[noreturn]] void fail(const std::string& key, const std::string& what, const std::string& got = {}) const;
  [[noreturn]] void failAt(const YAML::Node& where, const std::string& key, const std::string& what,
                           const std::string& got = {}) const;

  /// `key` is wrong given the value of `setting` (e.g. a turbulence key without turbulence):
  /// reported at `key`, unless `setting` came from a `--set`, which is then blamed.
  [[noreturn]] void failConflict(const std::string& key, const std::string& setting, const std::string& what) const;
  /// "file:line:col" of a key's value (or of this map when the key is absent).
  std::string location(const std::string& key) const;

  const std::string& file() const { return file_; }
  /// The file that provided the dotted key path `key_path`.
  const std::string& fileOf(const std::string& key_path) const;
  /// The items of a list of maps, each read strictly with path `key[i]`.
  std::vector<ConfigMap> mapList(const std::string& key, std::size_t min_size = 0);
  const std::string& path() const { return path_; }
  std::string keyPath(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  YAML::Mark mark() const { return node_.Mark(); }

 private:
  YAML::Node required(const std::string& key);
  /// A plain number (a scalar), or the value of a distribution (`fallback`: nominal of a
  /// scale_normal with nothing beneath; `integer`: only choice and whole-number uniform).
  double finiteNumber(const YAML::Node& value, const std::string& key, const double* fallback = nullptr,
                      bool integer = false, const ValidRange& range = {}) const;
  double plainNumber(const YAML::Node& value, const std::string& key) const;
  double distributionValue(const YAML::Node& value, const std::string& key, const double* fallback,
                           bool integer, const ValidRange& range) const;
  /// Parses and checks a distribution's YAML (every rule but the key's valid range).
  Distribution parseDistribution(const YAML::Node& value, const std::string& key, const double* fallback,
                                 bool integer, bool* nominal_from_fallback) const;
  /// "got" text of a number that failed a range check: the scalar, or the value drawn and the
  /// distribution it came from.
  std::string gotNumber(const YAML::Node& value, double x) const;
  /// The text of a plain decimal integer scalar (refusing quotes, 0x/0o forms and leading zeros).
  std::string decimalDigits(const YAML::Node& value, const std::string& key, const std::string& what) const;
  long long decimalInteger(const YAML::Node& value, const std::string& key, const std::string& what) const;

  YAML::Node node_;
  std::string file_;
  std::string path_;
  std::set<std::string> used_;
  std::map<std::string, std::vector<std::string>> read_elsewhere_;  ///< child key -> its keys read elsewhere
  std::shared_ptr<const ConfigOrigins> origins_;
  std::shared_ptr<ParameterDraws> draws_;
};

}  // namespace y6sim
