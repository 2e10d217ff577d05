// A run's time series: named columns and rows of samples, one row per logged instant.
//
// The closed loop (simulation.hpp) fills it at `rates.log_hz`; output.hpp writes it as CSV and the
// plotting scripts read that CSV by column name. Values are in the units the column names carry
// (`_deg`, `_rad_s`, ...; SI otherwise).
#pragma once

#include <string>
#include <vector>

namespace y6sim {

/// Time series: column names and rows of equal length.
struct TimeSeries {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  int column(const std::string& name) const;  ///< index, or -1
};

}  // namespace y6sim
