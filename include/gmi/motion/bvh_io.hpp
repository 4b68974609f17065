#pragma once
// BVH document <-> Motion, and file helpers.

#include <filesystem>
#include <optional>

#include "gmi/bvh/document.hpp"
#include "gmi/motion/motion.hpp"

namespace gmi {

Motion motion_from_bvh(const bvh::Document& doc, UpAxis up = UpAxis::Y);
// Writes the motion with its skeleton's channel layout. When `rotation_order` is set, every joint
// with rotation channels is written in that order instead. Euler angles are chosen continuous over
// time (quat_to_euler_near the previous frame).
struct MotionWriteOptions {
  std::optional<EulerOrder> rotation_order;
  int precision = 6;
};
bvh::Document motion_to_bvh(const Motion& motion, const MotionWriteOptions& options = {});

Motion load_bvh(const std::filesystem::path& path, UpAxis up = UpAxis::Y);
// Atomic write (temporary file, then rename).
void save_bvh(const Motion& motion, const std::filesystem::path& path,
              const MotionWriteOptions& options = {});

}  // namespace gmi
