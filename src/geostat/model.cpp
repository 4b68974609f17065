#include "gmi/geostat/model.hpp"

#include <cmath>
#include <sstream>

#include "gmi/core/error.hpp"

namespace gmi::geostat {

namespace {

// x^p for x > 0, with the exponents the paper uses computed without pow() (same value to an ulp,
// several times faster in the kriging inner loops).
inline double stable_power(double x, double p) {
  if (p == 1) return x;
  if (p == 2) return x * x;
  if (p == 1.5) return x * std::sqrt(x);
  if (p == 0.5) return std::sqrt(x);
  return std::pow(x, p);
}

}  // namespace

VariogramModel VariogramModel::from_p(double p, double theta0, double theta1, double theta2) {
  VariogramModel m;
  m.type = p == 0 ? ModelType::spherical : ModelType::stable;
  m.p = p;
  m.theta0 = theta0;
  m.theta1 = theta1;
  m.theta2 = theta2;
  return m;
}

double VariogramModel::exponent() const {
  switch (type) {
    case ModelType::spherical:
      return 0;
    case ModelType::stable:
      return p;
    case ModelType::linear:
      return -1;
  }
  return 0;
}

double VariogramModel::evaluate(double h) const {
  if (h <= 0) return 0;
  switch (type) {
    case ModelType::spherical: {
      if (h >= theta2) return theta0 + theta1;
      const double x = h / theta2;
      return theta0 + theta1 * (1.5 * x - 0.5 * x * x * x);
    }
    case ModelType::stable:
      return theta0 + theta1 * -std::expm1(-stable_power(h / theta2, p));
    case ModelType::linear:
      return theta0 + theta1 * h / theta2;
  }
  return 0;
}

std::array<double, 3> VariogramModel::gradient(double h) const {
  if (h <= 0) return {0, 0, 0};
  switch (type) {
    case ModelType::spherical: {
      if (h >= theta2) return {1, 1, 0};
      const double x = h / theta2;
      // d/dtheta2 of 1.5 x - 0.5 x^3 with dx/dtheta2 = -x / theta2.
      return {1, 1.5 * x - 0.5 * x * x * x, theta1 * (-1.5 * x + 1.5 * x * x * x) / theta2};
    }
    case ModelType::stable: {
      const double u = stable_power(h / theta2, p);
      const double e = std::exp(-u);
      return {1, -std::expm1(-u), -theta1 * e * p * u / theta2};
    }
    case ModelType::linear:
      return {1, h / theta2, -theta1 * h / (theta2 * theta2)};
  }
  return {0, 0, 0};
}

std::string VariogramModel::name() const {
  switch (type) {
    case ModelType::spherical:
      return "Sph";
    case ModelType::linear:
      return "Lin";
    case ModelType::stable: {
      std::ostringstream s;
      s << "Stb" << p;
      return s.str();
    }
  }
  return "?";
}

void VariogramModel::validate() const {
  const char* where = "variogram model";
  if (!std::isfinite(theta0) || !std::isfinite(theta1) || !std::isfinite(theta2) ||
      !std::isfinite(p))
    fail(where, "non-finite parameter (theta0 " + std::to_string(theta0) + ", theta1 " +
                    std::to_string(theta1) + ", theta2 " + std::to_string(theta2) + ")");
  if (theta0 < 0) fail(where, "theta0 (nugget) must be >= 0, got " + std::to_string(theta0));
  if (theta1 < 0) fail(where, "theta1 (partial sill) must be >= 0, got " + std::to_string(theta1));
  if (theta2 <= 0) fail(where, "theta2 (range) must be > 0, got " + std::to_string(theta2));
  if (type == ModelType::stable && !(p > 0 && p <= 2))
    fail(where, "p must be in (0, 2] for the stable model, got " + std::to_string(p),
         "use p = 0 for the spherical model");
}

}  // namespace gmi::geostat
