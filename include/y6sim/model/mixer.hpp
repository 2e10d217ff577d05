// Control allocation (mixer) of any rotor table: [T, tau_x, tau_y, tau_z] -> N rotor speed commands.
//
// Built from the table (docs/models.md, "Mixer"): the effectiveness matrix B (model/vehicle.hpp)
// maps rotor thrusts F (N) to [force along z_B, tau_B]; its pseudo-inverse P = B^T (B B^T)^-1
// gives the minimum-norm thrusts of a wrench, F = P w, and Omega_i = sqrt(F_i / (eta_i K_F,i)).
// The same code serves every airframe; for the Y6 it is the arm-force split of the paper's eq.
// (1)-(2) with the yaw torque as an equal upper-lower difference on every arm.
//
// Saturation priority, within each rotor's thrust range [eta K_F Omega_min^2, eta K_F Omega_max^2]:
// roll/pitch first, then thrust, then yaw (yaw is given up first). (1) The roll/pitch part
// P (0, tau_x, tau_y, 0) is scaled down (direction kept) to the largest fraction for which some
// collective fits every rotor; (2) the collective is shifted to the nearest one that fits (thrust
// gives way); (3) the yaw torque is clipped to what every rotor can still carry. `maxTorque()`
// gives, per axis, the largest torque about that axis alone at hover thrust in both directions:
// the rate loop's normalised output 1.0 maps to it.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "y6sim/model/dynamics.hpp"
#include "y6sim/model/vehicle.hpp"

namespace y6sim {

struct MixerOutput {
  RotorArray omega_cmd_rad_s;          ///< rotor speed commands (rad/s)
  Wrench achieved;                     ///< wrench the commands produce at steady state
  bool roll_pitch_saturated = false;   ///< roll/pitch torque had to be scaled down
  bool thrust_saturated = false;       ///< collective was shifted to fit
  bool yaw_saturated = false;          ///< yaw torque was clipped
  bool saturated() const { return roll_pitch_saturated || thrust_saturated || yaw_saturated; }
};

class Mixer final {
 public:
  /// Throws std::invalid_argument when the table cannot control thrust and the three torques
  /// (the loader refuses such a table first, with a located message).
  explicit Mixer(const VehicleParams& params);
  /// The allocation re-solved for rotors of known effectiveness `known` (N values in [0, 1]; a
  /// detected fault, model/rotor_faults.hpp): each rotor's eta scaled by it, and a rotor of
  /// effectiveness 0 left out (its column of B zero, its command omega_min). When the rotors left
  /// cannot control yaw but still control thrust, roll and pitch, yaw is given up: P is the
  /// pseudo-inverse of B's first three rows and every yaw request saturates (`yawGivenUp()`).
  /// Every rotor's thrust range starts at 0 here (omega_min is applied by the final clamp), as
  /// the rotors left may be asked for no thrust at all.
  /// Throws std::invalid_argument when not even thrust, roll and pitch are controllable.
  Mixer(const VehicleParams& params, const RotorArray& known);

  /// Allocates a desired wrench to rotor speed commands with the documented priority.
  MixerOutput allocate(const Wrench& desired) const;
  /// The same into `out` (every field written; the inner loop's per-tick path: no copies).
  void allocate(const Wrench& desired, MixerOutput& out) const;

  /// Forward map: rotor speeds (rad/s) -> wrench, eq. (1), (2) and (6).
  Wrench forward(const RotorArray& omega_rad_s) const;

  /// Largest torque (N m) about each body axis alone at hover thrust (see file comment).
  const Eigen::Vector3d& maxTorque() const { return max_torque_B_; }
  /// Largest collective thrust with zero torques (N): every rotor within its range.
  double thrustLimit() const { return thrust_limit_N_; }

  const VehicleParams& params() const { return params_; }
  const RotorGeometry& geometry() const { return geometry_; }
  const EffectivenessMatrix& effectiveness() const { return B_; }
  const AllocationMatrix& allocation() const { return P_; }
  /// The rotors left cannot produce a yaw torque (see the constructor with `known`).
  bool yawGivenUp() const { return yaw_given_up_; }

 private:
  /// The interval [lo, hi] of s for which every rotor thrust base + s P.col(c) stays within its
  /// range (lo > hi when none does).
  void interval(const double* base, int c, double& lo, double& hi) const;
  /// The same with N rotors known at compile time (0: geometry_.count).
  template <int N>
  void intervalOf(const double* base, int c, double& lo, double& hi) const;
  template <int N>
  void allocateOf(const Wrench& desired, MixerOutput& out) const;
  /// Stage (1) when it saturates: the largest fraction of the roll/pitch thrusts `rp` (N rotor
  /// values) for which some collective fits every rotor.
  double rollPitchFraction(const double* rp) const;

  VehicleParams params_;
  RotorGeometry geometry_;
  EffectivenessMatrix B_;       ///< see vehicle.hpp
  AllocationMatrix P_;          ///< pseudo-inverse of B_
  RotorArray thrust_min_N_;     ///< each rotor's least thrust eta K_F Omega_min^2 (N)
  RotorArray thrust_max_N_;     ///< each rotor's largest thrust eta K_F Omega_max^2 (N)
  AllocationMatrix inv_P_;      ///< 1 / P_ij, 0 where P_ij is negligible (the rotor does not move with column j)
  RotorArray inv_thrust_per_speed2_;  ///< 1 / (eta K_F) of each rotor ((rad/s)^2/N)
  Eigen::Vector3d max_torque_B_;  ///< see maxTorque() (N m)
  double thrust_limit_N_ = 0.0;   ///< see thrustLimit() (N)
  bool yaw_given_up_ = false;     ///< see yawGivenUp()
  bool zero_floor_ = false;       ///< re-solved after a fault: every rotor's thrust range starts at 0
  std::vector<bool> excluded_;    ///< rotors left out of the allocation (known effectiveness 0)

  void finishConstruction();
};

}  // namespace y6sim
