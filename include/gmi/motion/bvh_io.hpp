#pragma once
// BVH document <-> Motion, and file helpers.

#include <filesystem>
#include <optional>

#include "gmi/bvh/document.hpp"
#include "gmi/motion/motion.hpp"

namespace gmi {

// A joint's local translation is its OFFSET with each listed position channel replacing that
// component (channels are applied, not added to the OFFSET); its local rotation is the product of
// its rotation channels in file order (the first listed is outermost), identity without any.
// Throws gmi::Error for a document without joints or with a frame table of the wrong width.
Motion motion_from_bvh(const bvh::Document& doc, UpAxis up = UpAxis::Y);

struct MotionWriteOptions {
  // Euler order for every joint that has rotation channels (default: each joint's own). Such a
  // joint is then written as its position channels (original order) + 3 rotation channels.
  std::optional<EulerOrder> rotation_order;
  int precision = 6;  // significant digits of every number written (1..17)
  // Multiplies every length written: OFFSETs, end sites and position channels (never rotations),
  // e.g. 0.01 for centimetre clips written in metres. Finite and > 0 (else gmi::Error).
  double scale = 1.0;
};
// Writes the motion with its skeleton's channel layout (or the forced rotation order). Euler angles
// are continuous over time: frame 0 uses quat_to_euler, later frames quat_to_euler_near the
// previous frame. Only listed channels are written: the translation of a joint without position
// channels is taken to be its OFFSET, and a joint with fewer than 3 rotation channels keeps only
// the rotation about its listed axes.
bvh::Document motion_to_bvh(const Motion& motion, const MotionWriteOptions& options = {});

// bvh::read + motion_from_bvh; errors name the file and line.
Motion load_bvh(const std::filesystem::path& path, UpAxis up = UpAxis::Y);
// Atomic write (temporary file, then rename).
void save_bvh(const Motion& motion, const std::filesystem::path& path,
              const MotionWriteOptions& options = {});

}  // namespace gmi
