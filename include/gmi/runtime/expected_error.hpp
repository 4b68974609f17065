#pragma once
// The expected error of a synthesized motion, in the model's units, with an interval
// (docs/method.md, "Expected error"): calibrated on the samples themselves by the closed-form
// leave-one-out (kernels and trend held as the model has them), no ground truth. Built on the
// Model's stored kriging data (dual coefficients, the reliability kernel's inverse) and the
// Synthesizer's public members (pose vectors, weights, nu), so it needs nothing stored beyond
// what a version-5 model holds (version 6 adds the reproduction errors): computing it costs 2N syntheses (the left-out motions and the
// model's own at the samples) and N x T decoded poses, done once per ErrorModel (a few
// milliseconds at N = 26, tens at N = 69).
//
// Two measures:
//   pose: the mean position error of the body joints against a capture at that control, per
//     aligned frame with each pose's body-root floor position removed, averaged over the frames
//     (the aligned-timeline form of gmi::pose_error; file units). A model that holds its
//     reproduction errors (Model::reproduction_errors, version 6: gmi::pose_error of its own
//     motion at each sample against the capture) adds their field f(c) = sum_i beta_i f_i (the
//     squared kriging weights' beta below; f_i at sample i) to the expected error and both ends
//     of the interval: the stages the aligned form does not see (time warp, resampling, foot
//     lock, facing frames).
//   control (a model with an extractor): for an end effector the 3D distance of the effector at its
//     frame from where a capture puts it (file units); otherwise ||c - c_hat|| in the axes' units
//     (the root displacement's floor distance, the footprints' ...), as gmi eval reports it.
//     Given the motion (estimate(ws, motion)), the part of it that the extractor sees is measured
//     on the motion instead of expected: m, the motion's miss of the control asked for (for an end
//     effector its distance from control_target, the control's turn and height at the reach the
//     motion has). What the extractor does not see is expected as below, calibrated on the
//     samples' own unseen part u_i (an end effector's: the distance between where the left-out
//     motion and the sample put the control's target, i.e. their reaches); the control's
//     expected error is then sqrt(m^2 + x^2) for x the unseen part's expected error, its interval
//     sqrt(m^2 + lower^2) .. sqrt(m^2 + upper^2). Every other extractor sees its whole control:
//     the control error is m, measured (expected = lower = upper = m).

#include <Eigen/Core>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "gmi/runtime/model.hpp"
#include "gmi/runtime/synthesizer.hpp"

