#include "y6sim/model/vehicle.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

namespace y6sim {

RotorGeometry makeGeometry(const VehicleParams& p) {
  RotorGeometry g;
  const int n = p.rotorCount();
  g.count = n;
  g.position_B.resize(3, n);
  g.axis_B.resize(3, n);
  for (RotorArray* a : {&g.spin, &g.efficiency, &g.k_f, &g.torque_per_thrust_m, &g.thrust_per_speed2, &g.yaw_per_thrust_m, &g.omega_min_rad_s, &g.omega_max_rad_s,
                        &g.tau_up_s, &g.tau_down_s, &g.inv_tau_up, &g.inv_tau_down}) {
    a->resize(n);
  }
  for (int i = 0; i < n; ++i) {
    const Rotor& r = p.rotors[static_cast<std::size_t>(i)];
    g.position_B.col(i) = r.position_B_m;
    g.axis_B.col(i) = r.axis_B;
    g.spin[i] = r.spin;
    g.efficiency[i] = r.efficiency;
    g.k_f[i] = r.k_f;
    g.torque_per_thrust_m[i] = r.k_tau / r.k_f;
    g.thrust_per_speed2[i] = r.k_f * r.efficiency;
    g.yaw_per_thrust_m[i] = r.spin * g.torque_per_thrust_m[i];
    g.omega_min_rad_s[i] = r.omega_min_rad_s;
    g.omega_max_rad_s[i] = r.omega_max_rad_s;
    g.tau_up_s[i] = r.tau_up_s;
    g.tau_down_s[i] = r.tau_down_s;
    g.inv_tau_up[i] = 1.0 / r.tau_up_s;
    g.inv_tau_down[i] = 1.0 / r.tau_down_s;
    g.upright = g.upright && r.axis_B == Eigen::Vector3d::UnitZ();
    g.uniform_motors = g.uniform_motors && r.tau_up_s == p.rotors[0].tau_up_s && r.tau_down_s == p.rotors[0].tau_down_s;
  }
  return g;
}

EffectivenessMatrix effectivenessMatrix(const RotorGeometry& g) {
  EffectivenessMatrix B(4, g.count);
  for (int i = 0; i < g.count; ++i) {
    const Eigen::Vector3d a = g.axis_B.col(i);
    const Eigen::Vector3d torque = g.position_B.col(i).cross(a) + g.spin[i] * g.torque_per_thrust_m[i] * a;
    B.col(i) << a.z(), torque;
  }
  return B;
}

AllocationMatrix allocationMatrix(const EffectivenessMatrix& B) {
  const Eigen::Matrix4d BBt = B * B.transpose();
  return B.transpose() * BBt.ldlt().solve(Eigen::Matrix4d::Identity());
}

std::string uncontrollableAxes(const EffectivenessMatrix& B) {
  // Each row scaled to unit norm, so that a torque row (N m per N, metres) and the thrust row
  // (dimensionless) are compared on one scale; a zero row is uncontrollable outright.
  static const char* const kAxes[4] = {"thrust (force along z_B)", "roll torque (tau_x)", "pitch torque (tau_y)",
                                       "yaw torque (tau_z)"};
  EffectivenessMatrix S = B;
  for (int r = 0; r < 4; ++r) {
    const double n = S.row(r).norm();
    if (!(n > 0.0)) return kAxes[r];
    S.row(r) /= n;
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(Eigen::MatrixXd(S), Eigen::ComputeFullU);
  const Eigen::Vector4d sv = svd.singularValues().head<4>();
  if (sv[3] > 1e-9 * sv[0]) return {};
  // The left singular vector of the smallest singular value: the wrench direction no rotor
  // thrust reaches. Name the axes it is made of.
  const Eigen::Vector4d dir = svd.matrixU().col(3);
  std::string names;
  int count = 0;
  for (int r = 0; r < 4; ++r) {
    if (std::abs(dir[r]) < 1e-6) continue;
    names += (count ? " and " : "") + std::string(kAxes[r]);
    ++count;
  }
  return count == 1 ? names : "a combination of " + names;
}

RotorArray trimRotorSpeeds(const VehicleParams& p) {
  const RotorGeometry g = makeGeometry(p);
  const AllocationMatrix P = allocationMatrix(effectivenessMatrix(g));
  const double weight = p.mass_kg * p.gravity_m_s2;
  RotorArray w(g.count);
  for (int i = 0; i < g.count; ++i) w[i] = std::sqrt(std::max(weight * P(i, 0), 0.0) / (g.efficiency[i] * g.k_f[i]));
  return w;
}

}  // namespace y6sim
