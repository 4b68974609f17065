// The interpolator on the 26 real Bandai `normal` walks (two strides from a left-foot contact,
// control = floor displacement of the root): leave-one-out accuracy of per-pose against rbf, the
// achieved displacement, and foot sliding against the captured clips' own.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <numeric>

#include "gmi/align/contacts.hpp"
#include "gmi/align/facing.hpp"
#include "gmi/core/io.hpp"
#include "gmi/eval/demo.hpp"
#include "gmi/eval/evaluate.hpp"
#include "gmi/runtime/extract.hpp"
#include "gmi/runtime/synthesizer.hpp"
#include "gmi/metrics/motion_metrics.hpp"
#include "test_paths.hpp"

namespace {

const gmi::SampleSet& walks() {
  static gmi::SampleSet s = [] {
    auto data = gmi::test::mocap("bandai-namco-research-motiondataset");
    auto path = gmi::test::scratch("walk") / "walk.toml";
    gmi::write_file_atomic(path, gmi::eval::walk_manifest_text(data));
    gmi::SilentProgress quiet;
    return gmi::prepare_samples(gmi::load_manifest(path), quiet);
  }();
  return s;
}

std::vector<int> feet() {
  return {gmi::align::resolve_foot(*walks().skeleton, "left"),
          gmi::align::resolve_foot(*walks().skeleton, "right")};
}

}  // namespace

TEST(Walk, EverySampleIsReproducedAndTheTableHolds) {
  const auto& s = walks();
  ASSERT_EQ(s.size(), 26);
  gmi::SilentProgress quiet;
  gmi::BuildSettings bs = gmi::BuildSettings::from(s.manifest);
  auto model = gmi::build_model(s, bs, quiet);
  gmi::Synthesizer syn(model);
  Eigen::VectorXd q(model->channels());
  for (int i = 0; i < s.size(); ++i) {
    syn.set_control(s.controls.row(i).transpose());
    for (int t = 0; t < model->frames(); t += 5) {
      syn.pose_vector(t, q);
      ASSERT_LT((q - s.values[t].row(i).transpose()).cwiseAbs().maxCoeff(), 1e-6) << s.names[i];
    }
    EXPECT_NEAR(syn.reliability(), 1.0, 1e-9);
  }
}

TEST(Walk, LeaveOneOutPerPoseBeatsRbfAndHitsTheDisplacement) {
  const auto& s = walks();
  gmi::SilentProgress quiet;
  gmi::FootSlidingSettings fss;
  gmi::BuildSettings bs = gmi::BuildSettings::from(s.manifest);
  bs.mode = gmi::Mode::PerPose;
  auto pose = gmi::leave_one_out(s, bs, feet(), fss, quiet);
  bs.mode = gmi::Mode::Rbf;
  auto rbf = gmi::leave_one_out(s, bs, feet(), fss, quiet);
  const auto captured = gmi::captured_sliding(s, feet(), fss);
  std::printf("LOO mean pose error: per-pose %.3f cm, rbf %.3f cm\n", pose.mean_pose_error,
              rbf.mean_pose_error);
  std::printf("LOO mean aligned joint error: per-pose %.3f cm, rbf %.3f cm\n",
              pose.mean_joint_error, rbf.mean_joint_error);
  std::printf("displacement error max: per-pose %.3f cm, rbf %.3f cm\n", pose.max_control_error,
              rbf.max_control_error);
  std::printf("foot sliding per contact: captured %.3f cm, per-pose %.3f cm, rbf %.3f cm\n",
              captured.per_contact(), pose.sliding_per_contact, rbf.sliding_per_contact);
  std::printf("planted point: captured %.3f cm, per-pose %.3f cm, rbf %.3f cm\n",
              captured.planted_per_contact(), pose.planted_sliding_per_contact,
              rbf.planted_sliding_per_contact);
  EXPECT_LT(pose.mean_pose_error, rbf.mean_pose_error);
  EXPECT_LT(pose.mean_joint_error, rbf.mean_joint_error);
  EXPECT_LT(pose.max_control_error, 2.0)
      << "every synthesized motion within 2 cm of its displacement";
  EXPECT_GT(captured.contacts, 50);
  EXPECT_GT(captured.per_contact(), 1.0);
  EXPECT_LT(captured.per_contact(), 4.0);
  EXPECT_LT(pose.sliding_per_contact, captured.per_contact() + 0.3)
      << "per-pose may add at most 0.3 cm of sliding per contact";
  // The part of the foot on the floor (the toe while it is down, else the ankle) is held by the
  // foot lock: it slides less than the capture's own.
  EXPECT_GT(captured.planted_contacts, 50);
  EXPECT_LT(pose.planted_sliding_per_contact, captured.planted_per_contact());
}

