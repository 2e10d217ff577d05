#include "y6sim/model/number_format.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace y6sim {

std::string numberText(double x) {
  std::ostringstream o;
  o << x;
  return o.str();
}

std::string formatNumber(double x, int significant_digits) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  if (x == 0.0) return "0";  // also folds -0
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", significant_digits, x);
  return buf;
}

}  // namespace y6sim
