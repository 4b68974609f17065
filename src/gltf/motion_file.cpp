#include "gmi/gltf/motion_file.hpp"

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
  gltf::save(motion, path, g);
}

}  // namespace gmi
