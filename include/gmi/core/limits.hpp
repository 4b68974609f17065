#pragma once
// The largest inputs gmi accepts. Every count a user can write (in a file, a manifest or on the
// command line) is checked against one of these before anything is allocated for it, and refused
// with a message naming the field. docs/limits.md lists them for users.

#include <cstddef>
#include <cstdint>

namespace gmi::limits {

// Frames of one clip or motion (BVH 'Frames:', manifest frame numbers, resampled and synthesized
// motions).
inline constexpr long kMaxFrames = 100'000'000;
// Seconds per frame of a clip or motion: 100,000 fps down to one frame a minute.
inline constexpr double kMinFrameTime = 1e-5;
inline constexpr double kMaxFrameTime = 60.0;
// Joint poses (frames x joints) of one motion in memory: 2^24, about 0.9 GB of local transforms
// (56 bytes each). A 31-joint skeleton may have about 540,000 frames (5 hours at 30 fps).
inline constexpr std::size_t kMaxJointFrames = std::size_t{1} << 24;
// Clips (samples) of one manifest: the model stores an (N+1) x (N+1) kriging inverse per frame.
inline constexpr long kMaxSamples = 1000;
// Variogram distance bins.
inline constexpr long kMaxBins = 1000;
// Cells of one reliability grid (gmi map, the server's map): 2000 x 2000, 32 MB of doubles.
inline constexpr long kMaxGridCells = 4'000'000;
// DTW max_run (L): the path's state (2L+1 values) is stored in one signed byte per cell.
inline constexpr long kMaxRun = 63;
// DTW predecessor table, bytes (ref frames x sample frames x (2L+1)).
inline constexpr std::uint64_t kMaxDtwBytes = std::uint64_t{1} << 31;

}  // namespace gmi::limits
