#pragma once
// Synthesis as a job (docs/method.md 7, synthesis; 8 and 10, reliability):
//   gmi::synthesize(model, control, settings, workspace, result)
// takes its inputs explicitly (the immutable Model, the control vector, SynthesisSettings) and
// writes one SynthesisResult (the motion, rho overall and per frame, the length and extrapolation
// flags, the weights on request); the SynthesisWorkspace is scratch only, reusable from call to
// call (one per thread, pinocchio's Model/Data split), and nothing observable is carried from one
// call to the next. The length bound (length_bound.hpp) is the model's, derived once when it is
// built or loaded (Model::length_bound).
//
// Synthesizer: the same engine as a stateful object (set_control, then per-frame questions:
// pose_at for streaming, weights, nu, the batched reliabilities for maps), for the tools and the
// server. Once constructed a frame costs no allocation (tests/interp/synth_alloc_test.cpp checks
// set_control, pose_vector, pose_at, weights, nu and the reliability under Eigen's malloc guard);
// use one Synthesizer per thread.
//
// Two timelines: aligned frames t = 0..model.frames()-1 (the reference's), and output frames
// s = 0..output_frames()-1 at the reference frame rate, where output frame s shows the pose at
// aligned time A^{-1}(s * A(T-1) / (output_frames() - 1)), A(t) = sum of the predicted increments
// dA: the output has round(A(T-1)) + 1 frames, its first and last frames are aligned frames 0 and
// T-1 exactly (at a sample, A(T-1) is the sample's own frame count less one and nothing is
// stretched).

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include "gmi/align/root.hpp"
#include "gmi/core/error.hpp"
#include "gmi/runtime/blend_space.hpp"
#include "gmi/runtime/length_bound.hpp"
#include "gmi/runtime/model.hpp"

namespace gmi {

// What a Synthesizer throws when the model itself, not the caller's control, fails: a timeline or
// a pose that is not finite (a model that loaded but whose coefficients overflow). gmi serve
// answers it with 500, not 400.
class ModelFault : public Error {
 public:
  using Error::Error;
};

// The canonical pose a pose vector stands for at an aligned frame (pose_layout.hpp): the
// reference's pose with the rotation channels applied and the body root placed from the root
// state. Synthesizer::aligned_pose uses one; the closed-form leave-one-out of the builder decodes
// its predictions with one without building a model. Immutable after construction.
class PoseDecoder {
 public:
  PoseDecoder() = default;
  // reference: the aligned frames' reference motion (canonical, T frames); rotation_joints: the
  // pose vector's rotation joints (body root first).
  PoseDecoder(const Motion& reference, int body_root, std::vector<int> rotation_joints);
  // Local transforms (joints entries each) of q (channels entries) at aligned frame t. No
  // allocation.
  void decode(int t, const Eigen::Ref<const Eigen::VectorXd>& q, Vec3* local_t,
              Quat* local_r) const;

 private:
  Motion ref_;
  int body_root_ = 0;
  std::vector<int> rotation_joints_;
  std::vector<Quat> ref_tilt_;       // T
  Quat above_r_ = Quat::Identity();  // global transform of the body root's parent (static)
  Vec3 above_t_{0, 0, 0};
};

// An expected error and its interval in the model's units (expected_error.hpp, ErrorModel;
// docs/method.md "Expected error"). NaN when there is none.
struct ErrorInterval {
  double expected = std::numeric_limits<double>::quiet_NaN();
  double lower = std::numeric_limits<double>::quiet_NaN();
  double upper = std::numeric_limits<double>::quiet_NaN();
};

struct ExpectedError {
  ErrorInterval pose;
  ErrorInterval control;  // NaN without an extractor
  // The part of the control error measured on the motion itself (ErrorModel::estimate with the
  // motion): how far the motion's achieved control is from the one asked for, for an end
  // effector the effector's distance from the control's target at the distance it reaches
  // (control_target); control then adds the expected part the extractor cannot see (an end
  // effector's reach), and is this value when it sees the whole control. NaN when no motion was
  // measured (a prediction from the weights alone) or without an extractor.
  double control_measured = std::numeric_limits<double>::quiet_NaN();
};

// What a synthesis job is asked for besides the control vector.
struct SynthesisSettings {
  // Where the motion starts: the body root's floor position at frame 0 and the heading of its
  // control frame (Synthesizer::synthesize). Default the origin, heading 0.
  align::FloorPlacement start;
  // Gait models: lock the feet during their contacts (align/foot_lock.hpp) when the skeleton's
  // feet can be named. Off gives the raw blend.
  bool foot_lock = true;
  // Fill SynthesisResult::rho and rho_per_frame (a kriging variance per frame: about as much work
  // as the frame's pose when N is large).
  bool reliability = true;
  // Fill SynthesisResult::weights.
  bool weights = false;
  // Fill SynthesisResult::expected_error from the model's ErrorModel (Model::error_model: the
  // calibration is made once per model, on first use; then a job costs T kriging variances more,
  // T weights when the control's estimate uses the residual field, and one measurement of the
  // motion's achieved control: ErrorModel::estimate with the motion).
  bool expected_error = false;
};

// Everything one synthesis job answers.
struct SynthesisResult {
  Motion motion;  // placed at settings.start; output_frames frames at the model's frame rate
  // rho of the whole motion and per aligned frame (T entries) (settings.reliability; else 1 and
  // empty).
  double rho = 1;
  Eigen::VectorXd rho_per_frame;
  // A(T-1) as predicted (sample frames), and whether it was outside the model's length bound so
  // that the warp was rescaled into it.
  double predicted_length = 0;
  bool length_clamped = false;
  // The control's largest excess outside the samples' bounds relative to the axis's range
  // (Model::check_control; 0 inside), and whether it is outside at all (extrapolation).
  double extrapolation = 0;
  bool extrapolated = false;
  // Kernel weights b(c) per aligned frame, N x T (settings.weights; else 0 x 0).
  Eigen::MatrixXd weights;
  // The expected error at the control and its interval (settings.expected_error and a model with
  // kriging, Model::error_model().available(); else NaN).
  ExpectedError expected_error;
};

// Scratch of synthesis jobs for one model (the model must outlive it): distances, kernel vectors,
// the timeline, two cached aligned poses. Made once, reused by every job; its contents between
// calls are never observable in a result.
class SynthesisWorkspace {
 public:
  // Throws ModelFault when the model's own samples cannot be synthesized (Model::length_fault).
  explicit SynthesisWorkspace(const Model& model);
  const Model& model() const { return *model_; }

