// The controller interface: what every controller reads, what it returns, at which level of the
// shared cascade, and the one shared acceleration-to-attitude mapping.
//
// A controller runs at its declared rate (`position`: rates.position_hz, 30 Hz by default, the
// paper's position-estimator rate; `inner`: rates.inner_hz, every tick of the 250 Hz inner loop)
// and returns a setpoint at its declared level. The closed loop runs only the stages of the shared
// cascade below that level (docs/controllers.md, "Levels"):
//
//   acceleration     a_des (world, m/s^2) -> shared mapping -> attitude + thrust
//   attitude_thrust  q_sp, T (N)          -> attitude P (tilt priority) -> body rates + thrust
//   rates_thrust     omega_sp (rad/s), T  -> rate PID (normalised torque) -> thrust + torques
//   thrust_torques   T (N), tau_B (N m)   -> mixer -> rotor speed commands
//   rotor_speeds     Omega_cmd (rad/s)    -> motors (the open_loop playback)
//
// `accelerationToAttitude` is the shared mapping, as PX4 does it (in ENU here): thrust direction
// z_B,des = normalize(a_x, a_y, g) with its tilt from vertical limited, collective thrust
// T = m (g + a_z) / (z_B,des . z_W); above the thrust limit the vertical part is kept (up to the
// limit) and the horizontal part gets what is left (PX4's vertical priority); below the minimum it
// is raised to it; heading from the yaw setpoint. It also reports the acceleration that setpoint
// really produces, which anti-windup schemes need: the loop hands it back through `mapped()`.
// Error convention of every controller: e = p_ref - p, de/dt = v_ref - v.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "y6sim/model/vehicle.hpp"

