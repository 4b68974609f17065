#pragma once
// The character a skinned glTF carries (gmi::gltf::Character), kept by the reader for the writer.

#include <vector>

#include "gmi/gltf/gltf.hpp"
#include "tinygltf_config.hpp"

namespace gmi::gltf {

struct Character {
  tinygltf::Model model;        // the source file without its animations
  std::vector<int> joint_node;  // skeleton joint j -> its node in `model`
  // The static transform above the skeleton's root (the root node's ancestors), which the reader
  // folded into the root's local transform: root_local_in_file = inverse(above) * root_local.
  Eigen::Matrix4d above = Eigen::Matrix4d::Identity();
  double scale = 1.0;           // ReadOptions::scale the character was read with
  UpAxis up = UpAxis::Y;        // ReadOptions::up
  std::vector<std::string> names;  // joint names, in skeleton order
};

}  // namespace gmi::gltf
