// The closed-loop run: truth model, wind, GPS, estimator, a controller and the stages of the
// shared cascade below its level, scheduled on an integer tick clock.
//
// Inner ticks at `inner_hz` (250 Hz) are the base clock: tick k is at t_k = k / inner_hz. Each
// tick runs the named steps of `ClosedLoop` (src/study/simulation.cpp), in the style of PX4's
// PositionControl::update():
//   sense      the GPS records the truth and may deliver a fix; the estimator predicts with the
//              accelerometer and applies the fix;
//   check end  the truth goes into the online metrics (and, with record_truth, into the per-tick
//              vectors); the run ends when the altitude is below 0
//              (`crashed`), the state is not finite or the tilt exceeds 90 deg (`diverged`);
//   controller a `position`-rate controller runs at the first tick k with
//              k * position_hz >= j * inner_hz (its j-th update, integer arithmetic, so 30 Hz on
//              250 Hz ticks alternates 36/32/32 ms); an `inner`-rate one at every tick. It reads
//              the estimate and the reference; an acceleration-level output goes through the
//              shared mapping at once and the result is handed back (Controller::mapped);
//   inner      the stages below the controller's level turn the held setpoint into rotor commands;
//   log        a row of the time series every inner_hz / log_hz ticks;
//   integrate  the physics to t_{k+1} with the rotor commands held (zero-order hold) and the
//              wind ramping linearly from its value at t_k to its sample at t_{k+1}
//              (TruthPropagator: rotor lag in closed form, the integrator continued across
//              ticks; `solver_error` when it fails).
// The trajectory's end gives `completed`. Each status is a result, never an exception out of
// `runSimulation` for a flight that goes wrong. Rates must be whole numbers of Hz, and log_hz
// must divide inner_hz (scenario validation checks both; std::invalid_argument here otherwise).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "y6sim/control/inner_loop.hpp"
#include "y6sim/control/registry.hpp"
#include "y6sim/model/dynamics.hpp"
#include "y6sim/sensing/estimator.hpp"
#include "y6sim/sensing/gps.hpp"
#include "y6sim/model/integrator.hpp"
#include "y6sim/scenario/trajectory.hpp"
#include "y6sim/model/vehicle.hpp"
#include "y6sim/environment/wind.hpp"
#include "y6sim/study/metrics.hpp"

namespace y6sim {

struct SimulationRates {
  double inner_hz = 250.0;     ///< attitude + rate loop, ZOH of rotor commands (Hz)
  double position_hz = 30.0;   ///< position controller (Hz)
  double log_hz = 50.0;        ///< time-series samples (Hz); 0: no time series
};

/// What the online metrics measure (metrics.hpp): the truth from `start_s` on.
struct MetricsSetup {
  std::vector<MetricSegment> segments;          ///< named time segments of the reference
  std::vector<Eigen::Vector3d> path_polyline;   ///< the whole reference path (m); empty: no contour
  double sample_rate_hz = 50.0;                 ///< metric grid rate (Hz)
  double start_s = 0.0;                         ///< ticks from this time on are measured (s)
};

struct SimulationSetup {
  VehicleParams vehicle;
  InnerLoopParams inner_loop;
  ControllerDefinition controller;          ///< what flies (ControllerSet::get, or built in code)
  WindParams wind;
  GpsParams gps = gpsPreset("ideal");
  EstimatorParams estimator;
  IntegratorOptions integrator;
  SimulationRates rates;
  std::uint64_t seed = 1;                   ///< scenario seed; each noise model derives its own stream
  std::shared_ptr<const Trajectory> trajectory;
  double duration_s = -1.0;                 ///< < 0: the trajectory's duration
  /// Metrics computed online at every tick (constant memory); absent: RunResult::metrics is empty.
  std::optional<MetricsSetup> metrics;
  /// Keep the truth of every tick in RunResult (t_s, p_W, ...): memory grows with the flight.
  bool record_truth = false;
};

enum class RunStatus { kCompleted, kCrashed, kDiverged, kSolverError };
const char* toString(RunStatus s);

/// Time series: column names and rows of equal length.
struct TimeSeries {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  int column(const std::string& name) const;  ///< index, or -1
};

struct RunResult {
  RunStatus status = RunStatus::kCompleted;
  std::string message;           ///< why the run ended early (empty when completed)
  double end_time_s = 0.0;
  IntegratorStats integrator_stats;
  TimeSeries series;             ///< at rates.log_hz
  std::vector<SegmentMetrics> metrics;  ///< online metrics when setup.metrics is given
  /// Truth samples at every inner tick (only with setup.record_truth): t, p, p_ref, v, tilt.
  std::vector<double> t_s;
  std::vector<Eigen::Vector3d> p_W, p_ref_W, v_W;
  std::vector<double> tilt_deg;  ///< angle between z_B and z_W (deg)
  double max_tilt_deg = 0.0;
  long controller_updates = 0;      ///< number of controller updates
  double controller_wall_ns = 0.0;  ///< summed wall time of the controller updates (not deterministic)
};

RunResult runSimulation(const SimulationSetup& setup);

}  // namespace y6sim
