// The demo's claim, on the generator's ground truth: a per-pose synthesis at control vectors no
// sample has lands the hand near the noise-free motion's hand (which is exactly on the target).

#include <gtest/gtest.h>

#include <filesystem>

#include "gmi/gen/family.hpp"
#include "gmi/interp/builder.hpp"
#include "gmi/runtime/synthesizer.hpp"
#include "test_paths.hpp"

TEST(GroundTruth, PerPoseSynthesisAtUnseenTargetsIsNearTheNoiseFreeMotion) {
  namespace fs = std::filesystem;
  const fs::path dir = gmi::test::scratch("ground_truth");
  fs::remove_all(dir);
  gmi::gen::ReachSettings rs;  // the demo's family: 16 scattered samples, seed 1
  auto family = gmi::gen::write_reach_family(dir, rs);
  gmi::SilentProgress quiet;
  gmi::Manifest manifest = gmi::load_manifest(family.manifest);
  auto model = gmi::build_model(gmi::prepare_samples(manifest, quiet),
                                gmi::BuildSettings::from(manifest), quiet);
  gmi::Synthesizer syn(model);
  const int hand = model->skeleton()->index(std::string(gmi::gen::reach_hand_joint));
  // Unseen targets spread over the range (none is a sample: the scattered layout's corners and
  // maximin points do not fall on these).
  const double targets[][2] = {{60, 60}, {110, 100}, {160, 40}, {40, 160}, {190, 150}};
  double worst = 0, sum = 0;
  for (auto& c : targets) {
    gmi::Motion truth = gmi::gen::reach_motion(rs, c[0], c[1], std::nullopt);
    gmi::Motion synth = syn.synthesize(Eigen::Vector2d(c[0], c[1]));
    const Eigen::Vector3d p_truth =
        gmi::joint_positions(truth, truth.frames - 1).row(hand).transpose();
    const Eigen::Vector3d p_synth =
        gmi::joint_positions(synth, synth.frames - 1).row(hand).transpose();
    const double e = (p_truth - p_synth).norm();
    worst = std::max(worst, e);
    sum += e;
    // The ground truth itself is on its target.
    EXPECT_LT((p_truth - gmi::gen::reach_target(rs.radius, c[0], c[1])).norm(), 0.01);
  }
  std::printf("hand distance to ground truth at 5 unseen targets: mean %.2f cm, max %.2f cm\n",
              sum / 5, worst);
  // Stated tolerance: the demo's RMSE over 500 targets is 4.2 control units (deg ~ 0.7 cm at the
  // 40 cm radius, and cm), its MAX 10.4; at these five well-covered targets we require the hand
  // within 10 cm of the truth, 6 cm on average.
  EXPECT_LT(worst, 10.0);
  EXPECT_LT(sum / 5, 6.0);
}
