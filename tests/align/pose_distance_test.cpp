#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "align_test_util.hpp"
#include "gmi/align/pose_distance.hpp"
#include "gmi/align/root.hpp"
#include "gmi/core/error.hpp"

namespace gmi::align {
namespace {

using gmi::test::bandai;
using ::testing::AllOf;
using ::testing::HasSubstr;

const Motion& clip_a() {
  return bandai("dataset-2_walk_normal_007.bvh");
}
const Motion& clip_b() {
  return bandai("dataset-2_walk-turn-left_normal_024.bvh");
}

// Independent oracle: the weighted mean squared distance of the two windows after rotating b by
// theta about Y and translating its weighted centroid onto a's, minimised over a fine grid of
// theta and then by golden-section search.
double brute_force(const Motion& a, int fa, const Motion& b, int fb, int window,
                   const std::vector<double>& w, FloorFit* apply = nullptr) {
  const Eigen::MatrixXd pa = joint_positions(a), pb = joint_positions(b);
  const int J = a.joints();
  std::vector<Vec3> A, B;
  std::vector<double> W;
  for (int k = 0; k < window; ++k) {
    const int ga = std::clamp(fa - window / 2 + k, 0, a.frames - 1);
    const int gb = std::clamp(fb - window / 2 + k, 0, b.frames - 1);
    for (int j = 0; j < J; ++j) {
      A.emplace_back(pa(ga, 3 * j), pa(ga, 3 * j + 1), pa(ga, 3 * j + 2));
      B.emplace_back(pb(gb, 3 * j), pb(gb, 3 * j + 1), pb(gb, 3 * j + 2));
      W.push_back(w.empty() ? 1.0 : w[j]);
    }
  }
  double wsum = 0;
  for (double x : W) wsum += x;
  auto cost = [&](double theta, Vec3* tout = nullptr) {
    const Quat r(Eigen::AngleAxisd(theta, Vec3(0, 1, 0)));
    Vec3 ca(0, 0, 0), cb(0, 0, 0);
    for (std::size_t i = 0; i < A.size(); ++i) ca += W[i] * A[i], cb += W[i] * (r * B[i]);
    Vec3 t = (ca - cb) / wsum;
    t.y() = 0;
    if (tout) *tout = t;
    double s = 0;
    for (std::size_t i = 0; i < A.size(); ++i) s += W[i] * (A[i] - (r * B[i] + t)).squaredNorm();
    return s / wsum;
  };
  if (apply) {  // evaluate a given transform instead of minimising
    const Quat r(Eigen::AngleAxisd(apply->heading, Vec3(0, 1, 0)));
    const Vec3 t(apply->floor.x(), 0, apply->floor.y());
    double s = 0;
    for (std::size_t i = 0; i < A.size(); ++i) s += W[i] * (A[i] - (r * B[i] + t)).squaredNorm();
    return s / wsum;
  }
  double best = 1e300, bt = 0;
  // The cost is c0 - c1 cos(theta - phi) in theta: a 1-degree grid brackets its minimum.
  for (int i = 0; i < 360; ++i) {
    const double th = -std::numbers::pi + i * 2 * std::numbers::pi / 360;
    const double c = cost(th);
    if (c < best) best = c, bt = th;
  }
  double lo = bt - 0.02, hi = bt + 0.02;
  for (int it = 0; it < 100; ++it) {
    const double m1 = lo + (hi - lo) * 0.382, m2 = lo + (hi - lo) * 0.618;
    if (cost(m1) < cost(m2))
      hi = m2;
    else
      lo = m1;
  }
  return std::min(best, cost(0.5 * (lo + hi)));
}

TEST(PoseDistance, ZeroForIdenticalPoses) {
  const PoseFeatures a(clip_a(), {});
  for (int f : {0, 1, 37, a.frames() - 1}) EXPECT_NEAR(pose_distance(a, f, a, f), 0.0, 1e-6);
  const Eigen::MatrixXd D = pose_distance_matrix(a, a);
  EXPECT_LT(D.diagonal().cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_GT(D(0, 30), 10.0);  // a different pose is far (cm^2)
}

TEST(PoseDistance, DefaultWeightsSkipTheStaticRoot) {
  const PoseFeatures a(clip_a(), {});
  ASSERT_EQ(a.weights().size(), 22u);
  EXPECT_EQ(a.weights()[0], 0.0);  // joint_Root, above the body root Hips
  for (int j = 1; j < 22; ++j) EXPECT_DOUBLE_EQ(a.weights()[j], 1.0 / (21 * 5));
}

TEST(PoseDistance, MatchesBruteForceOracle) {
  const PoseFeatures a(clip_a(), {}), b(clip_b(), {});
  std::vector<double> w(22, 1.0);
  w[0] = 0.0;  // the default: joint_Root (static, above Hips) does not count
  for (auto [fa, fb] : {std::pair{0, 0}, {12, 40}, {100, 3}, {223, 149}, {60, 75}}) {
    const double d = pose_distance(a, fa, b, fb);
    const double oracle = brute_force(clip_a(), fa, clip_b(), fb, 5, w);
    EXPECT_NEAR(d, oracle, 1e-6 * std::max(1.0, oracle)) << fa << "," << fb;
    // The closed-form transform achieves the distance.
    FloorFit fit = FloorFit::compute(a, fa, b, fb);
    EXPECT_NEAR(fit.distance, d, 1e-9 * std::max(1.0, d));
    EXPECT_NEAR(brute_force(clip_a(), fa, clip_b(), fb, 5, w, &fit), d, 1e-6 * std::max(1.0, d));
  }
}

TEST(PoseDistance, WeightsAndWindowMatchOracle) {
  PoseDistanceSettings s;
  s.window = 9;
  s.joint_weights.assign(clip_a().joints(), 1.0);
  s.joint_weights[clip_a().skeleton->index("Foot_L")] = 5.0;
  s.joint_weights[clip_a().skeleton->index("Head")] = 0.0;
  const PoseFeatures a(clip_a(), s), b(clip_b(), s);
  for (auto [fa, fb] : {std::pair{2, 1}, {50, 60}, {220, 148}}) {
    const double oracle = brute_force(clip_a(), fa, clip_b(), fb, 9, s.joint_weights);
    EXPECT_NEAR(pose_distance(a, fa, b, fb), oracle, 1e-6 * std::max(1.0, oracle));
  }
}

TEST(PoseDistance, InvariantToFloorTranslationAndRotation) {
  const PoseFeatures a(clip_a(), {}), b(clip_b(), {});
  const Eigen::MatrixXd D = pose_distance_matrix(a, b);
  for (auto [x, z, h] :
       {std::tuple{350.0, -120.0, 1.3}, {-2000.0, 45.0, -2.9}, {0.0, 0.0, 3.14159}}) {
    FloorPlacement p;
    p.floor = Eigen::Vector2d(x, z);
    p.heading = h;
    const PoseFeatures bm(apply_placement(clip_b(), p), {});
    const Eigen::MatrixXd Dm = pose_distance_matrix(a, bm);
    EXPECT_LT((D - Dm).cwiseAbs().maxCoeff(), 1e-6 * std::max(1.0, D.maxCoeff())) << x << "," << h;
  }
}

TEST(PoseDistance, Symmetric) {
  const PoseFeatures a(clip_a(), {}), b(clip_b(), {});
  const Eigen::MatrixXd ab = pose_distance_matrix(a, b), ba = pose_distance_matrix(b, a);
  EXPECT_LT((ab - ba.transpose()).cwiseAbs().maxCoeff(), 1e-6 * ab.maxCoeff());
}

TEST(PoseDistance, MatrixEqualsPairwise) {
  const PoseFeatures a(clip_a(), {}), b(clip_b(), {});
  const Eigen::MatrixXd D = pose_distance_matrix(a, b);
  ASSERT_EQ(D.rows(), a.frames());
  ASSERT_EQ(D.cols(), b.frames());
  for (int i = 0; i < a.frames(); i += 7)
    for (int j = 0; j < b.frames(); j += 5)
      EXPECT_NEAR(D(i, j), pose_distance(a, i, b, j), 1e-7 * std::max(1.0, D(i, j)));
}

TEST(PoseDistance, ClipTooShortForTheWindow) {
  const Motion shortclip = slice(clip_a(), 10, 13);  // 3 frames
  try {
    PoseFeatures f(shortclip, {}, "short.bvh");
    FAIL() << "expected gmi::Error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("short.bvh"));
    EXPECT_THAT(e.what(), HasSubstr("too short"));
    EXPECT_THAT(e.what(), HasSubstr("3 frames, window 5"));
  }
}

TEST(PoseDistance, InvalidSettingsNameTheField) {
  PoseDistanceSettings s;
  s.window = 4;
  EXPECT_THAT([&] { s.validate(22); }, ::testing::ThrowsMessage<Error>(HasSubstr("window = 4")));
  s.window = 5;
  s.joint_weights = {1.0, 2.0};
  EXPECT_THAT([&] { s.validate(22); }, ::testing::ThrowsMessage<Error>(
                                           HasSubstr("joint_weights has 2 entries, expected 22")));
  s.joint_weights.assign(22, 0.0);
  EXPECT_THAT([&] { s.validate(22); }, ::testing::ThrowsMessage<Error>(HasSubstr("all zero")));
  s.joint_weights[3] = -1;
  EXPECT_THAT([&] { s.validate(22); },
              ::testing::ThrowsMessage<Error>(HasSubstr("joint_weights[3]")));
}

}  // namespace
}  // namespace gmi::align
