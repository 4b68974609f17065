#include "gmi/eval/figures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "gmi/runtime/mode.hpp"

namespace gmi::eval {

namespace {
plot::LineOptions line_of(const plot::Color& color, const std::string& label = "",
                          bool dashed = false) {
  plot::LineOptions o;
  o.color = color;
  o.label = label;
  o.dashed = dashed;
  return o;
}

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}
}  // namespace

std::string axis_label(const Model& model, int axis) {
  const std::string& unit = model.units()[static_cast<std::size_t>(axis)];
  return model.axes()[static_cast<std::size_t>(axis)] + (unit.empty() ? "" : " [" + unit + "]");
}

plot::Figure map_figure(const Model& model, const interp::ReliabilityGrid& grid,
                        const MapFigureSettings& settings) {
  const interp::GridSpec& s = grid.spec;
  plot::Figure fig(settings.width, settings.height);
  std::string fixed;
  for (int d = 0; d < model.dimension(); ++d)
    if (d != s.axis_x && d != s.axis_y)
      fixed += (fixed.empty() ? ", " : " ") + model.axes()[d] + " = " + num(s.fixed[d]);
  plot::Axes& ax = fig.axes();
  ax.set_title((settings.value_title.empty() ? std::string("Reliability") : settings.value_title) +
               " of '" + model.name() + "' (" + std::string(to_string(model.mode())) +
               ", N = " + std::to_string(model.samples()) + fixed + ")");
  ax.set_xlabel(axis_label(model, s.axis_x));
  ax.set_ylabel(axis_label(model, s.axis_y));
  ax.set_grid(false);
  plot::HeatmapOptions h;
  h.z_min = 0;
  h.z_max = settings.value_label.empty() ? 1.0 : settings.value_max;
  std::string levels;
  for (double l : settings.rho_levels) levels += (levels.empty() ? "" : ", ") + num(l);
  h.colorbar_label =
      (settings.value_label.empty() ? std::string("reliability rho") : settings.value_label) +
      (levels.empty() ? std::string() : " (white lines at " + levels + ")");
  const plot::Extent extent{s.x_min, s.x_max, s.y_min, s.y_max};
  ax.heatmap(grid.rho, extent, h);
  if (!settings.rho_levels.empty()) {
    plot::LineOptions lo;
    lo.color = plot::Color{1, 1, 1, 0.75};
    lo.width = 1;
    ax.contour(grid.rho, extent, settings.rho_levels, lo);
  }
  if (settings.overlay.size() > 0 && !settings.overlay_levels.empty()) {
    // One width per level, thin to thick as the level rises (the title lists them in order).
    for (std::size_t l = 0; l < settings.overlay_levels.size(); ++l) {
      plot::LineOptions lo;
      lo.color = plot::Color::hex(0xff5533);
      lo.width = 1.0 + 1.2 * static_cast<double>(l);
      lo.dashed = true;
      if (l == 0) lo.label = settings.overlay_label;
      ax.contour(settings.overlay, extent, {settings.overlay_levels[l]}, lo);
    }
  }
  // Samples: filled when on the slice (equal fixed values on every other axis), else hollow.
  std::vector<double> xs_on, ys_on, xs_off, ys_off;
  std::vector<std::string> names_on, names_off;
  const bool label =
      settings.label_samples < 0 ? model.samples() <= 40 : settings.label_samples > 0;
  for (int i = 0; i < model.samples(); ++i) {
    bool on = true;
    for (int d = 0; d < model.dimension(); ++d)
      if (d != s.axis_x && d != s.axis_y &&
          std::abs(model.controls()(i, d) - s.fixed[d]) >
              1e-9 * std::max(1.0, model.upper()[d] - model.lower()[d]))
        on = false;
    (on ? xs_on : xs_off).push_back(model.controls()(i, s.axis_x));
    (on ? ys_on : ys_off).push_back(model.controls()(i, s.axis_y));
    (on ? names_on : names_off).push_back(model.sample_names()[static_cast<std::size_t>(i)]);
  }
  plot::ScatterOptions so;
  so.color = plot::Color::hex(0xffffff);
  so.edge = plot::Color::hex(0x000000);
  so.radius = 4;
  so.label = "samples";
  if (label) so.labels = names_on;
  if (!xs_on.empty()) ax.scatter(xs_on, ys_on, so);
  if (!xs_off.empty()) {
    so.color = plot::Color{1, 1, 1, 0.15};
    so.label = "samples off the slice";
    so.labels = label ? names_off : std::vector<std::string>{};
    ax.scatter(xs_off, ys_off, so);
  }
  // The samples fill every corner of a typical map: no legend box over them (the colour bar
  // names the lines; the overlay, when there is one, is named in the title).
  ax.set_legend(false);
  if (!settings.overlay_label.empty() && settings.overlay.size() > 0)
    ax.set_title(model.name() + ": reliability and " + settings.overlay_label);
  return fig;
}

