#include "y6sim/control/position_pid.hpp"

#include "y6sim/config/config.hpp"

namespace y6sim {
namespace {

Eigen::Vector3d nonNegativeAxes(ConfigMap& m, const std::string& xy_key, const std::string& z_key,
                                const Eigen::Vector3d& fallback) {
  const double xy = m.nonNegative(xy_key, fallback.x());
  const double z = m.nonNegative(z_key, fallback.z());
  return Eigen::Vector3d(xy, xy, z);
}

}  // namespace

PositionPidConfig loadPositionPid(ConfigMap& m, const PositionPidConfig& base) {
  PositionPidConfig c = base;
  c.kp = nonNegativeAxes(m, "kp_xy", "kp_z", base.kp);
  c.ki = nonNegativeAxes(m, "ki_xy", "ki_z", base.ki);
  c.kd = nonNegativeAxes(m, "kd_xy", "kd_z", base.kd);
  const Eigen::Vector3d lim(m.positive("integral_limit_xy_m_s2", base.integral_limit_m_s2.x()),
                            m.positive("integral_limit_xy_m_s2", base.integral_limit_m_s2.y()),
                            m.positive("integral_limit_z_m_s2", base.integral_limit_m_s2.z()));
  c.integral_limit_m_s2 = lim;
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
