#pragma once
// Model: the immutable runtime object (ozz-animation's runtime/offline split): everything a
// Synthesizer needs to produce a motion for any control vector, and everything the tools (weights,
// reliability, variograms per frame) ask about. Its data are private with const accessors; only
// the offline builder (build_model in builder.hpp, through its ModelBuilder) and the loader
// (Model::load / deserialize) create one, and both hand it out as shared_ptr<const Model>, so it is
// shareable across threads as it is. Saved to and loaded from a versioned binary file.
//
// Channels per aligned frame: PoseLayout (pose_layout.hpp).

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "gmi/geostat/factored_kriging.hpp"
#include "gmi/geostat/model.hpp"
#include "gmi/runtime/extractor_settings.hpp"
#include "gmi/runtime/length_bound.hpp"
#include "gmi/runtime/mode.hpp"
#include "gmi/runtime/pose_layout.hpp"
#include "gmi/motion/motion.hpp"

namespace gmi {

// One kernel applied to a contiguous range of channels at one frame:
//   s(c) = trend^T [1; u] + alpha^T [k(u); 1],  u = normalized control vector,
// with k(u)_i = gamma(|u - u_i|) for kriging (dual form, docs/method.md 5) and the RBF basis for
// rbf.
struct KernelGroup {
  // Blend (blend-space mode): trend all zero, alpha's first N rows the samples' values at this
  // frame and its last row zero; the kernel vector is the blend-space weights of the query.
  enum class Kind : int { Kriging = 0, Rbf = 1, Blend = 2 };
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
  Eigen::MatrixXd k_inverse;  // as stored in the model file
  // The same system as one factored object (geostat/factored_kriging.hpp), made from the above
  // when the model is built or loaded: the weights, variances and variances after a sample is
  // added that the synthesizer and the reliability tools ask for.
  geostat::FactoredKriging reliability_kriging;
};

class ModelBuilder;  // the builder's assembler (builder.cpp): the one writer besides the loader
class ErrorModel;    // expected_error.hpp
namespace detail {
struct LazyErrorModel;  // expected_error.cpp: a once flag and the ErrorModel it makes
std::shared_ptr<LazyErrorModel> new_lazy_error_model();
}  // namespace detail

class Model {
 public:
  // --- provenance and settings
  const std::string& name() const { return name_; }
  const std::string& manifest_text() const { return manifest_text_; }  // embedded for provenance
  // The manifest's absolute path when the model was built (empty: built from text, or a version
  // 4 file). The embedded manifest's relative clip paths resolve against its folder.
  const std::string& manifest_path() const { return manifest_path_; }
  // The pose error (gmi::pose_error, file units) of the model's own motion at each sample's
  // control against that sample's capture, N entries: what the time warp, resampling, foot lock
  // and facing frames add to the exactly reproduced aligned poses, measured by the builder, which
  // has the captures (version 6). Empty for an older file or a mode without kriging. The expected
  // pose error adds it (expected_error.hpp).
  const Eigen::VectorXd& reproduction_errors() const { return reproduction_errors_; }
  Mode mode() const { return mode_; }
  // How synthesized motions are measured, as the samples were.
  const ExtractorSettings& extractor() const { return extractor_; }
  // The variogram exponent chosen once for every kernel of the model.
  const geostat::VariogramShape& shape() const { return shape_; }

  // --- control space (N samples, D axes)
  const std::vector<std::string>& axes() const { return axes_; }    // D
  const std::vector<std::string>& units() const { return units_; }  // D ("" when not given)
  const std::vector<std::string>& sample_names() const { return sample_names_; }  // N
  const Eigen::MatrixXd& controls() const { return controls_; }  // N x D, in the axes' units
  const Eigen::VectorXd& scales() const { return scales_; }      // D: u = c / scales
  // N x D: the samples' normalized control vectors u_i = c_i / scales, computed once.
  const Eigen::MatrixXd& points() const { return points_; }
  const Eigen::VectorXd& lower() const { return lower_; }  // D: bounds of the samples' controls
  const Eigen::VectorXd& upper() const { return upper_; }  //    (axes' units)
  // N: RBF support radius per sample (normalized units).
  const Eigen::VectorXd& rbf_radius() const { return rbf_radius_; }
  int reference() const { return reference_; }  // index of the reference sample
  // blend-space mode: Delaunay simplices of the normalized controls, D + 1 sample indices each,
  // flattened (runtime/blend_space.hpp); empty in the other modes.
  const std::vector<int>& blend_simplices() const { return blend_simplices_; }

