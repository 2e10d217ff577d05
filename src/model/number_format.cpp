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
void write4(char* p, std::uint32_t v) {  // the 4 digits of v < 10^4
  std::memcpy(p, kDigitPairs + 2 * (v / 100), 2);
  std::memcpy(p + 2, kDigitPairs + 2 * (v % 100), 2);
}
/// The 12 digits of v < 10^12 (leading zeros included) at p: three groups of four, computed
/// side by side rather than two digits at a time in one chain of divisions.
void write12(char* p, std::uint64_t v) {
  const std::uint64_t hi = v / 100000000u, lo = v % 100000000u;
  write4(p, static_cast<std::uint32_t>(hi));
  write4(p + 4, static_cast<std::uint32_t>(lo / 10000u));
  write4(p + 8, static_cast<std::uint32_t>(lo % 10000u));
}
/// The text of m / 1000 at 3 significant digits for m in [100, 1000] ("0.1" .. "0.999", "1"), its
/// length in the last byte: the replay files' colours (docs/replay.md) are such numbers.
struct Thousandths {
  char text[901][8] = {};
  constexpr Thousandths() {
    for (int m = 100; m <= 1000; ++m) {
      char* t = text[m - 100];
      if (m == 1000) {
        t[0] = '1';
        t[7] = 1;
        continue;
      }
      const char d[3] = {static_cast<char>('0' + m / 100), static_cast<char>('0' + m / 10 % 10), static_cast<char>('0' + m % 10)};
      int n = 3;
      while (d[n - 1] == '0') --n;
      t[0] = '0';
      t[1] = '.';
      for (int i = 0; i < n; ++i) t[2 + i] = d[i];
      t[7] = static_cast<char>(2 + n);
    }
  }
};
constexpr Thousandths kThousandths{};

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
  if (digits == 3 && x >= 0.1 && x <= 1.0) {  // from the table, unless x * 1000 is too near a half
    const double y = x * 1000.0;
    constexpr double kTwo52 = 4503599627370496.0;
    const double r = (y + kTwo52) - kTwo52;  // y to the nearest integer (ties are decided exactly)
    if (0.5 - std::fabs(y - r) > y * 4.5e-16) {
      const char* t = kThousandths.text[static_cast<int>(r) - 100];
      std::memcpy(first, t, 8);
      return first + t[7];
    }
  }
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
  const double top = kPow10[digits], bottom = kPow10[digits - 1];
  double y = 0.0;  // a * 10^(digits - 1 - e), in [10^(digits-1), 10^digits)
  const int s = digits - 1 - e;
  if (s >= 1 && s <= 22) {  // both candidates by multiplication, the right one chosen without a branch
    const double y_lo = a * kPow10[s], y_hi = a * kPow10[s - 1];
    const bool up = y_lo >= top;
    y = up ? y_hi : y_lo;
    e += up ? 1 : 0;
  } else {
    for (int attempt = 0;; ++attempt) {
      if (attempt == 3 || !scaled(a, digits - 1 - e, y)) return exact();
      if (y >= top) { ++e; continue; }
      if (y < bottom) { --e; continue; }
      break;
    }
  }
  if (!(y >= bottom && y < top)) return exact();
  // y to the nearest integer (y < 2^52: adding and taking away 2^52 rounds it); y carries a
  // relative error of at most 2^-53, so a fraction that close to 1/2 is decided exactly.
  constexpr double kTwo52 = 4503599627370496.0;
  const double r = (y + kTwo52) - kTwo52;
  if (0.5 - std::fabs(y - r) <= y * 4.5e-16) return exact();
  auto m = static_cast<std::uint64_t>(r);
  if (r >= top) {  // 9.99..95 rounded up to 10^digits: one decade up
    m /= 10;
    ++e;
  }
  // field: four '0's, the 12-digit field whose last `digits` are m's, then '0's; d: m's digits,
  // n of them before its trailing zeros. Each piece is copied with a fixed length of 16 (first
  // has room for 32 characters).
  char field[32];
  std::memset(field, '0', sizeof field);
  write12(field + 4, m);
  const char* d = field + 16 - digits;
  int n = digits;
  while (n > 1 && d[n - 1] == '0') --n;
  char* p = first;
  *p = '-';
  p += x < 0 ? 1 : 0;
  if (e >= -4 && e < digits) {
    // Fixed notation: 0.000ddd as the digits of 000ddd with one whole digit.
    const int z = e < 0 ? -e : 0;
    const int whole = e < 0 ? 1 : e + 1;
    const char* from = d - z;
    const int len = n + z;
    std::memcpy(p, from, 16);
    std::memcpy(p + whole + 1, from + whole, 16);
    p[whole] = '.';  // past the end when the number has no fraction
    return p + (len > whole ? len + 1 : whole);
  }
  *p++ = d[0];
  if (n > 1) {
    *p++ = '.';
    std::memcpy(p, d + 1, 16);
    p += n - 1;
  }
  *p++ = 'e';
  *p++ = e < 0 ? '-' : '+';
  const int ae = e < 0 ? -e : e;
  return ae >= 100 ? writeDigits(p, static_cast<std::uint64_t>(ae), 3) : writeDigits(p, static_cast<std::uint64_t>(ae), 2);
}

}  // namespace y6sim