plot::Figure map_line_figure(const Model& model, const Eigen::VectorXd& xs,
                             const Eigen::VectorXd& rho, const Eigen::VectorXd& error_xs,
                             const Eigen::VectorXd& error, const MapFigureSettings& settings) {
  const bool with_error = error.size() > 0 && error.size() == error_xs.size();
  plot::Figure fig(settings.width, with_error ? settings.height : settings.height * 2 / 3,
                   with_error ? 2 : 1, 1);
  plot::Axes& ax = fig.axes(0, 0);
  ax.set_xlabel(axis_label(model, 0));
  ax.set_ylabel("reliability rho");
  ax.set_ylim(0, 1.05);
  ax.set_xlim(xs[0], xs[xs.size() - 1]);
  for (double l : settings.rho_levels) {
    plot::LineOptions lo;
    lo.color = plot::Color{0, 0, 0, 0.35};
    lo.width = 1;
    lo.dashed = true;
    ax.line(std::vector<double>{xs[0], xs[xs.size() - 1]}, std::vector<double>{l, l}, lo);
  }
  plot::LineOptions line;
  line.color = plot::viridis(0.35);
  line.width = 2.2;
  ax.line(xs, rho, line);
  std::vector<double> sx, sy;
  std::vector<std::string> names;
  for (int i = 0; i < model.samples(); ++i) {
    sx.push_back(model.controls()(i, 0));
    sy.push_back(1.0);  // rho is 1 at a sample
    names.push_back(model.sample_names()[static_cast<std::size_t>(i)]);
  }
  plot::ScatterOptions so;
  so.color = plot::Color::hex(0xffffff);
  so.edge = plot::Color::hex(0x000000);
  so.radius = 4;
  const bool label =
      settings.label_samples < 0 ? model.samples() <= 40 : settings.label_samples > 0;
  if (label) so.labels = names;
  ax.scatter(sx, sy, so);
  ax.set_legend(false);  // the title names the dots
  ax.set_title((settings.value_title.empty() ? std::string("Reliability") : settings.value_title) +
               " of '" + model.name() + "' (" + std::string(to_string(model.mode())) +
               ", N = " + std::to_string(model.samples()) +
               "): rho along the axis, dots the samples (rho = 1)");
  if (with_error) {
    plot::Axes& e = fig.axes(1, 0);
    e.set_title(settings.overlay_label.empty() ? "control error" : settings.overlay_label);
    e.set_xlabel(axis_label(model, 0));
    e.set_ylabel("control error ||c - c_hat||");
    e.set_xlim(xs[0], xs[xs.size() - 1]);
    plot::LineOptions el;
    el.color = plot::Color::hex(0xff5533);
    el.markers = true;
    e.line(error_xs, error, el);
    for (double l : settings.overlay_levels) {
      plot::LineOptions lo;
      lo.color = plot::Color{1.0, 0.33, 0.2, 0.5};
      lo.width = 1;
      lo.dashed = true;
      e.line(std::vector<double>{xs[0], xs[xs.size() - 1]}, std::vector<double>{l, l}, lo);
    }
    e.set_legend(false);
  }
  return fig;
}

