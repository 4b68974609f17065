// Constraint correction at synthesis (runtime/aim.hpp) on the reaching family, whose ground truth
// is known: aiming reduces the control error, is exact at a sample, keeps the best iterate, and is
// refused for an extractor that measures nothing.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "gmi/core/error.hpp"
#include "gmi/core/io.hpp"
#include "gmi/gen/family.hpp"
#include "gmi/gen/reach.hpp"
#include "gmi/runtime/aim.hpp"
#include "gmi/interp/builder.hpp"
#include "gmi/runtime/extract.hpp"
#include "gmi/interp/manifest_writer.hpp"
#include "gmi/runtime/synthesizer.hpp"
#include "reach_family.hpp"
#include "test_paths.hpp"
#include "walk_family.hpp"

namespace fs = std::filesystem;
using ::testing::HasSubstr;

namespace {

constexpr double kRadius = 40.0;  // gen::ReachSettings' default radius

const gmi::SampleSet& aim_samples() { return gmi::test::reach9_family_samples(); }

// Built once per mode for the binary.
std::shared_ptr<const gmi::Model> aim_model(gmi::Mode mode) {
  static std::map<gmi::Mode, std::shared_ptr<const gmi::Model>> cache;
  if (auto it = cache.find(mode); it != cache.end()) return it->second;
  gmi::SilentProgress quiet;
  gmi::BuildSettings bs = gmi::BuildSettings::from(aim_samples().manifest);
  bs.mode = mode;
  bs.variogram.p.fixed = gmi::geostat::VariogramShape::stable(1.5);  // fixed: skip the choice
  return cache[mode] = gmi::build_model(aim_samples(), bs, quiet);
}

std::shared_ptr<const gmi::Model> per_pose() { return aim_model(gmi::Mode::PerPose); }

gmi::Vec3 hand_at_end(const gmi::Motion& m) {
  const int hand = m.skeleton->index(std::string(gmi::gen::reach_hand_joint));
  return gmi::joint_positions(m, m.frames - 1).row(hand).transpose();
}
// 3D distance of the right hand at the last frame from the noise-free truth of target c (the
// motion starts with its root at the origin, heading 0, as the generator's clips do).
double hand_error(const gmi::Motion& m, const Eigen::VectorXd& c) {
  return (hand_at_end(m) - gmi::gen::reach_target(kRadius, c[0], c[1])).norm();
}
// The hand's miss of the radius (its horizontal distance from the start root's vertical axis),
// which the control (turning angle, height) leaves free.
double radius_error(const gmi::Motion& m) {
  const gmi::Vec3 h = hand_at_end(m);
  return std::abs(std::hypot(h.x(), h.z()) - kRadius);
}

// Targets on a 4 x 3 grid inside the bounds (away from the samples' own controls).
std::vector<Eigen::VectorXd> grid_targets(const gmi::Model& m) {
  std::vector<Eigen::VectorXd> out;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 3; ++j) {
      Eigen::Vector2d f((i + 0.5) / 4, (j + 0.5) / 3);
      out.emplace_back(m.lower() + f.cwiseProduct(m.upper() - m.lower()));
    }
  return out;
}

}  // namespace

