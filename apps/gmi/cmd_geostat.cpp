// gmi geostat variogram | fit | krige | cv: a small gstat of our own on scattered data in R^D.
// Parsing, printing and file handling only; the work is in gmi::geostat.
//
// Output: plain CSV on stdout (one header line, then rows; read.csv and pandas read it as it is),
// numbers in the shortest form that reads back to the same double (std::to_chars's characters,
// written by gg::write_shortest); the model summary goes to stderr as "# ..." lines. --json
// prints one JSON document on stdout instead.

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "commands.hpp"
#include "gmi/core/error.hpp"
#include "gmi/core/progress.hpp"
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

// Appends the shortest decimal that reads back to v exactly (-0 as 0).
void put(std::string& out, double v) {
  if (v == 0) v = 0;
  char buf[gg::kShortestChars];
  out.append(buf, gg::write_shortest(buf, v));
}

// True when text holds only digits, signs, points, exponents and commas (a row of plain numbers).
// (No early exit: the compiler vectorizes the loop, which runs on every row of `krige`.)
bool plain_numbers(std::string_view text) {
  unsigned bad = 0;
  for (const char c : text) {
    const auto ch = static_cast<unsigned char>(c);
    bad |= static_cast<unsigned>(
        !(static_cast<unsigned char>(ch - '0') <= 9 || ch == '.' || ch == ',' || ch == '-' ||
          ch == '+' || ch == 'e' || ch == 'E'));
  }
  return bad == 0;
}

// Appends the decimal digits of a non-negative index.
void put_index(std::string& out, Eigen::Index k) {
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof buf, k);
  out.append(buf, r.ptr);
}

std::string num(double v) {
  std::string s;
  put(s, v);
  return s;
}

// Refuses to print a non-finite number (the output would not read back as data).
void check_finite(double v, const std::string& what) {
  if (!std::isfinite(v))
    fail("geostat", what + " is not finite (" + num(v) + ")",
         "the values or coordinates are too large or too close together for double precision; "
         "rescale them");
}

// Refuses to print when any prediction or variance is not finite (naming the first such query).
void check_all_finite(const Eigen::VectorXd& pred, const Eigen::VectorXd& var) {
  for (Eigen::Index k = 0; k < pred.size(); ++k) {
    if (!std::isfinite(pred[k]))
      check_finite(pred[k], "the prediction at query " + std::to_string(k + 1));
    if (!std::isfinite(var[k]))
      check_finite(var[k], "the kriging variance at query " + std::to_string(k + 1));
  }
}

void print_stdout(const std::string& text) {
  std::fwrite(text.data(), 1, text.size(), stdout);
  std::fflush(stdout);
}

// Text for stdout, written straight into a buffer and printed in pieces of 64 KiB (the rows of
// `krige`: the output at 10,000 queries is over a megabyte, and one string would cost its page
// faults; std::string's appends cost more than the numbers' to_chars). room(n) before writing up
// to n characters.
class RowWriter {
 public:
  static constexpr std::size_t kChunk = std::size_t{1} << 16;
  RowWriter() : buf_(new char[2 * kChunk]), size_(2 * kChunk), end_(0) {}
  void room(std::size_t n) {
    if (end_ + n > size_) {
      flush();
      if (n > size_) buf_.reset(new char[size_ = n]);
    }
  }
  void text(std::string_view t) {
    room(t.size());
    std::memcpy(buf_.get() + end_, t.data(), t.size());
    end_ += t.size();
  }
  void ch(char c) { buf_[end_++] = c; }  // after room()
  void number(double v) {                // after room(kNumber): std::to_chars's characters
    if (v == 0) v = 0;
    end_ = static_cast<std::size_t>(gmi::geostat::write_shortest(buf_.get() + end_, v) - buf_.get());
  }
  void index(Eigen::Index k) {  // after room(kNumber)
    end_ = static_cast<std::size_t>(
        std::to_chars(buf_.get() + end_, buf_.get() + end_ + kNumber, k).ptr - buf_.get());
  }
  // Prints the first 64 KiB once there are more and keeps the rest (stdio passes most of a piece
  // this size straight to the file).
  void maybe_flush() {
    if (end_ < kChunk) return;
    std::fwrite(buf_.get(), 1, kChunk, stdout);
    end_ -= kChunk;
    std::memmove(buf_.get(), buf_.get() + kChunk, end_);
  }
  void flush() {
    std::fwrite(buf_.get(), 1, end_, stdout);
    std::fflush(stdout);
    end_ = 0;
  }
  static constexpr std::size_t kNumber = gmi::geostat::kShortestChars;  // 24 at most are used