namespace y6sim {

/// Where a controller's output enters the shared cascade (see the file comment).
enum class ControlLevel { kAcceleration, kAttitudeThrust, kRatesThrust, kThrustTorques, kRotorSpeeds };
/// When a controller runs: at rates.position_hz or at every inner tick (rates.inner_hz).
enum class ControlRate { kPosition, kInner };

const char* toString(ControlLevel level);  ///< "acceleration", "attitude_thrust", ...
const char* toString(ControlRate rate);    ///< "position" or "inner"
/// The level named `text`, or nothing (the YAML names of toString).
std::optional<ControlLevel> parseControlLevel(const std::string& text);
std::optional<ControlRate> parseControlRate(const std::string& text);

/// What a controller reads each step: the estimate, the attitude and body rates the inner loop
/// sees, the accelerometer and the rotor speeds (for INDI-style controllers; the rotor count N is
/// rotor_speeds_rad_s.size() and ControllerContext::rotor_count), and the reference.
struct ControllerInput {
  double t_s = 0.0;                                              ///< time (s)
  // Estimate
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();                 ///< estimated position (m)
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();                 ///< estimated velocity (m/s)
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();      ///< measured attitude (inner loop's)
  Eigen::Vector3d omega_B = Eigen::Vector3d::Zero();             ///< measured body rates (rad/s)
  // Measurements for INDI-style controllers
  Eigen::Vector3d specific_force_B = Eigen::Vector3d::Zero();    ///< accelerometer: specific force in B, noise and bias included (m/s^2)
  RotorArray rotor_speeds_rad_s;                                 ///< measured rotor speeds Omega_1..N (rad/s; the truth, no sensor model)
  /// Each rotor's effectiveness as the flight controller knows it, in [0, 1]: 1 healthy (or a
  /// fault not detected yet), a detected loss its effectiveness, 0 a detected stuck or off rotor
  /// (docs/faults.md). Empty only when the input is built outside the closed loop.
  RotorArray rotor_health;
  // Reference
  Eigen::Vector3d p_ref_W = Eigen::Vector3d::Zero();             ///< reference position (m)
  Eigen::Vector3d v_ref_W = Eigen::Vector3d::Zero();             ///< reference velocity (m/s)
  Eigen::Vector3d a_ref_W = Eigen::Vector3d::Zero();             ///< reference acceleration (m/s^2)
  /// Reference jerk (m/s^3): the trajectory's with `feedforward: reference`, else 0 (plugins and
  /// processes receive it too: docs/external_controllers.md).
  Eigen::Vector3d j_ref_W = Eigen::Vector3d::Zero();
  double yaw_ref_rad = 0.0;                                      ///< reference heading (rad)
};

/// A controller's setpoint. Only the fields of its level are read (the rest may stay as they are).
struct ControllerOutput {
  Eigen::Vector3d a_des_W = Eigen::Vector3d::Constant(std::nan(""));  ///< acceleration (m/s^2); NaN: none
  Eigen::Quaterniond q_sp_WB = Eigen::Quaterniond::Identity();   ///< attitude_thrust: desired attitude
  Eigen::Vector3d rate_sp_B = Eigen::Vector3d::Zero();           ///< rates_thrust: body rates (rad/s)
  Eigen::Vector3d torque_B = Eigen::Vector3d::Zero();            ///< thrust_torques: body torques (N m)
  double thrust_N = 0.0;                                         ///< collective thrust (N), every level but acceleration
  RotorArray omega_cmd_rad_s;                                    ///< rotor_speeds: commands (rad/s), one per rotor
};

/// Nominal vehicle figures a controller may use (what an autopilot would be configured with).
struct ControllerContext {
  double mass_kg = 0.0;                                          ///< nominal mass (kg)
  double gravity_m_s2 = 0.0;                                     ///< g (m/s^2)
  Eigen::Vector3d inertia_kg_m2 = Eigen::Vector3d::Zero();       ///< principal inertia (kg m^2)
  int rotor_count = 0;                                           ///< number of rotors N
  RotorGeometry geometry;                                        ///< the rotor table (positions, axes, spins, K_F, ...)
  double thrust_min_N = 0.0;                                     ///< lowest collective thrust commanded (N)
  double thrust_max_N = 0.0;                                     ///< highest collective (N): the mixer's thrust limit with zero torques
  Eigen::Vector3d torque_max_N_m = Eigen::Vector3d::Zero();      ///< mixer's largest torque per axis at hover (N m)
  double inner_hz = 0.0;                                         ///< inner-loop rate (Hz)
  double position_hz = 0.0;                                      ///< position-loop rate (Hz)
  // The run (for external controllers' `init`: docs/external_controllers.md)
  std::uint64_t seed = 0;                                        ///< the run's seed
  std::string scenario;                                          ///< the scenario's name
};

/// Limits of the acceleration-to-attitude mapping.
struct AttitudeMappingLimits {
  double tilt_max_rad = 0.0;  ///< largest angle between z_B,des and z_W (rad)
};

/// The mapping's result: the inner loop's attitude and thrust, and what they really produce.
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

/// The attitude with body z along `z_B_W` (unit) and heading `yaw_rad` (PX4's bodyzToAttitude).
Eigen::Quaterniond attitudeFromBodyZ(const Eigen::Vector3d& z_B_W, double yaw_rad);

class Controller {
 public:
  virtual ~Controller() = default;
  /// One step of length dt (s) since the previous one. Must not throw.
  virtual ControllerOutput update(const ControllerInput& in, double dt) = 0;
  /// The tilt limit of the shared acceleration-to-attitude mapping for this controller. Every
  /// controller states it (no default: a forgotten override would fly level, with a 0 rad limit);
  /// one that does not fly at the acceleration level returns {} and says so (the mapping is
  /// then never used).
  virtual AttitudeMappingLimits mappingLimits() const = 0;
  /// Acceleration level only: the shared mapping's result for the output of this step, handed
  /// back at once (before the next update), for anti-windup. Must not throw.
  virtual void mapped(const AttitudeThrustSetpoint& /*sp*/) {}
  /// Names of the internal signals logged each step (e.g. u_pd_x, u_ann_x, alpha_x).
  virtual std::vector<std::string> internalNames() const { return {}; }
  /// Current values of those signals, in the same order.
  virtual void internals(std::vector<double>& out) const { out.clear(); }
  /// Why the controller cannot go on (an external controller's error, timeout or non-finite
  /// output), or nullptr: the loop checks it after each update and ends the run with status
  /// `controller_error` and this message. Built-in controllers never fail.
  virtual const std::string* failure() const { return nullptr; }
};

}  // namespace y6sim
