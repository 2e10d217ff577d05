// The shared PX4-style inner loop: attitude P with tilt priority, then rate PID, then the mixer.
//
// Runs at the inner rate (250 Hz by default) for every position controller. Input: the attitude
// and thrust setpoint (q_sp_WB, T in N), the measured attitude q_WB and body rates omega_B
// (rad/s). Attitude control (PX4 AttitudeControl): the reduced attitude that aligns z_B with the
// desired z first, then the yaw part weighted by yaw_P / roll_P; rate setpoint = P * 2 imag(q_err),
// limited per axis. Rate control (PX4 RateControl, normalised units): u = P e + I - D domega/dt
// with u in [-1, 1] per axis, I += I_gain e dt, |I| <= integral limit and frozen while the mixer
// saturates; the torque is u times the mixer's maximum torque about that axis. The mixer turns
// [T, tau] into rotor speed commands.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "y6sim/control/derivative_filter.hpp"
#include "y6sim/model/mixer.hpp"
#include "y6sim/model/units.hpp"

namespace y6sim {

struct InnerLoopParams {
  // Gains
  Eigen::Vector3d attitude_p = Eigen::Vector3d(6.5, 6.5, 2.8);   ///< MC_ROLL_P, MC_PITCH_P, MC_YAW_P (1/s)
  Eigen::Vector3d rate_p = Eigen::Vector3d(0.15, 0.15, 0.2);     ///< MC_*RATE_P (normalised torque per rad/s)
  Eigen::Vector3d rate_i = Eigen::Vector3d(0.2, 0.2, 0.1);       ///< MC_*RATE_I (normalised torque per rad)
  Eigen::Vector3d rate_d = Eigen::Vector3d(0.003, 0.003, 0.0);   ///< MC_*RATE_D (normalised torque per rad/s^2)
  // Limits
  Eigen::Vector3d rate_max_rad_s = Eigen::Vector3d(220.0, 220.0, 200.0) * kDegToRad;  ///< MC_*RATE_MAX (rad/s)
  Eigen::Vector3d integral_limit = Eigen::Vector3d(0.3, 0.3, 0.3);  ///< MC_*_INT_LIM (normalised)
  double d_term_cutoff_hz = 30.0;  ///< low-pass on the differentiated rate for the D term (Hz)
};

/// Attitude P with tilt priority: the body-rate setpoint (rad/s) for q (measured) to reach q_sp.
Eigen::Vector3d attitudeRateSetpoint(const Eigen::Quaterniond& q_WB, const Eigen::Quaterniond& q_sp_WB,
                                     const InnerLoopParams& p);

class InnerLoop final {
 public:
  InnerLoop(const InnerLoopParams& params, const Mixer& mixer);

  /// One inner step of dt (s) from an attitude setpoint: attitude P, rate PID, mixer.
  const MixerOutput& update(const Eigen::Quaterniond& q_sp_WB, double thrust_N, const Eigen::Quaterniond& q_WB,
                            const Eigen::Vector3d& omega_B, double dt);
  /// One inner step from a body-rate setpoint (rad/s): rate PID, mixer.
  const MixerOutput& updateFromRates(const Eigen::Vector3d& rate_sp_B, double thrust_N, const Eigen::Vector3d& omega_B,
                                     double dt);
  /// The mixer alone: collective thrust (N) and body torques (N m) to rotor speed commands.
  const MixerOutput& mix(double thrust_N, const Eigen::Vector3d& torque_B);

  const Eigen::Vector3d& rateSetpoint() const { return rate_sp_; }     ///< last rate setpoint (rad/s)
  const Eigen::Vector3d& torqueNormalised() const { return u_; }       ///< last rate-loop output ([-1, 1])
  const MixerOutput& mixerOutput() const { return out_; }
  /// Allocates with `allocation` from now on (a detected rotor fault re-solves it:
  /// model/rotor_faults.hpp); the rate loop's torque scale stays the first mixer's maxTorque(),
  /// so its gains mean the same torques. nullptr: back to the first mixer. `allocation` must
  /// outlive its use.
  void setAllocation(const Mixer* allocation) { allocation_ = allocation ? allocation : &mixer_; }

 private:
  InnerLoopParams params_;
  const Mixer& mixer_;
  const Mixer* allocation_ = &mixer_;  ///< the mixer that allocates (setAllocation)
  // States
  Eigen::Vector3d integral_ = Eigen::Vector3d::Zero();    ///< rate integral (normalised torque)
  DerivativeFilter<3> rate_dot_;                          ///< filtered angular acceleration (rad/s^2)
  Eigen::Vector3d rate_sp_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d u_ = Eigen::Vector3d::Zero();
  MixerOutput out_;
};

}  // namespace y6sim
