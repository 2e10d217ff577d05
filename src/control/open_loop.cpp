#include "y6sim/control/open_loop.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "y6sim/config/config.hpp"

namespace y6sim {

RotorCommandSchedule::RotorCommandSchedule(std::vector<double> t_s, std::vector<RotorArray> omega_rad_s)
    : t_(std::move(t_s)), omega_(std::move(omega_rad_s)) {
  if (t_.empty() || t_.size() != omega_.size()) throw ConfigError("rotor command schedule: no rows");
}

RotorCommandSchedule RotorCommandSchedule::fromCsv(const std::string& path) {
  // A regular file of bounded size (a device such as /dev/zero would be one endless line).
  std::istringstream in(readRegularFile(path, std::size_t{64} << 20));
  std::string line;
  std::getline(in, line);
  if (line.empty() || line.find_first_of("0123456789.+-") == 0) {
    // A first row of numbers would be silently dropped as the header.
    throw ConfigError(path + ":1: expected a header line (t,omega_1,...,omega_N), got '" + line.substr(0, 60) + "'");
  }
  const long rotors = std::count(line.begin(), line.end(), ',');
  if (rotors < kMinRotors || rotors > kMaxRotors) {
    throw ConfigError(path + ":1: expected a header line of 1 + N columns (t,omega_1,...,omega_N) with N from " +
                      std::to_string(kMinRotors) + " to " + std::to_string(kMaxRotors) + " rotors, got '" +
                      line.substr(0, 60) + "'");
  }
  const std::size_t columns_wanted = static_cast<std::size_t>(rotors) + 1;
  std::vector<double> t;
  std::vector<RotorArray> w;
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::stringstream ss(line);
    std::string cell;
    std::vector<double> v;
    std::vector<std::size_t> columns;  ///< 1-based column of each cell, for messages
    std::size_t column = 1;
    while (std::getline(ss, cell, ',')) {
      const std::string where = path + ":" + std::to_string(line_no) + ":" + std::to_string(column);
      column += cell.size() + 1;
      // Decimal only: strtod would also read hexadecimal (0x10), inf and nan.
      const std::size_t first = cell.find_first_not_of(" \t");
      const std::size_t last = cell.find_last_not_of(" \t\r");
      const std::string number = first == std::string::npos ? "" : cell.substr(first, last - first + 1);
      char* end = nullptr;
      const double x = std::strtod(number.c_str(), &end);
      if (number.empty() || number.find_first_not_of("0123456789.+-eE") != std::string::npos || *end != '\0' ||
          !std::isfinite(x)) {
        throw ConfigError(where + ": expected a finite decimal number, got '" + cell + "'");
      }
      v.push_back(x);
      columns.push_back(column - cell.size() - 1);
    }
    if (v.size() != columns_wanted) {
      throw ConfigError(path + ":" + std::to_string(line_no) + ": expected " + std::to_string(columns_wanted) +
                        " columns (t, Omega_1.." + std::to_string(rotors) + ", as the header), got " +
                        std::to_string(v.size()));
    }
    if (!t.empty() && v[0] <= t.back()) {
      throw ConfigError(path + ":" + std::to_string(line_no) + ": time must increase, got " + std::to_string(v[0]));
    }
    RotorArray r(rotors);
    for (int i = 0; i < rotors; ++i) {
      if (v[1 + i] < 0.0) {
        throw ConfigError(path + ":" + std::to_string(line_no) + ":" + std::to_string(columns[1 + i]) +
                          ": rotor speed must not be negative, got " + numberText(v[1 + i]));
      }
      r[i] = v[1 + i];
    }
    t.push_back(v[0]);
    w.push_back(r);
  }
  if (t.empty()) throw ConfigError(path + ": no command rows");
  return RotorCommandSchedule(std::move(t), std::move(w));
}

const RotorArray& RotorCommandSchedule::at(double t_s) const {
  const auto it = std::upper_bound(t_.begin(), t_.end(), t_s + 1e-12);
  const std::size_t i = it == t_.begin() ? 0 : static_cast<std::size_t>(it - t_.begin()) - 1;
  return omega_[i];
}

}  // namespace y6sim
