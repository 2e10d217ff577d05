// The setup of one closed-loop run: the vehicle, the gains, the environment, the sensors, the
// reference, the rates and the integrator, as plain data.
//
// A scenario file (scenario.hpp) is read into a `SimulationSetup`, and `runSimulation`
// (study/simulation.hpp) flies one. It lives in the scenario layer so that the scenario reader
// does not depend on the closed loop above it (docs/architecture.md).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "y6sim/config/drawn_value.hpp"
#include "y6sim/control/inner_loop.hpp"
#include "y6sim/control/registry.hpp"
#include "y6sim/environment/wind.hpp"
#include "y6sim/model/integrator.hpp"
#include "y6sim/model/rotor_faults.hpp"
#include "y6sim/model/vehicle.hpp"
#include "y6sim/scenario/faults.hpp"
#include "y6sim/scenario/trajectory.hpp"
#include "y6sim/sensing/estimator.hpp"
#include "y6sim/sensing/gps.hpp"

namespace y6sim {

/// Rates of the closed loop; position_hz and log_hz are at most inner_hz.
struct SimulationRates {
  double inner_hz = 250.0;     ///< attitude + rate loop, ZOH of rotor commands (Hz)
  double position_hz = 30.0;   ///< position controller (Hz)
  double log_hz = 50.0;        ///< time-series samples (Hz); 0: no time series
};

/// What the online metrics measure (study/metrics.hpp): the truth from `start_s` on.
struct MetricsSetup {
  std::vector<TrajectorySegment> segments;      ///< named time segments (normally the trajectory's)
  std::vector<Eigen::Vector3d> path_polyline;   ///< the whole reference path (m); empty: no contour
  double sample_rate_hz = 50.0;                 ///< metric grid rate (Hz)
  double start_s = 0.0;                         ///< ticks from this time on are measured (s)
};

/// Everything one run needs but the start: it starts in trim hover at the trajectory's first point.
struct SimulationSetup {
  VehicleParams vehicle;                    ///< the truth
  /// The vehicle the flight controller is built for (the controllers' ControllerContext and the
  /// mixer), when it differs from the truth: the nominal vehicle of a scenario whose vehicle
  /// parameters are drawn (README, "Random parameters"). Absent: the truth.
  std::optional<VehicleParams> nominal_vehicle;
  InnerLoopParams inner_loop;
  ControllerDefinition controller;          ///< what flies (ControllerSet::get, or built in code)
  WindParams wind;
  GpsParams gps = gpsPreset("ideal");
  EstimatorParams estimator;
  IntegratorOptions integrator;
  SimulationRates rates;
  std::uint64_t seed = 1;                   ///< scenario seed; each noise model derives its own stream
  std::string scenario_name;                ///< the scenario's name (external controllers' `init`)
  std::vector<DrawnValue> parameters;       ///< the scenario's random parameters as drawn for this run
  std::shared_ptr<const Trajectory> trajectory;
  double duration_s = -1.0;                 ///< < 0: the trajectory's duration
  /// Metrics computed online at every tick (constant memory); absent: RunResult::metrics is empty.
  std::optional<MetricsSetup> metrics;
  /// Rotor faults (the GPS, IMU and wind faults are in gps, estimator and wind).
  std::vector<RotorFault> rotor_faults;
  /// Every fault of the scenario, in list order, for the per-fault metrics (RunResult::faults).
  std::vector<FaultSpec> faults;
  /// Keep the truth of every tick in RunResult (t_s, p_W, ...): memory grows with the flight.
  bool record_truth = false;
};

}  // namespace y6sim
