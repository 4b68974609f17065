#include "gmi/core/error.hpp"

namespace gmi {

std::string format_error(const std::string& where, const std::string& what,
                         const std::string& hint) {
  std::string m;
  if (!where.empty()) m += where + ": ";
  m += what;
  if (!hint.empty()) m += " (hint: " + hint + ")";
  return m;
}

void fail(const std::string& where, const std::string& what, const std::string& hint) {
  throw Error(format_error(where, what, hint));
}

std::string at(const std::string& file, long line) {
  if (line <= 0) return file;
  return file + ":" + std::to_string(line);
}

}  // namespace gmi
