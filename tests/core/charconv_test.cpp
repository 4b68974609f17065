// gmi/core/charconv: the snprintf/strtod forms (what the WebAssembly build of the runtime uses,
// whose libc++ has no floating-point std::to_chars/from_chars) give exactly the standard's text and
// values, checked here against std::to_chars and std::from_chars.
#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "gmi/core/charconv.hpp"

namespace {

std::string std_shortest(double v) {
  char b[64];
  return std::string(b, std::to_chars(b, b + sizeof b, v).ptr);
}
std::string printf_shortest(double v) {
  char b[64];
  return std::string(b, gmi::detail::shortest_by_printf(b, b + sizeof b, v));
}
std::string std_general(double v, int p) {
  char b[64];
  return std::string(b, std::to_chars(b, b + sizeof b, v, std::chars_format::general, p).ptr);
}
std::string printf_general(double v, int p) {
  char b[64];
  return std::string(b, gmi::detail::general_by_printf(b, b + sizeof b, v, p));
}

std::vector<double> charconv_cases() {
  std::vector<double> v = {0.0, -0.0, 1.0, -1.0, 0.1, 0.3, 1.0 / 3, 2.0 / 3, 1e-7, 1e-5, 1e-4,
                           123456.0, 1e15, 1e16, 1e17, 1e21, 1e22, 1e23, 9007199254740993.0,
                           123456789012345680000.0, 1.5e300, 1e+298, 1e-308, 4.9e-324, 5e-324,
                           2.2250738585072014e-308, std::numeric_limits<double>::max(),
                           std::numeric_limits<double>::lowest(),
                           std::numeric_limits<double>::infinity(),
                           -std::numeric_limits<double>::infinity(), 100.0, 1234.5, 0.001, 12.0,
                           120.0, 1200.0, 5e-5, 170.25, -30.125};
  std::mt19937_64 rng(27);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-30, 30);
  for (int i = 0; i < 20000; ++i) v.push_back(unit(rng) * std::pow(10.0, exponent(rng)));
  for (int i = 0; i < 5000; ++i) {  // any bit pattern (NaNs skipped)
    const std::uint64_t bits = rng();
    double d;
    std::memcpy(&d, &bits, sizeof d);
    if (!std::isnan(d)) v.push_back(d);
  }
  for (int i = 0; i < 2000; ++i) v.push_back(std::round(unit(rng) * 1e6) / 1000);  // 3 decimals
  return v;
}

TEST(Charconv, ShortestIsStdToChars) {
  for (double v : charconv_cases()) ASSERT_EQ(printf_shortest(v), std_shortest(v)) << v;
  EXPECT_EQ(printf_shortest(std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(printf_shortest(1e-7), "1e-07");
  EXPECT_EQ(printf_shortest(-0.0), "-0");
}

TEST(Charconv, GeneralIsStdToCharsWithPrecision) {
  for (int p : {1, 3, 6, 9, 12, 17})
    for (double v : charconv_cases()) ASSERT_EQ(printf_general(v, p), std_general(v, p)) << v << " " << p;
}

TEST(Charconv, FromCharsIsStdFromChars) {
  std::vector<std::string> texts = {"0", "-0", "1", "1.5", ".5", "5.", "-.5", "1e5", "1E-5", "1e",
                                    "1e+", "1e+3x", "12,3", "+1", " 1", "", "-", ".", "e5",
                                    "inf", "-INF", "infinity", "infinit", "nan", "NaN(123)",
                                    "nan(", "0x1p3", "1e400", "-1e400", "1e-400", "4.9e-324",
                                    "170.25,8", "1.7976931348623157e308", "007", "1..2"};
  for (double v : charconv_cases()) texts.push_back(std_shortest(v));
  for (const std::string& t : texts) {
    double a = 42, b = 42;
    const char* first = t.data();
    const char* last = t.data() + t.size();
    const auto ra = std::from_chars(first, last, a);
    const auto rb = gmi::detail::from_chars_by_strtod(first, last, b);
    ASSERT_EQ(static_cast<int>(rb.ec), static_cast<int>(ra.ec)) << '"' << t << '"';
    if (ra.ec == std::errc::invalid_argument) continue;
    ASSERT_EQ(rb.ptr - first, ra.ptr - first) << '"' << t << '"';
    if (ra.ec == std::errc() && !std::isnan(a))
      ASSERT_EQ(std::memcmp(&a, &b, sizeof a), 0) << '"' << t << '"';
    if (std::isnan(a)) ASSERT_TRUE(std::isnan(b)) << '"' << t << '"';
  }
}

}  // namespace