 private:
  friend class Synthesizer;
  friend class Model;
  friend class ErrorModel;
  friend void synthesize(const Model&, const Eigen::Ref<const Eigen::VectorXd>&,
                         const SynthesisSettings&, SynthesisWorkspace&, SynthesisResult&);
  // A(t) and what follows from it: the output length and the warp's scale.
  struct Timeline {
    Eigen::VectorXd a;  // A(t), T entries
    int output_frames = 0;
    double predicted_length = 0;  // A(T-1) before clamping
    bool length_clamped = false;
    double output_scale = 1;  // warped time per output frame, A(T-1) / (output_frames - 1)
  };

  // The control's distances, kernels and timeline (Synthesizer::set_control): begin (the
  // distances), timing (aligned frames first..first+count-1 of the timeline, in order), finish.
  void prepare(const Eigen::Ref<const Eigen::VectorXd>& c);
  void begin(const Eigen::Ref<const Eigen::VectorXd>& c);
  void timing(int first, int count);
  void finish();
  void reliability_sums(int first, int count, double& var, double& sill);
  // After tl.a holds A(t): the length bound, the output frame count and scale.
  void finish_timeline(Timeline& tl) const;
  // Throws ModelFault when the timeline A(t) is not finite (a damaged model's overflow).
  void check_timeline() const;
  double aligned_time(const Timeline& tl, double s) const;
  // The kernel vector of group g at aligned frame t (N + 1 entries): the query's cached blend or
  // RBF basis, the frame's cached reliability kernel when g blends with it (the per-pose group),
  // else g's own kernel evaluated into k_.
  const double* kernel(const KernelGroup& g, int t);
  void kernel(const geostat::VariogramModel& v, double* k) const;  // k: N + 1 entries, k[N] = 1
  // The reliability kernel [gamma_t(|u - u_i|); 1] of frame t, evaluated once per query: the
  // timing predictions of prepare, the pose of every frame, weights and nu share it.
  const double* reliability_kernel(int t);
  void predict(int t, int first, int count, Eigen::Ref<Eigen::VectorXd> out);
  // The pose at aligned frame t: the control's prediction, or column t of `given`.
  void aligned_pose(int t, const Eigen::MatrixXd* given, Vec3* local_t, Quat* local_r);
  int cached_slot(int t, const Eigen::MatrixXd* given);
  void pose_at(const Timeline& tl, const Eigen::MatrixXd* given, int s, Vec3* local_t,
               Quat* local_r);
  // The output motion of timeline tl and the control's poses (given == nullptr) or the given
  // ones, placed at start. Leaves no cached pose behind.
  Motion render(const Timeline& tl, const Eigen::MatrixXd* given, const align::FloorPlacement& start,
                bool foot_lock);
  void weights(int t, Eigen::Ref<Eigen::VectorXd> b);
  double nu(int t);
  double reliability();
  bool can_lock_feet() const { return !feet_.empty(); }

