// gmi geostat variogram | fit | krige | cv: a small gstat of our own on scattered data in R^D.
// Parsing, printing and file handling only; the work is in gmi::geostat.

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "gmi/core/error.hpp"
#include "gmi/geostat/csv.hpp"
#include "gmi/geostat/cv.hpp"
#include "gmi/geostat/fit.hpp"
#include "gmi/geostat/kriging.hpp"
#include "gmi/geostat/trend.hpp"
#include "gmi/geostat/variogram.hpp"

namespace gmi::cli {
namespace {

namespace gg = gmi::geostat;
using json = nlohmann::ordered_json;

std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::vector<double> parse_list(const std::string& text, const std::string& option) {
  std::vector<double> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || end != item.c_str() + item.size() || !std::isfinite(v))
      fail(option, "not a number: '" + item + "'", "give comma-separated numbers, e.g. 0,0.5,1");
    out.push_back(v);
  }
  if (out.empty()) fail(option, "empty list");
  return out;
}

// Options shared by every subcommand.
struct Common {
  std::string points;
  int bins = 10;
  std::string estimator = "cressie";
  bool json = false;
  gg::VariogramSettings variogram() const {
    gg::VariogramSettings s;
    s.bins = bins;
    s.estimator = estimator == "matheron"        ? gg::VariogramEstimator::matheron
                  : estimator == "cressie-gstat" ? gg::VariogramEstimator::cressie_hawkins_gstat
                                                 : gg::VariogramEstimator::cressie_hawkins;
    s.validate();
    return s;
  }
};

void add_common(CLI::App* cmd, Common& c) {
  cmd->add_option("POINTS.csv", c.points, "Samples: header c1,...,cD,value, one row per point")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--bins", c.bins, "Number of variogram bins over (0, h_max/2]")
      ->default_val(10)
      ->check(CLI::PositiveNumber);
  cmd->add_option("--estimator", c.estimator,
                  "cressie (Cressie-Hawkins, 3-term constant), cressie-gstat (gstat's 2-term), "
                  "matheron")
      ->default_val("cressie")
      ->check(CLI::IsMember({"cressie", "cressie-gstat", "matheron"}));
  cmd->add_flag("--json", c.json, "Print JSON instead of text");
}

// How the model is chosen: given theta, a fixed exponent, or leave-one-out over candidates.
struct ModelChoice {
  std::string p = "auto";  // gg::ShapeChoice::parse: auto | sph | a stable exponent in (0, 2]
  std::string candidates = "sph,0.5,1,1.5,2";
  std::string theta;  // "a,b,c" or empty
};

void add_model_options(CLI::App* cmd, ModelChoice& m, bool with_theta) {
  cmd->add_option("--p", m.p,
                  std::string(kShapeChoiceHelp) +
                      "; auto chooses by leave-one-out cross-validation (two-step, trend "
                      "refitted per fold)")
      ->capture_default_str()
      ->check(shape_choice_check());
  cmd->add_option("--candidates", m.candidates, "Exponents tried by --p auto (sph or (0, 2])")
      ->capture_default_str();
  if (with_theta)
    cmd->add_option(
        "--theta", m.theta,
        "Use these theta0,theta1,theta2 (nugget, partial sill, range) instead of fitting; "
        "needs a fixed --p");
}

struct Chosen {
  gg::FitResult fit;
  bool fitted = true;
  std::unique_ptr<gg::PSelection> selection;  // when --p auto ran
};

// "sph,0.5,1" -> shapes, each read by gg::VariogramShape::parse.
std::vector<gg::VariogramShape> parse_shapes(const std::string& text, const std::string& option) {
  std::vector<gg::VariogramShape> out;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    std::size_t end = text.find(',', pos);
    if (end == std::string::npos) end = text.size();
    out.push_back(gg::VariogramShape::parse(text.substr(pos, end - pos), option));
    pos = end + 1;
  }
  return out;
}

Chosen choose(const gg::PointData& data, const gg::EmpiricalVariogram& v, const ModelChoice& m,
              const Common& c) {
  Chosen out;
  const gg::ShapeChoice choice = gg::ShapeChoice::parse(m.p, "--p");
  if (!m.theta.empty()) {
    if (choice.is_auto()) fail("--theta", "needs a fixed exponent", "add --p sph or --p 1.5");
    const auto t = parse_list(m.theta, "--theta");
    if (t.size() != 3)
      fail("--theta", "expected 3 numbers theta0,theta1,theta2, got " + std::to_string(t.size()));
    out.fit.model = gg::VariogramModel::from(*choice.fixed, t[0], t[1], t[2]);
    out.fit.model.validate();
    out.fit.objective = gg::cressie_objective(v, out.fit.model);
    out.fitted = false;
    return out;
  }
  if (choice.fixed) {
    out.fit = gg::fit_variogram(v, *choice.fixed);
    return out;
  }
  gg::PSelectionSettings s;
  s.candidates = parse_shapes(m.candidates, "--candidates");
  s.variogram = c.variogram();
  out.selection = std::make_unique<gg::PSelection>(gg::select_p(data.points, data.values, s));
  out.fit = out.selection->best_fit();
  return out;
}

