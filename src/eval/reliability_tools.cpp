#include "gmi/eval/reliability_tools.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "gmi/core/error.hpp"
#include "gmi/eval/evaluate.hpp"
#include "gmi/interp/synthesizer.hpp"

namespace gmi::eval {

void SuggestSettings::validate() const {
  if (count < 1 || count > 1000) fail("suggest count", std::to_string(count) + "; need 1 to 1000");
  if (resolution < 2 || resolution > 2000)
    fail("suggest resolution", std::to_string(resolution) + "; need 2 to 2000");
  if (random_candidates < 1 || random_candidates > 1'000'000)
    fail("suggest random_candidates", std::to_string(random_candidates) + "; need 1 to 1000000");
  if (!std::isfinite(separation)) fail("suggest separation", "is not finite");
}

void ReductionSettings::validate() const {
  if (!(tau > 0 && tau <= 1))
    fail("tau", std::to_string(tau) + " is outside (0, 1]",
         "rho is between 0 and 1; the paper uses 0.85");
}

std::vector<Suggestion> suggest_captures(const Model& model, const SuggestSettings& s) {
  s.validate();
  const int D = model.dimension();
  // Candidates: the grid when small enough, else uniform random points.
  Eigen::MatrixXd cand;
  const double grid_points = std::pow(static_cast<double>(s.resolution), D);
  if (grid_points <= 250'000) {
    const Eigen::Index M = static_cast<Eigen::Index>(std::llround(grid_points));
    cand.resize(M, D);
    for (Eigen::Index k = 0; k < M; ++k) {
      Eigen::Index rest = k;
      for (int d = 0; d < D; ++d) {
        const Eigen::Index i = rest % s.resolution;
        rest /= s.resolution;
        cand(k, d) = model.lower()[d] + (model.upper()[d] - model.lower()[d]) *
                                            static_cast<double>(i) / (s.resolution - 1);
      }
    }
  } else {
    cand = uniform_controls(model, s.random_candidates, s.seed);
  }
  const std::shared_ptr<const Model> borrowed(&model, [](const Model*) {});
  Synthesizer syn(borrowed);
  Eigen::VectorXd rho(cand.rows());
  syn.reliabilities(cand, rho);

  const Eigen::MatrixXd& u = model.points();  // N x D
  const Eigen::VectorXd& scales = model.scales();
  double sep = s.separation;
  if (sep <= 0) {
    double sum = 0;
    for (Eigen::Index i = 0; i < u.rows(); ++i) {
      double nearest = INFINITY;
      for (Eigen::Index j = 0; j < u.rows(); ++j)
        if (j != i) nearest = std::min(nearest, (u.row(i) - u.row(j)).norm());
      sum += nearest;
    }
    sep = 0.5 * sum / static_cast<double>(u.rows());
  }
  // Between suggestions: also a sixth of the bounds' diagonal (normalized), so that clustered
  // samples do not let every suggestion crowd into one corner.
  double sep_between = sep;
  if (s.separation <= 0)
    sep_between =
        std::max(sep, ((model.upper() - model.lower()).cwiseQuotient(scales)).norm() / 6.0);
  std::vector<Eigen::Index> order(static_cast<std::size_t>(cand.rows()));
  std::iota(order.begin(), order.end(), Eigen::Index{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](Eigen::Index a, Eigen::Index b) { return rho[a] < rho[b]; });
  std::vector<Suggestion> out;
  std::vector<Eigen::RowVectorXd> taken;
  for (Eigen::Index k : order) {
    if (static_cast<int>(out.size()) >= s.count) break;
    const Eigen::RowVectorXd uk = cand.row(k).cwiseQuotient(scales.transpose());
    bool far = true;
    for (Eigen::Index i = 0; i < u.rows() && far; ++i) far = (u.row(i) - uk).norm() >= sep;
    for (const auto& t : taken)
      if (far) far = (t - uk).norm() >= sep_between;
    if (!far) continue;
    taken.push_back(uk);
    out.push_back({cand.row(k).transpose(), rho[k]});
  }
  return out;
}

namespace {
// rho at sample x's control vector of the model built from `rows` (which leave x out).
double rho_without(const SampleSet& samples, BuildSettings settings, const std::vector<int>& rows,
                   int x) {
  SilentProgress quiet;
  settings.subset = rows;
  auto model = build_model(samples, settings, quiet);
  Synthesizer syn(model);
  syn.set_control(samples.controls.row(x).transpose());
  return syn.reliability();
}

std::vector<int> without(const std::vector<int>& rows, int x) {
  std::vector<int> r;
  for (int i : rows)
    if (i != x) r.push_back(i);
  return r;
}
}  // namespace

ReductionResult greedy_reduction(const SampleSet& samples, BuildSettings settings,
                                 const ReductionSettings& reduction, Progress& progress) {
  reduction.validate();
  ReductionResult out;
  const int N = samples.size();
  const int D = static_cast<int>(samples.controls.cols());
  if (N < D + 2)
    fail(samples.manifest.path.string(), std::to_string(N) + " samples for " + std::to_string(D) +
                                             " control axes; need at least " +
                                             std::to_string(D + 2));
  settings.subset.clear();
  if (settings.variogram.p.is_auto()) settings.variogram.p.fixed = choose_p(samples, settings);
  out.p = *settings.variogram.p.fixed;
  std::vector<int> current(static_cast<std::size_t>(N));
  std::iota(current.begin(), current.end(), 0);
  progress.stage("greedy reduction at tau = " + std::to_string(reduction.tau), N - (D + 2));
  out.stopped_at_rho = 1;
  while (true) {
    if (static_cast<int>(current.size()) <= D + 2) {
      out.stopped_at_minimum = true;
      break;
    }
    int best = -1;
    double best_rho = -1;
    for (int x : current) {
      const double r = rho_without(samples, settings, without(current, x), x);
      if (r > best_rho) best_rho = r, best = x;
    }
    if (best_rho < reduction.tau) {
      out.stopped_at_rho = best_rho;
      break;
    }
    current = without(current, best);
    out.steps.push_back({best, samples.names[static_cast<std::size_t>(best)], best_rho,
                         static_cast<int>(current.size())});
    progress.step(static_cast<int>(out.steps.size()));
  }
  out.kept = current;
  progress.finish(std::to_string(out.kept.size()) + " of " + std::to_string(N) + " samples kept");

  if (!out.steps.empty()) {
    SilentProgress quiet;
    std::vector<int> all(static_cast<std::size_t>(N));
    std::iota(all.begin(), all.end(), 0);
    BuildSettings reduced = settings;
    reduced.subset = out.kept;
    auto reduced_model = build_model(samples, reduced, quiet);
    progress.stage("errors at the removed samples", static_cast<int>(out.steps.size()));
    for (std::size_t k = 0; k < out.steps.size(); ++k) {
      const int r = out.steps[k].removed;
      BuildSettings full = settings;
      full.subset = without(all, r);
      out.full_error.push_back(aligned_joint_error(samples, build_model(samples, full, quiet), r));
      out.reduced_error.push_back(aligned_joint_error(samples, reduced_model, r));
      progress.step(static_cast<int>(k) + 1);
    }
    const double n = static_cast<double>(out.steps.size());
    for (std::size_t k = 0; k < out.steps.size(); ++k) {
      out.mean_full_error += out.full_error[k] / n;
      out.mean_reduced_error += out.reduced_error[k] / n;
    }
    progress.finish("mean joint error " + std::to_string(out.mean_full_error) + " (full) vs " +
                    std::to_string(out.mean_reduced_error) + " (reduced)");
  }
  return out;
}

}  // namespace gmi::eval
