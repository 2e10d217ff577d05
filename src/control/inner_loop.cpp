#include "y6sim/control/inner_loop.hpp"
#include "y6sim/control/loaders.hpp"
#include "y6sim/model/units.hpp"

#include <algorithm>
#include <cmath>

namespace y6sim {

InnerLoopParams loadInnerLoop(ConfigMap& m) {
  InnerLoopParams p;
  p.attitude_p = m.vec3NonNegative("attitude_p", p.attitude_p);
  p.rate_p = m.vec3NonNegative("rate_p", p.rate_p);
  p.rate_i = m.vec3NonNegative("rate_i", p.rate_i);
  p.rate_d = m.vec3NonNegative("rate_d", p.rate_d);
  if (m.has("rate_max_deg_s")) p.rate_max_rad_s = m.vec3NonNegative("rate_max_deg_s") * kDegToRad;
  p.integral_limit = m.vec3NonNegative("integral_limit", p.integral_limit);
  p.d_term_cutoff_hz = m.positive("d_term_cutoff_hz", p.d_term_cutoff_hz);
  if (!(p.attitude_p[0] > 0.0 && p.attitude_p[1] > 0.0)) {
    m.fail("attitude_p", "roll and pitch gains must be positive", numberText(p.attitude_p[0]) + ", " +
                                                                      numberText(p.attitude_p[1]));
  }
  m.finish();
  return p;
}

namespace {
Eigen::Quaterniond canonical(const Eigen::Quaterniond& q) {
  return q.w() >= 0.0 ? q : Eigen::Quaterniond(-q.w(), -q.x(), -q.y(), -q.z());
}
}  // namespace

Eigen::Vector3d attitudeRateSetpoint(const Eigen::Quaterniond& q_WB, const Eigen::Quaterniond& q_sp_WB,
                                     const InnerLoopParams& p) {
  // Reduced attitude: the shortest world-frame rotation taking the current thrust axis to the
  // desired one, applied to the current attitude; roll and pitch are corrected through it first.
  const Eigen::Vector3d e_z = q_WB * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d e_z_d = q_sp_WB * Eigen::Vector3d::UnitZ();
  Eigen::Quaterniond qd_red = Eigen::Quaterniond::FromTwoVectors(e_z, e_z_d);
  if (std::abs(qd_red.x()) > 1.0 - 1e-5 || std::abs(qd_red.y()) > 1.0 - 1e-5) {
    qd_red = q_sp_WB;  // thrust axes opposite: the reduced rotation is undefined, use the full one
  } else {
    qd_red = qd_red * q_WB;
  }
  // Mix in the remaining yaw rotation, weighted by yaw P / roll P (PX4's yaw weight).
  Eigen::Quaterniond q_mix = canonical(qd_red.inverse() * q_sp_WB);
  const double yaw_w = std::clamp(p.attitude_p[2] / p.attitude_p[0], 0.0, 1.0);
  const double mw = std::clamp(q_mix.w(), -1.0, 1.0), mz = std::clamp(q_mix.z(), -1.0, 1.0);
  const Eigen::Quaterniond qd = qd_red * Eigen::Quaterniond(std::cos(yaw_w * std::acos(mw)), 0.0, 0.0,
                                                             std::sin(yaw_w * std::asin(mz)));
  // Rotation from the current to the desired attitude, as a body-frame error vector.
  const Eigen::Quaterniond qe = canonical(q_WB.inverse() * qd);
  // PX4 divides the yaw gain by the yaw weight, since the weight already scaled the yaw part of
  // the error: the yaw error then closes at MC_YAW_P, not at yaw_w * MC_YAW_P.
  Eigen::Vector3d gain = p.attitude_p;
  if (yaw_w > 1e-4) gain[2] /= yaw_w;
  Eigen::Vector3d rate_sp = (2.0 * qe.vec()).cwiseProduct(gain);
  for (int i = 0; i < 3; ++i) rate_sp[i] = std::clamp(rate_sp[i], -p.rate_max_rad_s[i], p.rate_max_rad_s[i]);
  return rate_sp;
}

InnerLoop::InnerLoop(const InnerLoopParams& params, const Mixer& mixer)
    : params_(params), mixer_(mixer), rate_dot_(params.d_term_cutoff_hz) {}

const MixerOutput& InnerLoop::update(const Eigen::Quaterniond& q_sp_WB, double thrust_N, const Eigen::Quaterniond& q_WB,
                                     const Eigen::Vector3d& omega_B, double dt) {
  return updateFromRates(attitudeRateSetpoint(q_WB, q_sp_WB, params_), thrust_N, omega_B, dt);
}

const MixerOutput& InnerLoop::updateFromRates(const Eigen::Vector3d& rate_sp_B, double thrust_N,
                                              const Eigen::Vector3d& omega_B, double dt) {
  rate_sp_ = rate_sp_B;
  const Eigen::Vector3d e = rate_sp_ - omega_B;

  // D term on the measured rate (no kick from setpoint changes), differenced and low-passed.
  const Eigen::Vector3d& rate_dot = rate_dot_.update(omega_B, dt);

  const Eigen::Vector3d u_raw = params_.rate_p.cwiseProduct(e) + integral_ - params_.rate_d.cwiseProduct(rate_dot);
  for (int i = 0; i < 3; ++i) u_[i] = std::clamp(u_raw[i], -1.0, 1.0);

  // Integral: PX4 reduces the gain for large errors (i_factor) and freezes the axis while it is
  // saturated (the mixer clipped it, or the output hit +-1) in the direction the increment
  // would push.
  const bool mixer_sat[3] = {out_.roll_pitch_saturated, out_.roll_pitch_saturated, out_.yaw_saturated};
  for (int i = 0; i < 3; ++i) {
    const bool sat = mixer_sat[i] || std::abs(u_raw[i]) > 1.0;
    const double big = e[i] / (400.0 * kDegToRad);
    const double i_factor = std::max(0.0, 1.0 - big * big);
    const double inc = i_factor * params_.rate_i[i] * e[i] * dt;
    if (sat && inc * u_[i] > 0.0) continue;
    integral_[i] = std::clamp(integral_[i] + inc, -params_.integral_limit[i], params_.integral_limit[i]);
  }

  return mix(thrust_N, u_.cwiseProduct(mixer_.maxTorque()));
}

const MixerOutput& InnerLoop::mix(double thrust_N, const Eigen::Vector3d& torque_B) {
  Wrench w;
  w.thrust_N = thrust_N;
  w.torque_B = torque_B;
  allocation_->allocate(w, out_);
  return out_;
}

}  // namespace y6sim