 private:
  std::unique_ptr<char[]> buf_;
  std::size_t size_, end_;
};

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
  cmd->add_option("--bins", c.bins,
                  "Number of variogram bins over (0, h_max/2], 1 to " +
                      std::to_string(gg::VariogramSettings::kMaxBins))
      ->default_val(10)
      ->check(CLI::Range(1, gg::VariogramSettings::kMaxBins));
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
  // Progress only where it takes long enough to matter (each candidate costs ~N^3 flops).
  SilentProgress silent;
  TerminalProgress terminal;
  Progress& progress = data.points.rows() >= 1000 ? static_cast<Progress&>(terminal)
                                                  : static_cast<Progress&>(silent);
  out.selection =
      std::make_unique<gg::PSelection>(gg::select_p(data.points, data.values, s, progress));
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
  std::fprintf(stderr, "# n=%lld D=%lld h_max=%s h_step=%s estimator=%s\n",
               static_cast<long long>(p.data.points.rows()),
               static_cast<long long>(p.data.points.cols()), num(v.h_max).c_str(),
               num(v.h_step).c_str(), c.estimator.c_str());
  std::string out = "u,lower,upper,center,np,mean_dist,gamma\n";
  for (std::size_t u = 0; u < v.count.size(); ++u) {
    const auto b = static_cast<Eigen::Index>(u);
    check_finite(v.gamma[b], "the semivariance of bin " + std::to_string(u + 1));
    out += std::to_string(u + 1) + "," + num(v.h_step * static_cast<double>(u)) + "," +
           num(v.h_step * static_cast<double>(u + 1)) + "," + num(v.center[b]) + "," +
           std::to_string(v.count[u]) + "," + (v.count[u] ? num(v.mean_distance[b]) : "NA") + "," +
           (v.count[u] ? num(v.gamma[b]) : "NA") + "\n";
  }
  print_stdout(out);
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
  std::string out = "model,p,theta0,theta1,theta2,cressie_objective";
  if (ch.selection) out += ",loo_rmse_twostep_refit,selected";
  out += "\n";
  auto row = [&](const gg::FitResult& f) {
    out += f.model.name() + "," + num(f.model.exponent()) + "," + num(f.model.theta0) + "," +
           num(f.model.theta1) + "," + num(f.model.theta2) + "," + num(f.objective);
  };
  if (ch.selection) {
    for (std::size_t k = 0; k < ch.selection->fits.size(); ++k) {
      row(ch.selection->fits[k]);
      out += "," + num(ch.selection->loo[k].rmse) + (k == ch.selection->best ? ",1\n" : ",0\n");
    }
  } else {
    row(ch.fit);
    out += "\n";
  }
  print_stdout(out);
}

// What krige prints per query, and how: the system, the options, the query table.
struct KrigeOutput {
  const gg::KrigingSystem& sys;
  const gg::VariogramModel& model;
  const gg::NumericTable& queries;
  bool universal, multipliers, weights;
  Eigen::Index n() const { return sys.size(); }
  Eigen::Index drift() const { return sys.drift_terms(); }
};

// The --json document up to its query array (reopened for the rows).
std::string json_head(const char* form, const Chosen& ch, const gg::KrigingSystem& sys) {
  json head;
  head["form"] = form;
  head["model"] = model_json(ch.fit);
  head["rcond"] = sys.rcond();
  std::string h = head.dump();
  h.pop_back();  // reopen the object for the query array
  return h + ",\"queries\":[";
}

