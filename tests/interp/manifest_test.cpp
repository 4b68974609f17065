// Manifest parsing: every way a manifest can be wrong gives an error naming the file:line and
// field.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "error_of.hpp"
#include "gmi/core/error.hpp"
#include "gmi/interp/builder.hpp"
#include "gmi/interp/manifest.hpp"

using ::testing::HasSubstr;

namespace {

// The error of parsing `text` as the manifest /tmp/m.toml.
std::string parse_error(const std::string& text) {
  return gmi::test::error_of([&] { gmi::parse_manifest(text, "/tmp/m.toml"); });
}

const char* kHead = "[control]\naxes = [\"a\", \"b\"]\n";
std::string clips(int n, const char* extra = "") {
  std::string s;
  for (int i = 0; i < n; ++i)
    s += "[[clip]]\nfile = \"c" + std::to_string(i) + ".bvh\"\ncontrol = [" + std::to_string(i) +
         ", " + std::to_string(i * i) + "]\n" + extra;
  return s;
}

}  // namespace

TEST(Manifest, ParsesDefaultsAndResolvesPaths) {
  auto m = gmi::parse_manifest(std::string(kHead) + clips(4), "/data/fam/m.toml");
  EXPECT_EQ(m.name, "m");
  EXPECT_EQ(m.mode, gmi::Mode::PerPose);
  EXPECT_EQ(m.dimension(), 2);
  ASSERT_EQ(m.clips.size(), 4u);
  EXPECT_EQ(m.clips[2].name, "c2");
  EXPECT_EQ(m.clips[2].file, std::filesystem::path("/data/fam/c2.bvh"));
  EXPECT_EQ((*m.clips[3].control)[1], 9.0);
  EXPECT_EQ(m.clips[1].line, 6);
  EXPECT_TRUE(m.variogram.p.is_auto());
  EXPECT_EQ(m.alignment.window, 5);
}

TEST(Manifest, ReadsEverySection) {
  auto m = gmi::parse_manifest(
      "name = \"walk\"\nup = \"Z\"\nmode = \"rbf\"\nreference = \"c1\"\n"
      "[control]\naxes = [\"f\", \"l\"]\nunits = [\"cm\", \"cm\"]\nscales = [2, 3]\n"
      "extractor = \"root-displacement\"\n"
      "[alignment]\nwindow = 7\nmax_run = 2\ngait = true\nstrides = 3\n"
      "[variogram]\nbins = 12\np = 1.5\n" +
          clips(4),
      "/x/walk.toml");
  EXPECT_EQ(m.up, gmi::UpAxis::Z);
  EXPECT_EQ(m.mode, gmi::Mode::Rbf);
  EXPECT_EQ(m.reference, "c1");
  EXPECT_EQ(m.scales, (std::vector<double>{2, 3}));
  EXPECT_EQ(m.extractor.kind, gmi::ExtractorKind::RootDisplacement);
  EXPECT_EQ(m.alignment.window, 7);
  EXPECT_EQ(m.alignment.max_run, 2);
  EXPECT_TRUE(m.alignment.gait);
  EXPECT_EQ(m.alignment.strides, 3);
  EXPECT_EQ(m.variogram.bins, 12);
  EXPECT_EQ(*m.variogram.p.fixed, gmi::geostat::VariogramShape::stable(1.5));
}

TEST(Manifest, UnknownKeyNamesLineAndKey) {
  EXPECT_THAT(parse_error(std::string(kHead) + "extracter = \"x\"\n" + clips(4)),
              HasSubstr("/tmp/m.toml:3: unknown key 'extracter' in [control]"));
}

TEST(Manifest, NotToml) {
  EXPECT_THAT(parse_error("[control\naxes = 1\n"), HasSubstr("/tmp/m.toml:1: not valid TOML"));
}

TEST(Manifest, MissingControlTable) {
  EXPECT_THAT(parse_error(clips(4)), HasSubstr("missing [control] table"));
}

TEST(Manifest, WrongControlVectorSize) {
  std::string text = std::string(kHead) + clips(3) + "[[clip]]\nfile = \"x.bvh\"\ncontrol = [1]\n";
  EXPECT_THAT(parse_error(text),
              HasSubstr("/tmp/m.toml:14: clip 'x': 'control' has 1 values but there are 2 axes"));
}

