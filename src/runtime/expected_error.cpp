#include "gmi/runtime/expected_error.hpp"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <optional>
#include <tuple>

#include "gmi/align/root.hpp"
#include "gmi/core/error.hpp"
#include "gmi/geostat/factored_kriging.hpp"
#include "gmi/runtime/aim.hpp"
#include "gmi/runtime/extract.hpp"

namespace gmi {

namespace {

// The standard normal quantile at p in (0, 1) (Acklam's rational approximation, refined by one
// Halley step: about 1e-15 relative).
double normal_quantile(double p) {
  static const double a[] = {-3.969683028665376e+01, 2.209460984245205e+02, -2.759285104469687e+02,
                             1.383577518672690e+02, -3.066479806614716e+01, 2.506628277459239e+00};
  static const double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                             6.680131188771972e+01, -1.328068155288572e+01};
  static const double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                             -2.549732539343734e+00, 4.374664141464968e+00, 2.938163982698783e+00};
  static const double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                             3.754408661907416e+00};
  double x;
  if (p < 0.02425) {
    const double q = std::sqrt(-2 * std::log(p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  } else if (p > 1 - 0.02425) {
    const double q = std::sqrt(-2 * std::log(1 - p));
    x = -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  } else {
    const double q = p - 0.5, r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1);
  }
  const double e = 0.5 * std::erfc(-x / std::sqrt(2.0)) - p;
  const double u = e * std::sqrt(2 * M_PI) * std::exp(x * x / 2);
  return x - u / (1 + x * u / 2);
}

// Body joints' global positions of a decoded pose, each less the body root's floor position.
void floor_relative(const Skeleton& sk, int body_root, const std::vector<int>& body,
                    const std::vector<Vec3>& global, std::vector<Vec3>& out) {
  const Vec3 up = up_vector(sk.up());
  const Vec3 root = global[static_cast<std::size_t>(body_root)];
  const Vec3 floor = root - root.dot(up) * up;
  out.resize(body.size());
  for (std::size_t k = 0; k < body.size(); ++k)
    out[k] = global[static_cast<std::size_t>(body[k])] - floor;
}

}  // namespace

const char* error_method_name(ErrorMethod m) {
  switch (m) {
    case ErrorMethod::Scaled: return "scaled";
    case ErrorMethod::Conformal: return "conformal";
    case ErrorMethod::Field: return "field";
    case ErrorMethod::FieldConformal: return "field-conformal";
    case ErrorMethod::FieldFitted: return "field-fitted";
    case ErrorMethod::Auto: return "auto";
  }
  return "?";
}

double fitted_error_exponent(const Eigen::Ref<const Eigen::VectorXd>& e,
                             const Eigen::Ref<const Eigen::VectorXd>& s, double fallback) {
  if (e.size() != s.size())
    fail("fitted error exponent", std::to_string(e.size()) + " errors and " +
                                      std::to_string(s.size()) + " deviations");
  double sx = 0, sy = 0;
  int n = 0;
  for (Eigen::Index i = 0; i < e.size(); ++i)
    if (e[i] > 0 && s[i] > 0 && std::isfinite(e[i]) && std::isfinite(s[i])) {
      sx += std::log(s[i]);
      sy += std::log(e[i]);
      ++n;
    }
  if (n < 3) return fallback;
  const double mx = sx / n, my = sy / n;
  double sxx = 0, sxy = 0;
  for (Eigen::Index i = 0; i < e.size(); ++i)
    if (e[i] > 0 && s[i] > 0 && std::isfinite(e[i]) && std::isfinite(s[i])) {
      const double x = std::log(s[i]) - mx, y = std::log(e[i]) - my;
      sxx += x * x;
      sxy += x * y;
    }
  if (!(sxx > 1e-24 * n)) return fallback;
  const double k = sxy / sxx;
  if (!std::isfinite(k)) return fallback;
  return std::clamp(k, kMinFittedErrorExponent, kMaxFittedErrorExponent);
}

