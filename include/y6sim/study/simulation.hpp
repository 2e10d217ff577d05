// The closed-loop run: truth model, wind, GPS, estimator, a position controller and the shared
// inner loop, scheduled at fixed rates.
//
// Schedule (all rates from the setup): inner ticks at `inner_hz` (250 Hz) are the base clock.
// At each tick t_k = k / inner_hz: the GPS records the truth and may deliver a fix, the
// estimator predicts with the accelerometer and applies the fix; the position controller runs
// when t_k reaches its next time (j / position_hz, 30 Hz) and reads the estimate and the
// reference; the inner loop turns its setpoint into rotor commands; the wind is sampled; the
// physics is integrated to t_{k+1} with commands and wind held (zero-order hold), the integrator
// re-initialised at every tick since its input jumps. A run ends at the trajectory's end
// (`completed`), when the altitude goes below 0 (`crashed`), when the state is not finite or
// the tilt exceeds 90 deg (`diverged`), or when the integrator fails (`solver_error`): each is a
// result, never an exception out of `runSimulation` for a flight that goes wrong.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "y6sim/control/position_controllers.hpp"
#include "y6sim/model/dynamics.hpp"
#include "y6sim/sensing/estimator.hpp"
#include "y6sim/sensing/gps.hpp"
#include "y6sim/model/integrator.hpp"
#include "y6sim/control/open_loop.hpp"
#include "y6sim/scenario/trajectory.hpp"
#include "y6sim/model/vehicle.hpp"
#include "y6sim/environment/wind.hpp"
#include "y6sim/scenario/simulation_setup.hpp"
#include "y6sim/study/time_series.hpp"

namespace y6sim {

enum class RunStatus { kCompleted, kCrashed, kDiverged, kSolverError };
const char* toString(RunStatus s);

struct RunResult {
  RunStatus status = RunStatus::kCompleted;
  std::string message;           ///< why the run ended early (empty when completed)
  double end_time_s = 0.0;
  IntegratorStats integrator_stats;
  TimeSeries series;             ///< at rates.log_hz
  /// Truth samples at every inner tick for the metrics: t, p, p_ref, v, tilt.
  std::vector<double> t_s;
  std::vector<Eigen::Vector3d> p_W, p_ref_W, v_W;
  std::vector<double> tilt_deg;  ///< angle between z_B and z_W (deg)
  double max_tilt_deg = 0.0;
  long position_updates = 0;
  double controller_wall_ns = 0.0;  ///< summed wall time of the position-controller updates (not deterministic)
};

RunResult runSimulation(const SimulationSetup& setup);

}  // namespace y6sim
