// gmi::plot: figures as data (panels, layers, ticks, colours) and their files; the drawing
// (Figure::png, Figure::svg) is in render_cairo.cpp.
#include "gmi/plot/plot.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <mutex>
#include <numbers>

#include "gmi/core/error.hpp"
#include "gmi/core/io.hpp"


namespace gmi::plot {

namespace {

// Matplotlib's viridis at t = k / 16, k = 0..16 (entries 0, 16, ..., 240, 255 of its 256 table).
constexpr std::array<std::array<double, 3>, 17> kViridis{{
    {0.267004, 0.004874, 0.329415},
    {0.282623, 0.140926, 0.457517},
    {0.278826, 0.175490, 0.483397},
    {0.253935, 0.265254, 0.529983},
    {0.229739, 0.322361, 0.545706},
    {0.206756, 0.371758, 0.553117},
    {0.183898, 0.422383, 0.556944},
    {0.163625, 0.471133, 0.558148},
    {0.144759, 0.519093, 0.556572},
    {0.127568, 0.566949, 0.550556},
    {0.120638, 0.614000, 0.536780},
    {0.134692, 0.658636, 0.517649},
    {0.208030, 0.718701, 0.472873},
    {0.327796, 0.773980, 0.406640},
    {0.477504, 0.821444, 0.318195},
    {0.741388, 0.873449, 0.149561},
    {0.993248, 0.906157, 0.143936},
}};

// Viridis of NaN: the grey of a missing value (the renderer draws non-finite heatmap cells so).
const Color kMissing = Color::hex(0xbbbbbb);

constexpr std::array<unsigned, 10> kPalette{0x1f77b4, 0xff7f0e, 0x2ca02c, 0xd62728, 0x9467bd,
                                            0x8c564b, 0xe377c2, 0x7f7f7f, 0xbcbd22, 0x17becf};
// Marching squares over values at cell centres: segments (pairs of points) of z == level.
void contour_segments(const Eigen::MatrixXd& z, const Extent& e, double level,
                      std::vector<double>& xs, std::vector<double>& ys) {
  const int ny = static_cast<int>(z.rows()), nx = static_cast<int>(z.cols());
  const double dx = (e.x_max - e.x_min) / nx, dy = (e.y_max - e.y_min) / ny;
  auto cx = [&](double i) { return e.x_min + (i + 0.5) * dx; };
  auto cy = [&](double j) { return e.y_min + (j + 0.5) * dy; };
  for (int j = 0; j + 1 < ny; ++j) {
    for (int i = 0; i + 1 < nx; ++i) {
      // Corners counter-clockwise from bottom-left.
      const double v[4] = {z(j, i), z(j, i + 1), z(j + 1, i + 1), z(j + 1, i)};
      if (!std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2]) ||
          !std::isfinite(v[3]))
        continue;
      const double px[4] = {cx(i), cx(i + 1), cx(i + 1), cx(i)};
      const double py[4] = {cy(j), cy(j), cy(j + 1), cy(j + 1)};
      // Crossing points on the four edges (k, k+1).
      double qx[4], qy[4];
      int count = 0;
      for (int k = 0; k < 4; ++k) {
        const int k1 = (k + 1) % 4;
        const bool a = v[k] >= level, b = v[k1] >= level;
        if (a == b) continue;
        const double s = (level - v[k]) / (v[k1] - v[k]);
        qx[count] = px[k] + s * (px[k1] - px[k]);
        qy[count] = py[k] + s * (py[k1] - py[k]);
        ++count;
      }
      // Two crossings: one segment; four (a saddle): pair them in edge order (0-1, 2-3).
      for (int k = 0; k + 1 < count; k += 2) {
        xs.push_back(qx[k]);
        ys.push_back(qy[k]);
        xs.push_back(qx[k + 1]);
        ys.push_back(qy[k + 1]);
      }
    }
  }
}

}  // namespace

Color Color::hex(unsigned rgb) {
  return {((rgb >> 16) & 0xff) / 255.0, ((rgb >> 8) & 0xff) / 255.0, (rgb & 0xff) / 255.0, 1};
}

Color viridis(double t) {
  if (std::isnan(t)) return kMissing;
  t = std::clamp(t, 0.0, 1.0) * 16;
  const int k = std::min(15, static_cast<int>(t));
  const double s = t - k;
  const auto& a = kViridis[static_cast<std::size_t>(k)];
  const auto& b = kViridis[static_cast<std::size_t>(k) + 1];
  return {a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1]), a[2] + s * (b[2] - a[2]), 1};
}

