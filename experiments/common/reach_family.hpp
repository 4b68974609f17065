#pragma once
// The experiments' shared pieces of the reaching family: the demo's family for a seed, and the
// demo's judges of a synthesized reach (the control error and the hand's 3D error against the
// noise-free target). The family is prepared by the benchmarks' helper (bench/common).

#include <cstdint>
#include <filesystem>
#include <string>

#include "gmi/gen/family.hpp"
#include "gmi/gen/reach.hpp"
#include "gmi/runtime/aim.hpp"
#include "gmi/runtime/extract.hpp"
#include "gmi/runtime/model.hpp"
#include "gmi/interp/sample_set.hpp"
#include "reach_samples.hpp"

namespace gmi::bench {

// `gmi demo`'s reaching family for an experiment's seed: 16 clips, the generator's noise times
// noise_scale (0: every clip its noise-free truth), written to the temporary folder
// "<name>_<seed>" (the caller removes it).
struct ReachFamily {
  std::filesystem::path dir;
  gen::ReachSettings settings;
  SampleSet samples;
};
inline ReachFamily demo_reach_family(const std::string& name, int seed, double noise_scale = 1.0) {
  ReachFamily f;
  f.dir = std::filesystem::temp_directory_path() / (name + "_" + std::to_string(seed));
  f.settings.samples = 16;
  f.settings.seed = static_cast<std::uint64_t>(seed);
  f.settings.noise_scale = noise_scale;
  f.settings.noise = noise_scale > 0;
  f.samples = reach_family_samples(f.dir, f.settings);
  return f;
}

// The demo's judges of a reach synthesized for control c = (turn, height): the control error
// ||c - c_hat|| measured with `model`'s extractor, and the distance of the right hand at the last
// frame from the noise-free target at `radius` (gen::reach_target).
struct ReachJudge {
  const Model* model = nullptr;
  double radius = 40;
  int hand = 0;
  ReachJudge(const Model& m, double target_radius)
      : model(&m),
        radius(target_radius),
        hand(m.skeleton()->index(std::string(gen::reach_hand_joint))) {}
  double control(const Motion& motion, const Eigen::VectorXd& c) const {
    const Eigen::VectorXd ch = extract_control(motion, model->extractor(), model->body_root());
    return interp::control_difference(model->extractor(), ch, c).norm();
  }
  double hand_error(const Motion& motion, const Eigen::VectorXd& c) const {
    const Vec3 p = joint_positions(motion, motion.frames - 1).row(hand).transpose();
    return (p - gen::reach_target(radius, c[0], c[1])).norm();
  }
};

}  // namespace gmi::bench
