#include "y6sim/config/config.hpp"

#include <yaml-cpp/anchor.h>
#include <yaml-cpp/eventhandler.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <tuple>

#include "y6sim/model/random.hpp"

namespace y6sim {

bool isDistributionMap(const YAML::Node& n) {
  if (!n.IsMap()) return false;
  for (const auto& kv : n) {
    const std::string k = kv.first.IsScalar() ? kv.first.Scalar() : std::string();
    if (k == "normal" || k == "uniform" || k == "lognormal" || k == "scale_normal" || k == "choice" || k == "truncate") {
      return true;
    }
  }
  return false;
}

bool isCommandLineOrigin(const std::string& origin) {
  for (const char* option : {"--set ", "--fix ", "--range "}) {
    if (origin.rfind(option, 0) == 0) return true;
  }
  return false;
}

std::string formatConfigError(const std::string& file, const YAML::Mark& mark, const std::string& key,
                              const std::string& what, const std::string& got) {
  std::ostringstream out;
  out << file;
  // A `--set KEY=VALUE` origin has no lines of its own (its value was parsed on its own).
  if (!mark.is_null() && !isCommandLineOrigin(file)) out << ':' << mark.line + 1 << ':' << mark.column + 1;
  out << ": ";
  if (!key.empty()) out << key << ": ";
  out << what;
  if (!got.empty()) out << ", got " << got;
  // A message is one line of text: control characters that a key or a value may hold (a NUL
  // would end the message early; a C1 control, U+0080 to U+009F, is a line break to some
  // terminals) are written as escapes.
  return printableText(out.str());
}

std::string printableText(const std::string& raw, bool keep_line_breaks) {
  std::string text;
  for (std::size_t i = 0; i < raw.size(); ++i) {
    const auto c = static_cast<unsigned char>(raw[i]);
    const auto next = i + 1 < raw.size() ? static_cast<unsigned char>(raw[i + 1]) : 0;
    if (c == 0xC2 && next >= 0x80 && next <= 0x9F) {  // UTF-8 of a C1 control
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", next);
      text += buf;
      ++i;
    } else if (c >= 0x80) {  // a valid UTF-8 sequence as it is; a stray byte (0x9b: an 8-bit CSI) as an escape
      const std::size_t len = c >= 0xF0 ? 4 : c >= 0xE0 ? 3 : c >= 0xC0 ? 2 : 1;
      if (len > 1 && isValidUtf8(raw.substr(i, len))) {
        text.append(raw, i, len);
        i += len - 1;
      } else {
        char buf[8];
        std::snprintf(buf, sizeof buf, "\\x%02x", c);
        text += buf;
      }
    } else if (c >= 0x20 && c != 0x7F) {
      text += raw[i];
    } else if (c == '\n') {
      text += keep_line_breaks ? "\n" : "\\n";
    } else if (c == '\t') {
      text += "\\t";
    } else if (c == '\r') {
      text += "\\r";
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      text += buf;
    }
  }
  return text;
}

std::string describeNode(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing";
  if (node.IsScalar()) return node.Tag() == "!" ? "\"" + node.Scalar() + "\"" : "'" + node.Scalar() + "'";
  if (node.IsSequence()) return "a list of " + std::to_string(node.size());
  if (node.IsMap()) return "a map";
  return "?";
}

bool isValidUtf8(const std::string& text) {
  std::size_t i = 0;
  const std::size_t n = text.size();
  while (i < n) {
    const auto c = static_cast<unsigned char>(text[i]);
    std::size_t len = 0;
    std::uint32_t cp = 0;
    if (c < 0x80) {
      ++i;
      continue;
    } else if ((c & 0xE0) == 0xC0) {
      len = 2, cp = c & 0x1F;
    } else if ((c & 0xF0) == 0xE0) {
      len = 3, cp = c & 0x0F;
    } else if ((c & 0xF8) == 0xF0) {
      len = 4, cp = c & 0x07;
    } else {
      return false;
    }
    if (i + len > n) return false;
    for (std::size_t k = 1; k < len; ++k) {
      const auto cc = static_cast<unsigned char>(text[i + k]);
      if ((cc & 0xC0) != 0x80) return false;
      cp = (cp << 6) | (cc & 0x3F);
    }
    const std::uint32_t min_cp[] = {0, 0, 0x80, 0x800, 0x10000};
    if (cp < min_cp[len] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return false;
    i += len;
  }
  return true;
}

std::string fileNameComponentProblem(const std::string& name) {
  if (name.empty()) return "must not be empty (it names output files)";
  if (name.size() > 255) return "must be at most 255 bytes (it names output files), got " + std::to_string(name.size());
  if (!isValidUtf8(name)) return "must be valid UTF-8";
  if (name == "." || name == "..") return "must not be '.' or '..' (it names output files)";
  for (const char ch : name) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '/') return "must not contain '/' (it names output files)";
    if (c == ',') return "must not contain a comma (it is a CSV field)";
    if (c < 0x20 || c == 0x7F) return "must not contain control characters";
  }
  // The C1 controls U+0080..U+009F (UTF-8 C2 80..C2 9F), e.g. NEL, are control characters too.
  for (std::size_t i = 0; i + 1 < name.size(); ++i) {
    if (static_cast<unsigned char>(name[i]) == 0xC2 && static_cast<unsigned char>(name[i + 1]) <= 0x9F) {
      return "must not contain control characters";
    }
  }
  return "";
}

