#include "gmi/eval/evaluate.hpp"

#include <chrono>
#include <cmath>

#include "gmi/align/root.hpp"
#include "gmi/core/error.hpp"
#include "gmi/eval/compare.hpp"
#include "gmi/metrics/motion_metrics.hpp"
#include "gmi/gen/random.hpp"
#include "gmi/runtime/aim.hpp"
#include "gmi/runtime/extract.hpp"
#include "gmi/runtime/synthesizer.hpp"

namespace gmi {

namespace {
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}
}  // namespace

Eigen::MatrixXd uniform_controls(const Model& model, int count, std::uint64_t seed) {
  gen::SplitMix64 rng{seed};  // portable: the same targets with every standard library
  Eigen::MatrixXd c(count, model.dimension());
  for (int s = 0; s < count; ++s)
    for (int d = 0; d < model.dimension(); ++d)
      c(s, d) = model.lower()[d] + rng.uniform() * (model.upper()[d] - model.lower()[d]);
  return c;
}

Eigen::VectorXd reliabilities(std::shared_ptr<const Model> model, const Eigen::MatrixXd& controls) {
  Synthesizer syn(std::move(model));
  Eigen::VectorXd rho(controls.rows());
  for (Eigen::Index s = 0; s < controls.rows(); ++s) {
    syn.set_control(controls.row(s).transpose());
    rho[s] = syn.reliability();
  }
  return rho;
}

double pearson(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  if (a.size() != b.size() || a.size() < 2) return 0;
  const Eigen::ArrayXd x = a.array() - a.mean(), y = b.array() - b.mean();
  const double sx = std::sqrt((x * x).sum()), sy = std::sqrt((y * y).sum());
  if (sx == 0 || sy == 0) return 0;
  return (x * y).sum() / (sx * sy);
}

AccuracyResult control_accuracy(std::shared_ptr<const Model> model, const Eigen::MatrixXd& controls,
                                const Eigen::VectorXd& rho, const std::vector<double>& thresholds,
                                Progress& progress, const AccuracyOptions& options) {
  if (model->extractor().kind == ExtractorKind::Explicit)
    fail("model '" + model->name() + "'",
         "its manifest's extractor is explicit: achieved control "
         "vectors cannot be measured");
  const int S = static_cast<int>(controls.rows());
  AccuracyResult r;
  r.errors.resize(S);
  r.achieved.resize(S, model->dimension());
  r.used.resize(S, model->dimension());
  if (options.truth) r.truth_errors.resize(S);
  Synthesizer syn(model);
  double synth_time = 0, query_time = 0;
  long frames = 0, syntheses = 0;
  progress.stage(std::string("evaluating ") + std::string(to_string(model->mode())) +
                     (options.aim ? " aimed" : ""),
                 S);
  for (int s = 0; s < S; ++s) {
    const Eigen::VectorXd c = controls.row(s).transpose();
    auto t0 = Clock::now();
    Motion m;
    Eigen::VectorXd ch;
    if (options.aim) {
      interp::AimResult a = interp::aim(syn, c, *options.aim);
      query_time += seconds_since(t0);
      syntheses += a.syntheses;
      if (a.error > 1e-3) ++r.aim_misses;
      m = std::move(a.motion);
      ch = a.achieved;
      r.used.row(s) = a.control.transpose();
    } else {
      m = syn.synthesize(c);
      synth_time += seconds_since(t0);
      frames += m.frames;
      // The measured axes' c_hat, then the declared axes' requested values (nothing measures them).
      ch = c;
      const Eigen::VectorXd measured =
          extract_control(m, model->extractor(), model->body_root(), "synthesized");
      ch.head(measured.size()) = measured;
      query_time += seconds_since(t0);
      ++syntheses;
      r.used.row(s) = c.transpose();
    }
    r.achieved.row(s) = ch.transpose();
    r.errors[s] = interp::control_difference(model->extractor(), ch, c).norm();
    if (options.truth) r.truth_errors[s] = options.truth(m, c);
    progress.step(s + 1);
  }
  r.synth_seconds_per_frame = frames ? synth_time / frames : 0;
  r.mean_syntheses = S ? static_cast<double>(syntheses) / S : 0;
  r.seconds_per_query = S ? query_time / S : 0;
  r.regions = eval::accuracy_regions(r.errors, rho, thresholds,
                                     options.truth ? r.truth_errors : Eigen::VectorXd());
  r.pearson = pearson(r.errors, rho);
  if (options.truth) r.truth_pearson = pearson(r.truth_errors, rho);
  progress.finish("done");
  return r;
}

