// BVH parser: a valid file's exact content, real-tool quirks, and one hand-written malformed file
// per kind of error, each checked for file, line and what was expected.

#include <gtest/gtest.h>

#include <string>

#include "gmi/bvh/document.hpp"
#include "gmi/core/error.hpp"
#include "test_paths.hpp"

namespace {

using gmi::bvh::ChannelType;

TEST(BvhParse, MinimalFileExactContent) {
  const auto doc = gmi::bvh::read(gmi::test::fixture("bvh/valid_minimal.bvh"));
  ASSERT_EQ(doc.joints.size(), 2u);
  EXPECT_EQ(doc.joints[0].name, "Hips");
  EXPECT_EQ(doc.joints[0].parent, -1);
  EXPECT_EQ(doc.joints[1].name, "Chest");
  EXPECT_EQ(doc.joints[1].parent, 0);
  EXPECT_EQ(doc.joints[1].offset, Eigen::Vector3d(0, 10, 0));
  EXPECT_FALSE(doc.joints[0].has_end_site);
  EXPECT_TRUE(doc.joints[1].has_end_site);
  EXPECT_EQ(doc.joints[1].end_site, Eigen::Vector3d(0, 5, 0));
  ASSERT_EQ(doc.joints[0].channels.size(), 6u);
  EXPECT_EQ(doc.joints[0].channels[3], ChannelType::Zrotation);
  EXPECT_EQ(doc.joints[1].channels,
            (std::vector<ChannelType>{ChannelType::Zrotation, ChannelType::Xrotation,
                                      ChannelType::Yrotation}));
  EXPECT_EQ(doc.joints[0].first_channel, 0);
  EXPECT_EQ(doc.joints[1].first_channel, 6);
  EXPECT_EQ(doc.channel_count(), 9);
  EXPECT_EQ(doc.frame_count(), 2);
  EXPECT_DOUBLE_EQ(doc.frame_time, 0.0333333);
  EXPECT_EQ(doc.frames(1, 0), 1.0);
  EXPECT_EQ(doc.frames(1, 3), 10.0);
  EXPECT_EQ(doc.frames(1, 6), 5.0);
  EXPECT_EQ(doc.find("Chest"), 1);
  EXPECT_FALSE(doc.find("chest"));
}

// A UTF-8 byte order mark was refused as "found 'HIERARCHY'" (the mark invisible): skipped.
TEST(BvhParse, ByteOrderMarkIsSkipped) {
  const auto doc = gmi::bvh::parse(
      "\xEF\xBB\xBFHIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 3 Xposition Yposition "
      "Zposition\n  End Site\n  {\n    OFFSET 0 1 0\n  }\n}\nMOTION\nFrames: 1\nFrame Time: "
      "0.5\n1 2 3\n",
      "bom.bvh");
  ASSERT_EQ(doc.joints.size(), 1u);
  EXPECT_EQ(doc.joints[0].name, "Hips");
  EXPECT_EQ(doc.frames(0, 2), 3.0);
}

TEST(BvhParse, RealToolQuirks) {
  // CRLF/LF mix, tabs, trailing blanks, blank lines, scientific notation, '+' and '.5' numbers,
  // a joint name with a space, a joint without channels, two rotation channels, positions
  // after rotations, a brace on the JOINT line, "Frame Time: .0083333".
  const auto doc = gmi::bvh::read(gmi::test::fixture("bvh/valid_quirks.bvh"));
  ASSERT_EQ(doc.joints.size(), 3u);
  EXPECT_EQ(doc.joints[0].name, "Root Joint");
  EXPECT_EQ(doc.joints[1].name, "Spine");
  EXPECT_EQ(doc.joints[2].name, "Neck");
  EXPECT_EQ(doc.joints[2].parent, 1);
  EXPECT_EQ(doc.joints[0].offset, Eigen::Vector3d(1.5, -2, 30));
  EXPECT_EQ(doc.joints[1].offset, Eigen::Vector3d(0, 10.25, 0));
  EXPECT_EQ(doc.joints[2].offset, Eigen::Vector3d(0.5, 4, 0));
  EXPECT_EQ(doc.joints[2].end_site, Eigen::Vector3d(0, 2.5, 0));
  EXPECT_TRUE(doc.joints[1].channels.empty());
  EXPECT_EQ(doc.joints[0].channels[3], ChannelType::Xposition);
  EXPECT_EQ(doc.joints[2].channels,
            (std::vector<ChannelType>{ChannelType::Xrotation, ChannelType::Zrotation}));
  EXPECT_EQ(doc.joints[2].first_channel, 6);
  EXPECT_DOUBLE_EQ(doc.frame_time, 0.0083333);
  ASSERT_EQ(doc.frame_count(), 3);
  ASSERT_EQ(doc.frames.cols(), 8);
  const double row1[] = {-90, 45.5, 1e-3, -150, 2, 0.25, 0, 0};
  for (int c = 0; c < 8; ++c) EXPECT_EQ(doc.frames(1, c), row1[c]) << c;
  EXPECT_EQ(doc.frames(0, 7), 20.0);
  EXPECT_EQ(doc.frames(2, 0), 0.0);
}

TEST(BvhParse, ParseFromMemoryNamesTheSource) {
  try {
    gmi::bvh::parse("HIERARCHY\nROOT a\n{\n", "memory.bvh");
    FAIL() << "expected an error";
  } catch (const gmi::Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "memory.bvh:3: unexpected end of file in joint 'a' (line 2) (file truncated?); "
              "expected '}'");
  }
}

