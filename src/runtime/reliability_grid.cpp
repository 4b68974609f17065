#include "gmi/runtime/reliability_grid.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "gmi/core/error.hpp"
#include "gmi/core/limits.hpp"
#include "gmi/runtime/synthesizer.hpp"

namespace gmi::interp {

namespace {

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// Resolves a NaN end to the model's bound and checks the range.
void resolve_range(double& lo, double& hi, double bound_lo, double bound_hi, const char* lo_name,
                   const char* hi_name) {
  if (std::isnan(lo)) lo = bound_lo;
  if (std::isnan(hi)) hi = bound_hi;
  if (!std::isfinite(lo)) fail(std::string("grid ") + lo_name, "is not finite");
  if (!std::isfinite(hi)) fail(std::string("grid ") + hi_name, "is not finite");
  if (!(lo < hi))
    fail(std::string("grid ") + lo_name + ", " + hi_name,
         "the range [" + num(lo) + ", " + num(hi) + "] is empty",
         "give lo < hi (the model's samples all share this axis's value: set the range)");
  if (!std::isfinite(hi - lo))
    fail(std::string("grid ") + lo_name + ", " + hi_name,
         "the range [" + num(lo) + ", " + num(hi) + "] is too wide: its width overflows",
         "give a range narrower than 1.7e308");
}

}  // namespace

ReliabilityGrid reliability_grid(const Model& model, const GridSpec& spec) {
  const int D = model.dimension();
  ReliabilityGrid out;
  GridSpec& s = out.spec;
  s = spec;
  if (D < 2)
    fail("grid axes", "the model has " + std::to_string(D) + " control axis; a map needs two");
  auto check_axis = [&](int a, const char* name) {
    if (a < 0 || a >= D)
      fail(std::string("grid ") + name, "axis " + std::to_string(a) +
                                            " is not one of the model's " + std::to_string(D) +
                                            " axes (0 to " + std::to_string(D - 1) + ")");
  };
  check_axis(s.axis_x, "axis_x");
  check_axis(s.axis_y, "axis_y");
  if (s.axis_x == s.axis_y)
    fail("grid axis_x, axis_y", "both are axis " + std::to_string(s.axis_x),
         "choose two different axes");
  if (s.fixed.size() == 0) {
    s.fixed = 0.5 * (model.lower() + model.upper());
  } else if (s.fixed.size() != D) {
    fail("grid fixed", "has " + std::to_string(s.fixed.size()) + " value(s), the model has " +
                           std::to_string(D) + " axes");
  }
  for (int d = 0; d < D; ++d)
    if (d != s.axis_x && d != s.axis_y && !std::isfinite(s.fixed[d]))
      fail("grid fixed", "axis '" + model.axes()[d] + "' is not finite");
  resolve_range(s.x_min, s.x_max, model.lower()[s.axis_x], model.upper()[s.axis_x], "x_min",
                "x_max");
  resolve_range(s.y_min, s.y_max, model.lower()[s.axis_y], model.upper()[s.axis_y], "y_min",
                "y_max");
  if (s.nx < 2) fail("grid nx", std::to_string(s.nx) + " cells; need at least 2");
  if (s.ny < 2) fail("grid ny", std::to_string(s.ny) + " cells; need at least 2");
  if (static_cast<long long>(s.nx) * s.ny > limits::kMaxGridCells)
    fail("grid nx, ny", std::to_string(s.nx) + " x " + std::to_string(s.ny) + " cells; at most " +
                            std::to_string(limits::kMaxGridCells) + " in all");

  out.xs.resize(s.nx);
  out.ys.resize(s.ny);
  for (int i = 0; i < s.nx; ++i) out.xs[i] = s.x_min + (i + 0.5) * (s.x_max - s.x_min) / s.nx;
  for (int j = 0; j < s.ny; ++j) out.ys[j] = s.y_min + (j + 0.5) * (s.y_max - s.y_min) / s.ny;
  out.rho.resize(s.ny, s.nx);

  // Borrowed for the duration of the call: the Synthesizers die before it returns.
  const std::shared_ptr<const Model> borrowed(&model, [](const Model*) {});
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  const int workers = static_cast<int>(std::min<unsigned>({hw, 8u, static_cast<unsigned>(s.ny)}));
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(workers));
  // Rows are dealt round-robin so that every worker gets a share of each part of the slice.
  auto work = [&](int w) {
    try {
      Synthesizer synth(borrowed);
      Eigen::MatrixXd row = s.fixed.transpose().replicate(s.nx, 1);  // nx x D
      row.col(s.axis_x) = out.xs;
      Eigen::VectorXd rho(s.nx);
      for (int j = w; j < s.ny; j += workers) {
        row.col(s.axis_y).setConstant(out.ys[j]);
        synth.reliabilities(row, rho);
        out.rho.row(j) = rho.transpose();
      }
    } catch (...) {
      errors[static_cast<std::size_t>(w)] = std::current_exception();
    }
  };
  std::vector<std::thread> threads;
  for (int w = 1; w < workers; ++w) threads.emplace_back(work, w);
  work(0);
  for (auto& t : threads) t.join();
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
  return out;
}

}  // namespace gmi::interp
