// Every real BVH file under ../shared/data/mocap: it parses, its frame and joint counts match
// index.csv, and parse -> write -> parse keeps the hierarchy and every number to the printed
// precision (6 significant digits). A missing ../shared fails these tests (gmi::test::mocap
// throws).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "gmi/bvh/document.hpp"
#include "gmi/core/io.hpp"
#include "test_paths.hpp"

namespace fs = std::filesystem;

namespace {

// Splits one CSV line with double-quoted fields ("a, b" stays one field).
std::vector<std::string> csv_fields(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (char c : line) {
    if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      out.emplace_back();
    } else if (c != '\r') {
      out.back() += c;
    }
  }
  return out;
}

struct IndexRow {
  int frames = 0;
  int joints = 0;
  double fps = 0;
};

std::map<std::string, IndexRow> read_index() {
  std::istringstream in(gmi::read_file(gmi::test::mocap("index.csv")));
  std::string line;
  std::getline(in, line);
  const auto header = csv_fields(line);
  auto col = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) throw std::runtime_error("index.csv has no column " + name);
    return static_cast<std::size_t>(it - header.begin());
  };
  const std::size_t cp = col("path"), cf = col("frames"), cj = col("joints"), cr = col("fps");
  std::map<std::string, IndexRow> rows;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const auto f = csv_fields(line);
    rows[f.at(cp)] = IndexRow{std::stoi(f.at(cf)), std::stoi(f.at(cj)), std::stod(f.at(cr))};
  }
  return rows;
}



TEST(BvhMocap, EveryFileParsesAndMatchesIndex) {
  const auto index = read_index();
  const auto files = gmi::test::mocap_bvh_files();
  const std::size_t listed = gmi::test::mocap_readme_total();
  EXPECT_GE(listed, 112u) << "the README's total fell below the 112 files it listed on 2026-12-24";
  EXPECT_EQ(files.size(), listed) << "the README lists " << listed << " BVH files";
  EXPECT_EQ(files.size(), index.size());
  for (const auto& path : files) {
    const std::string rel = fs::relative(path, gmi::test::mocap()).generic_string();
    SCOPED_TRACE(rel);
    const auto it = index.find(rel);
    ASSERT_NE(it, index.end()) << "not listed in index.csv";
    const auto doc = gmi::bvh::read(path);
    EXPECT_EQ(doc.frame_count(), it->second.frames);
    EXPECT_EQ(static_cast<int>(doc.joints.size()), it->second.joints);
    EXPECT_NEAR(1.0 / doc.frame_time, it->second.fps, 0.01 * it->second.fps);
    EXPECT_EQ(doc.frames.cols(), doc.channel_count());
    EXPECT_TRUE(doc.frames.allFinite());
  }
}

TEST(BvhMocap, KnownLayouts) {
  const auto bandai = gmi::bvh::read(
      gmi::test::mocap("bandai-namco-research-motiondataset/dataset-2_walk_normal_001.bvh"));
  EXPECT_EQ(bandai.joints[0].name, "joint_Root");
  EXPECT_EQ(bandai.channel_count(), 22 * 6);
  int end_sites = 0;
  for (const auto& j : bandai.joints) end_sites += j.has_end_site;
  EXPECT_EQ(end_sites, 5);
  const auto cmu = gmi::bvh::read(gmi::test::mocap("cmu-via-bvh11/131_01.bvh"));
  EXPECT_EQ(cmu.channel_count(), 6 + 30 * 3);
  EXPECT_DOUBLE_EQ(cmu.frame_time, 0.0083333);
  end_sites = 0;
  for (const auto& j : cmu.joints) end_sites += j.has_end_site;
  EXPECT_EQ(end_sites, 7);
  // Mixed rotation orders in one file: ZYX on the spine, ZXY on the shoulders.
  using C = gmi::bvh::ChannelType;
  const auto& chest = cmu.joints[static_cast<std::size_t>(*cmu.find("Chest"))];
  const auto& shoulder = cmu.joints[static_cast<std::size_t>(*cmu.find("LeftShoulder"))];
  EXPECT_EQ(chest.channels, (std::vector<C>{C::Zrotation, C::Yrotation, C::Xrotation}));
  EXPECT_EQ(shoulder.channels, (std::vector<C>{C::Zrotation, C::Xrotation, C::Yrotation}));
}

TEST(BvhMocap, RoundTripToPrintedPrecision) {
  for (const auto& path : gmi::test::mocap_bvh_files()) {
    SCOPED_TRACE(path.string());
    const auto a = gmi::bvh::read(path);
    const std::string text = gmi::bvh::write(a);
    const auto b = gmi::bvh::parse(text, "rewritten " + path.string());
    ASSERT_EQ(a.joints.size(), b.joints.size());
    // 6 significant digits: relative error at most half a unit in the 6th digit.
    auto close = [](double x, double y) { return std::abs(x - y) <= 5.000001e-6 * std::abs(x); };
    for (std::size_t j = 0; j < a.joints.size(); ++j) {
      ASSERT_EQ(a.joints[j].name, b.joints[j].name);
      ASSERT_EQ(a.joints[j].parent, b.joints[j].parent);
      ASSERT_EQ(a.joints[j].channels, b.joints[j].channels);
      ASSERT_EQ(a.joints[j].has_end_site, b.joints[j].has_end_site);
      for (int k = 0; k < 3; ++k) {
        ASSERT_TRUE(close(a.joints[j].offset[k], b.joints[j].offset[k])) << a.joints[j].name;
        ASSERT_TRUE(close(a.joints[j].end_site[k], b.joints[j].end_site[k])) << a.joints[j].name;
      }
    }
    EXPECT_EQ(a.frame_time, b.frame_time);
    ASSERT_EQ(a.frames.rows(), b.frames.rows());
    ASSERT_EQ(a.frames.cols(), b.frames.cols());
    long bad = 0;
    for (Eigen::Index r = 0; r < a.frames.rows(); ++r)
      for (Eigen::Index c = 0; c < a.frames.cols(); ++c)
        bad += !close(a.frames(r, c), b.frames(r, c));
    EXPECT_EQ(bad, 0);
    EXPECT_EQ(gmi::bvh::write(b), text) << "a second write changes nothing";
  }
}

}  // namespace