plot::Figure variogram_figure(const Model& model, const interp::FrameVariogram& v, int width,
                              int height) {
  plot::Figure fig(width, height);
  plot::Axes& ax = fig.axes();
  const std::string what = v.pairwise ? "residual body-joint positions" : "pose-distance scalar";
  ax.set_title("Variogram of '" + model.name() + "' at aligned frame " + std::to_string(v.frame) +
               " (" + what + ", N = " + std::to_string(model.samples()) + ")");
  ax.set_xlabel("distance h between control vectors (normalized units)");
  ax.set_ylabel(v.pairwise ? "semivariance (file units^2 per joint)" : "semivariance");
  plot::ScatterOptions cloud;
  cloud.color = plot::Color{0.45, 0.45, 0.45, 0.45};
  cloud.edge = plot::Color{0, 0, 0, 0};
  cloud.radius = 2.2;
  cloud.label = "pairs (" + std::to_string(v.pair_h.size()) + ")";
  ax.scatter(std::vector<double>(v.pair_h.data(), v.pair_h.data() + v.pair_h.size()),
             std::vector<double>(v.pair_gamma.data(), v.pair_gamma.data() + v.pair_gamma.size()),
             cloud);
  std::vector<double> bx, bg, bf;
  for (Eigen::Index b = 0; b < v.bin_center.size(); ++b)
    if (v.bin_count[b] > 0) {
      bx.push_back(v.bin_center[b]);
      bg.push_back(v.bin_gamma[b]);
      bf.push_back(v.fitted_to[b]);
    }
  plot::ScatterOptions bins;
  bins.color = plot::palette(0);
  bins.radius = 5;
  bins.label = "bin estimates (this frame)";
  ax.scatter(bx, bg, bins);
  if (v.pairwise) {
    plot::LineOptions pooled;
    pooled.color = plot::palette(1);
    pooled.markers = true;
    pooled.dashed = true;
    pooled.label = "estimate fitted (pooled over frames)";
    ax.line(bx, bf, pooled);
  }
  const double h_end = std::max(v.h_max, 1e-9);
  const int n = 200;
  Eigen::VectorXd h(n);
  for (int k = 0; k < n; ++k) h[k] = h_end * k / (n - 1);
  const Eigen::VectorXd g = interp::fitted_variogram(model, v.frame, h);
  plot::LineOptions fit;
  fit.color = plot::palette(3);
  fit.width = 2.4;
  fit.label = "fitted " + v.fitted.name() + ": theta0 " + num(v.fitted.theta0) + ", theta1 " +
              num(v.fitted.theta1) + ", theta2 " + num(v.fitted.theta2);
  ax.line(h, g, fit);
  ax.set_legend_corner(plot::Axes::Corner::TopLeft);
  return fig;
}

