#include "y6sim/model/dynamics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace y6sim {

namespace {

/// Thrust along z_B, torque and summed rotor speed of upright rotors at speeds `omega`; N rotors
/// known at compile time for the common tables (4, 6, 8: the loop unrolls), else g.count.
template <int N>
void uprightWrench(const RotorGeometry& g, const double* omega, Wrench& w, double& speed_sum) {
  const int n = N > 0 ? N : g.count;
  double T = 0.0, tx = 0.0, ty = 0.0, tz = 0.0, sum = 0.0;
  for (int i = 0; i < n; ++i) {
    const double F = g.thrust_per_speed2[i] * (omega[i] * omega[i]);
    T += F;
    tx += g.position_B(1, i) * F;
    ty -= g.position_B(0, i) * F;
    tz += g.yaw_per_thrust_m[i] * F;
    sum += omega[i];
  }
  w.thrust_N = T;
  w.torque_B = Eigen::Vector3d(tx, ty, tz);
  speed_sum = sum;
}

void rotorWrench(const RotorGeometry& g, const double* omega, Wrench& w, double& speed_sum) {
  if (g.upright) {
    switch (g.count) {
      case 4: return uprightWrench<4>(g, omega, w, speed_sum);
      case 6: return uprightWrench<6>(g, omega, w, speed_sum);
      case 8: return uprightWrench<8>(g, omega, w, speed_sum);
      default: return uprightWrench<0>(g, omega, w, speed_sum);
    }
  }
  Eigen::Vector3d force_B = Eigen::Vector3d::Zero();
  w.torque_B.setZero();
  speed_sum = 0.0;
  for (int i = 0; i < g.count; ++i) {
    const Eigen::Vector3d f = g.thrust_per_speed2[i] * (omega[i] * omega[i]) * g.axis_B.col(i);
    force_B += f;
    w.torque_B += g.position_B.col(i).cross(f) + g.spin[i] * g.torque_per_thrust_m[i] * f;
    speed_sum += omega[i];
  }
  w.thrust_N = force_B.z();
  w.force_xy_B = force_B.head<2>();
}

}  // namespace

Wrench wrenchFromRotorForces(const VehicleParams& /*p*/, const RotorGeometry& g, const RotorArray& force_N) {
  Wrench w;
  if (g.upright) {
    // a_i = z_B: r_i x a_i = (y_i, -x_i, 0), the reaction torque about z_B alone.
    for (int i = 0; i < g.count; ++i) {
      w.thrust_N += force_N[i];
      w.torque_B.x() += g.position_B(1, i) * force_N[i];
      w.torque_B.y() -= g.position_B(0, i) * force_N[i];
      w.torque_B.z() += g.yaw_per_thrust_m[i] * force_N[i];
    }
    return w;
  }
  Eigen::Vector3d force_B = Eigen::Vector3d::Zero();
  for (int i = 0; i < g.count; ++i) {
    const Eigen::Vector3d f = force_N[i] * g.axis_B.col(i);
    force_B += f;
    w.torque_B += g.position_B.col(i).cross(f) + g.spin[i] * g.torque_per_thrust_m[i] * f;
  }
  w.thrust_N = force_B.z();
  w.force_xy_B = force_B.head<2>();
  return w;
}

RotorArray rotorForces(const VehicleParams& /*p*/, const RotorGeometry& g, const RotorArray& omega_rad_s) {
  return (g.thrust_per_speed2.array() * omega_rad_s.array().square()).matrix();
}

namespace {

/// dragForce, inlined into the right-hand side (a call there made its arguments go through
/// memory, and the vector loads of them wait for the scalar stores).
inline Eigen::Vector3d drag(const VehicleParams& p, const Eigen::Vector3d& v_rel_W, const Eigen::Vector3d& z_B_W,
                            double rotor_speed_sum_rad_s) {
  // Rotor (induced) drag acts on the air-relative velocity in the rotor plane only.
  const Eigen::Vector3d v_perp = v_rel_W - v_rel_W.dot(z_B_W) * z_B_W;
  const Eigen::Vector3d rotor = -p.rotor_drag * std::abs(rotor_speed_sum_rad_s) * v_perp;
  const Eigen::Vector3d body = -0.5 * p.air_density_kg_m3 * p.body_cd_area_m2 * v_rel_W.norm() * v_rel_W;
  return rotor + body;
}

}  // namespace

