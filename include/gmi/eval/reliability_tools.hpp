#pragma once
// What the kriging variance is for (the paper's section 4.4): which samples a family can do
// without (greedy reduction), and where to capture next (the least reliable control vectors).
// rho always comes from the Synthesizer (interp); nothing here re-derives it.

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "gmi/core/progress.hpp"
#include "gmi/interp/builder.hpp"
#include "gmi/runtime/model.hpp"
#include "gmi/runtime/reliability_grid.hpp"
#include "gmi/interp/sample_set.hpp"
#include "gmi/runtime/synthesizer.hpp"

namespace gmi::eval {

// --- where to capture next

// How a candidate is scored. Every criterion but Lowest scores the candidates of a regular grid
// (after_candidates per axis) by what adding a sample there would do with the kernels held as
// they are (Synthesizer::nus_after over an evaluation grid of after_points per axis); all of them
// use the model alone (no ground truth).
//   ControlError (default): the lowest predicted RMS control error over the bounds once a sample
//     is added there: e(c)^2 nu_after(c) / nu(c) averaged over the evaluation points, e(c) =
//     ||c - c_hat|| the control error of the motion the model synthesizes at c measured with the
//     family's extractor (what `gmi map --error` draws), nu the relative kriging variance now and
//     with the sample added. The error per unit of variance is assumed to stay where it is while
//     the variance drops: a capture goes where the model errs and where it would learn the most.
//     A model whose extractor is explicit cannot measure e; it uses ExpectedError instead.
//   ExpectedError: the lowest mean of f(c) nu_after(c) over the bounds, f(c) the samples'
//     standardized leave-one-out kriging residuals (loo_error_factors) spread by the squared
//     kriging weights (error_factor), normalized to mean 1: the variance weighted by where the
//     model's own leave-one-out says it errs more than its variance predicts.
//   IntegratedVariance: the lowest mean relative kriging variance nu over the bounds once a sample
//     is added there (the integrated mean squared error of sequential design).
//   MinAfter: the lowest rho over the bounds once a sample is added there; ties (within 1e-3) go
//     to the higher mean rho after. Aims at the worst part of the domain.
//   MeanAfter: the mean rho over the bounds once a sample is added there.
//   Maximin: the candidate farthest from every sample (normalized units): a baseline that knows
//     only where the samples are.
//   Lowest: the lowest rho now (where the model knows least; wave-1 behaviour). Cheapest, but a
//     corner of the bounds is often lowest while helping few targets.
//   ErrorAfter: the lowest mean expected error over the bounds once a sample is added there, in
//     the clips' units (runtime/expected_error.hpp: the control's with an extractor, else the
//     pose's): E(c) nu_after(c) / nu(c) averaged over the evaluation points (the expected error
//     grows as the variance, ErrorModel's exponent 2, and falls with it).
// On the demo's reaching family (experiments/suggest, docs/method.md 8), over
// seeds 1-24 only ControlError lowered the rebuilt model's control RMSE more than a capture at a
// random point did (on 21 of the 24 seeds); the variance-only criteria (MinAfter, Lowest,
// Maximin) raise the lowest rho of the held kernels the most, and no criterion reliably raises
// the lowest rho of the rebuilt model more than random (the variogram refit decides it).
enum class SuggestCriterion {
  ControlError,
  ExpectedError,
  IntegratedVariance,
  MinAfter,
  MeanAfter,
  Maximin,
  Lowest,
  ErrorAfter
};

// The criterion's name on the command line ("control-error", "expected-error",
// "integrated-variance", "min-after", "mean-after", "maximin", "lowest", "error-after") and back;
// parse throws gmi::Error listing the names.
const char* criterion_name(SuggestCriterion c);
SuggestCriterion parse_criterion(const std::string& name);

struct SuggestSettings {
  SuggestCriterion criterion = SuggestCriterion::ControlError;
  // Every criterion but Lowest: candidates and evaluation points per axis of regular grids over the
  // bounds (after_candidates^D and after_points^D, each capped at 1024 points: random uniform
  // points beyond). The cost is about T x candidates x points x N multiplications.
  int after_candidates = 24;
  int after_points = 20;
  int count = 5;  // suggestions wanted, 1 to 1000
  // Candidates: a regular grid of `resolution` points per axis over the bounds when that makes at
  // most 250,000 points (D <= 3 at the default), else `random_candidates` uniform points (seed).
  int resolution = 60;
  int random_candidates = 50'000;
  std::uint64_t seed = 1;
  // Smallest distance between two suggestions, and between a suggestion and a sample, in
  // normalized control units (u = c / scales), >= 0; 0 = half the samples' mean nearest-neighbour
  // distance (a gap between two samples has its centre about that far from both) from the
  // samples, and the larger of that and a sixth of the bounds' diagonal between suggestions.
  double separation = 0;
  void validate() const;  // throws gmi::Error naming the field
};

struct Suggestion {
  Eigen::VectorXd control;  // D, axes' units, inside the bounds
  double rho = 0;           // the model's reliability there
  // With a sample added there (kernels held), over the evaluation points of the bounds: the
  // lowest and the mean rho, the mean nu, ControlError's predicted RMS control error (the axes'
  // units, as ||c - c_hat||; NaN when the extractor is explicit) and ExpectedError's mean f nu.
  // All NaN for Lowest.
  double min_after = 0, mean_after = 0, nu_after = 0, error_after = 0, loo_after = 0;
  double distance = 0;  // to the nearest sample, normalized control units
  // ErrorAfter's mean expected error after (the clips' units; NaN for the other criteria and for a
  // model without an expected error).
  double expected_after = std::numeric_limits<double>::quiet_NaN();
};

// Per sample i, its standardized leave-one-out error: with the kernels held, the residual of
// predicting sample i's channels from the others (closed form, alpha_i / (K^-1)_ii of each
// kriging group's bordered system) squared, over its leave-one-out kriging variance
// (sill / |(K^-1)_ii|), summed over the groups and averaged over the frames (N values, >= 0;
// about the number of channels per group when the variance is calibrated). Zero for a model
// without kriging groups (rbf, blend space).
Eigen::VectorXd loo_error_factors(const Model& model);

// f(c) for each row of `controls` (axes' units): sum_i beta_i(c) z_i, beta_i(c) the squared
// kriging weights of the reliability kernel (summed over the frames) normalized to sum to 1, z
// = loo_error_factors. f is z_i at sample i. Leaves `syn`'s control changed.
Eigen::VectorXd error_factor(Synthesizer& syn, const Eigen::VectorXd& z,
                             const Eigen::Ref<const Eigen::MatrixXd>& controls);

// The candidates: the grid points of the bounds (above) that lie in the samples' convex hull
// (normalized units u = c / scales) grown by the separation (every face pushed out by it), and at
// least the separation from every sample. A corner of the bounds box that no sample came near is
// not a candidate. Samples that span fewer than D dimensions have no hull: the bounds alone.
struct SuggestResult {
  std::vector<Suggestion> suggestions;
  int candidates = 0;    // scored: near the hull and far enough from the samples
  int outside_hull = 0;  // grid points dropped for lying beyond the grown hull
  bool hull = true;      // false: the samples span fewer than D dimensions (no hull used)
  // Candidates whose score equals the best one's (within 1e-9 of the largest score's magnitude;
  // MinAfter: in the best band, the mean after equal). The ranking cannot tell them apart: they
  // come first, farthest from the samples first. tied == candidates > 1: it separates none.
  int tied = 0;
  // MinAfter: every candidate leaves the same lowest rho after (one band): the mean after ranks.
  bool min_after_flat = false;
};

// The best candidates by `criterion` (best first; Lowest: lowest rho first; ties with the best as
// SuggestResult::tied says), each at least `separation` from every sample and from every earlier
// suggestion. Fewer than `count` when the candidates run out. Each suggestion is scored alone
// (the second is the best candidate far enough from the first, not the best given the first).
SuggestResult suggest(const Model& model, const SuggestSettings& settings);
// suggest(model, settings).suggestions.
std::vector<Suggestion> suggest_captures(const Model& model, const SuggestSettings& settings);

// --- the control error over a map's slice (gmi map --error)

struct ErrorGrid {
  Eigen::VectorXd xs, ys;  // cell centres, as interp::ReliabilityGrid's
  Eigen::MatrixXd error;   // ny x nx: ||c - c_hat|| (axes' units) of the motion synthesized there
};

// The control error at the cell centres of `spec` (ranges and fixed values resolved, as
// interp::ReliabilityGrid::spec; its nx, ny are this grid's): one synthesis per cell, measured
// with the model's extractor. Throws gmi::Error when the extractor is explicit.
ErrorGrid control_error_grid(std::shared_ptr<const Model> model, const interp::GridSpec& spec,
                             Progress& progress);

// Contour levels for an error grid: its 50th, 75th and 90th percentiles, each rounded to two
// significant digits, ascending, duplicates dropped.
std::vector<double> error_levels(const Eigen::MatrixXd& error);

// --- greedy sample reduction

struct ReductionSettings {
  double tau = 0.85;      // stop when the best candidate's rho falls below this, in (0, 1]
  // > 0: reduce in the clips' units instead (gmi reduce --max-error): remove the candidate whose
  // expected pose error (runtime/expected_error.hpp) at its own control, of the model without it,
  // is lowest, while that stays at or below max_error (file units); tau is then not used.
  double max_error = 0;
  void validate() const;  // throws gmi::Error naming the field
};

struct ReductionStep {
  int removed = -1;  // sample index (into the SampleSet)
  std::string name;
  double rho = 0;     // rho at its own control vector of the model without it
  int remaining = 0;  // samples left after removing it
  // The expected pose error there (file units; ReductionSettings::max_error > 0 only, else NaN).
  double expected_error = std::numeric_limits<double>::quiet_NaN();
};

struct ReductionResult {
  geostat::VariogramShape p;         // the exponent every model used (chosen once on the full set)
  std::vector<ReductionStep> steps;  // in order of removal
  double stopped_at_rho = 0;         // the best remaining candidate's rho when it stopped (or 1)
  // max_error > 0: the best remaining candidate's expected pose error when it stopped (or 0).
  double stopped_at_error = 0;
  bool stopped_at_minimum = false;   // stopped because D + 2 samples remained
  std::vector<int> kept;             // sample indices, ascending
  // Pose error (eval/evaluate.hpp sample_pose_error, file units) at each removed sample (in
  // removal order): of the full set without that sample (leave-one-out), and of the reduced set.
  std::vector<double> full_error, reduced_error;
  double mean_full_error = 0, mean_reduced_error = 0;
};

// The paper's greedy reduction: leave each remaining sample out in turn, measure rho at its own
// control vector with the others, remove the one with the highest rho; repeat until that highest
// rho falls below tau, never going below D + 2 samples. Every model is built with `settings`
// (mode, kernel), p chosen once on the full set when auto.
ReductionResult greedy_reduction(const SampleSet& samples, BuildSettings settings,
                                 const ReductionSettings& reduction, Progress& progress);

}  // namespace gmi::eval
