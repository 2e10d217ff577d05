// The truth model advanced over zero-order-hold intervals (docs/models.md, "Integration").
//
// `TruthPropagator` owns the (13 + N)-state truth x (layout of dynamics.hpp) and advances it from one
// inner-loop tick to the next with the rotor commands held and the wind linear in time over the
// interval (`WindRamp`, continuous across ticks when each ramp starts where the last one ended).
// The N rotor speeds follow the motor lag in closed form (`RotorLag`, exact), so the
// integrator only carries the 13-state rigid body p, v, q, omega. Its right-hand side is then
// continuous in t at every tick: the command enters through the rotor speeds, which are
// continuous, and only their time derivative jumps. That lets the integrator continue across
// ticks (CVODE keeps its step size, order and history; no re-initialisation) instead of
// restarting at order 1 at every tick. Inputs: commands (rad/s), wind (m/s, world frame W),
// times (s). Output: the truth state at the end of each interval. Integrator failures propagate
// as `IntegratorError`.
#pragma once

#include <Eigen/Core>
#include <memory>

#include "y6sim/model/dynamics.hpp"
#include "y6sim/model/integrator.hpp"
#include "y6sim/model/vehicle.hpp"

namespace y6sim {

/// A wind velocity linear in time over [t_start_s, t_end_s] (m/s, in W).
struct WindRamp {
  double t_start_s = 0.0;
  double t_end_s = 0.0;
  Eigen::Vector3d start_W = Eigen::Vector3d::Zero();  ///< wind at t_start_s (m/s)
  Eigen::Vector3d end_W = Eigen::Vector3d::Zero();    ///< wind at t_end_s (m/s)
  /// The wind at t (m/s); the start value when the interval is empty.
  Eigen::Vector3d at(double t_s) const;
  /// A constant wind over the interval.
  static WindRamp constant(double t_start_s, double t_end_s, const Eigen::Vector3d& wind_W);
};

class TruthPropagator final {
 public:
  /// Starts at (t0_s, x0). The integrator integrates the 13 rigid-body states with `options`.
  TruthPropagator(const VehicleParams& p, const IntegratorOptions& options, double t0_s, const StateVector& x0);

  /// Advances from time() to `wind.t_end_s` (> time()) with `omega_cmd_rad_s` held; `wind` must
  /// start at time(). Throws IntegratorError when the integrator fails (the state then stays at
  /// the start of the interval) and std::invalid_argument for a ramp that does not start at time().
  void advance(const RotorArray& omega_cmd_rad_s, const WindRamp& wind);

  /// Replaces the vehicle from now on (a rotor fault: model/rotor_faults.hpp), with the same rotor
  /// count. The right-hand side then jumps, so the integrator restarts here (`resets` counts it).
  void setVehicle(const VehicleParams& p);
  const VehicleParams& vehicle() const { return params_; }
  const RotorGeometry& geometry() const { return geometry_; }

  const StateVector& state() const { return x_; }
  double time() const { return t_s_; }
  /// Integrator work so far; `resets` is 1 (the start) plus one per setVehicle: the integration is
  /// not restarted otherwise.
  IntegratorStats stats() const { return integrator_->stats(); }

 private:
  VehicleParams params_;
  RotorGeometry geometry_;
  StateVector x_;
  double t_s_ = 0.0;
  // The current interval, read by the right-hand side.
  RotorLag lag_;
  WindRamp wind_;
  std::unique_ptr<Integrator> integrator_;
};

}  // namespace y6sim
