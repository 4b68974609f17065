#pragma once
// gmi::plot: small scientific figures written as PNG or SVG through Cairo, with real text.
//
// A Figure is a grid of Axes panels (rows x cols, filled row by row), each with linear axes whose
// ticks are "nice" numbers (1, 2, 2.5 or 5 times a power of ten), a title, axis labels, and any
// number of layers drawn in the order they were added:
//   - line:    a polyline (x, y); a non-finite point breaks it;
//   - scatter: dots, optionally each with a text label beside it;
//   - heatmap: a grid of values coloured with viridis, with a colour bar at the panel's right;
//   - contour: iso-lines of a grid at given levels (marching squares).
// Layers with a label appear in the panel's legend. Equal-aspect axes (one data unit is as long on
// x as on y) widen the shorter range around its centre; use them for floor paths.
//
// Sizes are pixels for PNG and CSS pixels for SVG. Saving renders the whole figure in memory first
// and writes it atomically (core/io.hpp): on any failure the target is left as it was. In SVG the
// text is drawn as glyph outlines (Cairo's SVG surface); the figure's title is also the document's
// <title>, so the file names what it shows.
//
// Nothing here knows about motions or models: callers hand in plain numbers. The drawing itself
// lives in a module of its own, libgmi_plot_cairo.so (the only part of gmi that links Cairo and
// fontconfig), loaded on the first png(), svg() or save(): a process that draws nothing does not
// load Cairo's twenty-odd libraries. A missing module is a gmi::Error naming where it looked.

#include <Eigen/Core>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace gmi::plot {

// An RGBA colour, each channel in [0, 1].
struct Color {
  double r = 0, g = 0, b = 0, a = 1;
  // From 0xRRGGBB, opaque.
  static Color hex(unsigned rgb);
  bool operator==(const Color&) const = default;
};

// Matplotlib's viridis colour map (perceptually uniform, readable in grey and by most colour-blind
// readers) at t in [0, 1]; t outside is clamped, NaN gives mid grey. Linear interpolation in sRGB
// between 17 entries of the table, t = 0, 1/16, ..., 1.
Color viridis(double t);

// Categorical colour i of a 10-colour palette (cycles; i < 0 is taken modulo 10).
Color palette(int i);

// The tick positions for [lo, hi]: multiples of a nice step (1, 2, 2.5 or 5 x 10^k) inside the
// range, about `target` of them (at least 2 when the range is not empty). lo == hi gives {lo}.
std::vector<double> nice_ticks(double lo, double hi, int target = 6);

// Text for a tick value given the step between ticks: as many decimals as the step needs, no "-0".
std::string tick_label(double value, double step);

// Where point labels go (the renderer's scatter labels; pixels, y down). Label k, of size
// sizes[k] (width, height), belongs to the dot of radius `radius` at points[k]. Each label, in
// order, takes the first of eight places around its dot (right, left, above, below, then the four
// diagonals, `gap` pixels from the dot) that lies inside `area` and overlaps neither a label
// placed before it nor any dot (its own included); a label with no such place is left out, so
// that crowded dots are thinned instead of drawn into one another. Returns, per label, its box's
// top-left corner, or nullopt when it is left out.
struct LabelBox {
  double x = 0, y = 0, width = 0, height = 0;
};
std::vector<std::optional<LabelBox>> place_labels(const std::vector<std::pair<double, double>>& points,
                                                  const std::vector<std::pair<double, double>>& sizes,
                                                  double radius, const LabelBox& area,
                                                  double gap = 3);

// The rectangle a grid of cells covers, in data units (cell edges, not centres).
struct Extent {
  double x_min = 0, x_max = 1, y_min = 0, y_max = 1;
};

struct LineOptions {
  std::string label;           // legend entry; empty = none
  std::optional<Color> color;  // default: the panel's next palette colour
  double width = 1.8;          // pixels
  bool dashed = false;
  bool markers = false;  // a small dot at every vertex
};

struct ScatterOptions {
  std::string label;                  // legend entry; empty = none
  std::optional<Color> color;         // default: the panel's next palette colour
  double radius = 4;                  // pixels
  Color edge = Color::hex(0xffffff);  // outline (width 1 px) so dots read on a heatmap
  std::vector<std::string> labels;    // empty, or one text per point, drawn beside it
  double label_size = 10;             // pixels
};

