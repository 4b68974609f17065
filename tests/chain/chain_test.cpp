// gmi::chain on real walks: a model of 9 Bandai `normal` walks (two strides from a left-foot
// contact, control = root displacement), built once for the binary.

#include <gtest/gtest.h>

#include <cmath>

#include "gmi/align/facing.hpp"
#include "gmi/align/root.hpp"
#include "gmi/bvh/document.hpp"
#include "gmi/chain/chain.hpp"
#include "gmi/core/error.hpp"
#include "gmi/core/io.hpp"
#include "gmi/core/progress.hpp"
#include "gmi/interp/builder.hpp"
#include "gmi/interp/manifest_writer.hpp"
#include "gmi/runtime/synthesizer.hpp"
#include "gmi/motion/bvh_io.hpp"
#include "test_paths.hpp"
#include "walk_family.hpp"

namespace {

class Chain : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const gmi::Manifest loaded = gmi::test::bandai_walk_manifest(
        "chain", "walk9",
        {"dataset-2_walk_normal_001",
         "dataset-2_walk_normal_007",
         "dataset-2_walk_normal_022",
         "dataset-2_walk-turn-left_normal_001",
         "dataset-2_walk-turn-left_normal_006",
         "dataset-2_walk-turn-left_normal_018",
         "dataset-2_walk-turn-right_normal_001",
         "dataset-2_walk-turn-right_normal_021",
         "dataset-2_walk-turn-right_normal_010"});
    gmi::SilentProgress quiet;
    const gmi::SampleSet samples = gmi::prepare_samples(loaded, quiet);
    model_ = gmi::build_model(samples, gmi::BuildSettings::from(loaded), quiet);
  }
  static std::shared_ptr<const gmi::Model> model_;

  static gmi::chain::Path displacements(std::vector<Eigen::Vector2d> rows) {
    gmi::chain::Path p;
    p.kind = gmi::chain::Path::Kind::Displacements;
    p.rows = std::move(rows);
    return p;
  }
  static gmi::chain::Path polyline(std::vector<Eigen::Vector2d> rows) {
    gmi::chain::Path p;
    p.kind = gmi::chain::Path::Kind::Polyline;
    p.rows = std::move(rows);
    return p;
  }
};
std::shared_ptr<const gmi::Model> Chain::model_;

// Body joints' global positions per frame.
std::vector<std::vector<gmi::Vec3>> body_positions(const gmi::Motion& m, int body_root) {
  const auto body = gmi::align::body_joints(*m.skeleton, body_root);
  const Eigen::MatrixXd p = gmi::joint_positions(m);
  std::vector<std::vector<gmi::Vec3>> out(static_cast<std::size_t>(m.frames));
  for (int f = 0; f < m.frames; ++f)
    for (int j : body) out[f].push_back(p.block<1, 3>(f, 3 * j).transpose());
  return out;
}

// Mean |second difference| of the body joints at frame f (cm per frame^2).
double acceleration(const std::vector<std::vector<gmi::Vec3>>& p, int f) {
  double a = 0;
  for (std::size_t k = 0; k < p[f].size(); ++k)
    a += (p[f + 1][k] - 2 * p[f][k] + p[f - 1][k]).norm();
  return a / static_cast<double>(p[f].size());
}

TEST_F(Chain, OneSegmentIsTheSegment) {
  gmi::chain::ChainSettings s;
  s.start.floor = Eigen::Vector2d(120, -40);
  s.start.heading = 0.7;
  const Eigen::Vector2d c(230, 30);
  const auto chain = gmi::chain::chain_walk(model_, displacements({c}), s);
  gmi::Synthesizer synth(model_);
  const gmi::Motion seg = synth.synthesize(c, s.start);
  ASSERT_EQ(chain.motion.frames, seg.frames);
  EXPECT_TRUE(chain.joins.empty());
  const Eigen::MatrixXd a = gmi::joint_positions(chain.motion), b = gmi::joint_positions(seg);
  EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_NEAR(chain.segments[0].rho, synth.reliability(), 1e-12);
}

