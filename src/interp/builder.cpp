#include "gmi/interp/builder.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>

#include "gmi/align/root.hpp"
#include "gmi/core/error.hpp"
#include "gmi/geostat/cv.hpp"
#include "gmi/geostat/fit.hpp"
#include "gmi/geostat/kriging.hpp"
#include "gmi/geostat/trend.hpp"
#include "gmi/geostat/variogram.hpp"
#include "gmi/runtime/blend_space.hpp"
#include "gmi/interp/delaunay.hpp"
#include "gmi/runtime/extract.hpp"
#include "gmi/interp/pose_kernel.hpp"
#include "gmi/runtime/rbf.hpp"
#include "gmi/runtime/synthesizer.hpp"
#include "gmi/metrics/motion_metrics.hpp"

namespace gmi {

BuildSettings BuildSettings::from(const Manifest& manifest) {
  BuildSettings s;
  s.mode = manifest.mode;
  s.variogram = manifest.variogram;
  s.root_kernel = manifest.root_per_element ? RootKernel::PerElement : RootKernel::Pose;
  const VariogramOptions& v = manifest.variogram;
  s.pairwise_kernel = !v.scalar_kernel && !v.p_from_scalar;
  s.pose_kernel.pool_half_width = v.pool;
  s.pose_kernel.nugget = v.nugget;
  s.pose_kernel.bins = v.bins;
  s.anisotropy = v.anisotropy;
  if (v.pose_trend == "constant") s.pose_trend = PoseTrend::Constant;
  s.choose_pose_trend = v.pose_trend == "auto";
  if (v.p_criterion == "positions") s.p_criterion = PCriterion::Positions;
  if (v.p_criterion == "pose-channels") s.p_criterion = PCriterion::PoseChannels;
  if (v.p_criterion == "scalar") s.p_criterion = PCriterion::Scalar;
  if (!s.pairwise_kernel && s.p_criterion == PCriterion::Control)
    s.p_criterion = PCriterion::PoseChannels;
  return s;
}

namespace {

using geostat::KrigingSystem;
using geostat::VariogramModel;

struct Context {
  const Eigen::MatrixXd& u;  // N x D normalized controls
  const geostat::PairBinning& binning;
  geostat::VariogramShape shape;  // the exponent chosen once
  BuildReport& report;
  Progress& progress;
};

// Fits a model of the chosen shape to the residual vector r; flat residuals give the fitter's flat
// model.
geostat::FitResult fit_scalar(const Context& cx, const Eigen::Ref<const Eigen::VectorXd>& r) {
  geostat::EmpiricalVariogram ev = cx.binning.compute(r);
  geostat::FitResult fit = geostat::fit_variogram(ev, cx.shape);
  if (fit.linear_fallback) ++cx.report.linear_fallbacks;
  return fit;
}

// A kriging system for `model` scaled to unit sill: the weights and predictions are those of the
// fitted model (the bordered system is equivalent up to scaling the Lagrange row), the variance is
// nu = sigma^2 / sill directly, and the matrix is well scaled whatever the values' unit (a sill of
// 1e7 cm^4 next to the border's ones would look singular). A numerically singular one (a smooth
// model with no nugget at close samples) is regularized with a nugget of 1e-6 and counted.
KrigingSystem make_system(const Context& cx, VariogramModel model) {
  ++cx.report.systems;
  const double sill = model.sill();
  if (sill > 0) {
    model.theta0 /= sill;
    model.theta1 /= sill;
  }
  try {
    return KrigingSystem(cx.u, model);
  } catch (const Error&) {
    ++cx.report.nugget_retries;
    model.theta0 += 1e-6;
    return KrigingSystem(cx.u, model);
  }
}

bool residuals_zero(const Eigen::Ref<const Eigen::MatrixXd>& r,
                    const Eigen::Ref<const Eigen::MatrixXd>& values, double tol) {
  const double scale = std::max(1.0, values.cwiseAbs().maxCoeff());
  return r.cwiseAbs().maxCoeff() <= tol * scale;
}

// Channel c kriged on its own (per-element): its residuals' variogram, system and dual
// coefficients. coefs: (D + 1) x C, resid and values: N x C.
KernelGroup channel_group(const Context& cx, int c, const Eigen::MatrixXd& coefs,
                          const Eigen::MatrixXd& resid, const Eigen::MatrixXd& values, double tol) {
  KernelGroup g;
  g.kind = KernelGroup::Kind::Kriging;
  g.first_channel = c;
  g.channels = 1;
  g.trend = coefs.col(c);
  const Eigen::Index N = cx.u.rows();
  if (residuals_zero(resid.col(c), values.col(c), tol)) {
    g.trend_exact = true;
    g.variogram = VariogramModel::from(cx.shape, 0, 1, 1);
    g.alpha = Eigen::MatrixXd::Zero(N + 1, 1);
    return g;
  }
  auto fit = fit_scalar(cx, resid.col(c));
  KrigingSystem sys = make_system(cx, fit.model);
  g.variogram = sys.model();
  g.sill = fit.model.sill();
  g.alpha = sys.dual(resid.col(c));
  return g;
}

// The samples a model is built from (settings.subset of a SampleSet) and the designs every stage
// shares: normalized controls, the trend design and the pair binning.
struct Subset {
  Subset(const SampleSet& s, const BuildSettings& settings, const Eigen::MatrixXd& points)
      : samples(s), rows(settings.subset), u(points), design(u), binning(u, variogram(settings)) {}

