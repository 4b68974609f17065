#pragma once
// The model's character as a GLB (docs/gltf.md, "The model's character"): what gmi serve hands the
// page at /api/character.glb and `gmi character` writes.

#include <string>

#include "gmi/runtime/model.hpp"

namespace gmi {

struct ModelCharacter {
  std::string glb;            // the file's bytes: GLB, or glTF JSON (binary = false)
  bool samples_mesh = false;  // the samples' skinned mesh (else the generated body)
  double metres_per_unit = 1; // the scale written: 1 / units_per_metre(the manifest's length_unit)
};

// The samples' skinned mesh when the model's samples came from a skinned glTF (re-read through
// the model's embedded manifest, samples_character), else the generated body skinned to the
// model's skeleton; in the rest pose, without an animation, in metres (the manifest's
// length_unit; its lengths as metres when it says none), Y up. Throws gmi::Error when the
// skeleton has no bone to put a body on.
// `scale` > 0: the generated body's metres per model unit instead of the manifest's (the samples'
// mesh is always in its own file's metres).
ModelCharacter model_character(const Model& model, bool binary = true, double scale = 0);

}  // namespace gmi