FootSliding captured_sliding(const SampleSet& samples, const std::vector<int>& feet,
                             const FootSlidingSettings& sliding) {
  FootSliding total;
  for (const Motion& m : samples.clips) {
    total += foot_sliding(m, feet, sliding);
  }
  return total;
}

namespace {

// Aligned joint error per aligned frame (model->frames() entries).
Eigen::VectorXd aligned_joint_errors(const SampleSet& samples, std::shared_ptr<const Model> model,
                                     int sample) {
  const int J = samples.skeleton->size();
  std::vector<Vec3> lt(J), gp(J), tp(J);
  std::vector<Quat> lr(J), gr(J), tr(J);
  const std::vector<int> body = body_joints(*samples.skeleton, samples.body_root);
  Synthesizer syn(model);
  syn.set_control(samples.controls.row(sample).transpose());
  const Motion& truth = samples.aligned[static_cast<std::size_t>(sample)];
  Eigen::VectorXd err = Eigen::VectorXd::Zero(model->frames());
  for (int t = 0; t < model->frames(); ++t) {
    syn.aligned_pose(t, lt.data(), lr.data());
    forward_kinematics(*samples.skeleton, lt.data(), lr.data(), gp.data(), gr.data());
    forward_kinematics(*samples.skeleton, &truth.translations[static_cast<std::size_t>(t) * J],
                       &truth.rotations[static_cast<std::size_t>(t) * J], tp.data(), tr.data());
    for (int j : body) err[t] += (gp[j] - tp[j]).norm();
  }
  return err / static_cast<double>(body.size());
}

PoseErrorSettings pose_error_settings(const SampleSet& samples) {
  PoseErrorSettings pes;
  pes.gait_strides = gait_strides_of(samples.manifest.alignment);
  return pes;
}

}  // namespace

double aligned_joint_error(const SampleSet& samples, std::shared_ptr<const Model> model,
                           int sample) {
  return aligned_joint_errors(samples, std::move(model), sample).mean();
}

double sample_pose_error(const SampleSet& samples, const Motion& synthesized, int sample) {
  return pose_error(synthesized, samples.clips[static_cast<std::size_t>(sample)],
                    samples.body_root, pose_error_settings(samples));
}

