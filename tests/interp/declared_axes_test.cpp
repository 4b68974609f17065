// Mixed controls (issue 30): axes measured by the extractor and axes declared per clip or per
// [[group]] of clips (a style such as energy), parsed with errors that name the file, line and
// field, written back, and built from real walks of three styles.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "error_of.hpp"
#include "gmi/align/facing.hpp"
#include "gmi/core/io.hpp"
#include "gmi/runtime/aim.hpp"
#include "gmi/interp/builder.hpp"
#include "gmi/interp/manifest.hpp"
#include "gmi/interp/manifest_writer.hpp"
#include "gmi/interp/sample_set.hpp"
#include "gmi/runtime/synthesizer.hpp"
#include "gmi/metrics/motion_metrics.hpp"
#include "test_paths.hpp"
#include "walk_family.hpp"

using ::testing::HasSubstr;

namespace {

std::string declared_error(const std::string& text) {
  return gmi::test::error_of([&] { gmi::parse_manifest(text, "/tmp/m.toml"); });
}

// Lines 1-5; clips from line 6, three lines each (c0 at 6, c1 at 9, ...).
const char* kDeclaredHead =
    "[control]\n"
    "axes = [\"forward\", \"left\", \"energy\"]\n"
    "units = [\"cm\", \"cm\", \"\"]\n"
    "extractor = \"root-displacement\"\n"
    "declared = [\"energy\"]\n";

std::string walk_clips(int n, const std::string& style) {
  std::string s;
  for (int i = 0; i < n; ++i)
    s += "[[clip]]\nname = \"w_" + style + "_" + std::to_string(i) + "\"\nfile = \"w" + style +
         std::to_string(i) + ".bvh\"\n";
  return s;
}

}  // namespace

TEST(DeclaredAxes, GroupsAndClipsGiveTheDeclaredValues) {
  const std::string text = std::string(kDeclaredHead) + walk_clips(3, "tired") +
                           walk_clips(2, "brisk") +
                           "[[clip]]\nname = \"w_brisk_9\"\nfile = \"x.bvh\"\n"
                           "declared = { energy = 0.8 }\n"
                           "[[group]]\nclips = [\"w_tired_*\"]\ndeclared = { energy = 0 }\n"
                           "[[group]]\nclips = \"w_brisk_?\"\ndeclared = { energy = 1 }\n";
  const gmi::Manifest m = gmi::parse_manifest(text, "/data/m.toml");
  EXPECT_EQ(m.dimension(), 3);
  EXPECT_EQ(m.measured(), 2);
  EXPECT_EQ(m.declared, std::vector<std::string>{"energy"});
  ASSERT_EQ(m.clips.size(), 6u);
  ASSERT_EQ(m.groups.size(), 2u);
  EXPECT_EQ(m.groups[0].line, 25);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(m.clips[i].declared_values, std::vector<double>{0});
  EXPECT_EQ(m.clips[3].declared_values, std::vector<double>{1});
  // The clip's own value wins over its group's.
  EXPECT_EQ(m.clips[5].declared_values, std::vector<double>{0.8});
  EXPECT_FALSE(m.clips[5].control);

  // Written back and read again: the same declared axes, groups and values.
  gmi::Manifest copy = m;
  copy.path = "/data/m.toml";
  const gmi::Manifest again = gmi::parse_manifest(gmi::manifest_text(copy), "/data/m.toml");
  EXPECT_EQ(again.declared, m.declared);
  ASSERT_EQ(again.groups.size(), 2u);
  EXPECT_EQ(again.groups[1].clips, std::vector<std::string>{"w_brisk_?"});
  for (std::size_t i = 0; i < m.clips.size(); ++i)
    EXPECT_EQ(again.clips[i].declared_values, m.clips[i].declared_values) << i;
  EXPECT_EQ(again.units, m.units);
}

