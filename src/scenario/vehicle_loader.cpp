// The `vehicle:` block (docs/models.md, "Default vehicle" and the validation rules).
#include "y6sim/scenario/loaders.hpp"
#include "y6sim/scenario/scenario.hpp"

#include <cmath>

#include "y6sim/model/airframe.hpp"
#include "y6sim/model/mixer.hpp"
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
      const bool from_set = isCommandLineOrigin(origin);
      if (set_only ? !from_set : (from_set || origin != m.file() || origin == motor_file)) continue;
      // The value node of `key` (one level of nesting at most: motor.x, airframe.x).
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

/// The rotor values that may be given once at the vehicle level and per rotor (NaN: not given).
struct SharedRotorValues {
  double k_f = std::nan(""), k_tau = std::nan("");
  double tau_up_s = std::nan(""), tau_down_s = std::nan("");
  double omega_min_rad_s = std::nan(""), omega_max_rad_s = std::nan("");
};

/// `key` of a rotor: its own value, else the shared one, else an error naming both places.
double rotorValue(ConfigMap& r, const std::string& key, double shared, bool non_negative, const std::string& shared_key) {
  if (r.has(key) || std::isnan(shared)) {
    if (!r.has(key)) r.fail(key, "required: give it for this rotor or once as vehicle." + shared_key);
    return non_negative ? r.nonNegative(key) : r.positive(key);
  }
  return shared;
}

/// omega_max above omega_min, reported at `key` (one of the two).
void checkMotorRange(ConfigMap& m, const std::string& key, double omega_min, double omega_max) {
  if (omega_max > omega_min) return;
  if (key == "omega_max_rad_s") {
    m.fail(key, "must exceed omega_min_rad_s (" + numberText(omega_min) + ")", numberText(omega_max));
  }
  m.fail(key, "must be below omega_max_rad_s (" + numberText(omega_max) + ")", numberText(omega_min));
}

