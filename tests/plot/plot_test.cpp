// gmi::plot: ticks, colours, and rendered figures read back pixel by pixel.
#include "gmi/plot/plot.hpp"

#include <cairo.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "gmi/core/error.hpp"
#include "gmi/core/io.hpp"
#include "test_paths.hpp"

namespace fs = std::filesystem;
using gmi::plot::Color;

namespace {

// A decoded PNG: width, height and 0xRRGGBB per pixel.
struct Image {
  int width = 0, height = 0;
  std::vector<unsigned> rgb;
  unsigned at(int x, int y) const { return rgb[static_cast<std::size_t>(y * width + x)]; }
};

struct Reader {
  const std::string* bytes;
  std::size_t pos = 0;
};

cairo_status_t read_chunk(void* closure, unsigned char* data, unsigned int length) {
  auto* r = static_cast<Reader*>(closure);
  if (r->pos + length > r->bytes->size()) return CAIRO_STATUS_READ_ERROR;
  std::copy_n(r->bytes->data() + r->pos, length, data);
  r->pos += length;
  return CAIRO_STATUS_SUCCESS;
}

Image decode(const std::string& png) {
  Reader reader{&png};
  cairo_surface_t* s = cairo_image_surface_create_from_png_stream(read_chunk, &reader);
  EXPECT_EQ(cairo_surface_status(s), CAIRO_STATUS_SUCCESS);
  Image img;
  img.width = cairo_image_surface_get_width(s);
  img.height = cairo_image_surface_get_height(s);
  const int stride = cairo_image_surface_get_stride(s);
  const unsigned char* data = cairo_image_surface_get_data(s);
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      img.rgb.push_back(reinterpret_cast<const std::uint32_t*>(data + y * stride)[x] & 0xffffff);
  cairo_surface_destroy(s);
  return img;
}

unsigned to_rgb(const Color& c) {
  auto b = [](double u) { return static_cast<unsigned>(std::lround(u * 255)); };
  return (b(c.r) << 16) | (b(c.g) << 8) | b(c.b);
}

// Bounding box of the pixels of one exact colour: {x0, y0, x1, y1, count}.
std::array<int, 5> box_of(const Image& img, unsigned rgb) {
  std::array<int, 5> b{img.width, img.height, -1, -1, 0};
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      if (img.at(x, y) == rgb) {
        b[0] = std::min(b[0], x);
        b[1] = std::min(b[1], y);
        b[2] = std::max(b[2], x);
        b[3] = std::max(b[3], y);
        ++b[4];
      }
  return b;
}

fs::path temp_dir(const std::string& name) {
  const fs::path d = gmi::test::ScratchRoot::path() / ("gmi_plot_test_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

}  // namespace

TEST(PlotTicks, NiceStepsCoverTheRange) {
  const auto a = gmi::plot::nice_ticks(0, 1, 5);  // step 0.2
  ASSERT_EQ(a.size(), 6u);
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(a[k], 0.2 * k, 1e-12);
  const auto t = gmi::plot::nice_ticks(-3.7, 12.2, 7);  // 15.9 / 7 = 2.27: step 2.5
  ASSERT_EQ(t.size(), 6u);
  EXPECT_DOUBLE_EQ(t[1] - t[0], 2.5);
  EXPECT_DOUBLE_EQ(t.front(), -2.5);
  EXPECT_DOUBLE_EQ(t.back(), 10);
  EXPECT_EQ(gmi::plot::nice_ticks(-3.7, 12.2, 6)[1], 5.0);  // 2.65: step 5
  EXPECT_EQ(gmi::plot::nice_ticks(3, 3).size(), 1u);
  EXPECT_EQ(gmi::plot::tick_label(0.30000000000000004, 0.1), "0.3");
  EXPECT_EQ(gmi::plot::tick_label(-1e-17, 0.25), "0.00");
  EXPECT_EQ(gmi::plot::tick_label(250, 50), "250");
}

TEST(PlotColor, ViridisEndsAndMonotoneLightness) {
  EXPECT_EQ(to_rgb(gmi::plot::viridis(0)), 0x440154u);  // matplotlib's first and last entries
  EXPECT_EQ(to_rgb(gmi::plot::viridis(1)), 0xfde725u);
  EXPECT_EQ(to_rgb(gmi::plot::viridis(-3)), 0x440154u);  // clamped
  // Perceptual maps get lighter monotonically (luma as a proxy).
  double last = -1;
  for (int k = 0; k <= 64; ++k) {
    const Color c = gmi::plot::viridis(k / 64.0);
    const double luma = 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b;
    EXPECT_GT(luma, last) << k;
    last = luma;
  }
}

TEST(PlotFigure, HeatmapCellsLandWhereTheyBelong) {
  gmi::plot::Figure fig(320, 240);
  auto& ax = fig.axes();
  ax.set_title("cells");
  ax.set_xlabel("x");
  ax.set_ylabel("y");
  Eigen::MatrixXd z(2, 2);  // row 0 at the bottom
  z << 0.0, 1.0, 0.5, std::numeric_limits<double>::quiet_NaN();
  gmi::plot::HeatmapOptions opt;
  opt.z_min = 0;
  opt.z_max = 1;
  opt.colorbar_label = "value";
  ax.heatmap(z, {0, 2, 0, 2}, opt);
  ax.set_grid(false);
  const Image img = decode(fig.png());
  ASSERT_EQ(img.width, 320);
  ASSERT_EQ(img.height, 240);
  EXPECT_EQ(img.at(0, 0), 0xffffffu);  // background
  const auto low = box_of(img, to_rgb(gmi::plot::viridis(0)));
  // The colour bar never shows the exact end colours (it samples mid-pixel), so the darkest
  // colour is the bottom-left cell alone.
  ASSERT_GT(low[4], 1000);
  const int w = low[2] - low[0] + 1, h = low[3] - low[1] + 1;
  EXPECT_NEAR(w, h * 1.0, 0.5 * h);  // a square-ish cell of a 2 x 2 grid
  const int cx = (low[0] + low[2]) / 2, cy = (low[1] + low[3]) / 2;
  EXPECT_EQ(img.at(cx + w, cy), to_rgb(gmi::plot::viridis(1)));    // bottom-right: z(0, 1) = 1
  EXPECT_EQ(img.at(cx, cy - h), to_rgb(gmi::plot::viridis(0.5)));  // top-left: z(1, 0) = 0.5
  EXPECT_EQ(img.at(cx + w, cy - h), 0xbbbbbbu);                    // top-right: NaN, grey
  // The colour bar right of the cells: yellow at its top, purple-ish at its bottom.
  EXPECT_GT(box_of(img, to_rgb(gmi::plot::viridis(1)))[4], 1000);
}

TEST(PlotFigure, LinesScatterLegendAndEqualAspect) {
  gmi::plot::Figure fig(400, 300, 1, 2);
  auto& a = fig.axes(0, 0);
  a.line(std::vector<double>{0, 1, 2}, std::vector<double>{0, 1, 0},
         {.label = "path", .color = Color::hex(0xd62728), .width = 3});
  a.scatter({0.5}, {0.5},
            {.label = "dot",
             .color = Color::hex(0x1f77b4),
             .radius = 4,
             .edge = Color::hex(0xffffff),
             .labels = {"A"}});
  a.set_equal_aspect();
  a.set_legend(false);  // its swatch is red too
  auto& b = fig.axes(0, 1);
  b.line(std::vector<double>{0, 10}, std::vector<double>{5, 5});
  fig.set_title("two panels");
  const Image img = decode(fig.png());
  const auto red = box_of(img, 0xd62728);
  ASSERT_GT(red[4], 50);
  EXPECT_LT(red[2], 200);  // the first panel's line stays in the left half
  // Equal aspect: the path spans 2 units across and 1 up, so its box is about twice as wide.
  const double w = red[2] - red[0], h = red[3] - red[1];
  EXPECT_NEAR(w / h, 2.0, 0.35);
  EXPECT_THROW(fig.axes(1, 0), gmi::Error);
  EXPECT_THROW(a.line(std::vector<double>{1, 2}, std::vector<double>{1}), gmi::Error);
  gmi::plot::ScatterOptions one_label;
  one_label.labels = {"one"};
  EXPECT_THROW(a.scatter({1, 2}, {1, 2}, one_label), gmi::Error);
  EXPECT_THROW(gmi::plot::Figure(10, 10), gmi::Error);
}

TEST(PlotFigure, SvgNamesItsTitle) {
  gmi::plot::Figure fig(300, 200);
  fig.set_title("Reliability <map> & more");
  fig.axes().line(std::vector<double>{0, 1}, std::vector<double>{0, 1});
  const std::string svg = fig.svg();
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("<title>Reliability &lt;map&gt; &amp; more</title>"), std::string::npos);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
}

TEST(PlotFigure, SaveIsAtomicAndChecksTheExtension) {
  const fs::path dir = temp_dir("save");
  gmi::plot::Figure fig(200, 150);
  fig.axes().line(std::vector<double>{0, 1}, std::vector<double>{1, 0});
  gmi::write_file_atomic(dir / "old.png", std::string("old"));
  fig.save(dir / "old.png");  // replaced whole
  EXPECT_EQ(decode(gmi::read_file(dir / "old.png")).width, 200);
  fig.save(dir / "sub" / "fig.SVG");
  EXPECT_NE(gmi::read_file(dir / "sub" / "fig.SVG").find("<svg"), std::string::npos);
  gmi::write_file_atomic(dir / "keep.pdf", std::string("old"));
  EXPECT_THROW(fig.save(dir / "keep.pdf"), gmi::Error);
  EXPECT_EQ(gmi::read_file(dir / "keep.pdf"), "old");
  // Nothing but the three files (no temporaries left).
  int files = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 3);
  fs::remove_all(dir);
}