LooResult leave_one_out(const SampleSet& samples, BuildSettings settings,
                        const std::vector<int>& feet, const FootSlidingSettings& sliding,
                        Progress& progress, const std::vector<int>& folds,
                        const std::vector<int>& train) {
  LooResult out;
  out.mode = settings.mode;
  const int N = samples.size();
  std::vector<int> left_out = folds;
  if (left_out.empty())
    for (int i = 0; i < N; ++i) left_out.push_back(i);
  for (const std::vector<int>* list : {static_cast<const std::vector<int>*>(&left_out), &train})
    for (int x : *list)
      if (x < 0 || x >= N)
        fail("leave-one-out", "sample " + std::to_string(x) + " is not one of the " +
                                  std::to_string(N) + " samples");
  std::vector<char> in_train(static_cast<std::size_t>(N), train.empty() ? 1 : 0);
  for (int i : train) in_train[static_cast<std::size_t>(i)] = 1;
  const int F = static_cast<int>(left_out.size());
  SilentProgress quiet;
  if (settings.variogram.p.is_auto()) {
    settings.subset.clear();
    settings.variogram.p.fixed = choose_p(samples, settings);
  }
  out.p = *settings.variogram.p.fixed;
  const ExtractorKind kind = samples.manifest.extractor.kind;
  const PoseErrorSettings pes = pose_error_settings(samples);
  FootSliding pooled;
  double build_time = 0, synth_time = 0;
  long build_frames = 0, synth_frames = 0;
  progress.stage(std::string("leave-one-out, ") + std::string(to_string(settings.mode)), F);
  settings.subset.clear();
  std::shared_ptr<const Model> model;  // the last fold's, kept while the next is built alike
  for (int k = 0; k < F; ++k) {
    const int x = left_out[static_cast<std::size_t>(k)];
    std::vector<int> subset;
    for (int i = 0; i < N; ++i)
      if (i != x && in_train[static_cast<std::size_t>(i)]) subset.push_back(i);
    if (!model || subset != settings.subset) {
      settings.subset = std::move(subset);
      BuildReport rep;
      model = build_model(samples, settings, quiet, &rep);
      build_time += rep.seconds;
      build_frames += model->frames();
    }
    Synthesizer syn(model);
    const Eigen::VectorXd c = samples.controls.row(x).transpose();
    syn.set_control(c);
    LooSample row;
    row.name = samples.names[x];
    row.rho = syn.reliability();
    row.joint_error = aligned_joint_error(samples, model, x);
    auto t0 = Clock::now();
    Motion m = syn.synthesize(c);
    synth_time += seconds_since(t0);
    synth_frames += m.frames;
    // The fold model's expected error at the left-out control, its control's seen part measured
    // on the motion (as gmi synth prints it).
    row.expected = model->error_model().estimate(syn, m);
    // The synthesized motion against the captured window, as a viewer would compare them.
    const Motion& captured = samples.clips[x];
    row.pose_error = sample_pose_error(samples, m, x);
    row.pose_errors = pose_errors(m, captured, samples.body_root, pes);
    const double captured_jitter = jitter(captured, samples.body_root);
    row.jitter = captured_jitter > 0 ? jitter(m, samples.body_root) / captured_jitter : 0.0;
    if (kind == ExtractorKind::RootDisplacement) {
      row.control_error =
          displacement_error(m, c.head<2>(), model->body_root(), model->extractor().gait_strides);
    } else if (kind != ExtractorKind::Explicit) {
      Eigen::VectorXd ch = extract_control(m, model->extractor(), model->body_root(), row.name);
      row.control_error = (ch - c.head(ch.size())).norm();  // the measured axes
    }
    if (kind != ExtractorKind::Explicit) row.constraint_error = row.control_error;
    const auto synthesized_at = effector_position(m, model->extractor());
    const auto captured_at = effector_position(captured, model->extractor());
    if (synthesized_at && captured_at) row.constraint_error = (*synthesized_at - *captured_at).norm();
    if (out.constraint_measure.empty()) {
      const ErrorModel& em = model->error_model();
      out.constraint_measure = em.control_measure();
      out.constraint_measured = em.available() && em.has_control() && !em.has_unseen_control();
    }
    if (!feet.empty()) {
      row.sliding = foot_sliding(m, feet, sliding);
      pooled += row.sliding;
    }
    out.samples.push_back(row);
    progress.step(k + 1);
  }
  for (auto& s : out.samples) {
    out.mean_joint_error += s.joint_error / F;
    out.mean_pose_error += s.pose_error / F;
    out.mean_jitter += s.jitter / F;
    out.max_jitter = std::max(out.max_jitter, s.jitter);
    out.mean_control_error += s.control_error / F;
    out.max_control_error = std::max(out.max_control_error, s.control_error);
  }
  out.sliding_per_contact = pooled.per_contact();
  out.planted_sliding_per_contact = pooled.planted_per_contact();
  out.build_seconds_per_frame = build_frames ? build_time / build_frames : 0;
  out.synth_seconds_per_frame = synth_frames ? synth_time / synth_frames : 0;
  progress.finish("mean pose error " + std::to_string(out.mean_pose_error));
  return out;
}

}  // namespace gmi
