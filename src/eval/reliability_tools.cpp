#include "gmi/eval/reliability_tools.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>

#include "gmi/core/error.hpp"
#include "gmi/eval/evaluate.hpp"
#include "gmi/geostat/factored_kriging.hpp"
#include "gmi/geostat/kriging.hpp"
#include "gmi/runtime/blend_space.hpp"
#include "gmi/interp/delaunay.hpp"
#include "gmi/runtime/expected_error.hpp"
#include "gmi/runtime/synthesizer.hpp"

namespace gmi::eval {

void SuggestSettings::validate() const {
  if (count < 1 || count > 1000) fail("suggest count", std::to_string(count) + "; need 1 to 1000");
  if (resolution < 2 || resolution > 2000)
    fail("suggest resolution", std::to_string(resolution) + "; need 2 to 2000");
  if (random_candidates < 1 || random_candidates > 1'000'000)
    fail("suggest random_candidates", std::to_string(random_candidates) + "; need 1 to 1000000");
  if (!(separation >= 0) || !std::isfinite(separation))
    fail("suggest separation", shortest(separation) + " is invalid",
         "use a distance >= 0 in normalized control units (0: half the samples' mean "
         "nearest-neighbour distance)");
  if (after_candidates < 2 || after_candidates > 1000)
    fail("suggest after_candidates", std::to_string(after_candidates) + "; need 2 to 1000");
  if (after_points < 2 || after_points > 1000)
    fail("suggest after_points", std::to_string(after_points) + "; need 2 to 1000");
}

void ReductionSettings::validate() const {
  if (!(tau > 0 && tau <= 1))
    fail("tau", shortest(tau) + " is outside (0, 1]",
         "rho is between 0 and 1; the paper uses 0.85");
  if (!(max_error >= 0) || !std::isfinite(max_error))
    fail("max error", shortest(max_error) + " is invalid",
         "use an expected pose error in the clips' units, > 0 (0: reduce by tau)");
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

const char* criterion_name(SuggestCriterion c) {
  switch (c) {
    case SuggestCriterion::ExpectedError: return "expected-error";
    case SuggestCriterion::ControlError: return "control-error";
    case SuggestCriterion::IntegratedVariance: return "integrated-variance";
    case SuggestCriterion::MinAfter: return "min-after";
    case SuggestCriterion::MeanAfter: return "mean-after";
    case SuggestCriterion::Maximin: return "maximin";
    case SuggestCriterion::Lowest: return "lowest";
    case SuggestCriterion::ErrorAfter: return "error-after";
  }
  return "?";
}

SuggestCriterion parse_criterion(const std::string& name) {
  for (auto c : {SuggestCriterion::ControlError, SuggestCriterion::ExpectedError,
                 SuggestCriterion::IntegratedVariance,
                 SuggestCriterion::MinAfter, SuggestCriterion::MeanAfter, SuggestCriterion::Maximin,
                 SuggestCriterion::Lowest, SuggestCriterion::ErrorAfter})
    if (name == criterion_name(c)) return c;
  fail("suggest criterion '" + name + "'", "is not one of the criteria",
       "control-error, expected-error, integrated-variance, min-after, mean-after, maximin, "
       "lowest or error-after");
}

Eigen::VectorXd loo_error_factors(const Model& model) {
  const int N = model.samples();
  const Eigen::MatrixXd& u = model.points();
  Eigen::VectorXd z = Eigen::VectorXd::Zero(N);
  Eigen::MatrixXd dist(N, N);
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) dist(i, j) = (u.row(i) - u.row(j)).norm();
  Eigen::MatrixXd own(N + 1, N + 1);
  int frames = 0;
  for (int t = 0; t < model.frames(); ++t) {
    const FrameModel& fm = model.frame(t);
    bool any = false;
    for (const KernelGroup& g : fm.groups) {
      if (g.kind != KernelGroup::Kind::Kriging || g.trend_exact || !(g.sill > 0)) continue;
      const Eigen::MatrixXd* inv = &fm.k_inverse;
      if (!(g.variogram == fm.reliability_variogram)) {
        // The group's own bordered system [gamma(|u_i - u_j|) 1; 1^T 0], as alpha solves it.
        own = geostat::bordered_inverse(g.variogram, dist);
        inv = &own;
      }
      for (int i = 0; i < N; ++i) {
        const double d = std::abs((*inv)(i, i));
        if (!(d > 0)) continue;
        // residual alpha_i / d squared over the variance sill / d.
        z[i] += g.alpha.row(i).squaredNorm() / (d * g.sill);
      }
      any = true;
    }
    if (any) ++frames;
  }
  if (frames > 0) z /= frames;
  return z;
}

Eigen::VectorXd error_factor(Synthesizer& syn, const Eigen::VectorXd& z,
                             const Eigen::Ref<const Eigen::MatrixXd>& controls) {
  const Model& m = syn.model();
  Eigen::VectorXd f(controls.rows()), b(m.samples()), beta(m.samples());
  for (Eigen::Index q = 0; q < controls.rows(); ++q) {
    syn.set_control(controls.row(q).transpose());
    beta.setZero();
    for (int t = 0; t < m.frames(); ++t) {
      syn.weights(t, b);
      beta += b.cwiseAbs2();
    }
    const double total = beta.sum();
    f[q] = total > 0 ? beta.dot(z) / total : 0.0;
  }
  return f;
}

SuggestResult suggest(const Model& model, const SuggestSettings& s) {
  s.validate();
  SuggestResult result;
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
  Eigen::VectorXd distance(cand.rows());
  for (Eigen::Index k = 0; k < cand.rows(); ++k) {
    const Eigen::RowVectorXd uk = cand.row(k).cwiseQuotient(scales.transpose());
    distance[k] = INFINITY;
    for (Eigen::Index i = 0; i < u.rows(); ++i)
      distance[k] = std::min(distance[k], (u.row(i) - uk).norm());
  }

  // The samples' convex hull (normalized units), every face pushed out by the separation: a
  // candidate farther outside is a control no capture of the family came near (a corner of the
  // bounds box, say). Samples spanning fewer than D dimensions have no hull: the bounds alone.
  std::optional<ConvexHull> hull;
  try {
    hull.emplace(convex_hull(u));
  } catch (const Error&) {
    result.hull = false;
  }
  // Scores of the candidates near the hull and far enough from the samples.
  std::vector<Eigen::Index> order;
  for (Eigen::Index k = 0; k < cand.rows(); ++k) {
    if (hull && hull->outside(cand.row(k).cwiseQuotient(scales.transpose()).transpose()) > sep) {
      ++result.outside_hull;
      continue;
    }
    if (distance[k] >= sep) order.push_back(k);
  }
  result.candidates = static_cast<int>(order.size());
  Eigen::VectorXd min_after = Eigen::VectorXd::Constant(cand.rows(), NAN);
  Eigen::VectorXd mean_after = min_after, nu_after = min_after, error_after = min_after;
  Eigen::VectorXd loo_after = min_after, expected_after = min_after;
  const bool measured = model.extractor().kind != ExtractorKind::Explicit;
  // ControlError without a measurable control error: ExpectedError.
  const SuggestCriterion criterion = s.criterion == SuggestCriterion::ControlError && !measured
                                         ? SuggestCriterion::ExpectedError
                                         : s.criterion;
  if (after && !order.empty()) {
    const Eigen::MatrixXd points = suggest_grid(model, s.after_points, 1024, 1024, s.seed + 1);
    Eigen::MatrixXd extras(static_cast<Eigen::Index>(order.size()), model.dimension());
    for (std::size_t e = 0; e < order.size(); ++e) extras.row(static_cast<Eigen::Index>(e)) = cand.row(order[e]);
    Eigen::MatrixXd nu(points.rows(), extras.rows());
    syn.nus_after(points, extras, nu);
    // ExpectedError's weights: normalized to mean 1, so that loo_after is a weighted mean of nu
    // (a model whose leave-one-out is exact everywhere weights every point alike).
    Eigen::VectorXd f = error_factor(syn, loo_error_factors(model), points);
    if (f.mean() > 0) f /= f.mean();
    else f.setOnes();
    // ControlError's: the measured control error now over nu now (the error per unit of
    // variance, assumed to stay where it is while the variance drops); 0 on a sample.
    Eigen::VectorXd g;
    if (measured) {
      SilentProgress quiet;
      const auto acc =
          control_accuracy(borrowed, points, Eigen::VectorXd::Zero(points.rows()), {0.0}, quiet);
      Eigen::MatrixXd now(points.rows(), 1);
      syn.nus_after(points, model.controls().row(0), now);  // a sample added: nu as it is
      g.resize(points.rows());
      for (Eigen::Index q = 0; q < points.rows(); ++q)
        g[q] = now(q, 0) > 1e-12 ? acc.errors[q] * acc.errors[q] / now(q, 0) : 0.0;
    }
    // ErrorAfter's: the expected error now over nu now (0 on a sample), as g above.
    Eigen::VectorXd h;
    if (criterion == SuggestCriterion::ErrorAfter) {
      const ErrorModel& em = model.error_model();
      Eigen::MatrixXd now(points.rows(), 1);
      syn.nus_after(points, model.controls().row(0), now);
      h = Eigen::VectorXd::Zero(points.rows());
      for (Eigen::Index q = 0; q < points.rows(); ++q) {
        const ExpectedError x = em.at(syn, points.row(q).transpose());
        const double v = em.has_control() ? x.control.expected : x.pose.expected;
        h[q] = now(q, 0) > 1e-12 && std::isfinite(v) ? v / now(q, 0) : 0.0;
      }
    }
    const double n = static_cast<double>(points.rows());
    for (std::size_t e = 0; e < order.size(); ++e) {
      const auto col = nu.col(static_cast<Eigen::Index>(e));
      double lo = INFINITY, sum = 0;
      for (Eigen::Index q = 0; q < col.size(); ++q) {
        const double r = geostat::reliability(col[q]);
        lo = std::min(lo, r);
        sum += r;
      }
      const Eigen::Index k = order[e];
      min_after[k] = lo;
      mean_after[k] = sum / n;
      nu_after[k] = col.mean();
      loo_after[k] = col.dot(f) / n;
      if (measured) error_after[k] = std::sqrt(col.dot(g) / n);
      if (h.size() > 0) expected_after[k] = col.dot(h) / n;
    }
  }
  // MinAfter: the lowest rho after in bands of 1e-3 (a comparator with a tolerance would not be
  // transitive), the mean after within a band.
  auto band = [&](Eigen::Index k) { return std::floor(min_after[k] / 1e-3); };
  // The criterion's score, lower is better (MinAfter: the mean after within the best band).
  auto score = [&](Eigen::Index k) {
    switch (criterion) {
      case SuggestCriterion::Lowest: return rho[k];
      case SuggestCriterion::MeanAfter: return -mean_after[k];
      case SuggestCriterion::IntegratedVariance: return nu_after[k];
      case SuggestCriterion::ExpectedError: return loo_after[k];
      case SuggestCriterion::ControlError: return error_after[k];
      case SuggestCriterion::Maximin: return -distance[k];
      case SuggestCriterion::MinAfter: return -mean_after[k];
      case SuggestCriterion::ErrorAfter: return expected_after[k];
    }
    return 0.0;
  };
  // Ties with the best: candidates whose score is the best's within 1e-9 of the largest score's
  // magnitude (MinAfter: in the best band too). The ranking cannot tell them apart, so they come
  // first, farthest from the samples first, and the result says how many there are.
  std::vector<char> tied(static_cast<std::size_t>(cand.rows()), 0);
  if (!order.empty()) {
    double best = INFINITY, big = 0, best_band = -INFINITY;
    for (Eigen::Index k : order) best_band = std::max(best_band, band(k));
    if (criterion == SuggestCriterion::MinAfter) {
      result.min_after_flat = true;
      for (Eigen::Index k : order) result.min_after_flat = result.min_after_flat && band(k) == best_band;
    }
    for (Eigen::Index k : order) {
      big = std::max(big, std::abs(score(k)));
      if (criterion != SuggestCriterion::MinAfter || band(k) == best_band)
        best = std::min(best, score(k));
    }
    const double tol = 1e-9 * big;
    for (Eigen::Index k : order)
      if ((criterion != SuggestCriterion::MinAfter || band(k) == best_band) &&
          score(k) <= best + tol) {
        tied[static_cast<std::size_t>(k)] = 1;
        ++result.tied;
      }
  }
  std::stable_sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) {
    const char ta = tied[static_cast<std::size_t>(a)], tb = tied[static_cast<std::size_t>(b)];
    if (ta != tb) return ta > tb;
    if (ta) return distance[a] > distance[b];
    switch (criterion) {
      case SuggestCriterion::Lowest:
        return rho[a] < rho[b];
      case SuggestCriterion::MeanAfter:
        return mean_after[a] > mean_after[b];
      case SuggestCriterion::IntegratedVariance:
        return nu_after[a] < nu_after[b];
      case SuggestCriterion::ExpectedError:
        return loo_after[a] < loo_after[b];
      case SuggestCriterion::ControlError:
        return error_after[a] < error_after[b];
      case SuggestCriterion::Maximin:
        return distance[a] > distance[b];
      case SuggestCriterion::MinAfter:
        if (band(a) != band(b)) return band(a) > band(b);
        return mean_after[a] > mean_after[b];
      case SuggestCriterion::ErrorAfter:
        return expected_after[a] < expected_after[b];
    }
    return false;
  });
  std::vector<Suggestion>& out = result.suggestions;
  std::vector<Eigen::RowVectorXd> taken;
  for (Eigen::Index k : order) {
    if (static_cast<int>(out.size()) >= s.count) break;
    const Eigen::RowVectorXd uk = cand.row(k).cwiseQuotient(scales.transpose());
    bool far = true;
    for (const auto& t : taken)
      if (far) far = (t - uk).norm() >= sep_between;
    if (!far) continue;
    taken.push_back(uk);
    out.push_back({cand.row(k).transpose(), rho[k], min_after[k], mean_after[k], nu_after[k],
                   error_after[k], loo_after[k], distance[k], expected_after[k]});
  }
  return result;
}

