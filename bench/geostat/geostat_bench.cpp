// Benchmarks of the geostatistics core on random data of the interpolator's sizes: N samples in
// D = 2 control dimensions, M = 75 channels (the paper's DOF).
//   fit of one channel (N = 69, every p), factorization for N in {16, 69, 256, 1024}, one query's
//   prediction of M = 75 channels in dual and in weight form, 10,000 queries in batch (predictions
//   only, and weights with variances as gmi geostat krige computes them), leave-one-out in closed
//   form for N up to 2000.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <random>

#include "gmi/geostat/cv.hpp"
#include "gmi/geostat/fit.hpp"
#include "gmi/geostat/kriging.hpp"
#include "gmi/geostat/trend.hpp"
#include "gmi/geostat/variogram.hpp"

namespace gg = gmi::geostat;

namespace {

constexpr Eigen::Index kD = 2;
constexpr Eigen::Index kM = 75;

struct Data {
  Eigen::MatrixXd points, values, queries;
};

Data make(Eigen::Index n, Eigen::Index m, Eigen::Index q, unsigned seed = 7) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> noise(0, 0.02);
  Data d;
  d.points.resize(n, kD);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index a = 0; a < kD; ++a) d.points(i, a) = u(rng);
  d.values.resize(n, m);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index c = 0; c < m; ++c)
      d.values(i, c) = std::sin(3 * d.points(i, 0) + 0.1 * static_cast<double>(c)) *
                           std::cos(2 * d.points(i, 1)) +
                       0.5 * d.points(i, 0) + noise(rng);
  d.queries.resize(q, kD);
  for (Eigen::Index i = 0; i < q; ++i)
    for (Eigen::Index a = 0; a < kD; ++a) d.queries(i, a) = u(rng);
  return d;
}

// A well-posed model for any N here (a small nugget keeps the large systems conditioned).
const gg::VariogramModel kModel =
    gg::VariogramModel::from(gg::VariogramShape::stable(1.5), 0.001, 0.05, 0.4);

void BM_FitOneChannel(benchmark::State& state) {  // variogram fit only, N = 69, D = 2
  const Data d = make(69, 1, 0);
  const gg::TrendDesign design(d.points);
  const auto v = gg::PairBinning(d.points).compute(design.residuals(d.values).col(0));
  for (auto _ : state) {
    auto f = gg::fit_variogram(v, gg::VariogramShape::stable(1.5));
    benchmark::DoNotOptimize(f.objective);
  }
}
BENCHMARK(BM_FitOneChannel)->Unit(benchmark::kMicrosecond);

void BM_FitVariogram(benchmark::State& state) {  // fit_variogram at N = 69, p = range(0) / 10
  const double p = static_cast<double>(state.range(0)) / 10;
  const Data d = make(69, 1, 0);
  const gg::TrendDesign design(d.points);
  const auto v = gg::PairBinning(d.points).compute(design.residuals(d.values).col(0));
  const gg::VariogramShape shape = p == 0 ? gg::VariogramShape::spherical() : gg::VariogramShape::stable(p);
  for (auto _ : state) {
    auto f = gg::fit_variogram(v, shape);
    benchmark::DoNotOptimize(f.objective);
  }
  state.counters["N"] = 69;
  state.counters["p"] = p;
}
BENCHMARK(BM_FitVariogram)
    ->Arg(0)
    ->Arg(5)
    ->Arg(10)
    ->Arg(15)
    ->Arg(20)
    ->Unit(benchmark::kMicrosecond);

// Leave-one-out of one channel, all N folds, in closed form (one factorization), two-step with
// the trend refitted per fold: what each candidate of the choice of p costs.
void BM_LeaveOneOut(benchmark::State& state) {
  const Data d = make(state.range(0), 1, 0);
  for (auto _ : state) {
    auto r = gg::leave_one_out(d.points, d.values.col(0), kModel, gg::LooVariant::two_step_refit);
    benchmark::DoNotOptimize(r.sse);
  }
  state.counters["N"] = static_cast<double>(state.range(0));
}
BENCHMARK(BM_LeaveOneOut)->Arg(69)->Arg(256)->Arg(1024)->Arg(2000)->Unit(benchmark::kMillisecond);

