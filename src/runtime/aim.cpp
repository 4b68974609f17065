#include "gmi/runtime/aim.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "gmi/core/error.hpp"
#include "gmi/runtime/extract.hpp"

namespace gmi::interp {

bool aim_supported(const ExtractorSettings& extractor, std::string* why) {
  if (extractor.kind == ExtractorKind::Explicit) {
    if (why)
      *why =
          "the model's extractor is explicit: a synthesized motion's achieved control cannot be "
          "measured, so there is nothing to correct";
    return false;
  }
  return true;
}

Eigen::VectorXd control_difference(const ExtractorSettings& extractor, const Eigen::VectorXd& c_hat,
                                   const Eigen::VectorXd& c) {
  // A model with declared axes (after the measured ones) measures only the first c_hat.size().
  Eigen::VectorXd e = c_hat - c.head(std::min(c_hat.size(), c.size()));
  // The end-effector's turning angle is wrapped into [-90, 270): a target near the seam may be
  // achieved on the other side of it.
  if (extractor.kind == ExtractorKind::EndEffector && e.size() > 0)
    e[0] = std::remainder(e[0], 360.0);
  return e;
}

AimResult aim(Synthesizer& synth, const Eigen::VectorXd& target, const AimSettings& settings) {
  const Model& model = synth.model();
  std::string why;
  if (!aim_supported(model.extractor(), &why))
    fail("aim (model '" + model.name() + "')", why, "build the model with a measuring extractor");
  model.check_control(target);  // size and finiteness
  AimResult out = aim_with(
      [&](const Eigen::VectorXd& u) { return synth.synthesize(u, settings.start); },
      model.extractor(), model.body_root(), model.lower(), model.upper(), target, settings);
  // The synthesizer's control is the last iterate's; leave it at the kept one's.
  if (out.best != static_cast<int>(out.errors.size()) - 1) synth.set_control(out.control);
  return out;
}

AimResult aim_with(const std::function<Motion(const Eigen::VectorXd&)>& synthesize,
                   const ExtractorSettings& extractor, int body_root, const Eigen::VectorXd& lower,
                   const Eigen::VectorXd& upper, const Eigen::VectorXd& target,
                   const AimSettings& settings) {
  std::string why;
  if (!aim_supported(extractor, &why)) fail("aim", why, "use a measuring extractor");
  if (settings.max_iterations < 0 || settings.max_iterations > 100)
    fail("aim", "max_iterations " + std::to_string(settings.max_iterations) +
                    " is outside 0..100");
  if (!(settings.tolerance >= 0) || !std::isfinite(settings.tolerance))
    fail("aim", "tolerance must be a finite number >= 0");
  if (!(settings.max_excess >= 0) || !std::isfinite(settings.max_excess))
    fail("aim", "max_excess must be a finite number >= 0");
  const auto D = target.size();
  if (D == 0 || lower.size() != D || upper.size() != D)
    fail("aim", "the target has " + std::to_string(D) + " entries, the bounds " +
                    std::to_string(lower.size()) + " and " + std::to_string(upper.size()));
  if (!target.allFinite() || !lower.allFinite() || !upper.allFinite())
    fail("aim", "the target and the bounds must be finite");
  Eigen::VectorXd range = upper - lower;
  for (Eigen::Index d = 0; d < D; ++d)
    if (!(range[d] > 0)) range[d] = 1;
  const Eigen::VectorXd lo = lower - settings.max_excess * range;
  const Eigen::VectorXd hi = upper + settings.max_excess * range;

  // The measured axes: the extractor's first K of the D (the declared axes after them, such as a
  // style, are kept at the target's values: nothing measures them).
  const Eigen::Index K = std::min<Eigen::Index>(D, extractor.dimension());
  AimResult out;
  // One iterate: synthesize at u, measure, return e (K entries) in units of the ranges; achieved
  // is the measured axes' c_hat, then the declared axes' values of u.
  auto measure = [&](const Eigen::VectorXd& u, Motion& motion, Eigen::VectorXd& achieved) {
    motion = synthesize(u);
    const Eigen::VectorXd measured = extract_control(motion, extractor, body_root, "aimed motion");
    achieved = u;
    achieved.head(K) = measured.head(K);
    ++out.syntheses;
    return Eigen::VectorXd(
        control_difference(extractor, measured.head(K), target).cwiseQuotient(range.head(K)));
  };
  auto small = [&](const Eigen::VectorXd& e) {
    return e.cwiseAbs().maxCoeff() <= settings.tolerance;
  };

  Eigen::VectorXd u = target;
  out.control = u;
  Eigen::VectorXd e = measure(u, out.motion, out.achieved);
  out.plain_error = out.error = e.norm();
  out.errors.push_back(out.error);
  // Broyden's method on F(v) = e(range .* v), v = the control in units of the ranges: J_0 = I
  // (the plain correction), then the rank-one secant update of every trial. A trial that does not
  // shrink |e| by 1% is rejected (the next trial starts from the same control with the updated
  // J, which has learned from it); two rejections in a row end the search.
  Eigen::MatrixXd J = Eigen::MatrixXd::Identity(K, K);
  Motion motion;
  Eigen::VectorXd achieved;
  int rejected = 0;
  for (int k = 0; k < settings.max_iterations && !small(e) && rejected < 2; ++k) {
    Eigen::FullPivLU<Eigen::MatrixXd> lu(J);
    if (!lu.isInvertible()) break;
    Eigen::VectorXd step = -lu.solve(e);  // in units of the ranges (the measured axes)
    Eigen::VectorXd u_next = u;
    u_next.head(K) =
        (u.head(K) + step.cwiseProduct(range.head(K))).cwiseMax(lo.head(K)).cwiseMin(hi.head(K));
    step = (u_next.head(K) - u.head(K)).cwiseQuotient(range.head(K));
    if (step.norm() == 0) break;  // clamped in place: nothing more to try
    Eigen::VectorXd e_next = measure(u_next, motion, achieved);
    const double err = e_next.norm();
    out.errors.push_back(err);
    if (err < out.error) {
      out.error = err;
      out.best = static_cast<int>(out.errors.size()) - 1;
      out.motion = std::move(motion);
      out.achieved = achieved;
      out.control = u_next;
    }
    J += ((e_next - e) - J * step) * step.transpose() / step.squaredNorm();
    if (err < (1 - 0.01) * e.norm()) {
      u = u_next;
      e = e_next;
      rejected = 0;
    } else {
      ++rejected;
    }
  }
  return out;
}

}  // namespace gmi::interp