// Issue 24: the samples' joint_Root (above the body root, Hips) is static at zero in every clip;
// synth and chain wrote it moved (e.g. -3.42 0 460.755 0 0 179.961 for --at 220,30). The joints
// above the body root come out exactly as the samples have them, in the written BVH too, and the
// placement is on the body root: it starts at the requested floor position and facing heading,
// and the start moves the body rigidly.
TEST_F(Chain, JointsAboveTheBodyRootAreTheSamplesOwn) {
  const int br = model_->body_root();
  const auto& sk = *model_->skeleton();
  ASSERT_EQ(sk.joint(br).name, "Hips");
  ASSERT_EQ(sk.parent(br), 0);
  const int above_channels = static_cast<int>(sk.joint(0).channels.size());
  ASSERT_EQ(above_channels, 6);
  // Every sample's joint_Root channels, as the files have them: one constant row.
  Eigen::RowVectorXd expected;
  for (const std::string& name : model_->sample_names()) {
    const gmi::bvh::Document d =
        gmi::bvh::read(gmi::test::mocap("bandai-namco-research-motiondataset") / (name + ".bvh"));
    for (Eigen::Index f = 0; f < d.frames.rows(); ++f) {
      const Eigen::RowVectorXd row = d.frames.row(f).head(above_channels);
      if (expected.size() == 0) expected = row;
      ASSERT_EQ(row, expected) << name << " frame " << f;
    }
  }
  auto check = [&](const gmi::Motion& m, const char* what) {
    const gmi::bvh::Document d = gmi::bvh::parse(gmi::bvh::write(gmi::motion_to_bvh(m)));
    for (Eigen::Index f = 0; f < d.frames.rows(); ++f)
      ASSERT_EQ(Eigen::RowVectorXd(d.frames.row(f).head(above_channels)), expected)
          << what << " frame " << f;
  };
  gmi::Synthesizer synth(model_);
  const Eigen::Vector2d c(220, 30);
  gmi::align::FloorPlacement start;
  start.floor = Eigen::Vector2d(220, 30);
  start.heading = 0.7;
  const gmi::Motion at_origin = synth.synthesize(c);
  const gmi::Motion placed = synth.synthesize(c, start);
  check(at_origin, "synthesized at the origin");
  check(placed, "synthesized at 220,30");
  // The body root starts at the requested place, facing the requested heading.
  const auto p0 = gmi::align::placement_at(placed, br, 0);
  EXPECT_NEAR(p0.floor.x(), 220, 1e-9);
  EXPECT_NEAR(p0.floor.y(), 30, 1e-9);
  EXPECT_NEAR(gmi::align::window_heading(placed, br, 2), 0.7, 1e-9);
  // The start moves the body rigidly: placed = yaw(0.7) at_origin + (220, 0, 30), joint by joint.
  const Eigen::Matrix3d r = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::MatrixXd a = gmi::joint_positions(at_origin), b = gmi::joint_positions(placed);
  double worst = 0;
  for (int j : gmi::align::body_joints(sk, br))
    for (int f = 0; f < placed.frames; ++f) {
      const Eigen::Vector3d pa = a.block<1, 3>(f, 3 * j).transpose();
      const Eigen::Vector3d pb = b.block<1, 3>(f, 3 * j).transpose();
      worst = std::max(worst, (r * pa + Eigen::Vector3d(220, 0, 30) - pb).cwiseAbs().maxCoeff());
    }
  EXPECT_LT(worst, 1e-6);
  // A chain: every segment and the chained motion.
  gmi::chain::ChainSettings s;
  s.start = start;
  const auto chain =
      gmi::chain::chain_walk(model_, displacements({{230, 0}, {220, 40}, {215, -45}}), s);
  check(chain.motion, "chain");
  for (const auto& seg : chain.segment_motions) check(seg, "chain segment");
}

