#include "y6sim/model/vehicle.hpp"

#include <cmath>

namespace y6sim {

RotorGeometry makeGeometry(const VehicleParams& p) {
  const double l = p.arm_length_m;
  const double s = std::sqrt(3.0) / 2.0 * l;
  RotorGeometry g;
  const Eigen::Vector2d arm_a(0.5 * l, -s), arm_b(-l, 0.0), arm_c(0.5 * l, s);
  g.position_B = {arm_a, arm_a, arm_b, arm_b, arm_c, arm_c};
  g.spin << 1, -1, 1, -1, 1, -1;
  g.efficiency << 1, p.lower_efficiency, 1, p.lower_efficiency, 1, p.lower_efficiency;
  return g;
}

RotorArray trimRotorSpeeds(const VehicleParams& p) {
  const double top = std::sqrt(p.mass_kg * p.gravity_m_s2 / (6.0 * p.k_f));
  const double bottom = top / std::sqrt(p.lower_efficiency);
  RotorArray w;
  w << top, bottom, top, bottom, top, bottom;
  return w;
}

double yawBalancedThrustLimit(const VehicleParams& p) {
  return 6.0 * p.lower_efficiency * p.k_f * p.omega_max_rad_s * p.omega_max_rad_s;
}

}  // namespace y6sim
