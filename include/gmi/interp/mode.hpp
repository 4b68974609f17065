#pragma once
// The interpolation mode of a model (METHOD.md 6): which kernel blends which channels.
//   PerPose: one kernel (the pose-distance variogram) for every rotation channel (and, by default,
//     the root variables); the time increment dA its own kernel.
//   PerElement: each channel its own variogram and kernel (the paper's per-element kriging).
//   Rbf: the radial-basis-function baseline of Rose et al. 1998 (cubic B-spline, linear trend).

#include <optional>
#include <string_view>

namespace gmi {

enum class Mode { PerPose, PerElement, Rbf };
// "per-pose", "per-element", "rbf".
std::string_view to_string(Mode mode);
// The inverse of to_string; nullopt for any other text.
std::optional<Mode> parse_mode(std::string_view text);

}  // namespace gmi
