#include "decimal.h"

#include <bit>
#include <cmath>
#include <charconv>
#include <cstdio>
#include <optional>
#include <random>
#include <string>

#include <gtest/gtest.h>

namespace mocap {
namespace {

// What std::from_chars makes of the whole token (a leading '+' allowed, as the readers allow).
std::optional<double> FromChars(const std::string& token) {
  const char* begin = token.data() + (token.size() > 1 && token[0] == '+' && token[1] != '-');
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(begin, token.data() + token.size(), v);
  if (ec != std::errc() || ptr != token.data() + token.size()) return std::nullopt;
  return v;
}

std::optional<double> Decimal(const std::string& token) {
  double v = 0.0;
  const char* end = ReadDecimal(token.data(), token.data() + token.size(), &v);
  if (end != token.data() + token.size()) return std::nullopt;
  return v;
}

// Bit for bit, -0 included.
void ExpectSameAsFromChars(const std::string& token) {
  const std::optional<double> want = FromChars(token);
  const std::optional<double> got = Decimal(token);
  ASSERT_EQ(got.has_value(), want.has_value()) << token;
  if (want) {
    EXPECT_EQ(std::bit_cast<std::uint64_t>(*got), std::bit_cast<std::uint64_t>(*want)) << token;
  }
}

TEST(ReadDecimal, PlainTokensReadAsFromCharsReadsThem) {
  for (const char* token :
       {"0", "-0", "+0", "0.0", "-0.000", "1", "-1", "+2.5", "92.9004", "-191.061", "5.1072e-06",
        "-5.51765e-07", "1e22", "1e23", "1E-22", "1e-23", "123456789012345", "1234567890123456",
        "12345678901234567890123", "0.1", "0.30000000000000004", "1.7976931348623157e308",
        "4.9e-324", "2.2250738585072014e-308", ".5", "5.", "-.25e1", "007", "1e+05", "000000000000000000001.5"}) {
    ExpectSameAsFromChars(token);
  }
}

TEST(ReadDecimal, OtherTextIsLeftToTheCaller) {
  for (const char* token : {"", "-", "+", ".", "e5", "1e", "1e+", "-e1", "abc", "inf", "nan", "1e400", "--1", "+-1"}) {
    double v = 0.0;
    const std::string s = token;
    const char* end = ReadDecimal(s.data(), s.data() + s.size(), &v);
    EXPECT_TRUE(end == nullptr || end != s.data() + s.size()) << "'" << token << "'";
    // Nor does it leave out any finite number: inf and nan are the caller's to refuse.
    const std::optional<double> read = FromChars(s);
    EXPECT_FALSE(read && std::isfinite(*read) && end == nullptr) << "'" << token << "'";
  }
}

// It stops at the first byte that is not part of the number: the caller checks what follows.
TEST(ReadDecimal, StopsWhereTheNumberEnds) {
  const std::string s = "12.5 7";
  double v = 0.0;
  const char* end = ReadDecimal(s.data(), s.data() + s.size(), &v);
  ASSERT_NE(end, nullptr);
  EXPECT_EQ(end - s.data(), 4);
  EXPECT_EQ(v, 12.5);
  const std::string x = "0x10";
  end = ReadDecimal(x.data(), x.data() + x.size(), &v);
  ASSERT_NE(end, nullptr);
  EXPECT_EQ(*end, 'x');
}

// Random doubles written the ways motion files write them (%g at 6 digits as BVH exporters do,
// %.17g, fixed with up to 9 decimals, random digit strings with exponents): every one reads
// as from_chars reads it, on 20 seeds.
TEST(ReadDecimal, RandomNumbersReadAsFromCharsReadsThemOverManySeeds) {
  for (unsigned seed = 1; seed <= 20; ++seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> log10(-12.0, 12.0);
    std::uniform_int_distribution<int> digits(1, 25);
    std::uniform_int_distribution<int> exponent(-30, 30);
    std::uniform_int_distribution<int> decimals(0, 9);
    char buf[64];
    for (int k = 0; k < 5000; ++k) {
      const double v = (rng() % 2 ? -1.0 : 1.0) * std::pow(10.0, log10(rng));
      std::snprintf(buf, sizeof buf, "%g", v);
      ExpectSameAsFromChars(buf);
      std::snprintf(buf, sizeof buf, "%.17g", v);
      ExpectSameAsFromChars(buf);
      std::snprintf(buf, sizeof buf, "%.*f", decimals(rng), v);
      ExpectSameAsFromChars(buf);
      std::string s;
      const int n = digits(rng);
      for (int d = 0; d < n; ++d) s += static_cast<char>('0' + rng() % 10);
      s.insert(rng() % (s.size() + 1), ".");
      s += "e" + std::to_string(exponent(rng));
      ExpectSameAsFromChars(s);
      if (HasFailure()) return;
    }
  }
}

}  // namespace
}  // namespace mocap
