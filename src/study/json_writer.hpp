// The writer of the JSON files y6sim writes: a value built as nlohmann's ordered_json (the JSON
// library of every JSON y6sim reads, json_file.hpp) and written in the layout of y6sim's files,
// with numbers as those files have always had them, so that a file is byte-identical to what the
// hand-built emitters wrote: a float by formatNumber(x, 17) (round-trip precision; `null` when
// not finite: JSON has no NaN, and the readers take null back as NaN), an integer in decimal, a
// string by jsonString (output.hpp: invalid UTF-8 as U+FFFD, control characters escaped).
// Private to the library (not installed: nlohmann_json is a private dependency).
#pragma once

#include <nlohmann/json.hpp>

#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

namespace y6sim {

using Json = nlohmann::ordered_json;
struct RunRecord;

/// `v` on one line: `{"k": v, "k2": v2}`, `[a, b]`, `{}` and `[]` when empty.
std::string inlineJson(const Json& v);

/// Where a value of a file breaks into lines. A path is a JSON pointer into the value ("" the
/// value itself, "/paper/tables" a member, "*" any one key or index: "/paper/tables/*/columns").
/// Every other value is written inline (inlineJson).
struct JsonLayout {
  /// Containers written one item (or key) per line, indented two spaces deeper than the
  /// container's line, the closing bracket on a line of its own:
  ///   "list": [
  ///     item,
  ///     item
  ///   ]
  /// (`[\n  ]` when empty).
  std::vector<std::string> broken;
  /// The same, but the closing bracket follows the last item (`...item]`; `[]` when empty).
  std::vector<std::string> hugging;
  /// Values written as nlohmann's compact dump (`{"k":v}`: no spaces, shortest round-trip floats).
  std::vector<std::string> compact;
  /// Significant digits of the floats beneath a path (the innermost listed path decides;
  /// 17 beneath none: round-trip precision).
  std::vector<std::pair<std::string, int>> digits;
};

/// `v` laid out by `layout`, without a final line break.
std::string writeJson(const Json& v, const JsonLayout& layout);

/// The object `top` one key per line, indented by two spaces, then a line break:
///   {
///     "key": value,
///     "list": [
///       item,
///       item
///     ]
///   }
/// Values on one line, but for the lists named in `broken_lists`, one item per line indented by
/// four spaces (`[\n  ]` when empty). writeJson with `top` and those lists broken.
std::string writeJsonFile(const Json& top, std::initializer_list<const char*> broken_lists = {});

/// A run's `controller_info` (study/paper.cpp; controllerInfoJson of paper.hpp writes it inline).
Json controllerInfo(const RunRecord& r);

}  // namespace y6sim
