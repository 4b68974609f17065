#include "gmi/eval/calibration.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include "gmi/eval/evaluate.hpp"
#include "gmi/runtime/expected_error.hpp"
#include "gmi/runtime/synthesizer.hpp"
#include <cstdio>

namespace gmi::eval {

namespace {

Eigen::VectorXd ranks(const Eigen::VectorXd& v) {
  const Eigen::Index n = v.size();
  std::vector<Eigen::Index> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), Eigen::Index{0});
  std::stable_sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) { return v[a] < v[b]; });
  Eigen::VectorXd r(n);
  for (Eigen::Index k = 0; k < n;) {
    Eigen::Index e = k + 1;
    while (e < n && v[order[static_cast<std::size_t>(e)]] == v[order[static_cast<std::size_t>(k)]]) ++e;
    const double mean = 0.5 * static_cast<double>(k + e - 1) + 1;  // 1-based mean rank of the tie
    for (Eigen::Index j = k; j < e; ++j) r[order[static_cast<std::size_t>(j)]] = mean;
    k = e;
  }
  return r;
}

}  // namespace

double spearman(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  if (a.size() != b.size() || a.size() < 2) return 0;
  return pearson(ranks(a), ranks(b));
}

ErrorCalibration error_calibration(const Eigen::VectorXd& expected, const Eigen::VectorXd& lower,
                                   const Eigen::VectorXd& upper, const Eigen::VectorXd& actual,
                                   const Eigen::VectorXd& rho) {
  std::vector<Eigen::Index> keep;
  for (Eigen::Index i = 0; i < expected.size(); ++i)
    if (std::isfinite(expected[i])) keep.push_back(i);
  ErrorCalibration out;
  out.count = static_cast<int>(keep.size());
  if (keep.empty()) return out;
  Eigen::VectorXd e(out.count), a(out.count), r(out.count);
  int inside = 0;
  for (int k = 0; k < out.count; ++k) {
    const Eigen::Index i = keep[static_cast<std::size_t>(k)];
    e[k] = expected[i];
    a[k] = actual[i];
    if (rho.size() == expected.size()) r[k] = 1 - rho[i];
    if (actual[i] >= lower[i] && actual[i] <= upper[i]) ++inside;
  }
  out.spearman = spearman(e, a);
  out.coverage = static_cast<double>(inside) / out.count;
  out.mean_expected = e.mean();
  out.mean_actual = a.mean();
  if (rho.size() == expected.size()) out.spearman_rho = spearman(r, a);
  return out;
}

std::string expected_error_note(std::shared_ptr<const Model> model, const Eigen::MatrixXd& controls,
                                const Eigen::VectorXd& actual, const std::string& what) {
  const ErrorModel& em = model->error_model();
  if (!em.available() || !em.has_control() || actual.size() != controls.rows()) return "";
  Synthesizer syn(model);
  const Eigen::Index S = controls.rows();
  Eigen::VectorXd e(S), lo(S), hi(S), rho(S);
  for (Eigen::Index s = 0; s < S; ++s) {
    // The control's seen part measured on the motion, as gmi synth prints it.
    const ExpectedError x = em.measured_at(syn, controls.row(s).transpose());
    e[s] = x.control.expected;
    lo[s] = x.control.lower;
    hi[s] = x.control.upper;
    rho[s] = syn.reliability();
  }
  const ErrorCalibration c = error_calibration(e, lo, hi, actual, rho);
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "Expected %s error of the %s model (docs/method.md \"Expected error\"): Spearman "
                "%.2f with the %s (rho: %.2f), its %.0f%% intervals cover %.1f%% of the %d targets, "
                "mean %.2f against %.2f measured.\n",
                em.control_measure().c_str(), std::string(to_string(model->mode())).c_str(),
                c.spearman, what.c_str(), c.spearman_rho, 100 * em.coverage(), 100 * c.coverage,
                c.count, c.mean_expected, c.mean_actual);
  return buf;
}

}  // namespace gmi::eval