// Issue 24: gmi map's sample labels overlapped into mush at 30 samples. place_labels puts each
// label around its dot where it overlaps no other label and no dot, inside the area, and leaves
// out what does not fit.
TEST(PlotLabels, PlacedWithoutOverlapOrThinned) {
  std::vector<std::pair<double, double>> pts, sizes;
  for (int k = 0; k < 30; ++k) {  // a crowd: 30 dots within 90 x 60 pixels
    pts.push_back({100 + 15.0 * (k % 7), 100 + 12.0 * (k / 7)});
    sizes.push_back({70, 12});
  }
  pts.push_back({400, 300});  // alone
  sizes.push_back({70, 12});
  pts.push_back({495, 200});  // at the area's right edge: its label goes left
  sizes.push_back({70, 12});
  const gmi::plot::LabelBox area{0, 0, 500, 400};
  const double radius = 4.5;
  const auto boxes = gmi::plot::place_labels(pts, sizes, radius, area);
  ASSERT_EQ(boxes.size(), pts.size());
  int placed = 0;
  for (std::size_t a = 0; a < boxes.size(); ++a) {
    if (!boxes[a]) continue;
    ++placed;
    const auto& b = *boxes[a];
    EXPECT_GE(b.x, area.x);
    EXPECT_GE(b.y, area.y);
    EXPECT_LE(b.x + b.width, area.x + area.width);
    EXPECT_LE(b.y + b.height, area.y + area.height);
    for (std::size_t c = a + 1; c < boxes.size(); ++c)
      if (boxes[c]) {
        const auto& o = *boxes[c];
        EXPECT_FALSE(b.x < o.x + o.width && o.x < b.x + b.width && b.y < o.y + o.height &&
                     o.y < b.y + b.height)
            << a << " overlaps " << c;
      }
    for (const auto& [px, py] : pts) {
      const double nx = std::clamp(px, b.x, b.x + b.width), ny = std::clamp(py, b.y, b.y + b.height);
      EXPECT_GE(std::hypot(nx - px, ny - py), radius) << "label " << a << " covers a dot";
    }
    // Next to its own dot: within the radius, the gap and the label's size.
    EXPECT_LT(std::abs(b.x + 0.5 * b.width - pts[a].first), 0.5 * b.width + radius + 4);
    EXPECT_LT(std::abs(b.y + 0.5 * b.height - pts[a].second), 0.5 * b.height + radius + 4);
  }
  EXPECT_LT(placed, 32);  // the crowd is thinned
  EXPECT_GT(placed, 6);
  ASSERT_TRUE(boxes[30]);
  EXPECT_DOUBLE_EQ(boxes[30]->x, 400 + radius + 3);  // right of its dot, vertically centred
  EXPECT_DOUBLE_EQ(boxes[30]->y, 300 - 6);
  ASSERT_TRUE(boxes[31]);
  EXPECT_DOUBLE_EQ(boxes[31]->x, 495 - radius - 3 - 70);
}