void warn(const gg::FitResult& f) {
  if (!f.warning.empty()) std::fprintf(stderr, "gmi: warning: %s\n", f.warning.c_str());
}

json model_json(const gg::FitResult& f) {
  json j;
  j["model"] = f.model.name();
  j["p"] = f.model.exponent();
  j["theta"] = {f.model.theta0, f.model.theta1, f.model.theta2};
  j["cressie_objective"] = f.objective;
  j["linear_fallback"] = f.linear_fallback;
  j["flat"] = f.flat;
  if (!f.warning.empty()) j["warning"] = f.warning;
  return j;
}

std::string model_text(const gg::VariogramModel& m) {
  return m.name() + " theta0=" + num(m.theta0) + " theta1=" + num(m.theta1) +
         " theta2=" + num(m.theta2);
}

struct Prepared {
  gg::PointData data;
  Eigen::MatrixXd coef, resid;
  gg::EmpiricalVariogram variogram;
};

Prepared prepare(const Common& c) {
  Prepared p;
  p.data = gg::read_points_csv(c.points);
  const gg::TrendDesign design(p.data.points);
  p.coef.resize(design.dim() + 1, 1);
  p.resid.resize(design.size(), 1);
  design.fit(p.data.values, p.coef, p.resid);
  p.variogram = gg::PairBinning(p.data.points, c.variogram()).compute(p.resid.col(0));
  return p;
}

