#pragma once
// The expected error's lines of the CLI (gmi synth, gmi eval): one helper per output so that the
// commands' functions gain a call, not a block (docs/method.md, "Expected error").

#include <string>
#include <vector>

#include "gmi/eval/calibration.hpp"
#include "gmi/eval/figures.hpp"
#include "gmi/runtime/reliability_grid.hpp"
#include "gmi/eval/evaluate.hpp"
#include "gmi/runtime/expected_error.hpp"

namespace gmi::cli {

// "expected error: pose 1.87 (80% interval 0.52 to 3.91, cm), control ..." for the estimate e of
// em (a synthesis job's SynthesisResult::expected_error, or em.estimate), or a line saying why
// there is none (rbf, blend-space, trend). `units`: the clips' length unit as length_units() says.
std::string expected_error_line(const ErrorModel& em, const ExpectedError& e, Mode mode,
                                const std::string& units);

// The model's length unit for printed lengths: its manifest's `length_unit` ("cm"), or "file
// units" when the manifest says none (or no longer parses).
std::string length_units(const Model& model);

// gmi eval's leave-one-out calibration: Spearman of the expected errors with the measured ones
// and the share of the measured errors inside the intervals, beside rho's Spearman.
std::string loo_calibration_text(const LooResult& loo);

// gmi map --expected-error: the grid's values replaced by the expected error at each cell (the
// control's when the model has an extractor, its seen part measured on the cell's motion, else
// the pose's; in length_units or the axes' units) and the figure's settings made to draw them
// (colour bar from 0 to the largest, white contours at the 50th, 75th and 90th percentiles). Returns the CSV column's name. Throws gmi::Error for a model
// without an expected error (rbf, blend-space, trend).
std::string expected_error_map(std::shared_ptr<const Model> model, interp::ReliabilityGrid& grid,
                               eval::MapFigureSettings& fs);

}  // namespace gmi::cli
