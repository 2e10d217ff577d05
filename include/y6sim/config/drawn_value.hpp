// One value a random parameter gave (README, "Random parameters"): plain data, without yaml-cpp,
// so that the installed headers that carry drawn values (scenario/simulation_setup.hpp,
// scenario/scenario.hpp) stay free of it (docs/external_controllers.md, "Installing the library").
#pragma once

#include <string>

namespace y6sim {

/// One value a distribution gave: its dotted key path (`vehicle.mass_kg`,
/// `vehicle.inertia_kg_m2[0]`) and the number read in its place.
struct DrawnValue {
  std::string key_path;
  double value = 0.0;
};

}  // namespace y6sim