TEST(DeclaredAxes, EveryMistakeNamesFileLineAndField) {
  const std::string groups = "[[group]]\nclips = [\"w_*\"]\ndeclared = { energy = 0.5 }\n";
  // The extractor measures 2 of 3 axes and nothing is declared.
  EXPECT_THAT(declared_error("[control]\naxes = [\"f\", \"l\", \"e\"]\n"
                             "extractor = \"root-displacement\"\n" +
                             walk_clips(5, "a")),
              HasSubstr("/tmp/m.toml:3: extractor \"root-displacement\" measures 2 value(s) but "
                        "'axes' has 3 (hint: list the axes it does not measure, the last ones, in "
                        "[control] declared"));
  // Two declared where the extractor leaves one.
  EXPECT_THAT(declared_error("[control]\naxes = [\"f\", \"l\", \"e\"]\n"
                             "extractor = \"root-displacement\"\ndeclared = [\"l\", \"e\"]\n" +
                             walk_clips(5, "a")),
              HasSubstr("/tmp/m.toml:4: extractor \"root-displacement\" measures 2 value(s) but "
                        "'axes' has 3, 2 of them declared"));
  EXPECT_THAT(declared_error("[control]\naxes = [\"f\", \"l\", \"e\"]\n"
                             "extractor = \"root-displacement\"\ndeclared = [\"mood\"]\n" +
                             walk_clips(5, "a")),
              HasSubstr("/tmp/m.toml:4: declared axis 'mood' is not one of 'axes'"));
  EXPECT_THAT(declared_error("[control]\naxes = [\"e\", \"f\", \"l\"]\n"
                             "extractor = \"root-displacement\"\ndeclared = [\"e\"]\n" +
                             walk_clips(5, "a")),
              HasSubstr("/tmp/m.toml:4: the declared axes must be the last 1 of 'axes', in order"));
  // A clip without a value (no group matches it): its [[clip]] line.
  EXPECT_THAT(declared_error(std::string(kDeclaredHead) + walk_clips(4, "a") +
                             "[[clip]]\nname = \"other\"\nfile = \"o.bvh\"\n" + groups),
              HasSubstr("/tmp/m.toml:18: clip 'other' has no value for declared axis 'energy' "
                        "(hint: give it declared = { energy = ... } or a [[group]] whose clips "
                        "match it)"));
  // A key that is not a declared axis, and a value that is not a number: their own lines.
  EXPECT_THAT(declared_error(std::string(kDeclaredHead) + walk_clips(4, "a") +
                             "[[clip]]\nfile = \"o.bvh\"\ndeclared = { speed = 1 }\n"),
              HasSubstr("/tmp/m.toml:20: clip 'o': 'speed' is not a declared axis (hint: "
                        "declared axes: energy)"));
  EXPECT_THAT(declared_error(std::string(kDeclaredHead) + walk_clips(4, "a") +
                             "[[clip]]\nfile = \"o.bvh\"\ndeclared = { energy = \"high\" }\n"),
              HasSubstr("/tmp/m.toml:20: clip 'o': declared 'energy' must be a number"));
  EXPECT_THAT(declared_error(std::string(kDeclaredHead) + walk_clips(5, "a") +
                             "[[group]]\nclips = [\"w_a_*\", \"run_*\"]\ndeclared = { energy = 1 "
                             "}\n"),
              HasSubstr("/tmp/m.toml:22: [[group]] clips pattern 'run_*' matches no clip"));
  EXPECT_THAT(declared_error(std::string(kDeclaredHead) + walk_clips(5, "a") + groups +
                             "[[group]]\nclips = [\"w_a_1\"]\ndeclared = { energy = 1 }\n"),
              HasSubstr("/tmp/m.toml:9: clip 'w_a_1' gets declared 'energy' from two [[group]]s, "
                        "/tmp/m.toml:21 and /tmp/m.toml:24"));
  EXPECT_THAT(
      declared_error(std::string(kDeclaredHead) + walk_clips(5, "a") +
                     "[[clip]]\nname = \"w_c\"\nfile = \"c.bvh\"\ncontrol = [1, 2, 3]\n" + groups),
      HasSubstr("/tmp/m.toml:21: clip 'w_c' gives 'control' (every axis), and the "
                "[[group]] at /tmp/m.toml:25 declares 'energy' for it"));
  EXPECT_THAT(declared_error(std::string(kDeclaredHead) + walk_clips(5, "a") +
                             "[[clip]]\nfile = \"c.bvh\"\ncontrol = [1, 2, 3]\n"
                             "declared = { energy = 1 }\n"),
              HasSubstr("/tmp/m.toml:24: clip 'c' gives both 'control' (every axis) and "
                        "'declared'"));
  EXPECT_THAT(
      declared_error("[control]\naxes = [\"a\", \"b\"]\nextractor = "
                     "\"root-displacement\"\n" +
                     walk_clips(4, "a") + "[[group]]\nclips = \"w_*\"\ndeclared = { a = 1 }\n"),
      HasSubstr("/tmp/m.toml:16: [[group]] without declared axes"));
  EXPECT_THAT(declared_error(std::string(kDeclaredHead) + walk_clips(5, "a") +
                             "[[group]]\ndeclared = { energy = 1 }\n"),
              HasSubstr("/tmp/m.toml:21: [[group]] without 'clips'"));
  EXPECT_THAT(declared_error(std::string(kDeclaredHead) + walk_clips(5, "a") +
                             "[[group]]\nclips = \"w_*\"\nenergy = 1\n"),
              HasSubstr("/tmp/m.toml:23: unknown key 'energy' in [[group]]"));
}