double conformal_quantile(std::vector<double> values, double level) {
  if (values.empty()) fail("conformal quantile", "has no values");
  if (!(level > 0 && level < 1))
    fail("conformal quantile level", shortest(level) + " is outside (0, 1)");
  std::sort(values.begin(), values.end());
  const double n = static_cast<double>(values.size());
  // A hair of tolerance so that level (n + 1) = 8 exactly is not taken as 8.000000000000002.
  const double pos = level * (n + 1);
  long k = level >= 0.5 ? static_cast<long>(std::ceil(pos - 1e-9))
                        : static_cast<long>(std::floor(pos + 1e-9));
  k = std::clamp(k, 1L, static_cast<long>(values.size()));
  return values[static_cast<std::size_t>(k - 1)];
}

std::pair<double, double> conformal_interval(std::vector<double> values, double coverage) {
  if (values.empty()) fail("conformal interval", "has no values");
  if (!(coverage > 0 && coverage < 1))
    fail("conformal interval coverage", shortest(coverage) + " is outside (0, 1)");
  std::sort(values.begin(), values.end());
  const long n = static_cast<long>(values.size());
  const long m = static_cast<long>(std::ceil(coverage * static_cast<double>(n + 1) - 1e-9));
  const long i = std::clamp((n + 1 - m) / 2, 1L, n);
  const long j = std::clamp(i + m, i, n);
  return {values[static_cast<std::size_t>(i - 1)], values[static_cast<std::size_t>(j - 1)]};
}

