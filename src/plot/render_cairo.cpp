// gmi::plot's drawing (Renderer, declared in plot.hpp as a friend of Figure and Axes): one drawing
// routine over a cairo_t, run on an image surface for PNG and on an SVG surface for SVG. Only this
// file includes Cairo and fontconfig.
#include <cairo-svg.h>
#include <cairo.h>
#include <fontconfig/fontconfig.h>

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

#include "gmi/plot/plot.hpp"

namespace gmi::plot {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

constexpr double kTickFont = 12, kLabelFont = 13, kTitleFont = 15, kFigureTitleFont = 17;
constexpr double kLegendFont = 11;
const Color kInk = Color::hex(0x222222);
const Color kGridInk{0, 0, 0, 0.09};

void set_color(cairo_t* cr, const Color& c) {
  cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a);
}

// Text drawn with its anchor at (x, y): ha 0 left, 0.5 centre, 1 right; va 0 top, 0.5 middle,
// 1 baseline-ish bottom. angle: radians, counter-clockwise on screen.
struct TextSize {
  double width = 0, height = 0;
};

TextSize measure(cairo_t* cr, const std::string& s, double size) {
  cairo_set_font_size(cr, size);
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  cairo_font_extents_t f;
  cairo_font_extents(cr, &f);
  return {e.x_advance, f.ascent + f.descent};
}

void text(cairo_t* cr, const std::string& s, double x, double y, double size, double ha, double va,
          const Color& color = kInk, double angle = 0) {
  if (s.empty()) return;
  cairo_save(cr);
  cairo_set_font_size(cr, size);
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  cairo_font_extents_t f;
  cairo_font_extents(cr, &f);
  cairo_translate(cr, x, y);
  cairo_rotate(cr, -angle);
  const double h = f.ascent + f.descent;
  cairo_move_to(cr, -ha * e.x_advance, -va * h + f.ascent);
  set_color(cr, color);
  cairo_show_text(cr, s.c_str());
  cairo_restore(cr);
}

struct Range {
  double lo = kNaN, hi = kNaN;
  void add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::isnan(lo) ? v : std::min(lo, v);
    hi = std::isnan(hi) ? v : std::max(hi, v);
  }
  bool empty() const { return std::isnan(lo); }
};

// An empty or degenerate range made drawable.
void settle(Range& r, double pad_fraction) {
  if (r.empty()) {
    r.lo = 0;
    r.hi = 1;
    return;
  }
  if (r.hi - r.lo <= 1e-12 * std::max(1.0, std::abs(r.lo))) {
    const double half = std::max(0.5, 0.05 * std::abs(r.lo));
    r.lo -= half;
    r.hi += half;
    return;
  }
  const double pad = pad_fraction * (r.hi - r.lo);
  r.lo -= pad;
  r.hi += pad;
}

double tick_step(const std::vector<double>& ticks, double lo, double hi) {
  return ticks.size() >= 2 ? ticks[1] - ticks[0] : std::max(std::abs(hi - lo), 1e-12);
}

// Colour-bar values: the data's finite range unless fixed.
Range heat_range(const Axes::Layer& l) {
  Range r;
  if (std::isfinite(l.heatmap.z_min) && std::isfinite(l.heatmap.z_max)) {
    r.lo = l.heatmap.z_min;
    r.hi = l.heatmap.z_max;
  } else {
    for (Eigen::Index k = 0; k < l.z.size(); ++k) r.add(l.z.data()[k]);
    if (std::isfinite(l.heatmap.z_min)) r.lo = l.heatmap.z_min;
    if (std::isfinite(l.heatmap.z_max)) r.hi = l.heatmap.z_max;
  }
  if (r.empty() || !(r.hi > r.lo)) settle(r, 0);
  return r;
}