Color palette(int i) {
  const int n = static_cast<int>(kPalette.size());
  return Color::hex(kPalette[static_cast<std::size_t>(((i % n) + n) % n)]);
}

std::vector<double> nice_ticks(double lo, double hi, int target) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) return {};
  if (lo > hi) std::swap(lo, hi);
  if (hi - lo <= 0) return {lo};
  target = std::max(2, target);
  const double raw = (hi - lo) / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = 10 * mag;
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  }
  std::vector<double> out;
  const double eps = 1e-9 * step;
  for (double k = std::ceil((lo - eps) / step); k * step <= hi + eps; k += 1) {
    const double v = k * step;
    out.push_back(std::abs(v) < eps ? 0.0 : v);
    if (out.size() > 1000) break;
  }
  if (out.size() < 2) {  // a nice step too coarse for the range: the ends instead
    out = {lo, hi};
  }
  return out;
}

std::vector<std::optional<LabelBox>> place_labels(
    const std::vector<std::pair<double, double>>& points,
    const std::vector<std::pair<double, double>>& sizes, double radius, const LabelBox& area,
    double gap) {
  const std::size_t n = std::min(points.size(), sizes.size());
  std::vector<std::optional<LabelBox>> out(n);
  std::vector<LabelBox> placed;
  auto overlap = [](const LabelBox& a, const LabelBox& b) {
    return a.x < b.x + b.width && b.x < a.x + a.width && a.y < b.y + b.height &&
           b.y < a.y + a.height;
  };
  // A dot and a box overlap when the box's nearest point to the centre is within the radius.
  auto hits_dot = [&](const LabelBox& b, double cx, double cy) {
    const double nx = std::clamp(cx, b.x, b.x + b.width), ny = std::clamp(cy, b.y, b.y + b.height);
    return (nx - cx) * (nx - cx) + (ny - cy) * (ny - cy) < radius * radius;
  };
  for (std::size_t k = 0; k < n; ++k) {
    const auto [px, py] = points[k];
    const auto [w, h] = sizes[k];
    if (!std::isfinite(px) || !std::isfinite(py)) continue;
    const double r = radius + gap, d = (radius + gap) * 0.7071;
    const LabelBox places[8] = {
        {px + r, py - 0.5 * h, w, h},         {px - r - w, py - 0.5 * h, w, h},
        {px - 0.5 * w, py - r - h, w, h},     {px - 0.5 * w, py + r, w, h},
        {px + d, py - d - h, w, h},           {px + d, py + d, w, h},
        {px - d - w, py - d - h, w, h},       {px - d - w, py + d, w, h}};
    for (const LabelBox& b : places) {
      if (b.x < area.x || b.y < area.y || b.x + b.width > area.x + area.width ||
          b.y + b.height > area.y + area.height)
        continue;
      bool free = true;
      for (const LabelBox& o : placed)
        if (free && overlap(b, o)) free = false;
      for (std::size_t q = 0; free && q < points.size(); ++q)
        if (std::isfinite(points[q].first) && std::isfinite(points[q].second) &&
            hits_dot(b, points[q].first, points[q].second))
          free = false;
      if (!free) continue;
      placed.push_back(b);
      out[k] = b;
      break;
    }
  }
  return out;
}

std::string tick_label(double value, double step) {
  if (!std::isfinite(value)) return "";
  char buf[64];
  const double a = std::max(std::abs(value), std::abs(step));
  if (a >= 1e6 || (a > 0 && a < 1e-4)) {
    std::snprintf(buf, sizeof buf, "%.3g", value);
    return buf;
  }
  int decimals = 0;
  step = std::abs(step);
  if (step > 0) {
    // Smallest number of decimals showing the step exactly (up to 6).
    while (decimals < 6 &&
           std::abs(std::round(step * std::pow(10.0, decimals)) - step * std::pow(10.0, decimals)) >
               1e-6 * step * std::pow(10.0, decimals))
      ++decimals;
  }
  if (std::abs(value) < 0.5 * std::pow(10.0, -decimals)) value = 0;  // no "-0"
  std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  return buf;
}

void Axes::set_xlim(double lo, double hi) {
  if (!(std::isfinite(lo) && std::isfinite(hi) && lo < hi))
    fail("plot x limits",
         "need finite lo < hi, got " + std::to_string(lo) + ", " + std::to_string(hi));
  xlim_ = {lo, hi};
}

void Axes::set_ylim(double lo, double hi) {
  if (!(std::isfinite(lo) && std::isfinite(hi) && lo < hi))
    fail("plot y limits",
         "need finite lo < hi, got " + std::to_string(lo) + ", " + std::to_string(hi));
  ylim_ = {lo, hi};
}

