#pragma once
// The interpolation mode of a model (docs/method.md 6): which kernel blends which channels.
//   PerPose: one kernel (the pose-distance variogram) for every rotation channel (and, by default,
//     the root variables).
//   PerElement: each channel its own variogram and kernel (the paper's per-element kriging).
//   Rbf: the radial-basis-function baseline of Rose et al. 1998 (cubic B-spline, linear trend).
//   Trend: the linear trend alone (a baseline).
//   BlendSpace: what engine blend spaces do (a baseline): barycentric weights of the Delaunay
//     simplex of the query in the scaled control space, the nearest sample outside the hull
//     (runtime/blend_space.hpp).
//   PerPose: the pose kernel blends the time increment dA too by default (BuildSettings).

#include <optional>
#include <string_view>

namespace gmi {

enum class Mode { PerPose, PerElement, Rbf, Trend, BlendSpace };
// "per-pose", "per-element", "rbf", "trend", "blend-space".
std::string_view to_string(Mode mode);
// The inverse of to_string; nullopt for any other text.
std::optional<Mode> parse_mode(std::string_view text);

}  // namespace gmi
