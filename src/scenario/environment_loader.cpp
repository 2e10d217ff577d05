// The `wind:` block (docs/environment.md, section 1).
#include "y6sim/scenario/loaders.hpp"

#include <string>
#include <vector>

namespace y6sim {
namespace {

/// Keys that belong to one setting only: giving them otherwise is an error, not a silent no-op.
/// `when` is "setting_key: value"; a setting changed by `--set` is what the error blames.
void rejectUnless(ConfigMap& m, bool allowed, const std::vector<std::string>& keys, const std::string& when) {
  if (allowed) return;
  for (const auto& k : keys) {
    if (m.has(k)) m.failConflict(k, when.substr(0, when.find(':')), "is only used with " + when);
  }
}

}  // namespace

WindParams loadWind(ConfigMap& m, double default_turbulence_altitude_m) {
  WindParams p;
  p.speed_m_s = m.nonNegative("speed_m_s", p.speed_m_s);
  p.direction_from_deg = m.number("direction_from_deg", p.direction_from_deg);

  const std::string profile = m.choice("profile", {"uniform", "power", "log"}, "uniform");
  p.profile = profile == "power" ? WindProfile::kPower : profile == "log" ? WindProfile::kLog : WindProfile::kUniform;
  rejectUnless(m, p.profile != WindProfile::kUniform, {"reference_height_m"}, "profile: power or log");
  rejectUnless(m, p.profile == WindProfile::kPower, {"power_exponent"}, "profile: power");
  rejectUnless(m, p.profile == WindProfile::kLog, {"roughness_length_m"}, "profile: log");
  p.reference_height_m = m.positive("reference_height_m", p.reference_height_m);
  p.power_exponent = m.inRange("power_exponent", 0.0, 1.0, p.power_exponent);
  p.roughness_length_m = m.positive("roughness_length_m", p.roughness_length_m);
  if (p.profile == WindProfile::kLog && p.roughness_length_m >= p.reference_height_m) {
    m.fail("roughness_length_m", "must be below reference_height_m (" + numberText(p.reference_height_m) + " m)",
           numberText(p.roughness_length_m));
  }

  const std::string turbulence = m.choice("turbulence", {"none", "dryden"}, "none");
  p.turbulence = turbulence == "dryden";
  rejectUnless(m, p.turbulence,
               {"turbulence_w20_m_s", "turbulence_sigma_m_s", "turbulence_length_m", "turbulence_altitude_m",
                "turbulence_rate_hz"},
               "turbulence: dryden");
  if (m.has("turbulence_w20_m_s") && m.has("turbulence_sigma_m_s")) {
    m.fail("turbulence_sigma_m_s", "give either turbulence_w20_m_s or turbulence_sigma_m_s, not both");
  }
  if (m.has("turbulence_w20_m_s")) p.w20_m_s = m.nonNegative("turbulence_w20_m_s");
  if (m.has("turbulence_sigma_m_s")) p.sigma_m_s = m.vec3NonNegative("turbulence_sigma_m_s");
  if (m.has("turbulence_length_m")) p.length_m = m.vec3Positive("turbulence_length_m");
  // V also converts gust lengths to durations, so it is accepted without turbulence.
  if (m.has("turbulence_airspeed_m_s")) p.turbulence_airspeed_m_s = m.positive("turbulence_airspeed_m_s");
  if (!(default_turbulence_altitude_m > 0.0) && !m.has("turbulence_altitude_m") && p.turbulence) {
    m.fail("turbulence_altitude_m", "is needed: the default (trajectory altitude " +
                                      numberText(default_turbulence_altitude_m) + " m) is not positive");
  }
  p.turbulence_altitude_m = m.positive("turbulence_altitude_m", p.turbulence ? default_turbulence_altitude_m : p.turbulence_altitude_m);
  p.turbulence_rate_hz = m.positive("turbulence_rate_hz", p.turbulence_rate_hz);
  const double v = turbulenceAirspeed(p);

  if (m.has("gusts")) {
    for (ConfigMap& g : m.mapList("gusts")) {
      WindGust gust;
      gust.amplitude_m_s = g.nonNegative("amplitude_m_s");
      gust.direction_from_deg = g.number("direction_from_deg", p.direction_from_deg);
      gust.climb_deg = g.inRange("climb_deg", -90.0, 90.0, gust.climb_deg);
      gust.start_s = g.nonNegative("start_s");
      if (g.has("duration_s") == g.has("length_m")) {
        g.fail(g.has("duration_s") ? "length_m" : "duration_s",
               "give exactly one of duration_s (s) and length_m (m, converted with the turbulence airspeed)");
      }
      gust.duration_s = g.has("duration_s") ? g.positive("duration_s") : g.positive("length_m") / v;
      g.finish();
      p.gusts.push_back(gust);
    }
  }
  if (m.has("seed")) p.seed = m.seed("seed", 0);
  m.finish();
  return p;
}

}  // namespace y6sim