std::vector<Rotor> loadRotorTable(ConfigMap& m, const SharedRotorValues& sh) {
  std::vector<ConfigMap> items = m.mapList("rotors");
  if (items.size() < static_cast<std::size_t>(kMinRotors) || items.size() > static_cast<std::size_t>(kMaxRotors)) {
    m.fail("rotors", "must list from " + std::to_string(kMinRotors) + " to " + std::to_string(kMaxRotors) + " rotors",
           std::to_string(items.size()));
  }
  std::vector<Rotor> rotors;
  for (std::size_t i = 0; i < items.size(); ++i) {
    ConfigMap& r = items[i];
    Rotor rot;
    rot.position_B_m = r.vec3("position_m");
    rot.axis_B = r.vec3("axis", Eigen::Vector3d::UnitZ());
    const double norm = rot.axis_B.norm();
    if (!(std::abs(norm - 1.0) <= 1e-6)) {
      r.fail("axis", "must be a unit vector (norm 1 within 1e-6)", "norm " + numberText(norm));
    }
    if (rot.axis_B != Eigen::Vector3d::UnitZ()) rot.axis_B /= norm;
    rot.spin = r.choice("direction", {"cw", "ccw"}) == "cw" ? 1.0 : -1.0;
    rot.k_f = rotorValue(r, "k_f", sh.k_f, false, "k_f");
    rot.k_tau = rotorValue(r, "k_tau", sh.k_tau, false, "k_tau");
    rot.efficiency = r.positive("efficiency", 1.0);
    if (rot.efficiency > 1.0) r.fail("efficiency", "must be in (0, 1]", numberText(rot.efficiency));
    rot.tau_up_s = rotorValue(r, "tau_up_s", sh.tau_up_s, false, "motor.tau_up_s");
    rot.tau_down_s = rotorValue(r, "tau_down_s", sh.tau_down_s, false, "motor.tau_down_s");
    rot.omega_min_rad_s = rotorValue(r, "omega_min_rad_s", sh.omega_min_rad_s, true, "motor.omega_min_rad_s");
    rot.omega_max_rad_s = rotorValue(r, "omega_max_rad_s", sh.omega_max_rad_s, false, "motor.omega_max_rad_s");
    if (r.has("omega_max_rad_s") || r.has("omega_min_rad_s")) {
      checkMotorRange(r, r.has("omega_max_rad_s") ? "omega_max_rad_s" : "omega_min_rad_s", rot.omega_min_rad_s,
                      rot.omega_max_rad_s);
    }
    r.finish();
    // Two rotors may share a point only as a coaxial pair: the same axis, opposite directions.
    for (std::size_t j = 0; j < rotors.size(); ++j) {
      if ((rotors[j].position_B_m - rot.position_B_m).norm() > 1e-9) continue;
      int at_point = 0;
      for (const Rotor& o : rotors) at_point += (o.position_B_m - rot.position_B_m).norm() <= 1e-9 ? 1 : 0;
      const bool pair = at_point == 1 && (rotors[j].axis_B - rot.axis_B).norm() <= 1e-9 && rotors[j].spin != rot.spin;
      if (!pair) {
        r.fail("position_m",
               "rotor " + std::to_string(i + 1) + " is at the point of rotor " + std::to_string(j + 1) +
                   ": only a coaxial pair (two rotors, same axis, opposite directions) may share a point",
               "[" + numberText(rot.position_B_m.x()) + ", " + numberText(rot.position_B_m.y()) + ", " +
                   numberText(rot.position_B_m.z()) + "]");
      }
    }
    rotors.push_back(rot);
  }
  return rotors;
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
  p.gravity_m_s2 = m.positive("gravity_m_s2", 9.80665);
  const bool preset = m.has("airframe");
  if (preset == m.has("rotors")) {
    m.fail(preset ? "rotors" : "airframe", preset ? "give either airframe: (a preset) or rotors: (a table), not both"
                                                   : "required: airframe: {preset: ...} or a rotors: table");
  }
  // Shared rotor values: required for a preset, defaults of every rotor for a table.
  SharedRotorValues sh;
  if (preset || m.has("k_f")) sh.k_f = m.positive("k_f");
  if (preset || m.has("k_tau")) sh.k_tau = m.positive("k_tau");
  if (preset || m.has("motor")) {
    ConfigMap mo = m.map("motor");
    if (preset || mo.has("tau_up_s")) sh.tau_up_s = mo.positive("tau_up_s");
    if (preset || mo.has("tau_down_s")) sh.tau_down_s = mo.positive("tau_down_s");
    if (preset || mo.has("omega_min_rad_s")) sh.omega_min_rad_s = mo.nonNegative("omega_min_rad_s");
    if (preset || mo.has("omega_max_rad_s")) sh.omega_max_rad_s = mo.positive("omega_max_rad_s");
    if (!std::isnan(sh.omega_max_rad_s)) {
      checkMotorRange(mo, "omega_max_rad_s", std::isnan(sh.omega_min_rad_s) ? 0.0 : sh.omega_min_rad_s, sh.omega_max_rad_s);
    }
    mo.finish();
  }
  if (preset) {
    ConfigMap a = m.map("airframe");
    std::vector<std::string> names;
    for (const AirframePreset& ap : airframePresets()) names.push_back(ap.name);
    const AirframePreset& ap = *findAirframePreset(a.choice("preset", names));
    const double arm = a.positive("arm_length_m");
    // Required by a preset with coaxial pairs; a preset without them ignores it, so that a
    // scenario can switch the preset of an included vehicle (docs/models.md, "Airframe presets").
    double eta = 1.0;
    if (ap.coaxial || a.has("lower_efficiency")) {
      eta = a.positive("lower_efficiency");
      if (eta > 1.0) a.fail("lower_efficiency", "must be in (0, 1]", numberText(eta));
    }
    a.finish();
    Rotor shared;
    shared.k_f = sh.k_f;
    shared.k_tau = sh.k_tau;
    shared.tau_up_s = sh.tau_up_s;
    shared.tau_down_s = sh.tau_down_s;
    shared.omega_min_rad_s = sh.omega_min_rad_s;
    shared.omega_max_rad_s = sh.omega_max_rad_s;
    p.airframe = ap.name;
    p.rotors = expandAirframe(ap, arm, eta, shared);
  } else {
    p.rotors = loadRotorTable(m, sh);
  }
  {
    ConfigMap d = m.map("drag");
    p.rotor_drag = d.nonNegative("rotor_drag");
    p.body_cd_area_m2 = d.nonNegative("body_cd_area_m2");
    p.air_density_kg_m3 = d.positive("air_density_kg_m3", 1.225);
    d.finish();
  }
  m.finish();

  // Full control authority: thrust and the three torques (rank 4 of the effectiveness matrix).
  const std::string missing = uncontrollableAxes(effectivenessMatrix(makeGeometry(p)));
  if (!missing.empty()) {
    m.fail(preset ? "airframe" : "rotors", "the rotor table cannot control " + missing +
                                                " (the effectiveness matrix has rank below 4)");
  }

  // Feasibility: the vehicle must hover with zero torques, and hold 45 deg of tilt at constant
  // altitude (m g / cos 45 deg) within the thrust limit with zero torques.
  const Mixer mixer(p);
  const double weight = p.mass_kg * p.gravity_m_s2;
  const double t_max = mixer.thrustLimit();
  std::vector<std::pair<std::string, double>> thrust_inputs = {{"mass_kg", p.mass_kg}, {"gravity_m_s2", p.gravity_m_s2}};
  if (!std::isnan(sh.k_f)) thrust_inputs.push_back({"k_f", sh.k_f});
  for (const Rotor& r : p.rotors) {
    if (r.coaxial_lower) {
      thrust_inputs.push_back({"airframe.lower_efficiency", r.efficiency});
      break;
    }
  }
  if (!std::isnan(sh.omega_max_rad_s)) thrust_inputs.push_back({"motor.omega_max_rad_s", sh.omega_max_rad_s});
  const std::string omega_max_text = "omega_max_rad_s " + numberText(p.rotors[0].omega_max_rad_s);
  if (t_max <= weight) {
    failFeasibility(m, thrust_inputs,
                    "vehicle cannot hover: thrust limit with zero torques " + numberText(t_max) +
                        " N is not above the weight " + numberText(weight) + " N",
                    omega_max_text);
  }
  const double needed = weight / std::cos(M_PI / 4.0);
  if (t_max < needed) {
    failFeasibility(m, thrust_inputs,
                    "thrust limit with zero torques " + numberText(t_max) + " N cannot hold 45 deg tilt (needs " +
                        numberText(needed) + " N)",
                    omega_max_text);
  }
  const RotorArray trim = trimRotorSpeeds(p);
  for (int i = 0; i < p.rotorCount(); ++i) {
    const Rotor& r = p.rotors[static_cast<std::size_t>(i)];
    if (trim[i] > r.omega_min_rad_s) continue;
    std::vector<std::pair<std::string, double>> keys = {{"mass_kg", p.mass_kg}, {"gravity_m_s2", p.gravity_m_s2}};
    if (!std::isnan(sh.k_f)) keys.push_back({"k_f", sh.k_f});
    if (!std::isnan(sh.omega_min_rad_s)) keys.push_back({"motor.omega_min_rad_s", sh.omega_min_rad_s});
    failFeasibility(m, keys,
                    "omega_min_rad_s is not below the hover speed of rotor " + std::to_string(i + 1) + " (" +
                        numberText(trim[i]) + " rad/s)",
                    numberText(r.omega_min_rad_s));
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