double empirical_quantile(std::vector<double> values, double level) {
  if (values.empty()) fail("empirical quantile", "has no values");
  if (!(level >= 0 && level <= 1))
    fail("empirical quantile level", shortest(level) + " is outside [0, 1]");
  std::sort(values.begin(), values.end());
  const double h = (static_cast<double>(values.size()) - 1) * level;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (h - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

double interpolated_quantile(std::vector<double> values, double level) {
  if (values.empty()) fail("interpolated quantile", "has no values");
  if (!(level >= 0 && level <= 1))
    fail("interpolated quantile level", shortest(level) + " is outside [0, 1]");
  std::sort(values.begin(), values.end());
  const double n = static_cast<double>(values.size());
  const double h = std::clamp(level * (n + 1), 1.0, n) - 1;  // 0-based
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (h - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

ErrorModel::ErrorModel(std::shared_ptr<const Model> model, double coverage, ErrorMethod method,
                       double exponent, ErrorQuantiles quantiles)
    : model_(std::move(model)),
      coverage_(coverage),
      exponent_(exponent),
      pose_exponent_(exponent),
      control_exponent_(exponent),
      method_(method),
      quantiles_(quantiles) {
  if (!(exponent > 0 && exponent <= 4))
    fail("expected error exponent", shortest(exponent) + " is outside (0, 4]");
  if (!(coverage > 0 && coverage < 1))
    fail("expected error coverage", shortest(coverage) + " is outside (0, 1)",
         "use e.g. 0.8 for an 80% interval");
  const Model& m = *model_;
  const int N = m.samples(), T = m.frames(), C = m.channels();
  const Mode mode = m.mode();
  if (mode != Mode::PerPose && mode != Mode::PerElement) return;
  if (N < 3 || T < 1) return;
  if (m.reproduction_errors().size() == N) floor_ = m.reproduction_errors();

  // The samples' pose vectors as the model reproduces them (exactly, at their controls), and the
  // closed-form leave-one-out ones: per kriging group e_i = alpha_i / (K^-1)_ii (Dubrule), the
  // error of predicting sample i from the others with the kernel and the trend held.
  Synthesizer syn(model_);
  syn.set_foot_lock(false);
  std::vector<Eigen::MatrixXd> own(static_cast<std::size_t>(T), Eigen::MatrixXd(C, N));
  std::vector<Eigen::MatrixXd> loo = own;
  Eigen::VectorXd q(C);
  for (int i = 0; i < N; ++i) {
    syn.set_control(m.controls().row(i).transpose());
    for (int t = 0; t < T; ++t) {
      syn.pose_vector(t, q);
      own[static_cast<std::size_t>(t)].col(i) = q;
    }
  }
  const Eigen::MatrixXd& u = m.points();
  Eigen::MatrixXd dist(N, N);
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) dist(i, j) = (u.row(i) - u.row(j)).norm();
  // Leave-one-out weights of the reliability kernel per frame: w_-i,j = -K^-1_ij / K^-1_ii (j != i).
  std::vector<Eigen::MatrixXd> loo_weights(static_cast<std::size_t>(T));
  Eigen::VectorXd pose_var = Eigen::VectorXd::Zero(N);
  Eigen::VectorXd frame_var_at(N);  // the control frame's
  const ExtractorSettings& ex = m.extractor();
  has_control_ = ex.kind != ExtractorKind::Explicit;
  std::optional<int> effector;
  if (ex.kind == ExtractorKind::EndEffector) effector = m.skeleton()->find(ex.joint);
  if (effector && ex.gait_strides == 0 && (ex.frame == 0 || ex.frame == -1))
    control_frame_ = ex.frame == 0 ? 0 : T - 1;
  for (int t = 0; t < T; ++t) {
    const FrameModel& fm = m.frame(t);
    const Eigen::MatrixXd& kinv = fm.k_inverse;
    Eigen::MatrixXd& lt = loo[static_cast<std::size_t>(t)];
    lt = own[static_cast<std::size_t>(t)];
    for (const KernelGroup& g : fm.groups) {
      if (g.kind != KernelGroup::Kind::Kriging || g.trend_exact) continue;
      const Eigen::MatrixXd* inv = &kinv;
      Eigen::MatrixXd group_inv;
      if (!(g.variogram == fm.reliability_variogram)) {
        group_inv = geostat::bordered_inverse(g.variogram, dist);
        inv = &group_inv;
      }
      for (int i = 0; i < N; ++i) {
        const double d = (*inv)(i, i);
        if (!(std::abs(d) > 0) || !std::isfinite(d)) continue;
        lt.block(g.first_channel, i, g.channels, 1) -= g.alpha.row(i).transpose() / d;
      }
    }
    Eigen::MatrixXd& w = loo_weights[static_cast<std::size_t>(t)];
    w.resize(N, N);
    const double unit = fm.reliability_variogram.sill();
    for (int i = 0; i < N; ++i) {
      const double d = kinv(i, i);
      const double var = std::abs(d) > 0 ? fm.reliability_sill / (std::abs(d) * unit) : 0;
      pose_var[i] += var / T;
      if (t == control_frame_) frame_var_at[i] = var;
      for (int j = 0; j < N; ++j) w(i, j) = j == i || !(std::abs(d) > 0) ? 0 : -kinv(i, j) / d;
    }
  }

  // Pose error per sample: body joints, floor position removed, averaged over joints and frames.
  const Skeleton& sk = *m.skeleton();
  const auto J = static_cast<std::size_t>(sk.size());
  const std::vector<int> body = align::body_joints(sk, m.body_root());
  std::vector<Vec3> lt_a(J), lt_b(J), gp_a(J), gp_b(J), fa, fb;
  std::vector<Quat> lr_a(J), lr_b(J);
  pose_.error = Eigen::VectorXd::Zero(N);
  pose_.sd = pose_var.cwiseSqrt();
  control_.error = Eigen::VectorXd::Zero(N);
  control_.sd = control_frame_ >= 0 ? frame_var_at.cwiseSqrt() : pose_.sd;
  for (int i = 0; i < N; ++i) {
    for (int t = 0; t < T; ++t) {
      syn.aligned_pose(t, own[static_cast<std::size_t>(t)].col(i), lt_a.data(), lr_a.data());
      syn.aligned_pose(t, loo[static_cast<std::size_t>(t)].col(i), lt_b.data(), lr_b.data());
      forward_kinematics(sk, lt_a.data(), lr_a.data(), gp_a.data());
      forward_kinematics(sk, lt_b.data(), lr_b.data(), gp_b.data());
      floor_relative(sk, m.body_root(), body, gp_a, fa);
      floor_relative(sk, m.body_root(), body, gp_b, fb);
      double sum = 0;
      for (std::size_t k = 0; k < body.size(); ++k) sum += (fa[k] - fb[k]).norm();
      pose_.error[i] += sum / static_cast<double>(body.size()) / T;
      if (t == control_frame_)
        control_.error[i] = (gp_a[static_cast<std::size_t>(*effector)] -
                             gp_b[static_cast<std::size_t>(*effector)])
                                .norm();
    }
  }
  if (effector) {
    has_unseen_ = true;
    unseen_.error = Eigen::VectorXd::Zero(N);
    unseen_.sd = control_.sd;
  }
  if (has_control_ && (control_frame_ < 0 || effector)) {
    // The whole motion of the leave-one-out pose vectors (timeline, resampling, foot locking),
    // measured as the model's motion at the sample's control is; for an end effector also the
    // part of the error its extractor does not see: the distance between where the two motions
    // put the control's target (control_target: the control's turn and height at each one's
    // reach).
    syn.set_foot_lock(true);
    Eigen::MatrixXd poses(C, T);
    for (int i = 0; i < N; ++i) {
      for (int t = 0; t < T; ++t) poses.col(t) = loo[static_cast<std::size_t>(t)].col(i);
      const Motion held = syn.synthesize_poses(poses);
      const Eigen::VectorXd ci = m.controls().row(i).transpose();
      const Motion at = syn.synthesize(ci);
      if (effector) {
        const std::optional<Vec3> a = control_target(held, ex, m.body_root(), ci);
        const std::optional<Vec3> b = control_target(at, ex, m.body_root(), ci);
        if (a && b) unseen_.error[i] = (*a - *b).norm();
      }
      if (control_frame_ >= 0) continue;
      if (effector) {
        const std::optional<Vec3> a = effector_position(held, ex), b = effector_position(at, ex);
        if (a && b) control_.error[i] = (*a - *b).norm();
      } else {
        const Eigen::VectorXd a = extract_control(held, ex, m.body_root(), "leave-one-out");
        const Eigen::VectorXd b = extract_control(at, ex, m.body_root(), "leave-one-out");
        control_.error[i] = interp::control_difference(ex, a, b).norm();
      }
    }
  }
  control_measure_ = !has_control_ ? "" : effector ? "effector position" : "control";
  pose_exponent_ = pose_method() == ErrorMethod::FieldFitted
                       ? fitted_error_exponent(pose_.error, pose_.sd, exponent_)
                       : exponent_;
  control_exponent_ = control_method() == ErrorMethod::FieldFitted && has_control_
                          ? fitted_error_exponent(control_.error, control_.sd, exponent_)
                          : exponent_;
  // The unseen part takes the whole control error's exponent: its own slope, fitted to the few
  // u_i (the left-out edge samples' reach dominates them), swings from the lower clamp to the
  // upper one between families (experiments/expected_error, Round 4).
  unseen_exponent_ = control_exponent_;
  calibrate(pose_, loo_weights, pose_exponent_, pose_ratio_, pose_.field, pose_plain_,
            pose_field_);
  if (has_unseen_)
    calibrate(unseen_, loo_weights, unseen_exponent_, unseen_ratio_, unseen_.field, unseen_plain_,
              unseen_field_);
  if (has_control_)
    calibrate(control_, loo_weights, control_exponent_, control_ratio_, control_.field,
              control_plain_, control_field_);
  available_ = true;
}

void ErrorModel::calibrate(const ErrorSamples& e, const std::vector<Eigen::MatrixXd>& loo_weights,
                           double exponent, Eigen::VectorXd& ratio, Eigen::VectorXd& field,
                           Scale& plain, Scale& fielded) {
  const Eigen::Index N = e.error.size();
  ratio.resize(N);
  for (Eigen::Index i = 0; i < N; ++i)
    ratio[i] = e.sd[i] > 0 ? e.error[i] / std::pow(e.sd[i], exponent) : 0;
  // g_-i(u_i): the ratio field of the other samples at sample i, spread by their squared
  // leave-one-out weights summed over the frames.
  Eigen::MatrixXd beta = Eigen::MatrixXd::Zero(N, N);
  for (const Eigen::MatrixXd& w : loo_weights) beta += w.cwiseAbs2();
  field.resize(N);
  for (Eigen::Index i = 0; i < N; ++i) {
    const double s = beta.row(i).sum();
    field[i] = s > 0 ? beta.row(i).dot(ratio) / s : ratio.mean();
  }
  const double lo = (1 - coverage_) / 2, hi = 1 - lo;
  // Over the finite values only (a damaged model's overflow gives NaN estimates, never a sort of
  // NaNs).
  auto scale = [&](const Eigen::VectorXd& v) {
    Scale s;
    std::vector<double> values;
    for (Eigen::Index i = 0; i < v.size(); ++i)
      if (std::isfinite(v[i])) values.push_back(v[i]);
    if (values.empty()) {
      s.mean = s.sd = s.lo = s.hi = std::numeric_limits<double>::quiet_NaN();
      return s;
    }
    const double n = static_cast<double>(values.size());
    for (double x : values) s.mean += x / n;
    for (double x : values) s.sd += (x - s.mean) * (x - s.mean);
    s.sd = values.size() > 1 ? std::sqrt(s.sd / (n - 1)) : 0;
    auto quantile = [&](double level) {
      switch (quantiles_) {
        case ErrorQuantiles::Empirical: return empirical_quantile(values, level);
        case ErrorQuantiles::Interpolated: return interpolated_quantile(values, level);
        case ErrorQuantiles::Conformal:
        case ErrorQuantiles::Total: break;
      }
      return conformal_quantile(values, level);
    };
    if (quantiles_ == ErrorQuantiles::Total) {
      std::tie(s.lo, s.hi) = conformal_interval(values, coverage_);
    } else {
      s.lo = quantile(lo);
      s.hi = quantile(hi);
    }
    return s;
  };
  plain = scale(ratio);
  Eigen::VectorXd w(N);
  for (Eigen::Index i = 0; i < N; ++i) w[i] = field[i] > 0 ? ratio[i] / field[i] : 0;
  fielded = scale(w);
}

ErrorMethod ErrorModel::pose_method() const {
  return method_ == ErrorMethod::Auto ? ErrorMethod::Conformal : method_;
}

ErrorMethod ErrorModel::control_method() const {
  return method_ == ErrorMethod::Auto ? ErrorMethod::FieldFitted : method_;
}

ErrorInterval ErrorModel::interval(ErrorMethod method, double coverage, double s, double g,
                                   const Scale& sc) {
  ErrorInterval out;
  const double lo = (1 - coverage) / 2;
  const double z = normal_quantile(1 - lo);
  switch (method) {
    case ErrorMethod::Scaled:
      out.expected = sc.mean * s;
      out.lower = std::max(0.0, (sc.mean - z * sc.sd) * s);
      out.upper = (sc.mean + z * sc.sd) * s;
      break;
    case ErrorMethod::Conformal:
      out.expected = sc.mean * s;
      out.lower = sc.lo * s;
      out.upper = sc.hi * s;
      break;
    case ErrorMethod::Field:
      out.expected = g * s;
      out.lower = std::max(0.0, (sc.mean - z * sc.sd) * g * s);
      out.upper = (sc.mean + z * sc.sd) * g * s;
      break;
    case ErrorMethod::FieldConformal:
    case ErrorMethod::FieldFitted:
      out.expected = g * s;
      out.lower = sc.lo * g * s;
      out.upper = sc.hi * g * s;
      break;
    case ErrorMethod::Auto: break;  // resolved by pose_method, control_method
  }
  return out;
}

ExpectedError ErrorModel::estimate(Synthesizer& syn) const { return estimate(syn.ws_, nullptr); }

ExpectedError ErrorModel::estimate(SynthesisWorkspace& ws) const { return estimate(ws, nullptr); }

ExpectedError ErrorModel::estimate(Synthesizer& syn, const Motion& motion) const {
  return estimate(syn.ws_, &motion);
}

ExpectedError ErrorModel::estimate(SynthesisWorkspace& ws, const Motion& motion) const {
  return estimate(ws, &motion);
}

double ErrorModel::measured_control_error(const Motion& motion,
                                          const Eigen::Ref<const Eigen::VectorXd>& c) const {
  if (!has_control_) return std::numeric_limits<double>::quiet_NaN();
  const Model& m = *model_;
  const ExtractorSettings& ex = m.extractor();
  const Eigen::VectorXd cv = c;
  if (has_unseen_) {  // an end effector
    const std::optional<Vec3> p = effector_position(motion, ex);
    if (!p)
      fail("measured control error", "the motion has " + std::to_string(motion.frames) +
                                         " frames, the extractor measures frame " +
                                         std::to_string(ex.frame));
    const std::optional<Vec3> target = control_target(motion, ex, m.body_root(), cv);
    if (!target) return std::numeric_limits<double>::quiet_NaN();
    return (*p - *target).norm();
  }
  const Eigen::VectorXd achieved = extract_control(motion, ex, m.body_root(), "synthesized motion");
  return interp::control_difference(ex, achieved, cv).norm();
}

ExpectedError ErrorModel::measured_at(Synthesizer& syn,
                                      const Eigen::Ref<const Eigen::VectorXd>& c) const {
  const Motion motion = syn.synthesize(c);
  return estimate(syn, motion);
}

ExpectedError ErrorModel::estimate(SynthesisWorkspace& ws, const Motion* motion) const {
  ExpectedError out;
  if (&ws.model() != model_.get())
    fail("expected error", "the synthesizer is over model '" + printable(ws.model().name()) +
                               "', not over this ErrorModel's '" + printable(model_->name()) + "'",
         "estimate with a synthesizer of the same model");
  if (!available_) return out;
  const Model& m = *model_;
  const int T = m.frames();
  double pose_var = 0, frame_var = 0;
  auto fielded = [](ErrorMethod m) {
    return m == ErrorMethod::Field || m == ErrorMethod::FieldConformal ||
           m == ErrorMethod::FieldFitted;
  };
  const bool pose_field = fielded(pose_method());
  const bool control_field = has_control_ && fielded(control_method());
  const bool field = pose_field || control_field || floor_.size() > 0;
  Eigen::VectorXd& b = ws.err_b_;
  Eigen::VectorXd& beta = ws.err_beta_;
  if (field) beta.setZero();
  for (int t = 0; t < T; ++t) {
    const double v = ws.nu(t) * m.frame(t).reliability_sill;
    pose_var += v / T;
    if (t == control_frame_) frame_var = v;
    if (field) {
      ws.weights(t, b);
      beta += b.cwiseAbs2();
    }
  }
  double g_pose = 0, g_control = 0, g_unseen = 0, floor = 0;
  if (field) {
    const double s = beta.sum();
    if (floor_.size() > 0) floor = s > 0 ? beta.dot(floor_) / s : floor_.mean();
    g_pose = s > 0 ? beta.dot(pose_ratio_) / s : pose_ratio_.mean();
    if (has_control_) g_control = s > 0 ? beta.dot(control_ratio_) / s : control_ratio_.mean();
    if (has_unseen_) g_unseen = s > 0 ? beta.dot(unseen_ratio_) / s : unseen_ratio_.mean();
  }
  out.pose = interval(pose_method(), coverage_, std::pow(pose_var, pose_exponent_ / 2), g_pose,
                      pose_field ? pose_field_ : pose_plain_);
  out.pose.expected += floor;
  out.pose.lower += floor;
  out.pose.upper += floor;
  if (!has_control_) return out;
  const double control_var = control_frame_ >= 0 ? frame_var : pose_var;
  if (!motion) {
    out.control = interval(control_method(), coverage_, std::pow(control_var, control_exponent_ / 2),
                           g_control, control_field ? control_field_ : control_plain_);
    return out;
  }
  // The seen part measured on the motion, the unseen one expected.
  const double seen = measured_control_error(*motion, ws.c_);
  out.control_measured = seen;
  if (!has_unseen_) {
    out.control.expected = out.control.lower = out.control.upper = seen;
    return out;
  }
  const ErrorInterval x =
      interval(control_method(), coverage_, std::pow(control_var, unseen_exponent_ / 2), g_unseen,
               control_field ? unseen_field_ : unseen_plain_);
  auto with_seen = [seen](double v) { return std::sqrt(seen * seen + v * v); };
  out.control.expected = with_seen(x.expected);
  out.control.lower = with_seen(x.lower);
  out.control.upper = with_seen(x.upper);
  return out;
}

ExpectedError ErrorModel::at(Synthesizer& syn, const Eigen::Ref<const Eigen::VectorXd>& c) const {
  syn.set_control(c);
  return estimate(syn);
}

namespace detail {

struct LazyErrorModel {
  std::once_flag once;
  std::unique_ptr<const ErrorModel> model;
};

std::shared_ptr<LazyErrorModel> new_lazy_error_model() {
  return std::make_shared<LazyErrorModel>();
}

}  // namespace detail

const ErrorModel& Model::error_model() const {
  detail::LazyErrorModel& lazy = *lazy_errors_;
  // Not owning: the ErrorModel lives inside this model (an owning pointer would be a cycle).
  std::call_once(lazy.once, [&] {
    lazy.model = std::make_unique<const ErrorModel>(
        std::shared_ptr<const Model>(this, [](const Model*) {}));
  });
  return *lazy.model;
}

}  // namespace gmi