std::string csv_header(const KrigeOutput& o) {
  std::string out = "k";
  for (Eigen::Index a = 0; a < o.queries.data.cols(); ++a) out += ",c" + std::to_string(a + 1);
  out += o.universal ? "" : ",trend";
  out += ",prediction,variance,reliability";
  if (o.multipliers)
    for (Eigen::Index a = 0; a < o.drift(); ++a) out += ",lagrange" + std::to_string(a);
  if (o.weights)
    for (Eigen::Index i = 0; i < o.n(); ++i) out += ",w" + std::to_string(i + 1);
  out += "\n";
  return out;
}

// One block of queries from k0: its trend, prediction and weights (the solution's first n rows,
// when asked for) by j in the block; every query's variance and multipliers by k.
struct KrigeBlock {
  Eigen::Index k0;
  const Eigen::VectorXd& trend;
  const Eigen::VectorXd& pred;
  const Eigen::VectorXd& var_all;
  const Eigen::MatrixXd& mult_all;
  const Eigen::MatrixXd& sol;
};

// Query k0 + j as one JSON object on its own line. Written by hand, not with nlohmann (as the
// rest of gmi's JSON): nlohmann made `krige --json` on 10,000 queries 2.0x (a query at a time)
// to 3.3x (one document) slower, and 3.2x to 4.5x with --weights (docs/architecture.md).
void json_row(std::string& out, const KrigeOutput& o, const KrigeBlock& r, Eigen::Index j) {
  const Eigen::Index k = r.k0 + j, d = o.queries.data.cols();
  const double rho = gg::reliability(r.var_all[k], o.model);
  out += k == 0 ? "\n{\"k\":" : ",\n{\"k\":";
  put_index(out, k + 1);
  out += ",\"c\":[";
  for (Eigen::Index a = 0; a < d; ++a) {
    if (a) out += ',';
    put(out, o.queries.data(k, a));
  }
  out += "]";
  if (!o.universal) out += ",\"trend\":", put(out, r.trend[j]);
  out += ",\"prediction\":", put(out, r.pred[j]);
  out += ",\"variance\":", put(out, r.var_all[k]);
  out += ",\"reliability\":", put(out, rho);
  if (o.multipliers) {
    out += ",\"lagrange\":[";
    for (Eigen::Index a = 0; a < o.drift(); ++a) {
      if (a) out += ',';
      put(out, r.mult_all(a, k));
    }
    out += "]";
  }
  if (o.weights) {
    out += ",\"weights\":[";
    for (Eigen::Index i = 0; i < o.n(); ++i) {
      if (i) out += ',';
      put(out, r.sol(i, j));
    }
    out += "]";
  }
  out += "}";
}

// Query k0 + j as one CSV row.
void csv_row(RowWriter& rows, const KrigeOutput& o, const KrigeBlock& r, Eigen::Index j) {
  const Eigen::Index k = r.k0 + j, d = o.queries.data.cols(), n = o.n();
  const double rho = gg::reliability(r.var_all[k], o.model);
  // The coordinates as the query file wrote them when the row is plain numbers (no blanks,
  // quotes or hex), else each in the shortest form: either reads back to the same doubles.
  const std::string_view row = o.queries.row_text(k);
  const bool as_written = plain_numbers(row);
  const std::size_t fields = static_cast<std::size_t>(
      5 + (as_written ? 0 : d) + (o.multipliers ? o.drift() : 0) + (o.weights ? n : 0));
  rows.room(row.size() + 1 + fields * (RowWriter::kNumber + 1));
  rows.index(k + 1);
  if (as_written) {
    rows.ch(',');
    rows.text(row);
  } else {
    for (Eigen::Index a = 0; a < d; ++a) rows.ch(','), rows.number(o.queries.data(k, a));
  }
  if (!o.universal) rows.ch(','), rows.number(r.trend[j]);
  rows.ch(','), rows.number(r.pred[j]);
  rows.ch(','), rows.number(r.var_all[k]);
  rows.ch(','), rows.number(rho);
  if (o.multipliers)
    for (Eigen::Index a = 0; a < o.drift(); ++a) rows.ch(','), rows.number(r.mult_all(a, k));
  if (o.weights)
    for (Eigen::Index i = 0; i < n; ++i) rows.ch(','), rows.number(r.sol(i, j));
  rows.ch('\n');
}

