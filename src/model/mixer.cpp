#include "y6sim/model/mixer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace y6sim {

Mixer::Mixer(const VehicleParams& params) : params_(params), geometry_(makeGeometry(params)) {
  const double kf = params_.k_f, eta = params_.lower_efficiency;
  const double w_min2 = params_.omega_min_rad_s * params_.omega_min_rad_s;
  const double w_max2 = params_.omega_max_rad_s * params_.omega_max_rad_s;
  torque_per_thrust_m_ = params_.k_tau / params_.k_f;
  top_min_N_ = kf * w_min2;
  top_max_N_ = kf * w_max2;
  bot_min_N_ = eta * kf * w_min2;
  bot_max_N_ = eta * kf * w_max2;
  // With top = bottom thrust on an arm, both rotors must stay within their own limits.
  arm_min_N_ = 2.0 * std::max(top_min_N_, bot_min_N_);
  arm_max_N_ = 2.0 * std::min(top_max_N_, bot_max_N_);

  // Largest torque about each axis alone, around the hover arm force, in both directions.
  const double hover_arm = params_.mass_kg * params_.gravity_m_s2 / 3.0;
  const double room = std::min(arm_max_N_ - hover_arm, hover_arm - arm_min_N_);
  for (int axis = 0; axis < 2; ++axis) {
    const Eigen::Vector3d unit = armDeltas(axis == 0 ? 1.0 : 0.0, axis == 1 ? 1.0 : 0.0);
    max_torque_B_[axis] = std::max(0.0, room) / unit.cwiseAbs().maxCoeff();
  }
  double lo = 0.0, hi = 0.0;
  yawInterval(hover_arm, lo, hi);
  max_torque_B_[2] = 3.0 * torque_per_thrust_m_ * std::max(0.0, std::min(-lo, hi));
}

Eigen::Vector3d Mixer::armDeltas(double tau_x, double tau_y) const {
  // Inverse of T = F_A + F_B + F_C, tau_x = s (F_C - F_A), tau_y = l F_B - l/2 (F_A + F_C)
  // with s = sqrt(3)/2 l, for T = 0.
  const double l = params_.arm_length_m;
  const double s = std::sqrt(3.0) / 2.0 * l;
  return {-tau_x / (2.0 * s) - tau_y / (3.0 * l), 2.0 * tau_y / (3.0 * l), tau_x / (2.0 * s) - tau_y / (3.0 * l)};
}

void Mixer::yawInterval(double arm_force, double& lo, double& hi) const {
  // F_top = (F + d)/2 in [top_min, top_max] and F_bot = (F - d)/2 in [bot_min, bot_max].
  lo = std::max(2.0 * top_min_N_ - arm_force, arm_force - 2.0 * bot_max_N_);
  hi = std::min(2.0 * top_max_N_ - arm_force, arm_force - 2.0 * bot_min_N_);
}

MixerOutput Mixer::allocate(const Wrench& desired) const {
  MixerOutput out;
  // (1) Roll and pitch first: scale them down if their spread exceeds the arm range.
  Eigen::Vector3d delta = armDeltas(desired.torque_B.x(), desired.torque_B.y());
  const double spread = delta.maxCoeff() - delta.minCoeff();
  const double range = arm_max_N_ - arm_min_N_;
  if (spread > range) {
    delta *= range / spread;
    out.roll_pitch_saturated = true;
  }
  // (2) Thrust: shift the collective so every arm fits.
  const double base_wanted = desired.thrust_N / 3.0;
  // After scaling, rounding can leave the interval empty by an ulp: min/max, not std::clamp.
  const double base = std::min(std::max(base_wanted, arm_min_N_ - delta.minCoeff()), arm_max_N_ - delta.maxCoeff());
  out.thrust_saturated = std::abs(base - base_wanted) > 1e-12 * std::max(1.0, std::abs(base_wanted));
  const Eigen::Vector3d arm = Eigen::Vector3d::Constant(base) + delta;

  // (3) Yaw: an equal top-bottom difference d on every arm, clipped to what all arms carry.
  double d_lo = -std::numeric_limits<double>::infinity(), d_hi = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    double lo = 0.0, hi = 0.0;
    yawInterval(arm[a], lo, hi);
    d_lo = std::max(d_lo, lo);
    d_hi = std::min(d_hi, hi);
  }
  const double d_wanted = desired.torque_B.z() / (3.0 * torque_per_thrust_m_);
  const double d = std::clamp(d_wanted, std::min(d_lo, 0.0), std::max(d_hi, 0.0));
  out.yaw_saturated = std::abs(d - d_wanted) > 1e-12 * std::max(1.0, std::abs(d_wanted));

  RotorArray force;
  for (int a = 0; a < 3; ++a) {
    force[2 * a] = 0.5 * (arm[a] + d);
    force[2 * a + 1] = 0.5 * (arm[a] - d);
  }
  for (int i = 0; i < kNumRotors; ++i) {
    const double w = std::sqrt(std::max(force[i], 0.0) / (geometry_.efficiency[i] * params_.k_f));
    out.omega_cmd_rad_s[i] = std::clamp(w, params_.omega_min_rad_s, params_.omega_max_rad_s);
  }
  out.achieved = forward(out.omega_cmd_rad_s);
  return out;
}

Wrench Mixer::forward(const RotorArray& omega_rad_s) const {
  return wrenchFromRotorForces(params_, geometry_, rotorForces(params_, geometry_, omega_rad_s));
}

}  // namespace y6sim
