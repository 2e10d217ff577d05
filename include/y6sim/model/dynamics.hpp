// Truth model of a multirotor: the (13 + N)-state Newton-Euler right-hand side as a pure function.
//
// State x (13 + N): p_W (3, m), v_W (3, m/s), q_WB (4, Hamilton, w first), omega_B (3, rad/s),
// rotor speeds Omega_1..N (N, rad/s; the Y6 has N = 6). Inputs: commanded rotor speeds (rad/s,
// held between inner-loop ticks) and the wind velocity wind_W (m/s). The model (docs/models.md,
// "Equations"):
//   m dv_W/dt = R_WB F_B - m g z_W + F_drag_W                (paper eq. 4-5, written in W)
//   I domega_B/dt = tau_B - omega_B x I omega_B               (Euler's equation)
//   dq/dt = 0.5 q * (0, omega_B)
//   dOmega_i/dt = (clamp(Omega_cmd_i) - Omega_i) / tau_up|down  (first-order motor lag)
// with F_i = eta_i K_F,i Omega_i^2 along the rotor axis a_i and a reaction torque
// s_i eta_i K_tau,i Omega_i^2 along a_i (eq. 6), summed into F_B = sum F_i a_i (T z_B for
// upright rotors) and tau_B = sum r_i x F_i a_i + reaction (eq. 1-2 for the Y6), rotor drag -lambda (sum Omega_i) v_rel_perp and body drag
// -0.5 rho C_d A |v_rel| v_rel, v_rel = v_W - wind_W. Rotor gyroscopic and inflow effects are
// not modelled (docs/models.md).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <limits>

#include "y6sim/model/vehicle.hpp"

namespace y6sim {

/// Offsets of the state components in the flat (13 + N)-vector.
namespace sx {
constexpr int kP = 0;       ///< p_W (m)
constexpr int kV = 3;       ///< v_W (m/s)
constexpr int kQ = 6;       ///< q_WB (w, x, y, z)
constexpr int kOmega = 10;  ///< omega_B (rad/s)
constexpr int kRotor = 13;  ///< Omega_1..N (rad/s)
constexpr int kRigidSize = 13;  ///< the rigid-body prefix p, v, q, omega (the rotors follow it)
constexpr int kMaxSize = kRigidSize + kMaxRotors;
/// Size of the state of a vehicle with `rotors` rotors.
constexpr int size(int rotors) { return kRigidSize + rotors; }
}  // namespace sx

/// The state; its size is 13 + N (fixed capacity, no heap).
using StateVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, sx::kMaxSize, 1>;

/// Gain k (1/s) of the quaternion norm-restoring term -k (|q|^2 - 1) q in dq/dt. The unit
/// sphere then attracts at rate 2k; 10/s keeps the norm within ~1e-10 of 1 at tight tolerances
/// while staying far from stiff at the integrator's millisecond steps.
constexpr double kQuaternionNormGain = 10.0;

/// Collective thrust along z_B (N), body torque (N m) and the rotors' force across z_B (N, zero
/// unless rotors are tilted: the allocation does not control it).
struct Wrench {
  double thrust_N = 0.0;
  Eigen::Vector3d torque_B = Eigen::Vector3d::Zero();
  Eigen::Vector2d force_xy_B = Eigen::Vector2d::Zero();
};

/// Eq. (1)-(2) for per-rotor thrusts F_i (N): F_B = sum F_i a_i, tau_B = sum r_i x F_i a_i +
/// s_i (K_tau,i / K_F,i) F_i a_i. Upright rotors (a_i = z_B): T = sum F_i, tau_x = sum y_i F_i,
/// tau_y = -sum x_i F_i, tau_z = sum s_i (K_tau,i / K_F,i) F_i.
Wrench wrenchFromRotorForces(const VehicleParams& p, const RotorGeometry& g, const RotorArray& force_N);

/// Per-rotor thrusts F_i = eta_i K_F Omega_i^2 (N).
RotorArray rotorForces(const VehicleParams& p, const RotorGeometry& g, const RotorArray& omega_rad_s);

/// dx/dt of the truth model. `x` and `xdot` point to 13 + N doubles. The quaternion need not be
/// exactly unit: the rotation is taken from q / |q|.
void stateDerivative(const VehicleParams& p, const RotorGeometry& g, const double* x,
                     const RotorArray& omega_cmd_rad_s, const Eigen::Vector3d& wind_W, double* xdot);

/// d/dt of the rigid-body prefix (the first sx::kRigidSize entries) of the state, for given rotor
/// speeds `omega_rad_s`: the rotor forces enter through the speeds only, so this is the truth
/// model without the motor lag. `x` and `xdot` point to 13 doubles; q need not be exactly unit.
void rigidBodyDerivative(const VehicleParams& p, const RotorGeometry& g, const double* x,
                         const RotorArray& omega_rad_s, const Eigen::Vector3d& wind_W, double* xdot);
/// The same with the N rotor speeds at `omega_rad_s` (the integrator's hot path: no copies).
void rigidBodyDerivative(const VehicleParams& p, const RotorGeometry& g, const double* x, const double* omega_rad_s,
                         const Eigen::Vector3d& wind_W, double* xdot);

/// The motor lag over one zero-order-hold interval in closed form. With the command held, each
/// rotor relaxes exponentially toward its clamped command, Omega_i(t0 + s) = target_i +
/// (Omega_i(t0) - target_i) exp(-s / tau_i), and the sign of target_i - Omega_i never changes
/// inside the interval, so tau_i (tau_up when spinning up, else tau_down) is fixed at its start:
/// this is the exact solution of the lag equation in `stateDerivative`.
class RotorLag final {
 public:
  /// Starts the interval with speeds `omega0_rad_s` and the held command `omega_cmd_rad_s`.
  RotorLag(const RotorGeometry& g, const RotorArray& omega0_rad_s, const RotorArray& omega_cmd_rad_s);
  /// Starts a new interval in place, as the constructor does; both point to g.count doubles
  /// (the propagator's per-tick path: no temporaries).
  void restart(const RotorGeometry& g, const double* omega0_rad_s, const double* omega_cmd_rad_s);
  /// Rotor speeds a time `elapsed_s` >= 0 after the start of the interval (rad/s).
  RotorArray speedsAfter(double elapsed_s) const;
  /// The same into `out` (N doubles).
  void speedsAfter(double elapsed_s, double* out) const;

