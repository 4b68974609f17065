#pragma once
// A generated reaching family for tests: gen::write_reach_family into the scratch folder `name`
// (emptied first), loaded and prepared (aligned samples; the manifest is the SampleSet's). Tests
// keep the result in a function-static so that it is prepared once per test binary.

#include <string>

#include "gmi/core/progress.hpp"
#include "gmi/gen/family.hpp"
#include "gmi/interp/manifest.hpp"
#include "gmi/interp/sample_set.hpp"
#include "test_paths.hpp"

namespace gmi::test {

inline SampleSet reach_family_samples(const std::string& name, const gen::ReachSettings& settings) {
  const std::filesystem::path dir = scratch(name);
  std::filesystem::remove_all(dir);
  const auto family = gen::write_reach_family(dir, settings);
  SilentProgress quiet;
  return prepare_samples(load_manifest(family.manifest), quiet);
}

// The small family several test files of one binary share (9 clips, seed 5), prepared once.
inline const SampleSet& reach9_family_samples() {
  static const SampleSet s = [] {
    gen::ReachSettings rs;
    rs.samples = 9;
    rs.seed = 5;
    return reach_family_samples("reach9_seed5", rs);
  }();
  return s;
}

}  // namespace gmi::test
