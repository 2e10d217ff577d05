#include "study/json_writer.hpp"

#include <cmath>
#include <algorithm>
#include <cstdint>
#include <string_view>
#include <stdexcept>

#include "y6sim/model/number_format.hpp"
#include "y6sim/study/output.hpp"

namespace y6sim {

namespace {

void writeInline(const Json& v, int digits, std::string& out) {
  switch (v.type()) {
    case Json::value_t::null:
    case Json::value_t::discarded:
      out += "null";
      return;
    case Json::value_t::boolean:
      out += v.get<bool>() ? "true" : "false";
      return;
    case Json::value_t::number_integer:
      out += std::to_string(v.get<std::int64_t>());
      return;
    case Json::value_t::number_unsigned:
      out += std::to_string(v.get<std::uint64_t>());
      return;
    case Json::value_t::number_float: {
      const double x = v.get<double>();
      out += std::isfinite(x) ? formatNumber(x, digits) : std::string("null");
      return;
    }
    case Json::value_t::string:
      out += jsonString(v.get_ref<const std::string&>());
      return;
    case Json::value_t::array: {
      out += '[';
      bool first = true;
      for (const Json& item : v) {
        if (!first) out += ", ";
        first = false;
        writeInline(item, digits, out);
      }
      out += ']';
      return;
    }
    case Json::value_t::object: {
      out += '{';
      bool first = true;
      for (const auto& [key, item] : v.items()) {
        if (!first) out += ", ";
        first = false;
        out += jsonString(key);
        out += ": ";
        writeInline(item, digits, out);
      }
      out += '}';
      return;
    }
    case Json::value_t::binary:
      break;
  }
  throw std::logic_error("inlineJson: a binary value has no JSON text");
}

/// How the pointer `pattern` ("/a/*/b") stands to the path `at` (its segments).
enum class Match { kNone, kNames, kBeneath };  // kBeneath: it names a path strictly beneath `at`
Match match(const std::string& pattern, const std::vector<std::string>& at) {
  std::size_t pos = 0;
  for (const std::string& segment : at) {
    if (pos >= pattern.size() || pattern[pos] != '/') return Match::kNone;
    const std::size_t end = std::min(pattern.find('/', pos + 1), pattern.size());
    const std::string_view want(pattern.data() + pos + 1, end - pos - 1);
    if (want != "*" && want != segment) return Match::kNone;
    pos = end;
  }
  return pos == pattern.size() ? Match::kNames : Match::kBeneath;
}

bool listed(const std::vector<std::string>& patterns, const std::vector<std::string>& at) {
  for (const std::string& p : patterns) {
    if (match(p, at) == Match::kNames) return true;
  }
  return false;
}

struct LayoutWriter {
  const JsonLayout& layout;
  std::string out;
  std::vector<std::string> at;  // the path of the value being written

  /// `v` at path `at`; `level`: the containers broken above it (its items' indent is 2 more).
  void write(const Json& v, int level, int digits) {
    for (const auto& [path, d] : layout.digits) {
      if (match(path, at) == Match::kNames) digits = d;
    }
    if (listed(layout.compact, at)) {
      out += v.dump();
      return;
    }
    const bool container = v.is_object() || v.is_array();
    const bool broken = container && listed(layout.broken, at);
    const bool hugging = container && !broken && listed(layout.hugging, at);
    if (!container || (!broken && !hugging && !below())) {
      writeInline(v, digits, out);
      return;
    }
    const bool object = v.is_object();
    out += object ? '{' : '[';
    const std::string indent(static_cast<std::size_t>(2 * (level + 1)), ' ');
    const char* separator = broken || hugging ? "," : ", ";
    std::size_t index = 0;
    for (const auto& [key, item] : v.items()) {
      if (index) out += separator;
      if (broken || hugging) out += "\n" + indent;
      if (object) out += jsonString(key) + ": ";
      at.push_back(object ? key : std::to_string(index));
      write(item, broken || hugging ? level + 1 : level, digits);
      at.pop_back();
      ++index;
    }
    if (broken) out += "\n" + std::string(static_cast<std::size_t>(2 * level), ' ');
    out += object ? '}' : ']';
  }

  /// Whether a path beneath `at` is laid out otherwise than inline (then the value is written
  /// item by item on its line, so that the item can break).
  bool below() const {
    for (const auto* list : {&layout.broken, &layout.hugging, &layout.compact}) {
      for (const std::string& p : *list) {
        if (match(p, at) == Match::kBeneath) return true;
      }
    }
    for (const auto& [p, d] : layout.digits) {
      if (match(p, at) == Match::kBeneath) return true;
    }
    return false;
  }
};

}  // namespace

std::string inlineJson(const Json& v) {
  std::string out;
  writeInline(v, 17, out);
  return out;
}

std::string writeJson(const Json& v, const JsonLayout& layout) {
  LayoutWriter w{layout, {}, {}};
  w.write(v, 0, 17);
  return std::move(w.out);
}

std::string writeJsonFile(const Json& top, std::initializer_list<const char*> broken_lists) {
  if (!top.is_object()) throw std::logic_error("writeJsonFile: the top level must be an object");
  JsonLayout layout;
  layout.broken.push_back("");
  for (const char* name : broken_lists) layout.broken.push_back(std::string("/") + name);
  return writeJson(top, layout) + "\n";
}

}  // namespace y6sim
