#include "y6sim/control/controller.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace y6sim {

AttitudeThrustSetpoint accelerationToAttitude(const Eigen::Vector3d& a_des_W, double yaw_sp_rad,
                                              const ControllerContext& ctx, const AttitudeMappingLimits& limits) {
  AttitudeThrustSetpoint sp;
  sp.a_des_W = a_des_W;
  const Eigen::Vector3d z_W = Eigen::Vector3d::UnitZ();
  // Thrust direction as PX4 generates it: standard gravity assumed in the vertical, so the
  // tilt depends on the horizontal demand only (docs/controllers.md, "The shared mapping").
  Eigen::Vector3d z_B = Eigen::Vector3d(a_des_W.x(), a_des_W.y(), ctx.gravity_m_s2).normalized();
  // Tilt limit: rotate z_B toward z_W in its vertical plane until the angle fits.
  const double tilt = std::acos(std::clamp(z_B.dot(z_W), -1.0, 1.0));
  if (tilt > limits.tilt_max_rad) {
    const Eigen::Vector2d horiz = z_B.head<2>().normalized();
    z_B << horiz * std::sin(limits.tilt_max_rad), std::cos(limits.tilt_max_rad);
    sp.tilt_limited = true;
  }
  // Collective: hold the vertical demand with the (possibly limited) direction.
  const double wanted = ctx.mass_kg * (ctx.gravity_m_s2 + a_des_W.z()) / z_B.dot(z_W);
  if (wanted > ctx.thrust_max_N) {
    // Vertical priority, as PX4: keep the vertical thrust (up to the limit) and give the
    // horizontal part what is left, so a saturated turn loses speed, not altitude.
    const double t_z = std::min(ctx.mass_kg * (ctx.gravity_m_s2 + a_des_W.z()), ctx.thrust_max_N);
    const double t_xy_max = std::sqrt(std::max(0.0, ctx.thrust_max_N * ctx.thrust_max_N - t_z * t_z));
    const double t_xy = std::min(t_z * z_B.head<2>().norm() / z_B.z(), t_xy_max);
    const Eigen::Vector2d horiz = z_B.head<2>().norm() > 0.0 ? z_B.head<2>().normalized() : Eigen::Vector2d::Zero();
    const Eigen::Vector3d thrust_W(t_xy * horiz.x(), t_xy * horiz.y(), t_z);
    sp.thrust_N = thrust_W.norm();
    z_B = thrust_W / sp.thrust_N;
    sp.thrust_limited = true;
  } else {
    sp.thrust_N = std::max(wanted, ctx.thrust_min_N);
    sp.thrust_limited = sp.thrust_N != wanted;
  }
  sp.a_produced_W = sp.thrust_N / ctx.mass_kg * z_B - ctx.gravity_m_s2 * z_W;

  sp.q_sp_WB = attitudeFromBodyZ(z_B, yaw_sp_rad);
  return sp;
}

Eigen::Quaterniond attitudeFromBodyZ(const Eigen::Vector3d& z_B, double yaw_rad) {
  // x_C is the heading direction in the horizontal plane, y_B = z_B x x_C normalised,
  // x_B = y_B x z_B (PX4's bodyzToAttitude).
  const Eigen::Vector3d x_C(std::cos(yaw_rad), std::sin(yaw_rad), 0.0);
  Eigen::Vector3d y_B = z_B.cross(x_C);
  if (y_B.norm() < 1e-6) y_B = Eigen::Vector3d::UnitY();  // z_B horizontal along the heading: unreachable with tilt < 90 deg
  y_B.normalize();
  const Eigen::Vector3d x_B = y_B.cross(z_B);
  Eigen::Matrix3d R;
  R.col(0) = x_B;
  R.col(1) = y_B;
  R.col(2) = z_B;
  return Eigen::Quaterniond(R).normalized();
}

namespace {
constexpr std::pair<ControlLevel, const char*> kLevels[] = {{ControlLevel::kAcceleration, "acceleration"},
                                                            {ControlLevel::kAttitudeThrust, "attitude_thrust"},
                                                            {ControlLevel::kRatesThrust, "rates_thrust"},
                                                            {ControlLevel::kThrustTorques, "thrust_torques"},
                                                            {ControlLevel::kRotorSpeeds, "rotor_speeds"}};
constexpr std::pair<ControlRate, const char*> kRates[] = {{ControlRate::kPosition, "position"},
                                                          {ControlRate::kInner, "inner"}};
}  // namespace

const char* toString(ControlLevel level) {
  for (const auto& [l, name] : kLevels) {
    if (l == level) return name;
  }
  return "?";
}

const char* toString(ControlRate rate) {
  for (const auto& [r, name] : kRates) {
    if (r == rate) return name;
  }
  return "?";
}

std::optional<ControlLevel> parseControlLevel(const std::string& text) {
  for (const auto& [l, name] : kLevels) {
    if (text == name) return l;
  }
  return std::nullopt;
}

std::optional<ControlRate> parseControlRate(const std::string& text) {
  for (const auto& [r, name] : kRates) {
    if (text == name) return r;
  }
  return std::nullopt;
}

}  // namespace y6sim