 private:
  // Plain arrays of fixed capacity, the first count_ used: restarting and reading them at every
  // tick costs no size bookkeeping or copies of dynamic-size vectors.
  int count_ = 0;                            ///< number of rotors N
  double target_rad_s_[kMaxRotors] = {};     ///< clamped command (rad/s)
  double offset_rad_s_[kMaxRotors] = {};     ///< Omega_i(t0) - target_i (rad/s)
  double spinning_up_[kMaxRotors] = {};      ///< 1 where the rotor spins up (tau_up), 0 where it slows (tau_down)
  double inv_tau_[kMaxRotors] = {};          ///< 1 / the time constant of each rotor over the interval (1/s)
  bool uniform_ = true;              ///< one tau_up and one tau_down for all: two exponentials per call
  double inv_tau_up_ = 0.0;          ///< uniform: 1 / tau_up (1/s)
  double inv_tau_down_ = 0.0;        ///< uniform: 1 / tau_down (1/s)
  // Uniform: the two decays of the last elapsed time asked for. RK4 asks for the same time twice
  // per step (its two midpoint stages) and once more as the next step's start, and the decays
  // are pure functions of it: reusing them gives the same bits with half the exponentials.
  mutable double cached_elapsed_s_ = std::numeric_limits<double>::quiet_NaN();  ///< NaN: none yet
  mutable double cached_decay_up_ = 1.0;
  mutable double cached_decay_down_ = 1.0;
};

/// Aerodynamic drag force in W (N) for air-relative velocity v_rel_W, body axis z_B (unit, in W)
/// and summed rotor speed (rad/s).
Eigen::Vector3d dragForce(const VehicleParams& p, const Eigen::Vector3d& v_rel_W, const Eigen::Vector3d& z_B_W,
                          double rotor_speed_sum_rad_s);

/// Steady still-air level flight at a constant tilt (docs/models.md, "vehicle-info"): the speed
/// where the horizontal thrust T sin(tilt) meets the drag along the flight (dragForce's model),
/// with T holding the weight against the vertical part of the rotor drag and the summed rotor
/// speed scaled from trim as sqrt(T / (m g)) (thrust ~ Omega^2). The speed cap that drag sets at
/// that tilt. Zero speed for a tilt outside (0, pi/2); +infinity when no drag acts.
struct LevelFlight {
  double speed_m_s = 0.0;
  double thrust_N = 0.0;
  double rotor_speed_sum_rad_s = 0.0;
};
LevelFlight levelFlight(const VehicleParams& p, double tilt_rad);
double levelFlightSpeed(const VehicleParams& p, double tilt_rad);  ///< levelFlight(p, tilt).speed_m_s

/// A hover state at position p_W: level, at rest, rotors at trim speed, heading yaw (rad).
StateVector hoverState(const VehicleParams& p, const Eigen::Vector3d& p_W, double yaw_rad = 0.0);

/// Views into a flat state.
inline Eigen::Quaterniond quaternionOf(const StateVector& x) {
  return Eigen::Quaterniond(x[sx::kQ], x[sx::kQ + 1], x[sx::kQ + 2], x[sx::kQ + 3]);
}
inline void setQuaternion(StateVector& x, const Eigen::Quaterniond& q) {
  x[sx::kQ] = q.w();
  x[sx::kQ + 1] = q.x();
  x[sx::kQ + 2] = q.y();
  x[sx::kQ + 3] = q.z();
}
/// Rescales q_WB to unit norm (called by the simulation loop at every tick).
void normalizeQuaternion(StateVector& x);

}  // namespace y6sim
