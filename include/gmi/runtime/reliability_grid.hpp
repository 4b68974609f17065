#pragma once
// Reliability over a 2D slice of the control space (the paper's Fig. 8): rho(c) on a regular grid
// of cells over two control axes, every other axis held fixed. Runtime only (Model +
// Synthesizer): rho comes from Synthesizer::reliabilities (Synthesizer::reliability for many
// control vectors at once), never re-derived here.

#include <Eigen/Core>
#include <limits>

#include "gmi/runtime/model.hpp"

namespace gmi::interp {

struct GridSpec {
  int axis_x = 0, axis_y = 1;  // control axes (0-based), distinct, < model dimension
  // Full control vector (model dimension entries, axes' units); its entries on axis_x / axis_y
  // are ignored. Empty = the midpoint of the model's bounds.
  Eigen::VectorXd fixed;
  // Ranges in the axes' units, lo < hi; NaN = the model's bounds on that axis.
  double x_min = std::numeric_limits<double>::quiet_NaN();
  double x_max = std::numeric_limits<double>::quiet_NaN();
  double y_min = std::numeric_limits<double>::quiet_NaN();
  double y_max = std::numeric_limits<double>::quiet_NaN();
  // Cells along x and y, each >= 2, nx * ny <= limits::kMaxGridCells.
  int nx = 200, ny = 200;
};

struct ReliabilityGrid {
  GridSpec spec;  // as used: NaNs and an empty `fixed` resolved
  Eigen::VectorXd xs,
      ys;               // nx / ny cell-centre coordinates: x_min + (i + 0.5) (x_max - x_min) / nx
  Eigen::MatrixXd rho;  // ny x nx; rho(j, i) at (xs(i), ys(j)), via Synthesizer::reliabilities
};

// rho over the grid, on the machine's cores (up to 8 threads, one Synthesizer each; `model` is
// only borrowed for the call). Ranges may reach outside the model's bounds (rho falls there).
// Throws gmi::Error naming the field for a bad spec: an axis out of range or both axes equal (so a
// model of dimension 1 has no grid), `fixed` of the wrong size or not finite, a range not finite
// or empty, fewer than 2 cells on an axis or more than limits::kMaxGridCells in all.
ReliabilityGrid reliability_grid(const Model& model, const GridSpec& spec);

}  // namespace gmi::interp
