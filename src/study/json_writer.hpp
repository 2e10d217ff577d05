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

namespace y6sim {

using Json = nlohmann::ordered_json;
struct RunRecord;

/// `v` on one line: `{"k": v, "k2": v2}`, `[a, b]`, `{}` and `[]` when empty.
std::string inlineJson(const Json& v);

/// The object `top` one key per line, indented by two spaces, then a line break:
///   {
///     "key": value,
///     "list": [
///       item,
///       item
///     ]
///   }
/// Values on one line, but for the lists named in `broken_lists`, one item per line indented by
/// four spaces (`[\n  ]` when empty).
std::string writeJsonFile(const Json& top, std::initializer_list<const char*> broken_lists = {});

/// A run's `controller_info` (study/paper.cpp; controllerInfoJson of paper.hpp writes it inline).
Json controllerInfo(const RunRecord& r);

}  // namespace y6sim