std::string outputNameProblem(const std::string& name) {
  if (name.size() > kMaxNameBytes) {
    return "is " + std::to_string(name.size()) + " bytes long, at most " + std::to_string(kMaxNameBytes) +
           " are allowed (it names output files, with suffixes such as _p0000_seed<N>.json)";
  }
  if (std::string problem = fileNameComponentProblem(name); !problem.empty()) return problem;
  for (const char* reserved : {".y6sim.lock", "manifest.json", "compare.csv", "tables.md", "check.md", "check.junit.xml"}) {
    if (name == reserved) return std::string("must not be '") + reserved + "' (y6sim writes a file of that name into --out)";
  }
  return "";
}

namespace {

/// Checks a YAML text event by event before any node is built: one document, plain scalar keys,
/// no duplicate key, bounded nesting, and a bounded node count once aliases are expanded (an
/// alias inside its own anchor, or aliases of aliases, would otherwise recurse or blow up in
/// every reader that walks the tree).
class YamlScan final : public YAML::EventHandler {
 public:
  YamlScan(std::string file, std::string root_path) : file_(std::move(file)), root_path_(std::move(root_path)) {}

  void OnDocumentStart(const YAML::Mark& mark) override {
    if (++documents_ > 1) {
      throw ConfigError(formatConfigError(file_, mark, "", "only one YAML document per file (a second one starts here)"));
    }
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override { leaf(mark, anchor, "~", false); }
  void OnScalar(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor, const std::string& value) override {
    untagged(mark, tag);
    leaf(mark, anchor, value, true);
  }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    const std::string path = childPath(mark, nullptr, nullptr);
    if (anchor >= anchor_nodes_.size() || anchor_nodes_[anchor] == 0) {
      throw ConfigError(formatConfigError(file_, mark, path, "alias refers to a node that contains it (a recursive alias)"));
    }
    aliases_ = true;
    count(mark, path, anchor_nodes_[anchor]);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor, YAML::EmitterStyle::value) override {
    untagged(mark, tag);
    open(mark, anchor, false);
  }
  void OnSequenceEnd() override { close(); }
  void OnMapStart(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor, YAML::EmitterStyle::value) override {
    untagged(mark, tag);
    open(mark, anchor, true);
  }
  void OnMapEnd() override { close(); }

 private:
  struct Frame {
    bool map = false;
    std::string path;
    YAML::anchor_t anchor = 0;
    std::size_t nodes_before = 0;  ///< node count when the collection opened
    std::size_t items = 0;         ///< sequence items, or map keys and values
    std::string key;               ///< the key whose value comes next (maps)
    std::set<std::string> keys;
  };

  /// The path of the node about to be read, after handling it as a key when it is one. Returns
  /// with `*is_key` true when the node was a map key.
  std::string childPath(const YAML::Mark& mark, const std::string* scalar, bool* is_key) {
    if (stack_.empty()) return root_path_;
    Frame& f = stack_.back();
    const std::size_t item = f.items++;
    if (!f.map) return f.path + "[" + std::to_string(item) + "]";
    if (item % 2 == 1) return f.path.empty() ? f.key : f.path + "." + f.key;
    // A key: it must be a plain name, and appear once.
    const std::string where = f.path.empty() ? "(top level)" : f.path;
    if (!scalar) throw ConfigError(formatConfigError(file_, mark, where, "a key must be a plain name (not empty, a list, a map or an alias)"));
    f.key = *scalar;
    const std::string path = f.path.empty() ? f.key : f.path + "." + f.key;
    if (!f.keys.insert(f.key).second) throw ConfigError(formatConfigError(file_, mark, path, "duplicate key"));
    if (is_key) *is_key = true;
    return path;
  }

