// The two baselines built from the same aligned samples: trend (the linear trend alone) and
// blend-space (barycentric weights of the Delaunay simplex, nearest sample outside the hull).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "gmi/core/error.hpp"
#include "gmi/gen/family.hpp"
#include "gmi/gen/reach.hpp"
#include "gmi/runtime/blend_space.hpp"
#include "gmi/interp/delaunay.hpp"
#include "gmi/interp/builder.hpp"
#include "gmi/runtime/synthesizer.hpp"
#include "reach_family.hpp"
#include "test_paths.hpp"

namespace fs = std::filesystem;
using ::testing::HasSubstr;

namespace {

// The unit square's corners and its centre: the Delaunay triangulation is the four triangles
// around the centre (the centre lies inside the corners' circumcircle, so it is unique).
Eigen::MatrixXd square_with_centre() {
  Eigen::MatrixXd u(5, 2);
  u << 0, 0, 1, 0, 0, 1, 1, 1, 0.5, 0.5;
  return u;
}

const gmi::SampleSet& samples() { return gmi::test::reach9_family_samples(); }

std::shared_ptr<const gmi::Model> build_baseline_model(gmi::Mode mode) {
  gmi::SilentProgress quiet;
  gmi::BuildSettings bs = gmi::BuildSettings::from(samples().manifest);
  bs.mode = mode;
  bs.variogram.p.fixed = gmi::geostat::VariogramShape::stable(1.0);  // the baselines do not use it; fixed to skip the choice
  return gmi::build_model(samples(), bs, quiet);
}

}  // namespace

TEST(Delaunay, SquareWithCentreHasFourTrianglesAroundTheCentre) {
  const auto simplices = gmi::delaunay_simplices(square_with_centre());
  ASSERT_EQ(simplices.size(), 12u);
  for (std::size_t s = 0; s < 4; ++s)
    EXPECT_TRUE(simplices[3 * s] == 4 || simplices[3 * s + 1] == 4 || simplices[3 * s + 2] == 4)
        << "triangle " << s << " misses the centre";
}

TEST(BlendSpace, BarycentricInsideASimplex) {
  const Eigen::MatrixXd u = square_with_centre();
  gmi::BlendSpaceWeights bw(u, gmi::delaunay_simplices(u));
  Eigen::VectorXd w(5);
  // (0.5, 0.2) lies in the triangle (0,0), (1,0), centre: 0.4 of the centre (its height over 0.5),
  // the rest (0.3, 0) split evenly between the two bottom corners.
  EXPECT_GE(bw.weights(Eigen::Vector2d(0.5, 0.2), w), 0);
  EXPECT_NEAR(w[0], 0.3, 1e-12);
  EXPECT_NEAR(w[1], 0.3, 1e-12);
  EXPECT_NEAR(w[2], 0.0, 1e-12);
  EXPECT_NEAR(w[3], 0.0, 1e-12);
  EXPECT_NEAR(w[4], 0.4, 1e-12);
  // Weights sum to 1 and reproduce the query (barycentric) anywhere inside.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0, 1);
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector2d q(unit(rng), unit(rng));
    ASSERT_GE(bw.weights(q, w), 0) << q.transpose();
    EXPECT_NEAR(w.sum(), 1.0, 1e-12);
    EXPECT_GE(w.minCoeff(), 0.0);
    EXPECT_LT((u.transpose() * w - q).norm(), 1e-12);
    EXPECT_LE((w.array() > 0).count(), 3) << "at most the D + 1 corners of one simplex";
  }
}

