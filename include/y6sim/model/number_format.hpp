// How numbers are written as text: `numberText` for error messages, `formatNumber` for result
// files.
//
// `numberText` prints what std::ostream prints by default (6 significant digits), so messages
// stay short. `formatNumber` prints the shortest "%.*g" form (10 significant digits by default,
// C locale), "nan", "inf" or "-inf" for non-finite values and "0" for both zeros, so that result
// files are byte-identical for identical values whatever the thread count. They sit in the
// bottom layer because every layer writes messages (docs/architecture.md).
#pragma once

#include <string>

namespace y6sim {

/// A number as error messages show it (6 significant digits, as std::ostream does).
std::string numberText(double x);

/// A number as result files show it: "%.<significant_digits>g", "nan", "inf", "-inf", "0".
std::string formatNumber(double x, int significant_digits = 10);

/// Writes finite `x` at `first` exactly as std::to_chars(first, last, x, std::chars_format::general,
/// significant_digits) does ("%.<significant_digits>g" in the C locale; "-0" for -0) and returns
/// the end; `first` needs room for 32 characters. Several times faster for 1 to 12 digits: the
/// digits come from one multiplication by an exact power of ten and an integer, unless the
/// product lies too near a rounding boundary for its rounding error, where std::to_chars decides;
/// 3 digits of x in [0.1, 1] from a table of thousandths (the replay files write millions of
/// numbers, docs/replay.md).
char* writeSignificant(char* first, double x, int significant_digits);

}  // namespace y6sim