// Where a panel's data land on the page.
struct Frame {
  double left = 0, top = 0, width = 1, height = 1;  // plot area, pixels
  Range x, y;                                       // data limits
  double px(double v) const { return left + (v - x.lo) / (x.hi - x.lo) * width; }
  double py(double v) const { return top + height - (v - y.lo) / (y.hi - y.lo) * height; }
};

// What one panel draws (an Axes' settings and layers, read by Renderer::panel) and where.
struct Panel {
  const std::string& title;
  const std::string& xlabel;
  const std::string& ylabel;
  std::optional<std::pair<double, double>> xlim, ylim;
  bool equal_aspect, legend, grid;
  Axes::Corner corner;
  const std::vector<Axes::Layer>& layers;
};

struct Box {
  double x, y, width, height;  // pixels
};

// The panel's data limits: heatmaps' and contours' extents exactly, else the lines' and
// scatters' points padded by 4%; fixed limits win.
struct Limits {
  Range x, y;
  const Axes::Layer* heat = nullptr;  // the panel's heatmap, if any
};

Limits data_limits(const Panel& p) {
  Limits out;
  Range& xr = out.x;
  Range& yr = out.y;
  bool padded = false;
  for (const auto& l : p.layers) {
    if (l.kind == Axes::Kind::Heatmap || l.kind == Axes::Kind::Contour) {
      xr.add(l.extent.x_min);
      xr.add(l.extent.x_max);
      yr.add(l.extent.y_min);
      yr.add(l.extent.y_max);
      if (l.kind == Axes::Kind::Heatmap) out.heat = &l;
    }
  }
  const bool exact = !xr.empty();
  Range xd, yd;
  for (const auto& l : p.layers) {
    if (l.kind != Axes::Kind::Line && l.kind != Axes::Kind::Scatter) continue;
    for (std::size_t k = 0; k < l.x.size(); ++k) {
      if (!std::isfinite(l.x[k]) || !std::isfinite(l.y[k])) continue;
      xd.add(l.x[k]);
      yd.add(l.y[k]);
    }
  }
  if (!exact) {
    xr = xd;
    yr = yd;
    padded = true;
  }
  if (padded) {
    settle(xr, 0.04);
    settle(yr, 0.04);
  } else {
    settle(xr, 0);
    settle(yr, 0);
  }
  if (p.xlim) xr = {p.xlim->first, p.xlim->second};
  if (p.ylim) yr = {p.ylim->first, p.ylim->second};
  return out;
}

double widest_tick_label(cairo_t* cr, const std::vector<double>& ticks, const Range& r) {
  double w = 0;
  for (double t : ticks)
    w = std::max(w, measure(cr, tick_label(t, tick_step(ticks, r.lo, r.hi)), kTickFont).width);
  return w;
}

// The plot area inside the panel (margins from the text they hold), its limits and ticks, and the
// colour bar's range and ticks.
struct Layout {
  Frame f;
  std::vector<double> xticks, yticks;
  Range zr;
  std::vector<double> zticks;
  double bar_w = 0, tick_h = 0, label_h = 0;
};

