#include "y6sim/model/number_format.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <utility>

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
/// Two digits (v < 100) as characters in a word, the first in its lowest byte.
std::uint64_t pairWord(std::uint64_t v) {
  std::uint16_t p = 0;
  std::memcpy(&p, kDigitPairs + 2 * v, 2);
  return static_cast<std::uint64_t>(p);
}
/// The 8 digits of v < 10^8 (leading zeros included) as characters in a word, the first in its
/// lowest byte: two at a time from v / 10^6 in fixed point (57 fraction bits), each next pair
/// one multiplication by 100 away rather than a division (exact for every v < 10^8: all 10^8
/// were checked against v / 10^6, v / 10^4 % 100, v / 100 % 100 and v % 100 when it was written).
std::uint64_t digits8(std::uint64_t v) {
  constexpr int kBits = 57;
  constexpr std::uint64_t kFraction = (std::uint64_t{1} << kBits) - 1;
  std::uint64_t t = v * 144115188076u;  // ceil(2^57 / 10^6)
  std::uint64_t w = pairWord(t >> kBits);
  t = (t & kFraction) * 100;
  w |= pairWord(t >> kBits) << 16;
  t = (t & kFraction) * 100;
  w |= pairWord(t >> kBits) << 32;
  t = (t & kFraction) * 100;
  return w | pairWord(t >> kBits) << 48;
}
/// Whether a word's lowest byte is its first in memory (digits8's words are stored as they are);
/// elsewhere std::to_chars writes every number.
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
constexpr bool kLittleEndian = true;
#else
constexpr bool kLittleEndian = false;
#endif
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

/// writeSignificant for D significant digits (D a constant: its powers of ten and the digits'
/// layout fold away); nullptr where std::to_chars decides.
template <int D>
char* significant(char* first, double x) {
  static_assert(D >= 1 && D <= 12, "1 to 12 digits");
  if (!kLittleEndian) return nullptr;
  constexpr double kTop = kPow10[D], kBottom = kPow10[D - 1];
  if (D == 3 && x >= 0.1 && x <= 1.0) {  // from the table, unless x * 1000 is too near a half
    const double y = x * 1000.0;
    constexpr double kTwo52 = 4503599627370496.0;
    const double r = (y + kTwo52) - kTwo52;  // y to the nearest integer (ties are decided exactly)
    if (0.5 - std::fabs(y - r) > y * 4.5e-16) {
      const char* t = kThousandths.text[static_cast<int>(r) - 100];
      std::memcpy(first, t, 8);
      return first + t[7];
    }
  }
  std::uint64_t bits = 0;
  std::memcpy(&bits, &x, sizeof bits);
  const std::uint64_t abs_bits = bits & ~(std::uint64_t{1} << 63);
  const int biased = static_cast<int>(abs_bits >> 52);
  if (biased == 0 || biased == 0x7FF) {  // zero, subnormal, infinite, NaN
    if (abs_bits != 0) return nullptr;
    char* p = first;
    *p = '-';
    p += bits >> 63;
    *p = '0';
    return p + 1;
  }
  double a = 0.0;
  std::memcpy(&a, &abs_bits, sizeof a);
  int e = ((biased - 1023) * 78913) >> 18;  // floor(e2 log10 2) of 2^e2 <= a: e or e - 1 of 10^e <= a
  double y = 0.0;  // a * 10^(D - 1 - e), in [10^(D-1), 10^D)
  const int s = D - 1 - e;
  if (s >= 1 && s <= 22) {  // both candidates by multiplication, the right one chosen
    const double y_lo = a * kPow10[s], y_hi = a * kPow10[s - 1];
    const bool up = y_lo >= kTop;
    y = up ? y_hi : y_lo;
    e += up ? 1 : 0;
  } else {
    for (int attempt = 0;; ++attempt) {
      if (attempt == 3 || !scaled(a, D - 1 - e, y)) return nullptr;
      if (y >= kTop) { ++e; continue; }
      if (y < kBottom) { --e; continue; }
      break;
    }
  }
  if (!(y >= kBottom && y < kTop)) return nullptr;
  // y to the nearest integer m (y < 2^52: adding 2^52 rounds it and leaves it in the low bits of
  // the sum); y carries a relative error of at most 2^-53, so a fraction that close to 1/2 is
  // decided exactly.
  constexpr double kTwo52 = 4503599627370496.0;
  const double sum = y + kTwo52;
  const double r = sum - kTwo52;
  if (0.5 - std::fabs(y - r) <= y * 4.5e-16) return nullptr;
  std::uint64_t m = 0;
  std::memcpy(&m, &sum, sizeof m);
  m &= (std::uint64_t{1} << 52) - 1;
  if (m >= static_cast<std::uint64_t>(kTop)) {  // 9.99..95 rounded up to 10^D: one decade up
    m /= 10;
    ++e;
  }
  // m's D digits as characters, the first in the lowest byte: `high` the four before the last
  // eight (D > 8), `low` the last eight (leading '0's included); n of them before m's trailing
  // zeros (from the words: no loop).
  constexpr std::uint64_t kZeros = 0x3030303030303030u;  // "00000000"
  std::uint64_t high = kZeros, low = 0;
  if (D > 8) {
    const std::uint64_t hi = m / 100000000u;  // < 10^4
    low = digits8(m % 100000000u);
    high = (kZeros >> 16) | pairWord(hi % 100) << 48;
    if (D > 10) high = (kZeros >> 32) | pairWord(hi / 100) << 32 | pairWord(hi % 100) << 48;
  } else {
    low = digits8(m);
  }
  const std::uint64_t low_nonzero = low ^ kZeros;  // a zero byte per '0'; m > 0: not all of them
  const int trailing =
      low_nonzero != 0 ? __builtin_clzll(low_nonzero) >> 3 : 8 + (__builtin_clzll(high ^ kZeros) >> 3);
  const int n = D - trailing;
  char field[32];  // m's digits at [16 - D, 16), after at least four '0's, then '0's
  std::memcpy(field, &high, 8);
  std::memcpy(field + 8, &low, 8);
  std::memset(field + 16, '0', 16);
  const char* d = field + 16 - D;
  char* p = first;
  *p = '-';
  p += bits >> 63;
  if (e >= -4 && e < D) {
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

/// significant<1> .. significant<12>, by precision.
using Significant = char* (*)(char*, double);
template <std::size_t... I>
constexpr std::array<Significant, sizeof...(I)> significants(std::index_sequence<I...>) {
  return {&significant<static_cast<int>(I) + 1>...};
}
constexpr auto kSignificant = significants(std::make_index_sequence<12>{});

}  // namespace

char* writeSignificant(char* first, double x, int digits) {
  char* end = digits >= 1 && digits <= static_cast<int>(kSignificant.size())
                  ? kSignificant[static_cast<std::size_t>(digits - 1)](first, x)
                  : nullptr;
  return end ? end : std::to_chars(first, first + 32, x, std::chars_format::general, digits).ptr;
}

}  // namespace y6sim
