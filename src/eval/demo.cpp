#include "gmi/eval/demo.hpp"
#include "gmi/eval/calibration.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "gmi/align/contacts.hpp"
#include "gmi/core/error.hpp"
#include "gmi/core/io.hpp"
#include "gmi/eval/compare.hpp"
#include "gmi/gen/carry.hpp"
#include "gmi/gen/family.hpp"
#include "gmi/interp/manifest_writer.hpp"
#include "gmi/runtime/synthesizer.hpp"
#include "gmi/motion/bvh_io.hpp"
#include "fmt.hpp"

namespace gmi::eval {
namespace fs = std::filesystem;

namespace {

// A few synthesized motions to look at, each mode's (and aimed, unless aiming is off): the
// centre of the range and two unseen corners. Returns the files written.
std::vector<fs::path> write_reach_examples(const std::vector<std::shared_ptr<const Model>>& models,
                                           const ReachDemoSettings& s) {
  std::vector<fs::path> written;
  const Model& m0 = *models[0];
  std::vector<Eigen::Vector2d> show = {0.5 * (m0.lower() + m0.upper()),
                                       Eigen::Vector2d(0.25 * m0.upper()[0], 0.75 * m0.upper()[1]),
                                       Eigen::Vector2d(0.8 * m0.upper()[0], 0.3 * m0.upper()[1])};
  for (auto& c : show) {
    for (std::size_t k = 0; k < models.size(); ++k) {
      Synthesizer sk(models[k]);
      Motion motion = sk.synthesize(c);
      fs::path file = s.out / "synth" /
                      ("reach-" + std::string(to_string(models[k]->mode())) + "-" +
                       detail::fmt("%.0f", c[0]) + "-" + detail::fmt("%.0f", c[1]) + ".bvh");
      save_bvh(motion, file);
      written.push_back(file);
      if (s.aim) {
        fs::path aimed = file;
        aimed.replace_extension(".aim.bvh");
        save_bvh(interp::aim(sk, c, *s.aim).motion, aimed);
        written.push_back(aimed);
      }
    }
  }
  return written;
}

// The table (markdown and CSV) of out.rows, kept in out and written to the output folder.
void write_reach_table(const ReachDemoSettings& s, const gen::ReachSettings& rs,
                       const Comparison& cmp, ReachDemoResult& out) {
  std::ostringstream md;
  md << comparison_table_md(out.rows, true);
  md << "\nErrors are ||c - c_hat|| in control units (turn deg, height cm) of the right hand at "
        "the "
        "last frame, over "
     << s.evaluations << " control vectors uniform in the bounds; rho from the per-pose model. "
     << "Hand 3D: distance of the right hand at the last frame from the noise-free truth "
        "(the target point, radius "
     << detail::fmt("%g", rs.radius)
     << " cm), cm. +aim: the motion aimed by constraint correction (docs/method.md "
        "\"Aiming\"): re-synthesized at a corrected control until c_hat stops approaching c; "
        "us/target: wall time per target including measuring, (motions synthesized per target).\n"
     << comparison_notes_md(out.rows, true);
  // The per-pose model's expected hand error against the truth (docs/method.md "Expected error").
  for (const ModeRow& row : out.rows)
    for (const auto& model : cmp.models)
      if (row.mode == Mode::PerPose && !row.aimed && model->mode() == Mode::PerPose)
        md << "\n" << expected_error_note(model, cmp.controls, row.accuracy.truth_errors,
                                           "hand 3D error");
  const std::string csv = comparison_table_csv(out.rows, true);
  out.table = md.str();
  out.table_md = s.out / "table.md";
  out.table_csv = s.out / "table.csv";
  write_file_atomic(out.table_md, out.table);
  write_file_atomic(out.table_csv, csv);
}

}  // namespace

ReachDemoResult run_reach_demo(const ReachDemoSettings& s, Progress& progress) {
  ReachDemoResult out;
  gen::ReachSettings rs;
  rs.samples = s.samples;
  rs.seed = s.seed;
  progress.stage("generating the reaching family", 0);
  gen::ReachFamily family = gen::write_reach_family(s.out / "reach", rs);
  progress.finish(std::to_string(family.clips.size()) + " clips in " + (s.out / "reach").string());
  out.manifest = family.manifest;
  Manifest manifest = load_manifest(family.manifest);
  SampleSet samples = prepare_samples(manifest, progress);

  // The evaluation is gmi eval --compare's (compare.hpp) on the generated family; the models are
  // kept for gmi's other commands.
  CompareSettings cs;
  cs.modes = comparison_modes();
  cs.evaluations = s.evaluations;
  cs.seed = s.seed;
  cs.thresholds = s.thresholds;
  cs.p = s.p;
  // per-pose: the axis scales chosen with p by the constraint's leave-one-out (docs/method.md
  // "Anisotropy"); the baselines keep the samples' standard deviations, as a user would.
  cs.per_pose_anisotropy = s.anisotropy;
  cs.on_model = [&](const Model& model) {
    model.save(s.out / "models" / ("reach-" + std::string(to_string(model.mode())) + ".gmi"));
  };
  // Ground truth: the hand of the noise-free motion of c ends exactly on reach_target(c) (the
  // motion's start root at the origin, heading 0, as synthesize places it): the 3D distance sees
  // radius errors too, which the (turn, height) control hides.
  const int hand = samples.skeleton->index(std::string(gen::reach_hand_joint));
  cs.accuracy.truth = [&rs, hand](const Motion& m, const Eigen::VectorXd& c) {
    const Eigen::MatrixX3d p = joint_positions(m, m.frames - 1);
    return (p.row(hand).transpose() - gen::reach_target(rs.radius, c[0], c[1])).norm();
  };
  cs.aim = s.aim;
  Comparison cmp = compare_modes(manifest, samples, cs, progress);
  out.rows = cmp.rows;
  out.rho = cmp.rho;
  out.synthesized = write_reach_examples(cmp.models, s);
  write_reach_table(s, rs, cmp, out);
  return out;
}

// The 26 "normal" walks of the Bandai Namco Research Motion Dataset (gmi demo --walk).
std::vector<std::string> walk_normal_clips() {
  return {"dataset-2_walk_normal_001",
          "dataset-2_walk_normal_004",
          "dataset-2_walk_normal_007",
          "dataset-2_walk_normal_013",
          "dataset-2_walk_normal_017",
          "dataset-2_walk_normal_022",
          "dataset-2_walk-turn-left_normal_001",
          "dataset-2_walk-turn-left_normal_006",
          "dataset-2_walk-turn-left_normal_012",
          "dataset-2_walk-turn-left_normal_013",
          "dataset-2_walk-turn-left_normal_018",
          "dataset-2_walk-turn-left_normal_020",
          "dataset-2_walk-turn-left_normal_024",
          "dataset-2_walk-turn-left_normal_031",
          "dataset-2_walk-turn-left_normal_033",
          "dataset-2_walk-turn-left_normal_034",
          "dataset-2_walk-turn-right_normal_001",
          "dataset-2_walk-turn-right_normal_005",
          "dataset-2_walk-turn-right_normal_009",
          "dataset-2_walk-turn-right_normal_010",
          "dataset-2_walk-turn-right_normal_013",
          "dataset-2_walk-turn-right_normal_021",
          "dataset-2_walk-turn-right_normal_025",
          "dataset-2_walk-turn-right_normal_026",
          "dataset-2_walk-turn-right_normal_033",
          "dataset-2_walk-turn-right_normal_034"};
}

ManifestClip walk_clip(const fs::path& data, const std::string& name) {
  fs::path f = fs::absolute(data / (name + ".bvh"));
  if (!fs::exists(f))
    fail(data.string(), "walking clip " + name + ".bvh is missing",
         "pass --data with the Bandai Namco Research Motion Dataset clips");
  ManifestClip clip;
  clip.name = name;
  clip.file = f;
  return clip;
}

std::string walk_manifest_text(const fs::path& data, bool footprints) {
  Manifest m;
  m.name = "walk";
  m.length_unit = "cm";  // the Bandai clips' centimetres: glTF outputs in metres without --scale
  m.mode = Mode::PerPose;
  m.axes = {"forward", "left"};
  m.units = {"cm", "cm"};
  m.extractor.kind = ExtractorKind::RootDisplacement;
  if (footprints) {
    m.name = "walk-footprints";
    m.axes = {"left_forward", "left_left", "right_forward", "right_left"};
    m.units = {"cm", "cm", "cm", "cm"};
    m.extractor.kind = ExtractorKind::Footprints;
  }
  m.alignment.gait = true;
  for (const std::string& c : walk_normal_clips()) m.clips.push_back(walk_clip(data, c));
  return manifest_text(
      m, footprints ? "The 26 'normal' walks of the Bandai Namco Research Motion Dataset (CC BY-NC "
                      "4.0):\ntwo strides from a left-foot contact, control = where the left and "
                      "right feet land in the second stride\n(forward, left of the start frame)."
                    : "The 26 'normal' walks of the Bandai Namco Research Motion Dataset (CC BY-NC "
                      "4.0):\ntwo strides from a left-foot contact, control = floor displacement "
                      "of the root.");
}

WalkDemoResult run_walk_demo(const WalkDemoSettings& s, Progress& progress) {
  WalkDemoResult out;
  out.manifest = s.out / "walk.toml";
  write_file_atomic(out.manifest, walk_manifest_text(s.data, s.footprints));
  Manifest manifest = load_manifest(out.manifest);
  SampleSet samples = prepare_samples(manifest, progress);
  out.distance_before = samples.mean_distance_before;
  out.distance_after = samples.mean_distance_after;
  const int left = align::resolve_foot(*samples.skeleton, "left");
  const int right = align::resolve_foot(*samples.skeleton, "right");
  const std::vector<int> feet{left, right};
  FootSlidingSettings fss;
  out.captured = captured_sliding(samples, feet, fss);
  const std::vector<Mode> modes =
      s.modes.empty() ? comparison_modes() : s.modes;
  for (Mode mode : modes) {
    BuildSettings bs = BuildSettings::from(manifest);
    bs.mode = mode;
    WalkModeRow row;
    row.loo = leave_one_out(samples, bs, feet, fss, progress);
    out.rows.push_back(row);
  }
  std::ostringstream md, csv;
  md << "| mode | pose error cm | jitter / capture's (mean / max) | "
     << (s.footprints ? "footprint" : "displacement")
     << " error cm "
        "(mean / max) | foot sliding cm/contact: planted / ankle | captured: planted / ankle | "
        "build ms/frame | synth us/frame |\n|---|---|---|---|---|---|---|---|\n";
  csv << "mode,pose_error_cm,jitter_ratio_mean,jitter_ratio_max,displacement_error_mean_cm,"
         "displacement_error_max_cm,sliding_cm_per_contact,captured_cm_per_contact,"
         "planted_sliding_cm_per_contact,captured_planted_cm_per_contact,"
         "aligned_joint_error_cm,build_ms_per_frame,synth_us_per_frame,p\n";
  for (auto& r : out.rows) {
    const auto& l = r.loo;
    md << "| " << to_string(l.mode) << " | " << detail::fmt("%.2f", l.mean_pose_error) << " | "
       << detail::fmt("%.2f", l.mean_jitter) << " / " << detail::fmt("%.2f", l.max_jitter) << " | "
       << detail::fmt("%.2f", l.mean_control_error) << " / " << detail::fmt("%.2f", l.max_control_error) << " | "
       << detail::fmt("%.2f", l.planted_sliding_per_contact) << " / " << detail::fmt("%.2f", l.sliding_per_contact)
       << " | " << detail::fmt("%.2f", out.captured.planted_per_contact()) << " / "
       << detail::fmt("%.2f", out.captured.per_contact()) << " | "
       << detail::fmt("%.2f", 1000 * l.build_seconds_per_frame) << " | "
       << detail::fmt("%.1f", 1e6 * l.synth_seconds_per_frame) << " |\n";
    csv << to_string(l.mode) << "," << l.mean_pose_error << "," << l.mean_jitter << ","
        << l.max_jitter << "," << l.mean_control_error << "," << l.max_control_error << ","
        << l.sliding_per_contact << "," << out.captured.per_contact() << ","
        << l.planted_sliding_per_contact << "," << out.captured.planted_per_contact() << ","
        << l.mean_joint_error
        << "," << 1000 * l.build_seconds_per_frame << "," << 1e6 * l.synth_seconds_per_frame << ","
        << l.p.name() << "\n";
  }
  md << "\nLeave-one-out over " << samples.size()
     << " clips: each is dropped, the model rebuilt from the others (the same aligned samples for "
        "every mode), a motion synthesized at its control vector and compared with the captured "
        "window. Pose error: mean position error of the body joints (the body root and below; "
        "joint_Root excluded), both motions in their facing frame (the body root's travel "
        "direction over the first stride, docs/facing-frame.md), the synthesized one resampled "
        "uniformly to the "
        "captured length, each frame's body-root floor position removed. Jitter: mean |second "
        "difference| of the body joints' positions, synthesized over captured (1 = as smooth). "
        "Foot sliding: horizontal travel per contact of the part of the foot on the floor "
        "(planted: the toe while it is down, else the ankle) and of the ankle joint alone, which "
        "rolls with the foot (metrics/foot_sliding.hpp). "
        "Displacement error: ||c - c_hat|| of the root displacement in the facing frame (footprint "
        "error: of the 4D footprints, both feet's landing positions in the second stride, "
        "docs/manifest-reference.toml). Mean pose "
        "distance per frame to the reference: "
     << detail::fmt("%.1f", out.distance_before) << " (uniform time) -> " << detail::fmt("%.1f", out.distance_after)
     << " (DTW) cm^2.\n";
  out.table = md.str();
  out.table_md = s.out / "table.md";
  out.table_csv = s.out / "table.csv";
  write_file_atomic(out.table_md, out.table);
  write_file_atomic(out.table_csv, csv.str());
  return out;
}

}  // namespace gmi::eval