namespace gmi {

// How the leave-one-out residuals become an expected error and an interval at c. With s(c) the
// kriging standard deviation at c (pose: sqrt(mean_t sill_t nu_t(c)); an end effector: at its
// frame) and r_i = e_i / s_i the samples' standardized leave-one-out errors (e_i the leave-one-out
// error, s_i the kriging standard deviation at sample i without it):
//   Scaled: expected mean(r) s(c); interval s(c) (mean(r) -/+ z sd(r)), z the normal quantile.
//   Conformal: expected mean(r) s(c); interval s(c) [q_lo(r), q_hi(r)], conformal (jackknife+)
//     bounds of the r_i (ErrorQuantiles below: by default conformal_interval, the split-conformal
//     interval of total coverage).
//   Field: the ratio field g(c) = sum_i beta_i(c) r_i, beta_i proportional to sum_t b_ti(c)^2 (the
//     squared kriging weights), so that where the samples' leave-one-out errs more than its
//     variance says the expected error rises; expected g(c) s(c); interval g(c) s(c) (mean(w) -/+ z
//     sd(w)), w_i = r_i / g_-i(u_i) (g without sample i, from its leave-one-out weights).
//   FieldConformal: expected g(c) s(c); interval g(c) s(c) [q_lo(w), q_hi(w)].
//   FieldFitted: FieldConformal with the exponent k fitted to the measure's own samples:
//     fitted_error_exponent(e, s), the log-log slope of the e_i on the s_i clamped to
//     [kMinFittedErrorExponent, kMaxFittedErrorExponent] (the exponent argument is its fallback).
//   Auto (the default): Conformal for the pose, FieldFitted for the control.
// In every method s(c) enters as s(c)^k and r_i = e_i / s_i^k, k the exponent (default 2: the
// error grows as the kriging variance; FieldFitted: the fitted one). Measured on the reaching
// demo and the walks (experiments/expected_error, docs/method.md "Expected error").
enum class ErrorMethod { Scaled, Conformal, Field, FieldConformal, FieldFitted, Auto };
inline constexpr ErrorMethod kDefaultErrorMethod = ErrorMethod::Auto;
inline constexpr double kDefaultErrorExponent = 2;
inline constexpr double kDefaultErrorCoverage = 0.8;
inline constexpr double kMinFittedErrorExponent = 1;
inline constexpr double kMaxFittedErrorExponent = 3;
// "scaled", "conformal", "field", "field-conformal", "field-fitted", "auto".
const char* error_method_name(ErrorMethod m);

// The quantiles of the conformal methods' intervals: Conformal, the split-conformal order
// statistics (conformal_quantile: with 16 samples the 90% one is the largest ratio); Empirical,
// the linearly interpolated sample quantiles (empirical_quantile: Hyndman and Fan's type 7);
// Interpolated, the conformal position level (n + 1) interpolated between the order statistics
// (interpolated_quantile: type 6); Total (the default), the split-conformal interval of total
// coverage level (conformal_interval: with 16 samples at 80% the smallest to the second largest
// ratio, where Conformal's per-tail rule takes the largest and covers 15/17 = 88% on average).
enum class ErrorQuantiles { Conformal, Empirical, Interpolated, Total };
inline constexpr ErrorQuantiles kDefaultErrorQuantiles = ErrorQuantiles::Total;

// ErrorInterval and ExpectedError, what an estimate answers, are in synthesizer.hpp (a synthesis
// job's result carries one).

// The split-conformal quantile of `values` at `level` in (0, 1): the k-th smallest with k =
// ceil(level (n + 1)) for level >= 1/2 and floor(level (n + 1)) below, clamped to 1..n (with n
// exchangeable values, a new one falls at or below the upper quantile, at or above the lower one,
// with probability at least level, resp. 1 - level, when k stays inside 1..n). Throws gmi::Error
// for an empty vector or a level outside (0, 1).
double conformal_quantile(std::vector<double> values, double level);
// The split-conformal interval of total coverage `coverage` in (0, 1): the i-th and (i + m)-th
// smallest of the n values, m = ceil(coverage (n + 1)) ranks apart (with n exchangeable values a
// new one falls between them with probability m / (n + 1) >= coverage), the n + 1 - m ranks left
// out split between the tails with the odd one at the top: i = max(1, floor((n + 1 - m) / 2)),
// i + m clamped to n (too few values: the smallest to the largest). Same errors as
// conformal_quantile.
std::pair<double, double> conformal_interval(std::vector<double> values, double coverage);
// The sample quantile at level in [0, 1], interpolated linearly between the order statistics at
// (n - 1) level (type 7, R's default). Same errors as conformal_quantile.
double empirical_quantile(std::vector<double> values, double level);
// The quantile at the conformal position level (n + 1) (1-based, clamped to 1..n), interpolated
// linearly between the order statistics around it (type 6). Same errors.
double interpolated_quantile(std::vector<double> values, double level);

// The exponent k of e = r s^k fitted to a measure's leave-one-out: the least-squares slope of
// log e_i on log s_i over the samples with e_i > 0 and s_i > 0, clamped to
// [kMinFittedErrorExponent, kMaxFittedErrorExponent]; `fallback` when fewer than 3 samples count
// or their s_i are all equal (no slope). e and s of the same size (else gmi::Error).
double fitted_error_exponent(const Eigen::Ref<const Eigen::VectorXd>& e,
                             const Eigen::Ref<const Eigen::VectorXd>& s, double fallback);

// The closed-form leave-one-out of one measure at the samples.
struct ErrorSamples {
  Eigen::VectorXd error;  // N: e_i, the leave-one-out error (the measure's units)
  Eigen::VectorXd sd;     // N: s_i, the kriging standard deviation at sample i without it
  Eigen::VectorXd field;  // N: g_-i(u_i), the ratio field at sample i without it
};

class ErrorModel {
 public:
  // Calibrates on the model's samples (closed form). coverage: the interval's, in (0, 1). The
  // default one of a model is Model::error_model(), made once and kept with it.
  // A model without kriging (rbf, blend-space, trend) has none: available() is false and every
  // estimate NaN. Throws gmi::Error for a coverage outside (0, 1).
  // exponent: k of the power law e = r s^k (1: the error proportional to the kriging standard
  // deviation; 2: to the variance), > 0; FieldFitted (Auto's control) fits its own and falls
  // back to this one.
  explicit ErrorModel(std::shared_ptr<const Model> model, double coverage = kDefaultErrorCoverage,
                      ErrorMethod method = kDefaultErrorMethod,
                      double exponent = kDefaultErrorExponent,
                      ErrorQuantiles quantiles = kDefaultErrorQuantiles);