TEST_F(Chain, JoinsAreContinuousInPositionAndVelocity) {
  const auto path = displacements({{230, 0}, {220, 40}, {220, 40}, {215, -45}, {230, 0}});
  gmi::chain::ChainSettings s;
  s.foot_lock = false;  // the blend itself, not the foot locking after it
  const auto chain = gmi::chain::chain_walk(model_, path, s);
  ASSERT_EQ(chain.joins.size(), 4u);
  const int br = model_->body_root();
  const auto p = body_positions(chain.motion, br);
  // The segments' own largest acceleration: the scale of a smooth walk.
  double smooth = 0;
  for (const auto& m : chain.segment_motions) {
    const auto q = body_positions(m, br);
    for (int f = 1; f + 1 < m.frames; ++f) smooth = std::max(smooth, acceleration(q, f));
  }
  double at_joins = 0;
  for (const auto& [a, b] : chain.joins) {
    for (int f : {a, b}) {
      at_joins = std::max({at_joins, acceleration(p, f), acceleration(p, f - 1)});
      // A jump in position or velocity at a blend's first or last frame would show as a second
      // difference far above the walk's own.
      EXPECT_LT(acceleration(p, f), smooth) << "frame " << f;
      EXPECT_LT(acceleration(p, f - 1), smooth) << "frame " << f - 1;
    }
  }
  // The same segments concatenated end to end without a blend do jump: the test can fail.
  const auto& s0 = chain.segment_motions[0];
  const auto q0 = body_positions(s0, br), q1 = body_positions(chain.segment_motions[1], br);
  const int e = (s0.frames - 1) / 2;  // segment 1 starts at segment 0's last stride
  double jump = 0;
  for (std::size_t k = 0; k < q0[e].size(); ++k)
    jump += ((q1[1][k] - q1[0][k]) - (q0[e][k] - q0[e - 1][k])).norm() / q0[e].size();
  std::printf(
      "largest mean acceleration of the segments %.3f, of the chain at the joins %.3f, a "
      "concatenation's jump %.3f cm/frame^2\n",
      smooth, at_joins, jump);
  EXPECT_GT(jump, smooth);
  // The chain starts with segment 0's first pose.
  EXPECT_LT(
      (gmi::joint_positions(chain.motion, 0) - gmi::joint_positions(s0, 0)).cwiseAbs().maxCoeff(),
      1e-6);
}

TEST_F(Chain, PolylineReachesItsEnd) {
  // A quarter circle of radius 300 cm to the left.
  std::vector<Eigen::Vector2d> pts;
  for (int i = 0; i <= 20; ++i) {
    const double a = i / 20.0 * M_PI / 2;
    pts.emplace_back(300 - 300 * std::cos(a), 300 * std::sin(a));
  }
  const auto chain = gmi::chain::chain_walk(model_, polyline(pts));
  const auto rep = gmi::chain::report(chain, *model_);
  std::printf("quarter circle: %zu segments, end error %.2f cm, path distance %.2f / %.2f cm\n",
              chain.segments.size(), rep.end_error, rep.mean_path_distance, rep.max_path_distance);
  EXPECT_GE(chain.segments.size(), 2u);
  EXPECT_LT(rep.end_error, 5.0);
  EXPECT_LT(rep.max_path_distance, 15.0);
  for (const auto& g : chain.segments) {
    EXPECT_GT(g.control[1], 0) << "every segment turns left";
    EXPECT_GE(g.rho, 0);
    EXPECT_LE(g.rho, 1);
  }
}

