#pragma once
// The one way gmi includes tinygltf: images are neither decoded nor encoded (their bytes are
// carried: docs/gltf.md), files are reached only through the reader's own callbacks.
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#define TINYGLTF_USE_CPP14
#include <tiny_gltf.h>
