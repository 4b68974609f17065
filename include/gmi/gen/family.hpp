#pragma once
// Families of reaching clips (module gmi::gen): the sample layout in the control space, the noise
// seed of each clip, and writing a family to a folder (one BVH per clip and its manifest, written
// through interp's manifest writer). reach.hpp describes the motion of one clip.

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "gmi/gen/reach.hpp"
#include "gmi/interp/manifest.hpp"

namespace gmi::gen {

// Control vectors of the sample layout: samples x 2, row i = (turn deg, height cm). The row count
// equals settings.samples except for the grid layout (nearest rectangular grid). Deterministic for
// settings.seed.
Eigen::MatrixX2d reach_layout(const ReachSettings& settings);

// Noise seed of clip `index` of a family with this seed (a hash of both).
std::uint64_t reach_clip_seed(std::uint64_t family_seed, int index);

struct ReachClip {
  std::string name;                 // "reach_00"
  std::filesystem::path file;       // absolute or as given: dir / "reach_00.bvh"
  double turn_deg = 0, height = 0;  // requested control (the target)
  int frames = 0;
  std::optional<std::uint64_t> noise_seed;
};
struct ReachFamily {
  std::filesystem::path manifest;  // dir / "<name>.toml"
  std::vector<ReachClip> clips;
};

// The clips of the family without writing anything: names, files (relative to `dir`), controls
// and seeds (frames = 0 until generated).
std::vector<ReachClip> reach_family_clips(const std::filesystem::path& dir,
                                          const ReachSettings& settings);
// The manifest of these clips as it is written (docs/manifest-reference.toml): per-pose mode, axes
// turn (deg) and height (cm), the end-effector extractor on the right hand at the last frame; path
// dir / "<name>.toml", clip files as given. Controls are rounded to 6 decimals (1e-6 deg, 1e-6 cm),
// the precision of the manifest's text, so that a model built from the family in memory and one
// built from its files see the same numbers.
Manifest reach_manifest(const std::filesystem::path& dir, const ReachSettings& settings,
                        const std::vector<ReachClip>& clips);
// The manifest's TOML text: a comment naming the settings, then reach_manifest() as written by
// write_manifest_text (gmi/interp/manifest_writer.hpp), clip paths relative to `dir`.
std::string reach_manifest_text(const std::filesystem::path& dir, const ReachSettings& settings,
                                const std::vector<ReachClip>& clips);
// Generates every clip, writes one BVH per clip and the manifest into `dir` (created when
// missing), each file atomically. Returns what it wrote.
ReachFamily write_reach_family(const std::filesystem::path& dir, const ReachSettings& settings);

}  // namespace gmi::gen
