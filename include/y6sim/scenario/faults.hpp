// The scenario's `faults:` list as flown and reported (docs/faults.md).
//
// Each entry of `faults:` has an onset `t_s`, an optional `duration_s` (absent: to the end of the
// flight) and one target: `rotor: i` (1-based), `sensor: gps | imu` or `wind: gust`. The loader
// (scenario/loaders.hpp) turns the rotor faults into model/rotor_faults.hpp's RotorFault, the GPS
// and IMU faults into the sensors' own fault lists (sensing/gps.hpp, sensing/estimator.hpp) and a
// gust into one more 1-cosine gust of the wind (environment/wind.hpp), and keeps one `FaultSpec`
// per entry for the metrics: the fault's window and how recovery from it is measured.
#pragma once

#include <limits>
#include <string>

namespace y6sim {

struct FaultSpec {
  std::string name;         ///< "fault_1", "fault_2", ... in list order: its metrics segment's name
  std::string target;       ///< "rotor 3", "gps", "imu", "wind"
  std::string mode;         ///< "loss", "stuck", "off", "delayed", "noise", "jump", "bias", "gust"
  std::string description;  ///< one line with its values as flown (drawn values included)
  double start_s = 0.0;     ///< onset (s)
  double end_s = std::numeric_limits<double>::infinity();  ///< end (s); infinity: to the end of the flight
  /// Recovery: the time from onset until |p - p_ref| stays within band_m for hold_s (docs/faults.md).
  double recovery_band_m = 0.5;
  double recovery_hold_s = 2.0;
};

/// What one fault gave in one run (study/simulation.hpp fills it).
struct FaultOutcome {
  std::string name;          ///< FaultSpec::name
  bool survived = false;     ///< the run completed: no crash, no divergence, flown to the end
  double recovery_s = std::numeric_limits<double>::quiet_NaN();  ///< NaN: never recovered
};

}  // namespace y6sim
