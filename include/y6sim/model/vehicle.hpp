// Vehicle parameters of the coaxial hexacopter (Y6) and its rotor geometry.
//
// `VehicleParams` is a plain struct of physical constants (SI units, stated per field). The
// geometry (docs/models.md, "State and geometry"), in the body frame B (FLU): arm A (rotors 1
// top, 2 bottom) at (+l/2, -sqrt(3)/2 l), arm B (rotors 3, 4) at (-l, 0), arm C (rotors 5, 6) at
// (+l/2, +sqrt(3)/2 l). Top rotors (1, 3, 5) spin clockwise seen from above (reaction torque
// +K_tau Omega^2 about z_B); bottom rotors (2, 4, 6) give -K_tau Omega^2; bottom rotors produce
// thrust and torque scaled by the lower-rotor efficiency eta. The `vehicle:` YAML block is read
// by loadVehicle (scenario/loaders.hpp).
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>

namespace y6sim {

constexpr int kNumRotors = 6;
using RotorArray = Eigen::Matrix<double, kNumRotors, 1>;

struct VehicleParams {
  // Rigid body
  double mass_kg = 0.0;                           ///< total mass (kg)
  Eigen::Vector3d inertia_kg_m2 = Eigen::Vector3d::Zero();  ///< principal inertia diag(Ixx, Iyy, Izz) (kg m^2)
  double arm_length_m = 0.0;                      ///< rotor-axis distance from the centre, l (m)
  double gravity_m_s2 = 9.80665;                  ///< gravitational acceleration g (m/s^2)
  // Rotors
  double k_f = 0.0;                               ///< thrust coefficient K_F (N/(rad/s)^2)
  double k_tau = 0.0;                             ///< reaction-torque coefficient K_tau (N m/(rad/s)^2)
  double lower_efficiency = 1.0;                  ///< eta of bottom rotors (thrust and torque), in (0, 1]
  // Motors
  double tau_up_s = 0.0;                          ///< first-order lag time constant spinning up (s)
  double tau_down_s = 0.0;                        ///< first-order lag time constant spinning down (s)
  double omega_min_rad_s = 0.0;                   ///< lowest rotor speed (rad/s), >= 0
  double omega_max_rad_s = 0.0;                   ///< highest rotor speed (rad/s)
  // Drag (against the air-relative velocity v_rel = v_W - wind_W)
  double rotor_drag = 0.0;                        ///< lambda: N per (m/s) per (rad/s) of summed rotor speed
  double body_cd_area_m2 = 0.0;                   ///< C_d A of the quadratic body drag (m^2)
  double air_density_kg_m3 = 1.225;               ///< rho (kg/m^3)
};

/// Derived, constant rotor layout: positions, spin signs and efficiencies, index 0..5 = rotor 1..6.
struct RotorGeometry {
  std::array<Eigen::Vector2d, kNumRotors> position_B;  ///< (x, y) of each rotor in B (m)
  RotorArray spin;        ///< +1 for top (clockwise from above), -1 for bottom rotors
  RotorArray efficiency;  ///< 1 for top rotors, eta for bottom rotors
};

RotorGeometry makeGeometry(const VehicleParams& p);

/// Rotor speeds (rad/s) at level hover without wind: equal thrust m g / 6 per rotor, so the
/// reaction torques balance; bottom speeds are the top speed / sqrt(eta).
RotorArray trimRotorSpeeds(const VehicleParams& p);

/// The yaw-balanced collective thrust limit 6 eta K_F Omega_max^2 (N).
double yawBalancedThrustLimit(const VehicleParams& p);

}  // namespace y6sim
