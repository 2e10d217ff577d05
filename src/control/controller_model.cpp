#include "y6sim/control/controller_model.hpp"

#include <algorithm>
#include <cmath>

#include "y6sim/control/loaders.hpp"
#include "y6sim/model/units.hpp"

namespace y6sim {

ControllerModel nominalControllerModel(const VehicleParams& v) {
  ControllerModel m;
  m.mass_kg = v.mass_kg;
  for (const Rotor& r : v.rotors) {
    if (r.coaxial_lower) m.lower_efficiency = r.efficiency;
  }
  return m;
}

SetpointOptions loadSetpointOptions(ConfigMap& block, const SetpointOptions& fallback) {
  SetpointOptions s = fallback;
  const std::string current = toString(fallback.feedforward);
  const std::string f = block.choice("feedforward", {"reference", "none", "differentiated"}, current);
  s.feedforward = f == "reference" ? Feedforward::kReference : f == "none" ? Feedforward::kNone : Feedforward::kDifferentiated;
  if (block.has("feedforward_cutoff_hz") && s.feedforward != Feedforward::kDifferentiated) {
    block.failConflict("feedforward_cutoff_hz", "feedforward", "only used with feedforward: differentiated");
  }
  s.cutoff_hz = block.positive("feedforward_cutoff_hz", s.cutoff_hz);
  s.doubled_velocity = block.choice("authors_odometry", {"as_measured", "doubled_velocity"},
                                    fallback.doubled_velocity ? "doubled_velocity" : "as_measured") == "doubled_velocity";
  return s;
}

ControllerModel loadControllerModel(ConfigMap& m, const ControllerModel& base, bool top_level) {
  ControllerModel c = base;
  if (m.has("knows") && !top_level) {
    m.fail("knows", "is a property of the scenario: give it in the top-level controller_model block", describeNode(m.peek("knows")));
  }
  c.knows_truth = m.choice("knows", {"nominal", "truth"}, base.knows_truth ? "truth" : "nominal") == "truth";
  c.mass_kg = m.positive("mass_kg", base.mass_kg);
  c.k_f_scale = m.positive("k_f_scale", base.k_f_scale);
  if (m.has("lower_efficiency")) {
    if (!base.lower_efficiency) {
      m.fail("lower_efficiency", "only for an airframe preset with coaxial pairs (y6, x8); a rotor table gives each rotor's efficiency");
    }
    c.lower_efficiency = m.inRange("lower_efficiency", 1e-3, 1.0, *base.lower_efficiency);
  }
  if (m.has("hover_thrust_N") || base.hover_thrust_N) {
    c.hover_thrust_N = m.positive("hover_thrust_N", base.hover_thrust_N.value_or(0.0));
  }
  const std::string mapping =
      m.choice("mapping", {"shared", "authors"}, base.mapping == AttitudeMapping::kAuthors ? "authors" : "shared");
  c.mapping = mapping == "authors" ? AttitudeMapping::kAuthors : AttitudeMapping::kShared;
  for (const char* k : {"authors_thrust_multiplier", "authors_full_throttle_N", "authors_tilt_max_deg"}) {
    if (m.has(k) && c.mapping != AttitudeMapping::kAuthors) m.failConflict(k, "mapping", "only used with mapping: authors");
  }
  c.authors_thrust_multiplier = m.inRange("authors_thrust_multiplier", 1.0, 100.0, base.authors_thrust_multiplier);
  if (m.has("authors_full_throttle_N") || base.authors_full_throttle_N) {
    c.authors_full_throttle_N = m.positive("authors_full_throttle_N", base.authors_full_throttle_N.value_or(0.0));
  }
  c.authors_tilt_max_deg = m.inRange("authors_tilt_max_deg", 1.0, 89.0, base.authors_tilt_max_deg);
  m.finish();
  return c;
}

VehicleParams modelVehicle(const VehicleParams& nominal, const ControllerModel& model) {
  VehicleParams v = nominal;
  v.mass_kg = model.mass_kg;
  for (Rotor& r : v.rotors) {
    r.k_f = r.k_f * model.k_f_scale;
    if (r.coaxial_lower && model.lower_efficiency) r.efficiency = *model.lower_efficiency;
  }
  return v;
}

AttitudeThrustSetpoint authorsAccelerationToAttitude(const Eigen::Vector3d& a_des_W, double yaw_rad,
                                                     const ControllerContext& ctx, const ControllerModel& model) {
  AttitudeThrustSetpoint sp;
  sp.a_des_W = a_des_W;
  // Their attitude command: roll input -u_y, pitch input u_x, each bounded to +-MAX_RP = pi,
  // rotated into the heading frame and divided by pi, then clipped at the tilt limit.
  const double roll_in = std::clamp(-a_des_W.y(), -M_PI, M_PI);
  const double pitch_in = std::clamp(a_des_W.x(), -M_PI, M_PI);
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  const double lim = model.authors_tilt_max_deg * kDegToRad;
  const double roll_raw = (c * roll_in + s * pitch_in) / kAuthorsAngleScale_rad;
  const double pitch_raw = (c * pitch_in - s * roll_in) / kAuthorsAngleScale_rad;
  const double roll = std::clamp(roll_raw, -lim, lim);
  const double pitch = std::clamp(pitch_raw, -lim, lim);
  sp.tilt_limited = roll != roll_raw || pitch != pitch_raw;
  sp.q_sp_WB = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
               Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX());
  // Their throttle, then newtons through the full-throttle thrust.
  const double hover_N = ctx.mass_kg * ctx.gravity_m_s2;
  const double full_N = model.authors_full_throttle_N.value_or(model.authors_thrust_multiplier * hover_N);
  const double hover_throttle = hover_N / (model.authors_thrust_multiplier * hover_N);
  const double u_z = std::clamp(a_des_W.z(), -kAuthorsMaxUz, kAuthorsMaxUz);
  const double throttle_raw =
      (hover_throttle + u_z * kAuthorsThrottlePerAccel) * (1.0 / std::cos(roll) + 1.0 / std::cos(pitch) - 1.0);
  const double throttle = std::clamp(throttle_raw, 0.0, 1.0);
  const double wanted = throttle * full_N;
  sp.thrust_N = std::clamp(wanted, ctx.thrust_min_N, ctx.thrust_max_N);
  sp.thrust_limited = throttle != throttle_raw || sp.thrust_N != wanted || u_z != a_des_W.z();
  const Eigen::Vector3d z_B = sp.q_sp_WB * Eigen::Vector3d::UnitZ();
  sp.a_produced_W = sp.thrust_N / ctx.mass_kg * z_B - ctx.gravity_m_s2 * Eigen::Vector3d::UnitZ();
  return sp;
}

const char* toString(Feedforward f) {
  switch (f) {
    case Feedforward::kReference: return "reference";
    case Feedforward::kNone: return "none";
    case Feedforward::kDifferentiated: return "differentiated";
  }
  return "?";
}

const char* toString(AttitudeMapping m) { return m == AttitudeMapping::kAuthors ? "authors" : "shared"; }

}  // namespace y6sim
