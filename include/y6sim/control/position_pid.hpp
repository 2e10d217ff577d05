// Per-axis position PID gains shared by pid_pos and the PD part of ann_pd (which uses pid_pos's
// k_p, k_d and tilt limit unless its own `pd:` block says otherwise, so that the comparison
// isolates the ANN; docs/controllers.md).
//
// YAML keys (a gains block): kp_xy, kp_z (1/s^2), ki_xy, ki_z (1/s^3), kd_xy, kd_z (1/s),
// integral_limit_xy_m_s2, integral_limit_z_m_s2 (bound of |k_i int e|, m/s^2), tilt_max_deg.
#pragma once

#include <Eigen/Core>
#include <string>

#include "y6sim/control/pid.hpp"

namespace y6sim {

struct PositionPidConfig {
  // Gains per axis (x, y, z)
  Eigen::Vector3d kp = Eigen::Vector3d(2.0, 2.0, 4.0);  ///< k_p (1/s^2)
  Eigen::Vector3d ki = Eigen::Vector3d(0.3, 0.3, 1.0);  ///< k_i (1/s^3)
  Eigen::Vector3d kd = Eigen::Vector3d(2.2, 2.2, 3.0);  ///< k_d (1/s)
  // Limits
  Eigen::Vector3d integral_limit_m_s2 = Eigen::Vector3d(2.0, 2.0, 2.0);  ///< |k_i int e| bound (m/s^2)
  double tilt_max_deg = 50.0;  ///< tilt limit of the mapping (deg)
};

/// The scalar PID of one axis (the integral dropped when `with_integral` is false).
PidGains axisGains(const PositionPidConfig& c, int axis, bool with_integral);

}  // namespace y6sim
