#include "gmi/interp/builder.hpp"

#include <Eigen/LU>
#include <chrono>
#include <cmath>
#include <limits>

#include "gmi/core/error.hpp"
#include "gmi/geostat/cv.hpp"
#include "gmi/geostat/fit.hpp"
#include "gmi/geostat/kriging.hpp"
#include "gmi/geostat/trend.hpp"
#include "gmi/geostat/variogram.hpp"

namespace gmi {

BuildSettings BuildSettings::from(const Manifest& manifest) {
  BuildSettings s;
  s.mode = manifest.mode;
  s.variogram = manifest.variogram;
  s.root_kernel = manifest.root_per_element ? RootKernel::PerElement : RootKernel::Pose;
  s.p_criterion = manifest.variogram.p_from_scalar ? PCriterion::Scalar : PCriterion::PoseChannels;
  return s;
}

double rbf_basis(double d, double r) {
  const double x = d / r;
  if (x < 0.5) return 2.0 / 3.0 - 4 * x * x + 4 * x * x * x;
  if (x < 1.0) return 4.0 / 3.0 * (1 - x) * (1 - x) * (1 - x);
  return 0.0;
}

namespace {

using geostat::KrigingSystem;
using geostat::VariogramModel;

struct Context {
  const Eigen::MatrixXd& u;  // N x D normalized controls
  const geostat::PairBinning& binning;
  double p;
  BuildReport& report;
  Progress& progress;
};

// Fits a model of exponent p to the residual vector r; flat residuals give the fitter's flat model.
geostat::FitResult fit_scalar(const Context& cx, const Eigen::Ref<const Eigen::VectorXd>& r) {
  geostat::EmpiricalVariogram ev = cx.binning.compute(r);
  geostat::FitResult fit = geostat::fit_variogram(ev, cx.p);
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
    g.variogram = VariogramModel::from_p(cx.p, 0, 1, 1);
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

}  // namespace

std::shared_ptr<Model> build_model(const SampleSet& s, const BuildSettings& settings,
                                   Progress& progress, BuildReport* report_out) {
  BuildReport report;
  std::vector<int> rows = settings.subset;
  if (rows.empty())
    for (int i = 0; i < s.size(); ++i) rows.push_back(i);
  const int N = static_cast<int>(rows.size());
  const int D = static_cast<int>(s.controls.cols());
  const int T = s.frames();
  const int C = s.channels();
  const int R3 = C - 5;
  if (N < D + 2)
    fail(s.manifest.path.string(),
         std::to_string(N) + " samples for " + std::to_string(D) +
             " control axes: need at least D + 2 = " + std::to_string(D + 2));

  auto model = std::make_shared<Model>();
  Model& m = *model;
  m.name = s.manifest.name;
  m.manifest_text = s.manifest.text;
  m.mode = settings.mode;
  m.extractor = s.manifest.extractor;
  m.alignment = s.manifest.alignment;
  m.axes = s.manifest.axes;
  m.units = s.manifest.units;
  m.controls.resize(N, D);
  for (int k = 0; k < N; ++k) {
    m.sample_names.push_back(s.names[rows[k]]);
    m.controls.row(k) = s.controls.row(rows[k]);
  }
  m.scales = s.scales;
  m.lower = m.controls.colwise().minCoeff().transpose();
  m.upper = m.controls.colwise().maxCoeff().transpose();
  // The reference stays the SampleSet's (all samples are aligned to it); when it is left out of the
  // subset, the model keeps its timeline and rotation frame but not its values.
  m.reference = 0;
  for (int k = 0; k < N; ++k)
    if (rows[k] == s.reference) m.reference = k;
  m.skeleton = s.skeleton;
  m.body_root = s.body_root;
  m.rotation_joints = s.rotation_joints;
  m.reference_motion = s.clips[s.reference];
  m.frame_time = m.reference_motion.frame_time;

  const Eigen::MatrixXd u = m.controls.array().rowwise() / m.scales.transpose().array();
  geostat::TrendDesign design(u);
  geostat::VariogramSettings vs;
  vs.bins = settings.variogram.bins;
  geostat::PairBinning binning(u, vs);

  auto subset_values = [&](int t) {
    Eigen::MatrixXd v(N, C);
    for (int k = 0; k < N; ++k) v.row(k) = s.values[t].row(rows[k]);
    return v;
  };
  auto subset_scalar = [&](int t) {
    Eigen::VectorXd v(N);
    for (int k = 0; k < N; ++k) v[k] = s.pose_scalar[t][rows[k]];
    return v;
  };

  // p: given, or chosen once by leave-one-out at the representative frame (largest residual
  // variance of the pose-distance scalar unless the manifest names a frame).
  if (settings.variogram.p) {
    m.p = *settings.variogram.p;
  } else {
    int rep = settings.variogram.representative_frame;
    if (rep >= T)
      fail(s.manifest.path.string(),
           "[variogram] representative_frame = " + std::to_string(rep) +
               " is not an aligned frame (the model has " + std::to_string(T) + ")",
           "use 0 to " + std::to_string(T - 1) + ", or leave it out");
    if (rep < 0) {
      double best = -1;
      for (int t = 0; t < T; ++t) {
        double v = design.residuals(subset_scalar(t)).squaredNorm();
        if (v > best) best = v, rep = t;
      }
    }
    if (settings.p_criterion == PCriterion::Scalar) {
      geostat::PSelectionSettings ps;
      ps.candidates = settings.variogram.p_candidates;
      ps.variogram = vs;
      auto sel = geostat::select_p(u, subset_scalar(rep), ps);
      m.p = sel.candidates[sel.best];
    } else {
      // Leave-one-out of what the kernel predicts: every rotation channel at the representative
      // frame, blended with the kernel fitted to the pose-distance scalar's residuals there (trend
      // refitted per fold). The smallest summed squared error (radians^2) wins. (Summing over 16
      // frames spread over the motion instead picked p = 1 on the Bandai walks, whose foot
      // sliding was then 2.35 cm per contact against 1.91 with this choice, p = 1.5.)
      const Eigen::MatrixXd values = subset_values(rep);
      const geostat::EmpiricalVariogram ev = binning.compute(design.residuals(subset_scalar(rep)));
      double best = std::numeric_limits<double>::infinity();
      m.p = settings.variogram.p_candidates.front();
      for (double p : settings.variogram.p_candidates) {
        try {
          geostat::VariogramModel model = geostat::fit_variogram(ev, p).model;
          const double sill = model.sill();
          if (sill > 0) model.theta0 /= sill, model.theta1 /= sill;
          double sse = 0;
          for (int c = 4; c < C - 1; ++c) {
            if (values.col(c).cwiseAbs().maxCoeff() == 0) continue;
            sse +=
                geostat::leave_one_out(u, values.col(c), model, geostat::LooVariant::two_step_refit)
                    .sse;
          }
          if (sse < best) best = sse, m.p = p;
        } catch (const Error&) {
          // A candidate whose folds are numerically singular is not chosen.
        }
      }
    }
  }
  report.p = m.p;
  Context cx{u, binning, m.p, report, progress};

  // RBF support radii (Rose et al.): twice the distance to the nearest other sample.
  m.rbf_radius.resize(N);
  for (int i = 0; i < N; ++i) {
    double nearest = std::numeric_limits<double>::infinity();
    for (int j = 0; j < N; ++j)
      if (j != i) nearest = std::min(nearest, (u.row(i) - u.row(j)).norm());
    m.rbf_radius[i] = 2 * nearest;
  }
  Eigen::PartialPivLU<Eigen::MatrixXd> rbf_lu;
  if (settings.mode == Mode::Rbf) {
    Eigen::MatrixXd phi(N, N);
    for (int i = 0; i < N; ++i)
      for (int j = 0; j < N; ++j)
        phi(i, j) = rbf_basis((u.row(i) - u.row(j)).norm(), m.rbf_radius[j]);
    rbf_lu.compute(phi);
  }

  auto start = std::chrono::steady_clock::now();
  progress.stage(std::string("fitting ") + std::string(to_string(settings.mode)) + " kernels", T);
  m.frame_models.resize(T);

  Eigen::MatrixXd coefs(D + 1, C), resid(N, C);
  for (int t = 0; t < T; ++t) {
    FrameModel& fm = m.frame_models[t];
    const Eigen::MatrixXd values = subset_values(t);
    design.fit(values, coefs, resid);

    // The reliability kernel: the pose-distance variogram, in every mode.
    const VariogramModel rel_model = fit_scalar(cx, design.residuals(subset_scalar(t))).model;
    KrigingSystem rel = make_system(cx, rel_model);
    fm.reliability_variogram = rel.model();
    fm.reliability_sill = rel_model.sill();
    fm.k_inverse = rel.matrix().inverse();

    switch (settings.mode) {
      case Mode::PerPose: {
        // The pose kernel blends the rotations, and the root variables too unless the paper's
        // per-element root is asked for; dA is always kriged per-element.
        const bool root_on_pose = settings.root_kernel == RootKernel::Pose;
        if (!root_on_pose)
          for (int c = 0; c < 4; ++c)
            fm.groups.push_back(
                channel_group(cx, c, coefs, resid, values, settings.exact_tolerance));
        const int first = root_on_pose ? 0 : 4;
        const int count = root_on_pose ? C - 1 : R3;
        KernelGroup g;
        g.kind = KernelGroup::Kind::Kriging;
        g.first_channel = first;
        g.channels = count;
        g.trend = coefs.middleCols(first, count);
        g.variogram = rel.model();
        g.sill = fm.reliability_sill;
        if (residuals_zero(resid.middleCols(first, count), values.middleCols(first, count),
                           settings.exact_tolerance)) {
          g.trend_exact = true;
          g.alpha = Eigen::MatrixXd::Zero(N + 1, count);
        } else {
          g.alpha = rel.dual(resid.middleCols(first, count));
        }
        fm.groups.push_back(std::move(g));
        fm.groups.push_back(
            channel_group(cx, C - 1, coefs, resid, values, settings.exact_tolerance));
        break;
      }
      case Mode::PerElement:
        for (int c = 0; c < C; ++c)
          fm.groups.push_back(channel_group(cx, c, coefs, resid, values, settings.exact_tolerance));
        break;
      case Mode::Rbf: {
        KernelGroup g;
        g.kind = KernelGroup::Kind::Rbf;
        g.first_channel = 0;
        g.channels = C;
        g.trend = coefs;
        g.alpha = Eigen::MatrixXd::Zero(N + 1, C);
        g.alpha.topRows(N) = rbf_lu.solve(resid);
        fm.groups.push_back(std::move(g));
        break;
      }
    }
    progress.step(t + 1);
  }
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  progress.finish(std::to_string(T) + " frames, p = " + std::to_string(m.p) + ", " +
                  std::to_string(report.systems) + " kriging systems");
  if (report.linear_fallbacks)
    progress.warn(std::to_string(report.linear_fallbacks) +
                  " variogram(s) had fewer than 2 non-empty bins: fell back to a linear model");
  if (report.nugget_retries)
    progress.warn(std::to_string(report.nugget_retries) +
                  " kriging system(s) were numerically singular: regularized with a nugget of "
                  "1e-6 of the sill");
  if (report_out) *report_out = report;
  return model;
}

}  // namespace gmi
