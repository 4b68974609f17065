// Real data: Motion from every BVH under ../shared/data/mocap, forward kinematics after a round
// trip through the writer (own layout and a forced rotation order) within 1e-4 of the skeleton's
// height, the Bandai channel facts, and the CMU scaled/unscaled cross-check.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "gmi/core/error.hpp"
#include "gmi/motion/bvh_io.hpp"
#include "test_paths.hpp"

namespace fs = std::filesystem;

namespace {

// Largest vertical extent (Y) of the joints over the frames: the skeleton's height in the file's
// units (a standing frame gives it; crouched frames give less).
double height(const Eigen::MatrixXd& p) {
  double h = 0;
  for (Eigen::Index f = 0; f < p.rows(); ++f) {
    double lo = INFINITY, hi = -INFINITY;
    for (Eigen::Index j = 0; j < p.cols() / 3; ++j) {
      lo = std::min(lo, p(f, 3 * j + 1));
      hi = std::max(hi, p(f, 3 * j + 1));
    }
    h = std::max(h, hi - lo);
  }
  return h;
}

gmi::Motion round_trip(const gmi::Motion& m, const gmi::MotionWriteOptions& opt) {
  const std::string text =
      gmi::bvh::write(gmi::motion_to_bvh(m, opt), gmi::bvh::WriteOptions{opt.precision});
  return gmi::motion_from_bvh(gmi::bvh::parse(text, "round trip"));
}

TEST(MotionMocap, RoundTripForwardKinematicsWithinHeightTolerance) {
  const auto files = gmi::test::mocap_bvh_files();
  ASSERT_EQ(files.size(), gmi::test::mocap_readme_total()) << "the count the mocap README states";
  for (const auto& path : files) {
    SCOPED_TRACE(path.string());
    const gmi::Motion m = gmi::load_bvh(path);
    const Eigen::MatrixXd p = gmi::joint_positions(m);
    const double h = height(p);
    ASSERT_GT(h, 0.5) << "every clip here is a standing human (metres, CMU units or cm)";
    gmi::MotionWriteOptions own;
    const double e_own = (gmi::joint_positions(round_trip(m, own)) - p).cwiseAbs().maxCoeff();
    EXPECT_LT(e_own, 1e-4 * h) << "own layout: max error " << e_own << ", height " << h;
    gmi::MotionWriteOptions xyz;
    xyz.rotation_order = gmi::EulerOrder::XYZ;
    const double e_xyz = (gmi::joint_positions(round_trip(m, xyz)) - p).cwiseAbs().maxCoeff();
    EXPECT_LT(e_xyz, 1e-4 * h) << "written as XYZ: max error " << e_xyz << ", height " << h;
  }
}

TEST(MotionMocap, SaveAndLoadThroughAFile) {
  const gmi::Motion m = gmi::load_bvh(gmi::test::mocap("cmu-via-bvh11/131_01.bvh"));
  const fs::path out = gmi::test::ScratchRoot::path() / "gmi_motion_mocap_test" / "131_01.bvh";
  gmi::save_bvh(m, out);
  const gmi::Motion back = gmi::load_bvh(out);
  const Eigen::MatrixXd p = gmi::joint_positions(m);
  EXPECT_EQ(back.frames, 994);
  EXPECT_LT((gmi::joint_positions(back) - p).cwiseAbs().maxCoeff(), 1e-4 * height(p));
  fs::remove_all(out.parent_path());
}

TEST(MotionMocap, BandaiStaticRootTranslationOnHipsChannelsEqualOffsets) {
  const gmi::Motion m = gmi::load_bvh(
      gmi::test::mocap("bandai-namco-research-motiondataset/dataset-2_walk_normal_001.bvh"));
  const auto& sk = *m.skeleton;
  ASSERT_EQ(sk.size(), 22);
  ASSERT_EQ(m.frames, 273);
  const int root = sk.index("joint_Root"), hips = sk.index("Hips"), spine = sk.index("Spine");
  EXPECT_EQ(sk.parent(hips), root);
  double root_move = 0, hips_move = 0, offset_gap = 0;
  for (int f = 0; f < m.frames; ++f) {
    root_move = std::max(root_move, m.translation(f, root).norm());
    hips_move = std::max(hips_move, (m.translation(f, hips) - m.translation(0, hips)).norm());
    for (int j = 0; j < sk.size(); ++j)
      if (j != root && j != hips)
        offset_gap = std::max(offset_gap, (m.translation(f, j) - sk.joint(j).offset).norm());
  }
  EXPECT_EQ(root_move, 0.0) << "joint_Root is static";
  EXPECT_GT(hips_move, 500.0) << "the walk's translation is on Hips (cm)";
  EXPECT_LT(offset_gap, 1e-3) << "non-root position channels equal the OFFSETs";
  // Hips about 90 cm high while walking.
  const auto p = gmi::joint_positions(m, 100);
  EXPECT_NEAR(p(hips, 1), 90.0, 10.0);
  EXPECT_EQ(sk.joint(spine).rotation_order, gmi::EulerOrder::ZXY);
}

TEST(MotionMocap, BandaiCycleClipMovesTheRootInstead) {
  const gmi::Motion m = gmi::load_bvh(
      gmi::test::mocap("bandai-namco-research-motiondataset/dataset-1_walk_normal_002.bvh"));
  const int root = m.skeleton->index("joint_Root");
  ASSERT_EQ(m.frames, 31);
  EXPECT_NEAR(m.translation(m.frames - 1, root).z() - m.translation(0, root).z(), 157.6, 0.5);
}

TEST(MotionMocap, ScaledCmuFileHasTheSameMotionInMetres) {
  // scaled_131_01.bvh re-encodes the Euler angles of 131_01.bvh (some differ by up to 180
  // degrees) and scales lengths to metres; forward kinematics must agree up to that scale.
  const gmi::Motion a = gmi::load_bvh(gmi::test::mocap("cmu-via-bvh11/131_01.bvh"));
  const gmi::Motion b = gmi::load_bvh(gmi::test::mocap("cmu-via-bvh11/scaled_131_01.bvh"));
  ASSERT_EQ(a.frames, 994);
  ASSERT_EQ(b.frames, 995);
  std::string why;
  EXPECT_TRUE(a.skeleton->same_topology(*b.skeleton, &why)) << why;
  const Eigen::MatrixXd pa = gmi::joint_positions(a);
  const Eigen::MatrixXd pb = gmi::joint_positions(b).topRows(994);
  const double s = (pa.array() * pb.array()).sum() / pa.squaredNorm();  // least-squares scale
  EXPECT_NEAR(s, 0.05644, 1e-5);
  EXPECT_LT((pa * s - pb).cwiseAbs().maxCoeff(), 1e-5) << "metres, i.e. 0.01 mm";
  EXPECT_LT((pa * 0.05644 - pb).cwiseAbs().maxCoeff(), 2e-4) << "with the README's rounded scale";
  // The angles themselves are written differently: at least one channel differs by > 90 degrees.
  const auto da = gmi::bvh::read(gmi::test::mocap("cmu-via-bvh11/131_01.bvh"));
  const auto db = gmi::bvh::read(gmi::test::mocap("cmu-via-bvh11/scaled_131_01.bvh"));
  const double max_angle_gap =
      (da.frames.rightCols(90) - db.frames.topRows(994).rightCols(90)).cwiseAbs().maxCoeff();
  EXPECT_GT(max_angle_gap, 90.0);
}

TEST(MotionMocap, ResampleCmuTo30FpsMatchesEveryFourthFrame) {
  const gmi::Motion m = gmi::load_bvh(gmi::test::mocap("cmu-via-assimp/01_01.bvh"));
  ASSERT_NEAR(m.frame_time, 1.0 / 120, 1e-6);
  gmi::Motion exact = m;
  exact.frame_time = 1.0 / 120;  // make 120 -> 30 an exact factor of 4
  const gmi::Motion r = gmi::resample(exact, 1.0 / 30);
  // round(2751 / 4) + 1 = 689 frames keep the duration; the last one (source time 2752) holds the
  // last source frame.
  ASSERT_EQ(m.frames, 2752);
  EXPECT_EQ(r.frames, 689);
  const Eigen::MatrixXd p = gmi::joint_positions(m), q = gmi::joint_positions(r);
  double e = 0;
  for (int f = 0; f < r.frames - 1; ++f)
    e = std::max(e, (q.row(f) - p.row(4 * f)).cwiseAbs().maxCoeff());
  EXPECT_LT(e, 1e-9);
  EXPECT_LT((q.row(688) - p.row(2751)).cwiseAbs().maxCoeff(), 1e-9);
  // Upsampling to 240 fps: every second frame is an original one, the others lie between.
  const gmi::Motion u = gmi::resample(exact, 1.0 / 240);
  EXPECT_EQ(u.frames, 2 * (m.frames - 1) + 1);
  const Eigen::MatrixXd pu = gmi::joint_positions(u);
  EXPECT_LT((pu.row(200) - p.row(100)).cwiseAbs().maxCoeff(), 1e-9);
  const double gap = (p.row(101) - p.row(100)).cwiseAbs().maxCoeff();
  EXPECT_LT((pu.row(201) - 0.5 * (p.row(100) + p.row(101))).cwiseAbs().maxCoeff(),
            0.05 * gap + 1e-9);
}

}  // namespace

