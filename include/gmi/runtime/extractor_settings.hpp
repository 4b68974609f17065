#pragma once
// How a motion's achieved control vector is measured (docs/method.md 1): the settings a Model keeps
// so that synthesized motions are measured the same way as the samples. The measuring itself is in
// extract.hpp; the manifest keys are in docs/manifest-reference.toml.

#include <optional>
#include <string>
#include <string_view>

namespace gmi {

enum class ExtractorKind {
  Explicit,
  EndEffector,
  RootDisplacement,
  HeadingChange,
  MeanSpeed,
  Footprints
};
// "explicit", "end-effector", "root-displacement", "heading-change", "mean-speed", "footprints".
std::string_view to_string(ExtractorKind kind);
// The inverse of to_string; nullopt for any other text.
std::optional<ExtractorKind> parse_extractor(std::string_view text);

struct ExtractorSettings {
  ExtractorKind kind = ExtractorKind::Explicit;
  std::string joint;  // end-effector joint (EndEffector only)
  int frame = -1;     // frame of the end-effector measurement; -1 = last frame
  // The clips are gait windows of this many strides (0: not gait). The control frame's heading is
  // then the facing heading over the first stride (align/facing.hpp), else the frame-0 heading.
  // Set from the manifest's [alignment] (gait, strides) when the samples are prepared.
  int gait_strides = 0;
  // Number of control values this extractor yields (2, 2, 1, 1, 4; 0 for Explicit).
  int dimension() const;
};

}  // namespace gmi
