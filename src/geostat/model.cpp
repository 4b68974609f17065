#include "gmi/geostat/model.hpp"

#include <cmath>
#include <sstream>

#include "gmi/core/error.hpp"

namespace gmi::geostat {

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

void VariogramModel::evaluate(const Eigen::Ref<const Eigen::ArrayXd>& h,
                              Eigen::Ref<Eigen::ArrayXd> out) const {
  eigen_assert(h.size() == out.size());
  // Coefficient-wise expressions, evaluated in one vectorized pass without temporaries.
  const auto x = h * (1.0 / theta2);
  const auto on_sample = h <= 0.0;
  switch (type) {
    case ModelType::spherical: {
      const auto y = x.min(1.0);
      out = on_sample.select(0.0, theta0 + theta1 * (1.5 * y - 0.5 * y * y * y));
      return;
    }
    case ModelType::stable:
      // The paper's exponents without pow() (one vectorized exp); others through exp(p log x).
      if (p == 1.0)
        out = on_sample.select(0.0, theta0 + theta1 * (1.0 - (-x).exp()));
      else if (p == 2.0)
        out = on_sample.select(0.0, theta0 + theta1 * (1.0 - (-x.square()).exp()));
      else if (p == 0.5)
        out = on_sample.select(0.0, theta0 + theta1 * (1.0 - (-x.sqrt()).exp()));
      else if (p == 1.5)
        out = on_sample.select(0.0, theta0 + theta1 * (1.0 - (-(x * x.sqrt())).exp()));
      else
        out = on_sample.select(0.0, theta0 + theta1 * (1.0 - (-(p * x.log()).exp()).exp()));
      return;
    case ModelType::linear:
      out = on_sample.select(0.0, theta0 + theta1 * x);
      return;
  }
}

double VariogramModel::evaluate(double h) const {
  double out = 0;
  evaluate(Eigen::Map<const Eigen::ArrayXd>(&h, 1), Eigen::Map<Eigen::ArrayXd>(&out, 1));
  return out;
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
      // The shape (gamma - theta0) / theta1 from evaluate() itself; u = (h / theta2)^p from it
      // as -log(1 - shape) would lose digits, so u is formed directly.
      const VariogramModel unit{type, p, 0, 1, theta2};
      const double shape = unit.evaluate(h);
      const double u = std::pow(h / theta2, p);
      return {1, shape, -theta1 * std::exp(-u) * p * u / theta2};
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
