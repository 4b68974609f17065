#pragma once
// The manifest: a TOML file naming the clips of one motion family and how their control vectors are
// obtained. docs/manifest-reference.toml shows every key with its default. Paths in the manifest
// are relative to it; every error names the manifest's file:line or the clip.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "gmi/geostat/model.hpp"
#include "gmi/gltf/gltf.hpp"
#include "gmi/runtime/extractor_settings.hpp"
#include "gmi/runtime/mode.hpp"
#include "gmi/motion/skeleton.hpp"

namespace gmi {

struct AlignmentSettings {
  int window = 5;         // pose-distance window, frames (odd, >= 1)
  int max_run = 3;        // DTW: at most this many consecutive steps in one direction (>= 1)
  bool gait = false;      // segment clips and use foot contacts as DTW keyframes
  std::string foot_left;  // foot joints for contacts; "" = guessed from joint names
  std::string foot_right;
  std::string segment_foot = "left";  // "left" or "right"
  int strides = 2;                    // gait window length, strides (>= 1)
  // Contact: within this height of the joint's lowest (file units) and slower than this
  // horizontally (file units per second); unset: 8 and 30 times the body scale (8 cm and 30 cm/s
  // on the Bandai skeleton, align::ContactSettings).
  std::optional<double> contact_height;
  std::optional<double> contact_speed;
};

// The gait_strides argument of extract_control (ExtractorSettings::gait_strides) for a family with
// these alignment settings: strides when the clips are gait windows, else 0.
inline int gait_strides_of(const AlignmentSettings& alignment) {
  return alignment.gait ? alignment.strides : 0;
}

struct VariogramOptions {
  int bins = 10;  // N_I, >= 2
  // The variogram exponent: fixed, or auto (leave-one-out among p_candidates). Manifest key `p`:
  // "auto" (default), "sph", or a stable exponent in (0, 2] (geostat::ShapeChoice::parse).
  geostat::ShapeChoice p;
  std::vector<geostat::VariogramShape> p_candidates = geostat::default_shape_candidates();
  int representative_frame = -1;  // frame used to choose p; -1 = largest residual variance
  // How an auto p is chosen: "" (the default: "constraint"), "constraint", "positions",
  // "pose-channels" (wave 1) or "scalar" (BuildSettings' PCriterion).
  std::string p_criterion;
  bool p_from_scalar = false;  // p_criterion = "scalar": the paper's scalar, kernel and criterion
  // The per-pose kernel: pairwise residual joint positions (default) or the paper's scalar.
  bool scalar_kernel = false;
  int pool = 4;         // frames on each side pooled into the pairwise variogram (0 to 100)
  bool nugget = false;  // fit a nugget to the pairwise variogram (default false)
  // per-pose, pairwise kernel: choose per-axis distance scales with p by leave-one-out of the
  // constraint (BuildSettings::anisotropy; default false: N x 30 builds instead of N x 5).
  bool anisotropy = false;
  // per-pose, pairwise kernel: the trend of the pose channels, "" or "two-step" (default),
  // "constant" (ordinary kriging of the channels), or "auto" (two-step or constant,
  // chosen with p by the constraint's leave-one-out; BuildSettings::choose_pose_trend).
  std::string pose_trend;
};

struct ManifestClip {
  std::string name;                            // default: the file's stem
  std::filesystem::path file;                  // absolute (resolved against the manifest's folder)
  std::optional<std::vector<double>> control;  // in the axes' units; nullopt = measure
  std::optional<std::pair<int, int>> frames;   // [first, last) or nullopt
  // Keyframes: frames of the file (inside `frames` when given), strictly increasing, that DTW
  // maps onto the reference clip's keyframes of the same rank (docs/method.md 4, "Keyframes").
  // Either every clip has the same number of them or none has; not with alignment.gait (whose
  // foot contacts are its keyframes). Empty: none.
  std::vector<int> keyframes;
  // Declared axes (Manifest::declared): the clip's own values, `declared = { energy = 0.5 }`
  // (axis name, value), as written; and `declared_values`, one per Manifest::declared axis in its
  // order, from the clip's own values or its [[group]]s (resolved by the reader; empty when the
  // clip gives `control`).
  std::vector<std::pair<std::string, double>> declared;
  std::vector<double> declared_values;
  // A .glb / .gltf clip's animation, by name or index ("" = the file's only one; docs/gltf.md).
  std::string animation;
  int line = 0;                                // manifest line of this [[clip]], for messages
};

// A [[group]]: values of declared axes for every clip whose name matches one of `clips` (names or
// glob patterns with *, ? and [...], matched as fnmatch does).
struct ManifestGroup {
  std::vector<std::string> clips;
  std::vector<std::pair<std::string, double>> declared;  // (axis name, value), as written
  int line = 0;                                          // manifest line of this [[group]]
};

struct Manifest {
  std::filesystem::path path;  // the manifest file ("" when parsed from a string)
  std::string text;            // the manifest's text, embedded in models for provenance
  // Keys that are read but have no effect with the other settings ("file:line: ..."), for the
  // commands to print as warnings.
  std::vector<std::string> warnings;
  std::string name;
  UpAxis up = UpAxis::Y;
  // `length_unit`: the unit of the clips' lengths ("m", "cm", "mm", "in", "ft"; "" = not said).
  // glTF clips (metres) are read in it, and glTF outputs of the model are written from it, so
  // that BVH and glTF samples give the same controls in the same units (docs/gltf.md).
  std::string length_unit;
  Mode mode = Mode::PerPose;
  bool root_per_element = false;  // per-pose: krige root variables per-element (the paper's)
  std::string reference;          // "" = nearest the centroid
  std::vector<std::string> axes;
  std::vector<std::string> units;  // same size as axes ("" when not given)
  std::vector<double> scales;      // empty = sample standard deviations
  // Axes declared per clip or per group of clips, not measured (a style such as energy): the
  // last declared.size() axes, in the order of `axes`. The extractor measures the axes before
  // them (its dimension() of them; none for the explicit extractor).
  std::vector<std::string> declared;
  std::vector<ManifestGroup> groups;
  ExtractorSettings extractor;
  AlignmentSettings alignment;
  VariogramOptions variogram;
  std::vector<ManifestClip> clips;

  int dimension() const { return static_cast<int>(axes.size()); }
  // The axes the extractor measures: the first dimension() - declared.size().
  int measured() const { return dimension() - static_cast<int>(declared.size()); }
  // Checks the settings; throws gmi::Error naming the bad field.
  void validate() const;
};

// Parses manifest text; `source` is its path (for messages and for resolving clip paths).
Manifest parse_manifest(const std::string& text, const std::filesystem::path& source);
// The character of the manifest's samples: of its first .glb / .gltf clip with a skinned mesh
// (read in the manifest's units and up axis), for glTF outputs of the model to carry
// (docs/gltf.md); null when no clip has one. Clips that cannot be read are skipped.
std::shared_ptr<const gltf::Character> samples_character(const Manifest& manifest);

// Units of `length_unit` in one metre (100 for "cm"); 1 for "" (not said: glTF clips stay metres).
double units_per_metre(const std::string& length_unit);
Manifest load_manifest(const std::filesystem::path& path);

}  // namespace gmi
