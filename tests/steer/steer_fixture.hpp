#pragma once
// The walk model the steering tests drive: 9 Bandai `normal` walks (3 straight, 3 turning left, 3
// right; two strides from a left-foot contact, control = the root's floor displacement), built
// once per test binary, with its samples (the captured windows' own figures).

#include <memory>

#include "gmi/core/progress.hpp"
#include "gmi/interp/builder.hpp"
#include "gmi/interp/sample_set.hpp"
#include "walk_family.hpp"

namespace gmi::test {

struct SteerWalk {
  SampleSet samples;
  std::shared_ptr<const Model> model;
};

inline const SteerWalk& steer_walk() {
  static const SteerWalk walk = [] {
    const Manifest loaded = bandai_walk_manifest(
        "steer", "walk9",
        {"dataset-2_walk_normal_001", "dataset-2_walk_normal_007", "dataset-2_walk_normal_022",
         "dataset-2_walk-turn-left_normal_001", "dataset-2_walk-turn-left_normal_006",
         "dataset-2_walk-turn-left_normal_018", "dataset-2_walk-turn-right_normal_001",
         "dataset-2_walk-turn-right_normal_021", "dataset-2_walk-turn-right_normal_010"});
    SilentProgress quiet;
    SteerWalk w;
    w.samples = prepare_samples(loaded, quiet);
    w.model = build_model(w.samples, BuildSettings::from(loaded), quiet);
    return w;
  }();
  return walk;
}

}  // namespace gmi::test
