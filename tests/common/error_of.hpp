#pragma once
// error_of(f): the message of the gmi::Error that f() throws, for matching with HasSubstr; a
// fixed text when f() throws none, so that the match fails and names what happened. Other
// exceptions propagate (the test fails with them).

#include <string>
#include <utility>

#include "gmi/core/error.hpp"

namespace gmi::test {

inline constexpr const char* kNoError = "(no gmi::Error thrown)";

template <class F>
std::string error_of(F&& f) {
  try {
    std::forward<F>(f)();
  } catch (const gmi::Error& e) {
    return e.what();
  }
  return kNoError;
}

}  // namespace gmi::test
