// The `faults:` list of a scenario (scenario/faults.hpp, docs/faults.md).
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "y6sim/model/number_format.hpp"
#include "y6sim/scenario/loaders.hpp"

namespace y6sim {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
/// Every tick visits every fault: a bounded list keeps a validated scenario's run time bounded.
constexpr std::size_t kMaxFaults = 100;
/// The GPS keeps the truth history a delayed fix needs: bounded memory.
constexpr double kMaxExtraLatency_s = 60.0;

/// One entry as read, with what the overlap check needs.
struct Entry {
  FaultSpec spec;
  std::string key;        ///< "faults[2]"
  std::string location;   ///< file:line:col of the entry's t_s
  int rotor = -1;         ///< 0-based, rotor faults only
};

bool overlaps(const FaultSpec& a, const FaultSpec& b) { return a.start_s < b.end_s && b.start_s < a.end_s; }

std::string windowText(const FaultSpec& f) {
  return "[" + numberText(f.start_s) + ", " + (std::isinf(f.end_s) ? std::string("end") : numberText(f.end_s)) + ") s";
}

/// Two faults on one target that cannot both hold: every pair on one rotor; on the GPS `off` or
/// `stuck` with anything, or two of one mode; on the IMU two of one mode. Gusts superpose.
bool contradictory(const Entry& a, const Entry& b) {
  if (a.spec.target != b.spec.target || a.spec.target == "wind") return false;
  if (!overlaps(a.spec, b.spec)) return false;
  if (a.rotor >= 0) return true;
  if (a.spec.target == "gps") {
    for (const char* exclusive : {"off", "stuck"}) {
      if (a.spec.mode == exclusive || b.spec.mode == exclusive) return true;
    }
  }
  return a.spec.mode == b.spec.mode;
}

}  // namespace