  /// An explicit tag (`!!str 2.0`, `!!float "2"`, `!custom x`) would make the type of a value
  /// depend on a tag the readers ignore: refused. yaml-cpp gives plain nodes "?" and quoted
  /// scalars "!" (a quoted scalar is a string).
  void untagged(const YAML::Mark& mark, const std::string& tag) const {
    if (tag.empty() || tag == "?" || tag == "!") return;
    std::string where = root_path_;  // the path of the node about to be read
    if (!stack_.empty()) {
      const Frame& f = stack_.back();
      if (!f.map) {
        where = f.path + "[" + std::to_string(f.items) + "]";
      } else if (f.items % 2 == 1) {
        where = f.path.empty() ? f.key : f.path + "." + f.key;
      } else {
        where = f.path.empty() ? "(top level)" : f.path;
      }
    }
    const std::string core = "tag:yaml.org,2002:";  // `!!str` as yaml-cpp resolves it
    const std::string shown = tag.rfind(core, 0) == 0 ? "!!" + tag.substr(core.size()) : tag;
    throw ConfigError(formatConfigError(file_, mark, where, "YAML tags are not accepted (write the value plainly)",
                                        "'" + shown + "'"));
  }

  void leaf(const YAML::Mark& mark, YAML::anchor_t anchor, const std::string& value, bool scalar) {
    bool is_key = false;
    const std::string path = childPath(mark, scalar ? &value : nullptr, &is_key);
    if (is_key) return;
    count(mark, path, 1);
    remember(anchor, 1);
  }

  void open(const YAML::Mark& mark, YAML::anchor_t anchor, bool map) {
    Frame f;
    f.map = map;
    f.path = childPath(mark, nullptr, nullptr);
    if (stack_.size() >= kYamlMaxDepth) {
      throw ConfigError(formatConfigError(file_, mark, f.path,
                                          "nesting deeper than " + std::to_string(kYamlMaxDepth) + " levels"));
    }
    count(mark, f.path, 1);
    f.anchor = anchor;
    f.nodes_before = nodes_ - 1;
    stack_.push_back(std::move(f));
  }

  void close() {
    const Frame& f = stack_.back();
    remember(f.anchor, nodes_ - f.nodes_before);
    stack_.pop_back();
  }

  void remember(YAML::anchor_t anchor, std::size_t nodes) {
    if (anchor == YAML::NullAnchor) return;
    if (anchor >= anchor_nodes_.size()) anchor_nodes_.resize(anchor + 1, 0);
    anchor_nodes_[anchor] = nodes;
  }

  void count(const YAML::Mark& mark, const std::string& path, std::size_t nodes) {
    nodes_ += nodes;
    if (nodes_ > kYamlMaxNodes) {
      const std::string what = aliases_ ? "aliases expand to more than " + std::to_string(kYamlMaxNodes) + " nodes"
                                        : "more than " + std::to_string(kYamlMaxNodes) + " nodes";
      throw ConfigError(formatConfigError(file_, mark, path, what));
    }
  }

  std::string file_;
  std::string root_path_;  ///< key path of the document's root ("" for a file)
  int documents_ = 0;
  std::size_t nodes_ = 0;  ///< nodes so far, aliases counted as the nodes they stand for
  bool aliases_ = false;
  std::vector<Frame> stack_;
  std::vector<std::size_t> anchor_nodes_;  ///< by anchor id: node count once complete (0: still open)
};

}  // namespace

YAML::Node loadYamlText(const std::string& text, const std::string& file, const std::string& root_path) {
  try {
    std::istringstream in(text);
    YAML::Parser parser(in);
    YamlScan scan(file, root_path);
    while (parser.HandleNextDocument(scan)) {
    }
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(formatConfigError(file, e.mark, "", "YAML syntax error: " + e.msg));
  }
}