Layout layout(cairo_t* cr, const Panel& p, const Box& box, Limits lim) {
  Layout out;
  Range& xr = lim.x;
  Range& yr = lim.y;
  auto yticks = nice_ticks(yr.lo, yr.hi);
  const double ytick_w = widest_tick_label(cr, yticks, yr);
  out.tick_h = measure(cr, "0", kTickFont).height;
  out.label_h = measure(cr, "Ag", kLabelFont).height;
  const double title_h = measure(cr, "Ag", kTitleFont).height;
  double left = 8 + ytick_w + 8 + (p.ylabel.empty() ? 0 : out.label_h + 6);
  double bottom = 6 + out.tick_h + 6 + (p.xlabel.empty() ? 0 : out.label_h + 6);
  double top = p.title.empty() ? 12 : title_h + 14;
  double right = 16;
  if (lim.heat) {
    out.zr = heat_range(*lim.heat);
    out.zticks = nice_ticks(out.zr.lo, out.zr.hi);
    const double zw = widest_tick_label(cr, out.zticks, out.zr);
    out.bar_w = 16;
    right += out.bar_w + 6 + zw + 8 +
             (lim.heat->heatmap.colorbar_label.empty() ? 0 : out.label_h + 4);
  }
  Frame& f = out.f;
  f.left = box.x + left;
  f.top = box.y + top;
  f.width = std::max(10.0, box.width - left - right);
  f.height = std::max(10.0, box.height - top - bottom);
  if (p.equal_aspect) {
    // Same data units per pixel on both axes: widen the range that is too short.
    const double sx = (xr.hi - xr.lo) / f.width, sy = (yr.hi - yr.lo) / f.height;
    if (sx > sy) {
      const double c = 0.5 * (yr.lo + yr.hi), h = 0.5 * sx * f.height;
      yr = {c - h, c + h};
    } else {
      const double c = 0.5 * (xr.lo + xr.hi), h = 0.5 * sy * f.width;
      xr = {c - h, c + h};
    }
  }
  f.x = xr;
  f.y = yr;
  out.xticks = nice_ticks(xr.lo, xr.hi, std::max(3, static_cast<int>(f.width / 80)));
  out.yticks = nice_ticks(yr.lo, yr.hi, std::max(3, static_cast<int>(f.height / 45)));
  return out;
}

void draw_heatmap(cairo_t* cr, const Axes::Layer& l, const Frame& f, const Range& zr) {
  const int ny = static_cast<int>(l.z.rows()), nx = static_cast<int>(l.z.cols());
  cairo_surface_t* img = cairo_image_surface_create(CAIRO_FORMAT_RGB24, nx, ny);
  const int stride = cairo_image_surface_get_stride(img);
  unsigned char* data = cairo_image_surface_get_data(img);
  cairo_surface_flush(img);
  for (int j = 0; j < ny; ++j) {
    auto* row =
        reinterpret_cast<std::uint32_t*>(data + static_cast<std::ptrdiff_t>(ny - 1 - j) * stride);
    for (int i = 0; i < nx; ++i) {
      const double v = l.z(j, i);
      // A non-finite cell: viridis's grey of a missing value.
      const Color c = viridis(std::isfinite(v) ? (v - zr.lo) / (zr.hi - zr.lo) : kNaN);
      auto byte = [](double u) {
        return static_cast<std::uint32_t>(std::lround(std::clamp(u, 0.0, 1.0) * 255));
      };
      row[i] = (byte(c.r) << 16) | (byte(c.g) << 8) | byte(c.b);
    }
  }
  cairo_surface_mark_dirty(img);
  const double x0 = f.px(l.extent.x_min), x1 = f.px(l.extent.x_max);
  const double y0 = f.py(l.extent.y_max), y1 = f.py(l.extent.y_min);
  cairo_save(cr);
  cairo_translate(cr, x0, y0);
  cairo_scale(cr, (x1 - x0) / nx, (y1 - y0) / ny);
  cairo_set_source_surface(cr, img, 0, 0);
  cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_NEAREST);
  cairo_rectangle(cr, 0, 0, nx, ny);
  cairo_fill(cr);
  cairo_restore(cr);
  cairo_surface_destroy(img);
}

void draw_grid(cairo_t* cr, const Layout& lay) {
  const Frame& f = lay.f;
  set_color(cr, kGridInk);
  cairo_set_line_width(cr, 1);
  for (double t : lay.xticks) {
    const double x = std::round(f.px(t)) + 0.5;
    cairo_move_to(cr, x, f.top);
    cairo_line_to(cr, x, f.top + f.height);
  }
  for (double t : lay.yticks) {
    const double y = std::round(f.py(t)) + 0.5;
    cairo_move_to(cr, f.left, y);
    cairo_line_to(cr, f.left + f.width, y);
  }
  cairo_stroke(cr);
}