TEST(Manifest, TooFewSamplesForTheDimension) {
  EXPECT_THAT(parse_error(std::string(kHead) + clips(3)),
              HasSubstr("3 clip(s) for 2 control axes: the linear trend needs at least D + 2 = 4"));
}

TEST(Manifest, MissingControlWithExplicitExtractor) {
  std::string text = std::string(kHead) + clips(3) + "[[clip]]\nfile = \"x.bvh\"\n";
  EXPECT_THAT(parse_error(text), HasSubstr("clip 'x' has no 'control'"));
}

TEST(Manifest, DuplicateClipName) {
  std::string text =
      std::string(kHead) + clips(4) + "[[clip]]\nfile = \"c1.bvh\"\ncontrol = [9, 9]\n";
  EXPECT_THAT(parse_error(text), HasSubstr("duplicate clip name 'c1'"));
}

TEST(Manifest, BadModeAndExtractorAndP) {
  EXPECT_THAT(parse_error("mode = \"kriging\"\n" + std::string(kHead) + clips(4)),
              HasSubstr("/tmp/m.toml:1: unknown mode \"kriging\""));
  EXPECT_THAT(parse_error(std::string(kHead) + "extractor = \"end-effector\"\n" + clips(4)),
              HasSubstr("the end-effector extractor needs 'joint'"));
  EXPECT_THAT(parse_error(std::string(kHead) + "extractor = \"mean-speed\"\n" + clips(4)),
              HasSubstr("measures 1 value(s) but 'axes' has 2"));
  EXPECT_THAT(parse_error(std::string(kHead) + clips(4) + "[variogram]\np = 3\n"),
              HasSubstr("'p': the stable exponent p must be in (0, 2], got 3"));
  EXPECT_THAT(parse_error(std::string(kHead) + clips(4) + "[variogram]\np = 0\n"),
              HasSubstr("use sph for the spherical model"));
  EXPECT_THAT(parse_error(std::string(kHead) + clips(4) + "[variogram]\np = \"gauss\"\n"),
              HasSubstr("'gauss' is not a variogram exponent"));
  EXPECT_EQ(
      gmi::parse_manifest(std::string(kHead) + clips(4) + "[variogram]\np = \"sph\"\n", "/x/m.toml")
          .variogram.p.fixed,
      gmi::geostat::VariogramShape::spherical());
}

TEST(Manifest, ReferenceMustBeAClip) {
  EXPECT_THAT(parse_error("reference = \"nope\"\n" + std::string(kHead) + clips(4)),
              HasSubstr("reference clip 'nope' is not a [[clip]] name"));
}

TEST(Manifest, AlignmentFieldsAreChecked) {
  EXPECT_THAT(parse_error(std::string(kHead) + clips(4) + "[alignment]\nwindow = 4\n"),
              HasSubstr("'window' must be an odd number >= 1"));
  EXPECT_THAT(
      parse_error(std::string(kHead) + clips(4) + "[alignment]\nsegment_foot = \"middle\"\n"),
      HasSubstr("'segment_foot' must be \"left\" or \"right\""));
}

TEST(Manifest, PerPoseKernelKeys) {
  const auto m = gmi::parse_manifest(std::string(kHead) + clips(4) +
                                         "[variogram]\nkernel = \"scalar\"\npool = 2\nnugget = "
                                         "true\np_criterion = \"positions\"\n",
                                     "/x/m.toml");
  EXPECT_TRUE(m.variogram.scalar_kernel);
  EXPECT_EQ(m.variogram.pool, 2);
  EXPECT_TRUE(m.variogram.nugget);
  EXPECT_EQ(m.variogram.p_criterion, "positions");
  const gmi::BuildSettings bs = gmi::BuildSettings::from(m);
  EXPECT_FALSE(bs.pairwise_kernel);
  EXPECT_EQ(bs.pose_kernel.pool_half_width, 2);
  EXPECT_EQ(bs.p_criterion, gmi::PCriterion::Positions);
  EXPECT_THAT(parse_error(std::string(kHead) + clips(4) + "[variogram]\nkernel = \"gauss\"\n"),
              HasSubstr("'kernel' must be \"pairwise\" or \"scalar\""));
  EXPECT_THAT(parse_error(std::string(kHead) + clips(4) + "[variogram]\npool = 101\n"),
              HasSubstr("pool"));
  EXPECT_THAT(parse_error(std::string(kHead) + clips(4) + "[variogram]\nnugget = 1\n"),
              HasSubstr("'nugget' must be true or false"));
  // Defaults: the pairwise kernel, pooled over +-4 frames, no nugget, p by the constraint.
  const gmi::BuildSettings d =
      gmi::BuildSettings::from(gmi::parse_manifest(std::string(kHead) + clips(4), "/x/m.toml"));
  EXPECT_TRUE(d.pairwise_kernel);
  EXPECT_EQ(d.pose_kernel.pool_half_width, 4);
  EXPECT_FALSE(d.pose_kernel.nugget);
  EXPECT_EQ(d.p_criterion, gmi::PCriterion::Control);
  EXPECT_FALSE(d.anisotropy);
}

