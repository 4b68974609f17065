#include "gmi/core/charconv.hpp"

#include <algorithm>
#include <charconv>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

namespace gmi {

namespace detail {

namespace {

char* copy_out(char* first, char* last, const std::string& s) {
  const std::size_t n = std::min(s.size(), static_cast<std::size_t>(last - first));
  std::memcpy(first, s.data(), n);
  return first + n;
}

}  // namespace

char* general_by_printf(char* first, char* last, double v, int precision) {
  char buf[512];
  const int n = std::snprintf(buf, sizeof buf, "%.*g", precision, v);
  return copy_out(first, last, std::string(buf, static_cast<std::size_t>(std::max(n, 0))));
}

// The fewest significant digits that read back as v (printf's %.*e rounds correctly, so the first
// precision that round-trips gives the digits the shortest round-trip algorithm picks), written in
// fixed or scientific notation, whichever is shorter (fixed on a tie), as std::to_chars does.
// (An integer's exact value at the round-trip digits' length is libstdc++'s fixed form too.)
char* shortest_by_printf(char* first, char* last, double v) {
  if (std::isnan(v)) return copy_out(first, last, std::signbit(v) ? "-nan" : "nan");
  if (std::isinf(v)) return copy_out(first, last, v < 0 ? "-inf" : "inf");
  if (v == 0) return copy_out(first, last, std::signbit(v) ? "-0" : "0");
  char sci[48];
  for (int p = 1; p <= 17; ++p) {
    std::snprintf(sci, sizeof sci, "%.*e", p - 1, v);
    if (std::strtod(sci, nullptr) == v) break;
  }
  // sci = [-]d[.ddd]e(+|-)XX: its digits and decimal exponent.
  const std::string s(sci);
  const std::size_t e = s.find('e');
  const bool negative = s[0] == '-';
  std::string digits;
  for (std::size_t i = negative ? 1 : 0; i < e; ++i)
    if (s[i] != '.') digits += s[i];
  const int exponent = std::atoi(s.c_str() + e + 1);
  const int p = static_cast<int>(digits.size());
  std::string fixed = negative ? "-" : "";
  if (exponent >= p - 1) {
    // An integer: std::to_chars writes its exact value (123456789012345683968, not
    // 123456789012345680000), the same length as the digits and zeros.
    char whole[400];
    std::snprintf(whole, sizeof whole, "%.0f", v);
    fixed = whole;
  } else if (exponent >= 0) {
    fixed += digits.substr(0, static_cast<std::size_t>(exponent) + 1) + "." +
             digits.substr(static_cast<std::size_t>(exponent) + 1);
  } else {
    fixed += "0." + std::string(static_cast<std::size_t>(-exponent - 1), '0') + digits;
  }
  return copy_out(first, last, fixed.size() <= s.size() ? fixed : s);
}

// The longest prefix of [first, last) in from_chars' general grammar, [-](digits[.digits] |
// .digits)[(e|E)[+|-]digits] or [-](inf|infinity|nan[(chars)]) in any case, read by strtod.
std::from_chars_result from_chars_by_strtod(const char* first, const char* last, double& v) {
  const char* p = first;
  if (p != last && *p == '-') ++p;
  auto lower = [](char c) { return static_cast<char>(c >= 'A' && c <= 'Z' ? c + 32 : c); };
  auto word = [&](const char* at, const char* w) -> const char* {
    const char* q = at;
    for (; *w; ++w, ++q)
      if (q == last || lower(*q) != *w) return nullptr;
    return q;
  };
  auto digit = [](char c) { return c >= '0' && c <= '9'; };
  const char* end = nullptr;
  if (const char* inf = word(p, "inf")) {
    const char* rest = word(inf, "inity");
    end = rest ? rest : inf;
  } else if (const char* nan = word(p, "nan")) {
    end = nan;
    if (nan != last && *nan == '(') {
      const char* r = nan + 1;
      while (r != last && (digit(*r) || (lower(*r) >= 'a' && lower(*r) <= 'z') || *r == '_')) ++r;
      if (r != last && *r == ')') end = r + 1;
    }
  } else {
    const char* q = p;
    int mantissa_digits = 0;
    for (; q != last && digit(*q); ++q) ++mantissa_digits;
    if (q != last && *q == '.') {
      ++q;
      for (; q != last && digit(*q); ++q) ++mantissa_digits;
    }
    if (mantissa_digits == 0) return {first, std::errc::invalid_argument};
    end = q;
    if (q != last && (*q == 'e' || *q == 'E')) {
      const char* r = q + 1;
      if (r != last && (*r == '+' || *r == '-')) ++r;
      if (r != last && digit(*r)) {
        while (r != last && digit(*r)) ++r;
        end = r;
      }
    }
  }
  const std::string text(first, end);
  errno = 0;
  const double x = std::strtod(text.c_str(), nullptr);
  if (errno == ERANGE && (std::isinf(x) || x == 0)) return {end, std::errc::result_out_of_range};
  v = x;
  return {end, std::errc()};
}

}  // namespace detail

#if defined(__cpp_lib_to_chars)
char* to_chars_shortest(char* first, char* last, double v) {
  return std::to_chars(first, last, v).ptr;
}
std::from_chars_result from_chars(const char* first, const char* last, double& v) {
  return std::from_chars(first, last, v);
}
char* to_chars_general(char* first, char* last, double v, int precision) {
  return std::to_chars(first, last, v, std::chars_format::general, precision).ptr;
}
#else
char* to_chars_shortest(char* first, char* last, double v) {
  return detail::shortest_by_printf(first, last, v);
}
std::from_chars_result from_chars(const char* first, const char* last, double& v) {
  return detail::from_chars_by_strtod(first, last, v);
}
char* to_chars_general(char* first, char* last, double v, int precision) {
  return detail::general_by_printf(first, last, v, precision);
}
#endif

}  // namespace gmi
