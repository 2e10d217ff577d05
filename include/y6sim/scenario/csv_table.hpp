// A numeric CSV table with a header line, read strictly, for the trajectory kinds that read files
// (waypoints, samples, polynomial).
//
// The file must be a regular file of at most kMaxCsvBytes; its first line is a header of column
// names (unique, non-empty); every other non-blank line holds one finite decimal number per
// column (no hexadecimal, inf or nan), at most `max_rows` of them. Every problem is a ConfigError
// `file:line: what, got X` (with `:column` for a bad cell), so a hostile file (a folder, a device,
// 10^6 rows, NaN, a missing column) is refused before anything is flown.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace y6sim {

constexpr std::size_t kMaxCsvBytes = std::size_t{16} << 20;  ///< 16 MiB

struct CsvTable {
  std::string path;
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;  ///< one value per column
  std::vector<int> lines;                 ///< the 1-based file line of each row

  /// Index of the column named `name`, or -1.
  int column(const std::string& name) const;
  /// "path:line" of row i (for messages).
  std::string where(std::size_t row) const;
};

/// Reads `path`; `what` describes the expected header in messages ("t,x,y,z[,yaw]...").
CsvTable readCsvTable(const std::string& path, std::size_t max_rows, const std::string& what);

/// Refuses a header with a column not in `allowed` or without one of `required` (at path:1).
void checkCsvColumns(const CsvTable& t, const std::vector<std::string>& allowed, const std::vector<std::string>& required,
                     const std::string& what);

}  // namespace y6sim
