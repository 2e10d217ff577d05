#include "y6sim/config/canonical.hpp"

#include <algorithm>
#include <cstdio>
#include <utility>
#include <vector>

namespace y6sim {

namespace {

void quoted(const std::string& s, std::string& out) {
  out += '"';
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
      out += buf;
    } else {
      out += c;
    }
  }
  out += '"';
}

void emit(const YAML::Node& node, std::string& out) {
  switch (node.Type()) {
    case YAML::NodeType::Map: {
      // Sorted through indices: assigning a YAML::Node (as std::sort would) overwrites the node
      // it refers to, i.e. the tree itself.
      std::vector<std::string> keys;
      std::vector<YAML::Node> values;
      for (const auto& kv : node) {
        keys.push_back(kv.first.Scalar());
        values.push_back(kv.second);
      }
      std::vector<std::size_t> order(keys.size());
      for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
      std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return keys[a] < keys[b]; });
      out += '{';
      for (std::size_t i = 0; i < order.size(); ++i) {
        if (i) out += ',';
        quoted(keys[order[i]], out);
        out += ':';
        emit(values[order[i]], out);
      }
      out += '}';
      return;
    }
    case YAML::NodeType::Sequence: {
      out += '[';
      for (std::size_t i = 0; i < node.size(); ++i) {
        if (i) out += ',';
        emit(node[i], out);
      }
      out += ']';
      return;
    }
    case YAML::NodeType::Scalar:
      quoted(node.Scalar(), out);
      return;
    default:
      out += "null";
  }
}

}  // namespace

std::string canonicalText(const YAML::Node& node) {
  std::string out;
  emit(node, out);
  return out;
}

std::string fnv1aHex(const std::string& text) {
  std::uint64_t h = 14695981039346656037ull;
  for (const char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

}  // namespace y6sim
