// Hostile input and output targets for core/io: devices, folders, oversized files, outputs that
// are inputs, failures and signals in the middle of a write.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "gmi/core/error.hpp"
#include "gmi/core/io.hpp"

namespace fs = std::filesystem;
using ::testing::HasSubstr;

namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const gmi::Error& e) {
    return e.what();
  }
  return "no error";
}

// A scratch folder removed at the end of the test.
struct Scratch {
  fs::path dir;
  explicit Scratch(const std::string& name)
      : dir(fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()))) {
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~Scratch() { fs::remove_all(dir); }
  int entries() const {
    int n = 0;
    for ([[maybe_unused]] auto& e : fs::directory_iterator(dir)) ++n;
    return n;
  }
};

}  // namespace

TEST(HostileIo, ReadingADeviceIsRefused) {
  for (const char* dev : {"/dev/zero", "/dev/urandom"}) {
    if (!fs::exists(dev)) continue;
    EXPECT_THAT(error_of([&] { gmi::read_file(dev); }),
                HasSubstr(std::string(dev) + ": is not a regular file"));
  }
}

TEST(HostileIo, ReadingAFolderSaysFolderNotEmptyFile) {
  Scratch s("gmi_hostile_folder");
  EXPECT_THAT(error_of([&] { gmi::read_file(s.dir); }), HasSubstr(": is a folder, not a file"));
}

TEST(HostileIo, ReadingMoreThanTheCapIsRefused) {
  Scratch s("gmi_hostile_cap");
  const fs::path f = s.dir / "big.txt";
  std::ofstream(f) << std::string(1025, 'x');
  EXPECT_EQ(gmi::read_file(f, 1025).size(), 1025u);
  EXPECT_THAT(error_of([&] { gmi::read_file(f, 1024); }),
              HasSubstr("big.txt: is 1025 bytes, more than gmi reads (1024 bytes)"));
  EXPECT_GE(gmi::kMaxInputBytes, std::uintmax_t{256} << 20);
}

TEST(HostileIo, WritingToADeviceNeverReplacesIt) {
  ASSERT_TRUE(fs::is_character_file("/dev/null"));
  gmi::write_file_atomic("/dev/null", std::string_view("discarded\n"));
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
  if (fs::exists("/dev/full")) {
    EXPECT_THAT(error_of([] { gmi::write_file_atomic("/dev/full", std::string(1 << 16, 'x')); }),
                HasSubstr("/dev/full: write error"));
    EXPECT_TRUE(fs::is_character_file("/dev/full"));
  }
}

TEST(HostileIo, WritingOverAFolderIsRefused) {
  Scratch s("gmi_hostile_over_folder");
  fs::create_directory(s.dir / "sub");
  EXPECT_THAT(error_of([&] { gmi::write_file_atomic(s.dir / "sub", std::string_view("x")); }),
              HasSubstr("sub: is a folder"));
  EXPECT_TRUE(fs::is_directory(s.dir / "sub"));
}

TEST(HostileIo, FailedWriteLeavesNoFolderItCreated) {
  Scratch s("gmi_hostile_newdir");
  EXPECT_THROW(gmi::write_file_atomic(s.dir / "new" / "deeper" / "out.bvh",
                                      [](std::ostream&) { throw gmi::Error("boom"); }),
               gmi::Error);
  EXPECT_EQ(s.entries(), 0) << "folders created for the write must be removed again";
  // A folder that existed before is kept.
  fs::create_directory(s.dir / "kept");
  EXPECT_THROW(gmi::write_file_atomic(s.dir / "kept" / "out.bvh",
                                      [](std::ostream&) { throw gmi::Error("boom"); }),
               gmi::Error);
  EXPECT_TRUE(fs::is_directory(s.dir / "kept"));
  EXPECT_TRUE(fs::is_empty(s.dir / "kept"));
}

TEST(HostileIo, WritingThroughALinkKeepsTheLink) {
  Scratch s("gmi_hostile_link");
  gmi::write_file_atomic(s.dir / "target.txt", std::string_view("old"));
  fs::create_symlink(s.dir / "target.txt", s.dir / "link.txt");
  gmi::write_file_atomic(s.dir / "link.txt", std::string_view("new"));
  EXPECT_TRUE(fs::is_symlink(s.dir / "link.txt"));
  EXPECT_EQ(gmi::read_file(s.dir / "target.txt"), "new");
}

TEST(HostileIo, OutputEqualToAnInputIsRefused) {
  Scratch s("gmi_hostile_same");
  const fs::path in = s.dir / "m.toml";
  gmi::write_file_atomic(in, std::string_view("x"));
  EXPECT_THAT(error_of([&] { gmi::check_output_is_not_input(s.dir / "." / "m.toml", {in}); }),
              HasSubstr("-o names an input of this command"));
  fs::create_symlink(in, s.dir / "alias.toml");
  EXPECT_THAT(error_of([&] { gmi::check_output_is_not_input(s.dir / "alias.toml", {in}); }),
              HasSubstr("-o names an input"));
  EXPECT_EQ(error_of([&] { gmi::check_output_is_not_input(s.dir / "other.gmi", {in}); }),
            "no error");
}

TEST(HostileIoDeathTest, SignalDuringAWriteRemovesTheTemporaryFile) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  for (int sig : {SIGTERM, SIGINT}) {
    Scratch s("gmi_hostile_signal" + std::to_string(sig));
    EXPECT_EXIT(gmi::write_file_atomic(s.dir / "new" / "out.bvh",
                                       [sig](std::ostream& out) {
                                         out << "partial";
                                         out.flush();
                                         std::raise(sig);
                                       }),
                ::testing::KilledBySignal(sig), "");
    EXPECT_EQ(s.entries(), 0) << "no OUT.tmp.NNNN and no created folder may be left behind";
  }
}