TEST(Manifest, AnisotropyKey) {
  const auto m = gmi::parse_manifest(
      std::string(kHead) + clips(4) + "[variogram]\nanisotropy = true\n", "/x/m.toml");
  EXPECT_TRUE(m.variogram.anisotropy);
  EXPECT_TRUE(gmi::BuildSettings::from(m).anisotropy);
  EXPECT_THAT(parse_error(std::string(kHead) + clips(4) + "[variogram]\nanisotropy = \"yes\"\n"),
              HasSubstr("'anisotropy' must be true or false"));
}

TEST(Manifest, PoseTrendKey) {
  for (const char* v : {"two-step", "constant", "auto"}) {
    auto m = gmi::parse_manifest(std::string(kHead) + "[variogram]\npose_trend = \"" + v + "\"\n" +
                                     clips(4),
                                 "/tmp/m.toml");
    EXPECT_EQ(m.variogram.pose_trend, std::string(v) == "two-step" ? "" : v);
    const gmi::BuildSettings s = gmi::BuildSettings::from(m);
    EXPECT_EQ(s.choose_pose_trend, std::string(v) == "auto");
    EXPECT_EQ(s.pose_trend, std::string(v) == "constant" ? gmi::PoseTrend::Constant
                                                         : gmi::PoseTrend::TwoStep);
  }
  EXPECT_THAT(parse_error(std::string(kHead) + "[variogram]\npose_trend = \"linear\"\n" + clips(4)),
              HasSubstr("/tmp/m.toml:4: 'pose_trend' must be \"two-step\""));
  // The textbook universal form left the builder (issue 25): a manifest naming it is told which
  // values are accepted.
  EXPECT_THAT(
      parse_error(std::string(kHead) + "[variogram]\npose_trend = \"universal\"\n" + clips(4)),
      HasSubstr("/tmp/m.toml:4: 'pose_trend' must be \"two-step\", \"constant\" or \"auto\""));
}

TEST(Manifest, KeyframesPerClip) {
  auto m = gmi::parse_manifest(std::string(kHead) + clips(4, "keyframes = [10, 40]\n"),
                               "/tmp/m.toml");
  for (const auto& c : m.clips) EXPECT_EQ(c.keyframes, (std::vector<int>{10, 40}));
  EXPECT_TRUE(gmi::parse_manifest(std::string(kHead) + clips(4), "/tmp/m.toml")
                  .clips[0]
                  .keyframes.empty());
  // Not increasing, outside `frames`, a different count in one clip, with gait windows.
  EXPECT_THAT(parse_error(std::string(kHead) + clips(4, "keyframes = [40, 40]\n")),
              HasSubstr("clip 'c0': 'keyframes' must be strictly increasing"));
  EXPECT_THAT(parse_error(std::string(kHead) + clips(4, "frames = [0, 30]\nkeyframes = [10, 40]\n")),
              HasSubstr("clip 'c0': 'keyframes' frame 40 is outside 'frames' [0, 30)"));
  EXPECT_THAT(parse_error(std::string(kHead) + clips(4, "keyframes = [-1]\n")),
              HasSubstr("'keyframes' element = -1 is out of range"));
  EXPECT_THAT(parse_error(std::string(kHead) + clips(4, "keyframes = [10, 40]\n") +
                          "[[clip]]\nfile = \"x.bvh\"\ncontrol = [9, 9]\nkeyframes = [10]\n"),
              HasSubstr("clip 'x' has 1 keyframes, clip 'c0' has 2"));
  EXPECT_THAT(parse_error(std::string(kHead) + "[alignment]\ngait = true\n" +
                          clips(4, "keyframes = [10]\n")),
              HasSubstr("'keyframes' cannot be used with [alignment] gait = true"));
}
