#pragma once
// The expected error's lines of the CLI (gmi synth, gmi eval): one helper per output so that the
// commands' functions gain a call, not a block (docs/method.md, "Expected error").

#include <string>
#include <vector>

#include "gmi/eval/calibration.hpp"
#include "gmi/eval/evaluate.hpp"
#include "gmi/interp/expected_error.hpp"

namespace gmi::cli {

// "expected error: pose 1.87 (80% interval 0.52 to 3.91, file units), control ..." for the
// synthesizer's current control, or a line saying why there is none (rbf, blend-space, trend).
std::string expected_error_line(const ErrorModel& em, Synthesizer& syn);

// gmi eval's leave-one-out calibration: Spearman of the expected errors with the measured ones
// and the share of the measured errors inside the intervals, beside rho's Spearman.
std::string loo_calibration_text(const LooResult& loo);

}  // namespace gmi::cli