TEST(BlendSpace, ExactAtSamplesAndNearestOutsideTheHull) {
  const Eigen::MatrixXd u = square_with_centre();
  gmi::BlendSpaceWeights bw(u, gmi::delaunay_simplices(u));
  Eigen::VectorXd w(5);
  for (int i = 0; i < 5; ++i) {
    bw.weights(u.row(i).transpose(), w);
    for (int k = 0; k < 5; ++k) EXPECT_EQ(w[k], k == i ? 1.0 : 0.0);
  }
  EXPECT_EQ(bw.weights(Eigen::Vector2d(2.0, 0.9), w), -1);
  EXPECT_EQ(w[3], 1.0);  // (1, 1) is nearest
  EXPECT_EQ(w.sum(), 1.0);
  EXPECT_EQ(bw.weights(Eigen::Vector2d(-0.1, 0.45), w), -1);
  EXPECT_EQ(w[0], 1.0);  // (0, 0) at distance 0.46, (0, 1) at 0.56
}

TEST(BlendSpace, OneDimensionIsSortedIntervals) {
  Eigen::MatrixXd u(4, 1);
  u << 3, 0, 1, 2;
  gmi::BlendSpaceWeights bw(u, gmi::delaunay_simplices(u));
  EXPECT_EQ(bw.simplices(), 3);
  Eigen::VectorXd w(4);
  bw.weights(Eigen::VectorXd::Constant(1, 1.25), w);
  EXPECT_NEAR(w[2], 0.75, 1e-12);
  EXPECT_NEAR(w[3], 0.25, 1e-12);
  bw.weights(Eigen::VectorXd::Constant(1, 5.0), w);
  EXPECT_EQ(w[0], 1.0);
}

TEST(BlendSpace, CollinearControlsAreAnError) {
  Eigen::MatrixXd u(4, 2);
  u << 0, 0, 1, 1, 2, 2, 3, 3;
  try {
    gmi::delaunay_simplices(u);
    FAIL() << "no error";
  } catch (const gmi::Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("cannot triangulate the 4 control vectors"));
  }
}

// The hull's half-spaces (what gmi suggest keeps its candidates near): the unit square's four
// sides; random points in 3D inside exactly where the Delaunay simplices (another qhull run)
// contain them; 1D the two ends; points spanning fewer than D dimensions are an error.
TEST(ConvexHull, HalfSpacesAgreeWithTheTriangulation) {
  const Eigen::MatrixXd sq = square_with_centre();  // corners (0,0) .. (1,1) and the centre
  const gmi::ConvexHull h = gmi::convex_hull(sq);
  ASSERT_EQ(h.offsets.size(), 4);
  EXPECT_NEAR(h.outside(Eigen::Vector2d(0.5, 0.5)), -0.5, 1e-12);
  EXPECT_NEAR(h.outside(Eigen::Vector2d(1.25, 0.5)), 0.25, 1e-12);
  EXPECT_NEAR(h.outside(Eigen::Vector2d(-0.1, 1.3)), 0.3, 1e-12);  // the larger of 0.1 and 0.3
  for (Eigen::Index f = 0; f < h.normals.rows(); ++f) EXPECT_NEAR(h.normals.row(f).norm(), 1, 1e-12);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(0, 1);
  Eigen::MatrixXd u(12, 3);
  for (Eigen::Index i = 0; i < u.size(); ++i) u.data()[i] = U(rng);
  const gmi::ConvexHull h3 = gmi::convex_hull(u);
  for (int i = 0; i < 12; ++i) EXPECT_LE(h3.outside(u.row(i).transpose()), 1e-12) << i;
  gmi::BlendSpaceWeights bw(u, gmi::delaunay_simplices(u));
  Eigen::VectorXd w(12);
  int inside = 0;
  for (int k = 0; k < 400; ++k) {
    const Eigen::Vector3d q(U(rng), U(rng), U(rng));
    const double out = h3.outside(q);
    if (std::abs(out) < 1e-9) continue;  // on a face: either answer
    const bool in_simplex = bw.weights(q, w) >= 0;
    EXPECT_EQ(in_simplex, out < 0) << q.transpose() << " outside by " << out;
    inside += in_simplex;
  }
  EXPECT_GT(inside, 10);
  EXPECT_LT(inside, 390);
  Eigen::MatrixXd line(3, 1);
  line << 2, -1, 5;
  const gmi::ConvexHull h1 = gmi::convex_hull(line);
  EXPECT_DOUBLE_EQ(h1.outside(Eigen::VectorXd::Constant(1, 0)), -1);
  EXPECT_DOUBLE_EQ(h1.outside(Eigen::VectorXd::Constant(1, 7)), 2);
  EXPECT_DOUBLE_EQ(h1.outside(Eigen::VectorXd::Constant(1, -3)), 2);
  Eigen::MatrixXd flat(4, 2);
  flat << 0, 0, 1, 1, 2, 2, 3, 3;
  EXPECT_THROW(gmi::convex_hull(flat), gmi::Error);
}

