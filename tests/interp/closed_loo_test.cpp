// The closed-form leave-one-out behind the choice of p (builder.hpp loo_pose_vectors,
// BuildSettings::loo_method; docs/method.md "Choosing p"): with the kernels held fixed its
// pose vectors are the fold-by-fold models' own, and on a small reaching family it chooses the p
// the fold-by-fold criterion chooses.

#include <gtest/gtest.h>

#include <cmath>

#include "gmi/align/root.hpp"
#include "gmi/gen/family.hpp"
#include "gmi/interp/builder.hpp"
#include "gmi/interp/pose_kernel.hpp"
#include "gmi/runtime/synthesizer.hpp"
#include "reach_family.hpp"
#include "test_paths.hpp"

namespace fs = std::filesystem;

namespace {

const gmi::SampleSet& cloo_samples() {
  static gmi::SampleSet s = [] {
    gmi::gen::ReachSettings rs;
    rs.samples = 10;
    rs.seed = 3;
    return gmi::test::reach_family_samples("closed_loo_family", rs);
  }();
  return s;
}

gmi::BuildSettings cloo_settings(double p) {
  gmi::BuildSettings bs = gmi::BuildSettings::from(cloo_samples().manifest);
  bs.variogram.p.fixed = gmi::geostat::VariogramShape::stable(p);
  return bs;
}

// The kernels of the model on all samples (the reliability kernel is the pose kernel).
std::vector<gmi::PoseKernel> cloo_kernels(const gmi::Model& m) {
  std::vector<gmi::PoseKernel> k(static_cast<std::size_t>(m.frames()));
  for (int t = 0; t < m.frames(); ++t)
    k[static_cast<std::size_t>(t)] = {m.frame(t).reliability_variogram, m.frame(t).reliability_sill};
  return k;
}

}  // namespace

TEST(ClosedLoo, PoseVectorsEqualTheFoldModelsWithTheKernelsHeldFixed) {
  const gmi::SampleSet& s = cloo_samples();
  const int N = s.size(), T = s.frames(), C = s.channels();
  gmi::SilentProgress quiet;
  for (gmi::PoseTrend trend : {gmi::PoseTrend::TwoStep, gmi::PoseTrend::Constant}) {
    SCOPED_TRACE(static_cast<int>(trend));
    gmi::BuildSettings bs = cloo_settings(1.5);
    bs.pose_trend = trend;
    bs.pose_kernels = cloo_kernels(*gmi::build_model(s, bs, quiet));
    const std::vector<Eigen::MatrixXd> loo =
        gmi::loo_pose_vectors(s, bs, gmi::geostat::VariogramShape::stable(1.5));
    ASSERT_EQ(static_cast<int>(loo.size()), T);
    double worst = 0, moved = 0;
    Eigen::VectorXd q(C);
    for (int i = 0; i < N; ++i) {
      gmi::BuildSettings fold = bs;
      for (int k = 0; k < N; ++k)
        if (k != i) fold.subset.push_back(k);
      gmi::Synthesizer syn(gmi::build_model(s, fold, quiet));
      syn.set_control(s.controls.row(i).transpose());
      for (int t = 0; t < T; ++t) {
        syn.pose_vector(t, q);
        const Eigen::RowVectorXd cf = loo[static_cast<std::size_t>(t)].row(i);
        for (int c = 0; c < C; ++c)
          worst = std::max(worst, std::abs(cf[c] - q[c]) / std::max(1.0, std::abs(q[c])));
        moved = std::max(moved, (cf - s.values[t].row(i)).cwiseAbs().maxCoeff());
      }
    }
    EXPECT_LT(worst, 1e-9);
    EXPECT_GT(moved, 1e-2);  // the left-out sample's own pose is not what is predicted
  }
}

TEST(ClosedLoo, ChoosesTheSamePAsFoldByFold) {
  const gmi::SampleSet& s = cloo_samples();
  gmi::SilentProgress quiet;
  gmi::BuildSettings bs = gmi::BuildSettings::from(s.manifest);  // p auto, the constraint's LOO
  gmi::BuildReport closed, folds;
  bs.loo_method = gmi::LooMethod::ClosedForm;  // N = 10: Auto would go fold by fold
  gmi::build_model(s, bs, quiet, &closed);
  bs.loo_method = gmi::LooMethod::FoldByFold;
  gmi::build_model(s, bs, quiet, &folds);
  EXPECT_EQ(closed.p_criterion, "constraint");
  EXPECT_EQ(folds.p_criterion, "constraint");
  EXPECT_EQ(closed.shape, folds.shape) << closed.shape.name() << " vs " << folds.shape.name();
  ASSERT_EQ(closed.p_scores.size(), folds.p_scores.size());
  for (std::size_t k = 0; k < closed.p_scores.size(); ++k) {
    SCOPED_TRACE(closed.p_scores[k].first.name());
    // The kernels are not refitted per fold, so the scores differ a little, not in kind.
    EXPECT_NEAR(closed.p_scores[k].second, folds.p_scores[k].second,
                0.1 * folds.p_scores[k].second);
    EXPECT_GT(folds.p_scores[k].second, 1.0);  // cm: a real leave-one-out error
  }
}

