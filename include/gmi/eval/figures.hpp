#pragma once
// The reliability tools' figures (gmi map, gmi variogram, gmi eval): plain gmi::plot figures made
// from the library's numbers, so the CLI and the server draw the same pictures.

#include <string>

#include "gmi/eval/evaluate.hpp"
#include "gmi/interp/frame_variogram.hpp"
#include "gmi/runtime/kernel_series.hpp"
#include "gmi/runtime/model.hpp"
#include "gmi/runtime/reliability_grid.hpp"
#include "gmi/plot/plot.hpp"

namespace gmi::eval {

// An axis's label from the model: "turn [deg]" (the name alone when it has no unit).
std::string axis_label(const Model& model, int axis);

struct MapFigureSettings {
  int width = 820, height = 680;  // pixels
  // Label each sample's dot with its name: -1 = when the model has at most 40 samples whose names
  // have at most 12 characters.
  int label_samples = -1;
  // Iso-lines of rho drawn over the map (white, thin); empty = none.
  std::vector<double> rho_levels{0.7, 0.8, 0.9};
  // Optional overlay: contours of a second grid (e.g. the control error) at its own cell
  // centres, laid out as interp::ReliabilityGrid::rho over the same slice; empty = none. Dashed
  // orange, one line width per level (thin to thick in the levels' order).
  Eigen::MatrixXd overlay;
  std::vector<double> overlay_levels;
  std::string overlay_label;  // legend entry of the overlay
  // What the heatmap shows (gmi map --expected-error): empty = rho (0 to 1, "Reliability"); else
  // the grid's values from 0 to value_max under this colour-bar label and title word, and
  // rho_levels are contours of those values.
  std::string value_label, value_title;
  double value_max = 1;
};

// rho over the slice (viridis, 0 to 1, colour bar), the samples as dots (hollow when their
// control differs from the slice's fixed values on another axis), rho iso-lines, axes named with
// the model's names and units; the title names the model, its mode, N and the fixed values.
plot::Figure map_figure(const Model& model, const interp::ReliabilityGrid& grid,
                        const MapFigureSettings& settings = {});

// A one-axis model's map (gmi map on D = 1): rho along the axis as a line (0 to 1) over `xs`
// (axes' units), the rho levels as dotted guides, the samples as dots on the line, labelled as
// map_figure does; with `error` (the control error at `error_xs`, both empty for none) a second
// panel below it with the control error along the same axis, `settings.overlay_label` its title.
plot::Figure map_line_figure(const Model& model, const Eigen::VectorXd& xs,
                             const Eigen::VectorXd& rho, const Eigen::VectorXd& error_xs,
                             const Eigen::VectorXd& error, const MapFigureSettings& settings = {});

// The experimental variogram of one frame (Fig. 3): the pair cloud (grey dots), this frame's bin
// estimates, the estimate the fit saw (pooled over frames), and the fitted model's curve; x in
// normalized control units, y in the pose distance's units squared.
plot::Figure variogram_figure(const Model& model, const interp::FrameVariogram& v, int width = 820,
                              int height = 560);

// The reliability kernel over time (Fig. 10): four panels, nugget theta0, partial sill theta1,
// range theta2 and the exponent p, against the aligned frame.
plot::Figure kernel_series_figure(const Model& model, const interp::KernelSeries& s,
                                  int width = 900, int height = 640);

// Leave-one-out pose error per captured frame (LooSample::pose_errors), one line per sample
// (Fig. 6), against the time in the captured window (0 to 1: the windows differ in length), with
// their mean over the samples on 101 uniform times (each curve interpolated linearly); `title`
// names the family.
plot::Figure loo_figure(const LooResult& loo, const std::string& title, int width = 900,
                        int height = 560);

// Control error against rho for S random targets (the accuracy evaluation), one dot per target.
plot::Figure error_vs_rho_figure(const Eigen::VectorXd& rho, const Eigen::VectorXd& error,
                                 const std::string& title, const std::string& unit, int width = 760,
                                 int height = 560);

}  // namespace gmi::eval