void stroke_style(cairo_t* cr, const LineOptions& o, const Color& c) {
  set_color(cr, c);
  cairo_set_line_width(cr, o.width);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  if (o.dashed) {
    const double d[2] = {6, 4};
    cairo_set_dash(cr, d, 2, 0);
  } else {
    cairo_set_dash(cr, nullptr, 0, 0);
  }
}

void draw_contour(cairo_t* cr, const Axes::Layer& l, const Frame& f) {
  stroke_style(cr, l.line, l.color);
  for (std::size_t k = 0; k + 1 < l.x.size(); k += 2) {
    cairo_move_to(cr, f.px(l.x[k]), f.py(l.y[k]));
    cairo_line_to(cr, f.px(l.x[k + 1]), f.py(l.y[k + 1]));
  }
  cairo_stroke(cr);
}

// A line broken at non-finite points, with its markers.
void draw_line(cairo_t* cr, const Axes::Layer& l, const Frame& f) {
  stroke_style(cr, l.line, l.color);
  bool open = false;
  for (std::size_t k = 0; k < l.x.size(); ++k) {
    if (!std::isfinite(l.x[k]) || !std::isfinite(l.y[k])) {
      open = false;
      continue;
    }
    if (open)
      cairo_line_to(cr, f.px(l.x[k]), f.py(l.y[k]));
    else
      cairo_move_to(cr, f.px(l.x[k]), f.py(l.y[k]));
    open = true;
  }
  cairo_stroke(cr);
  cairo_set_dash(cr, nullptr, 0, 0);
  if (l.line.markers) {
    set_color(cr, l.color);
    for (std::size_t k = 0; k < l.x.size(); ++k) {
      if (!std::isfinite(l.x[k]) || !std::isfinite(l.y[k])) continue;
      cairo_new_sub_path(cr);
      cairo_arc(cr, f.px(l.x[k]), f.py(l.y[k]), l.line.width + 1.2, 0, 2 * kPi);
    }
    cairo_fill(cr);
  }
}

// Labels placed around their dots without overlapping one another or any dot of the layer;
// those with no free place are left out (plot::place_labels).
void draw_scatter_labels(cairo_t* cr, const Axes::Layer& l, const Frame& f) {
  const std::size_t nl = std::min(l.scatter.labels.size(), l.x.size());
  std::vector<std::pair<double, double>> at(l.x.size()), sizes(nl);
  for (std::size_t k = 0; k < l.x.size(); ++k)
    at[k] = std::isfinite(l.x[k]) && std::isfinite(l.y[k]) ? std::pair{f.px(l.x[k]), f.py(l.y[k])}
                                                           : std::pair{kNaN, kNaN};
  for (std::size_t k = 0; k < nl; ++k) {
    const auto sz = measure(cr, l.scatter.labels[k], l.scatter.label_size);
    sizes[k] = {sz.width + 2, sz.height};
  }
  const auto boxes = place_labels(at, sizes, l.scatter.radius + 0.5,
                                  {f.left + 1, f.top + 1, f.width - 2, f.height - 2});
  for (std::size_t k = 0; k < boxes.size(); ++k) {
    if (!boxes[k]) continue;
    const LabelBox& b = *boxes[k];
    // A faint halo keeps the label readable on any background.
    cairo_set_source_rgba(cr, 1, 1, 1, 0.6);
    cairo_rectangle(cr, b.x, b.y, b.width, b.height);
    cairo_fill(cr);
    text(cr, l.scatter.labels[k], b.x + 1, b.y + 0.5 * b.height, l.scatter.label_size, 0, 0.5);
  }
}

void draw_scatter(cairo_t* cr, const Axes::Layer& l, const Frame& f) {
  for (std::size_t k = 0; k < l.x.size(); ++k) {
    if (!std::isfinite(l.x[k]) || !std::isfinite(l.y[k])) continue;
    cairo_new_sub_path(cr);
    cairo_arc(cr, f.px(l.x[k]), f.py(l.y[k]), l.scatter.radius, 0, 2 * kPi);
    set_color(cr, l.color);
    cairo_fill_preserve(cr);
    set_color(cr, l.scatter.edge);
    cairo_set_line_width(cr, 1);
    cairo_stroke(cr);
  }
  draw_scatter_labels(cr, l, f);
}