  static geostat::VariogramSettings variogram(const BuildSettings& settings) {
    geostat::VariogramSettings vs;
    vs.bins = settings.variogram.bins;
    return vs;
  }
  int size() const { return static_cast<int>(rows.size()); }
  // N x C pose vectors of the subset at aligned frame t.
  Eigen::MatrixXd values(int t) const {
    Eigen::MatrixXd v(size(), samples.channels());
    for (int k = 0; k < size(); ++k) v.row(k) = samples.values[t].row(rows[k]);
    return v;
  }
  // N pose-distance scalars of the subset at aligned frame t.
  Eigen::VectorXd scalar(int t) const {
    Eigen::VectorXd v(size());
    for (int k = 0; k < size(); ++k) v[k] = samples.pose_scalar[t][rows[k]];
    return v;
  }
  // The pairwise kernel's features: per aligned frame, N x 3B positions of the B body joints (the
  // body root and its descendants) in the canonical frame, file units.
  std::vector<Eigen::MatrixXd> body_positions() const {
    if (samples.aligned.size() != static_cast<std::size_t>(samples.size()))
      fail(samples.manifest.path.string(), "the pairwise per-pose kernel needs the aligned motions",
           "prepare the samples with prepare_samples, or use the scalar kernel");
    const std::vector<int> body = align::body_joints(*samples.skeleton, samples.body_root);
    const int T = samples.frames();
    std::vector<Eigen::MatrixXd> f(T, Eigen::MatrixXd(size(), 3 * body.size()));
    for (int k = 0; k < size(); ++k) {
      const Motion& q = samples.aligned[rows[k]];
      for (int t = 0; t < T; ++t) {
        const Eigen::MatrixX3d p = joint_positions(q, t);
        for (std::size_t b = 0; b < body.size(); ++b)
          f[t].block<1, 3>(k, 3 * static_cast<Eigen::Index>(b)) = p.row(body[b]);
      }
    }
    return f;
  }

  const SampleSet& samples;
  const std::vector<int>& rows;  // indices into samples, N
  const Eigen::MatrixXd& u;      // N x D normalized controls
  geostat::TrendDesign design;
  geostat::PairBinning binning;
};

// settings.subset, or every sample when it is empty; checks N >= D + 2.
std::vector<int> subset_rows(const SampleSet& s, const BuildSettings& settings) {
  std::vector<int> rows = settings.subset;
  if (rows.empty())
    for (int i = 0; i < s.size(); ++i) rows.push_back(i);
  const int N = static_cast<int>(rows.size());
  const int D = static_cast<int>(s.controls.cols());
  if (N < D + 2)
    fail(s.manifest.path.string(),
         std::to_string(N) + " samples for " + std::to_string(D) +
             " control axes: need at least D + 2 = " + std::to_string(D + 2));
  if (!(settings.rbf_support > 0 && std::isfinite(settings.rbf_support)))
    fail("build settings", "rbf_support = " + shortest(settings.rbf_support),
         "a positive multiple of the distance to the nearest other sample (gmi's 2)");
  return rows;
}

// The model's per-axis divisors: the samples' scales times the settings' axis factors (D).
Eigen::VectorXd model_scales(const SampleSet& s, const BuildSettings& settings) {
  Eigen::VectorXd scales = s.scales;
  if (settings.axis_factors.empty()) return scales;
  if (settings.axis_factors.size() != static_cast<std::size_t>(scales.size()))
    fail(s.manifest.path.string(), std::to_string(settings.axis_factors.size()) +
                                       " axis factor(s) for " + std::to_string(scales.size()) +
                                       " control axes");
  for (Eigen::Index d = 0; d < scales.size(); ++d) {
    const double f = settings.axis_factors[static_cast<std::size_t>(d)];
    if (!(f > 0) || !std::isfinite(f))
      fail(s.manifest.path.string(), "axis factor " + std::to_string(d) + " must be positive");
    scales[d] *= f;
  }
  return scales;
}

// The subset's normalized control vectors, N x D.
Eigen::MatrixXd normalized_controls(const SampleSet& s, const std::vector<int>& rows,
                                    const BuildSettings& settings) {
  Eigen::MatrixXd c(rows.size(), s.controls.cols());
  for (std::size_t k = 0; k < rows.size(); ++k) c.row(k) = s.controls.row(rows[k]);
  return c.array().rowwise() / model_scales(s, settings).transpose().array();
}

// What the extractor constrains, as a point in space where it has one: an end effector's position
// (file units, canonical frame) at its frame; otherwise the extracted control vector. The end
// effector's turning angle and height leave its distance from the vertical axis free, so its 3D
// position is the stricter judge.
Eigen::VectorXd constraint_point(const Motion& m, const ExtractorSettings& e, int body_root) {
  if (const std::optional<Vec3> p = effector_position(m, e)) return *p;
  return extract_control(m, e, body_root, "leave-one-out");
}

// An explicit family with keyframes (manifest `keyframes`): what it controls is the pose at its
// keyframes (the carrying family: where the hands are at the pick and the put), so that is its
// constraint.
bool builder_keyframe_constraint(const SampleSet& s) {
  return s.manifest.extractor.kind == ExtractorKind::Explicit && !s.keyframes.empty() &&
         !s.keyframes[static_cast<std::size_t>(s.reference)].empty();
}

// Mean over the reference's keyframe frames and the body joints of the squared distance between
// the synthesized aligned pose at control c and sample `row`'s aligned pose (file units^2).
double builder_keyframe_error(const SampleSet& s, Synthesizer& syn, const Eigen::VectorXd& c, int row) {
  const Skeleton& sk = *s.skeleton;
  const auto J = static_cast<std::size_t>(sk.size());
  std::vector<Vec3> lt(J), gp(J);
  std::vector<Quat> lr(J);
  const std::vector<int> body = align::body_joints(sk, s.body_root);
  syn.set_control(c);
  double sse = 0;
  const auto& keys = s.keyframes[static_cast<std::size_t>(s.reference)];
  for (int t : keys) {
    syn.aligned_pose(t, lt.data(), lr.data());
    forward_kinematics(sk, lt.data(), lr.data(), gp.data());
    const Eigen::MatrixX3d truth = joint_positions(s.aligned[static_cast<std::size_t>(row)], t);
    for (int j : body)
      sse += (gp[static_cast<std::size_t>(j)] - truth.row(j).transpose()).squaredNorm() /
             static_cast<double>(body.size() * keys.size());
  }
  return sse;
}

// Root-mean-square leave-one-out error of the extractor's constraint with the candidate shape over
// `folds` (indices into sub.rows): each left out, the model rebuilt from the others, the motion
// synthesized at its control vector and its constraint_point compared with the sample's.
double constraint_loo_error(const Subset& sub, BuildSettings settings,
                            const std::vector<int>& folds, const geostat::VariogramShape& shape) {
  SilentProgress quiet;
  const SampleSet& s = sub.samples;
  settings.variogram.p.fixed = shape;
  settings.reproduction_errors = false;  // models of one fold, thrown away
  double sse = 0;
  for (int x : folds) {
    settings.subset.clear();
    for (int k = 0; k < sub.size(); ++k)
      if (k != x) settings.subset.push_back(sub.rows[k]);
    Synthesizer syn(build_model(s, settings, quiet));
    const Eigen::VectorXd c = s.controls.row(sub.rows[x]).transpose();
    if (builder_keyframe_constraint(s)) {
      sse += builder_keyframe_error(s, syn, c, sub.rows[x]);
      continue;
    }
    const Motion m = syn.synthesize(c);
    sse += (constraint_point(m, s.manifest.extractor, s.body_root) -
            constraint_point(s.clips[sub.rows[x]], s.manifest.extractor, s.body_root))
               .squaredNorm();
  }
  return folds.empty() ? 0 : std::sqrt(sse / static_cast<double>(folds.size()));
}

}  // namespace

// The closed-form leave-one-out (BuildSettings::loo_method; docs/method.md "Choosing
// p"): per candidate the kernels fitted once on all N samples and held fixed, every sample's
// leave-one-out pose vectors at the frames the criterion reads from one factorization per frame,
// then the criterion of constraint_loo_error on them. A named namespace: ModelBuilder holds an
// Engine.
namespace builder_loo {

// A LooSystem for a unit-sill kernel; a numerically singular one is regularized with a nugget of
// 1e-6 as make_system does.
geostat::LooSystem factor(const Eigen::MatrixXd& u, VariogramModel model) {
  try {
    return geostat::LooSystem(u, model);
  } catch (const Error&) {
    model.theta0 += 1e-6;
    return geostat::LooSystem(u, model);
  }
}

// Whether the closed form serves these settings (the pose kernel blends every channel) and N.
bool applies(const BuildSettings& settings, int samples) {
  const bool closed = settings.loo_method == LooMethod::ClosedForm ||
                      (settings.loo_method == LooMethod::Auto && samples >= kLooClosedFormMinSamples);
  return closed && settings.mode == Mode::PerPose &&
         settings.pairwise_kernel && settings.root_kernel == RootKernel::Pose &&
         settings.timing_on_pose;
}

class Engine {
 public:
  Engine(const SampleSet& s, const std::vector<int>& rows) : s_(s), rows_(rows) {}

