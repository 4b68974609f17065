#pragma once
// How well an expected error (runtime/expected_error.hpp) predicts the errors actually measured
// (gmi eval, the expected-error experiment): the rank correlation and the intervals' coverage.

#include <Eigen/Core>
#include <memory>
#include <string>

#include "gmi/runtime/model.hpp"

namespace gmi::eval {

// Spearman's rank correlation of two equally long vectors (ties get their mean rank; 0 when
// either is constant or shorter than 2).
double spearman(const Eigen::VectorXd& a, const Eigen::VectorXd& b);

struct ErrorCalibration {
  int count = 0;           // pairs compared (those with a finite expected error)
  double spearman = 0;     // Spearman(expected, actual)
  double coverage = 0;     // share of actual errors inside [lower, upper]
  double mean_expected = 0, mean_actual = 0;
  double spearman_rho = 0;  // Spearman(1 - rho, actual): rho as the predictor (when given)
};

// expected, lower, upper, actual: S entries each; rho: S entries or empty. Entries whose expected
// error is not finite are left out.
ErrorCalibration error_calibration(const Eigen::VectorXd& expected, const Eigen::VectorXd& lower,
                                   const Eigen::VectorXd& upper, const Eigen::VectorXd& actual,
                                   const Eigen::VectorXd& rho = {});

// The expected error of `model` (its default ErrorModel) at each row of `controls` against
// `actual` (the per-target errors of the same measure, e.g. the reaching demo's hand 3D error
// against the noise-free truth), a markdown paragraph: Spearman, coverage, rho's Spearman. Empty
// when the model has no expected control error.
std::string expected_error_note(std::shared_ptr<const Model> model, const Eigen::MatrixXd& controls,
                                const Eigen::VectorXd& actual, const std::string& what);

}  // namespace gmi::eval
