// Decimal numbers as a motion file writes them ("-5.51765e-07", "92.9004"), read at the speed of
// the text: issue #14 asks `info` on a 2.4 MB BVH (131 000 values) to be 5x faster than assimp.
#pragma once

#include <charconv>
#include <cstdint>
#include <optional>
#include <string_view>

namespace mocap {

// Reads the decimal at `begin` ([+-]digits[.digits][e[+-]digits], or [+-].digits...) into *v
// and returns its end, or nullptr for any other text, for which the caller's own std::from_chars
// path decides (and names the fault). The result is std::from_chars's, bit for bit: a value of at
// most 15 significant digits and a power of ten within 10^±22 is m / 10^k or m * 10^k of two exact
// doubles, which one IEEE operation rounds correctly (Clinger 1990); every other value is handed
// to std::from_chars itself.
inline const char* ReadDecimal(const char* begin, const char* end, double* v) {
  static constexpr double kPow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                      1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                      1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
  const char* p = begin;
  const bool negative = p != end && *p == '-';
  if (p != end && (*p == '-' || *p == '+')) ++p;
  const char* const number = p;  // from_chars takes no '+'
  std::uint64_t mantissa = 0;
  int digits = 0;    // significant digits in the mantissa (leading zeros are not)
  int exponent = 0;  // the power of ten the mantissa is scaled by
  bool any_digit = false;
  for (; p != end && *p >= '0' && *p <= '9'; ++p) {
    any_digit = true;
    if (mantissa == 0 && *p == '0') continue;
    if (++digits <= 19) mantissa = mantissa * 10 + static_cast<unsigned>(*p - '0');
  }
  if (p != end && *p == '.') {
    for (++p; p != end && *p >= '0' && *p <= '9'; ++p) {
      any_digit = true;
      --exponent;
      if (mantissa == 0 && *p == '0') continue;
      if (++digits <= 19) mantissa = mantissa * 10 + static_cast<unsigned>(*p - '0');
    }
  }
  if (!any_digit) return nullptr;
  if (p != end && (*p == 'e' || *p == 'E')) {
    const char* q = p + 1;
    const bool negative_exponent = q != end && *q == '-';
    if (q != end && (*q == '-' || *q == '+')) ++q;
    if (q == end || *q < '0' || *q > '9') return nullptr;
    int stated = 0;
    for (; q != end && *q >= '0' && *q <= '9'; ++q) {
      if (stated < 10000) stated = stated * 10 + (*q - '0');
    }
    exponent += negative_exponent ? -stated : stated;
    p = q;
  }
  if (digits <= 15 && exponent >= -22 && exponent <= 22) {
    const auto m = static_cast<double>(mantissa);
    const double magnitude = exponent < 0 ? m / kPow10[-exponent] : m * kPow10[exponent];
    *v = negative ? -magnitude : magnitude;
    return p;
  }
  const auto [ptr, ec] = std::from_chars(negative ? number - 1 : number, p, *v);
  return ec == std::errc() && ptr == p ? p : nullptr;
}

// A whole token as a number, as std::from_chars reads it (nan and inf included, for the caller to
// refuse or keep) with one leading '+' allowed; nullopt for anything else. The readers' one rule.
inline std::optional<double> ReadNumber(std::string_view token) {
  if (token.empty()) return std::nullopt;
  const char* begin = token.data();
  const char* const end = begin + token.size();
  double v = 0.0;
  if (ReadDecimal(begin, end, &v) == end) return v;
  // One sign: from_chars takes '-' alone, so a '+' is skipped, but never before another sign.
  if (end - begin > 1 && *begin == '+' && begin[1] != '-') ++begin;
  const auto [ptr, ec] = std::from_chars(begin, end, v);
  if (ec != std::errc() || ptr != end) return std::nullopt;
  return v;
}

}  // namespace mocap