  const Model* model_ = nullptr;
  int n_ = 0, d_ = 0, c_count_ = 0, joints_ = 0;
  Eigen::VectorXd c_, u1_;    // control; [1; u]
  Eigen::MatrixXd points_t_;  // D x N: the model's u_i, one column per sample
  Eigen::VectorXd dist_;      // |u - u_i| (time-invariant per query), N
  int zero_index_ = -1;       // the sample the query coincides with, or -1
  std::vector<int> feet_;     // foot joints for foot locking (empty: none could be named)
  std::vector<int> above_;    // the body root's ancestors: copied from the reference, never blended
  Eigen::VectorXd rbf_;                   // RBF basis values (time-invariant per query), N + 1
  BlendSpaceWeights blend_space_;         // blend-space mode only
  Eigen::VectorXd blend_;                 // blend-space weights (time-invariant per query), N + 1
  Eigen::VectorXd k_, tmp_, q_;           // kernel vector (N + 1), scratch (N + 1), pose vector (C)
  Eigen::MatrixXd rel_k_;                 // (N + 1) x T: reliability kernels of the current query
  std::vector<std::uint32_t> rel_stamp_;  // T: query stamp of each column of rel_k_
  std::uint32_t stamp_ = 0;               // the current query's stamp (prepare)
  Timeline timeline_;                     // the control's
  PoseDecoder decoder_;                   // the reference's poses, derived once
  // Two cached aligned poses for pose_at (of the control's poses; render drops them).
  int slot_t_[2] = {-1, -1};
  int next_slot_ = 0;
  std::vector<Vec3> slot_lt_[2];
  std::vector<Quat> slot_lr_[2];
  Eigen::VectorXd err_b_, err_beta_;  // N each: the expected error's weights (ErrorModel)
};

// One synthesis job: the motion for `control` (D entries, axes' units; gmi::Error for a wrong size
// or a non-finite value, ModelFault when the model fails) with what settings ask for, into
// `result` (its buffers reused). `workspace` must have been made for `model`. Allocates the
// motion's frames.
void synthesize(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& control,
                const SynthesisSettings& settings, SynthesisWorkspace& workspace,
                SynthesisResult& result);

class Synthesizer {
 public:
  explicit Synthesizer(std::shared_ptr<const Model> model);

  const Model& model() const { return *model_; }

  // Sets the control vector (axes' units, D entries) and predicts the timing of every aligned
  // frame. Throws gmi::Error for a wrong size or non-finite value (no bounds check: see
  // Model::check_control). No allocation.
  void set_control(const Eigen::Ref<const Eigen::VectorXd>& c);
  const Eigen::VectorXd& control() const { return ws_.c_; }
  // set_control in pieces, so that a caller can spread it over several calls (gmi::Steer does, one
  // piece per frame): begin_control(c) (the distances to the samples; the same errors as
  // set_control), then control_timing(first, count) for aligned frames 1..frames()-1 in order, in
  // any number of consecutive pieces, then finish_control() (the output length; ModelFault as
  // set_control). The three together give exactly set_control(c); nothing else may be asked of the
  // Synthesizer in between. No allocation.
  void begin_control(const Eigen::Ref<const Eigen::VectorXd>& c);
  void control_timing(int first, int count);
  void finish_control();

  // Output length and the warp, after set_control.
  int output_frames() const { return ws_.timeline_.output_frames; }
  // A(t) for aligned frame t (sample frames), and the aligned time (fractional t) of output frame
  // s.
  double warp(int t) const { return ws_.timeline_.a[t]; }
  double aligned_time(double s) const;
  // A(T-1) as predicted by the last set_control, and whether it was outside the model's bound
  // (length_bound.hpp: 1/3 to 3 times the samples' lengths), so that the warp was rescaled into it.
  double predicted_length() const { return ws_.timeline_.predicted_length; }
  bool length_clamped() const { return ws_.timeline_.length_clamped; }

  // Pose vector at aligned frame t (model.channels() entries; model.layout()).
  void pose_vector(int t, Eigen::Ref<Eigen::VectorXd> out);
  // Channels first..first+count-1 of it (count entries), e.g. the root state alone. No allocation.
  void pose_channels(int t, int first, int count, Eigen::Ref<Eigen::VectorXd> out);
  // Local transforms (joints entries each) of the canonical pose at aligned frame t.
  void aligned_pose(int t, Vec3* local_t, Quat* local_r);
  // The same for a given pose vector q (model.channels() entries) at aligned frame t: the pose
  // that q stands for (e.g. a leave-one-out prediction). No allocation.
  void aligned_pose(int t, const Eigen::Ref<const Eigen::VectorXd>& q, Vec3* local_t,
                    Quat* local_r) const;
  // Local transforms of the canonical pose at output frame s (0 <= s < output_frames()): the two
  // neighbouring aligned poses, blended (lerp translations, slerp rotations). No allocation.
  void pose_at(int s, Vec3* local_t, Quat* local_r);

