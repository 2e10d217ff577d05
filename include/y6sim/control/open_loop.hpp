// Open-loop rotor commands played from a CSV file, for validating the truth model against flight
// logs or another simulator.
//
// File format: a header line of 1 + N columns, then rows `t, Omega_1, ..., Omega_N` (s, rad/s;
// N the vehicle's rotor count, checked when a run starts) with strictly
// increasing t starting at or before 0. The command at time t is the row with the largest
// t_row <= t (zero-order hold, as the inner loop's commands are held).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "y6sim/control/registry.hpp"
#include "y6sim/model/vehicle.hpp"

namespace y6sim {

class RotorCommandSchedule final {
 public:
  /// Reads the CSV; errors name the file, the line and what is wrong (ConfigError).
  static RotorCommandSchedule fromCsv(const std::string& path);
  RotorCommandSchedule(std::vector<double> t_s, std::vector<RotorArray> omega_rad_s);

  /// Held command at t (s); before the first row, the first row.
  const RotorArray& at(double t_s) const;
  double endTime_s() const { return t_.back(); }
  /// Rotors per row (N).
  int rotorCount() const { return static_cast<int>(omega_.front().size()); }

 private:
  std::vector<double> t_;
  std::vector<RotorArray> omega_;
};

/// The open_loop controller playing `schedule` (rotor_speeds level, every inner tick).
ControllerDefinition openLoopDefinition(std::shared_ptr<const RotorCommandSchedule> schedule);

}  // namespace y6sim
