#include "gmi/geostat/model.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <sstream>
#include <string>

#include "gmi/core/error.hpp"
#include "vector_exp.hpp"

namespace gmi::geostat {

VariogramShape VariogramShape::parse(std::string_view text, const std::string& where) {
  const std::string t(text);
  const char* hint = "use sph, or a stable exponent in (0, 2]: 0.5, 1, 1.5, 2";
  if (t == "sph") return spherical();
  double p = 0;
  std::size_t used = 0;
  try {
    p = std::stod(t, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != t.size()) fail(where, "'" + t + "' is not a variogram exponent", hint);
  const VariogramShape s = stable(p);
  s.validate(where);
  return s;
}

std::string VariogramShape::name() const {
  if (type == ModelType::spherical) return "sph";
  std::ostringstream s;
  s << p;
  return s.str();
}

void VariogramShape::validate(const std::string& where) const {
  if (type == ModelType::spherical) return;
  if (type != ModelType::stable)
    fail(where, "the linear model is the fitter's fallback, not a shape to choose",
         "use sph, or a stable exponent in (0, 2]");
  if (!(p > 0 && p <= 2))
    fail(where, "the stable exponent p must be in (0, 2], got " + VariogramShape{type, p}.name(),
         "use sph for the spherical model");
}

const std::vector<VariogramShape>& default_shape_candidates() {
  static const std::vector<VariogramShape> candidates = {
      VariogramShape::spherical(), VariogramShape::stable(0.5), VariogramShape::stable(1.0),
      VariogramShape::stable(1.5), VariogramShape::stable(2.0)};
  return candidates;
}

ShapeChoice ShapeChoice::parse(std::string_view text, const std::string& where) {
  if (text == "auto") return {};
  return {VariogramShape::parse(text, where)};
}

VariogramModel VariogramModel::from(const VariogramShape& shape, double theta0, double theta1,
                                    double theta2) {
  VariogramModel m;
  m.type = shape.type;
  m.p = shape.type == ModelType::stable ? shape.p : 0;
  m.theta0 = theta0;
  m.theta1 = theta1;
  m.theta2 = theta2;
  return m;
}

VariogramShape VariogramModel::shape() const {
  switch (type) {
    case ModelType::spherical:
      return VariogramShape::spherical();
    case ModelType::stable:
      return VariogramShape::stable(p);
    case ModelType::linear:
      return VariogramShape::stable(1);
  }
  return {};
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
    case ModelType::stable: {
      // The paper's exponents without pow(); others through exp(p log x). Per chunk of 256: the
      // argument -(h / theta2)^p into `out`, one batched exp (vector_exp.hpp: select() has no
      // packet path in Eigen 3.4, so an .exp() inside it was a scalar libm call per entry, a
      // third of a reliability map's time), the model, then 0 on the samples. h is copied to
      // the stack first, so `out` may alias `h` (callers evaluate in place).
      // With AVX2 every entry in one pass (vector_exp.hpp); otherwise all of them here.
      const Eigen::Index done = static_cast<Eigen::Index>(detail::stable_variogram_avx2(
          h.data(), out.data(), static_cast<std::size_t>(h.size()), theta0, theta1, theta2, p));
      constexpr Eigen::Index kChunk = 256;
      double hb[kChunk];
      for (Eigen::Index i0 = done; i0 < h.size(); i0 += kChunk) {
        const Eigen::Index n = std::min(kChunk, h.size() - i0);
        Eigen::Map<Eigen::ArrayXd> hc(hb, n);
        hc = h.segment(i0, n);
        auto o = out.segment(i0, n);
        const auto xc = hc * (1.0 / theta2);
        if (p == 1.0)
          o = -xc;
        else if (p == 2.0)
          o = -xc.square();
        else if (p == 0.5)
          o = -xc.sqrt();
        else if (p == 1.5)
          o = -(xc * xc.sqrt());
        else  // one libm pow per entry (Eigen's packet log/exp would differ from its scalar
              // tail in the last bits, making a value depend on its place in the array)
          for (Eigen::Index k = 0; k < n; ++k) o[k] = -std::pow(hb[k] * (1.0 / theta2), p);
        detail::exp_inplace(o.data(), static_cast<std::size_t>(n));
        o = theta0 + theta1 * (1.0 - o);
        for (Eigen::Index k = 0; k < n; ++k)
          if (hb[k] <= 0.0) o[k] = 0.0;
      }
      return;
    }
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
      // d/dtheta1 is the shape (gamma - theta0) / theta1, from evaluate() itself; d/dtheta2 of
      // 1.5 x - 0.5 x^3 with dx/dtheta2 = -x / theta2.
      const VariogramModel unit{type, p, 0, 1, theta2};
      return {1, unit.evaluate(h), theta1 * (-1.5 * x + 1.5 * x * x * x) / theta2};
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
  if (type == ModelType::stable) VariogramShape{type, p}.validate(where);
}

}  // namespace gmi::geostat