TEST(BvhParse, ChannelNames) {
  EXPECT_EQ(gmi::bvh::parse_channel("Zrotation"), ChannelType::Zrotation);
  EXPECT_EQ(gmi::bvh::parse_channel("xposition"), ChannelType::Xposition);
  EXPECT_FALSE(gmi::bvh::parse_channel("Wrotation"));
  EXPECT_FALSE(gmi::bvh::parse_channel("Zrotation2"));
  for (int i = 0; i < 6; ++i) {
    const auto c = static_cast<ChannelType>(i);
    EXPECT_EQ(gmi::bvh::parse_channel(gmi::bvh::to_string(c)), c);
    EXPECT_EQ(gmi::bvh::is_position(c), i < 3);
    EXPECT_EQ(gmi::bvh::channel_axis(c), i % 3);
  }
}

struct BadFile {
  const char* file;
  int line;
  std::vector<std::string> parts;  // substrings the message must contain after "file:line: "
};

class BvhParseError : public ::testing::TestWithParam<BadFile> {};

TEST_P(BvhParseError, MessageNamesFileLineAndExpectation) {
  const BadFile& c = GetParam();
  const auto path = gmi::test::fixture(std::string("bvh/") + c.file);
  ASSERT_TRUE(std::filesystem::exists(path)) << path;
  try {
    gmi::bvh::read(path);
    FAIL() << c.file << " parsed without error";
  } catch (const gmi::Error& e) {
    const std::string msg = e.what();
    const std::string prefix = path.string() + ":" + std::to_string(c.line) + ": ";
    EXPECT_EQ(msg.rfind(prefix, 0), 0u) << "message: " << msg << "\nexpected prefix: " << prefix;
    for (const auto& part : c.parts)
      EXPECT_NE(msg.find(part), std::string::npos) << "message: " << msg << "\nmissing: " << part;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << "one line";
  }
}

