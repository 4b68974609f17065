// Replays the committed fuzz corpus (tests/data/fuzz/<reader>/: seeds and every crash the
// libFuzzer harnesses of fuzz/ have found) through the same entry points as the harnesses. Each
// file must be read or refused with gmi::Error; a crash or another exception fails the test (and
// the sanitizer build reports memory errors). Takes well under a second.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "feed.hpp"

namespace fs = std::filesystem;

namespace {

// Every regular file of tests/data/fuzz/<reader>/, sorted.
std::vector<fs::path> corpus(const std::string& reader) {
  std::vector<fs::path> files;
  const fs::path dir = fs::path(GMI_TEST_DATA) / "fuzz" / reader;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file()) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

std::string bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void replay(const std::string& reader, void (*feed)(std::string_view), std::size_t at_least) {
  const auto files = corpus(reader);
  EXPECT_GE(files.size(), at_least) << "the " << reader << " corpus lost its seeds";
  for (const auto& f : files) {
    SCOPED_TRACE(f.string());
    try {
      feed(bytes_of(f));
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not a gmi::Error: " << e.what();
    }
  }
}

}  // namespace

TEST(FuzzCorpus, Bvh) {
  replay("bvh", gmi::fuzz::feed_bvh, 20);
}
TEST(FuzzCorpus, Manifest) {
  replay("manifest", gmi::fuzz::feed_manifest, 3);
}
TEST(FuzzCorpus, Gltf) {
  replay("gltf", gmi::fuzz::feed_gltf, 8);
}
TEST(FuzzCorpus, Model) {
  replay("model", gmi::fuzz::feed_model, 1);
}

// The model seeds (sticks*.payload: a 5-clip stick family built per-pose, per-element and rbf)
// must load with today's format (version 6: rebuilt when the format changes), or the fuzzer
// starts from bytes the loader refuses at once and never reaches its checks of every parameter.
// Made with `gmi build` from the family of tests/interp/hostile_test.cpp's sticks(), the 28-byte
// file header cut off.
TEST(FuzzCorpus, ModelSeedsLoad) {
  int seeds = 0;
  for (const auto& f : corpus("model")) {
    if (f.filename().string().rfind("sticks", 0) != 0) continue;
    SCOPED_TRACE(f.string());
    ++seeds;
    EXPECT_NO_THROW((void)gmi::Model::deserialize(gmi::fuzz::framed_model(bytes_of(f)), "seed.gmi"));
  }
  EXPECT_EQ(seeds, 3);
}
TEST(FuzzCorpus, Csv) {
  replay("csv", gmi::fuzz::feed_csv, 10);
}
