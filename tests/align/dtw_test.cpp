#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <random>

#include "align_test_util.hpp"
#include "gmi/align/align.hpp"
#include "gmi/align/dtw.hpp"
#include "gmi/core/error.hpp"

namespace gmi::align {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

// Brute force over every path (small matrices): steps (1,1), (1,0), (0,1), runs <= L, keyframes.
double brute_force_cost(const Eigen::MatrixXd& c, int L, const std::vector<Keyframe>& keys) {
  const int R = static_cast<int>(c.rows()), S = static_cast<int>(c.cols());
  double best = std::numeric_limits<double>::infinity();
  std::vector<Keyframe> cells;
  std::function<void(int, int, int, int, double)> go = [&](int i, int j, int dir, int run,
                                                           double acc) {
    cells.push_back({i, j});
    acc += c(i, j);
    if (i == R - 1 && j == S - 1) {
      bool ok = true;
      for (const auto& k : keys) ok = ok && std::find(cells.begin(), cells.end(), k) != cells.end();
      if (ok) best = std::min(best, acc);
    } else {
      if (i + 1 < R && j + 1 < S) go(i + 1, j + 1, 0, 0, acc);
      if (i + 1 < R && !(dir == 1 && run >= L)) go(i + 1, j, 1, dir == 1 ? run + 1 : 1, acc);
      if (j + 1 < S && !(dir == 2 && run >= L)) go(i, j + 1, 2, dir == 2 ? run + 1 : 1, acc);
    }
    cells.pop_back();
  };
  go(0, 0, 0, 0, 0.0);
  return best;
}

Eigen::MatrixXd random_cost(int r, int s, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 10.0);
  Eigen::MatrixXd c(r, s);
  for (int i = 0; i < r; ++i)
    for (int j = 0; j < s; ++j) c(i, j) = u(rng);
  return c;
}

TEST(Dtw, MatchesBruteForceOnSmallMatrices) {
  unsigned seed = 1;
  for (auto [r, s] : {std::pair{5, 5}, {6, 8}, {8, 5}, {7, 7}, {4, 9}})
    for (int L : {1, 2, 3}) {
      const Eigen::MatrixXd c = random_cost(r, s, seed++);
      DtwSettings st;
      st.max_run = L;
      const double oracle = brute_force_cost(c, L, {});
      if (!std::isfinite(oracle)) {
        EXPECT_THROW(dtw(c, st), Error) << r << "x" << s << " L" << L;
        continue;
      }
      const WarpPath p = dtw(c, st);
      EXPECT_NEAR(p.cost, oracle, 1e-9) << r << "x" << s << " L" << L;
      std::string why;
      EXPECT_TRUE(check_path(p, r, s, st, &why)) << why;
      // With a keyframe.
      st.keyframes = {{r / 2, s / 2}};
      const double ok = brute_force_cost(c, L, st.keyframes);
      if (std::isfinite(ok)) {
        const WarpPath pk = dtw(c, st);
        EXPECT_NEAR(pk.cost, ok, 1e-9);
        EXPECT_TRUE(check_path(pk, r, s, st, &why)) << why;
      }
    }
}

TEST(Dtw, ConstraintsHoldOnEveryPath) {
  std::mt19937 rng(7);
  for (int n = 0; n < 60; ++n) {
    const bool keys = n % 2 == 1;
    const int r = 20 + static_cast<int>(rng() % 60);
    // With keyframes: comparable lengths and L >= 2, so a path always exists.
    const int s = keys ? r + static_cast<int>(rng() % (r / 3)) : 20 + static_cast<int>(rng() % 60);
    const int L = keys ? 2 + static_cast<int>(rng() % 3) : 1 + static_cast<int>(rng() % 4);
    DtwSettings st;
    st.max_run = L;
    if (keys) {
      const int a = r / 3, b = 2 * r / 3;
      st.keyframes = {{a, a * (s - 1) / (r - 1) + 1}, {b, b * (s - 1) / (r - 1) - 1}};
    }
    const Eigen::MatrixXd c = random_cost(r, s, 100 + n);
    // Without keyframes a path exists iff the longer side exceeds the shorter by at most
    // L (shorter + 1) steps.
    const int lo = std::min(r, s) - 1, hi = std::max(r, s) - 1;
    if (!keys && hi - lo > L * (lo + 1)) {
      EXPECT_THROW(dtw(c, st), Error) << r << "x" << s << " L" << L;
      continue;
    }
    const WarpPath p = dtw(c, st);
    std::string why;
    EXPECT_TRUE(check_path(p, r, s, st, &why)) << r << "x" << s << " L" << L << ": " << why;
    double sum = 0;
    for (auto [i, j] : p.cells) sum += c(i, j);
    EXPECT_NEAR(sum, p.cost, 1e-9);
    for (const Keyframe& k : st.keyframes)
      EXPECT_NE(std::find(p.cells.begin(), p.cells.end(), k), p.cells.end());
  }
}

TEST(Dtw, CheckPathCatchesViolations) {
  DtwSettings st;
  st.max_run = 2;
  WarpPath p;
  p.cells = {{0, 0}, {1, 0}, {2, 0}, {3, 0}, {3, 1}};
  std::string why;
  EXPECT_FALSE(check_path(p, 4, 2, st, &why));
  EXPECT_THAT(why, HasSubstr("horizontal"));
  p.cells = {{0, 0}, {1, 1}, {3, 2}};
  EXPECT_FALSE(check_path(p, 4, 3, st, &why));
  EXPECT_THAT(why, HasSubstr("invalid step"));
  p.cells = {{0, 0}, {1, 1}, {2, 2}};
  st.keyframes = {{1, 2}};
  EXPECT_FALSE(check_path(p, 3, 3, st, &why));
  EXPECT_THAT(why, HasSubstr("misses keyframe (1, 2)"));
}