TEST(Aim, ReducesTheControlErrorAndTheHandErrorOnTheReachingFamily) {
  const auto model = per_pose();
  gmi::Synthesizer synth(model);
  double plain_sq = 0, aimed_sq = 0, plain_max = 0, aimed_max = 0, plain_hand = 0,
         aimed_hand = 0;
  const auto targets = grid_targets(*model);
  for (const Eigen::VectorXd& c : targets) {
    const gmi::Motion plain = synth.synthesize(c);
    const Eigen::VectorXd c_plain =
        gmi::extract_control(plain, model->extractor(), model->body_root());
    const double e_plain = (c_plain - c).norm();
    const gmi::interp::AimResult a = gmi::interp::aim(synth, c);
    const Eigen::VectorXd c_aimed =
        gmi::extract_control(a.motion, model->extractor(), model->body_root());
    // What aim reports is what the motion it returns achieves.
    ASSERT_LT((c_aimed - a.achieved).norm(), 1e-9);
    const double e_aimed = (c_aimed - c).norm();
    EXPECT_LE(e_aimed, e_plain + 1e-12) << "never worse than plain at " << c.transpose();
    EXPECT_GE(a.syntheses, 1);
    EXPECT_LE(a.syntheses, 1 + gmi::interp::AimSettings{}.max_iterations);
    EXPECT_NEAR(a.errors.front(), a.plain_error, 1e-15);
    EXPECT_NEAR(a.errors[static_cast<std::size_t>(a.best)], a.error, 1e-15);
    plain_sq += e_plain * e_plain;
    aimed_sq += e_aimed * e_aimed;
    plain_max = std::max(plain_max, e_plain);
    aimed_max = std::max(aimed_max, e_aimed);
    plain_hand += hand_error(plain, c);
    aimed_hand += hand_error(a.motion, c);
    // Once the turning angle and the height are met, what is left of the 3D miss is the radius.
    EXPECT_NEAR(hand_error(a.motion, c), radius_error(a.motion), 0.01) << c.transpose();
  }
  const double n = static_cast<double>(targets.size());
  const double plain_rmse = std::sqrt(plain_sq / n), aimed_rmse = std::sqrt(aimed_sq / n);
  std::printf("plain RMSE %.4f MAX %.4f hand %.3f cm; aimed RMSE %.4f MAX %.4f hand %.3f cm\n",
              plain_rmse, plain_max, plain_hand / n, aimed_rmse, aimed_max, aimed_hand / n);
  // Measured: plain RMSE 4.64, MAX 8.26; aimed RMSE 0.0011, MAX 0.0024 (the tolerance, 1e-5 of
  // the ranges); mean hand error 9.88 -> 9.40 cm.
  EXPECT_GT(plain_rmse, 1.0);  // the family's systematic miss (deg, cm) is there to correct
  EXPECT_LT(aimed_rmse, 0.01 * plain_rmse);
  EXPECT_LT(aimed_max, 0.01);
  // In 3D the hand comes no farther from the truth on average; the radius is not corrected.
  EXPECT_LT(aimed_hand, plain_hand);
}

TEST(Aim, AtASamplesControlReturnsThePlainMotionThatIsTheSample) {
  // The modes whose kernels are exact at the samples (the trend alone is not; per-element is
  // left out for its build time).
  for (gmi::Mode mode : {gmi::Mode::PerPose, gmi::Mode::Rbf, gmi::Mode::BlendSpace}) {
    SCOPED_TRACE(std::string(gmi::to_string(mode)));
    const auto model = aim_model(mode);
    gmi::Synthesizer synth(model);
    for (int i = 0; i < model->samples(); ++i) {
    const Eigen::VectorXd c = model->controls().row(i).transpose();
    const gmi::Motion plain = synth.synthesize(c);
    const gmi::interp::AimResult a = gmi::interp::aim(synth, c);
    EXPECT_EQ(a.syntheses, 1) << "sample " << i << ": plain error " << a.plain_error;
    EXPECT_EQ(a.best, 0);
    EXPECT_EQ(a.control, c);
    ASSERT_EQ(a.motion.frames, plain.frames);
    EXPECT_EQ(gmi::joint_positions(a.motion), gmi::joint_positions(plain)) << "sample " << i;
    // ... and that motion is the sample: its hand is on the sample's target.
    EXPECT_LT(hand_error(a.motion, c), 1e-3) << "sample " << i;
    }
  }
}

TEST(Aim, ZeroIterationsIsThePlainSynthesis) {
  const auto model = per_pose();
  gmi::Synthesizer synth(model);
  const Eigen::VectorXd c = grid_targets(*model)[5];
  const gmi::Motion plain = synth.synthesize(c);
  gmi::interp::AimSettings as;
  as.max_iterations = 0;
  const gmi::interp::AimResult a = gmi::interp::aim(synth, c, as);
  EXPECT_EQ(a.syntheses, 1);
  EXPECT_EQ(gmi::joint_positions(a.motion), gmi::joint_positions(plain));
  EXPECT_GT(a.error, 1e-4);
}

TEST(Aim, WorksForTheBaselinesToo) {
  // The feature is model-independent: rbf aimed at the same targets misses less than rbf plain.
  const auto model = aim_model(gmi::Mode::Rbf);
  gmi::Synthesizer synth(model);
  double plain = 0, aimed = 0;
  for (const Eigen::VectorXd& c : grid_targets(*model)) {
    const gmi::interp::AimResult a = gmi::interp::aim(synth, c);
    plain += a.plain_error;
    aimed += a.error;
  }
  EXPECT_LT(aimed, 0.2 * plain);
}

TEST(Aim, ControlDifferenceWrapsTheTurningAngle) {
  gmi::ExtractorSettings ee;
  ee.kind = gmi::ExtractorKind::EndEffector;
  const Eigen::VectorXd d =
      gmi::interp::control_difference(ee, Eigen::Vector2d(-89, 50), Eigen::Vector2d(269, 48));
  EXPECT_NEAR(d[0], 2, 1e-12);
  EXPECT_NEAR(d[1], 2, 1e-12);
  gmi::ExtractorSettings root;
  root.kind = gmi::ExtractorKind::RootDisplacement;
  EXPECT_NEAR(gmi::interp::control_difference(root, Eigen::Vector2d(-89, 0),
                                              Eigen::Vector2d(269, 0))[0],
              -358, 1e-12);
}

