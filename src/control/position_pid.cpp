#include "y6sim/control/position_pid.hpp"

#include "y6sim/control/loaders.hpp"

namespace y6sim {
Eigen::Vector3d loadXyzGain(ConfigMap& m, const std::string& xy_key, const std::string& z_key,
                            const Eigen::Vector3d& fallback, bool positive) {
  const double xy = positive ? m.positive(xy_key, fallback.x()) : m.nonNegative(xy_key, fallback.x());
  const double z = positive ? m.positive(z_key, fallback.z()) : m.nonNegative(z_key, fallback.z());
  return Eigen::Vector3d(xy, xy, z);
}

PositionPidConfig loadPositionPid(ConfigMap& m, const PositionPidConfig& base) {
  PositionPidConfig c = base;
  c.kp = loadXyzGain(m, "kp_xy", "kp_z", base.kp);
  c.ki = loadXyzGain(m, "ki_xy", "ki_z", base.ki);
  c.kd = loadXyzGain(m, "kd_xy", "kd_z", base.kd);
  c.integral_limit_m_s2 = loadXyzGain(m, "integral_limit_xy_m_s2", "integral_limit_z_m_s2", base.integral_limit_m_s2, true);
  c.tilt_max_deg = m.inRange("tilt_max_deg", 1.0, 89.0, base.tilt_max_deg);
  m.finish();
  return c;
}

PidGains axisGains(const PositionPidConfig& c, int axis, bool with_integral) {
  PidGains g;
  g.kp = c.kp[axis];
  g.ki = with_integral ? c.ki[axis] : 0.0;
  g.kd = c.kd[axis];
  g.integral_limit = c.integral_limit_m_s2[axis];
  return g;
}

}  // namespace y6sim