// 10,000 queries at N = 60 by the weights: weights, Lagrange multipliers and variance of every
// query (solve_batch in blocks of 256, what gmi geostat krige --weights adds), and the
// predictions from the weights.
void BM_KrigeBatch10000(benchmark::State& state) {
  const Eigen::Index n = state.range(0), nq = 10000, block = 256;
  const Data d = make(n, 1, nq);
  const gg::KrigingSystem sys(d.points, kModel);
  Eigen::MatrixXd sol(n + 1, block);
  Eigen::VectorXd var(block), pred(nq);
  for (auto _ : state) {
    for (Eigen::Index k0 = 0; k0 < nq; k0 += block) {
      const Eigen::Index b = std::min(block, nq - k0);
      sys.solve_batch(d.queries.middleRows(k0, b), sol.leftCols(b), var.head(b));
      pred.segment(k0, b).noalias() = sol.topLeftCorner(n, b).transpose() * d.values.col(0);
    }
    benchmark::DoNotOptimize(pred.data());
  }
  state.SetItemsProcessed(state.iterations() * nq);
  state.counters["N"] = static_cast<double>(n);
}
BENCHMARK(BM_KrigeBatch10000)->Arg(60)->Arg(256)->Unit(benchmark::kMillisecond);

// 10,000 queries as gmi geostat krige computes them (KrigingBatch: dual predictions and the
// quadratic forms r^T K^-1 r, no solve per query), without and with the multipliers. Counters:
// the largest differences from the LU solve (prediction and variance relative to the sill).
void BM_KrigeBatch10000Forms(benchmark::State& state, bool with_multipliers) {
  const Eigen::Index n = state.range(0), nq = 10000;
  const Data d = make(n, 1, nq);
  const gg::KrigingSystem sys(d.points, kModel);
  const gg::KrigingBatch batch(sys, d.values.col(0));
  Eigen::VectorXd pred(nq), var(nq);
  Eigen::MatrixXd mult(with_multipliers ? 1 : 0, with_multipliers ? nq : 0);
  for (auto _ : state) {
    batch.run(d.queries, pred, var, mult);
    benchmark::DoNotOptimize(pred.data());
    benchmark::DoNotOptimize(var.data());
  }
  Eigen::MatrixXd sol(n + 1, nq);
  Eigen::VectorXd lu_var(nq);
  sys.solve_batch(d.queries, sol, lu_var);
  const Eigen::VectorXd lu_pred = sol.topRows(n).transpose() * d.values.col(0);
  const double sill = sys.sill_scale();
  state.counters["dpred"] = (pred - lu_pred).cwiseAbs().maxCoeff() / sill;
  state.counters["dvar"] = (var - lu_var).cwiseAbs().maxCoeff() / sill;
  state.SetItemsProcessed(state.iterations() * nq);
  state.counters["N"] = static_cast<double>(n);
}
BENCHMARK_CAPTURE(BM_KrigeBatch10000Forms, pred_var, false)
    ->Arg(60)
    ->Arg(256)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_KrigeBatch10000Forms, with_multipliers, true)
    ->Arg(60)
    ->Unit(benchmark::kMillisecond);


void BM_FrameOneChannel(benchmark::State& state) {  // residuals + variogram + fit, N = 69
  const Data d = make(69, 1, 0);
  const gg::TrendDesign design(d.points);
  const gg::PairBinning bins(d.points);
  Eigen::MatrixXd coef(kD + 1, 1), r(69, 1);
  gg::EmpiricalVariogram v;
  for (auto _ : state) {
    design.fit(d.values, coef, r);
    bins.compute(r.col(0), v);
    auto f = gg::fit_variogram(v, gg::VariogramShape::stable(1.5));
    benchmark::DoNotOptimize(f.objective);
  }
}
BENCHMARK(BM_FrameOneChannel)->Unit(benchmark::kMicrosecond);

void BM_Factorize(benchmark::State& state) {  // build K and its LU (+ rcond)
  const Data d = make(state.range(0), 1, 0);
  for (auto _ : state) {
    gg::KrigingSystem sys(d.points, kModel);
    benchmark::DoNotOptimize(sys.rcond());
  }
}
BENCHMARK(BM_Factorize)->Arg(16)->Arg(69)->Arg(256)->Arg(1024)->Unit(benchmark::kMicrosecond);

