#include "gmi/interp/character.hpp"

#include "gmi/core/error.hpp"
#include "gmi/gltf/gltf.hpp"
#include "gmi/interp/manifest.hpp"

namespace gmi {

ModelCharacter model_character(const Model& model, bool binary, double scale) {
  ModelCharacter out;
  gltf::WriteOptions wo;
  wo.body_root = model.body_root();  // no box from a static root to the body
  try {
    const Manifest m = parse_manifest(model.manifest_text(), model.manifest_path());
    wo.scale = 1.0 / units_per_metre(m.length_unit);
    wo.character = samples_character(m);
  } catch (const Error&) {
    // A model whose embedded manifest no longer parses: the generated body, its lengths as metres.
  }
  // A character whose joints are not the model's (a clip changed since the build): the body.
  if (wo.character) {
    try {
      out.glb = gltf::write_character(*model.skeleton(), binary, wo);
      out.samples_mesh = true;
    } catch (const Error&) {
      wo.character = nullptr;
    }
  }
  if (!out.samples_mesh) {
    if (scale > 0) wo.scale = scale;
    out.glb = gltf::write_character(*model.skeleton(), binary, wo);
  }
  out.metres_per_unit = wo.scale;
  return out;
}

}  // namespace gmi