  // The body joint positions of the samples (the pairwise kernel's features), once.
  const std::vector<Eigen::MatrixXd>& features(const Subset& sub) {
    if (features_.empty()) features_ = sub.body_positions();
    return features_;
  }

  // The normalized controls of the settings' axis factors (N x D).
  Eigen::MatrixXd controls(const BuildSettings& settings) const {
    return normalized_controls(s_, rows_, settings);
  }

  // The model's kernels for this shape (detrended features unless the pose trend is constant).
  std::vector<PoseKernel> kernels(const Subset& sub, const Eigen::MatrixXd& u,
                                  const BuildSettings& settings,
                                  const geostat::VariogramShape& shape) {
    if (!settings.pose_kernels.empty()) return settings.pose_kernels;
    PoseKernelSettings pk = settings.pose_kernel;
    if (settings.pose_trend == PoseTrend::Constant) pk.detrend = false;
    return fit_pose_kernels(variograms(sub, u, settings.axis_factors, pk), shape, pk);
  }

  // The experimental pose variograms of these controls (kept for the last few axis factors and
  // settings: the shape candidates, the trend choice and the final build share them).
  const PoseVariograms& variograms(const Subset& sub, const Eigen::MatrixXd& u,
                                   const std::vector<double>& factors,
                                   const PoseKernelSettings& pk) {
    for (const auto& c : variograms_)
      if (c.factors == factors && c.u == u && c.detrend == pk.detrend && c.bins == pk.bins)
        return c.v;
    if (variograms_.size() >= 4) variograms_.erase(variograms_.begin());
    variograms_.push_back({factors, u, pk.detrend, pk.bins, pose_variograms(u, features(sub), pk)});
    return variograms_.back().v;
  }

  // N x C leave-one-out pose vectors at aligned frame t (kernel: unit sill).
  Eigen::MatrixXd frame(const Eigen::MatrixXd& u, const geostat::TrendDesign& design,
                        const BuildSettings& settings, const VariogramModel& kernel, int t) const {
    Eigen::MatrixXd values(rows_.size(), s_.channels());
    for (std::size_t k = 0; k < rows_.size(); ++k)
      values.row(static_cast<Eigen::Index>(k)) = s_.values[t].row(rows_[k]);
    geostat::LooVariant variant = geostat::LooVariant::two_step_refit;
    // A trend that reproduces the channels exactly stays the model's (and every fold's) estimate.
    if (!residuals_zero(design.residuals(values), values, settings.exact_tolerance)) {
      if (settings.pose_trend == PoseTrend::Constant) variant = geostat::LooVariant::ordinary;
    }
    return values - factor(u, kernel).errors(values, variant);
  }

  // A synthesizer over a model of these samples, to turn pose vectors into poses and motions (its
  // kernels are not used: only the reference, the skeleton and the samples' lengths).
  Synthesizer& decoder(const BuildSettings& settings, const geostat::VariogramShape& shape) {
    if (!decoder_) {
      BuildSettings d = settings;
      d.anisotropy = false;
      d.choose_pose_trend = false;
      d.loo_method = LooMethod::FoldByFold;
      d.variogram.p.fixed = shape;
      d.subset = rows_;
      d.reproduction_errors = false;
      SilentProgress quiet;
      decoder_.emplace(build_model(s_, d, quiet));
    }
    return *decoder_;
  }

