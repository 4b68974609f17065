// BVH writer: exact text for a small document, parse -> write -> parse identity, precision, atomic
// writes, and refusal of inconsistent documents.

#include <gtest/gtest.h>

#include <filesystem>

#include "gmi/bvh/document.hpp"
#include "gmi/core/error.hpp"
#include "gmi/core/io.hpp"
#include "test_paths.hpp"

namespace fs = std::filesystem;

namespace {

TEST(BvhWrite, ExactTextOfMinimalFile) {
  const auto doc = gmi::bvh::read(gmi::test::fixture("bvh/valid_minimal.bvh"));
  // The fixture is written in the writer's own layout, so the text comes back byte for byte.
  EXPECT_EQ(gmi::bvh::write(doc), gmi::read_file(gmi::test::fixture("bvh/valid_minimal.bvh")));
}

TEST(BvhWrite, QuirksRoundTripExactly) {
  const auto a = gmi::bvh::read(gmi::test::fixture("bvh/valid_quirks.bvh"));
  const std::string text = gmi::bvh::write(a);
  const auto b = gmi::bvh::parse(text, "rewritten");
  ASSERT_EQ(a.joints.size(), b.joints.size());
  for (std::size_t j = 0; j < a.joints.size(); ++j) {
    EXPECT_EQ(a.joints[j].name, b.joints[j].name);
    EXPECT_EQ(a.joints[j].parent, b.joints[j].parent);
    EXPECT_EQ(a.joints[j].offset, b.joints[j].offset);
    EXPECT_EQ(a.joints[j].channels, b.joints[j].channels);
    EXPECT_EQ(a.joints[j].has_end_site, b.joints[j].has_end_site);
    EXPECT_EQ(a.joints[j].end_site, b.joints[j].end_site);
  }
  EXPECT_EQ(a.frame_time, b.frame_time);
  EXPECT_EQ(a.frames, b.frames);
  EXPECT_EQ(gmi::bvh::write(b), text) << "writing is a fixed point";
}

TEST(BvhWrite, PrecisionIsSignificantDigits) {
  gmi::bvh::Document doc;
  gmi::bvh::Joint j;
  j.name = "r";
  j.offset = Eigen::Vector3d(1.0 / 3.0, 123456.789, -1e-7);
  j.channels = {gmi::bvh::ChannelType::Xposition, gmi::bvh::ChannelType::Zrotation};
  doc.joints.push_back(j);
  doc.frame_time = 1.0 / 120.0;
  doc.frames.resize(1, 2);
  doc.frames << 3.14159265358979, -0.0;
  const std::string t6 = gmi::bvh::write(doc);
  EXPECT_NE(t6.find("OFFSET 0.333333 123457 -1e-07\n"), std::string::npos) << t6;
  EXPECT_NE(t6.find("Frame Time: 0.008333333333333333\n"), std::string::npos) << t6;
  EXPECT_NE(t6.find("\n3.14159 0\n"), std::string::npos) << t6;
  const std::string t10 = gmi::bvh::write(doc, gmi::bvh::WriteOptions{10});
  EXPECT_NE(t10.find("OFFSET 0.3333333333 123456.789 -1e-07\n"), std::string::npos) << t10;
  EXPECT_NE(t10.find("\n3.141592654 0\n"), std::string::npos) << t10;
  const auto back = gmi::bvh::parse(gmi::bvh::write(doc, gmi::bvh::WriteOptions{17}));
  EXPECT_EQ(back.joints[0].offset, j.offset);
  EXPECT_EQ(back.frames(0, 0), 3.14159265358979);
  EXPECT_EQ(back.frame_time, doc.frame_time);
  EXPECT_THROW(gmi::bvh::write(doc, gmi::bvh::WriteOptions{0}), gmi::Error);
  EXPECT_THROW(gmi::bvh::write(doc, gmi::bvh::WriteOptions{18}), gmi::Error);
}

TEST(BvhWrite, InconsistentDocumentIsRefusedAndNothingIsWritten) {
  auto doc = gmi::bvh::read(gmi::test::fixture("bvh/valid_minimal.bvh"));
  doc.frames.conservativeResize(2, 8);  // one column short
  const fs::path dir = gmi::test::ScratchRoot::path() / "gmi_bvh_write_test";
  fs::remove_all(dir);
  try {
    gmi::bvh::write(doc, dir / "out.bvh");
    FAIL();
  } catch (const gmi::Error& e) {
    EXPECT_NE(
        std::string(e.what()).find("frame table has 8 columns but the joints have 9 channels"),
        std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(dir / "out.bvh"));
  fs::remove_all(dir);
}

TEST(BvhWrite, FileWriteIsAtomicAndReadable) {
  const auto doc = gmi::bvh::read(gmi::test::fixture("bvh/valid_quirks.bvh"));
  const fs::path dir = gmi::test::ScratchRoot::path() / "gmi_bvh_write_test2";
  fs::remove_all(dir);
  gmi::bvh::write(doc, dir / "sub" / "out.bvh");
  const auto back = gmi::bvh::read(dir / "sub" / "out.bvh");
  EXPECT_EQ(back.frames, doc.frames);
  int entries = 0;
  for ([[maybe_unused]] auto& e : fs::directory_iterator(dir / "sub")) ++entries;
  EXPECT_EQ(entries, 1) << "no temporary file left behind";
  fs::remove_all(dir);
}

}  // namespace
