#pragma once
// Experimental (empirical) variogram of scalar residuals at points in R^D (docs/method.md 5,
// [4.1]). Pairs i < j with 0 < h_ij <= h_max / 2 (h_max: the largest pairwise distance) fall into
// N_I equal bins of width h_step = h_max / (2 N_I), with gstat's upper-inclusive rule: bin u
// (1-based) holds (u - 1) h_step < h <= u h_step. Pairs at h = 0 (duplicate points) are never
// binned.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace gmi::geostat {

// The per-bin estimate of gamma from the pair differences d = r_i - r_j of n pairs.
enum class VariogramEstimator {
  cressie_hawkins,        // (mean |d|^1/2)^4 / (2 (0.457 + 0.494/n + 0.045/n^2)): the default
  cressie_hawkins_gstat,  // (mean |d|^1/2)^4 / (2 (0.457 + 0.494/n)): exactly gstat's src/sem.c
  matheron,               // mean d^2 / 2
};

struct VariogramSettings {
  static constexpr int kMaxBins = 10000;  // the largest N_I accepted
  int bins = 10;  // N_I, number of bins over (0, h_max / 2]; 1 <= bins <= kMaxBins
  VariogramEstimator estimator = VariogramEstimator::cressie_hawkins;
  // Throws gmi::Error naming the bad field.
  void validate() const;
};

// One experimental variogram. Vectors have one entry per bin (all N_I bins, empty ones included:
// count 0, gamma and mean_distance 0).
struct EmpiricalVariogram {
  double h_max = 0;                 // largest pairwise distance of the points
  double h_step = 0;                // bin width h_max / (2 N_I)
  Eigen::VectorXd center;           // (u - 1/2) h_step, u = 1..N_I: where the fit evaluates models
  Eigen::VectorXd mean_distance;    // mean pair distance in the bin (0 when empty)
  Eigen::VectorXd gamma;            // the estimate (0 when empty)
  std::vector<std::int64_t> count;  // pairs in the bin, n_u
  int nonempty_bins() const;
  double max_gamma() const;  // over non-empty bins (0 if none)
};

// Pair distances and bin assignment of a fixed point set, computed once; compute() then costs one
// loop over the binned pairs per residual vector. Immutable; const methods are thread-safe.
class PairBinning {
 public:
  // points: N x D, one row per sample, N >= 2. Distances are Euclidean.
  PairBinning(const Eigen::Ref<const Eigen::MatrixXd>& points,
              const VariogramSettings& settings = {});

  Eigen::Index size() const { return n_; }
  double h_max() const { return h_max_; }
  double h_step() const { return h_step_; }
  const VariogramSettings& settings() const { return settings_; }
  // Number of pairs at distance 0 (duplicate points), which are never binned.
  std::int64_t duplicate_pairs() const { return duplicate_pairs_; }

  // residuals: N entries (one scalar per point), finite. The pair differences are formed in a unit
  // scaled by a power of 4 (exact), so residuals up to 1e308 neither overflow nor change the result
  // by a bit; throws gmi::Error when a semivariance itself (about the residuals squared) exceeds
  // the double range (residuals beyond about 1e154).
  EmpiricalVariogram compute(const Eigen::Ref<const Eigen::VectorXd>& residuals) const;
  // Same, reusing out's storage (no allocation once out has N_I bins).
  void compute(const Eigen::Ref<const Eigen::VectorXd>& residuals, EmpiricalVariogram& out) const;

 private:
  struct Pair {
    std::int32_t i, j;
  };
  Eigen::Index n_ = 0;
  double h_max_ = 0, h_step_ = 0;
  VariogramSettings settings_;
  std::vector<Pair> pairs_;  // binned pairs, sorted by bin
  std::vector<std::size_t>
      bin_begin_;                  // pairs_ of bin u (0-based) are [bin_begin_[u], bin_begin_[u+1])
  Eigen::VectorXd mean_distance_;  // per bin
  std::int64_t duplicate_pairs_ = 0;
};

// One-shot convenience: PairBinning(points, settings).compute(residuals).
EmpiricalVariogram empirical_variogram(const Eigen::Ref<const Eigen::MatrixXd>& points,
                                       const Eigen::Ref<const Eigen::VectorXd>& residuals,
                                       const VariogramSettings& settings = {});

// Euclidean distance between rows, summed in index order (as R's dist()), so that bin assignment
// is reproducible.
double distance(const Eigen::Ref<const Eigen::RowVectorXd>& a,
                const Eigen::Ref<const Eigen::RowVectorXd>& b);

}  // namespace gmi::geostat