  // constraint_loo_error in closed form.
  double constraint_error(const Subset& sub, const BuildSettings& settings,
                          const std::vector<int>& folds, const geostat::VariogramShape& shape) {
    const ExtractorSettings& e = s_.manifest.extractor;
    const Eigen::MatrixXd u = controls(settings);
    const geostat::TrendDesign design(u);
    const std::vector<PoseKernel> k = kernels(sub, u, settings, shape);
    const int T = s_.frames();
    const Skeleton& sk = *s_.skeleton;
    const auto J = static_cast<std::size_t>(sk.size());
    std::vector<Vec3> lt(J), gp(J);
    std::vector<Quat> lr(J);
    if (!pose_decoder_)
      pose_decoder_.emplace(s_.clips[static_cast<std::size_t>(s_.reference)], s_.body_root,
                            s_.rotation_joints);
    auto pose_at = [&](int t, const Eigen::Ref<const Eigen::VectorXd>& q) {
      pose_decoder_->decode(t, q, lt.data(), lr.data());
      forward_kinematics(sk, lt.data(), lr.data(), gp.data());
    };
    double sse = 0;
    if (builder_keyframe_constraint(s_)) {
      // builder_keyframe_error on the leave-one-out poses at the reference's keyframes.
      const auto& keys = s_.keyframes[static_cast<std::size_t>(s_.reference)];
      const std::vector<int> body = align::body_joints(sk, s_.body_root);
      for (int t : keys) {
        const Eigen::MatrixXd q = frame(u, design, settings, k[t].model, t);
        for (int x : folds) {
          pose_at(t, q.row(x).transpose());
          const Eigen::MatrixX3d truth =
              joint_positions(s_.aligned[static_cast<std::size_t>(rows_[x])], t);
          for (int j : body)
            sse += (gp[static_cast<std::size_t>(j)] - truth.row(j).transpose()).squaredNorm() /
                   static_cast<double>(body.size() * keys.size());
        }
      }
      return folds.empty() ? 0 : std::sqrt(sse / static_cast<double>(folds.size()));
    }
    // An end effector at the first or last frame of a motion without foot locking: the output's
    // first and last frames are aligned frames 0 and T - 1 exactly, so that frame alone.
    std::optional<int> joint;
    if (e.kind == ExtractorKind::EndEffector && e.gait_strides == 0 &&
        (e.frame == 0 || e.frame == -1))
      joint = sk.find(e.joint);
    if (joint) {
      const int t = e.frame == 0 ? 0 : T - 1;
      const Eigen::MatrixXd q = frame(u, design, settings, k[t].model, t);
      for (int x : folds) {
        pose_at(t, q.row(x).transpose());
        sse += (gp[static_cast<std::size_t>(*joint)] -
                constraint_point(s_.clips[rows_[x]], e, s_.body_root))
                   .squaredNorm();
      }
      return folds.empty() ? 0 : std::sqrt(sse / static_cast<double>(folds.size()));
    }
    // Otherwise the whole motion of each fold's pose vectors.
    Synthesizer& syn = decoder(settings, shape);
    std::vector<Eigen::MatrixXd> q(T);
    for (int t = 0; t < T; ++t) q[t] = frame(u, design, settings, k[t].model, t);
    Eigen::MatrixXd poses(s_.channels(), T);
    for (int x : folds) {
      for (int t = 0; t < T; ++t) poses.col(t) = q[t].row(x).transpose();
      const Motion m = syn.synthesize_poses(poses);
      sse += (constraint_point(m, e, s_.body_root) -
              constraint_point(s_.clips[rows_[x]], e, s_.body_root))
                 .squaredNorm();
    }
    return folds.empty() ? 0 : std::sqrt(sse / static_cast<double>(folds.size()));
  }

