#pragma once
// glTF 2.0 in and out (docs/gltf.md): a Motion as a .glb or .gltf file (the skeleton as nodes, one
// animation, a generated body mesh skinned to it, or the source file's own character), and the
// skins and animations of a .glb or .gltf file as Motions. On Debian's tinygltf (its
// implementation compiled into this module with images off); offline: gmi::runtime does not link
// it (src/CMakeLists.txt checks).

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "gmi/motion/motion.hpp"

namespace gmi::gltf {

// True when the path ends in .glb or .gltf (ASCII case-insensitive).
bool is_gltf_path(const std::filesystem::path& path);
// True when the path ends in .gltf (ASCII case-insensitive): glTF written as JSON; any other
// name is written binary (GLB), as save() does.
bool is_gltf_json_path(const std::filesystem::path& path);

// The character of a skinned source file: its meshes, skins, materials, textures and the nodes
// that carry them, kept so that a motion written on the same skeleton plays on it. Opaque; made by
// read().
struct Character;

struct ReadOptions {
  // Which animation: empty = the file's only one (a file with several needs a choice), else its
  // name or its index ("0", "1", ...; a name that is all digits is matched as a name first).
  std::string animation;
  // Sampling rate in frames per second; 0 = the animation's own: the keyframe times' smallest
  // interval, so that uniform keys are hit exactly (docs/gltf.md).
  double fps = 0;
  // Multiplies every length read (glTF is metres: 100 reads centimetres). Finite and > 0.
  double scale = 1.0;
  // Up axis of the motion returned (glTF is Y up; Z turns it +90 degrees about X: y -> z).
  UpAxis up = UpAxis::Y;
};

struct Clip {
  Motion motion;
  std::string animation;  // the animation's name (or "animation N" when it has none)
  int animation_index = 0;
  // The animation's first key time, seconds: frame 0 of the motion (Blender's frame 1 at 24 fps
  // is 1/24 s). Written back, the motion's keys start at 0.
  double start_time = 0;
  std::shared_ptr<const Character> character;  // null when the file has no skinned mesh
};

// Reads one animation of a .glb or .gltf file. Throws gmi::Error with one line naming the file and
// the field ("walk.glb: accessors[3]: count 2000000000 is more than 16777216 ...") for anything it
// cannot read: see docs/limits.md for the caps.
Clip read(const std::filesystem::path& path, const ReadOptions& options = {});
// The same from bytes: `source` names them in errors, `base_dir` is where external buffers are
// looked up (empty: none may be). Used by read() and the fuzz harness.
Clip parse(std::string_view bytes, const std::string& source,
           const std::filesystem::path& base_dir, const ReadOptions& options = {});

// What `gmi info` prints of a glTF file.
struct AnimationInfo {
  std::string name;
  int channels = 0;
  double duration = 0;  // seconds, last key minus first key
  int keys = 0;         // the most keys of one channel
  bool uniform = true;  // every channel's keys equally spaced
  std::vector<std::string> interpolations;  // distinct, in order met
};
struct FileInfo {
  std::string generator;
  int nodes = 0, meshes = 0, skins = 0, materials = 0;
  std::vector<int> skin_joints;  // joints per skin
  std::vector<AnimationInfo> animations;
};
FileInfo info(const std::filesystem::path& path);

struct WriteOptions {
  // Metres per unit of the motion: every length written is multiplied by it (glTF is metres; the
  // Bandai clips are centimetres: 0.01). Finite and > 0.
  double scale = 1.0;
  // A character read with the samples (Clip::character): the output carries its meshes, skins and
  // materials instead of the generated body, when its skeleton has the motion's joints.
  std::shared_ptr<const Character> character;
  bool body_mesh = true;  // the generated body (boxes per bone) when there is no character
  // The generated body's boxes start at this joint: bones hanging from a joint above it (its
  // ancestors: a static root such as the Bandai clips' joint_Root) get none. 0 = every bone.
  int body_root = 0;
};

// The motion as glTF 2.0 bytes: binary (GLB) or JSON with the buffer embedded as a data URI.
std::string write(const Motion& motion, bool binary, const WriteOptions& options = {});
// By the extension: .glb binary, .gltf JSON. Atomic (temporary file, then rename).
void save(const Motion& motion, const std::filesystem::path& path,
          const WriteOptions& options = {});

// The character alone, in its rest pose and without an animation (docs/gltf.md, "The model's
// character"): options.character's file as it was read (its nodes' own transforms, the skinned
// mesh nodes moved to the scene's root as write() does) when its joints are the skeleton's, else
// the skeleton's nodes at their offsets with identity rotations and the generated body skinned to
// them, lengths times options.scale. Throws gmi::Error ("glTF output: ...") when the skeleton has
// no bone of positive length to put a body on.
std::string write_character(const Skeleton& skeleton, bool binary, const WriteOptions& options = {});

}  // namespace gmi::gltf