// The plot area's background and, clipped to it, the heatmaps, the grid and the other layers.
void draw_plot_area(cairo_t* cr, const Panel& p, const Layout& lay) {
  const Frame& f = lay.f;
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_rectangle(cr, f.left, f.top, f.width, f.height);
  cairo_fill(cr);
  cairo_save(cr);
  cairo_rectangle(cr, f.left, f.top, f.width, f.height);
  cairo_clip(cr);
  for (const auto& l : p.layers)
    if (l.kind == Axes::Kind::Heatmap) draw_heatmap(cr, l, f, lay.zr);
  if (p.grid) draw_grid(cr, lay);
  for (const auto& l : p.layers) {
    if (l.kind == Axes::Kind::Contour)
      draw_contour(cr, l, f);
    else if (l.kind == Axes::Kind::Line)
      draw_line(cr, l, f);
    else if (l.kind == Axes::Kind::Scatter)
      draw_scatter(cr, l, f);
  }
  cairo_restore(cr);  // clip
}

void draw_frame_and_labels(cairo_t* cr, const Panel& p, const Box& box, const Layout& lay) {
  const Frame& f = lay.f;
  set_color(cr, kInk);
  cairo_set_line_width(cr, 1);
  cairo_set_dash(cr, nullptr, 0, 0);
  cairo_rectangle(cr, std::round(f.left) + 0.5, std::round(f.top) + 0.5, std::round(f.width),
                  std::round(f.height));
  cairo_stroke(cr);
  const double xstep = tick_step(lay.xticks, f.x.lo, f.x.hi);
  const double ystep = tick_step(lay.yticks, f.y.lo, f.y.hi);
  for (double t : lay.xticks) {
    const double x = std::round(f.px(t)) + 0.5;
    cairo_move_to(cr, x, f.top + f.height);
    cairo_line_to(cr, x, f.top + f.height + 5);
    text(cr, tick_label(t, xstep), x, f.top + f.height + 6, kTickFont, 0.5, 0);
  }
  for (double t : lay.yticks) {
    const double y = std::round(f.py(t)) + 0.5;
    cairo_move_to(cr, f.left - 5, y);
    cairo_line_to(cr, f.left, y);
    text(cr, tick_label(t, ystep), f.left - 7, y, kTickFont, 1, 0.5);
  }
  cairo_stroke(cr);
  text(cr, p.xlabel, f.left + 0.5 * f.width, f.top + f.height + 6 + lay.tick_h + 6, kLabelFont,
       0.5, 0);
  text(cr, p.ylabel, box.x + 6, f.top + 0.5 * f.height, kLabelFont, 0.5, 0, kInk, kPi / 2);
  text(cr, p.title, f.left + 0.5 * f.width, box.y + 6, kTitleFont, 0.5, 0);
}

void draw_colorbar(cairo_t* cr, const Axes::Layer& heat, const Layout& lay) {
  const Frame& f = lay.f;
  const Range& zr = lay.zr;
  const double bar_w = lay.bar_w;
  const double x0 = f.left + f.width + 12, top0 = f.top, h = f.height;
  const int steps = std::max(2, static_cast<int>(h));
  for (int k = 0; k < steps; ++k) {
    set_color(cr, viridis(1.0 - (k + 0.5) / steps));
    cairo_rectangle(cr, x0, top0 + h * k / steps, bar_w, h / steps + 0.6);
    cairo_fill(cr);
  }
  set_color(cr, kInk);
  cairo_rectangle(cr, std::round(x0) + 0.5, std::round(top0) + 0.5, bar_w, std::round(h));
  cairo_stroke(cr);
  const double zstep = tick_step(lay.zticks, zr.lo, zr.hi);
  double zw = 0;
  for (double t : lay.zticks) {
    const double y = std::round(top0 + h - (t - zr.lo) / (zr.hi - zr.lo) * h) + 0.5;
    cairo_move_to(cr, x0 + bar_w, y);
    cairo_line_to(cr, x0 + bar_w + 4, y);
    const std::string s = tick_label(t, zstep);
    zw = std::max(zw, measure(cr, s, kTickFont).width);
    text(cr, s, x0 + bar_w + 6, y, kTickFont, 0, 0.5);
  }
  cairo_stroke(cr);
  text(cr, heat.heatmap.colorbar_label, x0 + bar_w + 6 + zw + 8 + 0.5 * lay.label_h,
       top0 + 0.5 * h, kLabelFont, 0.5, 0.5, kInk, -kPi / 2);
}

