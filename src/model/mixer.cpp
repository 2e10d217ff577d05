#include "y6sim/model/mixer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Eigenvalues>

namespace y6sim {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Relative size below which an entry of a direction counts as zero.
constexpr double kTiny = 1e-12;

}  // namespace

Mixer::Mixer(const VehicleParams& params)
    : params_(params), geometry_(makeGeometry(params)), B_(effectivenessMatrix(geometry_)) {
  const int n = geometry_.count;
  if (n < kMinRotors) throw std::invalid_argument("Mixer: fewer than 4 rotors");
  const std::string missing = uncontrollableAxes(B_);
  if (!missing.empty()) throw std::invalid_argument("Mixer: the rotor table cannot control " + missing);
  P_ = allocationMatrix(B_);
  excluded_.assign(static_cast<std::size_t>(n), false);
  finishConstruction();
}

namespace {

VehicleParams scaledByKnown(VehicleParams p, const RotorArray& known) {
  if (known.size() != p.rotorCount()) throw std::invalid_argument("Mixer: one known effectiveness per rotor needed");
  for (int i = 0; i < known.size(); ++i) {
    if (!(known[i] >= 0.0 && known[i] <= 1.0)) throw std::invalid_argument("Mixer: known effectiveness outside [0, 1]");
    // A left-out rotor keeps its eta: its thrust range must stay well defined (it is not used).
    if (known[i] > 0.0) p.rotors[static_cast<std::size_t>(i)].efficiency *= known[i];
  }
  return p;
}

}  // namespace

Mixer::Mixer(const VehicleParams& params, const RotorArray& known)
    : params_(scaledByKnown(params, known)), geometry_(makeGeometry(params_)), B_(effectivenessMatrix(geometry_)) {
  const int n = geometry_.count;
  excluded_.assign(static_cast<std::size_t>(n), false);
  zero_floor_ = true;
  for (int i = 0; i < n; ++i) {
    if (known[i] == 0.0) {
      excluded_[static_cast<std::size_t>(i)] = true;
      B_.col(i).setZero();
    }
  }
  if (uncontrollableAxes(B_).empty()) {
    P_ = allocationMatrix(B_);
  } else {
    // Give up yaw: the minimum-norm thrusts of [T, tau_x, tau_y] alone.
    const Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxRotors> B3 = B_.topRows<3>();
    const Eigen::Matrix3d BBt = B3 * B3.transpose();
    // B3 B3^T is symmetric positive semi-definite: its eigenvalues (ascending) are its singular values.
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(BBt, Eigen::EigenvaluesOnly);
    if (!(eig.eigenvalues()[0] > 1e-9 * eig.eigenvalues()[2])) {
      throw std::invalid_argument("Mixer: the rotors left cannot control thrust, roll and pitch");
    }
    P_.setZero(n, 4);
    P_.leftCols<3>() = B3.transpose() * BBt.inverse();
    yaw_given_up_ = true;
  }
  finishConstruction();
}

void Mixer::finishConstruction() {
  const int n = geometry_.count;
  thrust_min_N_.resize(n);
  thrust_max_N_.resize(n);
  inv_thrust_per_speed2_.resize(n);
  inv_P_.resize(n, 4);
  for (int c = 0; c < 4; ++c) {
    const double scale = P_.col(c).cwiseAbs().maxCoeff();
    for (int i = 0; i < n; ++i) inv_P_(i, c) = std::abs(P_(i, c)) <= kTiny * scale ? 0.0 : 1.0 / P_(i, c);
  }
  for (int i = 0; i < n; ++i) {
    const double k = geometry_.efficiency[i] * geometry_.k_f[i];
    inv_thrust_per_speed2_[i] = 1.0 / k;
    const bool out = excluded_[static_cast<std::size_t>(i)];
    // A left-out rotor carries no thrust in the allocation: its range is {0}. After a fault
    // (zero_floor_) every range starts at 0: the minimum-norm thrusts of the rotors left can
    // ask a rotor for nothing (a hexarotor's rotor opposite the lost one), which a floor at
    // omega_min would make infeasible for every collective; the final clamp to omega_min then
    // adds that rotor's idle thrust.
    thrust_min_N_[i] = out || zero_floor_ ? 0.0 : k * geometry_.omega_min_rad_s[i] * geometry_.omega_min_rad_s[i];
    thrust_max_N_[i] = out ? 0.0 : k * geometry_.omega_max_rad_s[i] * geometry_.omega_max_rad_s[i];
  }
  double lo = 0.0, hi = 0.0;
  const RotorArray zero = RotorArray::Zero(n);
  interval(zero.data(), 0, lo, hi);
  thrust_limit_N_ = std::max(0.0, hi);
  // Largest torque about each axis alone, around the hover thrusts, in both directions.
  const RotorArray hover = params_.mass_kg * params_.gravity_m_s2 * P_.col(0);
  for (int axis = 0; axis < 3; ++axis) {
    interval(hover.data(), axis + 1, lo, hi);
    max_torque_B_[axis] = std::max(0.0, std::min(-lo, hi));
  }
}