void loadFaults(ConfigMap& root, double flown_s, Scenario& sc) {
  if (!root.has("faults")) return;
  SimulationSetup& setup = sc.setup;
  const VehicleParams& vp = setup.vehicle;
  const int rotors = vp.rotorCount();
  std::vector<Entry> entries;
  std::vector<ConfigMap> items = root.mapList("faults");
  if (items.size() > kMaxFaults) {
    root.fail("faults", "at most " + std::to_string(kMaxFaults) + " faults per scenario", std::to_string(items.size()) + " faults");
  }
  for (std::size_t k = 0; k < items.size(); ++k) {
    ConfigMap& f = items[k];
    Entry e;
    e.key = f.path();
    FaultSpec& spec = e.spec;
    spec.name = "fault_" + std::to_string(k + 1);
    const int targets = static_cast<int>(f.has("rotor")) + static_cast<int>(f.has("sensor")) + static_cast<int>(f.has("wind"));
    if (targets != 1) {
      f.fail(f.has("rotor") ? "rotor" : f.has("sensor") ? "sensor" : "wind",
             "a fault needs exactly one target: rotor: i (1.." + std::to_string(rotors) + "), sensor: gps | imu or wind: gust",
             std::to_string(targets) + " targets");
    }
    // The window: the onset inside the flight, an optional duration.
    spec.start_s = f.nonNegative("t_s");
    e.location = f.location("t_s");
    if (!(spec.start_s < flown_s)) {
      f.fail("t_s", "must be before the end of the flight (" + numberText(flown_s) + " s)", numberText(spec.start_s) + " s");
    }
    const double duration = f.has("duration_s") ? f.positive("duration_s") : kInf;
    spec.end_s = spec.start_s + duration;
    spec.recovery_band_m = f.positive("recovery_band_m", spec.recovery_band_m);
    spec.recovery_hold_s = f.positive("recovery_hold_s", spec.recovery_hold_s);
    std::ostringstream text;
    if (f.has("rotor")) {
      RotorFault r;
      r.rotor = f.integer("rotor", 1, rotors) - 1;
      e.rotor = r.rotor;
      spec.target = "rotor " + std::to_string(r.rotor + 1);
      spec.mode = f.choice("mode", {"loss", "stuck", "off"});
      r.mode = spec.mode == "loss" ? RotorFaultMode::kLoss : spec.mode == "stuck" ? RotorFaultMode::kStuck : RotorFaultMode::kOff;
      r.start_s = spec.start_s;
      r.end_s = spec.end_s;
      text << spec.target << " " << spec.mode;
      if (r.mode == RotorFaultMode::kLoss) {
        r.effectiveness = f.inRange("effectiveness", 0.0, 1.0);
        r.ramp_s = f.nonNegative("ramp_s", 0.0);
        if (r.ramp_s > duration) f.fail("ramp_s", "must not exceed duration_s (" + numberText(duration) + " s)", numberText(r.ramp_s) + " s");
        text << " to effectiveness " << numberText(r.effectiveness);
        if (r.ramp_s > 0.0) text << " over " << numberText(r.ramp_s) << " s";
      } else {
        for (const char* key : {"effectiveness", "ramp_s"}) {
          if (f.has(key)) f.fail(key, std::string("applies to mode loss only, not ") + spec.mode);
        }
      }
      if (r.mode == RotorFaultMode::kStuck && f.has("speed_rad_s")) {
        const Rotor& rotor = vp.rotors[static_cast<std::size_t>(r.rotor)];
        r.stuck_speed_rad_s = f.inRange("speed_rad_s", rotor.omega_min_rad_s, rotor.omega_max_rad_s);
        text << " at " << numberText(*r.stuck_speed_rad_s) << " rad/s";
      } else if (f.has("speed_rad_s")) {
        f.fail("speed_rad_s", "applies to mode stuck only, not " + spec.mode);
      }
      r.detected = f.boolean("detected", false);
      if (f.has("detection_delay_s") && !r.detected) {
        f.fail("detection_delay_s", "needs detected: true (an undetected fault is never told)");
      }
      r.detection_delay_s = f.nonNegative("detection_delay_s", 0.0);
      text << (r.detected ? ", detected after " + numberText(r.detection_delay_s) + " s" : ", undetected");
      setup.rotor_faults.push_back(r);
    } else if (f.has("sensor")) {
      spec.target = f.choice("sensor", {"gps", "imu"});
      if (spec.target == "gps") {
        spec.mode = f.choice("mode", {"off", "stuck", "delayed", "noise", "jump"});
        GpsFault g;
        g.mode = spec.mode == "off"       ? GpsFaultMode::kOff
                 : spec.mode == "stuck"   ? GpsFaultMode::kStuck
                 : spec.mode == "delayed" ? GpsFaultMode::kDelayed
                 : spec.mode == "noise"   ? GpsFaultMode::kNoise
                                          : GpsFaultMode::kJump;
        g.start_s = spec.start_s;
        g.end_s = spec.end_s;
        text << "gps " << spec.mode;
        if (g.mode == GpsFaultMode::kDelayed) {
          g.extra_latency_s = f.inRange("extra_latency_s", 0.0, std::min(flown_s, kMaxExtraLatency_s));
          text << " by " << numberText(g.extra_latency_s) << " s";
        }
        if (g.mode == GpsFaultMode::kNoise) {
          g.noise_scale = f.inRange("noise_scale", 0.0, 1e6);
          text << " x" << numberText(g.noise_scale);
        }
        if (g.mode == GpsFaultMode::kJump) {
          g.offset_m = f.vec3("offset_m");
          if (!(g.offset_m.norm() <= kMaxPathLength_m)) f.fail("offset_m", "must be at most " + numberText(kMaxPathLength_m) + " m long");
          text << " by (" << numberText(g.offset_m.x()) << ", " << numberText(g.offset_m.y()) << ", "
               << numberText(g.offset_m.z()) << ") m";
        }
        setup.gps.faults.push_back(g);
      } else {
        spec.mode = f.choice("mode", {"bias", "noise"});
        ImuFault i;
        i.start_s = spec.start_s;
        i.end_s = spec.end_s;
        text << "imu " << spec.mode;
        if (spec.mode == "bias") {
          i.accel_bias_m_s2 = f.vec3("accel_bias_m_s2", Eigen::Vector3d::Zero());
          i.gyro_bias_rad_s = f.vec3("gyro_bias_rad_s", Eigen::Vector3d::Zero());
          if (!(i.accel_bias_m_s2.norm() <= 1000.0)) f.fail("accel_bias_m_s2", "must be at most 1000 m/s^2 long");
          if (!(i.gyro_bias_rad_s.norm() <= 100.0)) f.fail("gyro_bias_rad_s", "must be at most 100 rad/s long");
          text << " accel (" << numberText(i.accel_bias_m_s2.x()) << ", " << numberText(i.accel_bias_m_s2.y()) << ", "
               << numberText(i.accel_bias_m_s2.z()) << ") m/s^2, gyro (" << numberText(i.gyro_bias_rad_s.x()) << ", "
               << numberText(i.gyro_bias_rad_s.y()) << ", " << numberText(i.gyro_bias_rad_s.z()) << ") rad/s";
        } else {
          i.accel_noise_scale = f.inRange("accel_noise_scale", 0.0, 1e6, 1.0);
          i.gyro_noise_scale = f.inRange("gyro_noise_scale", 0.0, 1e6, 1.0);
          text << " accel x" << numberText(i.accel_noise_scale) << ", gyro x" << numberText(i.gyro_noise_scale);
        }
        setup.estimator.faults.push_back(i);
      }
    } else {
      spec.target = "wind";
      spec.mode = f.choice("wind", {"gust"});
      if (!f.has("duration_s")) f.fail("duration_s", "a gust needs its length T (the full 1-cosine, s)");
      WindGust g;
      g.start_s = spec.start_s;
      g.duration_s = duration;
      g.amplitude_m_s = f.inRange("amplitude_m_s", 0.0, 200.0);
      g.direction_from_deg = f.number("direction_from_deg", setup.wind.direction_from_deg);
      g.climb_deg = f.inRange("climb_deg", -90.0, 90.0, 0.0);
      text << "gust of " << numberText(g.amplitude_m_s) << " m/s from " << numberText(g.direction_from_deg) << " deg";
      setup.wind.gusts.push_back(g);
    }
    text << " at " << numberText(spec.start_s) << " s";
    if (!std::isinf(spec.end_s)) text << " for " << numberText(duration) << " s";
    spec.description = text.str();
    f.finish();
    for (const Entry& before : entries) {
      if (contradictory(before, e)) {
        throw ConfigError(e.location + ": " + e.key + ": " + spec.target + " " + spec.mode + " over " + windowText(spec) +
                          " contradicts " + before.key + " (" + before.spec.target + " " + before.spec.mode + " over " +
                          windowText(before.spec) + ", " + before.location + ")");
      }
    }
    entries.push_back(e);
    setup.faults.push_back(spec);
  }
}

}  // namespace y6sim