void run_variogram(const Common& c) {
  const Prepared p = prepare(c);
  const auto& v = p.variogram;
  if (c.json) {
    json j;
    j["n"] = p.data.points.rows();
    j["D"] = p.data.points.cols();
    j["h_max"] = v.h_max;
    j["h_step"] = v.h_step;
    j["trend"] = std::vector<double>(p.coef.data(), p.coef.data() + p.coef.size());
    j["bins"] = json::array();
    for (std::size_t u = 0; u < v.count.size(); ++u) {
      const auto b = static_cast<Eigen::Index>(u);
      j["bins"].push_back({{"u", u + 1},
                           {"lower", v.h_step * static_cast<double>(u)},
                           {"upper", v.h_step * static_cast<double>(u + 1)},
                           {"center", v.center[b]},
                           {"np", v.count[u]},
                           {"mean_dist", v.mean_distance[b]},
                           {"gamma", v.gamma[b]}});
    }
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::cout << "# n=" << p.data.points.rows() << " D=" << p.data.points.cols()
            << " h_max=" << num(v.h_max) << " h_step=" << num(v.h_step)
            << " estimator=" << c.estimator << "\n";
  std::cout << "u,lower,upper,center,np,mean_dist,gamma\n";
  for (std::size_t u = 0; u < v.count.size(); ++u) {
    const auto b = static_cast<Eigen::Index>(u);
    std::cout << u + 1 << "," << num(v.h_step * static_cast<double>(u)) << ","
              << num(v.h_step * static_cast<double>(u + 1)) << "," << num(v.center[b]) << ","
              << v.count[u] << "," << (v.count[u] ? num(v.mean_distance[b]) : "NA") << ","
              << (v.count[u] ? num(v.gamma[b]) : "NA") << "\n";
  }
}

void run_fit(const Common& c, const ModelChoice& m) {
  const Prepared p = prepare(c);
  const Chosen ch = choose(p.data, p.variogram, m, c);
  warn(ch.fit);
  const auto box = gg::FitBox::for_variogram(p.variogram);
  if (c.json) {
    json j = model_json(ch.fit);
    j["box"] = {
        {box.lower[0], box.upper[0]}, {box.lower[1], box.upper[1]}, {box.lower[2], box.upper[2]}};
    if (ch.selection) {
      j["candidates"] = json::array();
      for (std::size_t k = 0; k < ch.selection->fits.size(); ++k) {
        json e = model_json(ch.selection->fits[k]);
        e["loo_rmse"] = ch.selection->loo[k].rmse;
        j["candidates"].push_back(e);
      }
      j["selected_by"] = "loo_twostep_refit";
    }
    std::cout << j.dump(2) << "\n";
    return;
  }
  if (ch.selection) {
    std::cout << "model,p,theta0,theta1,theta2,cressie_objective,loo_rmse_twostep_refit\n";
    for (std::size_t k = 0; k < ch.selection->fits.size(); ++k) {
      const auto& f = ch.selection->fits[k];
      std::cout << f.model.name() << "," << num(f.model.exponent()) << "," << num(f.model.theta0)
                << "," << num(f.model.theta1) << "," << num(f.model.theta2) << ","
                << num(f.objective) << "," << num(ch.selection->loo[k].rmse)
                << (k == ch.selection->best ? "  <- selected" : "") << "\n";
    }
  } else {
    std::cout << model_text(ch.fit.model) << " Q=" << num(ch.fit.objective) << "\n";
  }
}

void run_krige(const Common& c, const ModelChoice& m, const std::string& query_path, bool universal,
               bool weights) {
  const Prepared p = prepare(c);
  const Eigen::MatrixXd q = gg::read_queries_csv(query_path, p.data.points.cols());
  const Chosen ch = choose(p.data, p.variogram, m, c);
  warn(ch.fit);
  gg::KrigingSettings ks;
  ks.form = universal ? gg::KrigingForm::universal : gg::KrigingForm::ordinary;
  const gg::KrigingSystem sys(p.data.points, ch.fit.model, ks);
  const Eigen::VectorXd& v = universal ? p.data.values : Eigen::VectorXd(p.resid.col(0));
  gg::KrigingWorkspace ws(sys);
  Eigen::VectorXd g(sys.size()), t(1);
  json j;
  j["form"] = universal ? "universal" : "two-step";
  j["model"] = model_json(ch.fit);
  j["rcond"] = sys.rcond();
  j["queries"] = json::array();
  if (!c.json) {
    std::cout << "# " << (universal ? "universal" : "two-step") << " kriging, "
              << model_text(ch.fit.model) << ", rcond=" << num(sys.rcond()) << "\n";
    std::cout << "k";
    for (Eigen::Index a = 0; a < q.cols(); ++a) std::cout << ",c" << a + 1;
    std::cout << (universal ? "" : ",trend") << ",prediction,variance,reliability";
    for (Eigen::Index a = 0; a < sys.drift_terms(); ++a) std::cout << ",lagrange" << a;
    if (weights)
      for (Eigen::Index i = 0; i < sys.size(); ++i) std::cout << ",w" << i + 1;
    std::cout << "\n";
  }
  for (Eigen::Index k = 0; k < q.rows(); ++k) {
    const Eigen::VectorXd x = q.row(k).transpose();
    sys.gamma_star(x, g);
    sys.solve(x, g, ws);
    double trend = 0;
    if (!universal) {
      gg::evaluate_trend(p.coef, x, t);
      trend = t[0];
    }
    const double pred = trend + ws.weights().dot(v);
    const double var = sys.variance(x, ws);
    const double rho = gg::reliability(var, ch.fit.model);
    if (c.json) {
      json e{{"k", k + 1}, {"c", std::vector<double>(x.data(), x.data() + x.size())}};
      if (!universal) e["trend"] = trend;
      e["prediction"] = pred;
      e["variance"] = var;
      e["reliability"] = rho;
      const Eigen::VectorXd mu = ws.multipliers();
      e["lagrange"] = std::vector<double>(mu.data(), mu.data() + mu.size());
      if (weights) {
        const Eigen::VectorXd w = ws.weights();
        e["weights"] = std::vector<double>(w.data(), w.data() + w.size());
      }
      j["queries"].push_back(e);
      continue;
    }
    std::cout << k + 1;
    for (Eigen::Index a = 0; a < x.size(); ++a) std::cout << "," << num(x[a]);
    if (!universal) std::cout << "," << num(trend);
    std::cout << "," << num(pred) << "," << num(var) << "," << num(rho);
    for (Eigen::Index a = 0; a < sys.drift_terms(); ++a)
      std::cout << "," << num(ws.multipliers()[a]);
    if (weights)
      for (Eigen::Index i = 0; i < sys.size(); ++i) std::cout << "," << num(ws.weights()[i]);
    std::cout << "\n";
  }
  if (c.json) std::cout << j.dump(2) << "\n";
}

void run_cv(const Common& c, const ModelChoice& m, const std::string& variant) {
  const Prepared p = prepare(c);
  const Chosen ch = choose(p.data, p.variogram, m, c);
  warn(ch.fit);
  std::vector<std::pair<std::string, gg::LooVariant>> variants;
  if (variant == "refit" || variant == "all")
    variants.push_back({"twostep_refit", gg::LooVariant::two_step_refit});
  if (variant == "fixed" || variant == "all")
    variants.push_back({"twostep_fixedtrend", gg::LooVariant::two_step_fixed_trend});
  if (variant == "uk" || variant == "all") variants.push_back({"uk", gg::LooVariant::universal});
  std::vector<gg::LooResult> res;
  for (const auto& [name, v] : variants)
    res.push_back(gg::leave_one_out(p.data.points, p.data.values, ch.fit.model, v));
  if (c.json) {
    json j;
    j["model"] = model_json(ch.fit);
    for (std::size_t k = 0; k < variants.size(); ++k) {
      const auto& r = res[k];
      j[variants[k].first] = {
          {"rmse", r.rmse},
          {"prediction",
           std::vector<double>(r.prediction.data(), r.prediction.data() + r.prediction.size())},
          {"error", std::vector<double>(r.error.data(), r.error.data() + r.error.size())},
          {"variance",
           std::vector<double>(r.variance.data(), r.variance.data() + r.variance.size())}};
    }
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::cout << "# " << model_text(ch.fit.model) << "\n";
  for (std::size_t k = 0; k < variants.size(); ++k)
    std::cout << "# rmse_" << variants[k].first << "=" << num(res[k].rmse) << "\n";
  std::cout << "i,observed";
  for (const auto& [name, v] : variants)
    std::cout << "," << name << "_pred," << name << "_err," << name << "_var";
  std::cout << "\n";
  for (Eigen::Index i = 0; i < p.data.values.size(); ++i) {
    std::cout << i + 1 << "," << num(p.data.values[i]);
    for (const auto& r : res)
      std::cout << "," << num(r.prediction[i]) << "," << num(r.error[i]) << ","
                << num(r.variance[i]);
    std::cout << "\n";
  }
}

}  // namespace

void register_geostat(CLI::App& app) {
  auto* geo = app.add_subcommand("geostat",
                                 "Geostatistics on scattered data in R^D (any D): variogram, model "
                                 "fit, kriging, cross-validation.\n"
                                 "Input CSV: header c1,...,cD,value (any names), one row per "
                                 "point. The trend is a least-squares\n"
                                 "hyperplane; the variogram is of its residuals.");
  geo->require_subcommand(1);

  struct State {
    Common common;
    ModelChoice model;
    std::string query, variant = "all";
    bool universal = false, weights = false;
  };
  auto st = std::make_shared<State>();

  auto* var = geo->add_subcommand(
      "variogram",
      "Experimental variogram of the trend residuals (gstat's upper-inclusive bins).\n"
      "Example: gmi geostat variogram points.csv --json");
  add_common(var, st->common);
  var->callback([st] { run_variogram(st->common); });

  auto* fit = geo->add_subcommand("fit",
                                  "Fit a variogram model by Cressie's weighted criterion; with "
                                  "--p auto (the default) choose p by leave-one-out.\n"
                                  "Example: gmi geostat fit points.csv --p 1.5\n"
                                  "         gmi geostat fit points.csv --p sph\n"
                                  "         gmi geostat fit points.csv --p auto --json");
  add_common(fit, st->common);
  add_model_options(fit, st->model, false);
  fit->callback([st] { run_fit(st->common, st->model); });

  auto* krige = geo->add_subcommand(
      "krige",
      "Predict at query points: prediction, kriging variance, reliability (and weights).\n"
      "Example: gmi geostat krige points.csv --query q.csv --p sph --theta 0,0.08,1.2 "
      "--weights");
  add_common(krige, st->common);
  add_model_options(krige, st->model, true);
  krige->add_option("--query", st->query, "Query points: header c1,...,cD")
      ->required()
      ->check(CLI::ExistingFile);
  krige->add_flag("--universal", st->universal,
                  "Textbook universal kriging (drift in the system) instead of two-step");
  krige->add_flag("--weights", st->weights, "Also print the kriging weights");
  krige->callback(
      [st] { run_krige(st->common, st->model, st->query, st->universal, st->weights); });

  auto* cv = geo->add_subcommand(
      "cv",
      "Leave-one-out cross-validation with theta fixed: two-step (trend refitted or fixed) and "
      "universal.\n"
      "Example: gmi geostat cv points.csv --p 2 --variant refit");
  add_common(cv, st->common);
  add_model_options(cv, st->model, true);
  cv->add_option("--variant", st->variant, "refit, fixed, uk or all")
      ->default_val("all")
      ->check(CLI::IsMember({"refit", "fixed", "uk", "all"}));
  cv->callback([st] { run_cv(st->common, st->model, st->variant); });
}

}  // namespace gmi::cli