void Mixer::interval(const double* base, int c, double& lo, double& hi) const {
  switch (geometry_.count) {
    case 4: return intervalOf<4>(base, c, lo, hi);
    case 6: return intervalOf<6>(base, c, lo, hi);
    case 8: return intervalOf<8>(base, c, lo, hi);
    default: return intervalOf<0>(base, c, lo, hi);
  }
}

template <int N>
void Mixer::intervalOf(const double* base, int c, double& lo, double& hi) const {
  const int n = N > 0 ? N : geometry_.count;
  // In locals, stored once: through the references every rotor would store and reload them.
  double l = -kInf, h = kInf;
  bool none = false;
  for (int i = 0; i < n; ++i) {
    const double inv = inv_P_(i, c);
    if (inv == 0.0) {
      // This rotor does not move with s: it fits for every s or for none.
      if (base[i] < thrust_min_N_[i] - kTiny * thrust_max_N_[i] || base[i] > thrust_max_N_[i] * (1.0 + kTiny)) {
        none = true;
      }
      continue;
    }
    const double a = (thrust_min_N_[i] - base[i]) * inv, b = (thrust_max_N_[i] - base[i]) * inv;
    l = std::max(l, std::min(a, b));
    h = std::min(h, std::max(a, b));
  }
  lo = l;
  hi = h;
  if (none) {
    lo = kInf;
    hi = -kInf;
  }
}

double Mixer::rollPitchFraction(const double* rp) const {
  // Rotor i bounds the collective t from below by L_i(k) = alpha_i + beta_i k and from above by
  // U_i(k) = gamma_i + delta_i k (from min_i <= t P_i0 + k rp_i <= max_i); k is the first
  // crossing of some L_i with some U_j.
  const int n = geometry_.count;
  double alpha[kMaxRotors], beta[kMaxRotors], gamma[kMaxRotors], delta[kMaxRotors];
  for (int i = 0; i < n; ++i) {
    const double d = P_(i, 0);
    if (inv_P_(i, 0) == 0.0) {
      // A rotor the collective does not move bounds nothing here.
      alpha[i] = -kInf, gamma[i] = kInf, beta[i] = 0.0, delta[i] = 0.0;
      continue;
    }
    const double a0 = thrust_min_N_[i] / d, a1 = -rp[i] / d, g0 = thrust_max_N_[i] / d;
    if (d > 0.0) {
      alpha[i] = a0, beta[i] = a1, gamma[i] = g0, delta[i] = a1;
    } else {
      alpha[i] = g0, beta[i] = a1, gamma[i] = a0, delta[i] = a1;
    }
  }
  double k = 1.0;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      // L_i(k) <= U_j(k) <=> (beta_i - delta_j) k <= gamma_j - alpha_i.
      const double slope = beta[i] - delta[j];
      if (slope > 0.0) k = std::min(k, std::max(0.0, (gamma[j] - alpha[i]) / slope));
    }
  }
  return k;
}

MixerOutput Mixer::allocate(const Wrench& desired) const {
  MixerOutput out;
  allocate(desired, out);
  return out;
}

