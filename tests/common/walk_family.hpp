#pragma once
// A gait family of real walks for tests: the named clips of Bandai's dataset (../shared), two
// strides from a left-foot contact, control = the root's floor displacement in the facing frame
// (forward, left, cm). Written as scratch(folder)/<name>.toml and loaded back, the round trip a
// user's manifest takes.

#include <string>
#include <vector>

#include "gmi/core/io.hpp"
#include "gmi/interp/manifest.hpp"
#include "gmi/interp/manifest_writer.hpp"
#include "test_paths.hpp"

namespace gmi::test {

inline Manifest bandai_walk_manifest(const std::string& folder, const std::string& name,
                                     const std::vector<std::string>& clips) {
  Manifest m;
  m.name = name;
  m.axes = {"forward", "left"};
  m.units = {"cm", "cm"};
  m.extractor.kind = ExtractorKind::RootDisplacement;
  m.alignment.gait = true;
  const auto data = mocap("bandai-namco-research-motiondataset");
  for (const std::string& c : clips) {
    ManifestClip clip;
    clip.name = c;
    clip.file = std::filesystem::absolute(data / (c + ".bvh"));
    m.clips.push_back(clip);
  }
  const auto path = scratch(folder) / (name + ".toml");
  write_file_atomic(path, manifest_text(m, std::to_string(clips.size()) + " walks"));
  return load_manifest(path);
}

}  // namespace gmi::test
