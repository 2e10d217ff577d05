// The `vehicle:` block (docs/models.md, "Default vehicle" and the validation rules).
#include "y6sim/scenario/loaders.hpp"
#include "y6sim/scenario/scenario.hpp"

#include <cmath>
#include <string>
#include <utility>
#include <vector>

namespace y6sim {

namespace {

/// Fails a feasibility check of the vehicle as a whole (`what`, reported at `motor` with `got`),
/// unless one of its inputs `keys` (paths below `vehicle`) was changed over the file that holds
/// the motor block: a --set first, then the scenario's own file. That input is blamed instead.
/// `keys` pairs each input with the value it was read as (a draw, when it is a distribution).
[[noreturn]] void failFeasibility(const ConfigMap& m, const std::vector<std::pair<std::string, double>>& keys,
                                  const std::string& what, const std::string& got) {
  const std::string& motor_file = m.fileOf(m.keyPath("motor.omega_max_rad_s"));
  for (const bool set_only : {true, false}) {
    for (const auto& [key, read] : keys) {
      const std::string& origin = m.fileOf(m.keyPath(key));
      const bool from_set = origin.rfind("--set ", 0) == 0;
      if (set_only ? !from_set : (from_set || origin != m.file() || origin == motor_file)) continue;
      // The value node of `key` (one level of nesting at most: motor.x, coaxial.x).
      const std::size_t dot = key.find('.');
      const YAML::Node block = dot == std::string::npos ? m.peek(key) : m.peek(key.substr(0, dot));
      if (!block.IsDefined()) continue;
      const YAML::Node value = dot == std::string::npos ? block : (block.IsMap() ? block[key.substr(dot + 1)] : YAML::Node());
      if (!value.IsDefined() || value.IsNull()) continue;
      m.failAt(value, key, what, value.IsMap() ? numberText(read) : describeNode(value));
    }
  }
  m.fail("motor", what, got);
}

}  // namespace

VehicleParams loadVehicle(ConfigMap& m) {
  VehicleParams p;
  p.mass_kg = m.positive("mass_kg");
  p.inertia_kg_m2 = m.vec3("inertia_kg_m2");
  for (int i = 0; i < 3; ++i) {
    if (!(p.inertia_kg_m2[i] > 0.0)) m.fail("inertia_kg_m2", "every principal inertia must be positive", numberText(p.inertia_kg_m2[i]));
  }
  // Principal moments of a rigid body obey the triangle inequality.
  const Eigen::Vector3d& I = p.inertia_kg_m2;
  if (I[0] + I[1] < I[2] || I[1] + I[2] < I[0] || I[0] + I[2] < I[1]) {
    m.fail("inertia_kg_m2", "violates the triangle inequality of principal moments",
           "[" + numberText(I[0]) + ", " + numberText(I[1]) + ", " + numberText(I[2]) + "]");
  }
  p.arm_length_m = m.positive("arm_length_m");
  p.gravity_m_s2 = m.positive("gravity_m_s2", 9.80665);
  p.k_f = m.positive("k_f");
  p.k_tau = m.positive("k_tau");
  {
    ConfigMap c = m.map("coaxial");
    p.lower_efficiency = c.positive("lower_efficiency");
    if (p.lower_efficiency > 1.0) c.fail("lower_efficiency", "must be in (0, 1]", numberText(p.lower_efficiency));
    c.finish();
  }
  {
    ConfigMap mo = m.map("motor");
    p.tau_up_s = mo.positive("tau_up_s");
    p.tau_down_s = mo.positive("tau_down_s");
    p.omega_min_rad_s = mo.nonNegative("omega_min_rad_s");
    p.omega_max_rad_s = mo.positive("omega_max_rad_s");
    if (p.omega_max_rad_s <= p.omega_min_rad_s) {
      mo.fail("omega_max_rad_s", "must exceed omega_min_rad_s (" + numberText(p.omega_min_rad_s) + ")",
              numberText(p.omega_max_rad_s));
    }
    mo.finish();
  }
  {
    ConfigMap d = m.map("drag");
    p.rotor_drag = d.nonNegative("rotor_drag");
    p.body_cd_area_m2 = d.nonNegative("body_cd_area_m2");
    p.air_density_kg_m3 = d.positive("air_density_kg_m3", 1.225);
    d.finish();
  }
  m.finish();

  // Feasibility: the vehicle must hover with yaw balanced, and hold 45 deg of tilt at constant
  // altitude (m g / cos 45 deg) within the yaw-balanced thrust limit.
  const double weight = p.mass_kg * p.gravity_m_s2;
  const double t_max = yawBalancedThrustLimit(p);
  const std::vector<std::pair<std::string, double>> thrust_inputs = {
      {"mass_kg", p.mass_kg}, {"gravity_m_s2", p.gravity_m_s2}, {"k_f", p.k_f},
      {"coaxial.lower_efficiency", p.lower_efficiency}, {"motor.omega_max_rad_s", p.omega_max_rad_s}};
  if (t_max <= weight) {
    failFeasibility(m, thrust_inputs,
                    "vehicle cannot hover: yaw-balanced thrust limit 6 eta K_F Omega_max^2 = " + numberText(t_max) +
                        " N is not above the weight " + numberText(weight) + " N",
                    "omega_max_rad_s " + numberText(p.omega_max_rad_s));
  }
  const double needed = weight / std::cos(M_PI / 4.0);
  if (t_max < needed) {
    failFeasibility(m, thrust_inputs,
                    "yaw-balanced thrust limit " + numberText(t_max) + " N cannot hold 45 deg tilt (needs " +
                        numberText(needed) + " N)",
                    "omega_max_rad_s " + numberText(p.omega_max_rad_s));
  }
  const double hover_top = std::sqrt(weight / (6.0 * p.k_f));
  if (hover_top <= p.omega_min_rad_s) {
    failFeasibility(m,
                    {{"mass_kg", p.mass_kg}, {"gravity_m_s2", p.gravity_m_s2}, {"k_f", p.k_f},
                     {"motor.omega_min_rad_s", p.omega_min_rad_s}},
                    "omega_min_rad_s is not below the hover speed of the top rotors (" + numberText(hover_top) + " rad/s)",
                    numberText(p.omega_min_rad_s));
  }
  return p;
}

VehicleParams loadVehicleFile(const std::string& path) {
  const MergedYaml merged = loadMergedYaml(path);
  bool vehicle_only = true;
  for (const auto& kv : merged.root) vehicle_only = vehicle_only && kv.first.Scalar() == "vehicle";
  // A scenario or fragment is checked whole, as `validate` would, before its vehicle is read.
  if (!vehicle_only) validateFile(path);
  ConfigMap root(merged.root, path, "", merged.origins);
  ConfigMap v = root.map("vehicle");
  VehicleParams p = loadVehicle(v);
  if (vehicle_only) root.finish();
  return p;
}

}  // namespace y6sim
