// The position-controller interface and the one shared acceleration-to-attitude mapping.
//
// Every position controller (pid_fcu, pid_pos, ann_pd) runs at the position rate (30 Hz by
// default), reads the estimated state and the reference, and produces a desired world
// acceleration a_des (m/s^2). `accelerationToAttitude` turns a_des into the attitude and
// collective thrust setpoint of the shared inner loop, as PX4 does (in ENU here): thrust
// direction z_B,des = normalize(a_x, a_y, g) with its tilt from vertical limited, collective
// thrust T = m (g + a_z) / (z_B,des . z_W); above the thrust limit the vertical part is kept
// (up to the limit) and the horizontal part gets what is left (PX4's vertical priority);
// below the minimum it is raised to it; heading from the yaw setpoint. It also reports the acceleration that setpoint really produces, which pid_fcu's
// anti-windup needs. Error convention: e = p_ref - p, de/dt = v_ref - v.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace y6sim {

/// What a position controller reads each step.
struct PositionControllerInput {
  double t_s = 0.0;                                    ///< time (s)
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();       ///< estimated position (m)
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();       ///< estimated velocity (m/s)
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();  ///< estimated attitude
  Eigen::Vector3d p_ref_W = Eigen::Vector3d::Zero();   ///< reference position (m)
  Eigen::Vector3d v_ref_W = Eigen::Vector3d::Zero();   ///< reference velocity (m/s)
  Eigen::Vector3d a_ref_W = Eigen::Vector3d::Zero();   ///< reference acceleration (m/s^2)
  double yaw_ref_rad = 0.0;                            ///< reference heading (rad)
};

/// Nominal vehicle figures a controller may use (what an autopilot would be configured with).
struct ControllerContext {
  double mass_kg = 0.0;        ///< nominal mass (kg)
  double gravity_m_s2 = 0.0;   ///< g (m/s^2)
  double thrust_min_N = 0.0;   ///< lowest collective thrust commanded (N)
  double thrust_max_N = 0.0;   ///< highest collective thrust commanded (N): the yaw-balanced limit
};

/// Limits of the acceleration-to-attitude mapping.
struct AttitudeMappingLimits {
  double tilt_max_rad = 0.0;  ///< largest angle between z_B,des and z_W (rad)
};

/// Setpoint for the inner loop, and what it really produces.
struct AttitudeThrustSetpoint {
  Eigen::Quaterniond q_sp_WB = Eigen::Quaterniond::Identity();  ///< desired attitude
  double thrust_N = 0.0;                                         ///< collective thrust (N)
  Eigen::Vector3d a_des_W = Eigen::Vector3d::Zero();             ///< requested acceleration (m/s^2)
  Eigen::Vector3d a_produced_W = Eigen::Vector3d::Zero();        ///< T z_B,des / m - g z_W (m/s^2)
  bool tilt_limited = false;    ///< the tilt limit changed the thrust direction
  bool thrust_limited = false;  ///< the thrust range clipped the collective
};

/// The shared mapping: a_des (world, m/s^2) and yaw setpoint -> attitude and thrust.
AttitudeThrustSetpoint accelerationToAttitude(const Eigen::Vector3d& a_des_W, double yaw_sp_rad,
                                              const ControllerContext& ctx, const AttitudeMappingLimits& limits);

class Controller {
 public:
  virtual ~Controller() = default;
  /// One position-controller step of length dt (s). Must not throw.
  virtual AttitudeThrustSetpoint update(const PositionControllerInput& in, double dt) = 0;
  /// Name as in the YAML (`pid_fcu`, `pid_pos`, `ann_pd`, ...).
  virtual std::string name() const = 0;
  /// Names of the internal signals logged each step (e.g. u_pd_x, u_ann_x, alpha_x).
  virtual std::vector<std::string> internalNames() const { return {}; }
  /// Current values of those signals, in the same order.
  virtual void internals(std::vector<double>& out) const { out.clear(); }
};

}  // namespace y6sim
