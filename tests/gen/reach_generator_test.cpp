// The procedural reaching family: determinism, hands on target (measured on the saved BVH), ground
// truth, durations, continuity, planted feet, manifest, layouts, settings validation.

#include "gmi/gen/family.hpp"

#include <gtest/gtest.h>

#include <toml++/toml.h>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <string>

#include "error_of.hpp"
#include "gmi/core/error.hpp"
#include "gmi/core/io.hpp"
#include "gmi/motion/bvh_io.hpp"
#include "test_paths.hpp"

namespace fs = std::filesystem;
using gmi::Motion;
using gmi::Vec3;
using gmi::gen::ReachLayout;
using gmi::gen::ReachSettings;
using gmi::test::error_of;

namespace {

Vec3 position(const Eigen::MatrixXd& p, int frame, int joint) {
  return p.block<1, 3>(frame, 3 * joint).transpose();
}

int joint_index(const std::string& name) {
  return gmi::gen::reach_skeleton()->index(name);
}

// The 16-sample family of seed 1, generated in memory once.
struct Family {
  ReachSettings settings;
  std::vector<gmi::gen::ReachClip> clips;
  std::vector<Motion> motions;
};
const Family& family16() {
  static const Family f = [] {
    Family f;
    f.clips = gmi::gen::reach_family_clips("mem", f.settings);
    for (const auto& c : f.clips)
      f.motions.push_back(gmi::gen::reach_motion(f.settings, c.turn_deg, c.height, c.noise_seed));
    return f;
  }();
  return f;
}

}  // namespace

TEST(ReachSkeleton, HumanoidWithUsualNamesAndChannels) {
  const auto sk = gmi::gen::reach_skeleton();
  ASSERT_EQ(sk->size(), 22);
  for (const char* name :
       {"Hips",         "Spine",     "Spine1",      "Spine2",      "Neck",          "Head",
        "LeftShoulder", "LeftArm",   "LeftForeArm", "LeftHand",    "RightShoulder", "RightArm",
        "RightForeArm", "RightHand", "LeftUpLeg",   "LeftLeg",     "LeftFoot",      "LeftToeBase",
        "RightUpLeg",   "RightLeg",  "RightFoot",   "RightToeBase"})
    EXPECT_TRUE(sk->find(name).has_value()) << name;
  EXPECT_EQ(sk->joint(0).name, "Hips");
  EXPECT_EQ(sk->joint(0).channels.size(), 6u);
  EXPECT_TRUE(sk->joint(0).has_position);
  for (int j = 1; j < sk->size(); ++j) {
    EXPECT_EQ(sk->joint(j).channels.size(), 3u) << sk->joint(j).name;
    EXPECT_FALSE(sk->joint(j).has_position);
    EXPECT_EQ(sk->joint(j).rotation_order, gmi::EulerOrder::ZXY);
  }
  int end_sites = 0;
  for (const auto& j : sk->joints()) end_sites += j.has_end_site;
  EXPECT_EQ(end_sites, 5);  // head, two hands, two toes

  // Rest pose: head top ~170 cm, Hips at 95 cm, left side +X.
  const Motion rest = Motion::rest(sk, 1, 1.0 / 30);
  const Eigen::MatrixX3d p = gmi::joint_positions(rest, 0);
  const int head = sk->index("Head");
  EXPECT_NEAR(p(head, 1) + sk->joint(head).end_site.y(), 170.0, 1e-9);
  EXPECT_NEAR(p(0, 1), 95.0, 1e-9);
  EXPECT_GT(p(sk->index("LeftHand"), 0), 50.0);
  EXPECT_LT(p(sk->index("RightHand"), 0), -50.0);
}

