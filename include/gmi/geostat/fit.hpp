#pragma once
// Fitting a variogram model to an experimental variogram by Cressie's (1985) weighted criterion
// (docs/method.md 5): theta minimizes
//   Q(theta) = sum over non-empty bins u of n_u (gamma_u / gamma(h_u; theta) - 1)^2
// at the bin centres h_u, inside the box
//   theta0 in [0, max gamma_u], theta1 in [1e-8 max gamma_u, 10 max gamma_u],
//   theta2 in [h_step / 10, h_max].
// The optimizer is a projected Levenberg-Marquardt on the residuals sqrt(n_u)(gamma_u/gamma(h_u)-1)
// from several starts, in units scaled by max gamma_u and h_max.

#include <string>

#include "gmi/geostat/model.hpp"
#include "gmi/geostat/variogram.hpp"

namespace gmi::geostat {

struct FitBox {
  double lower[3] = {0, 0, 0};  // theta0, theta1, theta2
  double upper[3] = {0, 0, 0};
  // The box of docs/method.md 5 for this variogram.
  static FitBox for_variogram(const EmpiricalVariogram& variogram);
};

struct FitSettings {
  int max_iterations = 2000;          // per start, Levenberg-Marquardt iterations
  double relative_tolerance = 1e-15;  // stop when Q improves by less than this, relatively
  // Throws gmi::Error naming the bad field.
  void validate() const;
};

struct FitResult {
  VariogramModel model;
  double objective = 0;  // Q at model (0 for the flat and fallback cases)
  int starts = 0;        // starts run
  int iterations = 0;    // iterations of the winning start
  // Fewer than 2 non-empty bins: the model is linear (theta0 = 0, theta2 = h_max, theta1 from the
  // non-empty bin, or from all pairs when none) and `warning` says so.
  bool linear_fallback = false;
  // All residuals (numerically) zero, max gamma_u == 0: the trend is exact. The model is the
  // requested type with theta = (0, 1, h_max / 2) (any positive scale gives the same weights and
  // reliability; kriging of zero residuals adds zero).
  bool flat = false;
  std::string warning;  // empty unless linear_fallback or flat
};

// Q(theta) as above (over non-empty bins; bins where the model is 0 give +infinity).
double cressie_objective(const EmpiricalVariogram& variogram, const VariogramModel& model);

// Fits theta0..2 of a model of the given type and exponent (p ignored for spherical) inside
// FitBox::for_variogram(variogram). Needs variogram.h_max > 0.
FitResult fit_variogram(const EmpiricalVariogram& variogram, ModelType type, double p,
                        const FitSettings& settings = {});
// Same for a shape (validated).
FitResult fit_variogram(const EmpiricalVariogram& variogram, const VariogramShape& shape,
                        const FitSettings& settings = {});

}  // namespace gmi::geostat