 private:
  const SampleSet& s_;
  std::vector<int> rows_;
  std::vector<Eigen::MatrixXd> features_;
  std::optional<Synthesizer> decoder_;
  std::optional<PoseDecoder> pose_decoder_;
  struct CachedVariograms {
    std::vector<double> factors;
    Eigen::MatrixXd u;
    bool detrend;
    int bins;
    PoseVariograms v;
  };
  std::vector<CachedVariograms> variograms_;
};

}  // namespace builder_loo

namespace {

// The constraint's leave-one-out score of a shape: closed form when it applies (engine given),
// else fold by fold.
double constraint_loo(builder_loo::Engine& engine, const Subset& sub, const BuildSettings& settings,
                      const std::vector<int>& folds, const geostat::VariogramShape& shape) {
  if (builder_loo::applies(settings, sub.size())) {
    try {
      return engine.constraint_error(sub, settings, folds, shape);
    } catch (const Error&) {
      // A fold the closed form cannot take (a trend design that loses rank): fold by fold.
    }
  }
  return constraint_loo_error(sub, settings, folds, shape);
}

// The shape for the pairwise kernel (PCriterion::Control and Positions; see builder.hpp).
geostat::VariogramShape choose_p_pairwise(const Subset& sub, const BuildSettings& settings,
                                          BuildReport* report, builder_loo::Engine& engine) {
  const int N = sub.size();
  const auto& candidates = settings.variogram.p_candidates;
  std::vector<bool> inside(N, true);
  std::vector<int> folds;
  for (int k = 0; k < N; ++k)
    if (inside[k]) folds.push_back(k);
  std::vector<double> score(candidates.size());
  bool informative = false;
  if (settings.p_criterion == PCriterion::Control &&
      (sub.samples.manifest.extractor.kind != ExtractorKind::Explicit ||
       builder_keyframe_constraint(sub.samples))) {
    for (std::size_t k = 0; k < candidates.size(); ++k)
      score[k] = constraint_loo(engine, sub, settings, folds, candidates[k]);
    const double best = *std::min_element(score.begin(), score.end());
    const double worst = *std::max_element(score.begin(), score.end());
    // Uninformative: within 1% of each other, or all below 1e-6 of the axes' scales (e.g. a root
    // displacement that the linear trend reproduces exactly).
    informative = worst > 1.01 * best + 1e-6 * sub.samples.scales.mean();
  }
  if (!informative) {
    const auto& features = engine.features(sub);
    const PoseVariograms& v =
        engine.variograms(sub, sub.u, settings.axis_factors, settings.pose_kernel);
    for (std::size_t k = 0; k < candidates.size(); ++k)
      score[k] = loo_feature_error(sub.u, features,
                                   fit_pose_kernels(v, candidates[k], settings.pose_kernel),
                                   inside, settings.loo_method == LooMethod::FoldByFold);
  }
  if (report) {
    report->p_scores.clear();
    report->p_criterion = informative ? "constraint" : "positions";
    for (std::size_t k = 0; k < candidates.size(); ++k)
      report->p_scores.emplace_back(candidates[k], score[k]);
  }
  return candidates[std::min_element(score.begin(), score.end()) - score.begin()];
}

// Anisotropy (docs/method.md "Anisotropy"): axis factors and shape chosen together by the
// constraint's leave-one-out. Every axis but one is searched, one at a time (coordinate descent,
// one pass) among settings.anisotropy_candidates, every shape candidate (or the fixed one) for
// each; the one kept at its factor (scaling every axis alike only rescales the range, which the
// kernel fit absorbs) is the last axis, or with declared axes (a style) the last measured one, so
// that a declared axis's scale is searched. Returns nullopt when the scores cannot tell the
// choices apart (within 1%, as for p alone); with declared axes the search then runs again on
// the body joint positions' leave-one-out (the criterion p falls back to), since the constraint
// (the extractor's measure) says nothing of an axis it does not measure.
struct AnisotropyChoice {
  std::vector<double> factors;
  geostat::VariogramShape shape;
  double score = 0;
  std::string criterion = "constraint";
};
std::optional<AnisotropyChoice> choose_anisotropy(const Subset& sub, BuildSettings settings,
                                                  builder_loo::Engine& engine,
                                                  BuildReport& report) {
  const int D = static_cast<int>(sub.samples.controls.cols());
  const int measured = sub.samples.manifest.measured();
  const bool declared = measured < D;
  const int keep = declared && measured >= 1 ? measured - 1 : D - 1;
  settings.anisotropy = false;
  const std::vector<double> start =
      settings.axis_factors.empty() ? std::vector<double>(D, 1.0) : settings.axis_factors;
  std::vector<geostat::VariogramShape> shapes = settings.variogram.p_candidates;
  if (settings.variogram.p.fixed) shapes = {*settings.variogram.p.fixed};
  std::vector<int> folds(sub.size());
  for (int k = 0; k < sub.size(); ++k) folds[k] = k;
  // The body joint positions' leave-one-out of one trial (choose_p_pairwise's fallback).
  auto positions = [&](const BuildSettings& trial, const geostat::VariogramShape& shape) {
    const Eigen::MatrixXd u = engine.controls(trial);
    PoseKernelSettings pk = trial.pose_kernel;
    if (trial.pose_trend == PoseTrend::Constant) pk.detrend = false;
    const auto& v = engine.variograms(sub, u, trial.axis_factors, pk);
    return loo_feature_error(u, engine.features(sub), fit_pose_kernels(v, shape, pk), {},
                             trial.loo_method == LooMethod::FoldByFold);
  };
  for (const std::string criterion : {"constraint", "positions"}) {
    if (criterion == "positions" && !declared) break;
    std::vector<double> factors = start;
    AnisotropyChoice best;
    best.criterion = criterion;
    best.score = std::numeric_limits<double>::infinity();
    double worst = 0;
    for (int d = 0; d < D; ++d) {
      if (d == keep) continue;
      std::vector<double> chosen = factors;
      for (double f : settings.anisotropy_candidates) {
        std::vector<double> trial = factors;
        trial[static_cast<std::size_t>(d)] *= f;
        settings.axis_factors = trial;
        for (const geostat::VariogramShape& shape : shapes) {
          const double score = criterion == "constraint"
                                   ? constraint_loo(engine, sub, settings, folds, shape)
                                   : positions(settings, shape);
          report.anisotropy_scores.emplace_back(trial, shape, score);
          worst = std::max(worst, score);
          if (score < best.score)
            best.factors = trial, best.shape = shape, best.score = score, chosen = trial;
        }
      }
      factors = chosen;
    }
    if (worst > 1.01 * best.score + 1e-6 * sub.samples.scales.mean()) return best;
  }
  return std::nullopt;
}

// The shape: fixed, or chosen by leave-one-out (PCriterion; the wave-1 criteria at the
// representative frame: largest residual variance of the pose-distance scalar unless the settings
// name a frame).
geostat::VariogramShape choose_p(const Subset& sub, const BuildSettings& settings,
                                 BuildReport* report = nullptr,
                                 builder_loo::Engine* engine = nullptr) {
  if (settings.variogram.p.fixed) return *settings.variogram.p.fixed;
  // Leave-one-out builds every fold from N - 1 samples, which need D + 2 of their own.
  const int N = sub.size(), D = static_cast<int>(sub.u.cols());
  if (N - 1 < D + 2)
    fail(sub.samples.manifest.path.string(),
         "p = auto is chosen by leave-one-out, whose folds are built from N - 1 = " +
             std::to_string(N - 1) + " of the " + std::to_string(N) + " samples; " +
             std::to_string(D) + " control axes need at least D + 2 = " + std::to_string(D + 2),
         "give at least D + 3 = " + std::to_string(D + 3) +
             " clips, or fix the exponent ([variogram] p = 1.5, or --p 1.5)");
  if (settings.variogram.representative_frame >= sub.samples.frames())
    fail(sub.samples.manifest.path.string(),
         "[variogram] representative_frame = " +
             std::to_string(settings.variogram.representative_frame) +
             " is not an aligned frame (the model has " + std::to_string(sub.samples.frames()) +
             ")",
         "use 0 to " + std::to_string(sub.samples.frames() - 1) + ", or leave it out");
  // The pairwise criteria judge the per-pose kernel; the other modes keep the wave-1 criterion.
  if (settings.mode == Mode::PerPose && settings.pairwise_kernel &&
      (settings.p_criterion == PCriterion::Control ||
       settings.p_criterion == PCriterion::Positions))
  {
    std::optional<builder_loo::Engine> own;
    if (!engine) engine = &own.emplace(sub.samples, sub.rows);
    return choose_p_pairwise(sub, settings, report, *engine);
  }
  const int T = sub.samples.frames();
  const PoseLayout layout = sub.samples.layout();
  int rep = settings.variogram.representative_frame;
  if (rep < 0) {
    double best = -1;
    for (int t = 0; t < T; ++t) {
      double v = sub.design.residuals(sub.scalar(t)).squaredNorm();
      if (v > best) best = v, rep = t;
    }
  }
  if (settings.p_criterion == PCriterion::Scalar) {
    geostat::PSelectionSettings ps;
    ps.candidates = settings.variogram.p_candidates;
    ps.variogram = Subset::variogram(settings);
    auto sel = geostat::select_p(sub.u, sub.scalar(rep), ps);
    return sel.candidates[sel.best];
  }
  // Leave-one-out of what the kernel predicts: every rotation channel at the representative
  // frame, blended with the kernel fitted to the pose-distance scalar's residuals there (trend
  // refitted per fold). The smallest summed squared error (radians^2) wins. (Summing over 16
  // frames spread over the motion instead picked p = 1 on the Bandai walks, whose foot
  // sliding was then 2.35 cm per contact against 1.91 with this choice, p = 1.5.)
  const Eigen::MatrixXd values = sub.values(rep);
  const geostat::EmpiricalVariogram ev = sub.binning.compute(sub.design.residuals(sub.scalar(rep)));
  double best = std::numeric_limits<double>::infinity();
  geostat::VariogramShape chosen = settings.variogram.p_candidates.front();
  for (const geostat::VariogramShape& shape : settings.variogram.p_candidates) {
    try {
      geostat::VariogramModel model = geostat::fit_variogram(ev, shape).model;
      const double sill = model.sill();
      if (sill > 0) model.theta0 /= sill, model.theta1 /= sill;
      // Every channel from one factorization (an all-zero channel adds nothing).
      const Eigen::MatrixXd e =
          geostat::LooSystem(sub.u, model)
              .errors(values.middleCols(layout.first_rotation(), layout.rotation_channels()),
                      geostat::LooVariant::two_step_refit);
      const double sse = e.squaredNorm();
      if (sse < best) best = sse, chosen = shape;
    } catch (const Error&) {
      // A candidate whose folds are numerically singular is not chosen.
    }
  }
  return chosen;
}

}  // namespace

geostat::VariogramShape choose_p(const SampleSet& samples, const BuildSettings& settings) {
  const std::vector<int> rows = subset_rows(samples, settings);
  const Eigen::MatrixXd u = normalized_controls(samples, rows, settings);
  BuildSettings all = settings;
  all.subset = rows;
  return choose_p(Subset(samples, all, u), all);
}

std::vector<Eigen::MatrixXd> loo_pose_vectors(const SampleSet& samples,
                                              const BuildSettings& settings,
                                              const geostat::VariogramShape& shape) {
  BuildSettings all = settings;
  all.loo_method = LooMethod::ClosedForm;
  if (!builder_loo::applies(all, samples.size()))
    fail("leave-one-out pose vectors",
         "need the per-pose mode with the pairwise kernel, the root and dA on the pose kernel");
  all.subset = subset_rows(samples, settings);
  const Eigen::MatrixXd u = normalized_controls(samples, all.subset, all);
  const Subset sub(samples, all, u);
  builder_loo::Engine engine(samples, all.subset);
  const std::vector<PoseKernel> k = engine.kernels(sub, u, all, shape);
  std::vector<Eigen::MatrixXd> out(static_cast<std::size_t>(samples.frames()));
  for (int t = 0; t < samples.frames(); ++t)
    out[static_cast<std::size_t>(t)] = engine.frame(u, sub.design, all, k[t].model, t);
  return out;
}

// Assembles a Model from a SampleSet: the one writer of a Model besides the loader.
class ModelBuilder {
 public:
  ModelBuilder(const SampleSet& s, const BuildSettings& settings, Progress& progress)
      : s_(s), settings_(settings), progress_(progress), rows_(subset_rows(s, settings)) {}

