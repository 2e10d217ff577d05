#include "y6sim/scenario/csv_table.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "y6sim/config/config.hpp"

namespace y6sim {
namespace {

std::string trim(const std::string& s) {
  const std::size_t a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t\r") - a + 1);
}

std::string quoted(const std::string& s) { return "'" + (s.size() > 60 ? s.substr(0, 60) + "..." : s) + "'"; }

}  // namespace

int CsvTable::column(const std::string& name) const {
  const auto it = std::find(header.begin(), header.end(), name);
  return it == header.end() ? -1 : static_cast<int>(it - header.begin());
}

std::string CsvTable::where(std::size_t row) const { return path + ":" + std::to_string(lines.at(row)); }

CsvTable readCsvTable(const std::string& path, std::size_t max_rows, const std::string& what) {
  CsvTable t;
  t.path = path;
  // A regular file of bounded size (a device such as /dev/zero would be one endless line).
  std::istringstream in(readRegularFile(path, kMaxCsvBytes));
  std::string line;
  std::getline(in, line);
  std::stringstream hs(line);
  for (std::string cell; std::getline(hs, cell, ',');) t.header.push_back(trim(cell));
  if (!line.empty() && line.back() == ',') t.header.emplace_back();
  if (t.header.empty() || line.find_first_of("0123456789.+-") == line.find_first_not_of(" \t")) {
    // A first row of numbers would be silently dropped as the header.
    throw ConfigError(path + ":1: expected a header line (" + what + "), got " + quoted(line));
  }
  for (std::size_t i = 0; i < t.header.size(); ++i) {
    if (t.header[i].empty()) throw ConfigError(path + ":1: column " + std::to_string(i + 1) + " has no name, got " + quoted(line));
    if (std::find(t.header.begin(), t.header.begin() + static_cast<long>(i), t.header[i]) != t.header.begin() + static_cast<long>(i)) {
      throw ConfigError(path + ":1: column '" + t.header[i] + "' appears twice, got " + quoted(line));
    }
  }
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    if (t.rows.size() >= max_rows) {
      throw ConfigError(path + ":" + std::to_string(line_no) + ": at most " + std::to_string(max_rows) + " rows, got more");
    }
    std::vector<double> v;
    std::size_t column = 1;
    std::string cell;
    bool more = true;
    while (more) {
      const std::size_t comma = line.find(',', column - 1);
      cell = line.substr(column - 1, comma == std::string::npos ? std::string::npos : comma - column + 1);
      more = comma != std::string::npos;
      const std::string number = trim(cell);
      char* end = nullptr;
      const double x = std::strtod(number.c_str(), &end);
      // Decimal only: strtod would also read hexadecimal (0x10), inf and nan.
      if (number.empty() || number.find_first_not_of("0123456789.+-eE") != std::string::npos || *end != '\0' ||
          !std::isfinite(x)) {
        throw ConfigError(path + ":" + std::to_string(line_no) + ":" + std::to_string(column) +
                          ": expected a finite decimal number, got " + quoted(cell));
      }
      v.push_back(x);
      column += cell.size() + 1;
    }
    if (v.size() != t.header.size()) {
      throw ConfigError(path + ":" + std::to_string(line_no) + ": expected " + std::to_string(t.header.size()) +
                        " columns (" + what + "), got " + std::to_string(v.size()));
    }
    t.rows.push_back(std::move(v));
    t.lines.push_back(line_no);
  }
  if (t.rows.empty()) throw ConfigError(path + ":" + std::to_string(line_no) + ": no data rows after the header (" + what + ")");
  return t;
}

void checkCsvColumns(const CsvTable& t, const std::vector<std::string>& allowed, const std::vector<std::string>& required,
                     const std::string& what) {
  for (const std::string& h : t.header) {
    if (std::find(allowed.begin(), allowed.end(), h) == allowed.end()) {
      throw ConfigError(t.path + ":1: unknown column '" + h + "' (expected " + what + ")");
    }
  }
  for (const std::string& r : required) {
    if (t.column(r) < 0) throw ConfigError(t.path + ":1: missing column '" + r + "' (expected " + what + ")");
  }
}

}  // namespace y6sim