TEST_F(Chain, DisplacementListEndsWhereItIsAsked) {
  // tests/data/chain/turns.csv: 8 two-stride displacements (straight, three left, straight, two
  // right, straight), about 10 m. Open loop every segment asks for its row and the placement
  // errors add up; closed loop every segment aims from where the chain is at its planned window
  // end.
  const auto path = gmi::chain::load_path(gmi::test::source_dir() / "tests/data/chain/turns.csv");
  ASSERT_EQ(path.rows.size(), 8u);
  gmi::chain::ChainSettings s;
  const auto closed = gmi::chain::chain_walk(model_, path, s);
  s.closed_loop = false;
  const auto open = gmi::chain::chain_walk(model_, path, s);
  const auto rc = gmi::chain::report(closed, *model_), ro = gmi::chain::report(open, *model_);
  std::printf("turns.csv, %.0f cm: end error closed loop %.2f cm, open loop %.2f cm\n",
              rc.path_length, rc.end_error, ro.end_error);
  EXPECT_GT(rc.path_length, 950);
  EXPECT_LT(rc.end_error, 5.0);  // target: 10 cm per 10 m
  EXPECT_GT(ro.end_error, 4 * rc.end_error);
  ASSERT_EQ(closed.segments.size(), 8u);
  for (std::size_t k = 0; k < closed.segments.size(); ++k) {
    const auto& g = closed.segments[k];
    std::printf("  segment %zu: path %.1f, %.1f requested %.1f, %.1f achieved %.1f, %.1f; end %.2f "
                "cm from its target\n",
                k + 1, g.path_control[0], g.path_control[1], g.control[0], g.control[1],
                g.achieved[0], g.achieved[1], (g.end - g.target).norm());
    EXPECT_EQ(g.path_control, path.rows[k]);
    // The model's own extractor on the segment: the displacement it was asked for, and the
    // segment's end where it aimed.
    EXPECT_LT((g.achieved - g.control).norm(), 2.0) << "segment " << k + 1;
    EXPECT_LT((g.end - g.target).norm(), 2.0) << "segment " << k + 1;
    for (int d = 0; d < 2; ++d) {  // corrections stay inside the samples' bounds
      EXPECT_GE(g.control[d], std::min(model_->lower()[d], path.rows[k][d]) - 1e-9);
      EXPECT_LE(g.control[d], std::max(model_->upper()[d], path.rows[k][d]) + 1e-9);
    }
    // Open loop asks for the row itself.
    EXPECT_EQ(open.segments[k].control, open.segments[k].path_control);
  }
  // The final body-root position is the last segment's end.
  EXPECT_NEAR(rc.end_error, (closed.segments.back().end - closed.requested.back()).norm(), 1.0);
}

TEST_F(Chain, ClosedLoopRequestsStayInsideTheBounds) {
  // Rows at the samples' shortest forward displacement: the chain runs ahead of the plan, so the
  // corrections would ask for less than any sample walks; they are cut back to the bound.
  const double lo = model_->lower()[0];
  const auto path = displacements({{lo, 0}, {lo, 0}, {lo, 0}, {lo, 0}});
  const auto chain = gmi::chain::chain_walk(model_, path);
  int clamped = 0;
  for (const auto& g : chain.segments) {
    EXPECT_GE(g.control[0], lo - 1e-9);
    EXPECT_LE(g.control[0], model_->upper()[0] + 1e-9);
    EXPECT_GE(g.control[1], model_->lower()[1] - 1e-9);
    EXPECT_LE(g.control[1], model_->upper()[1] + 1e-9);
    EXPECT_FALSE(g.extrapolated);
    clamped += g.clamped;
  }
  EXPECT_GE(clamped, 1);
  EXPECT_FALSE(chain.segments.front().clamped);  // the first segment asks for its row
}

TEST_F(Chain, FootprintsAlternateAndThePictureIsWritten) {
  const auto chain =
      gmi::chain::chain_walk(model_, displacements({{230, 0}, {225, 30}, {225, 30}, {230, 0}}));
  const auto fp = gmi::chain::footprints(chain, *model_);
  // 5 strides from a left touchdown to a left touchdown: 6 left contacts, 5 right ones (a run
  // cut by the clip's ends still counts), each a step apart.
  EXPECT_GE(fp.left.size(), 5u);
  EXPECT_GE(fp.right.size(), 4u);
  for (std::size_t i = 1; i < fp.left.size(); ++i) {
    const double stride = (fp.left[i] - fp.left[i - 1]).norm();
    EXPECT_GT(stride, 80) << i;
    EXPECT_LT(stride, 160) << i;
  }
  const auto file = gmi::test::scratch("chain") / "chain.png";
  gmi::chain::save_plot(chain, *model_, file, "test chain");
  const std::string bytes = gmi::read_file(file);
  ASSERT_GT(bytes.size(), 1000u);
  EXPECT_EQ(bytes.substr(1, 3), "PNG");
}

