#pragma once
// The experiments' region tables (issue 10's acceptance): a row's errors over all targets and
// within rho >= 0.9 / 0.8 / 0.7 (eval::accuracy_regions), and their ratios to a reference row's.

#include <Eigen/Core>
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "gmi/eval/compare.hpp"

namespace gmi::bench {

// All targets (0), then rho >= 0.9, 0.8, 0.7.
inline const std::vector<double> kRegionThresholds{0.0, 0.9, 0.8, 0.7};

// Per region, the row's MAX and RMSE over the reference's (0 where the reference's is 0), and how
// many targets the region holds (0: the region is empty and the ratios mean nothing).
struct RegionRatio {
  double max = 0, rmse = 0;
  int count = 0;
};
inline std::vector<RegionRatio> region_ratios(const Eigen::VectorXd& e, const Eigen::VectorXd& ref,
                                              const Eigen::VectorXd& rho) {
  const auto row = eval::accuracy_regions(e, rho, kRegionThresholds);
  const auto base = eval::accuracy_regions(ref, rho, kRegionThresholds);
  std::vector<RegionRatio> out(row.size());
  for (std::size_t k = 0; k < row.size(); ++k) {
    out[k].max = base[k].max_error > 0 ? row[k].max_error / base[k].max_error : 0.0;
    out[k].rmse = base[k].rmse > 0 ? row[k].rmse / base[k].rmse : 0.0;
    out[k].count = row[k].count;
  }
  return out;
}

// " | MAX / RMSE (n)" per region.
inline std::string region_cells(const Eigen::VectorXd& e, const Eigen::VectorXd& rho) {
  std::string out;
  for (const AccuracyRegion& g : eval::accuracy_regions(e, rho, kRegionThresholds)) {
    char buf[64];
    std::snprintf(buf, sizeof buf, " | %6.2f / %5.2f (%3d)", g.max_error, g.rmse, g.count);
    out += buf;
  }
  return out;
}

// The largest MAX or RMSE ratio to ref over the non-empty regions (the acceptance's "in every
// region").
inline double worst_region_ratio(const Eigen::VectorXd& e, const Eigen::VectorXd& ref,
                                 const Eigen::VectorXd& rho) {
  double worst = 0;
  for (const RegionRatio& r : region_ratios(e, ref, rho))
    if (r.count > 0) worst = std::max({worst, r.max, r.rmse});
  return worst;
}

// " | MAX ratio / RMSE ratio" per region against ref, "-" for an empty region; *worst (when
// given) = worst_region_ratio.
inline std::string region_ratio_cells(const Eigen::VectorXd& e, const Eigen::VectorXd& ref,
                                      const Eigen::VectorXd& rho, double* worst = nullptr) {
  std::string out;
  if (worst) *worst = 0;
  for (const RegionRatio& r : region_ratios(e, ref, rho)) {
    char buf[64];
    if (r.count == 0) {
      std::snprintf(buf, sizeof buf, " |    -  /  -  ");
    } else {
      if (worst) *worst = std::max({*worst, r.max, r.rmse});
      std::snprintf(buf, sizeof buf, " | %5.2f / %4.2f", r.max, r.rmse);
    }
    out += buf;
  }
  return out;
}

}  // namespace gmi::bench
