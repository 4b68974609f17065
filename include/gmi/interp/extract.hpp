#pragma once
// Control-vector extractors (docs/method.md 1): the parameters a motion achieves, measured the same
// way for the samples and for synthesized motions. See docs/manifest-reference.toml for
// definitions.

#include <Eigen/Core>

#include "gmi/interp/manifest.hpp"
#include "gmi/motion/motion.hpp"

namespace gmi {

// Measures `settings` on a motion whose body root is joint `body_root`. The motion need not be
// canonical: every extractor is expressed in the body root's frame-0 floor placement. Throws
// gmi::Error (naming `name`) for the explicit extractor, a missing joint or a frame out of range.
Eigen::VectorXd extract_control(const Motion& motion, const ExtractorSettings& settings,
                                int body_root, const std::string& name = "<motion>");

}  // namespace gmi
