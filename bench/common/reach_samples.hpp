#pragma once
// A generated reaching family for the benchmarks (and the experiments, experiments/common):
// gen::write_reach_family into dir (emptied first), loaded and prepared (aligned samples; the
// manifest is the SampleSet's). The folder stays (callers that only need the samples remove it).

#include <Eigen/Core>
#include <filesystem>
#include <vector>

#include "gmi/core/progress.hpp"
#include "gmi/gen/family.hpp"
#include "gmi/gen/random.hpp"
#include "gmi/gen/reach.hpp"
#include "gmi/interp/manifest.hpp"
#include "gmi/runtime/model.hpp"
#include "gmi/interp/sample_set.hpp"

namespace gmi::bench {

inline SampleSet reach_family_samples(const std::filesystem::path& dir,
                                      const gen::ReachSettings& settings) {
  std::filesystem::remove_all(dir);
  const auto family = gen::write_reach_family(dir, settings);
  SilentProgress quiet;
  return prepare_samples(load_manifest(family.manifest), quiet);
}

// 64 control vectors uniform in the model's bounds (seed 7): the queries the synthesis benchmarks
// time.
inline std::vector<Eigen::VectorXd> random_controls(const Model& m) {
  gen::SplitMix64 rng{7};
  std::vector<Eigen::VectorXd> out;
  for (int k = 0; k < 64; ++k) {
    Eigen::VectorXd c(m.dimension());
    for (int d = 0; d < m.dimension(); ++d)
      c[d] = m.lower()[d] + rng.uniform() * (m.upper()[d] - m.lower()[d]);
    out.push_back(c);
  }
  return out;
}

}  // namespace gmi::bench