  std::shared_ptr<const Model> build(BuildReport* report_out) {
    const auto loo_start = std::chrono::steady_clock::now();
    if (settings_.anisotropy) choose_axis_factors();
    if (settings_.choose_pose_trend) choose_trend();
    report_.pose_trend = settings_.pose_trend;
    report_.axis_factors.assign(s_.controls.cols(), 1.0);
    if (!settings_.axis_factors.empty()) report_.axis_factors = settings_.axis_factors;
    set_up_controls();
    BuildSettings subset_settings = settings_;
    subset_settings.subset = rows_;
    const Subset sub(s_, subset_settings, m_->points_);
    const auto p_start = std::chrono::steady_clock::now();
    m_->shape_ = choose_p(sub, settings_, &report_, &engine_);
    const auto p_end = std::chrono::steady_clock::now();
    report_.p_seconds = std::chrono::duration<double>(p_end - p_start).count();
    report_.loo_seconds = std::chrono::duration<double>(p_end - loo_start).count();
    report_.shape = m_->shape_;
    set_up_rbf(sub.u);
    // blend-space: the Delaunay simplices of the normalized controls, once.
    if (settings_.mode == Mode::BlendSpace) m_->blend_simplices_ = delaunay_simplices(sub.u);
    const int T = s_.frames();
    Context cx{sub.u, sub.binning, m_->shape_, report_, progress_};
    // The kernels' time (report_.seconds): the pairwise pose kernels' fit and the per-frame stage.
    auto start = std::chrono::steady_clock::now();
    if (settings_.mode == Mode::PerPose && settings_.pairwise_kernel) {
      PoseKernelSettings pk = settings_.pose_kernel;
      if (settings_.pose_trend == PoseTrend::Constant) pk.detrend = false;
      if (!settings_.pose_kernels.empty()) {
        if (settings_.pose_kernels.size() != static_cast<std::size_t>(s_.frames()))
          fail(s_.manifest.path.string(), std::to_string(settings_.pose_kernels.size()) +
                                              " pose kernels given for " +
                                              std::to_string(s_.frames()) + " aligned frames");
        pose_kernels_ = settings_.pose_kernels;
      } else {
        pose_kernels_ = fit_pose_kernels(
            engine_.variograms(sub, sub.u, settings_.axis_factors, pk), m_->shape_, pk);
      }
    }
    progress_.stage(std::string("fitting ") + std::string(to_string(settings_.mode)) + " kernels",
                    T);
    m_->frame_models_.resize(T);
    for (int t = 0; t < T; ++t) {
      m_->frame_models_[t] = fit_frame(cx, sub, t);
      progress_.step(t + 1);
    }
    report_.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    progress_.finish(std::to_string(T) + " frames, p = " + m_->shape_.name() + ", " +
                     std::to_string(report_.systems) + " kriging systems");
    if (report_.linear_fallbacks)
      progress_.warn(std::to_string(report_.linear_fallbacks) +
                     " variogram(s) had fewer than 2 non-empty bins: fell back to a linear model");
    if (report_.nugget_retries)
      progress_.warn(std::to_string(report_.nugget_retries) +
                     " kriging system(s) were numerically singular: regularized with a nugget of "
                     "1e-6 of the sill");
    m_->finish();  // the frames' factored systems and the length bound
    measure_reproduction();
    if (report_out) *report_out = report_;
    return m_;
  }