TEST(ClosedLoo, TheFeatureErrorInClosedFormEqualsItFoldByFold) {
  const gmi::SampleSet& s = cloo_samples();
  const int N = s.size(), T = s.frames();
  const std::vector<int> body = gmi::align::body_joints(*s.skeleton, s.body_root);
  std::vector<Eigen::MatrixXd> f(T, Eigen::MatrixXd(N, 3 * body.size()));
  for (int i = 0; i < N; ++i)
    for (int t = 0; t < T; ++t) {
      const Eigen::MatrixX3d p = gmi::joint_positions(s.aligned[i], t);
      for (std::size_t b = 0; b < body.size(); ++b)
        f[t].block<1, 3>(i, 3 * static_cast<Eigen::Index>(b)) = p.row(body[b]);
    }
  const Eigen::MatrixXd u = s.controls.array().rowwise() / s.scales.transpose().array();
  for (double p : {1.0, 1.5}) {
    const auto k = gmi::fit_pose_kernels(u, f, gmi::geostat::VariogramShape::stable(p), {});
    const double closed = gmi::loo_feature_error(u, f, k);
    const double folds = gmi::loo_feature_error(u, f, k, {}, true);
    EXPECT_NEAR(closed, folds, 1e-9 * folds) << "p " << p;
    EXPECT_GT(folds, 0.1);  // cm
  }
}

TEST(ClosedLoo, SynthesizingAControlsOwnPoseVectorsGivesItsMotion) {
  const gmi::SampleSet& s = cloo_samples();
  gmi::SilentProgress quiet;
  gmi::Synthesizer syn(gmi::build_model(s, cloo_settings(1.5), quiet));
  const Eigen::Vector2d c = 0.5 * (syn.model().lower() + syn.model().upper()) +
                            Eigen::Vector2d(7.0, -3.0);
  syn.set_control(c);
  Eigen::MatrixXd poses(syn.model().channels(), syn.model().frames());
  for (int t = 0; t < syn.model().frames(); ++t) syn.pose_vector(t, poses.col(t));
  const gmi::Motion a = syn.synthesize(c);
  // Another control first: synthesize_poses must not depend on it, and must restore it.
  syn.set_control(syn.model().lower());
  const int frames = syn.output_frames();
  const gmi::Motion b = syn.synthesize_poses(poses);
  EXPECT_EQ(syn.output_frames(), frames);
  ASSERT_EQ(a.frames, b.frames);
  EXPECT_LT((gmi::joint_positions(a) - gmi::joint_positions(b)).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_THROW(syn.synthesize_poses(poses.leftCols(3)), gmi::Error);
}

// The whole criterion: with the kernels held fixed, the closed-form constraint scores equal the
// fold-by-fold ones (the trend choice's table: two-step and constant at p = 1.5), both for an end
// effector at the last frame (its aligned pose) and at the frame before it (the whole motion
// made from the pose vectors by synthesize_poses).
TEST(ClosedLoo, ConstraintScoresEqualFoldByFoldWithTheKernelsHeldFixed) {
  gmi::SilentProgress quiet;
  for (int frame : {-1, -2}) {
    SCOPED_TRACE(frame);
    gmi::SampleSet s = cloo_samples();
    s.manifest.extractor.frame = frame;
    gmi::BuildSettings bs = cloo_settings(1.5);
    bs.pose_kernels = cloo_kernels(*gmi::build_model(s, bs, quiet));
    bs.choose_pose_trend = true;
    gmi::BuildReport closed, folds;
    bs.loo_method = gmi::LooMethod::ClosedForm;
    gmi::build_model(s, bs, quiet, &closed);
    bs.loo_method = gmi::LooMethod::FoldByFold;
    gmi::build_model(s, bs, quiet, &folds);
    ASSERT_EQ(closed.trend_scores.size(), 2u);
    ASSERT_EQ(folds.trend_scores.size(), 2u);
    for (std::size_t k = 0; k < 2; ++k) {
      const double a = std::get<2>(closed.trend_scores[k]), b = std::get<2>(folds.trend_scores[k]);
      EXPECT_NEAR(a, b, 1e-9 * b) << "trend " << k;
      EXPECT_GT(b, 1.0);  // cm
    }
  }
}
