#pragma once
// Model: the immutable result of ModelBuilder — everything a Synthesizer needs to produce a motion
// for any control vector, and everything the tools (weights, reliability, variograms per frame)
// ask about. Shareable across threads (read-only); saved to and loaded from a versioned binary
// file.
//
// Pose vector layout (docs/method.md 2), per aligned frame t = 0..frames()-1, channels() entries:
//   [0, 4)              root state of the body root: floor0, floor1, height, heading (radians)
//   [4, 4 + 3R)         rotation vectors (radians) of the R rotation joints, relative to the
//                       reference's rotation of that joint at frame t: R = R_ref(t) * exp(v).
//                       For the body root the rotation is its tilt (heading removed).
//   [4 + 3R]            time increment dA(t) = A(t) - A(t-1) in sample frames (0 at t = 0).

#include <Eigen/Core>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "gmi/geostat/model.hpp"
#include "gmi/interp/manifest.hpp"
#include "gmi/motion/motion.hpp"

namespace gmi {

// One kernel applied to a contiguous range of channels at one frame:
//   s(c) = trend^T [1; u] + alpha^T [k(u); 1],  u = normalized control vector,
// with k(u)_i = gamma(|u - u_i|) for kriging (dual form, docs/method.md 5) and the RBF basis for
// rbf.
struct KernelGroup {
  enum class Kind : int { Kriging = 0, Rbf = 1 };
  Kind kind = Kind::Kriging;
  int first_channel = 0;
  int channels = 0;
  // Kriging only: the kernel's variogram, scaled to unit sill (theta0 + theta1 = 1; the fitted
  // model's sill is `sill`). The weights are those of the fitted model.
  geostat::VariogramModel variogram;
  double sill = 1;
  Eigen::MatrixXd trend;     // (D + 1) x channels
  Eigen::MatrixXd alpha;     // (N + 1) x channels; all zero when the trend is exact
  bool trend_exact = false;  // residuals ~0: the kriging term is skipped
};

struct FrameModel {
  std::vector<KernelGroup> groups;  // together they cover every channel once
  // The frame's reliability kernel: the pose-distance variogram (the per-pose blending kernel) and
  // the inverse of its bordered kriging matrix, (N + 1) x (N + 1). Gives weights b(c) and the
  // kriging variance in every mode.
  // Scaled to unit sill like KernelGroup::variogram (so the variance is nu_t); fitted sill below.
  geostat::VariogramModel reliability_variogram;
  double reliability_sill = 1;
  Eigen::MatrixXd k_inverse;
};

class Model {
 public:
  // --- provenance and settings
  std::string name;
  std::string manifest_text;  // the manifest, embedded for provenance
  Mode mode = Mode::PerPose;
  ExtractorSettings extractor;
  AlignmentSettings alignment;
  double p = 1.5;  // variogram exponent chosen once (0 = spherical)

  // --- control space (N samples, D axes)
  std::vector<std::string> axes, units;
  std::vector<std::string> sample_names;  // N
  Eigen::MatrixXd controls;               // N x D, in the axes' units
  Eigen::VectorXd scales;                 // D: u = c / scales
  Eigen::VectorXd lower, upper;           // D: bounds of the samples' controls (axes' units)
  Eigen::VectorXd rbf_radius;             // N: RBF support radius per sample (normalized units)
  int reference = 0;                      // index of the reference sample

  // --- skeleton and reference motion
  std::shared_ptr<const Skeleton> skeleton;
  int body_root = 0;                 // joint index of the body root
  std::vector<int> rotation_joints;  // R joints whose rotations are channels (body root first)
  double frame_time = 1.0 / 30.0;    // seconds per frame
  // The reference clip, canonical and cut to its window: supplies R_ref(t) and every joint's
  // translation; frames() frames.
  Motion reference_motion;

  // --- per aligned frame
  std::vector<FrameModel> frame_models;

  int samples() const { return static_cast<int>(controls.rows()); }
  int dimension() const { return static_cast<int>(controls.cols()); }
  int frames() const { return static_cast<int>(frame_models.size()); }
  int channels() const { return 5 + 3 * static_cast<int>(rotation_joints.size()); }
  int timing_channel() const { return channels() - 1; }

  // Throws gmi::Error when c has the wrong size or is not finite. Returns the largest excess
  // outside the bounds relative to the axis's range (0 inside).
  double check_control(const Eigen::Ref<const Eigen::VectorXd>& c) const;

  // Saves atomically. File: magic "GMIMODEL", format version, payload size, FNV-1a 64 checksum of
  // the payload, then the payload.
  void save(const std::filesystem::path& path) const;
  // Loads and checks magic, version, size and checksum; throws gmi::Error naming the file and what
  // is wrong for a wrong, truncated or damaged file.
  static std::shared_ptr<const Model> load(const std::filesystem::path& path);
  // In-memory forms of the same (for tests).
  std::string serialize() const;
  static std::shared_ptr<const Model> deserialize(const std::string& bytes,
                                                  const std::string& source);
};

inline constexpr std::uint32_t kModelFormatVersion = 2;

}  // namespace gmi