TEST(Aim, AimWithSearchesAroundAnySynthesis) {
  const auto model = per_pose();
  gmi::Synthesizer synth(model);
  const Eigen::VectorXd c = grid_targets(*model)[5];
  // Around the model's own synthesis it is aim() itself: the same iterates, the same motion.
  const gmi::interp::AimResult a = gmi::interp::aim(synth, c);
  const gmi::interp::AimResult w = gmi::interp::aim_with(
      [&](const Eigen::VectorXd& u) { return synth.synthesize(u); }, model->extractor(),
      model->body_root(), model->lower(), model->upper(), c);
  EXPECT_EQ(w.errors, a.errors);
  EXPECT_EQ(w.control, a.control);
  EXPECT_EQ(gmi::joint_positions(w.motion), gmi::joint_positions(a.motion));
  // Around a synthesis that is off by a fixed control offset (12 deg of turn, 6 cm of height),
  // the search finds the control that undoes it: the miss falls from about the offset to about
  // the plain synthesis's own miss, and the control used is about c - offset.
  const Eigen::Vector2d offset(12.0, 6.0);
  const gmi::interp::AimResult b = gmi::interp::aim_with(
      [&](const Eigen::VectorXd& u) { return synth.synthesize(u + offset); }, model->extractor(),
      model->body_root(), model->lower(), model->upper(), c);
  const Eigen::VectorXd range = model->upper() - model->lower();
  EXPECT_GT(b.plain_error, 0.5 * offset.cwiseQuotient(range).norm());
  EXPECT_LT(b.error, std::max(a.error, 1e-5) * 10);
  EXPECT_LT((b.control + offset - a.control).cwiseQuotient(range).norm(), 0.01);
  EXPECT_THROW(gmi::interp::aim_with([&](const Eigen::VectorXd& u) { return synth.synthesize(u); },
                                     model->extractor(), model->body_root(),
                                     Eigen::Vector3d(0, 0, 0), model->upper(), c),
               gmi::Error);
}

TEST(Aim, RefusesAnExplicitExtractorAndBadSettings) {
  gmi::SampleSet s = aim_samples();
  s.manifest.extractor = gmi::ExtractorSettings{};  // explicit
  gmi::SilentProgress quiet;
  gmi::BuildSettings bs = gmi::BuildSettings::from(s.manifest);
  bs.variogram.p.fixed = gmi::geostat::VariogramShape::stable(1.5);
  auto model = gmi::build_model(s, bs, quiet);
  std::string why;
  EXPECT_FALSE(gmi::interp::aim_supported(model->extractor(), &why));
  EXPECT_THAT(why, HasSubstr("explicit"));
  gmi::Synthesizer synth(model);
  const Eigen::VectorXd c = model->controls().row(0).transpose();
  try {
    gmi::interp::aim(synth, c);
    FAIL() << "aim with an explicit extractor did not throw";
  } catch (const gmi::Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("explicit"));
  }
  gmi::Synthesizer good(per_pose());
  gmi::interp::AimSettings bad;
  bad.max_iterations = -1;
  EXPECT_THROW(gmi::interp::aim(good, c, bad), gmi::Error);
  bad = {};
  bad.tolerance = std::nan("");
  EXPECT_THROW(gmi::interp::aim(good, c, bad), gmi::Error);
  EXPECT_THROW(gmi::interp::aim(good, Eigen::Vector3d(1, 2, 3)), gmi::Error);
}

TEST(Aim, ThePlacementMovesTheMotionNotTheCorrection) {
  // The extractors measure in the motion's own control frame, so aiming a placed motion takes the
  // same steps; only the motion is moved (as H15's chains place their segments).
  const auto model = per_pose();
  gmi::Synthesizer synth(model);
  const Eigen::VectorXd c = grid_targets(*model)[7];
  const gmi::interp::AimResult here = gmi::interp::aim(synth, c);
  gmi::interp::AimSettings placed;
  placed.start.floor = Eigen::Vector2d(120, -35);
  placed.start.heading = 1.1;
  const gmi::interp::AimResult there = gmi::interp::aim(synth, c, placed);
  EXPECT_EQ(there.syntheses, here.syntheses);
  EXPECT_LT((there.control - here.control).norm(), 1e-9);
  EXPECT_LT((there.achieved - here.achieved).norm(), 1e-9);
  const gmi::Vec3 a = hand_at_end(here.motion), b = hand_at_end(there.motion);
  EXPECT_NEAR(std::hypot(b.x() - 120, b.z() + 35), std::hypot(a.x(), a.z()), 1e-6);
  EXPECT_GT((a - b).norm(), 50);  // it did move
}