Eigen::Vector3d dragForce(const VehicleParams& p, const Eigen::Vector3d& v_rel_W, const Eigen::Vector3d& z_B_W,
                          double rotor_speed_sum_rad_s) {
  return drag(p, v_rel_W, z_B_W, rotor_speed_sum_rad_s);
}

LevelFlight levelFlight(const VehicleParams& p, double tilt_rad) {
  LevelFlight out;
  if (!(tilt_rad > 0.0) || !(tilt_rad < 0.5 * 3.14159265358979323846)) return out;
  const double weight = p.mass_kg * p.gravity_m_s2;
  const double trim_sum = trimRotorSpeeds(p).sum();
  const double c = std::cos(tilt_rad), s = std::sin(tilt_rad);
  // At speed v along +x with z_B = (s, 0, c): v_perp = v c (c, 0, -s), so the rotor drag is
  // lambda Omega_sum v c (-c, 0, s) with Omega_sum = trim_sum sqrt(T / W); the body drag is
  // -(rho C_d A / 2) v^2 along x. The vertical balance T c + k sqrt(T) = W, k = lambda trim_sum
  // v s c / sqrt(W), is a quadratic in sqrt(T).
  auto thrust = [&](double v) {
    const double k = p.rotor_drag * trim_sum * v * s * c / std::sqrt(weight);
    const double u = (-k + std::sqrt(k * k + 4.0 * c * weight)) / (2.0 * c);
    return u * u;
  };
  auto surplus = [&](double v) {  // horizontal force left over; falls with v
    const double t = thrust(v);
    return t * s - p.rotor_drag * trim_sum * std::sqrt(t / weight) * v * c * c -
           0.5 * p.air_density_kg_m3 * p.body_cd_area_m2 * v * v;
  };
  double lo = 0.0, hi = 1.0;
  while (surplus(hi) > 0.0) {
    hi *= 2.0;
    if (hi > 1e6) {  // no drag to speak of: no cap
      out.speed_m_s = std::numeric_limits<double>::infinity();
      out.thrust_N = weight / c;
      return out;
    }
  }
  for (int i = 0; i < 200 && hi - lo > 1e-12 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (surplus(mid) > 0.0 ? lo : hi) = mid;
  }
  out.speed_m_s = 0.5 * (lo + hi);
  out.thrust_N = thrust(out.speed_m_s);
  out.rotor_speed_sum_rad_s = trim_sum * std::sqrt(out.thrust_N / weight);
  return out;
}

double levelFlightSpeed(const VehicleParams& p, double tilt_rad) { return levelFlight(p, tilt_rad).speed_m_s; }

void stateDerivative(const VehicleParams& p, const RotorGeometry& g, const double* x,
                     const RotorArray& omega_cmd_rad_s, const Eigen::Vector3d& wind_W, double* xdot) {
  const double* omega = x + sx::kRotor;
  rigidBodyDerivative(p, g, x, omega, wind_W, xdot);
  // Motors: first-order lag toward the clamped command, faster spinning up than down.
  for (int i = 0; i < g.count; ++i) {
    const double target = std::clamp(omega_cmd_rad_s[i], g.omega_min_rad_s[i], g.omega_max_rad_s[i]);
    const double err = target - omega[i];
    xdot[sx::kRotor + i] = err / (err > 0.0 ? g.tau_up_s[i] : g.tau_down_s[i]);
  }
}

namespace {

/// RotorLag::restart's loop, N rotors known at compile time for the common tables, else `n`.
template <int N>
void lagStart(int n, const RotorGeometry& g, const double* omega0, const double* cmd, double* target, double* offset,
              double* spinning_up, double* inv_tau) {
  const int count = N > 0 ? N : n;
  for (int i = 0; i < count; ++i) {
    target[i] = std::clamp(cmd[i], g.omega_min_rad_s[i], g.omega_max_rad_s[i]);
    offset[i] = omega0[i] - target[i];
    // The same rule as the lag equation: err = target - Omega > 0 spins up.
    spinning_up[i] = offset[i] < 0.0 ? 1.0 : 0.0;
    inv_tau[i] = spinning_up[i] != 0.0 ? g.inv_tau_up[i] : g.inv_tau_down[i];
  }
}

}  // namespace

