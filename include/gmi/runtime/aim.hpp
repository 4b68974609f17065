#pragma once
// Constraint correction at synthesis ("aim", docs/method.md "Aiming"): a declared runtime feature
// on top of any model, whatever its mode. A blend of the samples' joint rotations does not, in
// general, achieve the control vector it was asked for (forward kinematics is not linear in the
// rotations), and the miss is systematic: the same target misses the same way every time. aim()
// measures the miss with the model's own extractor and re-synthesizes at a corrected control:
//   u_0 = c;  motion_k = synthesize(u_k);  c_hat_k = extract_control(motion_k);
//   e_k = c_hat_k - c (in units of each axis's range, the model's bounds);
//   u_{k+1} = u_k - J_k^{-1} e_k,  J_0 = I, J updated by Broyden's rule (a secant method: the first
//   step is the plain correction c + (c - c_hat)),
// and keeps the iterate with the smallest |e_k|, so that the result is never worse than the plain
// synthesis (iterate 0). A trial that does not shrink |e| by 1% is rejected: J is still updated
// from it and the next trial starts from the same control. It stops when every |e| entry is at
// most `tolerance`, after two rejected trials in a row, or after max_iterations trials. The
// control used may leave the bounds by up to max_excess of each axis's range (it is clamped
// there; the model extrapolates).
//
// Works for every extractor that measures something: end-effector (turning angle differences
// taken modulo 360 degrees), root displacement, heading change, mean speed, footprints. Refused
// (gmi::Error): the explicit extractor (there is no c_hat to compare). Chains of gait windows
// (module chain) can aim each segment the same way: the extractors of gait windows are measured
// in the window's own control frame, so the placement does not change c_hat.

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "gmi/align/root.hpp"
#include "gmi/runtime/synthesizer.hpp"

namespace gmi::interp {

struct AimSettings {
  int max_iterations = 4;  // trials (corrections) after the plain synthesis, 0..100 (0 = plain)
  // Stop when every |e| entry is at most this fraction of its axis's range (default 1e-5: 0.002
  // deg and 0.002 cm on the reaching family's 220 deg x 200 cm).
  double tolerance = 1e-5;
  // The control used may leave the bounds by at most this fraction of each axis's range.
  double max_excess = 0.25;
  align::FloorPlacement start;  // placement of every synthesized motion (Synthesizer::synthesize)
};

struct AimResult {
  Motion motion;             // the best iterate's motion, placed at settings.start
  Eigen::VectorXd control;   // the control vector that produced it (axes' units)
  Eigen::VectorXd achieved;  // its c_hat, measured by the model's extractor (axes' units)
  // |e| (Euclidean, in units of each axis's range) of the best iterate and of the plain synthesis.
  double error = 0, plain_error = 0;
  int syntheses = 0;  // motions synthesized (1 + corrections tried)
  int best = 0;       // which iterate was kept (0 = the plain synthesis)
  std::vector<double> errors;  // |e_k| of every iterate, in order
};

// Whether aim() can work with this extractor; when not, *why says why (may be null).
bool aim_supported(const ExtractorSettings& extractor, std::string* why = nullptr);

// c_hat - c for the model's extractor, per axis in the axes' units (end-effector turning angles
// wrapped into (-180, 180]).
Eigen::VectorXd control_difference(const ExtractorSettings& extractor, const Eigen::VectorXd& c_hat,
                                   const Eigen::VectorXd& c);

// Aims `synth`'s model at `target` (axes' units, the model's dimension). Leaves synth's control at
// the kept iterate's. Throws gmi::Error for an unsupported extractor (aim_supported), a target of
// the wrong size or not finite, or settings out of range (max_iterations < 0 or > 100, tolerance
// or max_excess negative or not finite).
AimResult aim(Synthesizer& synth, const Eigen::VectorXd& target, const AimSettings& settings = {});

// The same search around any way of making a motion for a control vector: `synthesize(u)` returns
// the motion for control u (axes' units; e.g. a model built on transformed controls, or a
// synthesis followed by a correction), `extractor` and `body_root` measure it, `lower` and `upper`
// are the bounds the ranges and max_excess refer to. aim(synth, ...) is this with
// synth.synthesize(u, settings.start) (settings.start is not used otherwise). Throws as aim does
// (an explicit extractor, sizes that disagree, a target or bounds not finite, settings out of
// range).
AimResult aim_with(const std::function<Motion(const Eigen::VectorXd&)>& synthesize,
                   const ExtractorSettings& extractor, int body_root, const Eigen::VectorXd& lower,
                   const Eigen::VectorXd& upper, const Eigen::VectorXd& target,
                   const AimSettings& settings = {});

}  // namespace gmi::interp
