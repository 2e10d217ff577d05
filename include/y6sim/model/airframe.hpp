// Airframe presets: the registry of named multirotor layouts that expand to a rotor table.
//
// Each preset (y6, quad_x, quad_plus, hex_x, hex_plus, octo_x, x8) is one row of one table
// (`airframePresets()`): its name, a one-line description, whether it has coaxial pairs, and the
// arms as bearings (deg, clockwise from the nose seen from above, as PX4's airframe pages draw
// them) with the spin of the rotor(s) on each. `expandAirframe` turns a preset, an arm length
// (m, centre to rotor axis), the coaxial lower-rotor efficiency and the shared rotor values into
// the rotor table (model/vehicle.hpp) in FLU: an arm at bearing b is at (l cos b, -l sin b, 0).
// Coaxial presets put the upper rotor (odd number) and the lower rotor (even number, opposite
// spin, efficiency eta) of each arm at the same point. docs/models.md ("Airframe presets") has
// the expanded tables.
#pragma once

#include <string>
#include <vector>

#include "y6sim/model/vehicle.hpp"

namespace y6sim {

/// One arm of a preset: its bearing and the spin of its (upper) rotor.
struct PresetArm {
  double bearing_deg;  ///< clockwise from the nose (+x_B) seen from above (deg)
  double spin;         ///< +1 clockwise seen from above, -1 counter-clockwise (upper rotor when coaxial)
};

struct AirframePreset {
  std::string name;            ///< the `vehicle.airframe.preset` value
  std::string description;     ///< one line, for vehicle-info and the docs
  bool coaxial = false;        ///< two rotors per arm (upper, then lower with opposite spin)
  std::vector<PresetArm> arms; ///< in rotor order
};

/// Every preset, in documentation order: the one list of them.
const std::vector<AirframePreset>& airframePresets();
/// The preset called `name`, or nullptr.
const AirframePreset* findAirframePreset(const std::string& name);

/// The rotor table of `preset` with arm length `arm_length_m` (m); every rotor takes `shared`'s
/// coefficients and motor, position, axis (+z), spin and efficiency come from the preset (the
/// lower rotor of a coaxial pair has efficiency `lower_efficiency` and coaxial_lower set).
std::vector<Rotor> expandAirframe(const AirframePreset& preset, double arm_length_m, double lower_efficiency,
                                  const Rotor& shared);

}  // namespace y6sim
