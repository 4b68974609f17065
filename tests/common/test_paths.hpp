#pragma once
// Paths for tests. shared_dir() is ../shared beside the repo (real mocap, gstat oracle): a test
// that needs it fails loudly when it is missing, it never skips.

#include <gtest/gtest.h>

#include <unistd.h>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace gmi::test {

inline std::filesystem::path source_dir() {
  return GMI_SOURCE_DIR;
}
inline std::filesystem::path fixture(const std::string& name) {
  return std::filesystem::path(GMI_TEST_DATA) / name;
}

// A scratch folder private to this test process (ctest runs test processes in parallel, so two
// processes must never share one): <tmp>/gmi_test_<pid>/<name>, created.
inline std::filesystem::path scratch(const std::string& name) {
  std::filesystem::path p =
      std::filesystem::temp_directory_path() / ("gmi_test_" + std::to_string(::getpid())) / name;
  std::filesystem::create_directories(p);
  return p;
}

// ../shared/<sub>; throws (failing the test) if that folder does not exist.
inline std::filesystem::path shared(const std::string& sub = {}) {
  std::filesystem::path p = std::filesystem::path(GMI_SHARED_DIR) / sub;
  if (!std::filesystem::exists(p))
    throw std::runtime_error("required shared data missing: " + p.string() +
                             " (tests need ../shared beside the repo, as in CI)");
  return p;
}
inline std::filesystem::path mocap(const std::string& sub = {}) {
  return shared("data/mocap/" + sub);
}

}  // namespace gmi::test
