#pragma once
// Variogram models (docs/method.md 5, [4.2]). gamma(0) = 0 always; for h > 0:
//   spherical (p = 0): theta0 + theta1 (3h/(2 theta2) - h^3/(2 theta2^3)) for h <= theta2,
//                      theta0 + theta1 beyond;
//   stable (0 < p <= 2): theta0 + theta1 (1 - exp(-(h/theta2)^p))  (gstat's "Exc"; p = 1 is "Exp",
//                      p = 2 is "Gau");
//   linear (fallback when a variogram has fewer than 2 non-empty bins): theta0 + theta1 h / theta2
//                      (no sill; theta0 + theta1 is its value at h = theta2).
// Plain fields, so a model can be saved and loaded as it is.

#include <array>
#include <string>

namespace gmi::geostat {

enum class ModelType { spherical, stable, linear };

struct VariogramModel {
  ModelType type = ModelType::stable;
  double p = 1.5;     // stable exponent, 0 < p <= 2 (ignored by spherical and linear)
  double theta0 = 0;  // nugget, >= 0, same unit as the values squared
  double theta1 = 1;  // partial sill, >= 0, same unit as the values squared
  double theta2 = 1;  // range, > 0, same unit as the points

  // The model for the paper's exponent p: p == 0 gives spherical, 0 < p <= 2 stable.
  static VariogramModel from_p(double p, double theta0, double theta1, double theta2);
  // 0 for spherical, p for stable, -1 for linear.
  double exponent() const;

  // gamma(h), h >= 0 (h == 0 gives 0).
  double operator()(double h) const { return evaluate(h); }
  double evaluate(double h) const;
  // d gamma(h) / d (theta0, theta1, theta2), h > 0 (all 0 at h == 0).
  std::array<double, 3> gradient(double h) const;
  // theta0 + theta1: the sill of spherical/stable, the error of a prediction that knows nothing.
  double sill() const { return theta0 + theta1; }

  // "Sph", "Stb1.5", "Lin" (the oracle's model names).
  std::string name() const;
  // Throws gmi::Error naming the bad field (negative nugget/sill, non-positive range, p outside
  // (0, 2] for stable, non-finite numbers).
  void validate() const;
};

}  // namespace gmi::geostat
