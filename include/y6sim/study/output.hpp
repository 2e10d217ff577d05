// Writing result files: whole or not at all, byte-identical for identical content.
//
// `writeFileAtomic` writes to `path.tmp.<pid>` (created with O_EXCL | O_NOFOLLOW: a file or a
// symlink planted there is never written through; the next name `.tmp.<pid>.1`... is tried) and
// renames over `path`, so an interrupted run never leaves a half-written file. Numbers are formatted by `formatNumber` (number_format.hpp:
// "%.10g" in tables and CSVs, 17 significant digits in run JSONs and drawn values, C locale,
// "nan" for NaN) so outputs do not depend on the locale or the thread count.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "y6sim/model/number_format.hpp"
#include "y6sim/study/time_series.hpp"

namespace y6sim {

/// Writes `content` to `path` whole or not at all. On failure the temporary file is removed and
/// the std::runtime_error says why ("cannot write PATH: No space left on device").
void writeFileAtomic(const std::string& path, const std::string& content);

/// Makes the folder `path` (and its parents) unless it is one already; std::runtime_error
/// "cannot create folder PATH: why" otherwise. A batch makes its run folders before flying, so
/// that a folder that cannot be made costs no flight.
void makeFolder(const std::string& path);

/// `out/c1/c2/...`, refusing an empty `out` and any component that is not a plain file-name
/// component (fileNameComponentProblem), so that no output leaves `out`.
std::string outputPath(const std::string& out, const std::vector<std::string>& components);

/// `DIR/.y6sim.lock`, holding "PID HOST", for the lifetime of a writer into DIR: a second
/// concurrent writer is refused (std::runtime_error naming the holder). A lock left by a process
/// of this host that no longer exists, or an empty one more than 10 s old, is stale and replaced
/// (under an flock of the stale file, so that two writers cannot both replace it). Removed by the
/// destructor.
class OutputLock {
 public:
  explicit OutputLock(const std::string& dir);
  ~OutputLock();
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;
  /// Removes the lock now (before std::_Exit, which runs no destructor).
  void release();

 private:
  std::string path_;
};

/// The time series as CSV (header line of column names).
std::string timeSeriesCsv(const TimeSeries& series);

/// What readTimeSeriesCsv reads at most (a 60 s flight at 100 Hz is about 4 MB).
constexpr std::uintmax_t kTimeSeriesCsvMaxBytes = std::uintmax_t{1} << 30;
/// A time-series CSV as timeSeriesCsv writes it, read back (`y6sim export`): a header of
/// non-empty, unique column names, then rows of as many numbers ("nan", "inf" and "-inf"
/// included). std::runtime_error `path:line:column: what, got X` for anything else.
TimeSeries readTimeSeriesCsv(const std::string& path);

/// JSON string literal of `s` (quotes and escapes).
std::string jsonString(const std::string& s);

}  // namespace y6sim
