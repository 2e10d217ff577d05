// Shared helpers of the test binary: paths into the source tree and the default vehicle.
#pragma once

#include <string>

#include "y6sim/vehicle.hpp"

namespace y6sim::test {

inline std::string sourcePath(const std::string& relative) { return std::string(Y6SIM_SOURCE_DIR) + "/" + relative; }

inline VehicleParams defaultVehicle() { return loadVehicleFile(sourcePath("scenarios/vehicles/y6_default.yaml")); }

}  // namespace y6sim::test
