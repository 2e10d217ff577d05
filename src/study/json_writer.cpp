#include "study/json_writer.hpp"

#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "y6sim/model/number_format.hpp"
#include "y6sim/study/output.hpp"

namespace y6sim {

namespace {

void writeInline(const Json& v, std::string& out) {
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
      out += std::isfinite(x) ? formatNumber(x, 17) : std::string("null");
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
        writeInline(item, out);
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
        writeInline(item, out);
      }
      out += '}';
      return;
    }
    case Json::value_t::binary:
      break;
  }
  throw std::logic_error("inlineJson: a binary value has no JSON text");
}

}  // namespace

std::string inlineJson(const Json& v) {
  std::string out;
  writeInline(v, out);
  return out;
}

std::string writeJsonFile(const Json& top, std::initializer_list<const char*> broken_lists) {
  if (!top.is_object()) throw std::logic_error("writeJsonFile: the top level must be an object");
  std::string out = "{\n";
  bool first = true;
  for (const auto& [key, value] : top.items()) {
    if (!first) out += ",\n";
    first = false;
    out += "  " + jsonString(key) + ": ";
    bool broken = false;
    for (const char* name : broken_lists) broken = broken || key == name;
    if (broken && value.is_array()) {
      out += "[\n";
      for (std::size_t i = 0; i < value.size(); ++i) {
        out += "    ";
        writeInline(value[i], out);
        out += i + 1 < value.size() ? ",\n" : "\n";
      }
      out += "  ]";
    } else {
      writeInline(value, out);
    }
  }
  out += "\n}\n";
  return out;
}

}  // namespace y6sim
