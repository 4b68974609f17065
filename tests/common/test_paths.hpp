#pragma once
// Paths for tests. shared_dir() is ../shared beside the repo (real mocap, gstat oracle): a test
// that needs it fails loudly when it is missing, it never skips.

#include <gtest/gtest.h>

#include <unistd.h>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

namespace gmi::test {

inline std::filesystem::path source_dir() {
  return GMI_SOURCE_DIR;
}
inline std::filesystem::path fixture(const std::string& name) {
  return std::filesystem::path(GMI_TEST_DATA) / name;
}

// The scratch root of this test process, <tmp>/gmi_test_<pid> (ctest runs test processes in
// parallel, so two processes never share one). Created on first use (emptied first: a stale
// folder of an earlier process with the same pid is removed) and removed with everything in it
// when the process exits normally.
class ScratchRoot {
 public:
  static const std::filesystem::path& path() {
    static const ScratchRoot root;
    return root.path_;
  }
  ScratchRoot(const ScratchRoot&) = delete;
  ScratchRoot& operator=(const ScratchRoot&) = delete;
  ~ScratchRoot() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }

 private:
  ScratchRoot()
      : path_(std::filesystem::temp_directory_path() / ("gmi_test_" + std::to_string(::getpid()))) {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
    std::filesystem::create_directories(path_);
  }
  std::filesystem::path path_;
};

// A scratch folder of this test process: <tmp>/gmi_test_<pid>/<name>, created (it may hold files
// of an earlier test of the same process that used the same name). Removed with the root at exit.
inline std::filesystem::path scratch(const std::string& name) {
  std::filesystem::path p = ScratchRoot::path() / name;
  std::filesystem::create_directories(p);
  return p;
}

// A fresh, empty scratch folder for one test, removed with its content when the object goes out
// of scope: <tmp>/gmi_test_<pid>/<name>.
struct ScratchDir {
  const std::filesystem::path path;
  explicit ScratchDir(const std::string& name) : path(ScratchRoot::path() / name) {
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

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

// Every .bvh file under ../shared/data/mocap, sorted.
inline std::vector<std::filesystem::path> mocap_bvh_files() {
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::recursive_directory_iterator(mocap()))
    if (e.is_regular_file() && e.path().extension() == ".bvh") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

// The count the mocap README states in its line "Total: N BVH files, ..." (the data's own
// account, so that the tests follow it when files are added).
inline std::size_t mocap_readme_total() {
  std::ifstream in(mocap("README.md"));
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string key = "Total: ";
  const auto at = text.find(key);
  if (at == std::string::npos)
    throw std::runtime_error("shared/data/mocap/README.md has no line 'Total: N BVH files'");
  return static_cast<std::size_t>(std::stoul(text.substr(at + key.size())));
}

}  // namespace gmi::test
