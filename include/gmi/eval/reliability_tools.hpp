#pragma once
// What the kriging variance is for (the paper's section 4.4): which samples a family can do
// without (greedy reduction), and where to capture next (the least reliable control vectors).
// rho always comes from the Synthesizer (interp); nothing here re-derives it.

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "gmi/core/progress.hpp"
#include "gmi/interp/builder.hpp"
#include "gmi/interp/model.hpp"
#include "gmi/interp/reliability_grid.hpp"
#include "gmi/interp/sample_set.hpp"

namespace gmi::eval {

// --- where to capture next

// How a candidate is scored.
//   MinAfter (default): the lowest rho over the bounds once a sample is added there, the kernels
//     held as they are (Synthesizer::reliabilities_after on an evaluation grid); ties (within
//     1e-3) go to the higher mean rho after. Aims at the worst part of the domain.
//   MeanAfter: the mean rho over the bounds once a sample is added there (the integrated
//     variance drop: the capture that helps the most targets).
//   Lowest: the lowest rho now (where the model knows least; wave-1 behaviour). Cheapest, but a
//     corner of the bounds is often lowest while helping few targets.
enum class SuggestCriterion { MinAfter, MeanAfter, Lowest };

struct SuggestSettings {
  SuggestCriterion criterion = SuggestCriterion::MinAfter;
  // MinAfter / MeanAfter: candidates and evaluation points per axis of regular grids over the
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
  // normalized control units (u = c / scales); <= 0 = half the samples' mean nearest-neighbour
  // distance (a gap between two samples has its centre about that far from both) from the
  // samples, and the larger of that and a sixth of the bounds' diagonal between suggestions.
  double separation = 0;
  void validate() const;  // throws gmi::Error naming the field
};

struct Suggestion {
  Eigen::VectorXd control;  // D, axes' units, inside the bounds
  double rho = 0;           // the model's reliability there
  // With a sample added there (kernels held): the lowest and the mean rho over the evaluation
  // points of the bounds (MinAfter / MeanAfter only; NaN for Lowest).
  double min_after = 0, mean_after = 0;
};

// The best candidates inside the model's bounds by `criterion` (best first; Lowest: lowest rho
// first), each at least `separation` from every sample and from every earlier suggestion. Fewer
// than `count` when the candidates run out. Each suggestion is scored alone (the second is the
// best candidate far enough from the first, not the best given the first).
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
  void validate() const;  // throws gmi::Error naming the field
};

struct ReductionStep {
  int removed = -1;  // sample index (into the SampleSet)
  std::string name;
  double rho = 0;     // rho at its own control vector of the model without it
  int remaining = 0;  // samples left after removing it
};

struct ReductionResult {
  geostat::VariogramShape p;         // the exponent every model used (chosen once on the full set)
  std::vector<ReductionStep> steps;  // in order of removal
  double stopped_at_rho = 0;         // the best remaining candidate's rho when it stopped (or 1)
  bool stopped_at_minimum = false;   // stopped because D + 2 samples remained
  std::vector<int> kept;             // sample indices, ascending
  // Joint error (eval/evaluate.hpp aligned_joint_error, file units) at each removed sample (in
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