  // --- skeleton and reference motion
  const std::shared_ptr<const Skeleton>& skeleton() const { return skeleton_; }
  int body_root() const { return body_root_; }  // joint index of the body root
  // R joints whose rotations are channels (body root first).
  const std::vector<int>& rotation_joints() const { return rotation_joints_; }
  double frame_time() const { return frame_time_; }  // seconds per frame
  // The reference clip, canonical and cut to its window: supplies R_ref(t) and every joint's
  // translation; frames() frames.
  const Motion& reference_motion() const { return reference_motion_; }

  // --- per aligned frame t, 0 <= t < frames()
  const FrameModel& frame(int t) const { return frame_models_[static_cast<std::size_t>(t)]; }

  int samples() const { return static_cast<int>(controls_.rows()); }
  int dimension() const { return static_cast<int>(controls_.cols()); }
  int frames() const { return static_cast<int>(frame_models_.size()); }
  PoseLayout layout() const { return PoseLayout(static_cast<int>(rotation_joints_.size())); }
  int channels() const { return layout().channels(); }

  // The bound on a synthesized motion's length (length_bound.hpp), from the samples' own predicted
  // lengths, derived once when the model is built or loaded.
  const LengthBound& length_bound() const { return length_bound_; }
  // Empty, or the one-line message of why the model's own samples cannot be synthesized (a timing
  // prediction that overflows: the model loads, and synthesis refuses it with ModelFault).
  const std::string& length_fault() const { return length_fault_; }

  // The expected error's calibration (expected_error.hpp: ErrorModel with the default coverage,
  // method and exponent), made on the first call (N syntheses and N x T decoded poses; safe from
  // any number of threads at once: one of them makes it, the others wait) and kept with the model.
  // What SynthesisSettings::expected_error, gmi synth, the C ABI, Python and the page read.
  const ErrorModel& error_model() const;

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

 private:
  friend class ModelBuilder;
  Model() = default;
  // Derives what is computed once from the stored fields (points_, each frame's
  // reliability_kriging); called by both writers.
  void finish();
  // The samples' own timelines, predicted as synthesis predicts them: length_bound_ or
  // length_fault_ (synthesizer.cpp).
  void derive_length_bound();

  std::string name_;
  std::string manifest_text_;
  std::string manifest_path_;
  Eigen::VectorXd reproduction_errors_;
  Mode mode_ = Mode::PerPose;
  ExtractorSettings extractor_;
  geostat::VariogramShape shape_;
  std::vector<std::string> axes_, units_;
  std::vector<std::string> sample_names_;
  Eigen::MatrixXd controls_;
  Eigen::VectorXd scales_;
  Eigen::MatrixXd points_;
  Eigen::VectorXd lower_, upper_;
  Eigen::VectorXd rbf_radius_;
  std::vector<int> blend_simplices_;
  int reference_ = 0;
  std::shared_ptr<const Skeleton> skeleton_;
  int body_root_ = 0;
  std::vector<int> rotation_joints_;
  double frame_time_ = 1.0 / 30.0;
  Motion reference_motion_;
  std::vector<FrameModel> frame_models_;
  LengthBound length_bound_;
  std::string length_fault_;
  // error_model()'s, made by finish() (shared_ptr: the type is complete in expected_error.cpp only).
  std::shared_ptr<detail::LazyErrorModel> lazy_errors_;
};

// Version 4: the alignment settings are no longer stored (nothing reads them at runtime); the
// exponent is a shape (family, p); blend-space models keep their Delaunay simplices.
// Version 5: the manifest's absolute path at build time, at the end of the payload (manifest_path).
// Version 4 files still load, with an empty manifest path.
inline constexpr std::uint32_t kModelFormatVersion = 6;
inline constexpr std::uint32_t kOldestModelFormatVersion = 4;

}  // namespace gmi
