#include "gmi/eval/compare.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "gmi/core/error.hpp"
#include "fmt.hpp"

namespace gmi::eval {

namespace {


std::string compare_region_name(double threshold) {
  return threshold > 0 ? "rho >= " + detail::fmt("%.1f", threshold) : "all";
}

// Two decimals, or two significant digits below 0.1 (aimed control errors are ~1e-3).
std::string compare_fmt_small(double v) {
  return detail::fmt(v >= 0.1 || v == 0 ? "%.2f" : "%.2g", v);
}

std::string compare_row_name(const ModeRow& row) {
  return std::string(to_string(row.mode)) + (row.aimed ? "+aim" : "");
}

}  // namespace

const std::vector<Mode>& comparison_modes() {
  static const std::vector<Mode> modes{Mode::PerPose, Mode::PerElement, Mode::Rbf, Mode::Trend,
                                       Mode::BlendSpace};
  return modes;
}

std::vector<AccuracyRegion> accuracy_regions(const Eigen::VectorXd& errors,
                                             const Eigen::VectorXd& rho,
                                             const std::vector<double>& thresholds,
                                             const Eigen::VectorXd& truth) {
  const bool judged = truth.size() == errors.size() && truth.size() > 0;
  std::vector<AccuracyRegion> out;
  for (double th : thresholds) {
    AccuracyRegion g;
    g.threshold = th;
    double sq = 0, tsq = 0;
    for (Eigen::Index s = 0; s < errors.size(); ++s) {
      if (th > 0 && rho[s] < th) continue;
      ++g.count;
      g.max_error = std::max(g.max_error, errors[s]);
      sq += errors[s] * errors[s];
      if (judged) {
        g.truth_max = std::max(g.truth_max, truth[s]);
        tsq += truth[s] * truth[s];
      }
    }
    g.rmse = g.count ? std::sqrt(sq / g.count) : 0;
    g.truth_rmse = g.count ? std::sqrt(tsq / g.count) : 0;
    out.push_back(g);
  }
  return out;
}

Comparison compare_modes(const Manifest& manifest, const SampleSet& samples,
                         const CompareSettings& s, Progress& progress) {
  if (manifest.extractor.kind == ExtractorKind::Explicit)
    fail(manifest.path.string(),
         "its extractor is explicit: the modes' achieved control vectors cannot be measured",
         "give the family an extractor (docs/manifest-reference.toml) to compare the modes");
  std::vector<Mode> modes = s.modes;
  if (modes.empty()) {
    modes.push_back(manifest.mode);
    for (Mode m : comparison_modes())
      if (m != manifest.mode) modes.push_back(m);
  }
  Comparison out;
  for (Mode mode : modes) {
    BuildSettings bs = BuildSettings::from(manifest);
    bs.mode = mode;
    if (!s.p.is_auto()) bs.variogram.p = s.p;
    if (mode == Mode::PerPose && s.per_pose_anisotropy) bs.anisotropy = *s.per_pose_anisotropy;
    BuildReport rep;
    auto model = build_model(samples, bs, progress, &rep);
    if (s.on_model) s.on_model(*model);
    ModeRow row;
    row.mode = mode;
    row.p = rep.shape;
    row.axis_factors = rep.axis_factors;
    row.build_ms_per_frame = 1000 * rep.seconds / std::max(1, model->frames());
    out.rows.push_back(row);
    out.models.push_back(model);
  }
  out.controls = uniform_controls(*out.models[0], s.evaluations, s.seed);
  out.rho = reliabilities(out.models[0], out.controls);
  AccuracyOptions plain = s.accuracy;
  plain.aim.reset();
  for (std::size_t k = 0; k < out.models.size(); ++k)
    out.rows[k].accuracy =
        control_accuracy(out.models[k], out.controls, out.rho, s.thresholds, progress, plain);
  if (s.aim) {
    AccuracyOptions aimed = plain;
    aimed.aim = *s.aim;
    for (std::size_t k = 0; k < out.models.size(); ++k) {
      ModeRow row = out.rows[k];
      row.aimed = true;
      row.accuracy =
          control_accuracy(out.models[k], out.controls, out.rho, s.thresholds, progress, aimed);
      out.rows.push_back(row);
    }
  }
  return out;
}

std::string comparison_table_md(const std::vector<ModeRow>& rows, bool truth) {
  std::ostringstream md;
  md << "| mode | region | n | MAX | RMSE | " << (truth ? "hand 3D MAX cm | hand 3D RMSE cm | " : "")
     << "build ms/frame | synth us/frame | us/target (motions) |\n"
     << (truth ? "|---|---|---|---|---|---|---|---|---|---|\n" : "|---|---|---|---|---|---|---|---|\n");
  for (const auto& row : rows)
    for (const auto& g : row.accuracy.regions) {
      md << "| " << compare_row_name(row) << " | " << compare_region_name(g.threshold) << " | "
         << g.count << " | " << compare_fmt_small(g.max_error) << " | "
         << compare_fmt_small(g.rmse) << " | ";
      if (truth)
        md << detail::fmt("%.2f", g.truth_max) << " | " << detail::fmt("%.2f", g.truth_rmse)
           << " | ";
      md << detail::fmt("%.2f", row.build_ms_per_frame) << " | "
         << (row.aimed ? std::string("-")
                       : detail::fmt("%.1f", 1e6 * row.accuracy.synth_seconds_per_frame))
         << " | " << detail::fmt("%.0f", 1e6 * row.accuracy.seconds_per_query) << " ("
         << detail::fmt("%.2f", row.accuracy.mean_syntheses) << ") |\n";
    }
  return md.str();
}

std::string comparison_table_csv(const std::vector<ModeRow>& rows, bool truth) {
  std::ostringstream csv;
  csv << "mode,aimed,rho_min,n,max,rmse,hand_max_cm,hand_rmse_cm,build_ms_per_frame,"
         "synth_us_per_frame,us_per_target,motions_per_target,pearson_error_rho,"
         "pearson_hand_rho,p\n";
  for (const auto& row : rows)
    for (const auto& g : row.accuracy.regions) {
      csv << to_string(row.mode) << "," << (row.aimed ? 1 : 0) << "," << g.threshold << ","
          << g.count << "," << detail::fmt("%.6g", g.max_error) << ","
          << detail::fmt("%.6g", g.rmse) << ","
          << (truth ? detail::fmt("%.6g", g.truth_max) : std::string()) << ","
          << (truth ? detail::fmt("%.6g", g.truth_rmse) : std::string()) << ","
          << detail::fmt("%.6g", row.build_ms_per_frame) << ","
          << (row.aimed ? std::string()  // aimed: see us_per_target
                        : detail::fmt("%.6g", 1e6 * row.accuracy.synth_seconds_per_frame))
          << "," << detail::fmt("%.6g", 1e6 * row.accuracy.seconds_per_query) << ","
          << detail::fmt("%.6g", row.accuracy.mean_syntheses) << ","
          << detail::fmt("%.6g", row.accuracy.pearson) << ","
          << (truth ? detail::fmt("%.6g", row.accuracy.truth_pearson) : std::string()) << ","
          << row.p.name() << "\n";
    }
  return csv.str();
}

std::string comparison_notes_md(const std::vector<ModeRow>& rows, bool truth) {
  std::ostringstream md;
  md << "Distance scales (standard deviation per axis times the factor):";
  bool any_aimed = false;
  for (const auto& row : rows) {
    if (row.aimed) {
      any_aimed = true;
      continue;
    }
    md << " " << to_string(row.mode) << " p = " << row.p.name() << ", factors";
    for (double f : row.axis_factors) md << " " << detail::fmt("%.2f", f);
    md << ";";
  }
  if (any_aimed) {
    md << "\nAimed targets still missing by more than 0.1% of the axes' ranges:";
    for (const auto& row : rows)
      if (row.aimed) md << " " << compare_row_name(row) << " " << row.accuracy.aim_misses << ";";
  }
  md << (truth ? "\nPearson correlation of error with rho (control error, hand 3D error):"
               : "\nPearson correlation of error with rho:");
  for (const auto& row : rows) {
    md << " " << compare_row_name(row) << " " << detail::fmt("%.2f", row.accuracy.pearson);
    if (truth) md << ", " << detail::fmt("%.2f", row.accuracy.truth_pearson);
    md << ";";
  }
  md << "\n";
  return md.str();
}

}  // namespace gmi::eval