TEST(Aim, GaitWindowsRootDisplacementOnRealWalks) {
  // Six Bandai walks (two straight, two turning left, two right; two strides from a left-foot
  // contact, control = root displacement in the facing frame): the gait extractor is aimed the
  // same way, and the placed, foot-locked motion meets the displacement.
  const gmi::Manifest loaded = gmi::test::bandai_walk_manifest(
      "aim_walk", "walk6",
      {"dataset-2_walk_normal_001",
       "dataset-2_walk_normal_022",
       "dataset-2_walk-turn-left_normal_001",
       "dataset-2_walk-turn-left_normal_018",
       "dataset-2_walk-turn-right_normal_001",
       "dataset-2_walk-turn-right_normal_021"});
  gmi::SilentProgress quiet;
  gmi::BuildSettings bs = gmi::BuildSettings::from(loaded);
  bs.variogram.p.fixed = gmi::geostat::VariogramShape::stable(0.5);  // the walks' choice
  const auto model = gmi::build_model(gmi::prepare_samples(loaded, quiet), bs, quiet);
  ASSERT_EQ(model->extractor().gait_strides, 2);
  gmi::Synthesizer synth(model);
  gmi::interp::AimSettings as;
  as.start.floor = Eigen::Vector2d(300, -120);
  as.start.heading = -0.7;
  double plain = 0, aimed = 0;
  for (const Eigen::VectorXd& c : grid_targets(*model)) {
    const gmi::interp::AimResult a = gmi::interp::aim(synth, c, as);
    const Eigen::VectorXd achieved =
        gmi::extract_control(a.motion, model->extractor(), model->body_root());
    ASSERT_LT((achieved - a.achieved).norm(), 1e-9);
    plain = std::max(plain, a.plain_error);
    aimed = std::max(aimed, a.error);
  }
  std::printf("walks: worst plain miss %.3g, aimed %.3g (of the axes' ranges)\n", plain, aimed);
  // Measured: worst plain miss 0.026 of the ranges (about 3-5 cm), aimed 3.2e-6.
  EXPECT_GT(plain, 1e-3);  // there is something to correct
  EXPECT_LT(aimed, 1e-5);  // every target met within the tolerance
}

// align_clip (sample_set.hpp) aligns one more clip as prepare_samples aligns the samples: a
// sample's own clip gets that sample's warp and pose vectors back.
TEST(AlignClip, ASamplesOwnClipGetsItsWarpAndPoseVectorsBack) {
  const gmi::SampleSet& s = aim_samples();
  const int i = s.reference == 0 ? 1 : 0;
  const gmi::AlignedClip a = gmi::align_clip(s, s.clips[i], s.names[i]);
  ASSERT_EQ(a.values.rows(), s.frames());
  ASSERT_EQ(a.values.cols(), s.channels());
  ASSERT_EQ(a.aligned.frames, s.frames());
  double values = 0, warp = 0;
  for (int t = 0; t < s.frames(); ++t) {
    values = std::max(values, (a.values.row(t) - s.values[t].row(i)).cwiseAbs().maxCoeff());
    warp = std::max(warp, std::abs(a.warp(t) - s.warps[i](t)));
  }
  EXPECT_LT(values, 1e-9);
  EXPECT_LT(warp, 1e-9);
}

// The noise-free truth of a target, aligned: its last aligned frame is its last frame (the warp
// keeps the corners), so the decoded pose vectors put the hand on the target; and it differs from
// the noisy sample at the same control (the noise is what the samples add).
TEST(AlignClip, TheAlignedTruthEndsOnItsTargetThroughTheSynthesizersDecoding) {
  const gmi::SampleSet& s = aim_samples();
  const int i = s.reference == 0 ? 1 : 0;
  gmi::gen::ReachSettings rs;
  const Eigen::VectorXd c = s.controls.row(i).transpose();
  const gmi::Motion truth = gmi::gen::reach_motion(rs, c[0], c[1], std::nullopt);
  const gmi::AlignedClip a = gmi::align_clip(s, truth, "truth");
  const int T = s.frames();
  EXPECT_NEAR(a.warp(T - 1), truth.frames - 1, 1e-9);
  gmi::Synthesizer syn(per_pose());
  const gmi::Motion m = syn.synthesize_poses(a.values.transpose());
  EXPECT_LT(hand_error(m, c), 1e-6);
  double differs = 0;
  for (int t = 0; t < T; ++t)
    differs = std::max(differs, (a.values.row(t) - s.values[t].row(i)).cwiseAbs().maxCoeff());
  EXPECT_GT(differs, 1e-3);
}