plot::Figure kernel_series_figure(const Model& model, const interp::KernelSeries& s, int width,
                                  int height) {
  plot::Figure fig(width, height, 2, 2);
  fig.set_title("Reliability kernel of '" + model.name() + "' over time (" + s.family +
                ", N = " + std::to_string(model.samples()) + ")");
  const int T = static_cast<int>(s.sill.size());
  std::vector<double> t(static_cast<std::size_t>(T));
  for (int k = 0; k < T; ++k) t[static_cast<std::size_t>(k)] = k;
  auto vec = [](const Eigen::VectorXd& v) {
    return std::vector<double>(v.data(), v.data() + v.size());
  };
  auto& a = fig.axes(0, 0);
  a.set_title("nugget theta0");
  a.set_xlabel("aligned frame");
  a.set_ylabel("file units^2");
  a.line(t, vec(s.theta0), line_of(plot::palette(1)));
  if (s.theta0.maxCoeff() <= 0) a.set_ylim(-1, 1);
  auto& b = fig.axes(0, 1);
  b.set_title("partial sill theta1");
  b.set_xlabel("aligned frame");
  b.set_ylabel("file units^2");
  b.line(t, vec(s.theta1), line_of(plot::palette(0)));
  auto& c = fig.axes(1, 0);
  c.set_title("range theta2");
  c.set_xlabel("aligned frame");
  c.set_ylabel("normalized control units");
  c.line(t, vec(s.theta2), line_of(plot::palette(2)));
  auto& d = fig.axes(1, 1);
  d.set_title("exponent p");
  d.set_xlabel("aligned frame");
  d.set_ylabel("p");
  d.line(t, vec(s.p), line_of(plot::palette(3)));
  d.set_ylim(0, 2.1);
  return fig;
}

plot::Figure loo_figure(const LooResult& loo, const std::string& title, int width, int height) {
  plot::Figure fig(width, height);
  plot::Axes& ax = fig.axes();
  ax.set_title(title);
  ax.set_xlabel("time in the captured window (0 = first frame, 1 = last)");
  ax.set_ylabel("pose error (file units)");
  const int N = static_cast<int>(loo.samples.size());
  constexpr int kGrid = 101;
  std::vector<double> grid(kGrid), mean(kGrid, 0.0);
  for (int g = 0; g < kGrid; ++g) grid[static_cast<std::size_t>(g)] = g / (kGrid - 1.0);
  for (int i = 0; i < N; ++i) {
    const std::vector<double>& e = loo.samples[static_cast<std::size_t>(i)].pose_errors;
    if (e.empty()) continue;
    const int F = static_cast<int>(e.size());
    std::vector<double> t(e.size());
    for (int k = 0; k < F; ++k) t[static_cast<std::size_t>(k)] = F > 1 ? k / (F - 1.0) : 0.0;
    plot::LineOptions o;
    o.width = 1.3;
    if (N <= 10) o.label = loo.samples[static_cast<std::size_t>(i)].name;
    ax.line(t, e, o);
    for (int g = 0; g < kGrid; ++g) {
      const double x = grid[static_cast<std::size_t>(g)] * (F - 1);
      const int k = std::min(static_cast<int>(x), std::max(F - 2, 0));
      const double w = F > 1 ? x - k : 0.0;
      const double v = F > 1 ? e[static_cast<std::size_t>(k)] * (1 - w) +
                                   e[static_cast<std::size_t>(k + 1)] * w
                             : e[0];
      mean[static_cast<std::size_t>(g)] += v / N;
    }
  }
  plot::LineOptions m = line_of(plot::Color::hex(0x000000), "mean over the samples");
  m.width = 3;
  ax.line(grid, mean, m);
  ax.set_legend_corner(plot::Axes::Corner::TopLeft);
  return fig;
}

plot::Figure error_vs_rho_figure(const Eigen::VectorXd& rho, const Eigen::VectorXd& error,
                                 const std::string& title, const std::string& unit, int width,
                                 int height) {
  plot::Figure fig(width, height);
  plot::Axes& ax = fig.axes();
  ax.set_title(title);
  ax.set_xlabel("reliability rho");
  ax.set_ylabel("control error ||c - c_hat||" + (unit.empty() ? "" : " (" + unit + ")"));
  plot::ScatterOptions o;
  o.color = plot::Color{0.12, 0.47, 0.71, 0.6};
  o.edge = plot::Color{0, 0, 0, 0};
  o.radius = 3;
  ax.scatter(std::vector<double>(rho.data(), rho.data() + rho.size()),
             std::vector<double>(error.data(), error.data() + error.size()), o);
  return fig;
}

}  // namespace gmi::eval
