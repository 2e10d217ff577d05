#include "y6sim/scenario/feasibility.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "y6sim/model/mixer.hpp"
#include "y6sim/model/number_format.hpp"
#include "y6sim/control/controller.hpp"
#include "y6sim/model/units.hpp"

namespace y6sim {
namespace {

/// Keeps the largest value seen and its time.
struct Peak {
  double value = -std::numeric_limits<double>::infinity();
  double t_s = 0.0;
  void see(double v, double t) {
    if (v > value) value = v, t_s = t;
  }
};

/// The squared rotor speeds -> wrench map, as a 4 x N matrix (rows T, tau_x, tau_y, tau_z).
EffectivenessMatrix wrenchMap(const Mixer& mixer) {
  const int n = mixer.geometry().count;
  EffectivenessMatrix m(4, n);
  for (int i = 0; i < n; ++i) {
    RotorArray w = RotorArray::Zero(n);
    w[i] = 1.0;  // Omega_i = 1 rad/s: the wrench per unit of Omega_i^2
    const Wrench f = mixer.forward(w);
    m.col(i) << f.thrust_N, f.torque_B;
  }
  return m;
}

}  // namespace

bool FeasibilityReport::feasible() const {
  for (const auto& i : items) {
    if (!i.ok) return false;
  }
  return true;
}

std::string FeasibilityReport::firstViolation() const {
  for (const auto& i : items) {
    if (i.ok) continue;
    std::ostringstream o;
    o << i.name << " " << numberText(i.peak) << " " << i.unit << " at t = " << numberText(i.t_s) << " s exceeds "
      << numberText(i.limit) << " " << i.unit;
    return o.str();
  }
  return "";
}

FeasibilityReport checkFeasibility(const Trajectory& traj, const VehicleParams& p, const FeasibilityLimits& limits) {
  const double g = p.gravity_m_s2;
  const Eigen::Vector3d z_W = Eigen::Vector3d::UnitZ();
  const RotorArray trim = trimRotorSpeeds(p);
  const double omega_sum = trim.sum();
  const Mixer mixer(p);
  const RotorGeometry& geometry = mixer.geometry();
  const EffectivenessMatrix map = wrenchMap(mixer);
  // Minimum-norm squared speeds: Omega^2 = M^T (M M^T)^-1 w.
  const AllocationMatrix alloc = map.transpose() * (map * map.transpose()).inverse();
  const Eigen::Vector3d J = p.inertia_kg_m2;
  Peak speed, accel, tilt, thrust, jerk;
  // The rotor speed nearest its own limit (rotors may differ): its speed, limit and time.
  double rotor_ratio = -1.0, rotor_peak = 0.0, rotor_limit = 0.0, rotor_t = 0.0;
  double rotor_min = std::numeric_limits<double>::infinity(), rotor_min_t = 0.0, rotor_min_limit = 0.0;
  const double dt = std::max(1.0 / limits.rate_hz, traj.duration_s() / limits.max_samples);
  const auto n = static_cast<long>(std::ceil(traj.duration_s() / dt));
  Eigen::Vector3d omega_prev = Eigen::Vector3d::Zero();
  double yaw_prev = traj.sample(0.0).yaw_rad;
  std::size_t yaw_steps = 0;
  bool after_step = false;
  for (long k = 0; k <= n; ++k) {
    const double t = std::min(traj.duration_s(), k * dt);
    const ReferenceSample r = traj.sample(t);
    speed.see(r.v_W.norm(), t);
    accel.see(r.a_W.norm(), t);
    jerk.see(r.j_W.norm(), t);
    // Thrust per unit mass the reference needs, with the drag of still air (file comment).
    const Eigen::Vector3d body_drag = -0.5 * p.air_density_kg_m3 * p.body_cd_area_m2 * r.v_W.norm() * r.v_W;
    Eigen::Vector3d f = r.a_W + g * z_W - body_drag / p.mass_kg;
    for (int it = 0; it < 2; ++it) {  // the rotor drag depends on the thrust axis
      const Eigen::Vector3d zb = f.normalized();
      const Eigen::Vector3d v_perp = r.v_W - r.v_W.dot(zb) * zb;
      f = r.a_W + g * z_W - (body_drag - omega_sum * p.rotor_drag * v_perp) / p.mass_kg;
    }
    const double fn = f.norm();
    const Eigen::Vector3d z_B = f / fn;
    tilt.see(std::acos(std::clamp(z_B.z(), -1.0, 1.0)) * kRadToDeg, t);
    const double T = p.mass_kg * fn;
    thrust.see(T, t);
    // Angular velocity from the jerk and the yaw rate; its rate by a backward difference.
    const Eigen::Vector3d dz = (r.j_W - z_B.dot(r.j_W) * z_B) / fn;
    double dyaw = k == 0 ? 0.0 : r.yaw_rad - yaw_prev;
    dyaw = std::remainder(dyaw, 2.0 * M_PI);
    yaw_prev = r.yaw_rad;
    const bool yaw_step = std::abs(dyaw) > kYawStepRate_rad_s * dt;
    if (yaw_step) ++yaw_steps;
    const Eigen::Vector3d omega_W = z_B.cross(dz) + (k == 0 || yaw_step ? 0.0 : dyaw / dt) * z_B;
    const Eigen::Quaterniond q = attitudeFromBodyZ(z_B, r.yaw_rad);
    const Eigen::Vector3d omega_B = q.conjugate() * omega_W;
    // No rate across a yaw step (the heading, and so omega_B's frame, jumps there).
    const Eigen::Vector3d domega =
        k == 0 || yaw_step || after_step ? Eigen::Vector3d::Zero() : Eigen::Vector3d((omega_B - omega_prev) / dt);
    after_step = yaw_step;
    omega_prev = omega_B;
    const Eigen::Vector3d tau = J.cwiseProduct(domega) + omega_B.cross(J.cwiseProduct(omega_B));
    Eigen::Vector4d w;
    w << T, tau;
    const RotorArray sq = alloc * w;
    for (int i = 0; i < geometry.count; ++i) {
      const double om = std::sqrt(std::max(0.0, sq[i]));
      if (om / geometry.omega_max_rad_s[i] > rotor_ratio) {
        rotor_ratio = om / geometry.omega_max_rad_s[i];
        rotor_peak = om, rotor_limit = geometry.omega_max_rad_s[i], rotor_t = t;
      }
      if (om < rotor_min) rotor_min = om, rotor_min_t = t, rotor_min_limit = geometry.omega_min_rad_s[i];
    }
  }
  const double nan = std::nan("");
  FeasibilityReport out;
  out.corners = traj.corners().size();
  out.yaw_steps = yaw_steps;
  out.items.push_back({"speed", "m/s", speed.value, speed.t_s, nan, true});
  out.items.push_back({"acceleration", "m/s^2", accel.value, accel.t_s, nan, true});
  out.items.push_back({"jerk", "m/s^3", jerk.value, jerk.t_s, nan, true});
  out.items.push_back({"tilt", "deg", tilt.value, tilt.t_s, limits.tilt_max_deg, tilt.value <= limits.tilt_max_deg});
  const double t_max = mixer.thrustLimit();
  out.items.push_back({"thrust", "N", thrust.value, thrust.t_s, t_max, thrust.value <= t_max});
  out.items.push_back({"rotor_speed", "rad/s", rotor_peak, rotor_t, rotor_limit, rotor_peak <= rotor_limit});
  out.items.push_back({"rotor_speed_min", "rad/s", rotor_min, rotor_min_t, rotor_min_limit, true});
  return out;
}

}  // namespace y6sim