  // The whole motion for c, placed at `start`: the body root's floor position at frame 0, and the
  // heading of the motion's control frame (align/facing.hpp): for a gait model the facing heading
  // measured on the synthesized motion itself, else the body root's frame-0 heading. Default the
  // origin, heading 0. For a gait model, its feet are locked during their contacts
  // (align/foot_lock.hpp) when the skeleton's feet can be named and foot locking is on (the
  // default); pose_at streams the blend as it is.
  Motion synthesize(const Eigen::Ref<const Eigen::VectorXd>& c,
                    const align::FloorPlacement& start = {});
  // The motion whose aligned pose vectors are given (channels() x frames(), one column per aligned
  // frame; e.g. leave-one-out predictions, builder.hpp): its timeline from their timing channel and
  // the rest exactly as synthesize (resampling, foot locking, placement). The control and its
  // predictions stay as they were. Allocates (a copy of the poses).
  Motion synthesize_poses(const Eigen::Ref<const Eigen::MatrixXd>& poses,
                          const align::FloorPlacement& start = {});
  // Foot locking in synthesize: on by default; off gives the raw blend.
  void set_foot_lock(bool on) { foot_lock_ = on; }
  bool foot_lock() const { return foot_lock_ && ws_.can_lock_feet(); }

  // Kernel weights b(c) at aligned frame t (N entries) from the frame's reliability kernel (the
  // per-pose kernel). Sum to 1.
  void weights(int t, Eigen::Ref<Eigen::VectorXd> b);
  // Kriging variance at aligned frame t (reliability kernel, the pose-distance scalar's units
  // squared), and nu_t = variance / sill (>= 0).
  double variance(int t);
  double nu(int t);
  // rho(c) = 1 - min(1, sqrt(sum_t sill_t nu_t / sum_t sill_t)) (docs/method.md 10), and per frame
  // 1 - min(1, sqrt(nu_t)).
  double reliability();
  // reliability() in pieces: adds frames first..first+count-1's sill_t nu_t to var and sill_t to
  // sill; reliability_of(var, sill) over all frames in order is reliability(), bit for bit.
  void reliability_sums(int first, int count, double& var, double& sill);
  static double reliability_of(double var, double sill);
  void reliability_per_frame(Eigen::Ref<Eigen::VectorXd> out);
  // rho(c) for each row of `controls` (S x D, axes' units) into `out` (S): the values
  // set_control(row) then reliability() give, computed a batch of queries at a time so that each
  // frame's kriging inverse is applied as one matrix product (several times faster for maps).
  // Leaves the current control as it was. Allocates (a batch's kernel matrices). Throws gmi::Error
  // for a wrong size or a non-finite value, before computing anything.
  void reliabilities(const Eigen::Ref<const Eigen::MatrixXd>& controls,
                     Eigen::Ref<Eigen::VectorXd> out);
  // What rho would be with one more sample: out(q, e) is rho at controls.row(q) of this model
  // with a sample added at extras.row(e) and every kernel held as it is (the kriging variance
  // conditioned on the new point; no refit of the variogram, the scales or p). 1 at the added
  // point, never below reliabilities() (up to rounding), equal to it when the point is a sample.
  // Where to capture next (eval::suggest_captures) asks this. Allocates; throws gmi::Error for
  // wrong sizes or non-finite values.
  void reliabilities_after(const Eigen::Ref<const Eigen::MatrixXd>& controls,
                           const Eigen::Ref<const Eigen::MatrixXd>& extras,
                           Eigen::Ref<Eigen::MatrixXd> out);
  // The relative kriging variance that reliabilities_after maps to rho (rho =
  // geostat::reliability(nu); nu = 0 at a sample and at the added point): the frames' variances
  // with the point added, summed and divided by the frames' summed sills. Same sizes, same errors.
  void nus_after(const Eigen::Ref<const Eigen::MatrixXd>& controls,
                 const Eigen::Ref<const Eigen::MatrixXd>& extras, Eigen::Ref<Eigen::MatrixXd> out);

 private:
  // Size and finiteness of a batch of control vectors (`what` names them in errors, `one` a
  // row of them).
  void check_queries(const Eigen::Ref<const Eigen::MatrixXd>& controls, const char* what,
                     const char* one) const;
  // set_control's distances |u - u_i| of rows first..first+count-1 (N x count) and whether each
  // coincides with a sample.
  void query_distances(const Eigen::Ref<const Eigen::MatrixXd>& controls, Eigen::Index first,
                       Eigen::Index count, Eigen::MatrixXd& dist,
                       std::vector<char>& on_sample) const;

  friend class ErrorModel;
  std::shared_ptr<const Model> model_;
  SynthesisWorkspace ws_;  // the engine, holding the current control's state
  bool foot_lock_ = true;
};

}  // namespace gmi