struct HeatmapOptions {
  std::string colorbar_label;  // text beside the colour bar
  // Values mapped to the ends of the colour map; NaN = the data's min / max (finite entries).
  double z_min = std::numeric_limits<double>::quiet_NaN();
  double z_max = std::numeric_limits<double>::quiet_NaN();
};

class Figure;
struct Renderer;  // the drawing (src/plot/render_cairo.cpp)

class Axes {
 public:
  void set_title(std::string title) { title_ = std::move(title); }
  void set_xlabel(std::string label) { xlabel_ = std::move(label); }
  void set_ylabel(std::string label) { ylabel_ = std::move(label); }
  // Fixed limits (lo < hi, finite; else gmi::Error); default: the layers' extent (lines and
  // scatter padded by 4% of the range, heatmaps exactly).
  void set_xlim(double lo, double hi);
  void set_ylim(double lo, double hi);
  // One data unit equally long on both axes (the shorter range is widened about its centre).
  void set_equal_aspect(bool on = true) { equal_aspect_ = on; }
  void set_legend(bool on) { legend_ = on; }  // default on (shown when any layer has a label)
  // Which corner of the plot area holds the legend (default top right).
  enum class Corner { TopRight, TopLeft, BottomRight, BottomLeft };
  void set_legend_corner(Corner c) { legend_corner_ = c; }
  void set_grid(bool on) { grid_ = on; }  // light lines at the ticks; default on

  // x, y: equally long (else gmi::Error).
  void line(const std::vector<double>& x, const std::vector<double>& y,
            const LineOptions& options = {});
  void line(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& y,
            const LineOptions& options = {});
  void scatter(const std::vector<double>& x, const std::vector<double>& y,
               const ScatterOptions& options = {});
  // z: ny x nx, z(j, i) the cell whose x runs over the i-th of nx equal parts of the extent's x
  // range and y over the j-th of ny parts (row 0 at y_min, at the bottom). Non-finite cells are
  // drawn grey. At most one heatmap per panel (its colour bar); a second throws gmi::Error.
  void heatmap(const Eigen::Ref<const Eigen::MatrixXd>& z, const Extent& extent,
               const HeatmapOptions& options = {});
  // Iso-lines of z (laid out as for heatmap, but values at cell centres) at each level, one legend
  // entry for all of them when options.label is set.
  void contour(const Eigen::Ref<const Eigen::MatrixXd>& z, const Extent& extent,
               const std::vector<double>& levels, const LineOptions& options = {});

  // --- what a layer is (used by the renderer)
  enum class Kind { Line, Scatter, Heatmap, Contour };
  struct Layer {
    Kind kind = Kind::Line;
    std::vector<double> x, y;  // line / scatter points; contour: segments as pairs of points
    Color color;
    LineOptions line;
    ScatterOptions scatter;
    Eigen::MatrixXd z;  // heatmap
    Extent extent;
    HeatmapOptions heatmap;
  };

 private:
  friend class Figure;
  friend struct Renderer;
  Color next_color() { return palette(color_index_++); }

  std::string title_, xlabel_, ylabel_;
  std::optional<std::pair<double, double>> xlim_, ylim_;
  bool equal_aspect_ = false, legend_ = true, grid_ = true;
  Corner legend_corner_ = Corner::TopRight;
  int color_index_ = 0;
  std::vector<Layer> layers_;
};

class Figure {
 public:
  // width x height pixels (each in [50, 10000]), rows x cols panels (each in [1, 16]); gmi::Error
  // otherwise.
  explicit Figure(int width = 800, int height = 600, int rows = 1, int cols = 1);

  // Panel (row, col), 0-based; gmi::Error when outside the grid.
  Axes& axes(int row = 0, int col = 0);
  void set_title(std::string title) { title_ = std::move(title); }

  int width() const { return width_; }
  int height() const { return height_; }

  // The whole figure as PNG bytes / SVG text.
  std::string png() const;
  std::string svg() const;
  // Writes PNG or SVG by the path's extension (.png / .svg, any case), atomically. Throws
  // gmi::Error naming the path for another extension or a failed write.
  void save(const std::filesystem::path& path) const;

 private:
  friend struct Renderer;
  int width_, height_, rows_, cols_;
  std::string title_;
  std::vector<Axes> axes_;
};

}  // namespace gmi::plot
