// The canonical text of a YAML tree and a hash of it, for the config hash of a run (README,
// "Running a study on a cluster").
//
// The canonical text is one line of JSON-like text: maps with their keys sorted, sequences in
// order, every scalar as a quoted string of its YAML text, so two trees give the same text
// exactly when they hold the same keys and values, whatever their key order, comments, flow or
// block style and the files they were merged from.
#pragma once

#include <cstdint>
#include <string>
#include <yaml-cpp/yaml.h>

namespace y6sim {

/// The canonical text of `node` (see above); a null node is `null`.
std::string canonicalText(const YAML::Node& node);

/// 64-bit FNV-1a of `text`, as 16 lower-case hex digits (an identity check, not a security hash).
std::string fnv1aHex(const std::string& text);

}  // namespace y6sim