TEST(BlendSpaceMode, BlendsTheSamplesPoseVectorsWithBarycentricWeights) {
  auto model = build_baseline_model(gmi::Mode::BlendSpace);
  const auto& s = samples();
  const int D = model->dimension(), N = model->samples();
  ASSERT_FALSE(model->blend_simplices().empty());
  const Eigen::MatrixXd u = model->controls().array().rowwise() / model->scales().transpose().array();
  gmi::Synthesizer syn(model);
  Eigen::VectorXd q(model->channels());
  // The centroid of every simplex: weights 1/3 on its corners, independent of any search.
  for (std::size_t k = 0; k + D < model->blend_simplices().size(); k += D + 1) {
    Eigen::VectorXd centre = Eigen::VectorXd::Zero(D);
    for (int v = 0; v <= D; ++v) centre += u.row(model->blend_simplices()[k + v]).transpose();
    centre /= D + 1;
    syn.set_control(centre.cwiseProduct(model->scales()));
    for (int t = 0; t < model->frames(); t += 9) {
      syn.pose_vector(t, q);
      Eigen::VectorXd expected = Eigen::VectorXd::Zero(model->channels());
      for (int v = 0; v <= D; ++v)
        expected += s.values[t].row(model->blend_simplices()[k + v]).transpose() / (D + 1);
      EXPECT_LT((q - expected).cwiseAbs().maxCoeff(), 1e-9) << "simplex " << k / (D + 1);
    }
  }
  // Exact at every sample.
  for (int i = 0; i < N; ++i) {
    syn.set_control(model->controls().row(i).transpose());
    syn.pose_vector(model->frames() / 2, q);
    EXPECT_LT((q - s.values[model->frames() / 2].row(i).transpose()).cwiseAbs().maxCoeff(), 1e-12);
  }
  // The model file keeps the simplices.
  auto loaded = gmi::Model::deserialize(model->serialize(), "mem");
  EXPECT_EQ(loaded->blend_simplices(), model->blend_simplices());
  EXPECT_EQ(loaded->mode(), gmi::Mode::BlendSpace);
}

TEST(TrendMode, EqualsTheLeastSquaresPlane) {
  auto model = build_baseline_model(gmi::Mode::Trend);
  const auto& s = samples();
  const int N = model->samples(), D = model->dimension();
  Eigen::MatrixXd X(N, D + 1);
  X.col(0).setOnes();
  X.rightCols(D) = model->controls().array().rowwise() / model->scales().transpose().array();
  gmi::Synthesizer syn(model);
  Eigen::VectorXd q(model->channels());
  const Eigen::Vector2d c(70, 130);
  syn.set_control(c);
  Eigen::VectorXd x(D + 1);
  x << 1, c[0] / model->scales()[0], c[1] / model->scales()[1];
  for (int t = 0; t < model->frames(); t += 5) {
    // Normal equations solved independently of the model's QR.
    const Eigen::MatrixXd beta = (X.transpose() * X).ldlt().solve(X.transpose() * s.values[t]);
    syn.pose_vector(t, q);
    const Eigen::VectorXd expected = beta.transpose() * x;
    EXPECT_LT((q - expected).cwiseAbs().maxCoeff(), 1e-8 * (1 + expected.cwiseAbs().maxCoeff()))
        << "frame " << t;
  }
}
