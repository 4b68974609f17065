// Hostile BVH input: frame times that make no sense, NUL and other control bytes in a file,
// non-UTF-8 names, devices and folders given as files.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "gmi/bvh/document.hpp"
#include "gmi/core/error.hpp"

using ::testing::HasSubstr;
using ::testing::Not;

namespace {

std::filesystem::path data(const std::string& name) {
  return std::filesystem::path(GMI_TEST_DATA) / "bvh" / name;
}

std::string error_of(const std::filesystem::path& file) {
  try {
    gmi::bvh::read(file);
  } catch (const gmi::Error& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST(HostileBvh, FrameTimeOutsideASaneRangeIsRefused) {
  // 1e308 s per frame gave "duration inf s", 4.9e-324 "inf fps"; convert then wrote 1 frame.
  EXPECT_THAT(error_of(data("err_frame_time_huge.bvh")),
              HasSubstr("err_frame_time_huge.bvh:9: frame time '1e308'; expected a positive "
                        "number of seconds, 0.00001 to 60"));
  EXPECT_THAT(error_of(data("err_frame_time_denormal.bvh")),
              HasSubstr("err_frame_time_denormal.bvh:9: frame time '4.9e-324'"));
  // The ends of the range are accepted.
  for (const char* t : {"0.00001", "60"}) {
    const std::string text =
        std::string(
            "HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nCHANNELS 1 Xposition\n}\nMOTION\n"
            "Frames: 1\nFrame Time: ") +
        t + "\n0\n";
    EXPECT_NO_THROW(gmi::bvh::parse(text)) << t;
  }
}

TEST(HostileBvh, NulByteDoesNotCutTheMessage) {
  const std::string e = error_of(data("err_nul_byte.bvh"));
  EXPECT_THAT(e, HasSubstr("err_nul_byte.bvh:11: found '0\\x00x' in frame 1, channel "
                           "Hips.Yposition; expected a number"));
}

TEST(HostileBvh, DevicesAndFoldersAreNotFiles) {
  EXPECT_THAT(error_of("/dev/zero"), HasSubstr("/dev/zero: is not a regular file"));
  EXPECT_THAT(error_of(GMI_TEST_DATA), HasSubstr(": is a folder, not a file"));
  EXPECT_THAT(error_of(GMI_TEST_DATA), Not(HasSubstr("empty file")));
}

TEST(HostileBvh, NamesAreBytesAndRoundTrip) {
  const auto doc = gmi::bvh::read(data("valid_latin1_name.bvh"));
  ASSERT_EQ(doc.joints.size(), 2u);
  EXPECT_EQ(doc.joints[1].name,
            "Sp\xff"
            "ine");
  EXPECT_EQ(gmi::bvh::parse(gmi::bvh::write(doc)).joints[1].name,
            "Sp\xff"
            "ine");
}

TEST(HostileBvh, WriterRefusesNonFiniteNumbers) {
  auto doc = gmi::bvh::read(data("valid_latin1_name.bvh"));
  doc.frames(1, 3) = std::nan("");
  try {
    gmi::bvh::write(doc);
    FAIL() << "a NaN was written";
  } catch (const gmi::Error& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("frame 1 holds a non-finite number"));
  }
}