TEST(Dtw, ImpossibleLengthsAreAClearError) {
  const Eigen::MatrixXd c = random_cost(10, 60, 3);
  EXPECT_THAT([&] { dtw(c, {}, "ref.bvh vs clip.bvh"); },
              ::testing::ThrowsMessage<Error>(
                  AllOf(HasSubstr("ref.bvh vs clip.bvh"), HasSubstr("10 and 60 frames"))));
}

TEST(Dtw, BadKeyframesAreErrors) {
  const Eigen::MatrixXd c = random_cost(30, 30, 4);
  DtwSettings st;
  st.keyframes = {{10, 10}, {9, 20}};
  EXPECT_THAT([&] { dtw(c, st); },
              ::testing::ThrowsMessage<Error>(HasSubstr("strictly increasing")));
  st.keyframes = {{10, 40}};
  EXPECT_THAT([&] { dtw(c, st); }, ::testing::ThrowsMessage<Error>(HasSubstr("outside")));
  st.keyframes = {{2, 20}};  // 20 sample frames in 2 reference frames: slope far beyond L+1
  EXPECT_THAT([&] { dtw(c, st); }, ::testing::ThrowsMessage<Error>(HasSubstr("(2, 20)")));
}

TEST(Warp, FromPathIsStrictlyIncreasingWithPinnedEnds) {
  for (unsigned seed = 0; seed < 20; ++seed) {
    const int r = 30 + static_cast<int>(seed), s = 45 - static_cast<int>(seed);
    const WarpPath p = dtw(random_cost(r, s, seed), {});
    const Warp w = Warp::from_path(p, r, s);
    ASSERT_EQ(w.frames(), r);
    EXPECT_DOUBLE_EQ(w(0), 0.0);
    EXPECT_DOUBLE_EQ(w(r - 1), s - 1.0);
    const auto d = w.increments();
    ASSERT_EQ(static_cast<int>(d.size()), r - 1);
    double sum = 0;
    for (double x : d) {
      EXPECT_GT(x, 0.0);
      sum += x;
    }
    EXPECT_NEAR(sum, s - 1.0, 1e-9);
    EXPECT_GT(w.min_slope(), 0.0);
    for (double t = 0; t <= r - 1; t += 0.37) EXPECT_NEAR(w.inverse(w(t)), t, 1e-9);
  }
}

TEST(Warp, PinnedKeyframesAreKeptExactly) {
  for (unsigned seed = 0; seed < 20; ++seed) {
    const int r = 40, s = 50;
    DtwSettings st;
    st.keyframes = {{12, 20}, {27, 33}};
    const WarpPath p = dtw(random_cost(r, s, seed), st);
    const Warp w = Warp::from_path(p, r, s, st.keyframes);
    for (const auto& [i, j] : st.keyframes) EXPECT_NEAR(w(i), j, 1e-9) << "seed " << seed;
    EXPECT_GT(w.min_slope(), 0.0);
    // The same path unpinned: the moving average may leave a keyframe's cell; pinned, the warp
    // away from the keyframes' 2-cell neighbourhoods is the same polyline.
    const Warp u = Warp::from_path(p, r, s);
    EXPECT_NEAR(w(5), u(5), 1e-9);
    EXPECT_NEAR(w(35), u(35), 1e-9);
  }
  const WarpPath p = dtw(random_cost(20, 20, 3), {});
  EXPECT_THAT([&] { Warp::from_path(p, 20, 20, {{5, 15}}); },
              ::testing::ThrowsMessage<Error>(HasSubstr("pinned cell (5, 15) is not on the path")));
}

TEST(Warp, RejectsNonIncreasingValues) {
  EXPECT_THROW(Warp({0.0, 1.0, 1.0, 2.0}), Error);
  EXPECT_THROW(Warp({0.0}), Error);
}

TEST(Dtw, RecoversAKnownWarpOfARealClip) {
  // A real clip M (100 frames) is resampled by a known smooth monotone warp w onto 120 frames
  // (S(u) = M(w(u)), slope between 0.54 and 1.12); aligning S (reference) to M (sample) must give
  // A close to w.
  const Motion m = slice(gmi::test::bandai("dataset-2_walk_normal_007.bvh"), 20, 120);
  const int Ts = 120;
  std::vector<double> w(Ts);
  for (int u = 0; u < Ts; ++u) {
    const double x = static_cast<double>(u) / (Ts - 1);
    w[u] =
        (m.frames - 1) * (x + 0.35 * std::sin(2 * std::numbers::pi * x) / (2 * std::numbers::pi));
  }
  const Warp truth(w);
  const Motion s = resample_along(m, truth);
  const Alignment a = align(s, m, {}, "warped", "original");
  ASSERT_EQ(a.warp.frames(), Ts);
  double err = 0, worst = 0;
  for (int u = 0; u < Ts; ++u) {
    const double e = std::abs(a.warp(u) - w[u]);
    err += e;
    worst = std::max(worst, e);
  }
  err /= Ts;
  std::printf("[ known warp ] mean |A - w| = %.3f frames, max %.3f\n", err, worst);
  EXPECT_LT(err, 0.5);
  EXPECT_LT(worst, 2.0);
  EXPECT_TRUE(check_path(a.path, Ts, m.frames, {}));
  EXPECT_LT(a.mean_distance_after, 0.2 * a.mean_distance_before);
}

}  // namespace
}  // namespace gmi::align
