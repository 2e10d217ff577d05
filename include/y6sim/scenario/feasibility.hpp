// Feasibility of a reference for a vehicle, by differential flatness (`y6sim trajectory check`,
// and the warning of `validate`; docs/trajectories.md, "Feasibility").
//
// Sampled at `rate_hz` over the trajectory: the thrust the reference needs, f = a_ref + g z_W -
// F_drag / m (still air: the body drag -1/2 rho C_d A |v| v and the rotor drag at the hover rotor
// speeds, perpendicular to the thrust axis), gives the collective T = m |f| and the tilt
// acos(f_z / |f|); the body z axis z_B = f / |f| and its rate from the jerk (dz_B/dt = (I - z_B
// z_B^T) j / |f|) give the angular velocity omega = z_B x dz_B/dt + yaw rate z_B, its rate (finite
// difference between samples) the torque tau = I domega/dt + omega x I omega, and the wrench (T,
// tau) the rotor speeds of the minimum-norm allocation of the squared speeds (no clamping, so a
// demand beyond omega_max shows). Velocity jumps (corners) and yaw steps are not flyable
// exactly; they are counted, not judged.
#pragma once

#include <string>
#include <vector>

#include "y6sim/model/vehicle.hpp"
#include "y6sim/scenario/trajectory.hpp"

namespace y6sim {

/// One checked quantity: its peak, when, its limit (NaN: reported only) and whether it is within.
struct FeasibilityItem {
  std::string name;   ///< "speed", "acceleration", "tilt", "thrust", "rotor_speed", ...
  std::string unit;   ///< "m/s", "m/s^2", "deg", "N", "rad/s"
  double peak = 0.0;
  double t_s = 0.0;   ///< time of the peak (s)
  double limit = 0.0;  ///< NaN when the quantity has no limit
  bool ok = true;
};

struct FeasibilityReport {
  std::vector<FeasibilityItem> items;
  std::size_t corners = 0;    ///< velocity jumps of the reference
  std::size_t yaw_steps = 0;  ///< jumps of the yaw reference (faster than kYawStepRate_rad_s)
  bool feasible() const;
  /// The first item over its limit, as "tilt 63.2 deg at t = 4.1 s exceeds 45 deg", or "".
  std::string firstViolation() const;
};

/// A yaw change faster than this between two samples is a step of the reference (an element's
/// constant yaw after another's), not a rate: it is counted and left out of omega (rad/s).
constexpr double kYawStepRate_rad_s = 20.0;

struct FeasibilityLimits {
  double tilt_max_deg = 50.0;  ///< the paper gains' tilt limit (pid_fcu, pid_pos, se3; deg)
  double rate_hz = 200.0;      ///< sampling rate of the check (Hz)
  double max_samples = 2e5;    ///< a longer flight is sampled more sparsely (at most this many samples)
};

FeasibilityReport checkFeasibility(const Trajectory& traj, const VehicleParams& vehicle, const FeasibilityLimits& limits = {});

}  // namespace y6sim
