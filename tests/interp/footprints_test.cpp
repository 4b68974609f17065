// The footprints extractor (docs/manifest-reference.toml) on a real straight Bandai walk: where
// both feet land in the second stride of a two-stride window, in the window's control frame.

#include <gtest/gtest.h>

#include "gmi/align/contacts.hpp"
#include "gmi/align/facing.hpp"
#include "gmi/align/root.hpp"
#include "gmi/core/error.hpp"
#include "gmi/runtime/extract.hpp"
#include "gmi/interp/manifest.hpp"
#include "gmi/motion/bvh_io.hpp"
#include "test_paths.hpp"

namespace {

TEST(Footprints, SecondStrideLandingsOfARealWalk) {
  const gmi::Motion clip = gmi::load_bvh(
      gmi::test::mocap("bandai-namco-research-motiondataset/dataset-2_walk_normal_007.bvh"));
  const int br = gmi::align::body_root(clip);
  const auto feet = gmi::align::guess_feet(*clip.skeleton);
  ASSERT_TRUE(feet);
  const auto window = gmi::align::find_gait_window(clip, feet->left);
  const gmi::Motion w = gmi::align::canonicalize_window(gmi::align::cut(clip, window), br, 2);
  gmi::ExtractorSettings fp;
  fp.kind = gmi::ExtractorKind::Footprints;
  fp.gait_strides = 2;
  gmi::ExtractorSettings disp = fp;
  disp.kind = gmi::ExtractorKind::RootDisplacement;
  const Eigen::VectorXd c = gmi::extract_control(w, fp, br);
  const Eigen::VectorXd d = gmi::extract_control(w, disp, br);
  ASSERT_EQ(c.size(), 4);
  std::printf("footprints: left (%.1f, %.1f), right (%.1f, %.1f); displacement (%.1f, %.1f)\n",
              c[0], c[1], c[2], c[3], d[0], d[1]);
  // The left foot lands at the window's last frame: its floor position there (canonical frame:
  // forward = +Z, left = +X, the body root's frame-0 floor position at the origin).
  const Eigen::MatrixX3d last = gmi::joint_positions(w, w.frames - 1);
  EXPECT_NEAR(c[0], last(feet->left, 2), 1e-9);
  EXPECT_NEAR(c[1], last(feet->left, 0), 1e-9);
  // Ahead of the body root at the touchdown, by less than a step; the right foot lands about
  // three quarters of the way; the left foot on the left of the right one, both near the line.
  EXPECT_GT(c[0], d[0]);
  EXPECT_LT(c[0], d[0] + 40);
  EXPECT_GT(c[2], 0.6 * c[0]);
  EXPECT_LT(c[2], 0.9 * c[0]);
  EXPECT_GT(c[1], c[3]);
  EXPECT_LT(std::abs(c[1]), 20);
  EXPECT_LT(std::abs(c[3]), 20);
  // The extractor measures in the window's own frame: the clip moved rigidly gives the same.
  gmi::align::FloorPlacement moved;
  moved.floor = Eigen::Vector2d(310, -75);
  moved.heading = 2.1;
  const Eigen::VectorXd m = gmi::extract_control(gmi::align::apply_placement(w, moved), fp, br);
  EXPECT_LT((m - c).cwiseAbs().maxCoeff(), 1e-6);
  // Not a gait window: refused, naming the setting.
  fp.gait_strides = 0;
  try {
    gmi::extract_control(w, fp, br, "clip");
    ADD_FAILURE() << "no error";
  } catch (const gmi::Error& e) {
    EXPECT_NE(std::string(e.what()).find("needs gait windows"), std::string::npos);
  }
}

TEST(Footprints, ManifestNeedsFourAxes) {
  const std::string ok =
      "name = \"w\"\n[control]\naxes = [\"lf\", \"ll\", \"rf\", \"rl\"]\nextractor = "
      "\"footprints\"\n[alignment]\ngait = true\n";
  std::string clips;
  for (int i = 0; i < 6; ++i) clips += "[[clip]]\nfile = \"a" + std::to_string(i) + ".bvh\"\n";
  EXPECT_EQ(gmi::parse_manifest(ok + clips, "m.toml").extractor.kind,
            gmi::ExtractorKind::Footprints);
  const std::string two = std::string() +
                          "name = \"w\"\n[control]\naxes = [\"f\", \"l\"]\nextractor = "
                          "\"footprints\"\n" +
                          clips;
  try {
    gmi::parse_manifest(two, "m.toml");
    ADD_FAILURE() << "no error";
  } catch (const gmi::Error& e) {
    EXPECT_NE(std::string(e.what()).find("measures 4 value(s) but 'axes' has 2"),
              std::string::npos);
  }
}

}  // namespace
