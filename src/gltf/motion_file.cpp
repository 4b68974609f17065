#include "gmi/gltf/motion_file.hpp"

#include "gmi/align/root.hpp"

namespace gmi {

void save_motion(const Motion& motion, const std::filesystem::path& path,
                 const MotionWriteOptions& options,
                 std::shared_ptr<const gltf::Character> character) {
  if (!gltf::is_gltf_path(path)) {
    save_bvh(motion, path, options);
    return;
  }
  gltf::WriteOptions g;
  g.scale = options.scale;
  g.character = std::move(character);
  // The generated body covers the body (no box from a static root down to it, as gmi character).
  g.body_root = align::body_root(motion);
  gltf::save(motion, path, g);
}

}  // namespace gmi
