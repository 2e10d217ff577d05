// Vehicle parameters of a multirotor: the rigid body, drag, and its rotor table.
//
// `VehicleParams` is a plain struct of physical constants (SI units, stated per field). The
// airframe is a table of rotors (`Rotor`), each with its position and thrust axis in the body
// frame B (FLU), spin direction, thrust and reaction-torque coefficients, an efficiency and its
// motor; an airframe preset (model/airframe.hpp: y6, quad_x, ...) expands to such a table. The
// conventions (docs/models.md, "Rotor table"): rotor i makes thrust F_i = eta_i K_F,i Omega_i^2
// along its axis a_i and a reaction torque s_i eta_i K_tau,i Omega_i^2 along a_i, where s_i = +1
// for a rotor spinning clockwise seen from above (from +a_i) and -1 counter-clockwise. The
// `vehicle:` YAML block is read by loadVehicle (scenario/loaders.hpp). `RotorGeometry` is the
// same table flattened into arrays for the right-hand side and the mixer.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace y6sim {

/// Most rotors a table may have (the fixed capacity of `RotorArray`: no heap in the loop).
constexpr int kMaxRotors = 16;
/// Fewest rotors a table may have.
constexpr int kMinRotors = 4;
/// One value per rotor (rotor i at index i - 1); its size is the vehicle's rotor count.
using RotorArray = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxRotors, 1>;

/// One rotor of the table (docs/models.md, "Rotor table").
struct Rotor {
  Eigen::Vector3d position_B_m = Eigen::Vector3d::Zero();  ///< rotor hub in B (FLU) (m)
  Eigen::Vector3d axis_B = Eigen::Vector3d::UnitZ();       ///< thrust direction in B (unit)
  double spin = 1.0;             ///< +1 clockwise seen from above (+axis), -1 counter-clockwise
  double k_f = 0.0;              ///< thrust coefficient K_F (N/(rad/s)^2)
  double k_tau = 0.0;            ///< reaction-torque coefficient K_tau (N m/(rad/s)^2)
  double efficiency = 1.0;       ///< eta, scales thrust and torque alike, in (0, 1]
  double tau_up_s = 0.0;         ///< motor lag time constant spinning up (s)
  double tau_down_s = 0.0;       ///< motor lag time constant spinning down (s)
  double omega_min_rad_s = 0.0;  ///< lowest rotor speed (rad/s), >= 0
  double omega_max_rad_s = 0.0;  ///< highest rotor speed (rad/s)
  bool coaxial_lower = false;    ///< the lower rotor of a preset's coaxial pair (its eta is the preset's lower_efficiency)
};

struct VehicleParams {
  // Rigid body
  double mass_kg = 0.0;                           ///< total mass (kg)
  Eigen::Vector3d inertia_kg_m2 = Eigen::Vector3d::Zero();  ///< principal inertia diag(Ixx, Iyy, Izz) (kg m^2)
  double gravity_m_s2 = 9.80665;                  ///< gravitational acceleration g (m/s^2)
  // Airframe
  std::string airframe = "table";                 ///< the preset the table was expanded from, or "table"
  std::vector<Rotor> rotors;                      ///< the rotor table, rotor 1 first
  // Drag (against the air-relative velocity v_rel = v_W - wind_W)
  double rotor_drag = 0.0;                        ///< lambda: N per (m/s) per (rad/s) of summed rotor speed
  double body_cd_area_m2 = 0.0;                   ///< C_d A of the quadratic body drag (m^2)
  double air_density_kg_m3 = 1.225;               ///< rho (kg/m^3)

  int rotorCount() const { return static_cast<int>(rotors.size()); }
};

/// The rotor table flattened into arrays (index 0 = rotor 1), derived once per vehicle.
struct RotorGeometry {
  int count = 0;                                    ///< number of rotors N
  Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxRotors> position_B;  ///< hub positions in B (m)
  Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxRotors> axis_B;      ///< thrust axes in B (unit)
  RotorArray spin;                 ///< +1 clockwise seen from above, -1 counter-clockwise
  RotorArray efficiency;           ///< eta of each rotor
  RotorArray k_f;                  ///< K_F of each rotor (N/(rad/s)^2)
  RotorArray torque_per_thrust_m;  ///< K_tau / K_F of each rotor (m)
  RotorArray thrust_per_speed2;    ///< K_F eta of each rotor: F_i = thrust_per_speed2_i Omega_i^2 (N/(rad/s)^2)
  RotorArray yaw_per_thrust_m;     ///< s_i K_tau / K_F of each rotor: upright tau_z per newton (m)
  RotorArray omega_min_rad_s, omega_max_rad_s;  ///< speed limits (rad/s)
  RotorArray tau_up_s, tau_down_s;              ///< motor lag time constants (s)
  RotorArray inv_tau_up, inv_tau_down;          ///< their inverses (1/s)
  bool upright = true;        ///< every axis is +z_B exactly (the fast path of eq. 1-2; a hub's z then does not matter)
  bool uniform_motors = true; ///< every rotor has the same tau_up and tau_down (two exponentials per lag)
};

RotorGeometry makeGeometry(const VehicleParams& p);

/// Effectiveness matrix B in thrust units: column i is what one newton of rotor i's thrust
/// (F_i) gives [force along z_B (N), tau_x, tau_y, tau_z (N m)]: a_z,i and r_i x a_i +
/// s_i (K_tau,i / K_F,i) a_i. Eta scales thrust and torque alike, so it is not in B.
using EffectivenessMatrix = Eigen::Matrix<double, 4, Eigen::Dynamic, 0, 4, kMaxRotors>;
/// Its pseudo-inverse B^T (B B^T)^-1 (N x 4): the minimum-norm rotor thrusts of a wrench.
using AllocationMatrix = Eigen::Matrix<double, Eigen::Dynamic, 4, 0, kMaxRotors, 4>;
EffectivenessMatrix effectivenessMatrix(const RotorGeometry& g);
AllocationMatrix allocationMatrix(const EffectivenessMatrix& B);
/// Empty when B has rank 4 (thrust and the three torques controllable); otherwise what the
/// airframe cannot control, e.g. "yaw torque (tau_z)" or "a combination of roll and yaw torque".
std::string uncontrollableAxes(const EffectivenessMatrix& B);

/// Rotor speeds (rad/s) at level hover without wind: the minimum-norm allocation of the weight
/// (thrust m g, zero torques), Omega_i = sqrt(F_i / (eta_i K_F,i)).
RotorArray trimRotorSpeeds(const VehicleParams& p);

}  // namespace y6sim
