#include "y6sim/model/airframe.hpp"

#include <cmath>

namespace y6sim {

namespace {

/// cos or sin of a bearing, exact where the value is 0, 1/2, sqrt(1/2), sqrt(3)/2 or 1 (to the
/// nearest double), so that symmetric arms are exactly symmetric.
double snapped(double v) {
  for (const double c : {0.0, 0.5, std::sqrt(0.5), std::sqrt(3.0) / 2.0, 1.0}) {
    if (std::abs(std::abs(v) - c) < 1e-12) return v < 0.0 ? -c : c;
  }
  return v;
}

/// An arm at bearing b (deg, clockwise from the nose seen from above) and length l (m), in FLU.
Eigen::Vector3d armPosition(double bearing_deg, double l) {
  const double b = bearing_deg * M_PI / 180.0;
  // + 0.0 turns a negative zero into zero.
  return {snapped(std::cos(b)) * l + 0.0, -snapped(std::sin(b)) * l + 0.0, 0.0};
}

}  // namespace

const std::vector<AirframePreset>& airframePresets() {
  // Spins: +1 clockwise seen from above (reaction torque +z_B), -1 counter-clockwise.
  // y6: the paper's eq. (2) (arm A at -60 deg, B at 180 deg, C at +60 deg; top rotors clockwise).
  // quad_x, quad_plus, hex_x, hex_plus, octo_x: PX4's motor order and directions.
  // x8: quad_x's arms, each with an upper rotor of quad_x's spin and a lower one of the other.
  static const std::vector<AirframePreset> presets = {
      {"y6", "coaxial hexacopter (Y6): three arms, upper and lower rotor on each", true,
       {{60.0, 1.0}, {180.0, 1.0}, {-60.0, 1.0}}},
      {"quad_x", "quadrotor X", false, {{45.0, -1.0}, {-135.0, -1.0}, {-45.0, 1.0}, {135.0, 1.0}}},
      {"quad_plus", "quadrotor +", false, {{90.0, -1.0}, {-90.0, -1.0}, {0.0, 1.0}, {180.0, 1.0}}},
      {"hex_x", "hexarotor X", false,
       {{90.0, 1.0}, {-90.0, -1.0}, {-30.0, 1.0}, {150.0, -1.0}, {30.0, -1.0}, {-150.0, 1.0}}},
      {"hex_plus", "hexarotor +", false,
       {{0.0, 1.0}, {180.0, -1.0}, {-120.0, 1.0}, {60.0, -1.0}, {-60.0, -1.0}, {120.0, 1.0}}},
      {"octo_x", "octorotor X", false,
       {{22.5, -1.0}, {-157.5, -1.0}, {67.5, 1.0}, {157.5, 1.0}, {-22.5, 1.0}, {-112.5, 1.0}, {-67.5, -1.0},
        {112.5, -1.0}}},
      {"x8", "coaxial octorotor (X8): quad X arms, upper and lower rotor on each", true,
       {{45.0, -1.0}, {-135.0, -1.0}, {-45.0, 1.0}, {135.0, 1.0}}},
  };
  return presets;
}

const AirframePreset* findAirframePreset(const std::string& name) {
  for (const auto& p : airframePresets()) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

std::vector<Rotor> expandAirframe(const AirframePreset& preset, double arm_length_m, double lower_efficiency,
                                  const Rotor& shared) {
  std::vector<Rotor> rotors;
  for (const PresetArm& arm : preset.arms) {
    Rotor r = shared;
    r.position_B_m = armPosition(arm.bearing_deg, arm_length_m);
    r.axis_B = Eigen::Vector3d::UnitZ();
    r.spin = arm.spin;
    r.efficiency = 1.0;
    r.coaxial_lower = false;
    rotors.push_back(r);
    if (preset.coaxial) {
      r.spin = -arm.spin;
      r.efficiency = lower_efficiency;
      r.coaxial_lower = true;
      rotors.push_back(r);
    }
  }
  return rotors;
}

}  // namespace y6sim
