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
#include <utility>
#include <vector>

#include "y6sim/control/inner_loop.hpp"
#include "y6sim/control/registry.hpp"
#include "y6sim/model/dynamics.hpp"
#include "y6sim/scenario/faults.hpp"
#include "y6sim/sensing/estimator.hpp"
#include "y6sim/sensing/gps.hpp"
#include "y6sim/model/integrator.hpp"
#include "y6sim/scenario/trajectory.hpp"
#include "y6sim/model/vehicle.hpp"
#include "y6sim/environment/wind.hpp"
#include "y6sim/scenario/simulation_setup.hpp"
#include "y6sim/study/metrics.hpp"
#include "y6sim/study/time_series.hpp"

namespace y6sim {

/// kControllerError: an external controller failed (Controller::failure: an error code, a
/// non-finite output, a dead, hung or garbled process). kFailed: the run threw (a program error,
/// not a flight outcome); batches record both and go on.
enum class RunStatus { kCompleted, kCrashed, kDiverged, kSolverError, kControllerError, kFailed };
const char* toString(RunStatus s);
/// Every status, in the enum's order: the one list that tables count and run-file readers
/// (merge, check, --resume) accept, so that each status a run is written with reads back.
const std::vector<RunStatus>& allRunStatuses();
/// The status named `text` (toString's inverse), or nullptr.
const RunStatus* parseRunStatus(const std::string& text);

struct RunResult {
  RunStatus status = RunStatus::kCompleted;
  std::string message;           ///< why the run ended early (empty when completed)
  double end_time_s = 0.0;
  IntegratorStats integrator_stats;
  TimeSeries series;             ///< at rates.log_hz
  std::vector<SegmentMetrics> metrics;  ///< online metrics when setup.metrics is given
  std::vector<FaultOutcome> faults;     ///< one per setup.faults, in order (docs/faults.md)
  /// Truth samples at every inner tick (only with setup.record_truth): t, p, p_ref, v, tilt.
  std::vector<double> t_s;
  std::vector<Eigen::Vector3d> p_W, p_ref_W, v_W;
  std::vector<double> tilt_deg;  ///< angle between z_B and z_W (deg)
  double max_tilt_deg = 0.0;
  /// The controller's internal signals (Controller::internalNames, e.g. ann_pd's alpha_x) at the
  /// end of the run, after its last update; empty for a controller without internals, after a
  /// controller error, or when reading them at the end failed (the status is left as it was).
  std::vector<std::pair<std::string, double>> final_internals;
  long controller_updates = 0;      ///< number of controller updates
  double controller_wall_ns = 0.0;  ///< summed wall time of the controller updates (not deterministic)
};

/// Flies the setup to its end: `while (next()) update(); return finish();` of SteppedSimulation.
RunResult runSimulation(const SimulationSetup& setup);

class ClosedLoop;  // src/study/simulation.cpp

/// The closed loop of runSimulation, flown one controller update at a time (the Python step
/// API, docs/python.md): `next()` runs the ticks up to the next controller update and stops
/// there with its input; the caller answers with `update()` (the setup's controller computes
/// the output, as runSimulation does) or `apply(out)` (an output from elsewhere: its level is the
/// setup's controller.level, and the setup's controller still gives the mapping limits and
/// receives `mapped`), then calls `next()` again. `next()` returns false once the run has ended
/// (`status()` says how); `finish()` then gives the result. `setup` must outlive the object.
class SteppedSimulation {
 public:
  explicit SteppedSimulation(const SimulationSetup& setup);
  ~SteppedSimulation();
  SteppedSimulation(SteppedSimulation&&) noexcept;
  SteppedSimulation& operator=(SteppedSimulation&&) noexcept;

  bool next();
  void update();
  void apply(const ControllerOutput& out);
  RunResult finish();  ///< once, after the run has ended (the result is moved out)

  const ControllerInput& input() const;  ///< the pending update's input
  double dt() const;                     ///< its interval since the previous update (s)
  bool ended() const;
  RunStatus status() const;              ///< kCompleted until the run ends otherwise
  const std::string& message() const;
  double time() const;                   ///< the current tick's time (s)
  const StateVector& truth() const;      ///< the truth state at that tick
  const EstimatedState& estimate() const;
  const ReferenceSample& reference() const;
  const ControllerContext& context() const;  ///< what the controller was built with

 private:
  std::unique_ptr<ClosedLoop> loop_;
};

}  // namespace y6sim
