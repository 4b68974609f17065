#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>

#include "gmi/core/error.hpp"
#include "gmi/core/io.hpp"

namespace fs = std::filesystem;

TEST(Io, AtomicWriteThenRead) {
  fs::path dir = fs::temp_directory_path() / "gmi_io_test";
  fs::remove_all(dir);
  fs::path file = dir / "sub" / "a.txt";
  gmi::write_file_atomic(file, std::string_view("hello\n"));
  EXPECT_EQ(gmi::read_file(file), "hello\n");
  fs::remove_all(dir);
}

TEST(Io, FailedWriterLeavesNothingAndKeepsOldContent) {
  fs::path dir = fs::temp_directory_path() / "gmi_io_test2";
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
