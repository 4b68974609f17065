// tinygltf's implementation (Debian's libtinygltf-dev ships the header and a shared library built
// with image decoding through stb): compiled here with images off and Debian's nlohmann-json, so
// that gmi neither loads a second shared library (with the shared libstdc++) at start nor decodes
// textures it never looks at (a texture is carried as its bytes; docs/gltf.md). Outside the
// module's unity batches: TINYGLTF_IMPLEMENTATION must reach this file only.
#define TINYGLTF_IMPLEMENTATION
#include "tinygltf_config.hpp"
