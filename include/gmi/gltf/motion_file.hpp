#pragma once
// One function per direction for every command that reads or writes a motion file, choosing the
// format by the extension: .glb / .gltf through gmi::gltf, anything else BVH.

#include <filesystem>
#include <memory>

#include "gmi/gltf/gltf.hpp"
#include "gmi/motion/bvh_io.hpp"

namespace gmi {

// Writes `motion` to `path` atomically: glTF for .glb / .gltf (options.scale is then the metres
// per unit of the motion; precision and rotation order do not apply), else BVH. `character`
// (glTF only): the character of the samples' glTF file, carried into the output.
void save_motion(const Motion& motion, const std::filesystem::path& path,
                 const MotionWriteOptions& options = {},
                 std::shared_ptr<const gltf::Character> character = nullptr);

}  // namespace gmi