const std::string& legend_name(const Axes::Layer& l) {
  return l.kind == Axes::Kind::Scatter ? l.scatter.label : l.line.label;
}

// The legend, in the panel's corner inside the plot area: the layers with a label.
void draw_legend(cairo_t* cr, const Panel& p, const Frame& f) {
  std::vector<const Axes::Layer*> entries;
  for (const auto& l : p.layers)
    if (l.kind != Axes::Kind::Heatmap && !legend_name(l).empty()) entries.push_back(&l);
  if (entries.empty()) return;
  const double row_h = measure(cr, "Ag", kLegendFont).height + 4, swatch = 22;
  double w = 0;
  for (const auto* l : entries) w = std::max(w, measure(cr, legend_name(*l), kLegendFont).width);
  const double bw2 = 8 + swatch + 6 + w + 8, bh2 = 6 + row_h * entries.size() + 4;
  const bool at_left =
      p.corner == Axes::Corner::TopLeft || p.corner == Axes::Corner::BottomLeft;
  const bool at_top = p.corner == Axes::Corner::TopLeft || p.corner == Axes::Corner::TopRight;
  const double lx = at_left ? f.left + 8 : f.left + f.width - bw2 - 8;
  const double ly = at_top ? f.top + 8 : f.top + f.height - bh2 - 8;
  cairo_set_source_rgba(cr, 1, 1, 1, 0.85);
  cairo_rectangle(cr, lx, ly, bw2, bh2);
  cairo_fill_preserve(cr);
  cairo_set_source_rgba(cr, 0, 0, 0, 0.3);
  cairo_set_line_width(cr, 1);
  cairo_stroke(cr);
  for (std::size_t k = 0; k < entries.size(); ++k) {
    const auto* l = entries[k];
    const double cy = ly + 6 + row_h * (k + 0.5);
    if (l->kind == Axes::Kind::Scatter) {
      cairo_new_sub_path(cr);
      cairo_arc(cr, lx + 8 + 0.5 * swatch, cy, l->scatter.radius, 0, 2 * kPi);
      set_color(cr, l->color);
      cairo_fill(cr);
    } else {
      stroke_style(cr, l->line, l->color);
      cairo_move_to(cr, lx + 8, cy);
      cairo_line_to(cr, lx + 8 + swatch, cy);
      cairo_stroke(cr);
      cairo_set_dash(cr, nullptr, 0, 0);
    }
    text(cr, legend_name(*l), lx + 8 + swatch + 6, cy, kLegendFont, 0, 0.5);
  }
}

void render_axes(cairo_t* cr, const Panel& p, const Box& box) {
  const Limits lim = data_limits(p);
  const Layout lay = layout(cr, p, box, lim);
  draw_plot_area(cr, p, lay);
  draw_frame_and_labels(cr, p, box, lay);
  if (lim.heat) draw_colorbar(cr, *lim.heat, lay);
  if (p.legend) draw_legend(cr, p, lay.f);
}

