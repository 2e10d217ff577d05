// The `gps:` and `estimator:` blocks (docs/environment.md, sections 2 and 3).
#include "y6sim/scenario/loaders.hpp"

#include <cmath>
#include <string>

namespace y6sim {

GpsParams loadGps(ConfigMap& m) {
  const std::string preset = m.choice("preset", {"rtk", "ideal"}, "rtk");
  GpsParams p = gpsPreset(preset);
  p.rate_hz = m.positive("rate_hz", p.rate_hz);
  p.latency_s = m.nonNegative("latency_s", p.latency_s);
  p.noise_std_h_m = m.nonNegative("noise_std_h_m", p.noise_std_h_m);
  p.noise_std_v_m = m.nonNegative("noise_std_v_m", p.noise_std_v_m);
  p.bias_std_h_m = m.nonNegative("bias_std_h_m", p.bias_std_h_m);
  p.bias_std_v_m = m.nonNegative("bias_std_v_m", p.bias_std_v_m);
  p.bias_tau_s = m.positive("bias_tau_s", p.bias_tau_s);
  if (m.has("dropouts")) {
    const YAML::Node list = m.node("dropouts");
    if (!list.IsSequence()) m.failAt(list, "dropouts", "expected a list of [start_s, end_s] pairs", describeNode(list));
    for (std::size_t i = 0; i < list.size(); ++i) {
      const YAML::Node item = list[i];
      const std::string key = "dropouts[" + std::to_string(i) + "]";
      if (!item.IsSequence() || item.size() != 2) {
        m.failAt(item, key, "expected a pair [start_s, end_s]", describeNode(item));
      }
      GpsDropout d;
      double* ends[2] = {&d.start_s, &d.end_s};
      for (int j = 0; j < 2; ++j) *ends[j] = m.numberAt(item[j], key + "[" + std::to_string(j) + "]");
      if (!(d.end_s > d.start_s)) {
        m.failAt(item, key, "end_s must be after start_s", "[" + numberText(d.start_s) + ", " + numberText(d.end_s) + "]");
      }
      p.dropouts.push_back(d);
    }
  }
  if (m.has("seed")) p.seed = m.seed("seed", 0);
  m.finish();
  return p;
}

EstimatorParams loadEstimator(ConfigMap& m, const GpsParams& gps, const ConfigMap* gps_map) {
  EstimatorParams p = estimatorDefaults(gps);
  const std::string mode = m.choice("mode", {"kalman", "truth"}, "kalman");
  p.mode = mode == "truth" ? EstimatorMode::kTruth : EstimatorMode::kKalman;
  p.accel_noise_std_m_s2 = m.nonNegative("accel_noise_std_m_s2", p.accel_noise_std_m_s2);
  p.accel_bias_m_s2 = m.vec3("accel_bias_m_s2", p.accel_bias_m_s2);
  p.gyro_noise_std_rad_s = m.nonNegative("gyro_noise_std_rad_s", p.gyro_noise_std_rad_s);
  p.attitude_noise_std_rad = m.nonNegative("attitude_noise_std_rad", p.attitude_noise_std_rad);
  p.process_accel_density_m_s2_rthz = m.nonNegative("process_accel_density_m_s2_rthz", p.process_accel_density_m_s2_rthz);
  p.gps_std_h_m = m.positive("gps_std_h_m", p.gps_std_h_m);
  p.gps_std_v_m = m.positive("gps_std_v_m", p.gps_std_v_m);
  p.initial_position_std_m = m.positive("initial_position_std_m", p.initial_position_std_m);
  p.initial_velocity_std_m_s = m.positive("initial_velocity_std_m_s", p.initial_velocity_std_m_s);
  p.history_s = m.positive("history_s", p.history_s);
  const double needed = gps.latency_s + 1.0 / gps.rate_hz;
  if (p.history_s < needed) {
    // Not written here: what made it too short is the GPS's latency or rate (when written).
    if (!m.has("history_s") && gps_map) {
      for (const char* key : {"latency_s", "rate_hz"}) {
        if (!gps_map->has(key)) continue;
        gps_map->fail(key, "with estimator.history_s at its default (" + numberText(p.history_s) +
                               " s), the GPS latency plus one fix interval (" + numberText(needed) +
                               " s) must fit in it: shorten the latency or give estimator.history_s",
                      std::string(key) == "latency_s" ? numberText(gps.latency_s) : numberText(gps.rate_hz));
      }
    }
    m.fail("history_s", "must cover the GPS latency plus one fix interval (" + numberText(needed) + " s)", numberText(p.history_s));
  }
  if (m.has("seed")) p.seed = m.seed("seed", 0);
  m.finish();
  return p;
}

}  // namespace y6sim
