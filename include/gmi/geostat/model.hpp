#pragma once
// Variogram models (docs/method.md 5, [4.2]). gamma(0) = 0 always; for h > 0:
//   spherical (p = 0): theta0 + theta1 (3h/(2 theta2) - h^3/(2 theta2^3)) for h <= theta2,
//                      theta0 + theta1 beyond;
//   stable (0 < p <= 2): theta0 + theta1 (1 - exp(-(h/theta2)^p))  (gstat's "Exc"; p = 1 is "Exp",
//                      p = 2 is "Gau");
//   linear (fallback when a variogram has fewer than 2 non-empty bins): theta0 + theta1 h / theta2
//                      (no sill; theta0 + theta1 is its value at h = theta2).
// Plain fields, so a model can be saved and loaded as it is.
//
// One evaluation serves every user (the kriging matrix, gamma*, the variance, rho, the fit and the
// synthesizer's per-frame kernels): the array form below, vectorized by Eigen. The scalar form is
// that same code on one entry. Stable models are computed as 1 - exp(-(h/theta2)^p): Eigen
// vectorizes exp but not expm1 for doubles, and the absolute error (at most an ulp of the sill) is
// what the kriging systems see (their border holds ones, so entries are compared with the sill).

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace gmi::geostat {

enum class ModelType { spherical, stable, linear };

// A variogram family and its exponent: a model's shape without its parameters theta. gmi's one
// encoding of "the variogram exponent p" (spherical or stable with 0 < p <= 2; the linear model is
// only the fitter's fallback and has no shape of its own here).
struct VariogramShape {
  ModelType type = ModelType::stable;
  double p = 1.5;  // stable exponent, 0 < p <= 2; 0 for spherical

  static VariogramShape spherical() { return {ModelType::spherical, 0}; }
  static VariogramShape stable(double p) { return {ModelType::stable, p}; }
  // The one vocabulary of the exponent (manifest key `p`, --p of every command): "sph", or a
  // stable exponent in (0, 2] such as "0.5", "1", "1.5", "2". Throws gmi::Error at `where`.
  static VariogramShape parse(std::string_view text, const std::string& where);
  // "sph" or the exponent ("1.5"): parse(name()) gives the shape back.
  std::string name() const;
  // The one range check: spherical, or stable with 0 < p <= 2 (gmi::Error naming `where`).
  void validate(const std::string& where = "variogram shape") const;
  bool operator==(const VariogramShape& o) const { return type == o.type && p == o.p; }
};

// The shapes that leave-one-out chooses among by default ("auto"): sph, 0.5, 1, 1.5, 2.
const std::vector<VariogramShape>& default_shape_candidates();

// A shape chosen by the user: fixed, or "auto" (leave-one-out among candidates).
struct ShapeChoice {
  std::optional<VariogramShape> fixed;  // nullopt = auto
  bool is_auto() const { return !fixed; }
  // "auto", "sph" or the exponent.
  std::string name() const { return fixed ? fixed->name() : "auto"; }
  // "auto" or VariogramShape::parse(text). Throws gmi::Error at `where`.
  static ShapeChoice parse(std::string_view text, const std::string& where);
};

struct VariogramModel {
  ModelType type = ModelType::stable;
  double p = 1.5;     // stable exponent, 0 < p <= 2 (ignored by spherical and linear)
  double theta0 = 0;  // nugget, >= 0, same unit as the values squared
  double theta1 = 1;  // partial sill, >= 0, same unit as the values squared
  double theta2 = 1;  // range, > 0, same unit as the points

  // The model of a shape with these parameters.
  static VariogramModel from(const VariogramShape& shape, double theta0, double theta1,
                             double theta2);
  // Its shape (a linear model's shape reads as stable p = 1; it has none of its own).
  VariogramShape shape() const;
  // The oracle's numeric "p" column (gstat CSV files, gmi geostat output): 0 for spherical, p for
  // stable, -1 for linear. For reading and writing those files only.
  double exponent() const;

  // gamma(h), h >= 0 (h <= 0 gives 0). No allocation.
  double operator()(double h) const { return evaluate(h); }
  double evaluate(double h) const;
  // out_k = gamma(h_k) for every entry (h >= 0; entries <= 0 give 0, so the nugget never shows at
  // a sample). h and out have the same size and may be the same array. No allocation.
  void evaluate(const Eigen::Ref<const Eigen::ArrayXd>& h, Eigen::Ref<Eigen::ArrayXd> out) const;
  // d gamma(h) / d (theta0, theta1, theta2), h > 0 (all 0 at h == 0).
  std::array<double, 3> gradient(double h) const;
  // theta0 + theta1: the sill of spherical/stable, the error of a prediction that knows nothing.
  double sill() const { return theta0 + theta1; }
  // The same function of h: same type, exponent and parameters, compared exactly.
  bool operator==(const VariogramModel& o) const {
    return type == o.type && p == o.p && theta0 == o.theta0 && theta1 == o.theta1 &&
           theta2 == o.theta2;
  }

  // "Sph", "Stb1.5", "Lin" (the oracle's model names).
  std::string name() const;
  // Throws gmi::Error naming the bad field (negative nugget/sill, non-positive range, a shape that
  // fails VariogramShape::validate, non-finite numbers).
  void validate() const;
};

}  // namespace gmi::geostat
