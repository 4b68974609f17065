#pragma once
// Where a model file's last aligned frame keeps its numbers, for tests that damage one value and
// keep the checksum valid (fuzz/feed.hpp's framed_model recomputes it over the payload). Mirrors
// the layout Model::serialize writes (src/runtime/model.cpp): the per-frame models come last but
// for the manifest's path and the reproduction errors, so the last frame's fields are found from
// the payload's end. Offsets are into
// the payload (the model file without its 28-byte header).

#include <cstddef>
#include <cstring>
#include <string>
#include <vector>

#include "gmi/runtime/model.hpp"

namespace gmi::test {

inline constexpr std::size_t kModelHeaderBytes = 28;

// Within a variogram (its offset is that of its i32 type): the four doubles that follow.
inline constexpr std::size_t kVarioP = 4, kVarioTheta0 = 12, kVarioTheta1 = 20, kVarioTheta2 = 28;

struct GroupBytes {
  std::size_t variogram;  // the group's variogram (type)
  std::size_t sill;       // its fitted sill
  std::size_t trend;      // the trend's first entry (column-major, (D + 1) x channels)
  std::size_t alpha;      // the dual coefficients' first entry ((N + 1) x channels)
};

struct LastFrameBytes {
  std::vector<GroupBytes> groups;
  std::size_t reliability_variogram;
  std::size_t reliability_sill;
  std::size_t k_inverse;  // its first entry
};

// The bytes after the frames: the manifest's path (version 5: a u64 length and its bytes) and
// the reproduction errors (version 6: an N x 1 or 0 x 1 matrix, two i64 sizes and its doubles).
inline std::size_t model_tail_bytes(const Model& m) {
  return 8 + m.manifest_path().size() + 16 +
         8 * static_cast<std::size_t>(m.reproduction_errors().size());
}

inline LastFrameBytes last_frame_bytes(const Model& m, std::size_t payload_size) {
  const std::size_t N = static_cast<std::size_t>(m.samples());
  const std::size_t D = static_cast<std::size_t>(m.dimension());
  const FrameModel& f = m.frame(m.frames() - 1);
  LastFrameBytes b;
  const std::size_t frames_end = payload_size - model_tail_bytes(m);
  b.k_inverse = frames_end - (N + 1) * (N + 1) * 8;
  b.reliability_sill = b.k_inverse - 16 - 8;
  b.reliability_variogram = b.reliability_sill - 36;
  b.groups.resize(f.groups.size());
  std::size_t end = b.reliability_variogram;  // the groups end here
  for (std::size_t k = f.groups.size(); k-- > 0;) {
    const std::size_t ch = static_cast<std::size_t>(f.groups[k].channels);
    // kind, first channel, channels; variogram; sill; trend; alpha; trend_exact
    const std::size_t size = 12 + 36 + 8 + (16 + (D + 1) * ch * 8) + (16 + (N + 1) * ch * 8) + 4;
    const std::size_t start = end - size;
    GroupBytes& g = b.groups[k];
    g.variogram = start + 12;
    g.sill = g.variogram + 36;
    g.trend = g.sill + 8 + 16;
    g.alpha = g.trend + (D + 1) * ch * 8 + 16;
    end = start;
  }
  return b;
}

// The payload with the double at `at` replaced by v.
inline std::string with_double(std::string payload, std::size_t at, double v) {
  std::memcpy(payload.data() + at, &v, 8);
  return payload;
}

inline double double_at(const std::string& payload, std::size_t at) {
  double v;
  std::memcpy(&v, payload.data() + at, 8);
  return v;
}

}  // namespace gmi::test