namespace gmi::eval {

namespace {

// The comparison modes' models of the carrying samples, each with its row's build report.
std::vector<std::shared_ptr<const Model>> build_carry_models(const CarryDemoSettings& s,
                                                             const Manifest& manifest,
                                                             const SampleSet& samples,
                                                             Progress& progress,
                                                             std::vector<CarryModeRow>& rows) {
  std::vector<std::shared_ptr<const Model>> models;
  for (Mode mode : comparison_modes()) {
    BuildSettings bs = BuildSettings::from(manifest);
    bs.mode = mode;
    if (mode == Mode::PerPose) {
      if (!s.p.is_auto()) bs.variogram.p = s.p;
      bs.anisotropy = s.anisotropy;
    }
    BuildReport rep;
    models.push_back(build_model(samples, bs, progress, &rep));
    CarryModeRow row;
    row.mode = mode;
    row.p = rep.shape;
    row.pose_trend = rep.pose_trend;
    row.trend_scores = rep.trend_scores;
    rows.push_back(row);
  }
  return models;
}

// The reference's pick and put frames, and the samples' own pick and put frames on the aligned
// timeline (the cause of a blurred pick: a sample whose pick lands off the reference's
// contributes another phase there).
void carry_keyframes(const gen::CarryFamily& family, const Model& m0, const SampleSet& samples,
                     CarryDemoResult& out) {
  const auto ref = std::find(family.names.begin(), family.names.end(),
                             m0.sample_names()[static_cast<std::size_t>(m0.reference())]);
  const auto ref_index = static_cast<std::size_t>(ref - family.names.begin());
  out.pick_frame = family.pick_frames[ref_index];
  out.put_frame = family.put_frames[ref_index];
  for (int i = 0; i < samples.size(); ++i) {
    const auto f = std::find(family.names.begin(), family.names.end(),
                             samples.names[static_cast<std::size_t>(i)]);
    const auto fi = static_cast<std::size_t>(f - family.names.begin());
    const align::Warp& w = samples.warps[static_cast<std::size_t>(i)];
    out.pick_offsets.push_back(w.inverse(family.pick_frames[fi]) - out.pick_frame);
    out.put_offsets.push_back(w.inverse(family.put_frames[fi]) - out.put_frame);
  }
}

// One mode's errors at the controls: both hands at the pick and at the put (the last frame of
// m0, the per-pose model) against the ground-truth grips (row's maxima, RMSEs, regions and
// Pearson with rho).
void score_carry_mode(const std::shared_ptr<const Model>& model, const Model& m0,
                      const gen::CarrySettings& cs, const Eigen::MatrixXd& controls,
                      const Eigen::VectorXd& rho, const std::vector<double>& thresholds,
                      int pick_frame, CarryModeRow& row) {
  const Skeleton& sk = *m0.skeleton();
  const int T = m0.frames();
  const int left = sk.index("LeftHand"), right = sk.index("RightHand");
  const auto J = static_cast<std::size_t>(sk.size());
  std::vector<Vec3> lt(J), gp(J);
  std::vector<Quat> lr(J);
  Synthesizer synth(model);
  Eigen::VectorXd errors(controls.rows());
  double pick_sse = 0, put_sse = 0;
  for (int q = 0; q < controls.rows(); ++q) {
    const Eigen::Vector4d c = controls.row(q).transpose();
    synth.set_control(c);
    const gen::CarryTargets g = gen::carry_targets(cs, c);
    double sse = 0;
    synth.aligned_pose(pick_frame, lt.data(), lr.data());
    forward_kinematics(sk, lt.data(), lr.data(), gp.data());
    sse += (gp[left] - g.pick_left).squaredNorm() + (gp[right] - g.pick_right).squaredNorm();
    pick_sse += sse;
    row.pick_max = std::max(row.pick_max, std::sqrt(sse / 2));
    synth.aligned_pose(T - 1, lt.data(), lr.data());
    forward_kinematics(sk, lt.data(), lr.data(), gp.data());
    const double put =
        (gp[left] - g.put_left).squaredNorm() + (gp[right] - g.put_right).squaredNorm();
    put_sse += put;
    row.put_max = std::max(row.put_max, std::sqrt(put / 2));
    sse += put;
    errors[q] = std::sqrt(sse / 4);
  }
  row.pearson = pearson(errors, rho);
  row.pick_rmse = std::sqrt(pick_sse / (2.0 * static_cast<double>(controls.rows())));
  row.put_rmse = std::sqrt(put_sse / (2.0 * static_cast<double>(controls.rows())));
  row.regions = accuracy_regions(errors, rho, thresholds);
}

// "mean / max" of the offsets' magnitudes.
std::string carry_offsets(const std::vector<double>& v) {
  double sum = 0, worst = 0;
  for (double x : v) sum += std::abs(x), worst = std::max(worst, std::abs(x));
  return detail::fmt("%.2f", v.empty() ? 0.0 : sum / static_cast<double>(v.size())) + " / " +
         detail::fmt("%.2f", worst);
}

// The rows of the table (Markdown) and of its CSV.
void carry_table_rows(const CarryDemoResult& out, std::ostringstream& md,
                      std::ostringstream& csv) {
  md << "| mode | region | n | MAX cm | RMSE cm | Pearson(error, rho) | MAX at pick / put cm "
        "(all) | RMSE at pick / put cm (all) |\n|---|---|---|---|---|---|---|---|\n";
  csv << "mode,rho_min,n,max_cm,rmse_cm,pearson_error_rho,p\n";
  for (const auto& row : out.rows)
    for (const auto& g : row.regions) {
      std::string region = g.threshold > 0 ? "rho >= " + detail::fmt("%.1f", g.threshold) : "all";
      md << "| " << to_string(row.mode) << " | " << region << " | " << g.count << " | "
         << detail::fmt("%.2f", g.max_error) << " | " << detail::fmt("%.2f", g.rmse) << " | "
         << detail::fmt("%.2f", row.pearson) << " | " << detail::fmt("%.2f", row.pick_max) << " / "
         << detail::fmt("%.2f", row.put_max) << " | " << detail::fmt("%.2f", row.pick_rmse) << " / "
         << detail::fmt("%.2f", row.put_rmse) << " |\n";
      csv << to_string(row.mode) << "," << g.threshold << "," << g.count << ","
          << detail::fmt("%.6g", g.max_error) << "," << detail::fmt("%.6g", g.rmse) << ","
          << detail::fmt("%.6g", row.pearson) << "," << row.p.name() << "\n";
    }
}

// The notes under the table: the errors, the alignment, the per-pose model's choices.
void carry_table_notes(const CarryDemoSettings& s, const CarryDemoResult& out, int samples,
                       int max_run, std::ostringstream& md) {
  md << "\nErrors: per target, the root mean square over both hands (wrists) at the pick (aligned "
        "frame "
     << out.pick_frame
     << ") and at the put (the last frame) of their distance from the ground-truth "
        "grips, cm; "
     << s.evaluations << " control vectors uniform in the bounds of " << samples
     << " clips; rho from the per-pose model.\n";
  md << "\nAlignment (" << (s.keyframes ? "DTW through the clips' pick and put keyframes"
                                         : "DTW on the pose distance alone, max_run = " +
                                               std::to_string(max_run))
     << "): the samples' own pick and put frames land on the aligned timeline at mean / max "
     << carry_offsets(out.pick_offsets) << " frames from the reference's pick (" << out.pick_frame
     << ") and " << carry_offsets(out.put_offsets) << " from its put (" << out.put_frame << ").\n";
  const CarryModeRow& pp = out.rows.front();  // per-pose
  md << "\nPer-pose model: pose trend " << (pp.pose_trend == PoseTrend::Constant ? "constant" : "two-step")
     << ", p = " << pp.p.name();
  if (!pp.trend_scores.empty()) {
    md << ", chosen by the leave-one-out of the body joints at the keyframes (RMS cm; ";
    for (PoseTrend t : {PoseTrend::TwoStep, PoseTrend::Constant}) {
      double best = INFINITY;
      std::string at;
      for (const auto& [tt, sh, sc] : pp.trend_scores)
        if (tt == t && sc < best) best = sc, at = sh.name();
      md << (t == PoseTrend::TwoStep ? "two-step best " : "; constant best ") << detail::fmt("%.2f", best)
         << " at p = " << at;
    }
    md << ")";
  }
  md << ".\n";
}

}  // namespace

CarryDemoResult run_carry_demo(const CarryDemoSettings& s, Progress& progress) {
  CarryDemoResult out;
  gen::CarrySettings cs;
  cs.samples = s.samples;
  cs.seed = s.seed;
  cs.keyframes = s.keyframes;
  progress.stage("generating the carrying family", 0);
  const gen::CarryFamily family = gen::write_carry_family(s.out / "carry", cs);
  progress.finish(std::to_string(family.names.size()) + " clips in " + (s.out / "carry").string());
  out.manifest = family.manifest;
  const Manifest manifest = load_manifest(family.manifest);
  const SampleSet samples = prepare_samples(manifest, progress);

  const auto models = build_carry_models(s, manifest, samples, progress, out.rows);
  carry_keyframes(family, *models[0], samples, out);
  const Eigen::MatrixXd controls = uniform_controls(*models[0], s.evaluations, s.seed);
  const Eigen::VectorXd rho = reliabilities(models[0], controls);
  for (std::size_t k = 0; k < models.size(); ++k)
    score_carry_mode(models[k], *models[0], cs, controls, rho, s.thresholds, out.pick_frame,
                     out.rows[k]);
  std::ostringstream md, csv;
  carry_table_rows(out, md, csv);
  carry_table_notes(s, out, samples.size(), manifest.alignment.max_run, md);
  out.table = md.str();
  out.table_md = s.out / "table.md";
  out.table_csv = s.out / "table.csv";
  write_file_atomic(out.table_md, out.table);
  write_file_atomic(out.table_csv, csv.str());
  return out;
}

}  // namespace gmi::eval