std::string readRegularFile(const std::string& path, std::size_t max_bytes) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) throw ConfigError(path + ": cannot open file");
  if (fs::is_directory(st)) throw ConfigError(path + ": is a directory, not a regular file");
  if (!fs::is_regular_file(st)) throw ConfigError(path + ": not a regular file");
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) throw ConfigError(path + ": cannot open file");
  if (size > max_bytes) {
    throw ConfigError(path + ": larger than " + std::to_string(max_bytes) + " bytes, got " + std::to_string(size));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path + ": cannot open file");
  std::string text(static_cast<std::size_t>(size), '\0');
  in.read(text.data(), static_cast<std::streamsize>(size));
  if (in.gcount() != static_cast<std::streamsize>(size)) throw ConfigError(path + ": cannot read file");
  return text;
}

YAML::Node loadYamlFile(const std::string& path) { return loadYamlText(readRegularFile(path, kYamlMaxFileBytes), path); }

void ParameterDraws::record(const std::string& key_path, double value) {
  for (const auto& d : values_) {
    if (d.key_path == key_path) return;
  }
  values_.push_back({key_path, value});
}

ConfigMap::ConfigMap(YAML::Node node, std::string file, std::string path,
                     std::shared_ptr<const ConfigOrigins> origins, std::shared_ptr<ParameterDraws> draws)
    : node_(std::move(node)),
      file_(std::move(file)),
      path_(std::move(path)),
      origins_(std::move(origins)),
      draws_(std::move(draws)) {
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

std::string ConfigMap::location(const std::string& key) const {
  const YAML::Node& n = node_;
  const YAML::Node v = n[key];
  const YAML::Mark mark = v ? v.Mark() : node_.Mark();
  std::string out = fileOf(v ? keyPath(key) : path_);
  if (!mark.is_null()) out += ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
  return out;
}

void ConfigMap::failConflict(const std::string& key, const std::string& setting, const std::string& what) const {
  const std::string& origin = fileOf(keyPath(setting));
  if (has(setting) && isCommandLineOrigin(origin)) {
    throw ConfigError(formatConfigError(origin, YAML::Mark::null_mark(), keyPath(setting),
                                        "conflicts with " + keyPath(key) + " (" + location(key) + "), which " + what));
  }
  fail(key, what);
}

namespace {
/// A scalar written in quotes ('2.0' or "2.0"): yaml-cpp tags it "!", a plain scalar "?".
bool quoted(const YAML::Node& v) { return v.Tag() == "!"; }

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

std::string ConfigMap::decimalDigits(const YAML::Node& v, const std::string& key, const std::string& what) const {
  if (!v.IsScalar()) failAt(v, key, what, describeNode(v));
  if (quoted(v)) failAt(v, key, what + ", not a quoted string", describeNode(v));
  const std::string& s = v.Scalar();
  const std::size_t sign = (!s.empty() && (s[0] == '-' || s[0] == '+')) ? 1 : 0;
  const std::string digits = s.substr(sign);
  if (digits.size() > 1 && digits[0] == '0') {
    if (digits[1] == 'x' || digits[1] == 'X' || digits[1] == 'o' || digits[1] == 'O') {
      failAt(v, key, what + " in decimal (hexadecimal and octal forms are not accepted)", describeNode(v));
    }
    if (digits.find_first_not_of("0123456789") == std::string::npos) {
      failAt(v, key, what + " in decimal without a leading zero (a leading zero reads as octal elsewhere)",
             describeNode(v));
    }
  }
  if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos) {
    failAt(v, key, what, describeNode(v));
  }
  return s;
}

long long ConfigMap::decimalInteger(const YAML::Node& v, const std::string& key, const std::string& what) const {
  const std::string s = decimalDigits(v, key, what);
  errno = 0;
  const long long x = std::strtoll(s.c_str(), nullptr, 10);
  if (errno == ERANGE) failAt(v, key, what + " of at most 18 digits", describeNode(v));
  return x;
}

double ConfigMap::plainNumber(const YAML::Node& value, const std::string& key) const {
  if (!value.IsScalar()) failAt(value, key, "expected a number", describeNode(value));
  if (quoted(value)) failAt(value, key, "expected a number, not a quoted string", describeNode(value));
  // A whole number with a leading zero (`0250`) is octal to YAML 1.1 readers and decimal to
  // yaml-cpp: refused as for integer keys, and so are the 0x and 0o forms.
  const std::string& text = value.Scalar();
  const std::string digits = text.substr((!text.empty() && (text[0] == '-' || text[0] == '+')) ? 1 : 0);
  if (digits.size() > 1 && digits[0] == '0') {
    if (digits[1] == 'x' || digits[1] == 'X' || digits[1] == 'o' || digits[1] == 'O') {
      failAt(value, key, "expected a number in decimal (hexadecimal and octal forms are not accepted)", describeNode(value));
    }
    if (digits.find_first_not_of("0123456789") == std::string::npos) {
      failAt(value, key, "expected a number in decimal without a leading zero (a leading zero reads as octal elsewhere)",
             describeNode(value));
    }
  }
  double x = 0.0;
  // yaml-cpp accepts ".nan"/".inf" as doubles: parse, then reject non-finite values explicitly.
  if (!YAML::convert<double>::decode(value, x)) failAt(value, key, "expected a number", describeNode(value));
  if (!std::isfinite(x)) failAt(value, key, "must be a finite number", describeNode(value));
  return x;
}

double ConfigMap::finiteNumber(const YAML::Node& value, const std::string& key, const double* fallback,
                               bool integer, const ValidRange& range) const {
  if (value.IsMap()) return distributionValue(value, key, fallback, integer, range);
  if (integer) return static_cast<double>(decimalInteger(value, key, "expected an integer"));
  return plainNumber(value, key);
}

namespace {

/// Flow form of a small node for messages: `{normal: [2.2, 0.1]}`.
std::string flowText(const YAML::Node& node) {
  YAML::Emitter e;
  e.SetMapFormat(YAML::Flow);
  e.SetSeqFormat(YAML::Flow);
  e << node;
  return e.c_str();
}

constexpr const char* kDistributionKinds = "normal, uniform, lognormal, scale_normal or choice";

}  // namespace

Distribution ConfigMap::parseDistribution(const YAML::Node& v, const std::string& key, const double* fallback,
                                          bool integer, bool* nominal_from_fallback) const {
  const std::string path = keyPath(key);
  std::string kind;
  YAML::Node params, truncate;
  bool truncated = false;
  std::set<std::string> seen;
  for (const auto& kv : v) {
    const std::string k = kv.first.Scalar();
    if (!seen.insert(k).second) failAt(kv.first, key + "." + k, "duplicate key");
    if (k == "truncate") {
      truncate = kv.second;
      truncated = true;
    } else if (k == "normal" || k == "uniform" || k == "lognormal" || k == "scale_normal" || k == "choice") {
      if (!kind.empty()) failAt(kv.first, key, "a distribution has one kind, got both " + kind + " and " + k);
      kind = k;
      params = kv.second;
    } else {
      failAt(kv.first, key + "." + k,
             std::string("unknown key of a distribution (expected ") + kDistributionKinds + ", and truncate)");
    }
  }
  if (kind.empty()) {
    failAt(v, key, std::string("expected a number or a distribution (") + kDistributionKinds + ")", flowText(v));
  }
  const std::string pkey = key + "." + kind;
  // [a, b] of two plain numbers.
  auto pair = [&](const YAML::Node& n, const std::string& k, const char* names) {
    if (!n.IsSequence() || n.size() != 2) failAt(n, k, std::string("expected ") + names, describeNode(n));
    return std::pair<double, double>{plainNumber(n[0], k + "[0]"), plainNumber(n[1], k + "[1]")};
  };
  if (integer && kind != "choice" && kind != "uniform") {
    failAt(v, key, "an integer key takes only choice or uniform", flowText(v));
  }
  Distribution d;
  d.integer = integer;
  *nominal_from_fallback = false;
  if (kind == "normal" || kind == "lognormal") {
    const auto [a, b] = pair(params, pkey, kind == "normal" ? "[mean, std]" : "[mu, sigma] (of the log)");
    if (b < 0.0) failAt(params[1], pkey + "[1]", "must not be negative", describeNode(params[1]));
    if (kind == "lognormal" && !(std::abs(a) + 10.0 * b < 700.0)) {
      failAt(params, pkey, "mu and sigma must keep exp(mu + 10 sigma) finite (|mu| + 10 sigma < 700)", flowText(params));
    }
    if (kind == "normal") {
      d.law = NormalDistribution{a, b};
      d.nominal = a;
    } else {
      d.law = LognormalDistribution{a, b};
      d.nominal = std::exp(a);
    }
  } else if (kind == "uniform") {
    const auto [a, b] = pair(params, pkey, "[lo, hi]");
    if (b < a) failAt(params, pkey, "lo must not exceed hi", flowText(params));
    if (integer) {
      if (a != std::floor(a) || b != std::floor(b)) {
        failAt(params, pkey, "the bounds of an integer key must be whole numbers", flowText(params));
      }
      if (std::abs(a) > 1e9 || std::abs(b) > 1e9) {
        failAt(params, pkey, "the bounds of an integer key must be at most 1e9 in magnitude", flowText(params));
      }
      d.nominal = std::floor(0.5 * (a + b) + 0.5);
    } else {
      d.nominal = 0.5 * (a + b);
    }
    d.law = UniformDistribution{a, b};
  } else if (kind == "scale_normal") {
    const double a = plainNumber(params, pkey);
    if (a < 0.0) failAt(params, pkey, "must not be negative", describeNode(params));
    const auto below = draws_ ? draws_->beneath.find(path) : decltype(draws_->beneath.end()){};
    if (draws_ && below != draws_->beneath.end()) {
      d.nominal = plainNumber(below->second, key);
    } else if (fallback) {
      d.nominal = *fallback;
      *nominal_from_fallback = true;
    } else {
      failAt(v, key, "scale_normal needs a nominal value to scale: a number beneath it in an included file or an "
                     "earlier --set, or a key that has a default", flowText(v));
    }
    d.law = ScaleNormalDistribution{a};
  } else {  // choice
    if (!params.IsSequence() || params.size() == 0) failAt(params, pkey, "expected a non-empty list of numbers", describeNode(params));
    ChoiceDistribution c;
    for (std::size_t i = 0; i < params.size(); ++i) {
      const std::string ik = pkey + "[" + std::to_string(i) + "]";
      c.values.push_back(integer ? static_cast<double>(decimalInteger(params[i], ik, "expected an integer"))
                                 : plainNumber(params[i], ik));
    }
    d.nominal = c.values.front();
    d.law = std::move(c);
  }
  if (truncated) {
    std::tie(d.truncate_lo, d.truncate_hi) = pair(truncate, key + ".truncate", "[lo, hi]");
    d.truncated = true;
    if (d.truncate_hi < d.truncate_lo) failAt(truncate, key + ".truncate", "lo must not exceed hi", flowText(truncate));
    if (d.nominal < d.truncate_lo || d.nominal > d.truncate_hi) {
      failAt(truncate, key + ".truncate", "must contain the nominal value " + numberText(d.nominal), flowText(truncate));
    }
    // Share of the distribution the truncation keeps, where drawing is by rejection.
    const double mass = d.keptMass();
    if (mass < kMinTruncatedMass) {
      failAt(truncate, key + ".truncate",
             "keeps only " + numberText(100.0 * mass) + " % of the distribution (at least 1 % is needed)", flowText(truncate));
    }
  }
  return d;
}

double ConfigMap::distributionValue(const YAML::Node& v, const std::string& key, const double* fallback,
                                    bool integer, const ValidRange& range) const {
  const std::string path = keyPath(key);
  // The description parsed by an earlier read of this tree, if it was read the same way (an
  // integer key; a scale_normal scaling the same fallback); else parsed here.
  const Distribution* d = nullptr;
  Distribution here;
  if (draws_ && draws_->parsed) {
    const auto it = draws_->parsed->find(path);
    if (it != draws_->parsed->end() && it->second.distribution.integer == integer &&
        (!it->second.nominal_from_fallback || (fallback && *fallback == it->second.fallback))) {
      d = &it->second.distribution;
    }
  }
  if (!d) {
    bool from_fallback = false;
    here = parseDistribution(v, key, fallback, integer, &from_fallback);
    d = &here;
    if (draws_ && draws_->parsed && draws_->adds_parsed) {
      ParsedDistribution& p = (*draws_->parsed)[path];
      p = {here, from_fallback, from_fallback ? *fallback : 0.0};
      d = &p.distribution;
    }
  }
  // Every value the distribution can give (after truncation) must lie in the key's valid range,
  // so that a scenario `validate` accepts never draws an invalid value for this key.
  {
    const Distribution::Support s = d->support();
    const bool below = s.lo < range.lo || (range.lo_open && s.lo == range.lo && !(s.open_at_zero && s.lo == 0.0));
    if (below || s.hi > range.hi) {
      std::ostringstream what;
      // An infinite end is open: (0, inf), (-inf, inf).
      auto interval = [](double lo, bool lo_open, double hi) {
        std::ostringstream o;
        o << (lo_open || std::isinf(lo) ? "(" : "[") << lo << ", " << hi << (std::isinf(hi) ? ")" : "]");
        return o.str();
      };
      what << "can draw values outside the key's valid range " << interval(range.lo, range.lo_open, range.hi)
           << " (the distribution's values span " << interval(s.lo, false, s.hi)
           << "): narrow it or add truncate: [lo, hi]";
      failAt(v, key, what.str(), flowText(v));
    }
  }
  double x = d->nominal;
  if (draws_ && draws_->seeded()) {
    Rng rng(parameterStream(draws_->seed(), path));
    const std::optional<double> drawn = d->draw(rng);
    if (!drawn) {
      const YAML::Node truncate = v["truncate"];
      failAt(truncate, key + ".truncate", "no draw fell inside it in " + std::to_string(kMaxRejections) + " tries",
             flowText(truncate));
    }
    x = *drawn;
  }
  if (!std::isfinite(x)) failAt(v, key, "drew a value that is not finite", flowText(v));
  if (draws_) draws_->record(path, x);
  return x;
}

std::string ConfigMap::gotNumber(const YAML::Node& v, double x) const {
  if (!v.IsMap()) return describeNode(v);
  if (draws_ && draws_->seeded()) {
    return numberText(x) + " (drawn from " + flowText(v) + " for seed " + std::to_string(draws_->seed()) + ")";
  }
  return numberText(x) + " (the nominal value of " + flowText(v) + ")";
}

double ConfigMap::numberAt(const YAML::Node& value, const std::string& key) const { return finiteNumber(value, key); }

double ConfigMap::number(const std::string& key) { return finiteNumber(required(key), key); }

double ConfigMap::number(const std::string& key, double fallback) {
  return has(key) ? finiteNumber(required(key), key, &fallback) : fallback;
}

double ConfigMap::positive(const std::string& key) {
  const YAML::Node v = required(key);
  const double x = finiteNumber(v, key, nullptr, false, {0.0, std::numeric_limits<double>::infinity(), true});
  if (!(x > 0.0)) failAt(v, key, "must be positive", gotNumber(v, x));
  return x;
}

double ConfigMap::positive(const std::string& key, double fallback) {
  if (!has(key)) return fallback;
  const YAML::Node v = required(key);
  const double x = finiteNumber(v, key, &fallback, false, {0.0, std::numeric_limits<double>::infinity(), true});
  if (!(x > 0.0)) failAt(v, key, "must be positive", gotNumber(v, x));
  return x;
}

double ConfigMap::nonNegative(const std::string& key) {
  const YAML::Node v = required(key);
  const double x = finiteNumber(v, key, nullptr, false, {0.0, std::numeric_limits<double>::infinity(), false});
  if (x < 0.0) failAt(v, key, "must not be negative", gotNumber(v, x));
  return x;
}

double ConfigMap::nonNegative(const std::string& key, double fallback) {
  if (!has(key)) return fallback;
  const YAML::Node v = required(key);
  const double x = finiteNumber(v, key, &fallback, false, {0.0, std::numeric_limits<double>::infinity(), false});
  if (x < 0.0) failAt(v, key, "must not be negative", gotNumber(v, x));
  return x;
}

namespace {
std::string rangeText(double lo, double hi) {
  std::ostringstream what;
  what << "must be in [" << lo << ", " << hi << "]";
  return what.str();
}
}  // namespace

double ConfigMap::inRange(const std::string& key, double lo, double hi) {
  const YAML::Node v = required(key);
  const double x = finiteNumber(v, key, nullptr, false, {lo, hi, false});
  if (x < lo || x > hi) failAt(v, key, rangeText(lo, hi), gotNumber(v, x));
  return x;
}

double ConfigMap::inRange(const std::string& key, double lo, double hi, double fallback) {
  if (!has(key)) return fallback;
  const YAML::Node v = required(key);
  const double x = finiteNumber(v, key, &fallback, false, {lo, hi, false});
  if (x < lo || x > hi) failAt(v, key, rangeText(lo, hi), gotNumber(v, x));
  return x;
}

int ConfigMap::integer(const std::string& key, long lo, long hi) {
  const YAML::Node v = required(key);
  const double x = finiteNumber(v, key, nullptr, true, {static_cast<double>(lo), static_cast<double>(hi), false});
  if (x < static_cast<double>(lo) || x > static_cast<double>(hi)) {
    failAt(v, key, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]", gotNumber(v, x));
  }
  return static_cast<int>(x);
}

int ConfigMap::integer(const std::string& key, long lo, long hi, int fallback) {
  return has(key) ? integer(key, lo, hi) : fallback;
}

std::uint64_t ConfigMap::seed(const std::string& key, std::uint64_t fallback) {
  if (!has(key)) return fallback;
  const YAML::Node v = required(key);
  const std::string what = "expected a non-negative integer seed";
  if (v.IsScalar() && !v.Scalar().empty() && v.Scalar()[0] == '-') failAt(v, key, what, describeNode(v));
  unsigned long long x = 0;
  const std::string digits = decimalDigits(v, key, what);
  errno = 0;
  x = std::strtoull(digits.c_str(), nullptr, 10);
  if (errno == ERANGE) failAt(v, key, what + " below 2^64", describeNode(v));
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
  for (std::size_t i = 0; i < v.size(); ++i) out.push_back(finiteNumber(v[i], key + "[" + std::to_string(i) + "]"));
  return out;
}

Eigen::Vector3d ConfigMap::vec3(const std::string& key) {
  const YAML::Node v = required(key);
  if (!v.IsSequence() || v.size() != 3) failAt(v, key, "expected a list of 3 numbers", describeNode(v));
  Eigen::Vector3d out;
  for (int i = 0; i < 3; ++i) out[i] = finiteNumber(v[i], key + "[" + std::to_string(i) + "]");
  return out;
}

Eigen::Vector3d ConfigMap::vec3(const std::string& key, const Eigen::Vector3d& fallback) {
  if (!has(key)) return fallback;
  const YAML::Node v = required(key);
  if (!v.IsSequence() || v.size() != 3) failAt(v, key, "expected a list of 3 numbers", describeNode(v));
  Eigen::Vector3d out;
  for (int i = 0; i < 3; ++i) out[i] = finiteNumber(v[i], key + "[" + std::to_string(i) + "]", &fallback[i]);
  return out;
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
  if (!has(key)) return fallback;
  const Eigen::Vector3d v = vec3(key, fallback);
  if ((v.array() < 0.0).any()) fail(key, "no entry may be negative", vec3Text(v));
  return v;
}

Eigen::Vector3d ConfigMap::vec3Positive(const std::string& key) {
  const Eigen::Vector3d v = vec3(key);
  if (!(v.array() > 0.0).all()) fail(key, "every entry must be positive", vec3Text(v));
  return v;
}

ConfigMap ConfigMap::map(const std::string& key) {
  ConfigMap child(required(key), file_, keyPath(key), origins_, draws_);
  if (const auto it = read_elsewhere_.find(key); it != read_elsewhere_.end()) {
    child.used_.insert(it->second.begin(), it->second.end());
  }
  return child;
}

ConfigMap ConfigMap::mapOrEmpty(const std::string& key) {
  if (has(key)) return map(key);
  YAML::Node empty(YAML::NodeType::Map);
  return ConfigMap(empty, file_, keyPath(key), origins_, draws_);
}

void ConfigMap::readElsewhere(const std::string& child, const std::vector<std::string>& keys) {
  auto& list = read_elsewhere_[child];
  list.insert(list.end(), keys.begin(), keys.end());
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
    out.emplace_back(v[i], file_, keyPath(key) + "[" + std::to_string(i) + "]", origins_, draws_);
  }
  return out;
}

std::vector<std::string> ConfigMap::unreadKeys() const {
  std::vector<std::string> keys;
  for (const auto& kv : node_) {
    if (!used_.count(kv.first.Scalar())) keys.push_back(kv.first.Scalar());
  }
  return keys;
}

YAML::Node ConfigMap::peek(const std::string& key) const {
  const YAML::Node& n = node_;
  return n[key];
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