RotorLag::RotorLag(const RotorGeometry& g, const RotorArray& omega0_rad_s, const RotorArray& omega_cmd_rad_s) {
  restart(g, omega0_rad_s.data(), omega_cmd_rad_s.data());
}

void RotorLag::restart(const RotorGeometry& g, const double* omega0_rad_s, const double* omega_cmd_rad_s) {
  count_ = g.count;
  uniform_ = g.uniform_motors;
  inv_tau_up_ = g.inv_tau_up[0];
  inv_tau_down_ = g.inv_tau_down[0];
  cached_elapsed_s_ = std::numeric_limits<double>::quiet_NaN();
  double *t = target_rad_s_, *o = offset_rad_s_, *u = spinning_up_, *k = inv_tau_;
  switch (count_) {
    case 4: return lagStart<4>(count_, g, omega0_rad_s, omega_cmd_rad_s, t, o, u, k);
    case 6: return lagStart<6>(count_, g, omega0_rad_s, omega_cmd_rad_s, t, o, u, k);
    case 8: return lagStart<8>(count_, g, omega0_rad_s, omega_cmd_rad_s, t, o, u, k);
    default: return lagStart<0>(count_, g, omega0_rad_s, omega_cmd_rad_s, t, o, u, k);
  }
}

RotorArray RotorLag::speedsAfter(double elapsed_s) const {
  RotorArray out(count_);
  speedsAfter(elapsed_s, out.data());
  return out;
}

namespace {

/// RotorLag::speedsAfter with a uniform motor lag, N rotors known at compile time for the common
/// tables (the loop unrolls), else `n`.
template <int N>
void uniformSpeeds(int n, double decay_up, double decay_down, const double* target, const double* offset,
                   const double* spinning_up, double* out) {
  const int count = N > 0 ? N : n;
  for (int i = 0; i < count; ++i) {
    const double decay = spinning_up[i] != 0.0 ? decay_up : decay_down;
    out[i] = target[i] + offset[i] * decay;
  }
}

}  // namespace

void RotorLag::speedsAfter(double elapsed_s, double* out) const {
  const int n = count_;
  if (uniform_) {
    // Two time constants only: two exponentials per call whatever the number of rotors.
    if (!(elapsed_s == cached_elapsed_s_)) {
      cached_decay_up_ = std::exp(-elapsed_s * inv_tau_up_);
      cached_decay_down_ = std::exp(-elapsed_s * inv_tau_down_);
      cached_elapsed_s_ = elapsed_s;
    }
    const double decay_up = cached_decay_up_, decay_down = cached_decay_down_;
    const double *t = target_rad_s_, *o = offset_rad_s_, *u = spinning_up_;
    switch (n) {
      case 4: return uniformSpeeds<4>(n, decay_up, decay_down, t, o, u, out);
      case 6: return uniformSpeeds<6>(n, decay_up, decay_down, t, o, u, out);
      case 8: return uniformSpeeds<8>(n, decay_up, decay_down, t, o, u, out);
      default: return uniformSpeeds<0>(n, decay_up, decay_down, t, o, u, out);
    }
  }
  for (int i = 0; i < n; ++i) out[i] = target_rad_s_[i] + offset_rad_s_[i] * std::exp(-elapsed_s * inv_tau_[i]);
}

void rigidBodyDerivative(const VehicleParams& p, const RotorGeometry& g, const double* x,
                         const RotorArray& omega, const Eigen::Vector3d& wind_W, double* xdot) {
  rigidBodyDerivative(p, g, x, omega.data(), wind_W, xdot);
}

