#include "format.hpp"
#include "gmi/geostat/variogram.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "gmi/core/error.hpp"

namespace gmi::geostat {

namespace {


}  // namespace

void VariogramSettings::validate() const {
  if (bins < 1 || bins > kMaxBins)
    fail("variogram settings: bins",
         "must be between 1 and " + std::to_string(kMaxBins) + ", got " + std::to_string(bins));
}

int EmpiricalVariogram::nonempty_bins() const {
  return static_cast<int>(std::count_if(count.begin(), count.end(), [](auto c) { return c > 0; }));
}

double EmpiricalVariogram::max_gamma() const {
  double m = 0;
  for (std::size_t u = 0; u < count.size(); ++u)
    if (count[u] > 0) m = std::max(m, gamma[static_cast<Eigen::Index>(u)]);
  return m;
}

double distance(const Eigen::Ref<const Eigen::RowVectorXd>& a,
                const Eigen::Ref<const Eigen::RowVectorXd>& b) {
  double s = 0;
  for (Eigen::Index k = 0; k < a.size(); ++k) {
    const double d = a[k] - b[k];
    s += d * d;
  }
  return std::sqrt(s);
}

PairBinning::PairBinning(const Eigen::Ref<const Eigen::MatrixXd>& points,
                         const VariogramSettings& settings)
    : n_(points.rows()), settings_(settings) {
  settings_.validate();
  if (n_ < 2) fail("variogram", "need at least 2 points, got " + std::to_string(n_));
  if (n_ > std::numeric_limits<std::int32_t>::max()) fail("variogram", "too many points");
  if (!points.allFinite()) fail("variogram", "points contain a non-finite coordinate");
  const int nb = settings_.bins;
  // Pass 1: distances and h_max.
  const std::size_t npairs = static_cast<std::size_t>(n_) * static_cast<std::size_t>(n_ - 1) / 2;
  std::vector<double> h(npairs);
  std::size_t k = 0;
  for (Eigen::Index i = 0; i < n_; ++i)
    for (Eigen::Index j = i + 1; j < n_; ++j) {
      h[k] = distance(points.row(i), points.row(j));
      if (!std::isfinite(h[k]))
        fail("variogram",
             "the distance between points " + std::to_string(i + 1) + " and " +
                 std::to_string(j + 1) + " overflows a double (coordinates up to " +
                 sci(points.cwiseAbs().maxCoeff()) + ")",
             "rescale the coordinates (within +-1e150)");
      h_max_ = std::max(h_max_, h[k]);
      ++k;
    }
  h_step_ = h_max_ / (2.0 * nb);
  // Pass 2: bin u = ceil(h / h_step) in 1..N_I, h > 0 (gstat's upper-inclusive boundaries).
  std::vector<std::vector<Pair>> per_bin(static_cast<std::size_t>(nb));
  mean_distance_ = Eigen::VectorXd::Zero(nb);
  k = 0;
  for (Eigen::Index i = 0; i < n_; ++i)
    for (Eigen::Index j = i + 1; j < n_; ++j, ++k) {
      if (h[k] == 0) {
        ++duplicate_pairs_;
        continue;
      }
      const double u = std::ceil(h[k] / h_step_);
      if (!(u >= 1 && u <= nb)) continue;  // NaN-safe: the cast below needs a bin in 1..nb
      const auto b = static_cast<std::size_t>(u) - 1;
      per_bin[b].push_back({static_cast<std::int32_t>(i), static_cast<std::int32_t>(j)});
      mean_distance_[static_cast<Eigen::Index>(b)] += h[k];
    }
  bin_begin_.assign(static_cast<std::size_t>(nb) + 1, 0);
  for (int b = 0; b < nb; ++b) {
    const auto nub = per_bin[static_cast<std::size_t>(b)].size();
    bin_begin_[static_cast<std::size_t>(b) + 1] = bin_begin_[static_cast<std::size_t>(b)] + nub;
    if (nub > 0) mean_distance_[b] /= static_cast<double>(nub);
    pairs_.insert(pairs_.end(), per_bin[static_cast<std::size_t>(b)].begin(),
                  per_bin[static_cast<std::size_t>(b)].end());
  }
}

EmpiricalVariogram PairBinning::compute(const Eigen::Ref<const Eigen::VectorXd>& residuals) const {
  EmpiricalVariogram v;
  compute(residuals, v);
  return v;
}

void PairBinning::compute(const Eigen::Ref<const Eigen::VectorXd>& residuals,
                          EmpiricalVariogram& out) const {
  if (residuals.size() != n_)
    fail("variogram", "wrong number of residuals: expected " + std::to_string(n_) + ", got " +
                          std::to_string(residuals.size()));
  const int nb = settings_.bins;
  // Residuals are used as r * 2^-2k, with 2^2k near max |r|: exact, and squared differences stay
  // in range; the estimates are scaled back by 2^4k at the end (exact unless out of range).
  const double rmax = residuals.cwiseAbs().maxCoeff();
  if (!std::isfinite(rmax)) fail("variogram", "the residuals contain a non-finite value");
  int k2 = 0;
  if (rmax > 0) {
    std::frexp(rmax, &k2);
    k2 = k2 / 2 * 2;                  // even: sqrt of the scale is a power of 2 too
    if (k2 > -64 && k2 < 64) k2 = 0;  // ordinary magnitudes: no scaling at all
  }
  const double f = std::ldexp(1.0, -k2);
  out.h_max = h_max_;
  out.h_step = h_step_;
  out.center.resize(nb);
  out.gamma.resize(nb);
  out.mean_distance = mean_distance_;
  out.count.resize(static_cast<std::size_t>(nb));
  for (int b = 0; b < nb; ++b) {
    const auto ub = static_cast<std::size_t>(b);
    out.center[b] = h_step_ * (b + 0.5);
    const std::size_t lo = bin_begin_[ub], hi = bin_begin_[ub + 1];
    const auto n = static_cast<std::int64_t>(hi - lo);
    out.count[ub] = n;
    if (n == 0) {
      out.gamma[b] = 0;
      continue;
    }
    double s = 0;
    const double nd = static_cast<double>(n);
    switch (settings_.estimator) {
      case VariogramEstimator::matheron:
        for (std::size_t k = lo; k < hi; ++k) {
          const double d = residuals[pairs_[k].i] * f - residuals[pairs_[k].j] * f;
          s += d * d;
        }
        out.gamma[b] = std::ldexp(s / nd / 2, 2 * k2);
        break;
      case VariogramEstimator::cressie_hawkins:
      case VariogramEstimator::cressie_hawkins_gstat: {
        for (std::size_t k = lo; k < hi; ++k)
          s += std::sqrt(std::abs(residuals[pairs_[k].i] * f - residuals[pairs_[k].j] * f));
        const double a = s / nd;
        double c = 0.457 + 0.494 / nd;
        if (settings_.estimator == VariogramEstimator::cressie_hawkins) c += 0.045 / (nd * nd);
        out.gamma[b] = std::ldexp(0.5 * (a * a) * (a * a) / c, 2 * k2);
        break;
      }
    }
    if (!std::isfinite(out.gamma[b]))
      fail("variogram",
           "the semivariance of bin " + std::to_string(b + 1) +
               " overflows a double (residuals up to " + sci(rmax) + ")",
           "divide the values by a constant (a variogram scales with the values squared)");
  }
}

EmpiricalVariogram empirical_variogram(const Eigen::Ref<const Eigen::MatrixXd>& points,
                                       const Eigen::Ref<const Eigen::VectorXd>& residuals,
                                       const VariogramSettings& settings) {
  return PairBinning(points, settings).compute(residuals);
}

}  // namespace gmi::geostat