// Queries [k0, k0 + b): the trend (two-step; else zero), the prediction with it, and the weights
// when asked for (sol, sol_var).
void solve_block(const KrigeOutput& o, const Eigen::MatrixXd& coef, Eigen::Index k0,
                 Eigen::Index b, const Eigen::VectorXd& pred_all, Eigen::VectorXd& trend,
                 Eigen::VectorXd& pred, Eigen::MatrixXd& sol, Eigen::VectorXd& sol_var) {
  const auto qb = o.queries.data.middleRows(k0, b);
  pred = pred_all.segment(k0, b);
  if (o.weights) {
    sol.resize(o.n() + o.drift(), b);
    sol_var.resize(b);
    o.sys.solve_batch(qb, sol, sol_var);
  }
  trend.setZero(b);
  if (!o.universal) {
    trend = qb * coef.bottomRows(o.queries.data.cols()).col(0);
    trend.array() += coef(0, 0);
    pred += trend;
  }
}

void run_krige(const Common& c, const ModelChoice& m, const std::string& query_path, bool universal,
               bool multipliers, bool weights) {
  const Prepared p = prepare(c);
  const gg::NumericTable query_table = gg::read_queries_table(query_path, p.data.points.cols());
  const Eigen::MatrixXd& q = query_table.data;
  const Chosen ch = choose(p.data, p.variogram, m, c);
  warn(ch.fit);
  gg::KrigingSettings ks;
  ks.form = universal ? gg::KrigingForm::universal : gg::KrigingForm::ordinary;
  const gg::KrigingSystem sys(p.data.points, ch.fit.model, ks);
  const Eigen::VectorXd v = universal ? p.data.values : Eigen::VectorXd(p.resid.col(0));
  const Eigen::Index n = sys.size(), np = n + sys.drift_terms(), nq = q.rows();
  const char* form = universal ? "universal" : "two-step";
  std::fprintf(stderr, "# %s kriging, %s, rcond=%s\n", form, model_text(ch.fit.model).c_str(),
               num(sys.rcond()).c_str());
  multipliers = multipliers || weights;  // the weights come with the rest of the solution
  const KrigeOutput o{sys, ch.fit.model, query_table, universal, multipliers, weights};

  // Predictions and variances of every query first (gg::KrigingBatch: the covariance form, one
  // triangular product a query, no solve), all checked before anything is printed; the weights,
  // when asked for, from one LU solve with a block of right-hand sides, the block's buffers
  // (about 2^14 numbers) in cache.
  const Eigen::Index block = std::clamp<Eigen::Index>((Eigen::Index{1} << 14) / np, 16, 256);
  const double work = static_cast<double>(np) * static_cast<double>(np) * static_cast<double>(nq);
  SilentProgress silent;
  TerminalProgress terminal;
  Progress& progress =
      work > 4e9 ? static_cast<Progress&>(terminal) : static_cast<Progress&>(silent);
  progress.stage("kriging " + std::to_string(nq) + " queries", static_cast<std::size_t>(nq));
  const gg::KrigingBatch batch(sys, v);
  Eigen::VectorXd pred_all(nq), var_all(nq);
  Eigen::MatrixXd mult_all(multipliers ? np - n : 0, multipliers ? nq : 0);
  // (Computing and formatting in parts on two threads was slower on the 2-core development
  // machine, CPU and wall: one thread.)
  batch.run(q, pred_all, var_all, mult_all);
  check_all_finite(pred_all, var_all);
  // The rows, printed whenever the text passes 64 KiB (the whole output at 10,000 queries is
  // over a megabyte: one buffer would cost its page faults). --json builds its text in `out`,
  // CSV in `rows`.
  constexpr std::size_t kChunk = RowWriter::kChunk;
  RowWriter rows;
  std::string out;
  if (c.json) {
    out = json_head(form, ch, sys);
    out.reserve(out.size() + 2 * kChunk);
  } else {
    rows.text(csv_header(o));
  }
  Eigen::MatrixXd sol;
  Eigen::VectorXd trend, pred, sol_var;
  for (Eigen::Index k0 = 0; k0 < nq; k0 += block) {
    const Eigen::Index b = std::min(block, nq - k0);
    solve_block(o, p.coef, k0, b, pred_all, trend, pred, sol, sol_var);
    const KrigeBlock r{k0, trend, pred, var_all, mult_all, sol};
    for (Eigen::Index j = 0; j < b; ++j) {
      if (c.json)
        json_row(out, o, r, j);
      else
        csv_row(rows, o, r, j);
    }
    if (c.json && out.size() >= kChunk) {
      print_stdout(out);
      out.clear();
    }
    rows.maybe_flush();
    progress.step(static_cast<std::size_t>(k0 + b));
  }
  progress.finish();
  if (c.json) {
    out += "\n]}\n";
    print_stdout(out);
  } else {
    rows.flush();
  }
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
  // One factorization for every variant (closed-form leave-one-out).
  const gg::LooSystem loo(p.data.points, ch.fit.model);
  std::vector<gg::LooResult> res;
  for (const auto& [name, v] : variants) {
    res.push_back(loo.run(p.data.values, v));
    for (Eigen::Index i = 0; i < p.data.values.size(); ++i) {
      check_finite(res.back().prediction[i],
                   "the " + name + " prediction of sample " + std::to_string(i + 1));
      check_finite(res.back().variance[i],
                   "the " + name + " variance of sample " + std::to_string(i + 1));
    }
  }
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
    print_stdout(j.dump(2) + "\n");
    return;
  }
  std::fprintf(stderr, "# %s\n", model_text(ch.fit.model).c_str());
  for (std::size_t k = 0; k < variants.size(); ++k)
    std::fprintf(stderr, "# rmse_%s=%s\n", variants[k].first.c_str(), num(res[k].rmse).c_str());
  std::string out = "i,observed";
  for (const auto& [name, v] : variants)
    out += "," + name + "_pred," + name + "_err," + name + "_var";
  out += "\n";
  for (Eigen::Index i = 0; i < p.data.values.size(); ++i) {
    out += std::to_string(i + 1) + ",";
    put(out, p.data.values[i]);
    for (const auto& r : res) {
      out += ',', put(out, r.prediction[i]);
      out += ',', put(out, r.error[i]);
      out += ',', put(out, r.variance[i]);
    }
    out += '\n';
  }
  print_stdout(out);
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
    bool universal = false, multipliers = false, weights = false;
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
      "Predict at query points. CSV columns: k, the query's coordinates (as the query file "
      "wrote them),\ntrend (two-step only), prediction, variance, reliability; --multipliers "
      "adds lagrange0..,\n--weights the multipliers and w1..wN. The model summary goes to "
      "stderr.\n"
      "Example: gmi geostat krige points.csv --query q.csv --p sph --theta 0,0.08,1.2 "
      "--weights");
  add_common(krige, st->common);
  add_model_options(krige, st->model, true);
  krige->add_option("--query", st->query, "Query points: header c1,...,cD")
      ->required()
      ->check(CLI::ExistingFile);
  krige->add_flag("--universal", st->universal,
                  "Textbook universal kriging (drift in the system) instead of two-step");
  krige->add_flag("--multipliers", st->multipliers,
                  "Also print the Lagrange multipliers of the drift (lagrange0..)");
  krige->add_flag("--weights", st->weights,
                  "Also print the kriging weights w1..wN (and the multipliers)");
  krige->callback([st] {
    run_krige(st->common, st->model, st->query, st->universal, st->multipliers, st->weights);
  });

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