void Axes::line(const std::vector<double>& x, const std::vector<double>& y,
                const LineOptions& options) {
  if (x.size() != y.size())
    fail("plot line",
         "x has " + std::to_string(x.size()) + " values, y has " + std::to_string(y.size()));
  Layer l;
  l.kind = Kind::Line;
  l.x = x;
  l.y = y;
  l.line = options;
  l.color = options.color ? *options.color : next_color();
  layers_.push_back(std::move(l));
}

void Axes::line(const Eigen::Ref<const Eigen::VectorXd>& x,
                const Eigen::Ref<const Eigen::VectorXd>& y, const LineOptions& options) {
  line(std::vector<double>(x.data(), x.data() + x.size()),
       std::vector<double>(y.data(), y.data() + y.size()), options);
}

void Axes::scatter(const std::vector<double>& x, const std::vector<double>& y,
                   const ScatterOptions& options) {
  if (x.size() != y.size())
    fail("plot scatter",
         "x has " + std::to_string(x.size()) + " values, y has " + std::to_string(y.size()));
  if (!options.labels.empty() && options.labels.size() != x.size())
    fail("plot scatter", "has " + std::to_string(x.size()) + " points but " +
                             std::to_string(options.labels.size()) + " labels");
  Layer l;
  l.kind = Kind::Scatter;
  l.x = x;
  l.y = y;
  l.scatter = options;
  l.color = options.color ? *options.color : next_color();
  layers_.push_back(std::move(l));
}

namespace {
void check_grid(const Eigen::Ref<const Eigen::MatrixXd>& z, const Extent& e, const char* what) {
  if (z.rows() < 1 || z.cols() < 1 || z.rows() > 10000 || z.cols() > 10000)
    fail(what, "grid of " + std::to_string(z.rows()) + " x " + std::to_string(z.cols()) +
                   " cells; need 1 to 10000 each way");
  if (!(std::isfinite(e.x_min) && std::isfinite(e.x_max) && e.x_min < e.x_max &&
        std::isfinite(e.y_min) && std::isfinite(e.y_max) && e.y_min < e.y_max))
    fail(what, "extent must be finite with x_min < x_max and y_min < y_max");
}
}  // namespace

void Axes::heatmap(const Eigen::Ref<const Eigen::MatrixXd>& z, const Extent& extent,
                   const HeatmapOptions& options) {
  check_grid(z, extent, "plot heatmap");
  for (const auto& l : layers_)
    if (l.kind == Kind::Heatmap) fail("plot heatmap", "a panel holds one heatmap (one colour bar)");
  Layer l;
  l.kind = Kind::Heatmap;
  l.z = z;
  l.extent = extent;
  l.heatmap = options;
  layers_.push_back(std::move(l));
}

void Axes::contour(const Eigen::Ref<const Eigen::MatrixXd>& z, const Extent& extent,
                   const std::vector<double>& levels, const LineOptions& options) {
  check_grid(z, extent, "plot contour");
  Layer l;
  l.kind = Kind::Contour;
  const Eigen::MatrixXd zz = z;
  for (double level : levels) contour_segments(zz, extent, level, l.x, l.y);
  l.extent = extent;
  l.line = options;
  l.color = options.color ? *options.color : next_color();
  layers_.push_back(std::move(l));
}

Figure::Figure(int width, int height, int rows, int cols)
    : width_(width), height_(height), rows_(rows), cols_(cols) {
  if (width < 50 || width > 10000 || height < 50 || height > 10000)
    fail("plot figure", "size " + std::to_string(width) + " x " + std::to_string(height) +
                            " pixels; each side must be 50 to 10000");
  if (rows < 1 || rows > 16 || cols < 1 || cols > 16)
    fail("plot figure", "grid of " + std::to_string(rows) + " x " + std::to_string(cols) +
                            " panels; each must be 1 to 16");
  axes_.resize(static_cast<std::size_t>(rows * cols));
}

Axes& Figure::axes(int row, int col) {
  if (row < 0 || row >= rows_ || col < 0 || col >= cols_)
    fail("plot figure", "no panel (" + std::to_string(row) + ", " + std::to_string(col) +
                            ") in a grid of " + std::to_string(rows_) + " x " +
                            std::to_string(cols_));
  return axes_[static_cast<std::size_t>(row * cols_ + col)];
}

void Figure::save(const std::filesystem::path& path) const {
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".png")
    write_file_atomic(path, png());
  else if (ext == ".svg")
    write_file_atomic(path, svg());
  else
    fail(path.string(), "cannot tell the plot format from the extension '" + ext + "'",
         "name the file .png or .svg");
}

}  // namespace gmi::plot