TEST(Walk, StartHeadingIsTheFacingHeadingOfTheSynthesizedWalk) {
  // gmi synth --heading: the synthesized walk faces the requested heading, measured on the motion
  // itself (travel over its first stride, align/facing.hpp), and starts at the requested floor
  // position; its displacement in its own facing frame does not depend on the placement.
  const auto& s = walks();
  gmi::SilentProgress quiet;
  gmi::BuildSettings bs = gmi::BuildSettings::from(s.manifest);
  bs.variogram.p.fixed = gmi::geostat::VariogramShape::stable(1.0);
  auto model = gmi::build_model(s, bs, quiet);
  gmi::Synthesizer syn(model);
  const Eigen::Vector2d c(230, -40);
  gmi::align::FloorPlacement start;
  start.floor = Eigen::Vector2d(100, 0);
  start.heading = 1.2;
  const gmi::Motion placed = syn.synthesize(c, start);
  const gmi::Motion origin = syn.synthesize(c);
  EXPECT_NEAR(gmi::align::window_heading(placed, model->body_root(), 2), 1.2, 1e-9);
  EXPECT_NEAR(gmi::align::window_heading(origin, model->body_root(), 2), 0.0, 1e-9);
  const auto p0 = gmi::align::placement_at(placed, model->body_root(), 0);
  EXPECT_NEAR((p0.floor - start.floor).norm(), 0.0, 1e-9);
  const Eigen::VectorXd a =
      gmi::extract_control(placed, model->extractor(), model->body_root(), "placed");
  const Eigen::VectorXd b =
      gmi::extract_control(origin, model->extractor(), model->body_root(), "origin");
  EXPECT_LT((a - b).norm(), 1e-9);
}

TEST(Walk, GmiEvalAndGmiDemoWalkGiveALeftOutWalkOnePoseError) {
  // Issue 32: gmi eval MANIFEST printed the aligned joint error (global positions on the aligned
  // timeline: 4.105 cm mean over the 26 walks) where gmi demo --walk printed the pose error (2.17
  // cm). Both now run leave_one_out: gmi eval with the manifest's settings and no feet, gmi demo
  // --walk with the mode set and both feet for the sliding. One left-out walk, both ways, and the
  // pose error computed here from its definition.
  const auto& s = walks();
  const std::string name = "dataset-2_walk-turn-left_normal_012";
  const int x = static_cast<int>(std::find(s.names.begin(), s.names.end(), name) - s.names.begin());
  ASSERT_LT(x, s.size());
  gmi::SilentProgress quiet;
  const gmi::LooResult eval =
      gmi::leave_one_out(s, gmi::BuildSettings::from(s.manifest), {}, {}, quiet, {x});
  gmi::BuildSettings bs = gmi::BuildSettings::from(s.manifest);
  bs.mode = gmi::Mode::PerPose;
  const gmi::LooResult demo = gmi::leave_one_out(s, bs, feet(), {}, quiet, {x});
  ASSERT_EQ(eval.samples.size(), 1u);
  ASSERT_EQ(demo.samples.size(), 1u);
  const gmi::LooSample& e = eval.samples[0];
  std::printf("%s: pose error %.6f cm (demo %.6f), aligned joint error %.6f cm\n", name.c_str(),
              e.pose_error, demo.samples[0].pose_error, e.joint_error);
  EXPECT_EQ(e.name, name);
  EXPECT_EQ(e.pose_error, demo.samples[0].pose_error);
  EXPECT_EQ(eval.mean_pose_error, e.pose_error);
  // The definition: the model of the other 25 (p as chosen on all 26) at the walk's control, its
  // motion against the captured window, both in their facing frame of two strides.
  bs.variogram.p.fixed = eval.p;
  for (int i = 0; i < s.size(); ++i)
    if (i != x) bs.subset.push_back(i);
  const gmi::Motion m =
      gmi::Synthesizer(gmi::build_model(s, bs, quiet)).synthesize(s.controls.row(x).transpose());
  gmi::PoseErrorSettings two_strides;
  two_strides.gait_strides = 2;
  EXPECT_EQ(gmi::pose_error(m, s.clips[x], s.body_root, two_strides), e.pose_error);
  ASSERT_EQ(static_cast<int>(e.pose_errors.size()), s.clips[x].frames);
  EXPECT_NEAR(std::accumulate(e.pose_errors.begin(), e.pose_errors.end(), 0.0) /
                  static_cast<double>(e.pose_errors.size()),
              e.pose_error, 1e-12);
  // The figures measured on the walks (gmi eval prints 1.259, and 2.319 before issue 32).
  EXPECT_NEAR(e.pose_error, 1.259, 5e-4);
  EXPECT_NEAR(e.joint_error, 2.319, 5e-4);
}