// With the explicit extractor every axis may be declared: clips then need no `control`.
TEST(DeclaredAxes, ExplicitFamiliesMayDeclareEveryAxis) {
  const gmi::Manifest m = gmi::parse_manifest(
      "[control]\naxes = [\"mood\"]\ndeclared = [\"mood\"]\n" + walk_clips(3, "a") +
          "[[clip]]\nfile = \"b.bvh\"\ncontrol = [4]\n"
          "[[group]]\nclips = \"w_a_*\"\ndeclared = { mood = 2 }\n",
      "/tmp/m.toml");
  EXPECT_EQ(m.measured(), 0);
  EXPECT_EQ(m.clips[1].declared_values, std::vector<double>{2});
  EXPECT_TRUE(m.clips[3].declared_values.empty());
  EXPECT_EQ((*m.clips[3].control)[0], 4);
}

// Nine real walks of three styles (a straight walk, a left turn and a right turn each), forward
// and left measured, energy declared per group: the model is 3D, its measured axes are what the
// 2D walk manifest measures, it reproduces its samples, and aiming corrects the measured axes
// while the declared one stays as asked.
TEST(DeclaredAxes, RealWalksOfThreeStylesBuildA3DModel) {
  const std::vector<std::string> clips = {"dataset-2_walk_exhausted_001",
                                          "dataset-2_walk-turn-left_exhausted_005",
                                          "dataset-2_walk-turn-right_exhausted_009",
                                          "dataset-2_walk_normal_004",
                                          "dataset-2_walk-turn-left_normal_033",
                                          "dataset-2_walk-turn-right_normal_001",
                                          "dataset-2_walk_active_003",
                                          "dataset-2_walk-turn-left_active_006",
                                          "dataset-2_walk-turn-right_active_002"};
  const gmi::Manifest flat = gmi::test::bandai_walk_manifest("declared_walks", "flat", clips);
  const gmi::Manifest loaded = gmi::test::with_energy_by_style(flat, "declared_walks");
  gmi::SilentProgress quiet;
  const gmi::SampleSet flat_samples = gmi::prepare_samples(flat, quiet);
  const gmi::SampleSet samples = gmi::prepare_samples(loaded, quiet);
  ASSERT_EQ(samples.size(), 9);
  ASSERT_EQ(samples.controls.cols(), 3);
  for (int i = 0; i < 9; ++i) {
    EXPECT_EQ(samples.controls(i, 2), 0.5 * (i / 3)) << samples.names[i];
    EXPECT_NEAR((samples.controls.row(i).head<2>() - flat_samples.controls.row(i)).norm(), 0, 1e-9);
  }
  gmi::BuildSettings bs = gmi::BuildSettings::from(loaded);
  bs.variogram.p.fixed = gmi::geostat::VariogramShape::stable(1.0);
  const auto model = gmi::build_model(samples, bs, quiet);
  EXPECT_EQ(model->dimension(), 3);
  EXPECT_EQ(model->axes()[2], "energy");
  EXPECT_EQ(model->lower()[2], 0);
  EXPECT_EQ(model->upper()[2], 1);
  EXPECT_EQ(model->extractor().dimension(), 2);
  // Saved and loaded: the declared axis is the one after the extractor's.
  const auto reloaded = gmi::Model::deserialize(model->serialize(), "styles");
  EXPECT_EQ(reloaded->dimension(), 3);

  gmi::Synthesizer syn(model);
  // At a sample's control the kriging reproduces the sample: its captured window, its
  // displacement.
  const int x = 4;  // dataset-2_walk-turn-left_normal_033: forward 192, left 103 cm
  const Eigen::VectorXd c = samples.controls.row(x).transpose();
  const gmi::Motion at_sample = syn.synthesize(c);
  EXPECT_LT(
      gmi::pose_error(at_sample, samples.clips[x], samples.body_root, gmi::PoseErrorSettings{2}),
      0.5);
  EXPECT_LT(gmi::displacement_error(at_sample, c.head<2>(), samples.body_root, 2), 1.0);
  // Aimed between the styles: the measured axes corrected, energy kept.
  const Eigen::Vector3d target(210, 0, 0.25);
  const gmi::interp::AimResult a = gmi::interp::aim(syn, target);
  ASSERT_EQ(a.achieved.size(), 3);
  EXPECT_EQ(a.control[2], 0.25);
  EXPECT_EQ(a.achieved[2], 0.25);
  EXPECT_LE(a.error, a.plain_error);
  EXPECT_NEAR(
      (gmi::align::window_displacement(a.motion, samples.body_root, 2) - target.head<2>()).norm(),
      0, 0.5);
}