TEST(ReachGenerator, HandEndsOnTargetAcrossTheRange) {
  ReachSettings s;
  double worst = 0;
  for (double turn : {0.0, 55.0, 110.0, 165.0, 220.0})
    for (double height : {0.0, 40.0, 80.0, 120.0, 160.0, 200.0})
      for (std::optional<std::uint64_t> seed :
           {std::optional<std::uint64_t>{}, std::optional<std::uint64_t>{7}}) {
        const Motion m = gmi::gen::reach_motion(s, turn, height, seed);
        const Eigen::MatrixX3d p = gmi::joint_positions(m, m.frames - 1);
        const Vec3 hand = p.row(joint_index("RightHand")).transpose();
        const double err = (hand - gmi::gen::reach_target(s.radius, turn, height)).norm();
        worst = std::max(worst, err);
        const auto c = gmi::gen::reach_achieved(m);
        EXPECT_NEAR(c.turn_deg, turn, 1e-6) << turn << " " << height;
        EXPECT_NEAR(c.height, height, 1e-6) << turn << " " << height;
      }
  EXPECT_LT(worst, 1e-6);
}

TEST(ReachGenerator, SavedFamilyHandsOnTargetWithinOneCentimetre) {
  gmi::test::ScratchDir dir("reach_family");
  ReachSettings s;
  const auto family = gmi::gen::write_reach_family(dir.path, s);
  ASSERT_EQ(family.clips.size(), 16u);
  double worst = 0;
  for (const auto& c : family.clips) {
    const Motion m = gmi::load_bvh(c.file);
    EXPECT_EQ(m.frames, c.frames);
    const Eigen::MatrixX3d p = gmi::joint_positions(m, m.frames - 1);
    const Vec3 hand = p.row(m.skeleton->index("RightHand")).transpose();
    const double err = (hand - gmi::gen::reach_target(s.radius, c.turn_deg, c.height)).norm();
    worst = std::max(worst, err);
    const auto a = gmi::gen::reach_achieved(m);
    EXPECT_NEAR(a.turn_deg, c.turn_deg, 0.05) << c.name;
    EXPECT_NEAR(a.height, c.height, 0.05) << c.name;
  }
  EXPECT_LT(worst, 1.0);
  EXPECT_LT(worst, 0.05);  // the BVH text's 6 significant digits cost far less than 1 cm
}

TEST(ReachGenerator, DeterministicForASeed) {
  gmi::test::ScratchDir a("reach_a"), b("reach_b"), c("reach_c");
  ReachSettings s;
  s.samples = 6;
  gmi::gen::write_reach_family(a.path, s);
  gmi::gen::write_reach_family(b.path, s);
  s.seed = 2;
  gmi::gen::write_reach_family(c.path, s);
  int differing = 0;
  for (int i = 0; i < 6; ++i) {
    const std::string name = "reach_0" + std::to_string(i) + ".bvh";
    const std::string ta = gmi::read_file(a.path / name);
    EXPECT_EQ(ta, gmi::read_file(b.path / name)) << name;
    differing += ta != gmi::read_file(c.path / name);
  }
  EXPECT_EQ(differing, 6);
  EXPECT_EQ(gmi::read_file(a.path / "reach.toml"), gmi::read_file(b.path / "reach.toml"));
  EXPECT_NE(gmi::read_file(a.path / "reach.toml"), gmi::read_file(c.path / "reach.toml"));
}

TEST(ReachGenerator, GroundTruthDiffersFromNoisyClipSlightly) {
  ReachSettings s;
  for (auto [turn, height] : {std::pair{30.0, 120.0}, {150.0, 20.0}, {200.0, 190.0}}) {
    const Motion clean = gmi::gen::reach_motion(s, turn, height, std::nullopt);
    const Motion noisy = gmi::gen::reach_motion(s, turn, height, 11);
    const Motion clean2 = gmi::gen::reach_motion(s, turn, height, std::nullopt);
    EXPECT_EQ(gmi::joint_positions(clean), gmi::joint_positions(clean2));
    const Eigen::MatrixX3d pc = gmi::joint_positions(clean, clean.frames - 1);
    const Eigen::MatrixX3d pn = gmi::joint_positions(noisy, noisy.frames - 1);
    const double final_diff = (pc - pn).rowwise().norm().maxCoeff();
    EXPECT_GT(final_diff, 0.5) << turn << " " << height;   // the noise shows in the final pose
    EXPECT_LT(final_diff, 25.0) << turn << " " << height;  // ... but it is the same reach
    const int hand = joint_index("RightHand");
    EXPECT_LT((pc.row(hand) - pn.row(hand)).norm(), 1e-6);
    EXPECT_LE(std::abs(clean.frames - noisy.frames), 5);
    // Mid-move poses differ by more than the final ones' noise alone would explain.
    const Eigen::MatrixX3d mc = gmi::joint_positions(clean, clean.frames / 2);
    const Eigen::MatrixX3d mn = gmi::joint_positions(noisy, clean.frames / 2);
    EXPECT_GT((mc - mn).rowwise().norm().maxCoeff(), 0.5);
  }
  // noise_scale = 0 is the ground truth.
  ReachSettings quiet;
  quiet.noise_scale = 0;
  EXPECT_EQ(gmi::joint_positions(gmi::gen::reach_motion(quiet, 80, 60, 5)),
            gmi::joint_positions(gmi::gen::reach_motion(quiet, 80, 60, std::nullopt)));
}

