#pragma once
// A generated reaching family for the benchmarks (and the experiments, experiments/common):
// gen::write_reach_family into dir (emptied first), loaded and prepared (aligned samples; the
// manifest is the SampleSet's). The folder stays (callers that only need the samples remove it).

#include <filesystem>

#include "gmi/core/progress.hpp"
#include "gmi/gen/family.hpp"
#include "gmi/gen/reach.hpp"
#include "gmi/interp/manifest.hpp"
#include "gmi/interp/sample_set.hpp"

namespace gmi::bench {

inline SampleSet reach_family_samples(const std::filesystem::path& dir,
                                      const gen::ReachSettings& settings) {
  std::filesystem::remove_all(dir);
  const auto family = gen::write_reach_family(dir, settings);
  SilentProgress quiet;
  return prepare_samples(load_manifest(family.manifest), quiet);
}

}  // namespace gmi::bench