void rigidBodyDerivative(const VehicleParams& p, const RotorGeometry& g, const double* x, const double* omega,
                         const Eigen::Vector3d& wind_W, double* xdot) {
  const double qw = x[sx::kQ], qx = x[sx::kQ + 1], qy = x[sx::kQ + 2], qz = x[sx::kQ + 3];
  const double wx = x[sx::kOmega], wy = x[sx::kOmega + 1], wz = x[sx::kOmega + 2];

  // Rotor forces and the wrench of eq. (1)-(2).
  Wrench w;
  double speed_sum = 0.0;
  rotorWrench(g, omega, w, speed_sum);

  // Body z axis in W: third column of R_WB for q / |q|.
  const double inv_n2 = 1.0 / (qw * qw + qx * qx + qy * qy + qz * qz);
  const Eigen::Vector3d z_B(2.0 * (qx * qz + qw * qy) * inv_n2, 2.0 * (qy * qz - qw * qx) * inv_n2,
                            1.0 - 2.0 * (qx * qx + qy * qy) * inv_n2);

  // Translation: thrust along z_B, gravity, drag against the air-relative velocity.
  const Eigen::Vector3d v_W(x[sx::kV], x[sx::kV + 1], x[sx::kV + 2]);
  const Eigen::Vector3d drag_W = drag(p, v_W - wind_W, z_B, speed_sum);
  Eigen::Vector3d thrust_W = w.thrust_N * z_B;
  if (!g.upright) {
    // Tilted rotors: the force across z_B, along the first two columns of R_WB.
    const Eigen::Vector3d x_B(1.0 - 2.0 * (qy * qy + qz * qz) * inv_n2, 2.0 * (qx * qy + qw * qz) * inv_n2,
                              2.0 * (qx * qz - qw * qy) * inv_n2);
    const Eigen::Vector3d y_B(2.0 * (qx * qy - qw * qz) * inv_n2, 1.0 - 2.0 * (qx * qx + qz * qz) * inv_n2,
                              2.0 * (qy * qz + qw * qx) * inv_n2);
    thrust_W += w.force_xy_B.x() * x_B + w.force_xy_B.y() * y_B;
  }
  const Eigen::Vector3d a_W = (thrust_W + drag_W) / p.mass_kg - Eigen::Vector3d(0.0, 0.0, p.gravity_m_s2);
  for (int i = 0; i < 3; ++i) {
    xdot[sx::kP + i] = x[sx::kV + i];
    xdot[sx::kV + i] = a_W[i];
  }

  // Attitude kinematics: dq/dt = 0.5 q * (0, omega_B), plus a norm-restoring term
  // -k (|q|^2 - 1) q that vanishes on the unit sphere and makes it attracting, so integration
  // error cannot accumulate into a non-unit quaternion between re-normalisations.
  const double restore = -kQuaternionNormGain * (1.0 / inv_n2 - 1.0);
  xdot[sx::kQ] = 0.5 * (-qx * wx - qy * wy - qz * wz) + restore * qw;
  xdot[sx::kQ + 1] = 0.5 * (qw * wx + qy * wz - qz * wy) + restore * qx;
  xdot[sx::kQ + 2] = 0.5 * (qw * wy - qx * wz + qz * wx) + restore * qy;
  xdot[sx::kQ + 3] = 0.5 * (qw * wz + qx * wy - qy * wx) + restore * qz;

  // Euler's equation with a diagonal inertia: I domega = tau - omega x I omega.
  const Eigen::Vector3d& I = p.inertia_kg_m2;
  xdot[sx::kOmega] = (w.torque_B.x() - (wy * I.z() * wz - wz * I.y() * wy)) / I.x();
  xdot[sx::kOmega + 1] = (w.torque_B.y() - (wz * I.x() * wx - wx * I.z() * wz)) / I.y();
  xdot[sx::kOmega + 2] = (w.torque_B.z() - (wx * I.y() * wy - wy * I.x() * wx)) / I.z();
}

StateVector hoverState(const VehicleParams& p, const Eigen::Vector3d& p_W, double yaw_rad) {
  StateVector x = StateVector::Zero(sx::size(p.rotorCount()));
  x.segment<3>(sx::kP) = p_W;
  setQuaternion(x, Eigen::Quaterniond(Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ())));
  x.segment(sx::kRotor, p.rotorCount()) = trimRotorSpeeds(p);
  return x;
}

void normalizeQuaternion(StateVector& x) { x.segment<4>(sx::kQ).normalize(); }

}  // namespace y6sim
