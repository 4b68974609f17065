#pragma once
// Footstep chains (the paper's Fig. 1; docs/chain.md): a walk of many steps from a gait model whose
// samples are windows of K >= 2 strides (the 26-walk model: K = 2, control = the window's floor
// displacement (forward, left) in its facing frame, docs/facing-frame.md).
//
// Successive windows overlap by one stride, as the paper blends "the second half period of the
// synthesized motion with the first half period of the following motion": segment k + 1 is placed
// at segment k's control frame at the start of its LAST stride (the body root's floor position at
// aligned stride boundary (K - 1) / K of the segment, and the direction of its floor travel over
// that stride), so its first stride and segment k's last stride are in the same gait phase and
// start at the same place, facing the same way. Over that overlap the two are blended with
// ease-in/out (smoothstep) weights going from segment k to segment k + 1: the body root by its
// global transform (floor position lerped, rotation slerped), every other joint by its local
// rotation (slerp) and translation (lerp). The gait phase advances at the blended rate (1 - w) /
// P_k + w / P_(k+1) per output frame (P: a segment's stride, frames), so timing is continuous
// where a blend starts and ends. A chain of n segments walks (K - 1) n + 1 strides. With foot
// locking on (the default) the chained walk's feet are then locked during their contacts
// (align::lock_feet), which removes the sliding the blend of two planted feet would leave.
//
// Paths (load_path): a list of per-segment two-stride displacements (forward, left) in each
// segment's own facing frame, or a polyline on the floor, cut into segments whose targets lie on
// it. Both are followed in closed loop: after each segment the chain measures where it actually
// is (the next segment's control frame) and asks the next segment for the displacement, in that
// frame, to its target point on the requested path: for a displacement list the planned end of
// its window (the list's cumulative plan, docs/chain.md), for a polyline the point K strides
// further along it (the last one its end). A displacement list can be walked open loop instead
// (ChainSettings::closed_loop = false: every segment asks for its row as written).

#include <Eigen/Core>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "gmi/align/root.hpp"
#include "gmi/runtime/model.hpp"
#include "gmi/motion/motion.hpp"