 private:
  // Model::reproduction_errors: the pose error of the model's own motion at each sample's
  // control (foot lock on, as gmi synth synthesizes) against that sample's capture, for the modes
  // with an expected error. Left empty when the samples cannot be synthesized (the model's
  // length fault, which synthesis reports).
  // Sample sets made in memory without their captures (or with clips of another skeleton) have
  // nothing to measure against: left empty too.
  void measure_reproduction() {
    if (!settings_.reproduction_errors) return;
    if (m_->mode_ != Mode::PerPose && m_->mode_ != Mode::PerElement) return;
    if (!m_->length_fault_.empty()) return;
    const int N = static_cast<int>(rows_.size());
    for (int j = 0; j < N; ++j) {
      const auto i = static_cast<std::size_t>(rows_[j]);
      if (i >= s_.clips.size() || s_.clips[i].frames < 1 || !s_.clips[i].skeleton ||
          s_.clips[i].joints() != m_->skeleton_->size())
        return;
    }
    Synthesizer syn(m_);
    PoseErrorSettings pes;
    pes.gait_strides = gait_strides_of(s_.manifest.alignment);
    Eigen::VectorXd e(N);
    for (int j = 0; j < N; ++j)
      e[j] = pose_error(syn.synthesize(m_->controls_.row(j).transpose()),
                        s_.clips[static_cast<std::size_t>(rows_[j])], s_.body_root, pes);
    m_->reproduction_errors_ = std::move(e);
  }

  // settings_.anisotropy: the axis factors and (when auto) the shape by the constraint's
  // leave-one-out, for per-pose models with the pairwise kernel and a measurable constraint.
  void choose_axis_factors() {
    settings_.anisotropy = false;
    if (settings_.mode != Mode::PerPose || !settings_.pairwise_kernel ||
        s_.manifest.extractor.kind == ExtractorKind::Explicit || s_.controls.cols() < 2)
      return;
    BuildSettings all = settings_;
    all.subset = rows_;
    const Eigen::MatrixXd u = normalized_controls(s_, rows_, settings_);
    progress_.stage("choosing the axis scales by leave-one-out", 0);
    const std::optional<AnisotropyChoice> c =
        choose_anisotropy(Subset(s_, all, u), all, engine_, report_);
    if (!c) {
      progress_.finish("the leave-one-out cannot tell them apart: isotropic");
      return;
    }
    settings_.axis_factors = c->factors;
    settings_.variogram.p.fixed = c->shape;
    report_.anisotropy_score = c->score;
    report_.p_criterion = c->criterion + " (with the axis scales)";
    std::string text;
    for (double f : c->factors) text += (text.empty() ? "" : ", ") + std::to_string(f);
    progress_.finish("axis factors " + text + ", p = " + c->shape.name());
  }

  // settings_.choose_pose_trend: two-step or constant, with the shape when it is auto, by the
  // constraint's leave-one-out over every sample (docs/method.md "The pose trend").
  void choose_trend() {
    settings_.choose_pose_trend = false;
    if (settings_.mode != Mode::PerPose || !settings_.pairwise_kernel ||
        settings_.p_criterion != PCriterion::Control ||
        (s_.manifest.extractor.kind == ExtractorKind::Explicit &&
         !builder_keyframe_constraint(s_)))
      return;
    BuildSettings all = settings_;
    all.subset = rows_;
    const Eigen::MatrixXd u = normalized_controls(s_, rows_, settings_);
    const Subset sub(s_, all, u);
    std::vector<geostat::VariogramShape> shapes = settings_.variogram.p_candidates;
    if (settings_.variogram.p.fixed) shapes = {*settings_.variogram.p.fixed};
    std::vector<int> folds(sub.size());
    for (int k = 0; k < sub.size(); ++k) folds[k] = k;
    progress_.stage("choosing the pose trend by leave-one-out", 0);
    double best = std::numeric_limits<double>::infinity(), worst = 0;
    PoseTrend trend = settings_.pose_trend;
    geostat::VariogramShape shape = shapes.front();
    for (PoseTrend t : {PoseTrend::TwoStep, PoseTrend::Constant}) {
      all.pose_trend = t;
      for (const geostat::VariogramShape& sh : shapes) {
        const double score = constraint_loo(engine_, sub, all, folds, sh);
        report_.trend_scores.emplace_back(t, sh, score);
        worst = std::max(worst, score);
        if (score < best) best = score, trend = t, shape = sh;
      }
    }
    if (!(worst > 1.01 * best + 1e-6 * s_.scales.mean())) {
      progress_.finish("the leave-one-out cannot tell them apart: keeping the trend");
      return;
    }
    settings_.pose_trend = trend;
    settings_.variogram.p.fixed = shape;
    report_.p_criterion = "constraint (with the pose trend)";
    progress_.finish(std::string("pose trend ") +
                     (trend == PoseTrend::Constant ? "constant" : "two-step") +
                     ", p = " + shape.name());
  }

  // Provenance, control space, skeleton and reference motion.
  void set_up_controls() {
    Model& m = *m_;
    const int N = static_cast<int>(rows_.size());
    const int D = static_cast<int>(s_.controls.cols());
    m.name_ = s_.manifest.name;
    m.manifest_text_ = s_.manifest.text;
    if (!s_.manifest.path.empty())
      m.manifest_path_ = std::filesystem::absolute(s_.manifest.path).lexically_normal().string();
    m.mode_ = settings_.mode;
    m.extractor_ = s_.manifest.extractor;
    m.axes_ = s_.manifest.axes;
    m.units_ = s_.manifest.units;
    m.controls_.resize(N, D);
    for (int k = 0; k < N; ++k) {
      m.sample_names_.push_back(s_.names[rows_[k]]);
      m.controls_.row(k) = s_.controls.row(rows_[k]);
    }
    m.scales_ = model_scales(s_, settings_);
    m.lower_ = m.controls_.colwise().minCoeff().transpose();
    m.upper_ = m.controls_.colwise().maxCoeff().transpose();
    // The reference stays the SampleSet's (all samples are aligned to it); when it is left out of
    // the subset, the model keeps its timeline and rotation frame but not its values.
    m.reference_ = 0;
    for (int k = 0; k < N; ++k)
      if (rows_[k] == s_.reference) m.reference_ = k;
    m.skeleton_ = s_.skeleton;
    m.body_root_ = s_.body_root;
    m.rotation_joints_ = s_.rotation_joints;
    m.reference_motion_ = s_.clips[s_.reference];
    m.frame_time_ = m.reference_motion_.frame_time;
    m.finish();
  }