std::vector<Suggestion> suggest_captures(const Model& model, const SuggestSettings& settings) {
  return suggest(model, settings).suggestions;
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
                   int x, double* expected_error = nullptr) {
  SilentProgress quiet;
  settings.subset = rows;
  auto model = build_model(samples, settings, quiet);
  Synthesizer syn(model);
  syn.set_control(samples.controls.row(x).transpose());
  const double rho = syn.reliability();
  if (expected_error) *expected_error = model->error_model().estimate(syn).pose.expected;
  return rho;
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
  progress.stage(reduction.max_error > 0
                     ? "greedy reduction at expected error " + shortest(reduction.max_error)
                     : "greedy reduction at tau = " + shortest(reduction.tau),
                 N - (D + 2));
  out.stopped_at_rho = 1;
  while (true) {
    if (static_cast<int>(current.size()) <= D + 2) {
      out.stopped_at_minimum = true;
      break;
    }
    int best = -1;
    double best_rho = -1, best_error = std::numeric_limits<double>::infinity();
    const bool by_error = reduction.max_error > 0;
    for (int x : current) {
      double e = 0;
      const double r = rho_without(samples, settings, without(current, x), x, by_error ? &e : nullptr);
      // By error: the lowest expected error (a model without kriging has none: never removed).
      if (by_error ? std::isfinite(e) && e < best_error : r > best_rho)
        best_rho = r, best_error = e, best = x;
    }
    if (by_error ? !(best_error <= reduction.max_error) : best_rho < reduction.tau) {
      out.stopped_at_rho = best_rho;
      out.stopped_at_error = best_error;
      break;
    }
    current = without(current, best);
    out.steps.push_back({best, samples.names[static_cast<std::size_t>(best)], best_rho,
                         static_cast<int>(current.size()),
                         by_error ? best_error : std::numeric_limits<double>::quiet_NaN()});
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
    // The pose error (evaluate.hpp sample_pose_error) of a model's motion at sample r's control.
    auto error_at = [&](std::shared_ptr<const Model> model, int r) {
      Synthesizer syn(std::move(model));
      return sample_pose_error(samples, syn.synthesize(samples.controls.row(r).transpose()), r);
    };
    for (std::size_t k = 0; k < out.steps.size(); ++k) {
      const int r = out.steps[k].removed;
      BuildSettings full = settings;
      full.subset = without(all, r);
      out.full_error.push_back(error_at(build_model(samples, full, quiet), r));
      out.reduced_error.push_back(error_at(reduced_model, r));
      progress.step(static_cast<int>(k) + 1);
    }
    const double n = static_cast<double>(out.steps.size());
    for (std::size_t k = 0; k < out.steps.size(); ++k) {
      out.mean_full_error += out.full_error[k] / n;
      out.mean_reduced_error += out.reduced_error[k] / n;
    }
    progress.finish("mean pose error " + std::to_string(out.mean_full_error) + " (full) vs " +
                    std::to_string(out.mean_reduced_error) + " (reduced)");
  }
  return out;
}

}  // namespace gmi::eval