cairo_status_t append(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

void check(cairo_status_t status, const char* what) {
  if (status != CAIRO_STATUS_SUCCESS)
    fail("plot", std::string(what) + ": " + cairo_status_to_string(status));
}

std::string xml_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        if (static_cast<unsigned char>(c) >= 0x20 || c == '\t') out += c;
    }
  }
  return out;
}

// Cairo and fontconfig keep process-wide font caches; they are released at exit so that leak
// checkers (the sanitizer build) see a clean process. Registered on the first render.
void release_font_caches() {
  cairo_debug_reset_static_data();
  FcFini();
}

void render(cairo_t* cr, int width, int height, const std::string& title,
            const std::vector<Axes>& axes, int rows, int cols,
            const std::function<void(cairo_t*, const Axes&, const Box&)>& one) {
  static std::once_flag once;
  std::call_once(once, [] { std::atexit(release_font_caches); });
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  double top = 0;
  if (!title.empty()) {
    const double h = measure(cr, "Ag", kFigureTitleFont).height;
    text(cr, title, 0.5 * width, 8, kFigureTitleFont, 0.5, 0);
    top = h + 12;
  }
  const double pw = static_cast<double>(width) / cols, ph = (height - top) / rows;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c)
      one(cr, axes[static_cast<std::size_t>(r * cols + c)], Box{c * pw, top + r * ph, pw, ph});
}
}  // namespace

struct Renderer {
  static std::string png(const Figure& fig);
  static std::string svg(const Figure& fig);
  static void draw_panel(cairo_t* cr, const Axes& a, const Box& box) {
    render_axes(cr,
                Panel{a.title_, a.xlabel_, a.ylabel_, a.xlim_, a.ylim_, a.equal_aspect_, a.legend_,
                      a.grid_, a.legend_corner_, a.layers_},
                box);
  }
};

std::string Renderer::png(const Figure& fig) {
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, fig.width_, fig.height_);
  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> guard(surface,
                                                                           &cairo_surface_destroy);
  check(cairo_surface_status(surface), "cannot create the image");
  cairo_t* cr = cairo_create(surface);
  std::unique_ptr<cairo_t, decltype(&cairo_destroy)> cguard(cr, &cairo_destroy);
  render(cr, fig.width_, fig.height_, fig.title_, fig.axes_, fig.rows_, fig.cols_,
         draw_panel);
  check(cairo_status(cr), "drawing failed");
  std::string out;
  check(cairo_surface_write_to_png_stream(surface, append, &out), "cannot encode PNG");
  return out;
}

std::string Renderer::svg(const Figure& fig) {
  std::string out;
  {
    cairo_surface_t* surface = cairo_svg_surface_create_for_stream(append, &out, fig.width_, fig.height_);
    std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> guard(
        surface, &cairo_surface_destroy);
    check(cairo_surface_status(surface), "cannot create the SVG document");
    cairo_svg_surface_set_document_unit(surface, CAIRO_SVG_UNIT_PX);
    cairo_t* cr = cairo_create(surface);
    render(cr, fig.width_, fig.height_, fig.title_, fig.axes_, fig.rows_, fig.cols_,
           draw_panel);
    const cairo_status_t status = cairo_status(cr);
    cairo_destroy(cr);
    check(status, "drawing failed");
    cairo_surface_finish(surface);
    check(cairo_surface_status(surface), "cannot write SVG");
  }
  // The document's <title>: the figure's, else the panels' titles.
  std::string name = fig.title_;
  if (name.empty())
    for (const auto& a : fig.axes_)
      if (!a.title_.empty()) name += (name.empty() ? "" : "; ") + a.title_;
  if (!name.empty()) {
    const auto svg_open = out.find("<svg");
    const auto end = svg_open == std::string::npos ? svg_open : out.find('>', svg_open);
    if (end != std::string::npos) out.insert(end + 1, "\n<title>" + xml_escape(name) + "</title>");
  }
  return out;
}

std::string Figure::png() const { return Renderer::png(*this); }

std::string Figure::svg() const { return Renderer::svg(*this); }

}  // namespace gmi::plot