void Mixer::allocate(const Wrench& desired, MixerOutput& out) const {
  // The common tables with their rotor count known at compile time (the loops unroll).
  switch (geometry_.count) {
    case 4: return allocateOf<4>(desired, out);
    case 6: return allocateOf<6>(desired, out);
    case 8: return allocateOf<8>(desired, out);
    default: return allocateOf<0>(desired, out);
  }
}

template <int N>
void Mixer::allocateOf(const Wrench& desired, MixerOutput& out) const {
  // Plain arrays and one pass per stage: this runs at every inner tick.
  const int n = N > 0 ? N : geometry_.count;
  out.roll_pitch_saturated = false;
  const double tx = desired.torque_B.x(), ty = desired.torque_B.y();
  double rp[kMaxRotors] = {};
  for (int i = 0; i < n; ++i) rp[i] = P_(i, 1) * tx + P_(i, 2) * ty;

  // (1) Roll and pitch first: the largest fraction k of the roll/pitch part for which some
  // collective fits every rotor.
  double t_lo = 0.0, t_hi = 0.0;
  intervalOf<N>(rp, 0, t_lo, t_hi);
  if (t_lo > t_hi) {
    const double k = rollPitchFraction(rp);
    for (int i = 0; i < n; ++i) rp[i] = k * rp[i];
    out.roll_pitch_saturated = true;
    intervalOf<N>(rp, 0, t_lo, t_hi);
  }

  // (2) Thrust: the collective nearest the request that fits every rotor.
  // After scaling, rounding can leave the interval empty by an ulp: min/max, not std::clamp.
  const double t = std::min(std::max(desired.thrust_N, t_lo), t_hi);
  out.thrust_saturated = std::abs(t - desired.thrust_N) > 1e-12 * std::max(1.0, std::abs(desired.thrust_N));
  double base[kMaxRotors] = {};
  for (int i = 0; i < n; ++i) base[i] = rp[i] + t * P_(i, 0);

  // (3) Yaw: clipped to what every rotor can still carry.
  double z_lo = 0.0, z_hi = 0.0;
  intervalOf<N>(base, 3, z_lo, z_hi);
  const double tz_wanted = desired.torque_B.z();
  const double tz = yaw_given_up_ ? 0.0 : std::clamp(tz_wanted, std::min(z_lo, 0.0), std::max(z_hi, 0.0));
  out.yaw_saturated = std::abs(tz - tz_wanted) > 1e-12 * std::max(1.0, std::abs(tz_wanted));

  out.omega_cmd_rad_s.resize(n);
  double* omega = out.omega_cmd_rad_s.data();
  for (int i = 0; i < n; ++i) {
    const double force = base[i] + tz * P_(i, 3);
    // A left-out rotor (base and P row 0) gets omega_min: max(0, 0) * 1/k is 0.
    const double w = std::sqrt(std::max(force, 0.0) * inv_thrust_per_speed2_[i]);
    // (NaN cannot reach the rotors: an empty range gives the lowest speed)
    omega[i] = std::isnan(w) ? geometry_.omega_min_rad_s[i] : std::clamp(w, geometry_.omega_min_rad_s[i], geometry_.omega_max_rad_s[i]);
  }
  if (!geometry_.upright) {
    out.achieved = forward(out.omega_cmd_rad_s);
    return;
  }
  // forward() for upright rotors in one pass, the same operations in the same order as
  // rotorForces then wrenchFromRotorForces (bit-identical).
  double T = 0.0, ax = 0.0, ay = 0.0, az = 0.0;
  for (int i = 0; i < n; ++i) {
    const double F = geometry_.thrust_per_speed2[i] * (omega[i] * omega[i]);
    T += F;
    ax += geometry_.position_B(1, i) * F;
    ay -= geometry_.position_B(0, i) * F;
    az += geometry_.yaw_per_thrust_m[i] * F;
  }
  out.achieved.thrust_N = T;
  out.achieved.torque_B = Eigen::Vector3d(ax, ay, az);
  out.achieved.force_xy_B.setZero();
}

Wrench Mixer::forward(const RotorArray& omega_rad_s) const {
  return wrenchFromRotorForces(params_, geometry_, rotorForces(params_, geometry_, omega_rad_s));
}

}  // namespace y6sim
