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

// `flat` (forward, left) with a third axis, energy, declared per style group of clips: exhausted
// 0, normal 0.5, active 1 (the clips' names say the style). Written as scratch(folder)/styles.toml
// and loaded back.
inline Manifest with_energy_by_style(const Manifest& flat, const std::string& folder) {
  Manifest m = flat;
  m.name = "styles";
  m.axes.push_back("energy");
  m.units.push_back("");
  m.declared = {"energy"};
  const char* styles[] = {"exhausted", "normal", "active"};
  for (int k = 0; k < 3; ++k) {
    ManifestGroup g;
    g.clips = {std::string("*_") + styles[k] + "_*"};
    g.declared = {{"energy", 0.5 * k}};
    m.groups.push_back(g);
  }
  m.path = scratch(folder) / "styles.toml";
  write_manifest(m);
  return load_manifest(m.path);
}

}  // namespace gmi::test
