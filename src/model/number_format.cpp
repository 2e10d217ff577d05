#include "y6sim/model/number_format.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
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
  if (significant_digits >= 1 && significant_digits <= 17) {  // "%.*g" (to_chars' general format is printf's %g)
    return std::string(buf, writeSignificant(buf, x, significant_digits));
  }
  std::snprintf(buf, sizeof buf, "%.*g", significant_digits, x);
  return buf;
}

namespace {
// 10^0 .. 10^22: every one exact in a double.
constexpr double kPow10[23] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                               1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
/// a * 10^s with one rounding (s in [-22, 22]), false when s is outside.
bool scaled(double a, int s, double& y) {
  if (s >= 0 && s <= 22) { y = a * kPow10[s]; return true; }
  if (s < 0 && s >= -22) { y = a / kPow10[-s]; return true; }
  return false;
}
constexpr char kDigitPairs[] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";
char* writeDigits(char* p, std::uint64_t v, int n) {  // exactly n digits of v, two at a time
  int i = n;
  while (i >= 2) {
    i -= 2;
    std::memcpy(p + i, kDigitPairs + 2 * (v % 100), 2);
    v /= 100;
  }
  if (i == 1) p[0] = static_cast<char>('0' + v % 10);
  return p + n;
}
}  // namespace

char* writeSignificant(char* first, double x, int digits) {
  auto exact = [&] { return std::to_chars(first, first + 32, x, std::chars_format::general, digits).ptr; };
  if (!std::isfinite(x) || digits < 1 || digits > 12) return exact();
  if (x == 0.0) {
    char* p = first;
    if (std::signbit(x)) *p++ = '-';
    *p++ = '0';
    return p;
  }
  const double a = std::fabs(x);
  std::uint64_t bits = 0;
  std::memcpy(&bits, &a, sizeof bits);
  const int e2 = static_cast<int>(bits >> 52) - 1023;    // 2^e2 <= a < 2^(e2+1) (normal a)
  if (e2 < -1000) return exact();                         // subnormal
  int e = (e2 * 78913) >> 18;                             // floor(e2 log10 2): e or e - 1 of 10^e <= a
  const double top = kPow10[digits];                      // 10^digits
  double y = 0.0;
  for (int attempt = 0;; ++attempt) {
    if (attempt == 3 || !scaled(a, digits - 1 - e, y)) return exact();
    if (y >= top) { ++e; continue; }
    if (y < kPow10[digits - 1]) { --e; continue; }
    break;
  }
  // y carries a relative error of at most 2^-53; a fraction that close to 1/2 is decided exactly.
  auto m = static_cast<std::uint64_t>(y);
  const double frac = y - static_cast<double>(m);
  if (std::fabs(frac - 0.5) <= y * 4.5e-16) return exact();
  if (frac > 0.5) ++m;
  if (static_cast<double>(m) >= top) {  // 9.99..95 rounded up to 10^digits: one decade up
    m /= 10;
    ++e;
  }
  int n = digits;  // significant digits left after the trailing zeros
  while (n > 1 && m % 10 == 0) {
    m /= 10;
    --n;
  }
  char* p = first;
  if (x < 0) *p++ = '-';
  char d[16];
  writeDigits(d, m, n);
  if (e >= -4 && e < digits) {
    if (e >= 0) {
      const int whole = e + 1;
      if (n <= whole) {
        std::memcpy(p, d, static_cast<std::size_t>(n));
        std::memset(p + n, '0', static_cast<std::size_t>(whole - n));
        return p + whole;
      }
      std::memcpy(p, d, static_cast<std::size_t>(whole));
      p[whole] = '.';
      std::memcpy(p + whole + 1, d + whole, static_cast<std::size_t>(n - whole));
      return p + n + 1;
    }
    const int zeros = -e - 1;
    p[0] = '0';
    p[1] = '.';
    std::memset(p + 2, '0', static_cast<std::size_t>(zeros));
    std::memcpy(p + 2 + zeros, d, static_cast<std::size_t>(n));
    return p + 2 + zeros + n;
  }
  *p++ = d[0];
  if (n > 1) {
    *p++ = '.';
    std::memcpy(p, d + 1, static_cast<std::size_t>(n - 1));
    p += n - 1;
  }
  *p++ = 'e';
  *p++ = e < 0 ? '-' : '+';
  const int ae = e < 0 ? -e : e;
  return ae >= 100 ? writeDigits(p, static_cast<std::uint64_t>(ae), 3) : writeDigits(p, static_cast<std::uint64_t>(ae), 2);
}

}  // namespace y6sim