void BM_DualCoefficients(benchmark::State& state) {  // alpha for M = 75 channels, per frame
  const Data d = make(state.range(0), kM, 0);
  const gg::KrigingSystem sys(d.points, kModel);
  Eigen::MatrixXd alpha(sys.size() + 1, kM);
  for (auto _ : state) {
    sys.dual(d.values, alpha);
    benchmark::DoNotOptimize(alpha.data());
  }
}
BENCHMARK(BM_DualCoefficients)
    ->Arg(16)
    ->Arg(69)
    ->Arg(256)
    ->Arg(1024)
    ->Unit(benchmark::kMicrosecond);

void BM_PredictDual(benchmark::State& state) {  // one query, M = 75 channels, trend included
  const Data d = make(state.range(0), kM, 256);
  const gg::TrendDesign design(d.points);
  Eigen::MatrixXd coef(kD + 1, kM), r(d.points.rows(), kM);
  design.fit(d.values, coef, r);
  const gg::KrigingSystem sys(d.points, kModel);
  const Eigen::MatrixXd alpha = sys.dual(r);
  Eigen::VectorXd g(sys.size()), out(kM), q(kD);
  Eigen::Index k = 0;
  for (auto _ : state) {
    q = d.queries.row(k++ & 255).transpose();
    sys.gamma_star(q, g);
    sys.predict_dual(q, g, alpha, coef, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_PredictDual)->Arg(16)->Arg(69)->Arg(256)->Arg(1024)->Unit(benchmark::kMicrosecond);

void BM_PredictWeights(benchmark::State& state) {  // one query, M = 75: solve for b, then b^T R
  const Data d = make(state.range(0), kM, 256);
  const gg::TrendDesign design(d.points);
  Eigen::MatrixXd coef(kD + 1, kM), r(d.points.rows(), kM);
  design.fit(d.values, coef, r);
  const gg::KrigingSystem sys(d.points, kModel);
  gg::KrigingWorkspace ws(sys);
  Eigen::VectorXd g(sys.size()), out(kM), q(kD);
  Eigen::Index k = 0;
  for (auto _ : state) {
    q = d.queries.row(k++ & 255).transpose();
    sys.gamma_star(q, g);
    sys.solve(q, g, ws);
    sys.predict_weights(q, ws, r, coef, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_PredictWeights)->Arg(16)->Arg(69)->Arg(256)->Arg(1024)->Unit(benchmark::kMicrosecond);

void BM_VarianceAndReliability(benchmark::State& state) {  // one query: b, sigma^2, rho
  const Data d = make(state.range(0), 1, 256);
  const gg::KrigingSystem sys(d.points, kModel);
  gg::KrigingWorkspace ws(sys);
  Eigen::VectorXd g(sys.size()), q(kD);
  Eigen::Index k = 0;
  for (auto _ : state) {
    q = d.queries.row(k++ & 255).transpose();
    sys.gamma_star(q, g);
    sys.solve(q, g, ws);
    const double rho = gg::reliability(sys.variance(q, ws), sys.model());
    benchmark::DoNotOptimize(rho);
  }
}
BENCHMARK(BM_VarianceAndReliability)
    ->Arg(16)
    ->Arg(69)
    ->Arg(256)
    ->Arg(1024)
    ->Unit(benchmark::kMicrosecond);

void BM_Batch10000(benchmark::State& state) {  // 10,000 queries, M = 75, dual form
  const Data d = make(state.range(0), kM, 10000);
  const gg::TrendDesign design(d.points);
  Eigen::MatrixXd coef(kD + 1, kM), r(d.points.rows(), kM);
  design.fit(d.values, coef, r);
  const gg::KrigingSystem sys(d.points, kModel);
  const Eigen::MatrixXd alpha = sys.dual(r);
  Eigen::MatrixXd out(10000, kM);
  for (auto _ : state) {
    sys.predict_batch(d.queries, alpha, coef, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations() * 10000);
}
BENCHMARK(BM_Batch10000)->Arg(69)->Arg(256)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
