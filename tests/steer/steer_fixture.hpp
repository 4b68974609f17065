#pragma once
// The walk model the steering tests drive: 9 Bandai `normal` walks (3 straight, 3 turning left, 3
// right; two strides from a left-foot contact, control = the root's floor displacement), built
// once per test binary, with its samples (the captured windows' own figures).

#include <memory>
#include <string>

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

// A model with a declared style axis (issue 30): forward and left measured, energy declared
// (exhausted 0, normal 0.5, active 1), from the nine Bandai walks of examples/walk-energy.toml
// (a straight, a left and a right turning walk of each style), built once per test binary.
struct SteerStyleWalk {
  SampleSet samples;
  std::shared_ptr<const Model> model;
  std::vector<double> energy;  // per sample
};

inline const SteerStyleWalk& steer_style_walk() {
  static const SteerStyleWalk walk = [] {
    const std::pair<const char*, double> clips[] = {
        {"dataset-2_walk_exhausted_001", 0},        {"dataset-2_walk-turn-left_exhausted_005", 0},
        {"dataset-2_walk-turn-right_exhausted_009", 0}, {"dataset-2_walk_normal_004", 0.5},
        {"dataset-2_walk-turn-left_normal_033", 0.5}, {"dataset-2_walk-turn-right_normal_001", 0.5},
        {"dataset-2_walk_active_003", 1},           {"dataset-2_walk-turn-left_active_006", 1},
        {"dataset-2_walk-turn-right_active_002", 1}};
    std::string toml =
        "name = \"walk-energy\"\n[control]\naxes = [\"forward\", \"left\", \"energy\"]\n"
        "units = [\"cm\", \"cm\", \"\"]\nextractor = \"root-displacement\"\n"
        "declared = [\"energy\"]\n[alignment]\ngait = true\n";
    const auto data = mocap("bandai-namco-research-motiondataset");
    for (const auto& [name, e] : clips)
      toml += "[[clip]]\nfile = \"" + (data / (std::string(name) + ".bvh")).generic_string() +
              "\"\ndeclared = { energy = " + std::to_string(e) + " }\n";
    const auto path = scratch("steer") / "walk-energy.toml";
    write_file_atomic(path, toml);
    const Manifest loaded = load_manifest(path);
    SilentProgress quiet;
    SteerStyleWalk w;
    w.samples = prepare_samples(loaded, quiet);
    w.model = build_model(w.samples, BuildSettings::from(loaded), quiet);
    for (int i = 0; i < w.model->samples(); ++i) w.energy.push_back(w.model->controls()(i, 2));
    return w;
  }();
  return walk;
}

}  // namespace gmi::test
