// What a controller is told, as opposed to what is true: the setpoint pipeline in front of it
// (which reference velocity and acceleration it sees) and the vehicle model behind it (the mass,
// thrust coefficient and acceleration-to-attitude mapping it assumes). docs/controllers.md,
// "The setpoint pipeline and the controller-side model".
//
// Feed-forward (`<controller>.feedforward:`):
//   reference       the trajectory's v_ref and a_ref (pid_pos, ann_pd, se3 by default);
//   none            v_ref = a_ref = 0: the controller sees de/dt = -v (pid_fcu by default, the
//                   paper's position-only setpoints; the authors' zig-zag generator publishes 0);
//   differentiated  v_ref and a_ref from the position setpoint, each a backward difference at the
//                   controller's update followed by a first-order low-pass at
//                   `feedforward_cutoff_hz` (DerivativeFilter), as a setpoint receiver without the
//                   generator's velocity would estimate them.
// Controller-side model (`controller_model:` at the top level, `<controller>.controller_model:`
// per controller; every key defaults to the nominal vehicle exactly as the scenario writes it,
// and the truth never changes): the mass, the K_F scale and lower-rotor efficiency of the mixer,
// an optional hover-thrust estimate that wins over mass * g, and the mapping from acceleration to
// attitude and thrust:
//   shared   accelerationToAttitude (controller.hpp), PX4's;
//   authors  the authors' Y6 interface (their public code, docs/controllers.md): roll and pitch
//            angles u / pi (rad) rotated by yaw, each clipped at 50 deg, throttle
//            (hover + u_z / 7) (1 / cos roll + 1 / cos pitch - 1) clipped to [0, 1] with
//            hover = hover thrust / full-throttle thrust, and thrust = throttle * full-throttle
//            thrust (N). The full-throttle thrust is the documented parameter
//            `authors_full_throttle_N`; default thrust_multiplier * hover thrust, the code's own
//            max_thrust = thrust_multiplier * m * g.
#pragma once

#include <optional>
#include <string>

#include "y6sim/control/controller.hpp"
#include "y6sim/model/vehicle.hpp"

namespace y6sim {

/// Which v_ref and a_ref the controller sees.
enum class Feedforward { kReference, kNone, kDifferentiated };

/// The setpoint pipeline in front of one controller.
struct SetpointOptions {
  Feedforward feedforward = Feedforward::kReference;
  double cutoff_hz = 5.0;  ///< differentiated: low-pass cutoff of each derivative (Hz)
  /// `authors_odometry: doubled_velocity`: the controller sees twice the estimated velocity, as
  /// the authors' PID and ANN nodes do (their safeY6 node adds the velocity to itself in the
  /// odometry it publishes; docs/controllers.md, "The authors' pipeline"). Off by default.
  bool doubled_velocity = false;
};

/// From acceleration to attitude and thrust (acceleration-level controllers).
enum class AttitudeMapping { kShared, kAuthors };

/// The vehicle a controller believes in.
struct ControllerModel {
  double mass_kg = 0.0;                  ///< assumed mass (kg)
  double k_f_scale = 1.0;                ///< assumed K_F = scale * nominal K_F (-)
  std::optional<double> lower_efficiency;  ///< assumed eta of the lower rotors of coaxial pairs (-); absent: no coaxial pairs
  std::optional<double> hover_thrust_N;  ///< hover-thrust estimate (N); absent: mass * g
  AttitudeMapping mapping = AttitudeMapping::kShared;
  // The authors' mapping
  double authors_thrust_multiplier = 4.0;         ///< hover throttle = 1 / multiplier (GUI default 4)
  std::optional<double> authors_full_throttle_N;  ///< N at full throttle; absent: multiplier * hover thrust
  double authors_tilt_max_deg = 50.0;             ///< roll and pitch clip (deg), 5 pi / 18 in the code
  /// `knows: truth` (top-level block only): the controllers are built for each seed's drawn
  /// vehicle instead of the nominal one (README, "What the controllers know").
  bool knows_truth = false;

  /// The controller's hover thrust (N): the estimate, else mass * g.
  double hoverThrust_N(double g_m_s2) const { return hover_thrust_N.value_or(mass_kg * g_m_s2); }
};

/// Constants of the authors' mapping, from their code (docs/controllers.md).
constexpr double kAuthorsThrottlePerAccel = 1.0 / 7.0;  ///< throttle per m/s^2 of u_z (the code's u_z / 7)
constexpr double kAuthorsAngleScale_rad = M_PI;         ///< angle (rad) = u / pi
constexpr double kAuthorsMaxUz = 3.0;                   ///< u_z bounded to +-MAX_V = 3 before the throttle

/// The nominal model: the vehicle as written.
ControllerModel nominalControllerModel(const VehicleParams& v);

/// The vehicle the controller's mixer and context are built from: the nominal one with the
/// model's mass, every rotor's K_F scaled, and the lower rotors' eta (everything else as written).
VehicleParams modelVehicle(const VehicleParams& nominal, const ControllerModel& model);

/// The authors' mapping: a_des (m/s^2) and yaw -> attitude and thrust (see the file comment),
/// the thrust then kept in [thrust_min, thrust_max] of `ctx`. `tilt_limited` / `thrust_limited`
/// report the angle clip and the throttle or thrust clip.
AttitudeThrustSetpoint authorsAccelerationToAttitude(const Eigen::Vector3d& a_des_W, double yaw_rad,
                                                     const ControllerContext& ctx, const ControllerModel& model);

const char* toString(Feedforward f);
const char* toString(AttitudeMapping m);

}  // namespace y6sim
