#include "gmi/runtime/kernel_series.hpp"

#include "gmi/core/error.hpp"

namespace gmi::interp {

namespace {
const char* family_name(geostat::ModelType t) {
  switch (t) {
    case geostat::ModelType::spherical:
      return "spherical";
    case geostat::ModelType::stable:
      return "stable";
    case geostat::ModelType::linear:
      return "linear";
  }
  return "?";
}

// Frame t's kernel in the data's units.
geostat::VariogramModel scaled(const FrameModel& fm) {
  geostat::VariogramModel v = fm.reliability_variogram;
  v.theta0 *= fm.reliability_sill;
  v.theta1 *= fm.reliability_sill;
  return v;
}
}  // namespace

void check_frame(const Model& model, int frame) {
  if (frame < 0 || frame >= model.frames())
    fail("frame " + std::to_string(frame),
         "outside the model's aligned frames [0, " + std::to_string(model.frames()) + ")",
         "the model has " + std::to_string(model.frames()) + " aligned frames, 0 to " +
             std::to_string(model.frames() - 1));
}

KernelSeries kernel_series(const Model& model) {
  const int T = model.frames();
  KernelSeries s;
  s.theta0.resize(T);
  s.theta1.resize(T);
  s.theta2.resize(T);
  s.p.resize(T);
  s.sill.resize(T);
  for (int t = 0; t < T; ++t) {
    const geostat::VariogramModel v = scaled(model.frame(t));
    if (t == 0) s.family = family_name(v.type);
    s.theta0[t] = v.theta0;
    s.theta1[t] = v.theta1;
    s.theta2[t] = v.theta2;
    s.p[t] = v.type == geostat::ModelType::stable ? v.p : 0.0;
    s.sill[t] = v.theta0 + v.theta1;
  }
  return s;
}

Eigen::VectorXd fitted_variogram(const Model& model, int frame,
                                 const Eigen::Ref<const Eigen::VectorXd>& h) {
  check_frame(model, frame);
  const geostat::VariogramModel v = scaled(model.frame(frame));
  Eigen::VectorXd out(h.size());
  v.evaluate(h.array(), out.array());
  return out;
}

}  // namespace gmi::interp
