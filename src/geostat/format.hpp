#pragma once
// Number formatting for geostat's error messages (internal to the module).

#include <cstdio>
#include <string>

namespace gmi::geostat {

// Three significant digits, e.g. "1.5e-08" (for messages, not for data).
inline std::string sci(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", x);
  return buf;
}

}  // namespace gmi::geostat
