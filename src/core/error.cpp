#include "gmi/core/error.hpp"

#include <cmath>

#include "gmi/core/charconv.hpp"

namespace gmi {

std::string format_error(const std::string& where, const std::string& what,
                         const std::string& hint) {
  std::string m;
  m.reserve(where.size() + what.size() + hint.size() + 16);
  if (!where.empty()) m.append(where).append(": ");
  m.append(what);
  if (!hint.empty()) m.append(" (hint: ").append(hint).append(")");
  return m;
}

std::string shortest(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  return std::string(buf, to_chars_shortest(buf, buf + sizeof buf, v));
}

void fail(const std::string& where, const std::string& what, const std::string& hint) {
  throw Error(format_error(where, what, hint));
}

std::string printable(std::string_view s) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string r;
  r.reserve(s.size());
  for (unsigned char c : s) {
    if (c < 0x20 || c == 0x7f) {
      r += "\\x";
      r += kHex[c >> 4];
      r += kHex[c & 15];
    } else {
      r += static_cast<char>(c);
    }
  }
  return r;
}

std::string at(const std::string& file, long line) {
  if (line <= 0) return file;
  std::string s = file;
  s.append(":").append(std::to_string(line));
  return s;
}

}  // namespace gmi