  bool available() const { return available_; }
  bool has_control() const { return has_control_; }
  // What the control error measures: "effector position" (an end effector's 3D distance, file
  // units) or "control" (||c - c_hat||, the axes' units); empty without an extractor.
  const std::string& control_measure() const { return control_measure_; }
  double coverage() const { return coverage_; }
  double exponent() const { return exponent_; }
  // The exponent k each measure uses: exponent(), or the fitted one where its method is
  // FieldFitted (Auto: the control's).
  double pose_exponent() const { return pose_exponent_; }
  double control_exponent() const { return control_exponent_; }
  ErrorMethod method() const { return method_; }
  const ErrorSamples& pose_samples() const { return pose_; }
  const ErrorSamples& control_samples() const { return control_; }

  // At syn's current control (after syn.set_control); syn must be over the same model (else
  // gmi::Error). Reads syn's weights and nu (changes nothing else). No allocation. A prediction
  // from the weights alone: control_measured is NaN.
  ExpectedError estimate(Synthesizer& syn) const;
  // The same at the control of the workspace's last synthesis job. No allocation.
  ExpectedError estimate(SynthesisWorkspace& ws) const;
  // The same with the control's seen part measured on `motion`, the motion synthesized at the
  // current control (any placement; gmi::synthesize calls it when
  // SynthesisSettings::expected_error is set): control_measured, and the control's expected
  // error and interval as the header's comment says. Allocates (the measurement).
  ExpectedError estimate(Synthesizer& syn, const Motion& motion) const;
  ExpectedError estimate(SynthesisWorkspace& ws, const Motion& motion) const;
  // set_control(c), then estimate (from the weights alone).
  ExpectedError at(Synthesizer& syn, const Eigen::Ref<const Eigen::VectorXd>& c) const;
  // set_control(c), synthesize (syn's foot lock, placed at the origin), then estimate with that
  // motion.
  ExpectedError measured_at(Synthesizer& syn, const Eigen::Ref<const Eigen::VectorXd>& c) const;
  // The control error of `motion` that the model's extractor sees, against the control c asked
  // for (the header's m): an end effector's distance from control_target, else
  // ||control_difference(c_hat, c)||. NaN without an extractor.
  double measured_control_error(const Motion& motion,
                                const Eigen::Ref<const Eigen::VectorXd>& c) const;
  // Whether the control has a part the extractor does not see (an end effector's reach), and
  // the samples' leave-one-out of that part (error u_i, the control's s_i, its field).
  bool has_unseen_control() const { return has_unseen_; }
  const ErrorSamples& unseen_samples() const { return unseen_; }
  double unseen_exponent() const { return unseen_exponent_; }

 private:
  struct Scale {
    double mean = 0, sd = 0, lo = 0, hi = 0;  // of r (Scaled, Conformal) or w (Field...)
  };
  static ErrorInterval interval(ErrorMethod method, double coverage, double s, double g,
                                const Scale& scale);
  ErrorMethod pose_method() const;
  ErrorMethod control_method() const;
  ExpectedError estimate(SynthesisWorkspace& ws, const Motion* motion) const;
  void calibrate(const ErrorSamples& e, const std::vector<Eigen::MatrixXd>& loo_weights,
                 double exponent, Eigen::VectorXd& ratio, Eigen::VectorXd& field, Scale& plain,
                 Scale& fielded);

  std::shared_ptr<const Model> model_;
  double coverage_ = 0.8;
  double exponent_ = 1;
  double pose_exponent_ = 1, control_exponent_ = 1;
  ErrorMethod method_ = kDefaultErrorMethod;
  ErrorQuantiles quantiles_ = kDefaultErrorQuantiles;
  bool available_ = false;
  bool has_control_ = false;
  std::string control_measure_;
  int control_frame_ = -1;  // aligned frame of the control's sd; -1: RMS over the frames
  Eigen::VectorXd floor_;  // the model's reproduction errors (empty: none)
  bool has_unseen_ = false;  // an end effector (its reach is unseen)
  double unseen_exponent_ = 1;
  ErrorSamples pose_, control_, unseen_;
  Eigen::VectorXd pose_ratio_, control_ratio_, unseen_ratio_;  // r_i
  Scale pose_plain_, pose_field_, control_plain_, control_field_, unseen_plain_, unseen_field_;
};

}  // namespace gmi
