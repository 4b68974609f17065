#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>

#include "gmi/core/error.hpp"
#include "gmi/core/io.hpp"
#include "test_paths.hpp"

namespace fs = std::filesystem;

TEST(Io, AtomicWriteThenRead) {
  fs::path dir = gmi::test::ScratchRoot::path() / "gmi_io_test";
  fs::remove_all(dir);
  fs::path file = dir / "sub" / "a.txt";
  gmi::write_file_atomic(file, std::string_view("hello\n"));
  EXPECT_EQ(gmi::read_file(file), "hello\n");
  fs::remove_all(dir);
}

TEST(Io, FailedWriterLeavesNothingAndKeepsOldContent) {
  fs::path dir = gmi::test::ScratchRoot::path() / "gmi_io_test2";
  fs::remove_all(dir);
  fs::path file = dir / "b.txt";
  gmi::write_file_atomic(file, std::string_view("old"));
  EXPECT_THROW(gmi::write_file_atomic(file,
                                      [](std::ostream& out) {
                                        out << "partial";
                                        throw std::runtime_error("boom");
                                      }),
               std::runtime_error);
  EXPECT_EQ(gmi::read_file(file), "old");
  int entries = 0;
  for ([[maybe_unused]] auto& e : fs::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 1) << "the temporary file must be removed";
  fs::remove_all(dir);
}

TEST(Io, ReadMissingFileNamesIt) {
  try {
    gmi::read_file("/nonexistent/gmi.bvh");
    FAIL();
  } catch (const gmi::Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/gmi.bvh"), std::string::npos);
  }
}

// FileBytes maps a file from 64 KiB up and reads a smaller one: the bytes are read_file's either
// way, and the refusals are read_file's (the same message).
TEST(Io, FileBytesMapsLargeFilesAndReadsSmallOnesWithTheSameBytes) {
  const fs::path dir = gmi::test::ScratchRoot::path() / "gmi_io_test_bytes";
  fs::remove_all(dir);
  std::string big;
  for (int i = 0; big.size() < 200000; ++i) big += std::to_string(i * 7919 % 100003) + ",0.5\n";
  gmi::write_file_atomic(dir / "big.csv", std::string_view(big));
  gmi::write_file_atomic(dir / "small.csv", std::string_view("a,b\n1,2\n"));
  const gmi::FileBytes mapped(dir / "big.csv");
  EXPECT_TRUE(mapped.mapped());
  EXPECT_EQ(mapped.view(), big);
  const gmi::FileBytes small(dir / "small.csv");
  EXPECT_FALSE(small.mapped());
  EXPECT_EQ(small.view(), "a,b\n1,2\n");
  const gmi::FileBytes memory(std::string("in memory"));
  EXPECT_EQ(memory.view(), "in memory");
  // Over the limit: refused as read_file refuses it.
  std::string from_bytes, from_read;
  try {
    gmi::FileBytes over(dir / "big.csv", 100000);
  } catch (const gmi::Error& e) {
    from_bytes = e.what();
  }
  try {
    gmi::read_file(dir / "big.csv", 100000);
  } catch (const gmi::Error& e) {
    from_read = e.what();
  }
  EXPECT_NE(from_bytes.find("more than gmi reads (100000 bytes)"), std::string::npos) << from_bytes;
  EXPECT_EQ(from_bytes, from_read);
  EXPECT_THROW({ const gmi::FileBytes folder(dir); }, gmi::Error);
  EXPECT_THROW({ const gmi::FileBytes missing(dir / "missing.csv"); }, gmi::Error);
  fs::remove_all(dir);
}