INSTANTIATE_TEST_SUITE_P(
    Fixtures, BvhParseError,
    ::testing::Values(
        BadFile{"err_empty.bvh", 1, {"empty file", "expected HIERARCHY"}},
        BadFile{"err_no_hierarchy.bvh", 1, {"found 'ROOT'", "expected HIERARCHY"}},
        BadFile{"err_truncated_hierarchy.bvh",
                8,
                {"unexpected end of file in joint 'Chest'", "truncated", "expected '}'"}},
        BadFile{"err_truncated_frame.bvh",
                20,
                {"frame 1 has 4 numbers (file truncated?)", "expected 9 (one per channel)"}},
        BadFile{"err_too_few_numbers.bvh",
                20,
                {"frame 1 has 8 numbers", "expected 9 (one per channel)"}},
        BadFile{"err_too_many_numbers.bvh",
                19,
                {"frame 0 has 10 numbers", "expected 9 (one per channel)"}},
        BadFile{"err_unknown_channel.bvh",
                9,
                {"unknown channel 'Wrotation' in joint 'Chest'",
                 "expected one of Xposition Yposition Zposition Xrotation Yrotation Zrotation"}},
        BadFile{
            "err_duplicate_joint.bvh", 10, {"duplicate joint name 'Hips'", "first used at line 2"}},
        BadFile{"err_frames_more_than_data.bvh",
                17,
                {"'Frames: 3' but the file has 2 frame lines",
                 "expected the frame count to match the data"}},
        BadFile{"err_frames_fewer_than_data.bvh",
                20,
                {"frame line 2 but 'Frames: 1' (line 17)", "expected exactly 1 frame lines"}},
        BadFile{"err_frames_negative.bvh",
                17,
                {"found '-2' as the frame count", "expected a whole number"}},
        BadFile{"err_non_number_frame.bvh",
                20,
                {"found 'abc' in frame 1, channel Hips.Zposition", "expected a number"}},
        BadFile{"err_non_number_offset.bvh",
                8,
                {"found 'ten'", "expected a number (OFFSET y of joint 'Chest')"}},
        BadFile{"err_nan.bvh",
                19,
                {"found 'nan' in frame 0, channel Hips.Zrotation",
                 "expected a finite number, not NaN or inf"}},
        BadFile{"err_inf_offset.bvh",
                12,
                {"found 'inf'", "expected a finite number (End Site OFFSET y in joint 'Chest'"}},
        BadFile{"err_overflow.bvh",
                20,
                {"found '1e999' in frame 1, channel Chest.Yrotation", "expected a finite number"}},
        BadFile{
            "err_channel_count.bvh",
            9,
            {"found '7' as the channel count in joint 'Chest'", "expected an integer from 0 to 6"}},
        BadFile{"err_channel_twice.bvh",
                9,
                {"channel Zrotation listed twice in joint 'Chest'",
                 "expected each channel at most once"}},
        BadFile{"err_missing_motion.bvh", 15, {"unexpected end of file", "expected MOTION"}},
        BadFile{"err_bad_frame_time.bvh",
                18,
                {"frame time '0'", "expected a positive number of seconds"}},
        BadFile{
            "err_missing_offset.bvh", 13, {"joint 'Chest' has no OFFSET", "expected OFFSET x y z"}},
        BadFile{"err_two_roots.bvh", 16, {"a second ROOT", "expected MOTION"}},
        BadFile{"err_missing_brace.bvh",
                7,
                {"found 'OFFSET' after the joint name in joint 'Chest' (line 6)", "expected '{'"}}),
    [](const ::testing::TestParamInfo<BadFile>& info) {
      std::string n = info.param.file;
      n = n.substr(0, n.size() - 4);
      for (char& ch : n)
        if (ch == '_' || ch == '.') ch = 'X';
      return n;
    });

TEST(BvhParse, MissingFileNamesIt) {
  try {
    gmi::bvh::read("/nonexistent/dir/none.bvh");
    FAIL();
  } catch (const gmi::Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/none.bvh"), std::string::npos);
  }
}

TEST(BvhParse, LyingFrameCountDoesNotAllocateIt) {
  // 'Frames: 100000000' with one frame line: the parser must report the disagreement, not try to
  // hold 10^8 rows.
  const std::string text =
      "HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nCHANNELS 3 Xposition Yposition Zposition\n}\n"
      "MOTION\nFrames: 100000000\nFrame Time: 0.01\n1 2 3\n";
  try {
    gmi::bvh::parse(text, "lie.bvh");
    FAIL();
  } catch (const gmi::Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "lie.bvh:8: 'Frames: 100000000' but the file has 1 frame lines (file truncated?); "
              "expected the "
              "frame count to match the data");
  }
}

}  // namespace