namespace gmi::chain {

struct Path {
  enum class Kind { Displacements, Polyline };
  Kind kind = Kind::Displacements;
  // Displacements: (forward, left) per segment, the model's control units (cm). Polyline: floor
  // points, (x, z) for a Y-up skeleton, (x, y) for Z-up, file units.
  std::vector<Eigen::Vector2d> rows;
  // Declared axes (a style such as energy) given along the way: the header's columns after the
  // first two name them (the model's declared axes, in order: `forward,left,energy`,
  // `x,z,energy`), and every row gives their values, `values[k]` for `rows[k]`. A displacement
  // row's segment is synthesized at its values; a polyline's segment at the values interpolated
  // (by arc length) at its target point. Empty for a two-column path.
  std::vector<std::string> declared;
  std::vector<Eigen::VectorXd> values;
  std::string source;  // the file it was read from, for messages ("" when built in code)
};

// The largest magnitude of a path's number (a displacement or a floor coordinate) and of a start
// position: 1e9 (10,000 km in centimetres). Beyond, a walk cannot be synthesized (its frames are
// bounded by the Limits long before) and its numbers do not print as numbers.
inline constexpr double kMaxPathCoordinate = 1e9;

// CSV text: '#' comments and blank lines skipped; the first other line is the header,
// `forward,left` for displacements or `x,z` / `x,y` for a polyline, optionally followed by the
// names of declared axes (Path::declared); then one row per line of as many finite numbers, the
// first two within +-kMaxPathCoordinate. Throws gmi::Error naming `source`:line for
// anything else, and for an empty list.
Path parse_path(const std::string& text, const std::string& source);
Path load_path(const std::filesystem::path& file);

struct ChainSettings {
  // Start of a displacement path: the first segment's control frame (floor position, heading in
  // radians). A polyline starts at its first point facing its first stride.
  align::FloorPlacement start;
  // Polyline: number of segments; 0 = chosen so that the strides are closest to the samples' mean
  // stride (mean |control| / K).
  int segments = 0;
  // Allowed excess of a segment's control outside the samples' bounds (a fraction of an axis's
  // range, Model::check_control) before it is reported as extrapolated.
  double margin = 0.05;
  bool strict = false;    // an extrapolated segment is a gmi::Error instead of a warning
  bool foot_lock = true;  // lock the chained walk's feet (and each segment's, as synthesize does)
  // Displacement list: each segment asks for the displacement from where the chain is to its
  // planned window end (true, default), or for its row as written (false: open loop, the errors
  // of the segments add up). A polyline is always followed in closed loop.
  bool closed_loop = true;
};

struct SegmentReport {
  Eigen::VectorXd control;  // (forward, left[, declared values]) requested of the model
  // What the path asked of the segment: its row for a displacement list; for a polyline the
  // same as control. The closed-loop request differs from the row by the correction, kept
  // inside the samples' bounds on every axis (or no further out than the row itself).
  Eigen::VectorXd path_control;
  bool clamped = false;         // the correction was cut back to the bounds
  // The displacement the synthesized segment achieves: the model's own extractor on it (the root
  // displacement in the segment's facing frame), control units.
  Eigen::VectorXd achieved;
  Eigen::Vector2d target{0, 0};  // the floor point the segment aims at (its window's requested end)
  Eigen::Vector2d end{0, 0};     // the body root's floor position at the segment's last frame
  double rho = 0;               // its reliability
  double excess = 0;            // Model::check_control: 0 inside the bounds
  bool extrapolated = false;    // excess > margin
  align::FloorPlacement start;  // its control frame in the world
  int frames = 0;               // frames of the segment synthesized alone
};

struct ChainResult {
  Motion motion;  // the chained walk
  std::vector<SegmentReport> segments;
  std::vector<Motion> segment_motions;     // each segment as synthesized, placed
  std::vector<std::pair<int, int>> joins;  // output frames [first, last) of every blend
  std::vector<Eigen::Vector2d> requested;  // the requested path, floor polyline
  std::vector<std::string> warnings;       // one per extrapolated segment
};

// The chained walk along `path`. Throws gmi::Error when the model is not a gait model of K >= 2
// strides with two control axes, when the walk would need more frames than the Limits allow
// (checked before anything is synthesized: about ((K - 1) n + 1) (T - 1) / K frames for n
// segments of the model's T aligned frames, with the n segments kept beside it), when a row or
// the start lies beyond kMaxPathCoordinate, when a polyline cannot be cut into two-stride targets
// (fewer than two distinct points, or a path so short, or so many segments, that a target would be
// nearer than half the shortest sample displacement), and with settings.strict for an extrapolated
// segment.
ChainResult chain_walk(std::shared_ptr<const Model> model, const Path& path,
                       const ChainSettings& settings = {});

struct ChainReport {
  double path_length = 0;         // the requested path's length, file units
  double end_error = 0;           // |final body-root floor position - requested end|
  double mean_path_distance = 0;  // body-root floor positions to the requested polyline
  double max_path_distance = 0;
  int join_contacts = 0;        // foot contact runs overlapping a join
  double join_sliding = 0;      // their travel per contact, file units (metrics/foot_sliding.hpp)
  double sliding = 0;           // every contact of the chain, per contact
  double segment_sliding = 0;   // the segments synthesized alone, per contact
  // The same of the planted point (the toe while it is in contact, else the ankle).
  int join_planted_contacts = 0;
  double join_planted_sliding = 0;
  double planted_sliding = 0;
  double segment_planted_sliding = 0;
  double join_jitter = 0;       // jitter() (metrics) over the join frames
  double segment_jitter = 0;    // mean jitter of the segments alone
  double reference_jitter = 0;  // jitter of the model's reference (a captured window)
};

// The chain's track as CSV: `kind,frame,x,y,z` rows, kind = root (the body root), left / right
// (the guessed feet, when they can be named) per frame, then `path` rows (frame = point index) of
// the requested path's floor points (up coordinate 0). Global positions, file units.
std::string track_csv(const ChainResult& chain, const Model& model);

// Where the feet stand: one floor point (the mean floor position of the foot joint over the run)
// per contact run (align::detect_contacts, default thresholds) of each guessed foot, in time order.
struct Footprints {
  std::vector<Eigen::Vector2d> left, right;
};
Footprints footprints(const ChainResult& chain, const Model& model);

// A top view of the chain as PNG or SVG (by the extension; gmi::plot): the requested path, the
// body root's floor track and the footprints of both feet, equal aspect, floor coordinates in
// file units, seen from above ((z, x) for a Y-up skeleton, (x, y) for Z-up). Throws gmi::Error
// naming the path when it cannot be written.
void save_plot(const ChainResult& chain, const Model& model, const std::filesystem::path& file,
               const std::string& title);

// Measures a chain: feet by their guessed names (align::guess_feet; no sliding when none).
ChainReport report(const ChainResult& chain, const Model& model);

}  // namespace gmi::chain