TEST(ReachGenerator, ClipsDifferInLengthWithDistance) {
  const Family& f = family16();
  std::set<int> lengths;
  int shortest = 1 << 30, longest = 0;
  for (const Motion& m : f.motions) {
    lengths.insert(m.frames);
    shortest = std::min(shortest, m.frames);
    longest = std::max(longest, m.frames);
  }
  EXPECT_GE(lengths.size(), 8u);
  EXPECT_GE(longest - shortest, 15);
  // Noise-free: the duration grows with the hand's travel.
  ReachSettings s;
  const Motion near = gmi::gen::reach_motion(s, 0, 100, std::nullopt);
  const Motion far = gmi::gen::reach_motion(s, 180, 200, std::nullopt);
  EXPECT_GT(far.frames, near.frames + 15);
  EXPECT_NEAR(near.frame_time, 1.0 / 30, 1e-12);
}

TEST(ReachGenerator, StartsStandingAtTheCanonicalPose) {
  for (const Motion& m : family16().motions) {
    EXPECT_LT((m.translation(0, 0) - Vec3(0, 95, 0)).norm(), 1e-12);
    EXPECT_LT(m.rotation(0, 0).angularDistance(gmi::Quat::Identity()), 1e-12);
  }
  const Eigen::MatrixX3d a = gmi::joint_positions(family16().motions[0], 0);
  for (const Motion& m : family16().motions)
    EXPECT_LT((gmi::joint_positions(m, 0) - a).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(ReachGenerator, JointPositionsAreContinuous) {
  // 30 fps: at most 9 cm per frame (2.7 m/s: a fast human reach) for any joint, and at most
  // 3 cm/frame^2 of change of velocity (a jump, an Euler flip or an IK branch change would be
  // tens of cm).
  double max_step = 0, max_accel = 0;
  for (const Motion& m : family16().motions) {
    const Eigen::MatrixXd p = gmi::joint_positions(m);
    for (int f = 1; f < m.frames; ++f)
      for (int j = 0; j < m.joints(); ++j) {
        max_step = std::max(max_step, (position(p, f, j) - position(p, f - 1, j)).norm());
        if (f >= 2)
          max_accel = std::max(
              max_accel,
              (position(p, f, j) - 2 * position(p, f - 1, j) + position(p, f - 2, j)).norm());
      }
  }
  EXPECT_LT(max_step, 9.0);
  EXPECT_LT(max_accel, 3.0);
  EXPECT_GT(max_step, 1.0);  // it does move
}

TEST(ReachGenerator, FeetStayPlantedOrStepWithoutSliding) {
  // A toe on the floor (within 0.01 cm of its planted height: a stepping foot is lifted before it
  // moves) travels less than 0.05 cm in all;
  // it never goes below the floor; both feet end on the floor.
  for (const Motion& m : family16().motions) {
    const Eigen::MatrixXd p = gmi::joint_positions(m);
    for (const char* toe_name : {"LeftToeBase", "RightToeBase"}) {
      const int toe = joint_index(toe_name);
      const double planted = position(p, 0, toe).y();
      double sliding = 0;
      for (int f = 1; f < m.frames; ++f) {
        const Vec3 a = position(p, f - 1, toe), b = position(p, f, toe);
        EXPECT_GE(b.y(), planted - 1e-6) << toe_name;
        if (a.y() < planted + 0.01 && b.y() < planted + 0.01)
          sliding += Eigen::Vector2d(b.x() - a.x(), b.z() - a.z()).norm();
      }
      EXPECT_LT(sliding, 0.05) << toe_name;
      EXPECT_NEAR(position(p, m.frames - 1, toe).y(), planted, 1e-6) << toe_name;
    }
  }
  // A reach that needs no turn of the feet keeps them exactly in place.
  ReachSettings s;
  const Motion m = gmi::gen::reach_motion(s, -20, 120, 3);
  const Eigen::MatrixXd p = gmi::joint_positions(m);
  for (const char* name : {"LeftToeBase", "RightToeBase", "LeftFoot", "RightFoot"}) {
    const int j = joint_index(name);
    double drift = 0;
    for (int f = 0; f < m.frames; ++f)
      drift = std::max(drift, (position(p, f, j) - position(p, 0, j)).norm());
    EXPECT_LT(drift, 0.3) << name;
  }
}

TEST(ReachGenerator, ManifestParsesAndListsEveryClip) {
  gmi::test::ScratchDir dir("reach_manifest");
  ReachSettings s;
  const auto family = gmi::gen::write_reach_family(dir.path, s);
  EXPECT_EQ(family.manifest, dir.path / "reach.toml");
  toml::table t;
  ASSERT_NO_THROW(t = toml::parse_file(family.manifest.string()));
  EXPECT_EQ(t["name"].value<std::string>(), "reach");
  EXPECT_EQ(t["up"].value<std::string>(), "Y");
  EXPECT_EQ(t["mode"].value<std::string>(), "per-pose");
  EXPECT_EQ(t["control"]["axes"][0].value<std::string>(), "turn");
  EXPECT_EQ(t["control"]["axes"][1].value<std::string>(), "height");
  EXPECT_EQ(t["control"]["units"][0].value<std::string>(), "deg");
  EXPECT_EQ(t["control"]["units"][1].value<std::string>(), "cm");
  EXPECT_EQ(t["control"]["extractor"].value<std::string>(), "end-effector");
  EXPECT_EQ(t["control"]["joint"].value<std::string>(), "RightHand");
  EXPECT_EQ(t["control"]["frame"].value<int64_t>(), -1);
  EXPECT_EQ(t["alignment"]["gait"].value<bool>(), false);
  const toml::array* clips = t["clip"].as_array();
  ASSERT_NE(clips, nullptr);
  ASSERT_EQ(clips->size(), 16u);
  for (std::size_t i = 0; i < clips->size(); ++i) {
    const toml::table& c = *(*clips)[i].as_table();
    EXPECT_EQ(c["name"].value<std::string>(), family.clips[i].name);
    const std::string file = c["file"].value<std::string>().value_or("");
    EXPECT_EQ(file, family.clips[i].file.filename().string());
    EXPECT_TRUE(fs::exists(dir.path / file)) << file;
    const toml::array* ctl = c["control"].as_array();
    ASSERT_NE(ctl, nullptr);
    ASSERT_EQ(ctl->size(), 2u);
    ASSERT_TRUE((*ctl)[0].is_floating_point());
    EXPECT_NEAR((*ctl)[0].value<double>().value(), family.clips[i].turn_deg, 1e-5);
    EXPECT_NEAR((*ctl)[1].value<double>().value(), family.clips[i].height, 1e-5);
  }
}

TEST(ReachLayouts, ScatteredSixteenCoversTheRange) {
  ReachSettings s;
  for (std::uint64_t seed : {1u, 2u, 99u}) {
    s.seed = seed;
    const Eigen::MatrixX2d c = gmi::gen::reach_layout(s);
    ASSERT_EQ(c.rows(), 16);
    EXPECT_NEAR(c.col(0).minCoeff(), 0.0, 0.02 * 220);
    EXPECT_NEAR(c.col(0).maxCoeff(), 220.0, 0.02 * 220);
    EXPECT_NEAR(c.col(1).minCoeff(), 0.0, 0.02 * 200);
    EXPECT_NEAR(c.col(1).maxCoeff(), 200.0, 0.02 * 200);
    // Well spread (normalized nearest-neighbour distance), and not a grid: more than 4 distinct
    // turn values.
    double nearest = 1e9;
    std::set<long> turns;
    for (int i = 0; i < 16; ++i) {
      turns.insert(std::lround(c(i, 0) * 1000));
      for (int j = i + 1; j < 16; ++j)
        nearest =
            std::min(nearest, std::hypot((c(i, 0) - c(j, 0)) / 220, (c(i, 1) - c(j, 1)) / 200));
    }
    EXPECT_GT(nearest, 0.12) << seed;
    EXPECT_GT(turns.size(), 8u);
    // Every quadrant of the range holds samples.
    for (int qx = 0; qx < 2; ++qx)
      for (int qy = 0; qy < 2; ++qy) {
        int n = 0;
        for (int i = 0; i < 16; ++i)
          n += (c(i, 0) >= 110 * qx && c(i, 0) <= 110 * (qx + 1) && c(i, 1) >= 100 * qy &&
                c(i, 1) <= 100 * (qy + 1));
        EXPECT_GE(n, 2) << seed << " quadrant " << qx << qy;
      }
  }
  s.seed = 1;
  const Eigen::MatrixX2d a = gmi::gen::reach_layout(s);
  s.seed = 2;
  EXPECT_NE(a, gmi::gen::reach_layout(s));
}

TEST(ReachLayouts, GridIsTheNearestRectangularGrid) {
  ReachSettings s;
  s.layout = ReachLayout::grid;
  s.samples = 16;
  Eigen::MatrixX2d c = gmi::gen::reach_layout(s);
  ASSERT_EQ(c.rows(), 16);
  std::set<double> turns, heights;
  for (int i = 0; i < c.rows(); ++i) {
    turns.insert(c(i, 0));
    heights.insert(c(i, 1));
  }
  EXPECT_EQ(turns, (std::set<double>{0, 220.0 / 3, 440.0 / 3, 220}));
  EXPECT_EQ(heights.size(), 4u);
  EXPECT_EQ(*heights.begin(), 0);
  EXPECT_EQ(*heights.rbegin(), 200);
  s.samples = 12;
  EXPECT_EQ(gmi::gen::reach_layout(s).rows(), 12);  // 3 x 4
  s.samples = 10;
  EXPECT_EQ(gmi::gen::reach_layout(s).rows(), 9);  // 3 x 3
  s.samples = 1;
  c = gmi::gen::reach_layout(s);
  ASSERT_EQ(c.rows(), 1);
  EXPECT_DOUBLE_EQ(c(0, 0), 110);
  EXPECT_DOUBLE_EQ(c(0, 1), 100);
}

TEST(ReachLayouts, RandomIsSeededUniformInBounds) {
  ReachSettings s;
  s.layout = ReachLayout::random;
  s.samples = 200;
  const Eigen::MatrixX2d a = gmi::gen::reach_layout(s);
  ASSERT_EQ(a.rows(), 200);
  EXPECT_GE(a.col(0).minCoeff(), 0);
  EXPECT_LE(a.col(0).maxCoeff(), 220);
  EXPECT_GE(a.col(1).minCoeff(), 0);
  EXPECT_LE(a.col(1).maxCoeff(), 200);
  EXPECT_NEAR(a.col(0).mean(), 110, 15);  // 3.5 standard errors of the mean
  EXPECT_NEAR(a.col(1).mean(), 100, 15);
  EXPECT_EQ(a, gmi::gen::reach_layout(s));
  s.seed = 3;
  EXPECT_NE(a, gmi::gen::reach_layout(s));
  EXPECT_EQ(gmi::gen::parse_reach_layout("random"), ReachLayout::random);
  EXPECT_EQ(gmi::gen::parse_reach_layout("scattered"), ReachLayout::scattered);
  EXPECT_EQ(gmi::gen::parse_reach_layout("grid"), ReachLayout::grid);
  EXPECT_FALSE(gmi::gen::parse_reach_layout("Grid").has_value());
}

TEST(ReachControl, EndEffectorConventionOfTheManifest) {
  // Positive toward +X about +Y from +Z, wrapped into [-90, 270); heading of frame 0 removed.
  const auto sk = gmi::gen::reach_skeleton();
  const int hand = sk->index("RightHand");
  Motion m = Motion::rest(sk, 2, 1.0 / 30);
  // Put the hand where we want it by moving the root at frame 1 (root 0 stays at (0, 95, 0)).
  const Vec3 rest_hand = gmi::joint_positions(m, 0).row(hand).transpose();
  auto angle_at = [&](double x, double z) {
    m.translation(1, 0) = Vec3(0, 95, 0) + Vec3(x, 0, z) - Vec3(rest_hand.x(), 0, rest_hand.z());
    return gmi::gen::end_effector_control(m, hand, -1).turn_deg;
  };
  EXPECT_NEAR(angle_at(0, 50), 0, 1e-9);
  EXPECT_NEAR(angle_at(50, 0), 90, 1e-9);
  EXPECT_NEAR(angle_at(0, -50), 180, 1e-9);
  EXPECT_NEAR(angle_at(-50, 0), -90, 1e-9);
  EXPECT_NEAR(angle_at(-50, -50), 225, 1e-9);
  EXPECT_NEAR(angle_at(-50, 50), -45, 1e-9);
  EXPECT_NEAR(gmi::gen::end_effector_control(m, hand, 1).height, rest_hand.y(), 1e-9);
  // A frame-0 heading of +90 degrees makes the body's forward +X: a hand at +X is at 0.
  for (int f = 0; f < 2; ++f)
    m.rotation(f, 0) = gmi::yaw_rotation(std::numbers::pi / 2, Vec3::UnitY());
  const Vec3 h0 = gmi::joint_positions(m, 0).row(hand).transpose();
  m.translation(1, 0) = Vec3(0, 95, 0) + Vec3(60, 0, 0) - Vec3(h0.x(), 0, h0.z());
  EXPECT_NEAR(gmi::gen::end_effector_control(m, hand, 1).turn_deg, 0, 1e-9);
  EXPECT_THROW(gmi::gen::end_effector_control(m, hand, 2), gmi::Error);
  EXPECT_THROW(gmi::gen::end_effector_control(m, hand, -3), gmi::Error);
}

TEST(ReachSettingsTest, ValidateNamesTheBadField) {
  auto message = [](const ReachSettings& s) { return error_of([&] { s.validate(); }); };
  ReachSettings s;
  EXPECT_EQ(message(s), gmi::test::kNoError);
  s.samples = 0;
  EXPECT_NE(message(s).find("samples"), std::string::npos);
  s = {};
  s.radius = 60;
  EXPECT_NE(message(s).find("radius"), std::string::npos);
  s = {};
  s.turn_min = 230;
  s.turn_max = 220;
  EXPECT_NE(message(s).find("turn_max"), std::string::npos);
  s = {};
  s.height_max = 250;
  EXPECT_NE(message(s).find("height_max"), std::string::npos);
  s = {};
  s.frame_time = 0;
  EXPECT_NE(message(s).find("frame_time"), std::string::npos);
  s = {};
  s.hold_frames = 1;
  EXPECT_NE(message(s).find("hold_frames"), std::string::npos);
  s = {};
  s.noise_scale = -1;
  EXPECT_NE(message(s).find("noise_scale"), std::string::npos);
  s = {};
  s.name = "../x";
  EXPECT_NE(message(s).find("name"), std::string::npos);
  s = {};
  EXPECT_THROW(gmi::gen::reach_motion(s, 0, 250, std::nullopt), gmi::Error);
  EXPECT_THROW(gmi::gen::reach_motion(s, 300, 100, std::nullopt), gmi::Error);
}
