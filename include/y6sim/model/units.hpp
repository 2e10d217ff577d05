// Unit conversions used where YAML gives degrees (keys ending in `_deg`) and outputs report them.
#pragma once

#include <cmath>

namespace y6sim {

constexpr double kDegToRad = M_PI / 180.0;  ///< rad per deg
constexpr double kRadToDeg = 180.0 / M_PI;  ///< deg per rad

}  // namespace y6sim