TEST_F(Chain, PathsThatCannotBeCutAreRefused) {
  auto message = [&](const gmi::chain::Path& p, int segments) {
    gmi::chain::ChainSettings s;
    s.segments = segments;
    try {
      gmi::chain::chain_walk(model_, p, s);
    } catch (const gmi::Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(polyline({{0, 0}, {0, 0}}), 0).find("fewer than two distinct points"),
            std::string::npos);
  EXPECT_NE(message(polyline({{0, 0}, {0, 60}}), 0).find("cannot be cut into 1 two-stride"),
            std::string::npos);
  EXPECT_NE(message(polyline({{0, 0}, {0, 500}}), 20).find("cannot be cut into 20 two-stride"),
            std::string::npos);
  EXPECT_EQ(message(polyline({{0, 0}, {0, 500}}), 0), "no error");
}

TEST_F(Chain, ExtrapolatedSegmentsWarnOrAreRefused) {
  const auto path = displacements({{230, 0}, {400, 0}});
  const auto chain = gmi::chain::chain_walk(model_, path);
  ASSERT_EQ(chain.warnings.size(), 1u);
  EXPECT_NE(chain.warnings[0].find("segment 2"), std::string::npos);
  EXPECT_TRUE(chain.segments[1].extrapolated);
  EXPECT_FALSE(chain.segments[0].extrapolated);
  gmi::chain::ChainSettings s;
  s.strict = true;
  EXPECT_THROW(gmi::chain::chain_walk(model_, path, s), gmi::Error);
}

// Issue 24, item 15: a path 0,0 -> 0,1e9 or a million rows ran 30 s and exhausted 8 GB before
// "out of memory"; a 1e300 row printed a 300-digit warning and then "bvh write: frame 0 holds a
// non-finite number" without naming the CSV. Now each is refused, naming the path's file, before
// any segment is synthesized.
TEST_F(Chain, PathsBeyondTheLimitsAreRefusedBeforeAnyWork) {
  auto message = [&](gmi::chain::Path p, const gmi::chain::ChainSettings& s = {}) {
    p.source = "p.csv";
    try {
      gmi::chain::chain_walk(model_, p, s);
    } catch (const gmi::Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  // 1e9 cm at the samples' strides: millions of segments, far beyond 2^24 joint poses.
  const std::string polyline_error = message(polyline({{0, 0}, {0, 1e9}}));
  EXPECT_NE(polyline_error.find("p.csv: the path needs "), std::string::npos) << polyline_error;
  EXPECT_NE(polyline_error.find("two-stride segments, a walk of "), std::string::npos);
  EXPECT_NE(polyline_error.find("more than gmi holds in memory"), std::string::npos);
  const std::string rows_error =
      message(displacements(std::vector<Eigen::Vector2d>(1000000, Eigen::Vector2d(230, 0))));
  EXPECT_NE(rows_error.find("p.csv: the path needs 1e+06 two-stride segments"), std::string::npos)
      << rows_error;
  // 30 rows fit (the walk and its segments are far below the limits).
  const auto path_30 = displacements(std::vector<Eigen::Vector2d>(30, Eigen::Vector2d(230, 0)));
  gmi::chain::ChainSettings open;
  open.closed_loop = false;
  EXPECT_EQ(message(path_30, open), "no error");
  // Rows and start beyond 1e9 (a Path built in code; the CSV reader names the line itself).
  EXPECT_NE(message(displacements({{230, 0}, {1e300, 0}})).find("p.csv: row 2 holds 1e+300"),
            std::string::npos);
  gmi::chain::ChainSettings far;
  far.start.floor = Eigen::Vector2d(1e308, 1e308);
  EXPECT_NE(message(displacements({{230, 0}}), far).find("chain start: beyond +-1e9"),
            std::string::npos);
}

// A UTF-8 byte order mark (spreadsheets write one) was refused with "unknown header 'x,z'", the
// mark invisible in the message: it is skipped.
TEST(ChainPath, ByteOrderMarkIsSkipped) {
  const auto l = gmi::chain::parse_path("\xEF\xBB\xBFx,z\n0,0\n0,300\n", "p.csv");
  EXPECT_EQ(l.kind, gmi::chain::Path::Kind::Polyline);
  ASSERT_EQ(l.rows.size(), 2u);
  EXPECT_EQ(l.rows[1], Eigen::Vector2d(0, 300));
}

TEST(ChainPath, CsvFormsAndErrors) {
  auto d = gmi::chain::parse_path("# turns\nforward,left\n230,0\n 220 , 30\n", "p.csv");
  EXPECT_EQ(d.kind, gmi::chain::Path::Kind::Displacements);
  ASSERT_EQ(d.rows.size(), 2u);
  EXPECT_EQ(d.rows[1], Eigen::Vector2d(220, 30));
  auto l = gmi::chain::parse_path("x,z\n0,0\n0,300\n", "p.csv");
  EXPECT_EQ(l.kind, gmi::chain::Path::Kind::Polyline);
  auto what = [](const std::string& text) {
    try {
      gmi::chain::parse_path(text, "p.csv");
    } catch (const gmi::Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(what("a,b\n1,2\n").find("p.csv:1: unknown header"), std::string::npos);
  EXPECT_NE(what("forward,left\n1,nan\n").find("p.csv:2: expected two finite numbers"),
            std::string::npos);
  EXPECT_NE(what("forward,left\n1,2,3\n").find("p.csv:2: expected two comma-separated"),
            std::string::npos);
  EXPECT_NE(what("forward,left\n").find("no rows"), std::string::npos);
  // Issue 24, item 15: numbers beyond 1e9 are refused by line and column.
  EXPECT_NE(what("forward,left\n230,0\n1e300,0\n")
                .find("p.csv:3: 'forward' = 1e+300 is beyond +-1e9, the largest displacement"),
            std::string::npos);
  EXPECT_NE(what("x,z\n0,0\n0,-2e9\n")
                .find("p.csv:3: 'z' = -2e+09 is beyond +-1e9, the largest floor coordinate"),
            std::string::npos);
  EXPECT_EQ(gmi::chain::parse_path("forward,left\n230,0\n", "p.csv").source, "p.csv");
}

}  // namespace

// Issue 30: a walk that tires. A model of 9 Bandai walks of three styles (forward, left measured;
// energy declared per group: exhausted 0, normal 0.5, active 1), chained along a path whose
// third column is the energy of each segment: every segment is synthesized at its row's energy,
// the tired segments take longer, and the chain still ends where it is asked.
TEST(ChainStyle, EnergyChangesAlongThePath) {
  const gmi::Manifest flat = gmi::test::bandai_walk_manifest(
      "chain_style", "flat",
      {"dataset-2_walk_exhausted_001", "dataset-2_walk-turn-left_exhausted_005",
       "dataset-2_walk-turn-right_exhausted_009", "dataset-2_walk_normal_004",
       "dataset-2_walk-turn-left_normal_033", "dataset-2_walk-turn-right_normal_001",
       "dataset-2_walk_active_003", "dataset-2_walk-turn-left_active_006",
       "dataset-2_walk-turn-right_active_002"});
  const gmi::Manifest loaded = gmi::test::with_energy_by_style(flat, "chain_style");
  gmi::SilentProgress quiet;
  gmi::BuildSettings bs = gmi::BuildSettings::from(loaded);
  bs.variogram.p.fixed = gmi::geostat::VariogramShape::stable(1.0);
  const auto model = gmi::build_model(gmi::prepare_samples(loaded, quiet), bs, quiet);

  const gmi::chain::Path tiring = gmi::chain::parse_path(
      "forward,left,energy\n220,0,1\n215,0,0.75\n210,0,0.5\n205,0,0.25\n200,0,0\n", "tire.csv");
  ASSERT_EQ(tiring.declared, std::vector<std::string>{"energy"});
  const auto chain = gmi::chain::chain_walk(model, tiring);
  ASSERT_EQ(chain.segments.size(), 5u);
  // The same path at a constant energy 1, for comparison.
  const auto brisk = gmi::chain::chain_walk(
      model, gmi::chain::parse_path(
                 "forward,left,energy\n220,0,1\n215,0,1\n210,0,1\n205,0,1\n200,0,1\n", "b.csv"));
  gmi::Synthesizer syn(model);
  for (std::size_t k = 0; k < 5; ++k) {
    const auto& g = chain.segments[k];
    ASSERT_EQ(g.control.size(), 3);
    EXPECT_EQ(g.control[2], 1 - 0.25 * static_cast<double>(k));
    EXPECT_EQ(g.path_control[2], g.control[2]);
    // Each segment is the model's motion at its control (forward, left from the closed loop).
    const gmi::Motion alone = syn.synthesize(g.control, g.start);
    ASSERT_EQ(alone.frames, g.frames);
    const auto& seg = chain.segment_motions[k];
    EXPECT_LT((alone.translations.back() - seg.translations.back()).norm(), 1e-9) << k;
    // Its achieved displacement is what it was asked (the measured axes; 0.1-1.1 cm measured).
    EXPECT_LT((g.achieved - g.control.head(2)).norm(), 2.0) << k;
  }
  // The tiring walk slows down: from energy 0.5 on its segments take longer than the brisk
  // chain's at the same displacements (measured 59, 59, 62 frames against 54, 54, 54).
  for (std::size_t k = 2; k < 5; ++k)
    EXPECT_GT(chain.segments[k].frames, brisk.segments[k].frames + 2) << k;
  EXPECT_EQ(chain.segments[0].frames, brisk.segments[0].frames);

  // A polyline carries the energy at its points; each segment takes it at its target.
  const auto line = gmi::chain::chain_walk(
      model, gmi::chain::parse_path("x,z,energy\n0,0,1\n0,800,0\n", "line.csv"));
  ASSERT_GE(line.segments.size(), 3u);
  for (std::size_t k = 1; k < line.segments.size(); ++k)
    EXPECT_LT(line.segments[k].control[2], line.segments[k - 1].control[2]) << k;
  EXPECT_GT(line.segments.front().control[2], 0.5);
  EXPECT_EQ(line.segments.back().control[2], 0);

  auto what = [&](const std::string& text) {
    try {
      gmi::chain::chain_walk(model, gmi::chain::parse_path(text, "p.csv"));
    } catch (const gmi::Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(what("forward,left\n220,0\n")
                .find("p.csv: the path gives 0 declared value(s) per row, model 'styles' has 1 "
                      "declared axis/axes (energy) (hint: add the columns to the header: "
                      "forward,left,energy"),
            std::string::npos)
      << what("forward,left\n220,0\n");
  EXPECT_NE(what("forward,left,mood\n220,0,1\n")
                .find("p.csv: header column 3 'mood' is not the model's axis 'energy'"),
            std::string::npos);
  EXPECT_NE(what("forward,left,energy\n220,0\n")
                .find("p.csv:2: expected 3 comma-separated fields (as the header), got '220,0'"),
            std::string::npos);
  EXPECT_NE(what("forward,left,energy\n220,0,high\n")
                .find("p.csv:2: 'energy' must be a finite number, got 'high'"),
            std::string::npos);
  EXPECT_NE(what("forward,left,energy,energy\n220,0,1,1\n")
                .find("p.csv:1: header column 4 'energy' must name a declared axis once"),
            std::string::npos);
}
