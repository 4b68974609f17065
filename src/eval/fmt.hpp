#pragma once
// One number through a printf format (e.g. "%.2f"), for the tables the demos and evaluations
// write. Internal to gmi::eval (one definition for every file of the module: the unity batches
// join them, so a local copy per file needed a name of its own).

#include <cstdio>
#include <string>

namespace gmi::eval::detail {

inline std::string fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

}  // namespace gmi::eval::detail