  // RBF support radii (Rose et al.): rbf_support (2) times the distance to the nearest other
  // sample; in rbf mode the factored N x N basis matrix.
  void set_up_rbf(const Eigen::MatrixXd& u) {
    const int N = static_cast<int>(u.rows());
    Eigen::VectorXd& radius = m_->rbf_radius_;
    radius.resize(N);
    for (int i = 0; i < N; ++i) {
      double nearest = std::numeric_limits<double>::infinity();
      for (int j = 0; j < N; ++j)
        if (j != i) nearest = std::min(nearest, (u.row(i) - u.row(j)).norm());
      radius[i] = settings_.rbf_support * nearest;
    }
    if (settings_.mode == Mode::Rbf) {
      Eigen::MatrixXd phi(N, N);
      for (int i = 0; i < N; ++i)
        for (int j = 0; j < N; ++j) phi(i, j) = rbf_basis((u.row(i) - u.row(j)).norm(), radius[j]);
      rbf_lu_.compute(phi);
    }
  }

  // Aligned frame t: the trend of every channel, the reliability kernel and the mode's kernels.
  FrameModel fit_frame(const Context& cx, const Subset& sub, int t) {
    const int N = sub.size();
    const int D = static_cast<int>(sub.u.cols());
    const PoseLayout layout = s_.layout();
    const int C = layout.channels();
    const double tol = settings_.exact_tolerance;
    FrameModel fm;
    const Eigen::MatrixXd values = sub.values(t);
    Eigen::MatrixXd coefs(D + 1, C), resid(N, C);
    sub.design.fit(values, coefs, resid);

    // The reliability kernel: the pose-distance variogram, in every mode.
    const bool pairwise = !pose_kernels_.empty();
    const VariogramModel rel_model =
        pairwise ? pose_kernels_[t].model
                 : fit_scalar(cx, sub.design.residuals(sub.scalar(t))).model;
    KrigingSystem rel = make_system(cx, rel_model);
    fm.reliability_variogram = rel.model();
    fm.reliability_sill = pairwise ? pose_kernels_[t].sill : rel_model.sill();
    fm.k_inverse = rel.inverse();
    fm.reliability_kriging = geostat::FactoredKriging(rel);

    switch (settings_.mode) {
      case Mode::PerPose: {
        // The pose kernel blends the rotations, and the root variables too unless the paper's
        // per-element root is asked for; dA is always kriged per-element.
        const bool root_on_pose = settings_.root_kernel == RootKernel::Pose;
        if (!root_on_pose)
          for (int c = 0; c < PoseLayout::kRootChannels; ++c)
            fm.groups.push_back(channel_group(cx, c, coefs, resid, values, tol));
        const int first = root_on_pose ? 0 : layout.first_rotation();
        const bool timing_on_pose = settings_.timing_on_pose;
        const int count = layout.timing() - first + (timing_on_pose ? 1 : 0);
        KernelGroup g;
        g.kind = KernelGroup::Kind::Kriging;
        g.first_channel = first;
        g.channels = count;
        g.trend = coefs.middleCols(first, count);
        g.variogram = rel.model();
        g.sill = fm.reliability_sill;
        if (residuals_zero(resid.middleCols(first, count), values.middleCols(first, count), tol)) {
          g.trend_exact = true;
          g.alpha = Eigen::MatrixXd::Zero(N + 1, count);
        } else if (settings_.pose_trend == PoseTrend::Constant) {
          // Ordinary kriging of the values: no trend, the constant mean in the system's border.
          g.trend.setZero();
          g.alpha = rel.dual(values.middleCols(first, count));
        } else {
          g.alpha = rel.dual(resid.middleCols(first, count));
        }
        fm.groups.push_back(std::move(g));
        if (!timing_on_pose)
          fm.groups.push_back(channel_group(cx, layout.timing(), coefs, resid, values, tol));
        break;
      }
      case Mode::PerElement:
        for (int c = 0; c < C; ++c)
          fm.groups.push_back(channel_group(cx, c, coefs, resid, values, tol));
        break;
      case Mode::Trend: {
        // Baseline: the frame's linear trend of every channel, nothing kriged.
        KernelGroup g;
        g.kind = KernelGroup::Kind::Kriging;
        g.first_channel = 0;
        g.channels = C;
        g.variogram = rel.model();
        g.sill = fm.reliability_sill;
        g.trend = coefs;
        g.alpha = Eigen::MatrixXd::Zero(N + 1, C);
        g.trend_exact = true;
        fm.groups.push_back(std::move(g));
        break;
      }
      case Mode::BlendSpace: {
        // Baseline: the samples' pose vectors blended with the query's blend-space weights.
        KernelGroup g;
        g.kind = KernelGroup::Kind::Blend;
        g.first_channel = 0;
        g.channels = C;
        g.trend = Eigen::MatrixXd::Zero(D + 1, C);
        g.alpha = Eigen::MatrixXd::Zero(N + 1, C);
        g.alpha.topRows(N) = values;
        fm.groups.push_back(std::move(g));
        break;
      }
      case Mode::Rbf: {
        KernelGroup g;
        g.kind = KernelGroup::Kind::Rbf;
        g.first_channel = 0;
        g.channels = C;
        g.trend = coefs;
        g.alpha = Eigen::MatrixXd::Zero(N + 1, C);
        g.alpha.topRows(N) = rbf_lu_.solve(resid);
        fm.groups.push_back(std::move(g));
        break;
      }
    }
    return fm;
  }

  const SampleSet& s_;
  BuildSettings settings_;  // a copy: the anisotropy search fixes the axis factors and p
  Progress& progress_;
  std::vector<int> rows_;
  std::shared_ptr<Model> m_{new Model};
  BuildReport report_;
  Eigen::PartialPivLU<Eigen::MatrixXd> rbf_lu_;
  std::vector<PoseKernel> pose_kernels_;  // per-pose mode with the pairwise kernel: per frame
  builder_loo::Engine engine_{s_, rows_};  // the closed-form leave-one-out's shared parts
};

std::shared_ptr<const Model> build_model(const SampleSet& s, const BuildSettings& settings,
                                         Progress& progress, BuildReport* report) {
  return ModelBuilder(s, settings, progress).build(report);
}

}  // namespace gmi
