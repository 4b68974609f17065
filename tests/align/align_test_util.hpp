#pragma once
// Helpers shared by the align tests: real Bandai clips from ../shared, cached per process.

#include <gmock/gmock.h>

#include <map>
#include <string>
#include <vector>

#include "gmi/motion/bvh_io.hpp"
#include "test_paths.hpp"

namespace gmi::test {

inline const Motion& bandai(const std::string& file) {
  static std::map<std::string, Motion> cache;
  auto it = cache.find(file);
  if (it == cache.end())
    it = cache.emplace(file, load_bvh(mocap("bandai-namco-research-motiondataset/" + file))).first;
  return it->second;
}

// Group A of ../shared/data/mocap/README.md: the 26 `normal` walks of dataset-2.
inline std::vector<std::string> group_a() {
  std::vector<std::string> v;
  for (const char* t : {"001", "006", "012", "013", "018", "020", "024", "031", "033", "034"})
    v.push_back(std::string("dataset-2_walk-turn-left_normal_") + t + ".bvh");
  for (const char* t : {"001", "005", "009", "010", "013", "021", "025", "026", "033", "034"})
    v.push_back(std::string("dataset-2_walk-turn-right_normal_") + t + ".bvh");
  for (const char* t : {"001", "004", "007", "013", "017", "022"})
    v.push_back(std::string("dataset-2_walk_normal_") + t + ".bvh");
  return v;
}

}  // namespace gmi::test
