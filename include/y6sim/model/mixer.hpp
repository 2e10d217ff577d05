// Control allocation (mixer) of the Y6: [T, tau_x, tau_y, tau_z] -> six rotor speed commands.
//
// The three arm forces F_A, F_B, F_C (top + bottom) follow uniquely from thrust, roll and pitch
// torque (eq. 1-2); the yaw torque is a top-bottom thrust difference d per arm, shared equally by
// the three arms (the minimum-norm split): tau_z = (K_tau / K_F) * 3 d. Then per arm
// F_top = (F + d) / 2, F_bot = (F - d) / 2 and Omega_i = sqrt(F_i / (eta_i K_F)).
//
// Saturation priority: roll/pitch first, then thrust, then yaw. (1) If the roll/pitch spread
// of the arm forces does not fit in the yaw-balanced arm range [2 K_F Omega_min^2,
// 2 eta K_F Omega_max^2], the roll/pitch torque is scaled down (direction kept); (2) the
// collective is shifted so every arm fits (thrust is what gives); (3) the yaw difference is
// clipped to what every arm can still carry. `maxTorque()` gives, per axis, the largest torque
// about that axis alone at hover thrust with the arms inside those limits: the rate loop's
// normalised output 1.0 maps to it.
#pragma once

#include <Eigen/Core>

#include "y6sim/model/dynamics.hpp"
#include "y6sim/model/vehicle.hpp"

namespace y6sim {

struct MixerOutput {
  RotorArray omega_cmd_rad_s = RotorArray::Zero();  ///< rotor speed commands (rad/s)
  Wrench achieved;                                   ///< wrench the commands produce at steady state
  bool roll_pitch_saturated = false;                 ///< roll/pitch torque had to be scaled down
  bool thrust_saturated = false;                     ///< collective was shifted to fit
  bool yaw_saturated = false;                        ///< yaw torque was clipped
  bool saturated() const { return roll_pitch_saturated || thrust_saturated || yaw_saturated; }
};

class Mixer final {
 public:
  explicit Mixer(const VehicleParams& params);

  /// Allocates a desired wrench to rotor speed commands with the documented priority.
  MixerOutput allocate(const Wrench& desired) const;

  /// Forward map: rotor speeds (rad/s) -> wrench, eq. (1), (2) and (6).
  Wrench forward(const RotorArray& omega_rad_s) const;

  /// Largest torque (N m) about each body axis alone at hover thrust (see file comment).
  const Eigen::Vector3d& maxTorque() const { return max_torque_B_; }

  const VehicleParams& params() const { return params_; }
  const RotorGeometry& geometry() const { return geometry_; }

 private:
  /// Arm-force deltas (N) of arms A, B, C for roll and pitch torque (N m), zero collective.
  Eigen::Vector3d armDeltas(double tau_x, double tau_y) const;
  /// Interval of yaw difference d (N) an arm with total force F (N) can carry.
  void yawInterval(double arm_force, double& lo, double& hi) const;

  VehicleParams params_;
  RotorGeometry geometry_;
  double torque_per_thrust_m_;   ///< K_tau / K_F (m)
  double top_min_N_, top_max_N_;  ///< single top-rotor thrust limits (N)
  double bot_min_N_, bot_max_N_;  ///< single bottom-rotor thrust limits (N)
  double arm_min_N_, arm_max_N_;  ///< yaw-balanced arm force limits (N)
  Eigen::Vector3d max_torque_B_;  ///< see maxTorque() (N m)
};

}  // namespace y6sim
