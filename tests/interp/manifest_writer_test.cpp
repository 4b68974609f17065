// The manifest writer: what it writes reads back as the same manifest (every section, defaults
// left out, clip paths relative to the manifest's folder), and its comment comes first.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "error_of.hpp"
#include "gmi/interp/manifest.hpp"
#include "gmi/interp/manifest_writer.hpp"
#include "test_paths.hpp"

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::StartsWith;

namespace {

// A manifest with every section away from its defaults.
gmi::Manifest everything() {
  gmi::Manifest m;
  m.path = "/data/fam/walk.toml";
  m.name = "walk";
  m.up = gmi::UpAxis::Z;
  m.mode = gmi::Mode::PerElement;
  m.root_per_element = true;
  m.reference = "c1";
  m.axes = {"f", "l"};
  m.units = {"cm", ""};
  m.scales = {2.5, 0.1};
  m.extractor.kind = gmi::ExtractorKind::EndEffector;
  m.extractor.joint = "RightHand";
  m.extractor.frame = 12;
  m.alignment.window = 7;
  m.alignment.max_run = 2;
  m.alignment.gait = true;
  m.alignment.foot_left = "LeftFoot";
  m.alignment.foot_right = "RightFoot";
  m.alignment.segment_foot = "right";
  m.alignment.strides = 3;
  m.alignment.contact_height = 6.5;
  m.alignment.contact_speed = 25;
  m.variogram.bins = 12;
  m.variogram.p.fixed = gmi::geostat::VariogramShape::stable(1.5);
  m.variogram.representative_frame = 4;
  m.variogram.p_from_scalar = true;
  for (int i = 0; i < 4; ++i) {
    gmi::ManifestClip c;
    c.name = "c" + std::to_string(i);
    c.file = i < 3 ? fs::path("/data/fam/clips") / ("c" + std::to_string(i) + ".bvh")
                   : fs::path("/elsewhere/c3.bvh");
    c.control = std::vector<double>{0.1 * i + 1.0 / 3, -7.25e-3 * i};
    if (i == 2) c.frames = std::make_pair(5, 40);
    m.clips.push_back(c);
  }
  return m;
}

}  // namespace

TEST(ManifestWriter, EverySectionReadsBackTheSame) {
  const gmi::Manifest m = everything();
  const gmi::Manifest r = gmi::parse_manifest(gmi::manifest_text(m), m.path);
  EXPECT_EQ(r.name, m.name);
  EXPECT_EQ(r.up, m.up);
  EXPECT_EQ(r.mode, m.mode);
  EXPECT_EQ(r.root_per_element, m.root_per_element);
  EXPECT_EQ(r.reference, m.reference);
  EXPECT_EQ(r.axes, m.axes);
  EXPECT_EQ(r.units, m.units);
  EXPECT_EQ(r.scales, m.scales);
  EXPECT_EQ(r.extractor.kind, m.extractor.kind);
  EXPECT_EQ(r.extractor.joint, m.extractor.joint);
  EXPECT_EQ(r.extractor.frame, m.extractor.frame);
  const auto &a = r.alignment, &b = m.alignment;
  EXPECT_EQ(a.window, b.window);
  EXPECT_EQ(a.max_run, b.max_run);
  EXPECT_EQ(a.gait, b.gait);
  EXPECT_EQ(a.foot_left, b.foot_left);
  EXPECT_EQ(a.foot_right, b.foot_right);
  EXPECT_EQ(a.segment_foot, b.segment_foot);
  EXPECT_EQ(a.strides, b.strides);
  EXPECT_EQ(a.contact_height, b.contact_height);
  EXPECT_EQ(a.contact_speed, b.contact_speed);
  EXPECT_EQ(r.variogram.bins, m.variogram.bins);
  EXPECT_EQ(r.variogram.p.name(), m.variogram.p.name());
  EXPECT_EQ(r.variogram.representative_frame, m.variogram.representative_frame);
  EXPECT_EQ(r.variogram.p_from_scalar, m.variogram.p_from_scalar);
  ASSERT_EQ(r.clips.size(), m.clips.size());
  for (std::size_t i = 0; i < m.clips.size(); ++i) {
    EXPECT_EQ(r.clips[i].name, m.clips[i].name);
    EXPECT_EQ(r.clips[i].file, m.clips[i].file);
    EXPECT_EQ(r.clips[i].control, m.clips[i].control);  // bit for bit: shortest round trip
    EXPECT_EQ(r.clips[i].frames, m.clips[i].frames);
  }
}

TEST(ManifestWriter, DefaultsAreLeftOutAndPathsAreRelative) {
  gmi::Manifest m;
  m.path = "/data/fam/reach.toml";
  m.name = "reach";
  m.axes = {"a", "b"};
  for (int i = 0; i < 4; ++i) {
    gmi::ManifestClip c;
    c.name = "c" + std::to_string(i);
    c.file = "/data/fam/c" + std::to_string(i) + ".bvh";
    c.control = std::vector<double>{1.0 * i, 2.0 * i};
    m.clips.push_back(c);
  }
  const std::string text = gmi::manifest_text(m, "first line\nsecond line");
  EXPECT_THAT(text, StartsWith("# first line\n# second line\n\n"));
  EXPECT_THAT(text, HasSubstr("file = \"c2.bvh\""));
  EXPECT_THAT(text, HasSubstr("gait = false"));
  for (const char* key : {"units", "scales", "extractor", "joint", "frame", "window", "[variogram]",
                          "reference", "root_kernel", "frames"})
    EXPECT_THAT(text, Not(HasSubstr(key))) << key;
  const gmi::Manifest r = gmi::parse_manifest(text, m.path);
  EXPECT_EQ(r.clips[2].file, fs::path("/data/fam/c2.bvh"));
  EXPECT_TRUE(r.variogram.p.is_auto());
}

TEST(ManifestWriter, WritesTheFileAndRefusesAManifestWithoutPath) {
  gmi::test::ScratchDir dir("manifest_writer");
  gmi::Manifest m = everything();
  m.path = dir.path / "w.toml";
  gmi::write_manifest(m, "a comment");
  const gmi::Manifest r = gmi::load_manifest(m.path);
  EXPECT_EQ(r.clips.size(), 4u);
  EXPECT_EQ(r.clips[3].file, fs::path("/elsewhere/c3.bvh"));  // outside the folder: absolute
  m.path.clear();
  EXPECT_THAT(gmi::test::error_of([&] { gmi::write_manifest(m); }), HasSubstr("has no path"));
}

TEST(ManifestWriter, KeyframesReadBack) {
  gmi::Manifest m = everything();
  m.alignment.gait = false;  // keyframes are for non-gait families
  for (std::size_t i = 0; i < m.clips.size(); ++i)
    m.clips[i].keyframes = {6 + static_cast<int>(i), 30};
  const gmi::Manifest r = gmi::parse_manifest(gmi::manifest_text(m), m.path);
  ASSERT_EQ(r.clips.size(), m.clips.size());
  for (std::size_t i = 0; i < m.clips.size(); ++i)
    EXPECT_EQ(r.clips[i].keyframes, m.clips[i].keyframes);
  for (auto& c : m.clips) c.keyframes.clear();
  EXPECT_THAT(gmi::manifest_text(m), Not(HasSubstr("keyframes")));
  EXPECT_THAT(gmi::manifest_text(m), Not(HasSubstr("pose_trend")));
  m.variogram.pose_trend = "auto";
  EXPECT_EQ(gmi::parse_manifest(gmi::manifest_text(m), m.path).variogram.pose_trend, "auto");
}
