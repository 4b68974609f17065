#include "expected_error_text.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "commands.hpp"
#include "gmi/core/error.hpp"
#include "gmi/eval/reliability_tools.hpp"

namespace gmi::cli {

namespace {

std::string fmt_interval(const char* what, const ErrorInterval& e, double coverage,
                         const char* units) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "%s %.3g (%.0f%% interval %.3g to %.3g, %s)", what, e.expected,
                100 * coverage, e.lower, e.upper, units);
  return buf;
}

std::string calibration_line(const char* what, const eval::ErrorCalibration& c, double coverage,
                             bool with_rho) {
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "expected %s error: Spearman %.2f with the measured one, %.0f%% intervals cover "
                "%.0f%% of the %d samples (mean expected %.3g, measured %.3g)",
                what, c.spearman, 100 * coverage, 100 * c.coverage, c.count, c.mean_expected,
                c.mean_actual);
  std::string out = buf;
  if (with_rho) {
    std::snprintf(buf, sizeof buf, "; rho: Spearman %.2f", c.spearman_rho);
    out += buf;
  }
  return out + "\n";
}

}  // namespace

std::string length_units(const Model& model) {
  const auto unit = embedded_length_unit(model.manifest_text(), model.manifest_path());
  return unit && !unit->empty() ? *unit : "file units";
}

std::string expected_error_line(const ErrorModel& em, const ExpectedError& e, Mode mode,
                                const std::string& units) {
  if (!em.available())
    return "expected error: none (a " + std::string(to_string(mode)) +
           " model has no kriging to calibrate on)\n";
  std::string out = "expected error: " + fmt_interval("pose", e.pose, em.coverage(), units.c_str());
  if (!em.has_control()) return out + "\n";
  const char* control_units = em.control_measure() == "control" ? "axes' units" : units.c_str();
  char buf[160];
  if (!std::isfinite(e.control_measured)) {
    out += ", " + fmt_interval(em.control_measure().c_str(), e.control, em.coverage(), control_units);
  } else if (!em.has_unseen_control()) {
    // The extractor sees the whole control: measured, nothing expected.
    std::snprintf(buf, sizeof buf, ", %s %.3g (measured on the motion, %s)",
                  em.control_measure().c_str(), e.control_measured, control_units);
    out += buf;
  } else {
    out += ", " + fmt_interval(em.control_measure().c_str(), e.control, em.coverage(), control_units);
    std::snprintf(buf, sizeof buf, ", measured miss %.3g", e.control_measured);
    out += buf;
  }
  return out + "\n";
}

std::string loo_calibration_text(const LooResult& loo) {
  const Eigen::Index F = static_cast<Eigen::Index>(loo.samples.size());
  Eigen::VectorXd e(F), lo(F), hi(F), a(F), rho(F), ce(F), clo(F), chi(F), ca(F);
  for (Eigen::Index k = 0; k < F; ++k) {
    const LooSample& s = loo.samples[static_cast<std::size_t>(k)];
    e[k] = s.expected.pose.expected;
    lo[k] = s.expected.pose.lower;
    hi[k] = s.expected.pose.upper;
    a[k] = s.pose_error;
    rho[k] = s.rho;
    ce[k] = s.expected.control.expected;
    clo[k] = s.expected.control.lower;
    chi[k] = s.expected.control.upper;
    ca[k] = s.constraint_error;
  }
  const auto pose = eval::error_calibration(e, lo, hi, a, rho);
  if (pose.count == 0) return "expected error: none (the mode has no kriging to calibrate on)\n";
  std::string out = calibration_line("pose", pose, kDefaultErrorCoverage, true);
  const auto control = eval::error_calibration(ce, clo, chi, ca, rho);
  if (control.count > 0 && loo.constraint_measured) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "%s error: measured on each motion (the extractor sees the whole control), mean "
                  "%.3g\n",
                  loo.constraint_measure.c_str(), control.mean_actual);
    out += buf;
  } else if (control.count > 0) {
    out += calibration_line(loo.constraint_measure.c_str(), control, kDefaultErrorCoverage, true);
  }
  return out;
}

std::string expected_error_map(std::shared_ptr<const Model> model, interp::ReliabilityGrid& grid,
                               eval::MapFigureSettings& fs) {
  const ErrorModel& em = model->error_model();
  if (!em.available())
    fail("--expected-error", "a " + std::string(to_string(model->mode())) +
                                 " model has no expected error (no kriging to calibrate on)");
  Synthesizer syn(model);
  Eigen::VectorXd c = grid.spec.fixed;
  for (Eigen::Index j = 0; j < grid.ys.size(); ++j)
    for (Eigen::Index i = 0; i < grid.xs.size(); ++i) {
      c[grid.spec.axis_x] = grid.xs[i];
      c[grid.spec.axis_y] = grid.ys[j];
      // The control's with its seen part measured on the cell's motion, as gmi synth prints it.
      const ExpectedError e = em.has_control() ? em.measured_at(syn, c) : em.at(syn, c);
      grid.rho(j, i) = em.has_control() ? e.control.expected : e.pose.expected;
    }
  const std::string measure = em.has_control() ? em.control_measure() : "pose";
  const bool axes_units = em.has_control() && measure == "control";
  fs.value_title = "Expected " + measure + " error";
  fs.value_label = "expected " + measure + " error, " +
                   (axes_units ? std::string("axes' units") : length_units(*model));
  fs.value_max = std::max(grid.rho.maxCoeff(), 1e-300);
  fs.rho_levels = eval::error_levels(grid.rho);
  return "expected_error";
}

}  // namespace gmi::cli
