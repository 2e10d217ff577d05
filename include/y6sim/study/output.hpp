// Writing result files: whole or not at all, byte-identical for identical content.
//
// `writeFileAtomic` writes to `path.tmp.<pid>` and renames over `path`, so an interrupted run
// never leaves a half-written file. Numbers are formatted by `formatNumber` (number_format.hpp:
// "%.10g", C locale, "nan" for NaN) so outputs do not depend on the locale or the thread count.
#pragma once

#include <string>
#include <vector>

#include "y6sim/model/number_format.hpp"
#include "y6sim/study/time_series.hpp"

namespace y6sim {

void writeFileAtomic(const std::string& path, const std::string& content);

/// The time series as CSV (header line of column names).
std::string timeSeriesCsv(const TimeSeries& series);

/// JSON string literal of `s` (quotes and escapes).
std::string jsonString(const std::string& s);

}  // namespace y6sim
