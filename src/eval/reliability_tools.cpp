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
  if (after_candidates < 2 || after_candidates > 1000)
    fail("suggest after_candidates", std::to_string(after_candidates) + "; need 2 to 1000");
  if (after_points < 2 || after_points > 1000)
    fail("suggest after_points", std::to_string(after_points) + "; need 2 to 1000");
}

void ReductionSettings::validate() const {
  if (!(tau > 0 && tau <= 1))
    fail("tau", std::to_string(tau) + " is outside (0, 1]",
         "rho is between 0 and 1; the paper uses 0.85");
}

namespace {

// A regular grid of `per_axis` points per axis over the bounds (both ends included) when that
// makes at most `cap` points, else `random` uniform points (seeded).
Eigen::MatrixXd suggest_grid(const Model& model, int per_axis, double cap, int random,
                             std::uint64_t seed) {
  const int D = model.dimension();
  const double points = std::pow(static_cast<double>(per_axis), D);
  if (points > cap) return uniform_controls(model, random, seed);
  const Eigen::Index M = static_cast<Eigen::Index>(std::llround(points));
  Eigen::MatrixXd cand(M, D);
  for (Eigen::Index k = 0; k < M; ++k) {
    Eigen::Index rest = k;
    for (int d = 0; d < D; ++d) {
      const Eigen::Index i = rest % per_axis;
      rest /= per_axis;
      cand(k, d) = model.lower()[d] +
                   (model.upper()[d] - model.lower()[d]) * static_cast<double>(i) / (per_axis - 1);
    }
  }
  return cand;
}

}  // namespace

std::vector<Suggestion> suggest_captures(const Model& model, const SuggestSettings& s) {
  s.validate();
  const bool after = s.criterion != SuggestCriterion::Lowest;
  const Eigen::MatrixXd cand =
      after ? suggest_grid(model, s.after_candidates, 1024, 1024, s.seed)
            : suggest_grid(model, s.resolution, 250'000, s.random_candidates, s.seed);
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
  auto far_from_samples = [&](Eigen::Index k) {
    const Eigen::RowVectorXd uk = cand.row(k).cwiseQuotient(scales.transpose());
    for (Eigen::Index i = 0; i < u.rows(); ++i)
      if ((u.row(i) - uk).norm() < sep) return false;
    return true;
  };

  // Scores (higher = better) of the candidates far enough from the samples.
  std::vector<Eigen::Index> order;
  for (Eigen::Index k = 0; k < cand.rows(); ++k)
    if (far_from_samples(k)) order.push_back(k);
  Eigen::VectorXd min_after = Eigen::VectorXd::Constant(cand.rows(), NAN);
  Eigen::VectorXd mean_after = min_after;
  if (after && !order.empty()) {
    const Eigen::MatrixXd points = suggest_grid(model, s.after_points, 1024, 1024, s.seed + 1);
    Eigen::MatrixXd extras(static_cast<Eigen::Index>(order.size()), model.dimension());
    for (std::size_t e = 0; e < order.size(); ++e) extras.row(static_cast<Eigen::Index>(e)) = cand.row(order[e]);
    Eigen::MatrixXd r(points.rows(), extras.rows());
    syn.reliabilities_after(points, extras, r);
    for (std::size_t e = 0; e < order.size(); ++e) {
      min_after[order[e]] = r.col(static_cast<Eigen::Index>(e)).minCoeff();
      mean_after[order[e]] = r.col(static_cast<Eigen::Index>(e)).mean();
    }
  }
  // MinAfter: the lowest rho after in bands of 1e-3 (a comparator with a tolerance would not be
  // transitive), the mean after within a band.
  auto band = [&](Eigen::Index k) { return std::floor(min_after[k] / 1e-3); };
  std::stable_sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) {
    switch (s.criterion) {
      case SuggestCriterion::Lowest:
        return rho[a] < rho[b];
      case SuggestCriterion::MeanAfter:
        return mean_after[a] > mean_after[b];
      case SuggestCriterion::MinAfter:
        if (band(a) != band(b)) return band(a) > band(b);
        return mean_after[a] > mean_after[b];
    }
    return false;
  });
  std::vector<Suggestion> out;
  std::vector<Eigen::RowVectorXd> taken;
  for (Eigen::Index k : order) {
    if (static_cast<int>(out.size()) >= s.count) break;
    const Eigen::RowVectorXd uk = cand.row(k).cwiseQuotient(scales.transpose());
    bool far = true;
    for (const auto& t : taken)
      if (far) far = (t - uk).norm() >= sep_between;
    if (!far) continue;
    taken.push_back(uk);
    out.push_back({cand.row(k).transpose(), rho[k], min_after[k], mean_after[k]});
  }
  return out;
}

ErrorGrid control_error_grid(std::shared_ptr<const Model> model, const interp::GridSpec& spec,
                             Progress& progress) {
  if (model->extractor().kind == ExtractorKind::Explicit)
    fail("model '" + model->name() + "'",
         "its extractor is explicit: the control error of a synthesized motion cannot be measured",
         "give the family an extractor (docs/manifest-reference.toml)");
  if (spec.nx < 2 || spec.ny < 2) fail("error grid", "needs at least 2 x 2 cells");
  ErrorGrid g;
  g.xs.resize(spec.nx);
  g.ys.resize(spec.ny);
  for (int i = 0; i < spec.nx; ++i)
    g.xs[i] = spec.x_min + (i + 0.5) * (spec.x_max - spec.x_min) / spec.nx;
  for (int j = 0; j < spec.ny; ++j)
    g.ys[j] = spec.y_min + (j + 0.5) * (spec.y_max - spec.y_min) / spec.ny;
  Eigen::VectorXd fixed = spec.fixed;
  if (fixed.size() == 0) fixed = 0.5 * (model->lower() + model->upper());
  Eigen::MatrixXd c = fixed.transpose().replicate(spec.nx * spec.ny, 1);
  for (int j = 0; j < spec.ny; ++j)
    for (int i = 0; i < spec.nx; ++i) {
      c(j * spec.nx + i, spec.axis_x) = g.xs[i];
      c(j * spec.nx + i, spec.axis_y) = g.ys[j];
    }
  const Eigen::VectorXd rho = Eigen::VectorXd::Zero(c.rows());  // regions unused
  const auto acc = control_accuracy(model, c, rho, {0.0}, progress);
  g.error.resize(spec.ny, spec.nx);
  for (int j = 0; j < spec.ny; ++j)
    for (int i = 0; i < spec.nx; ++i) g.error(j, i) = acc.errors[j * spec.nx + i];
  return g;
}

std::vector<double> error_levels(const Eigen::MatrixXd& error) {
  std::vector<double> v(error.data(), error.data() + error.size());
  std::vector<double> out;
  if (v.empty()) return out;
  std::sort(v.begin(), v.end());
  for (double q : {0.5, 0.75, 0.9}) {
    const double x = v[static_cast<std::size_t>(std::lround(q * static_cast<double>(v.size() - 1)))];
    if (!(x > 0)) continue;
    // Two significant digits; dividing by a power of ten >= 1 keeps 0.012 the nearest double.
    const double e = std::floor(std::log10(x)) - 1;
    const double r = e < 0 ? std::round(x * std::pow(10.0, -e)) / std::pow(10.0, -e)
                           : std::round(x / std::pow(10.0, e)) * std::pow(10.0, e);
    if (out.empty() || r > out.back()) out.push_back(r);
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