// MotionWriteOptions::scale (gmi synth, chain, convert --scale): every translation written is
// multiplied (OFFSETs, end sites, position channels), rotations never. By 2 the joint positions
// read back are exactly twice the unscaled ones (both written with 17 digits: the same rotation
// text, and scaling by 2 commutes with every rounding); by 0.01 (cm to m) within rounding.
TEST(MotionMocap, WriteScaleMultipliesEveryTranslationAndNoRotation) {
  const gmi::Motion m = gmi::load_bvh(
      gmi::test::mocap("bandai-namco-research-motiondataset/dataset-2_walk_normal_001.bvh"));
  gmi::MotionWriteOptions plain;
  plain.precision = 17;
  const gmi::Motion a = round_trip(m, plain);
  const Eigen::MatrixXd pa = gmi::joint_positions(a);
  for (double scale : {2.0, 0.01}) {
    SCOPED_TRACE(scale);
    gmi::MotionWriteOptions scaled = plain;
    scaled.scale = scale;
    const gmi::bvh::Document da = gmi::motion_to_bvh(m, plain), db = gmi::motion_to_bvh(m, scaled);
    for (std::size_t j = 0; j < da.joints.size(); ++j) {
      EXPECT_EQ(db.joints[j].offset, da.joints[j].offset * scale) << da.joints[j].name;
      EXPECT_EQ(db.joints[j].end_site, da.joints[j].end_site * scale) << da.joints[j].name;
      for (std::size_t k = 0; k < da.joints[j].channels.size(); ++k) {
        const Eigen::Index c = da.joints[j].first_channel + static_cast<Eigen::Index>(k);
        const double factor = gmi::bvh::is_position(da.joints[j].channels[k]) ? scale : 1.0;
        EXPECT_EQ(db.frames.col(c), da.frames.col(c) * factor) << da.joints[j].name << " " << k;
      }
    }
    const Eigen::MatrixXd pb = gmi::joint_positions(round_trip(m, scaled));
    if (scale == 2.0)
      EXPECT_EQ(pb, pa * 2.0);
    else
      EXPECT_LT((pb - pa * scale).cwiseAbs().maxCoeff(), 1e-12 * pa.cwiseAbs().maxCoeff());
  }
  gmi::MotionWriteOptions bad;
  for (double s : {0.0, -1.0, double(INFINITY), double(NAN)}) {
    bad.scale = s;
    EXPECT_THROW(gmi::motion_to_bvh(m, bad), gmi::Error) << s;
  }
}
