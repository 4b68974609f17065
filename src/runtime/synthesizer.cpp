#include "gmi/runtime/synthesizer.hpp"

#include <algorithm>
#include <cmath>

#include "gmi/align/contacts.hpp"
#include "gmi/align/facing.hpp"
#include "gmi/align/foot_lock.hpp"
#include "gmi/core/error.hpp"
#include "gmi/core/limits.hpp"
#include "gmi/geostat/kriging.hpp"
#include "gmi/runtime/expected_error.hpp"
#include "gmi/runtime/length_bound.hpp"
#include "gmi/runtime/pose_layout.hpp"
#include "gmi/runtime/rbf.hpp"

namespace gmi {

namespace {
// Smallest aligned-time increment a prediction may give (sample frames per reference frame): the
// warp must stay strictly increasing.
constexpr double kMinIncrement = 0.05;

[[noreturn]] void fault(const std::string& where, const std::string& what,
                        const std::string& hint) {
  throw ModelFault(format_error(where, what, hint));
}
}  // namespace

SynthesisWorkspace::SynthesisWorkspace(const Model& m) : model_(&m) {
  // A model whose own samples' timelines overflow is refused before any synthesis (its fault was
  // found when it was built or loaded: Model::length_fault).
  if (!m.length_fault().empty()) throw ModelFault(m.length_fault());
  n_ = m.samples();
  d_ = m.dimension();
  c_count_ = m.channels();
  joints_ = m.skeleton()->size();
  // Foot locking for gait models (their feet plant and lift in every sample).
  if (m.extractor().gait_strides > 0)
    if (auto feet = align::guess_feet(*m.skeleton()))
      if (feet->left >= 0 && feet->right >= 0) feet_ = {feet->left, feet->right};
  c_ = Eigen::VectorXd::Zero(d_);
  u1_ = Eigen::VectorXd::Zero(d_ + 1);
  u1_[0] = 1;
  points_t_ = m.points().transpose();
  dist_ = Eigen::VectorXd::Zero(n_);
  rbf_ = Eigen::VectorXd::Zero(n_ + 1);  // entry N stays 0: alpha's last row is zero for RBF
  blend_ = Eigen::VectorXd::Zero(n_ + 1);
  if (m.mode() == Mode::BlendSpace)
    blend_space_ = BlendSpaceWeights(m.points(), m.blend_simplices());
  k_ = Eigen::VectorXd::Ones(n_ + 1);
  tmp_ = Eigen::VectorXd::Zero(n_ + 1);
  q_ = Eigen::VectorXd::Zero(c_count_);
  err_b_ = Eigen::VectorXd::Zero(n_);
  err_beta_ = Eigen::VectorXd::Zero(n_);
  timeline_.a = Eigen::VectorXd::Zero(m.frames());
  rel_k_ = Eigen::MatrixXd::Zero(n_ + 1, m.frames());
  rel_stamp_.assign(static_cast<std::size_t>(m.frames()), 0);
  for (int s = 0; s < 2; ++s) {
    slot_lt_[s].resize(joints_);
    slot_lr_[s].resize(joints_);
  }
  decoder_ = PoseDecoder(m.reference_motion(), m.body_root(), m.rotation_joints());
  for (int a = m.skeleton()->parent(m.body_root()); a >= 0; a = m.skeleton()->parent(a))
    above_.push_back(a);
}

void Model::derive_length_bound() {
  // The samples' own lengths bound every prediction's (length_bound.hpp): one timeline per
  // sample, predicted as a synthesis predicts it (no bound yet).
  length_bound_ = LengthBound{};
  length_fault_.clear();
  const int N = samples();
  Eigen::VectorXd lengths(N);
  try {
    SynthesisWorkspace ws(*this);
    for (int i = 0; i < N; ++i) {
      ws.prepare(controls_.row(i).transpose());
      lengths[i] = ws.timeline_.predicted_length;
      // A sample's own predicted length is at most a clip's (a model that loads can still hold
      // timing coefficients whose products overflow).
      if (!(lengths[i] <= static_cast<double>(limits::kMaxFrames))) {
        length_fault_ = format_error(
            "model '" + printable(name_) + "'",
            "predicts " + shortest(lengths[i]) + " frames for its own sample '" +
                printable(sample_names_[static_cast<std::size_t>(i)]) + "'",
            "the model's timing coefficients are damaged; rebuild it");
        return;
      }
    }
  } catch (const Error& e) {  // ModelFault: a timeline that is not finite
    length_fault_ = e.what();
    return;
  }
  length_bound_ = gmi::length_bound(lengths);
}

Synthesizer::Synthesizer(std::shared_ptr<const Model> model)
    : model_(std::move(model)), ws_(*model_) {
  set_control(model_->controls().row(model_->reference()).transpose());
}

void Synthesizer::set_control(const Eigen::Ref<const Eigen::VectorXd>& c) { ws_.prepare(c); }

void Synthesizer::begin_control(const Eigen::Ref<const Eigen::VectorXd>& c) { ws_.begin(c); }
void Synthesizer::control_timing(int first, int count) { ws_.timing(first, count); }
void Synthesizer::finish_control() { ws_.finish(); }

void SynthesisWorkspace::prepare(const Eigen::Ref<const Eigen::VectorXd>& c) {
  begin(c);
  timing(1, model_->frames() - 1);
  finish();
}

void SynthesisWorkspace::begin(const Eigen::Ref<const Eigen::VectorXd>& c) {
  const Model& m = *model_;
  if (c.size() != d_)
    fail("control vector", "has " + std::to_string(c.size()) + " value(s), the model has " +
                               std::to_string(d_) + " axes");
  for (int d = 0; d < d_; ++d)
    if (!std::isfinite(c[d])) fail("control vector", "axis '" + m.axes()[d] + "' is not finite");
  c_ = c;
  // A new query: every cached reliability kernel is stale (stamps restart on wrap-around).
  if (++stamp_ == 0) {
    std::fill(rel_stamp_.begin(), rel_stamp_.end(), 0);
    stamp_ = 1;
  }
  // u = c / scales (the samples' u_i are the model's points, normalized once).
  for (int d = 0; d < d_; ++d) u1_[d + 1] = c[d] / m.scales()[d];
  zero_index_ = -1;
  for (int i = 0; i < n_; ++i) {
    const double* ui = points_t_.col(i).data();
    double s = 0;
    for (int d = 0; d < d_; ++d) {
      const double e = u1_[d + 1] - ui[d];
      s += e * e;
    }
    dist_[i] = std::sqrt(s);
    if (s == 0) zero_index_ = i;
    rbf_[i] = rbf_basis(dist_[i], m.rbf_radius()[i]);
  }
  if (m.mode() == Mode::BlendSpace) blend_space_.weights(u1_.tail(d_), blend_.head(n_));
  timeline_.a[0] = 0;
}

void SynthesisWorkspace::timing(int first, int count) {
  // Timing: A(0) = 0, A(t) = A(t-1) + max(dA(t), kMinIncrement).
  const int tc = model_->layout().timing();
  Eigen::VectorXd& a = timeline_.a;
  const int last = std::min(first + count, model_->frames());
  for (int t = std::max(1, first); t < last; ++t) {
    predict(t, tc, 1, q_.segment(tc, 1));
    a[t] = a[t - 1] + std::max(q_[tc], kMinIncrement);
  }
}

void SynthesisWorkspace::finish() {
  check_timeline();
  finish_timeline(timeline_);
  slot_t_[0] = slot_t_[1] = -1;  // the control's poses changed
}

void SynthesisWorkspace::check_timeline() const {
  // A NaN increment propagates to the end, an overflow makes it inf: one test covers both.
  const int T = model_->frames();
  if (!std::isfinite(timeline_.a[T - 1]))
    fault("model '" + printable(model_->name()) + "'",
          "its timing prediction at this control is not a finite number",
          "the model's timing coefficients are damaged; rebuild it");
}

void SynthesisWorkspace::finish_timeline(Timeline& tl) const {
  const int T = model_->frames();
  Eigen::VectorXd& a_ = tl.a;
  tl.predicted_length = a_[T - 1];
  tl.length_clamped = clamp_length(a_, model_->length_bound());
  // The output has round(A(T-1)) + 1 frames and its last frame shows aligned frame T-1 exactly:
  // output frame s is at warped time s * A(T-1) / (frames - 1), a uniform stretch of less than half
  // a frame over the motion. Dropping the fractional last frame instead would lose up to a frame
  // of travel (4 cm of a 1.2 m/s walk at 30 fps), so spatial constraints at the end would be
  // missed.
  tl.output_frames = std::max(2, static_cast<int>(std::lround(a_[T - 1])) + 1);
  tl.output_scale = a_[T - 1] / (tl.output_frames - 1);
}

double Synthesizer::aligned_time(double s) const { return ws_.aligned_time(ws_.timeline_, s); }

double SynthesisWorkspace::aligned_time(const Timeline& tl, double s) const {
  const Eigen::VectorXd& a_ = tl.a;
  const int T = static_cast<int>(a_.size());
  s *= tl.output_scale;
  if (s <= 0) return 0;
  if (s >= a_[T - 1]) return T - 1;
  const double* begin = a_.data();
  const double* it = std::upper_bound(begin, begin + T, s);  // first A(t) > s
  int t1 = static_cast<int>(it - begin);
  int t0 = t1 - 1;
  return t0 + (s - a_[t0]) / (a_[t1] - a_[t0]);
}

void SynthesisWorkspace::kernel(const geostat::VariogramModel& v, double* k) const {
  // The per-frame cost of a blend is dominated by these N model evaluations (geostat's one
  // vectorized evaluation over the query's cached distances; gamma(0) = 0 on a sample).
  v.evaluate(dist_.array(), Eigen::Map<Eigen::ArrayXd>(k, n_));
  k[n_] = 1;
}

const double* SynthesisWorkspace::reliability_kernel(int t) {
  double* k = rel_k_.col(t).data();
  if (rel_stamp_[static_cast<std::size_t>(t)] != stamp_) {
    kernel(model_->frame(t).reliability_variogram, k);
    rel_stamp_[static_cast<std::size_t>(t)] = stamp_;
  }
  return k;
}

const double* SynthesisWorkspace::kernel(const KernelGroup& g, int t) {
  // Blend and RBF: entry N is 0 (alpha's last row is zero there; the product stays exact).
  if (g.kind == KernelGroup::Kind::Blend) return blend_.data();
  if (g.kind == KernelGroup::Kind::Rbf) return rbf_.data();
  if (g.variogram == model_->frame(t).reliability_variogram) return reliability_kernel(t);
  kernel(g.variogram, k_.data());
  return k_.data();
}

void SynthesisWorkspace::predict(int t, int first, int count, Eigen::Ref<Eigen::VectorXd> out) {
  const FrameModel& fm = model_->frame(t);
  const int last = first + count;
  for (const KernelGroup& g : fm.groups) {
    const int a = std::max(first, g.first_channel);
    const int b = std::min(last, g.first_channel + g.channels);
    if (a >= b) continue;
    const int ga = a - g.first_channel, n = b - a;
    auto dst = out.segment(a - first, n);
    if (n == 1) {
      // One channel (set_control's timing): two dot products, not two matrix-vector calls.
      double v = g.trend.col(ga).dot(u1_);
      if (!g.trend_exact)
        v += g.alpha.col(ga).dot(Eigen::Map<const Eigen::VectorXd>(kernel(g, t), n_ + 1));
      dst[0] = v;
      continue;
    }
    // The trend's inner dimension is D + 1 (a few): coefficient by coefficient, inlined.
    dst.noalias() = g.trend.middleCols(ga, n).transpose().lazyProduct(u1_);
    if (!g.trend_exact) {
      const Eigen::Map<const Eigen::VectorXd> k(kernel(g, t), n_ + 1);
      dst.noalias() += g.alpha.middleCols(ga, n).transpose() * k;
    }
  }
}

void Synthesizer::pose_vector(int t, Eigen::Ref<Eigen::VectorXd> out) {
  ws_.predict(t, 0, ws_.c_count_, out);
}

void Synthesizer::pose_channels(int t, int first, int count, Eigen::Ref<Eigen::VectorXd> out) {
  ws_.predict(t, first, count, out);
}

void Synthesizer::aligned_pose(int t, Vec3* lt, Quat* lr) { ws_.aligned_pose(t, nullptr, lt, lr); }

void SynthesisWorkspace::aligned_pose(int t, const Eigen::MatrixXd* given, Vec3* lt, Quat* lr) {
  if (given) return decoder_.decode(t, given->col(t), lt, lr);
  predict(t, 0, c_count_, q_);
  decoder_.decode(t, q_, lt, lr);
}

void Synthesizer::aligned_pose(int t, const Eigen::Ref<const Eigen::VectorXd>& q, Vec3* lt,
                               Quat* lr) const {
  ws_.decoder_.decode(t, q, lt, lr);
}

PoseDecoder::PoseDecoder(const Motion& reference, int body_root, std::vector<int> rotation_joints)
    : ref_(reference), body_root_(body_root), rotation_joints_(std::move(rotation_joints)) {
  // Unit to rounding, so that decode's products with the (unit) exp maps need no normalizing.
  for (Quat& r : ref_.rotations) r.normalize();
  // Reference tilt per frame and the static transform above the body root.
  const Vec3 up = up_vector(ref_.skeleton->up());
  auto g = align::global_transforms(ref_, body_root_);
  ref_tilt_.resize(ref_.frames);
  for (int t = 0; t < ref_.frames; ++t) ref_tilt_[t] = align::tilt_of(g[t].rotation, up);
  const int parent = ref_.skeleton->parent(body_root_);
  if (parent >= 0) {
    auto pg = align::global_transforms(ref_, parent);
    above_r_ = pg[0].rotation;
    above_t_ = pg[0].position;
  }
}

void PoseDecoder::decode(int t, const Eigen::Ref<const Eigen::VectorXd>& q, Vec3* lt,
                         Quat* lr) const {
  const Motion& ref = ref_;
  const PoseLayout layout(static_cast<int>(rotation_joints_.size()));
  const int body_root = body_root_;
  const int joints = ref.skeleton->size();
  const std::size_t o = static_cast<std::size_t>(t) * joints;
  const Vec3* ref_t = ref.translations.data() + o;
  const Quat* ref_r = ref.rotations.data() + o;
  std::copy(ref_t, ref_t + joints, lt);
  std::copy(ref_r, ref_r + joints, lr);
  const Vec3 up = up_vector(ref.skeleton->up());
  Quat tilt = ref_tilt_[t];
  const double* qd = q.data();
  for (int k = 0; k < layout.rotation_joints(); ++k) {
    const int j = rotation_joints_[static_cast<std::size_t>(k)];
    const double* v = qd + layout.rotation(k);
    const Quat e = exp_map(Vec3(v[0], v[1], v[2]));
    if (j == body_root)
      tilt = (ref_tilt_[t] * e).normalized();
    else
      lr[j] = ref_r[j] * e;  // unit to a few 1e-16, as normalizing would leave it
  }
  // Body root: global transform from the root state, then local against the static parent.
  const Quat global_r = (yaw_rotation(q[PoseLayout::kHeading], up) * tilt).normalized();
  const double f0 = q[PoseLayout::kFloor0], f1 = q[PoseLayout::kFloor1];
  const double height = q[PoseLayout::kHeight];
  const Vec3 global_p =
      ref.skeleton->up() == UpAxis::Y ? Vec3(f0, height, f1) : Vec3(f0, f1, height);
  const Quat inv = above_r_.conjugate();
  lr[body_root] = (inv * global_r).normalized();
  lt[body_root] = inv * (global_p - above_t_);
}

int SynthesisWorkspace::cached_slot(int t, const Eigen::MatrixXd* given) {
  for (int s = 0; s < 2; ++s)
    if (slot_t_[s] == t) return s;
  const int s = next_slot_;
  next_slot_ = 1 - next_slot_;
  aligned_pose(t, given, slot_lt_[s].data(), slot_lr_[s].data());
  slot_t_[s] = t;
  return s;
}

void Synthesizer::pose_at(int s, Vec3* lt, Quat* lr) {
  ws_.pose_at(ws_.timeline_, nullptr, s, lt, lr);
}

void SynthesisWorkspace::pose_at(const Timeline& tl, const Eigen::MatrixXd* given, int s, Vec3* lt,
                                 Quat* lr) {
  const int T = model_->frames();
  const double t = aligned_time(tl, s);
  int t0 = std::clamp(static_cast<int>(std::floor(t)), 0, T - 1);
  int t1 = std::min(t0 + 1, T - 1);
  const double w = t - t0;
  const int s0 = cached_slot(t0, given);
  if (w <= 1e-12 || t1 == t0) {
    std::copy(slot_lt_[s0].begin(), slot_lt_[s0].end(), lt);
    std::copy(slot_lr_[s0].begin(), slot_lr_[s0].end(), lr);
    return;
  }
  const int s1 = cached_slot(t1, given);
  for (int j = 0; j < joints_; ++j) lt[j] = (1 - w) * slot_lt_[s0][j] + w * slot_lt_[s1][j];
  slerp_batch(slot_lr_[s0].data(), slot_lr_[s1].data(), w, joints_, lr);
  // The joints above the body root are static: exactly the samples' values, not a blend of them.
  for (int j : above_) lt[j] = slot_lt_[s0][j], lr[j] = slot_lr_[s0][j];
}

void synthesize(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& control,
                const SynthesisSettings& settings, SynthesisWorkspace& ws, SynthesisResult& out) {
  if (&model != ws.model_)
    fail("synthesis", "the workspace was made for model '" + printable(ws.model_->name()) +
                          "', not for '" + printable(model.name()) + "'",
         "make one SynthesisWorkspace per model");
  ws.prepare(control);
  out.extrapolation = model.check_control(control);
  out.extrapolated = out.extrapolation > 0;
  out.predicted_length = ws.timeline_.predicted_length;
  out.length_clamped = ws.timeline_.length_clamped;
  out.motion = ws.render(ws.timeline_, nullptr, settings.start, settings.foot_lock);
  const int T = model.frames();
  if (settings.reliability) {
    out.rho_per_frame.resize(T);
    for (int t = 0; t < T; ++t) out.rho_per_frame[t] = geostat::reliability(ws.nu(t));
    out.rho = ws.reliability();
  } else {
    out.rho = 1;
    out.rho_per_frame.resize(0);
  }
  if (settings.weights) {
    out.weights.resize(model.samples(), T);
    for (int t = 0; t < T; ++t) ws.weights(t, out.weights.col(t));
  } else {
    out.weights.resize(0, 0);
  }
  out.expected_error =
      settings.expected_error ? model.error_model().estimate(ws, out.motion) : ExpectedError{};
}

Motion Synthesizer::synthesize(const Eigen::Ref<const Eigen::VectorXd>& c,
                               const align::FloorPlacement& start) {
  set_control(c);
  return ws_.render(ws_.timeline_, nullptr, start, foot_lock_);
}

Motion Synthesizer::synthesize_poses(const Eigen::Ref<const Eigen::MatrixXd>& poses,
                                     const align::FloorPlacement& start) {
  // Its own timeline beside the control's, which stays as it was.
  const Model& m = *model_;
  const int T = m.frames();
  if (poses.rows() != m.channels() || poses.cols() != T)
    fail("pose vectors", "are " + std::to_string(poses.rows()) + " x " +
                             std::to_string(poses.cols()) + ", the model needs " +
                             std::to_string(m.channels()) + " x " + std::to_string(T));
  const Eigen::MatrixXd given = poses;
  SynthesisWorkspace::Timeline tl;
  tl.a.resize(T);
  const int tc = m.layout().timing();
  tl.a[0] = 0;
  for (int t = 1; t < T; ++t) tl.a[t] = tl.a[t - 1] + std::max(given(tc, t), kMinIncrement);
  if (!std::isfinite(tl.a[T - 1]))
    fail("pose vectors", "their timing channel does not sum to a finite length");
  ws_.finish_timeline(tl);
  return ws_.render(tl, &given, start, foot_lock_);
}

Motion SynthesisWorkspace::render(const Timeline& tl, const Eigen::MatrixXd* given,
                                  const align::FloorPlacement& start, bool foot_lock) {
  // The cached poses are the control's: none of them when rendering given poses, none of those
  // left behind.
  if (given) slot_t_[0] = slot_t_[1] = -1;
  struct DropGiven {
    SynthesisWorkspace& ws;
    bool on;
    ~DropGiven() {
      if (on) ws.slot_t_[0] = ws.slot_t_[1] = -1;
    }
  } drop{*this, given != nullptr};
  const Model& m = *model_;
  const int frames = tl.output_frames;
  Motion out = Motion::rest(m.skeleton(), frames, m.frame_time());
  for (int s = 0; s < frames; ++s)
    pose_at(tl, given, s, &out.translations[static_cast<std::size_t>(s) * joints_],
            &out.rotations[static_cast<std::size_t>(s) * joints_]);
  // Every number of the output finite: the one guarantee that no writer (BVH, JSON) sees a NaN or
  // inf, whatever the model's coefficients (each finite, their sums may overflow).
  for (int s = 0; s < frames; ++s)
    for (int j = 0; j < joints_; ++j) {
      const std::size_t i = static_cast<std::size_t>(s) * joints_ + j;
      if (!out.translations[i].allFinite() || !out.rotations[i].coeffs().allFinite())
        fault("model '" + printable(m.name()) + "'",
              "synthesized a non-finite pose at this control (frame " + std::to_string(s) +
                  ", joint '" + printable(m.skeleton()->joint(j).name) + "')",
              "its predictions overflow this far outside its samples, or the model is damaged");
    }
  if (foot_lock && !feet_.empty()) align::lock_feet(out, feet_);
  // Canonical frame 0 has the body root over the origin; its control frame's heading is zero for
  // the samples and close to it for a blend of them. Gait models: the facing heading measured on
  // the motion itself (align/facing.hpp) is made exactly start.heading.
  align::FloorPlacement placement = start;
  const int strides = m.extractor().gait_strides;
  if (strides > 0) placement.heading -= align::window_heading(out, m.body_root(), strides);
  if (placement.floor.isZero() && placement.heading == 0) return out;
  return align::place(out, placement, m.body_root());
}

void Synthesizer::weights(int t, Eigen::Ref<Eigen::VectorXd> b) { ws_.weights(t, b); }

void SynthesisWorkspace::weights(int t, Eigen::Ref<Eigen::VectorXd> b) {
  const Eigen::Map<const Eigen::VectorXd> k(reliability_kernel(t), n_ + 1);
  model_->frame(t).reliability_kriging.solve(k, tmp_);
  b = tmp_.head(n_);
}

double Synthesizer::variance(int t) {
  const FrameModel& fm = model_->frame(t);
  return nu(t) * fm.reliability_sill;
}

double Synthesizer::nu(int t) { return ws_.nu(t); }

double SynthesisWorkspace::nu(int t) {
  // At a sample kriging is exact and the variance is 0.
  if (zero_index_ >= 0) return 0;
  // The reliability kernel is scaled to unit sill: its kriging variance is sigma^2 / sill.
  const FrameModel& fm = model_->frame(t);
  const Eigen::Map<const Eigen::VectorXd> k(reliability_kernel(t), n_ + 1);
  return fm.reliability_kriging.variance(k, tmp_) / fm.reliability_variogram.sill();
}

void Synthesizer::reliability_per_frame(Eigen::Ref<Eigen::VectorXd> out) {
  const int T = model_->frames();
  for (int t = 0; t < T; ++t) out[t] = geostat::reliability(ws_.nu(t));
}

double Synthesizer::reliability() { return ws_.reliability(); }

void Synthesizer::reliability_sums(int first, int count, double& var, double& sill) {
  ws_.reliability_sums(first, count, var, sill);
}

double Synthesizer::reliability_of(double var, double sill) {
  return sill > 0 ? geostat::reliability(var / sill) : 1.0;
}

void SynthesisWorkspace::reliability_sums(int first, int count, double& var, double& sill) {
  const int last = std::min(first + count, model_->frames());
  for (int t = std::max(0, first); t < last; ++t) {
    const double s = model_->frame(t).reliability_sill;
    var += s * nu(t);
    sill += s;
  }
}

double SynthesisWorkspace::reliability() {
  // The motion's relative variance: sum_t sigma_t^2 / sum_t sill_t (docs/method.md,
  // "Reliability"), so that frames where every sample agrees (small sill) weigh little.
  double var = 0, sill = 0;
  reliability_sums(0, model_->frames(), var, sill);
  return Synthesizer::reliability_of(var, sill);
}

void Synthesizer::check_queries(const Eigen::Ref<const Eigen::MatrixXd>& controls,
                                const char* what, const char* one) const {
  const Model& m = *model_;
  const int d_ = m.dimension();
  if (controls.cols() != d_)
    fail(what, "have " + std::to_string(controls.cols()) + " value(s) each, the model has " +
                   std::to_string(d_) + " axes");
  for (Eigen::Index q = 0; q < controls.rows(); ++q)
    for (int d = 0; d < d_; ++d)
      if (!std::isfinite(controls(q, d)))
        fail(std::string(one) + " " + std::to_string(q), "axis '" + m.axes()[d] + "' is not finite");
}

void Synthesizer::query_distances(const Eigen::Ref<const Eigen::MatrixXd>& controls,
                                  Eigen::Index first, Eigen::Index count, Eigen::MatrixXd& dist,
                                  std::vector<char>& on_sample) const {
  // set_control's distances |u - u_i| (u = c / scales), one column per query.
  const Model& m = *model_;
  const int n_ = ws_.n_, d_ = ws_.d_;
  const Eigen::MatrixXd& points_t_ = ws_.points_t_;
  dist.resize(n_, count);
  on_sample.assign(static_cast<std::size_t>(count), 0);
  double u[16];
  std::vector<double> big;
  double* up = u;
  if (d_ > 16) {
    big.resize(static_cast<std::size_t>(d_));
    up = big.data();
  }
  for (Eigen::Index q = 0; q < count; ++q) {
    for (int d = 0; d < d_; ++d) up[d] = controls(first + q, d) / m.scales()[d];
    for (int i = 0; i < n_; ++i) {
      const double* ui = points_t_.col(i).data();
      double s = 0;
      for (int d = 0; d < d_; ++d) {
        const double e = up[d] - ui[d];
        s += e * e;
      }
      dist(i, q) = std::sqrt(s);
      if (s == 0) on_sample[static_cast<std::size_t>(q)] = 1;
    }
  }
}

void Synthesizer::reliabilities(const Eigen::Ref<const Eigen::MatrixXd>& controls,
                                Eigen::Ref<Eigen::VectorXd> out) {
  // set_control's distances, nu(t) and reliability() a batch of queries at a time, each frame's
  // variances from its factored kriging system (tests/interp/reliability_grid_test.cpp checks
  // they agree).
  const Model& m = *model_;
  check_queries(controls, "control vectors", "control vector");
  if (out.size() != controls.rows())
    fail("reliabilities", "output has " + std::to_string(out.size()) + " entries for " +
                              std::to_string(controls.rows()) + " control vectors");
  const int T = m.frames();
  constexpr Eigen::Index kBatch = 128;
  Eigen::MatrixXd dist;
  const Eigen::MatrixXd none;  // the ordinary form reads no query coordinates
  Eigen::VectorXd frame_var(kBatch);
  geostat::FactoredKrigingBlock block;
  Eigen::ArrayXd var;
  std::vector<char> on_sample;
  for (Eigen::Index first = 0; first < controls.rows(); first += kBatch) {
    const Eigen::Index S = std::min(kBatch, controls.rows() - first);
    query_distances(controls, first, S, dist, on_sample);
    var = Eigen::ArrayXd::Zero(S);
    double sill = 0;
    for (int t = 0; t < T; ++t) {
      const FrameModel& fm = m.frame(t);
      auto v = frame_var.head(S);
      fm.reliability_kriging.variances(dist, none, v, block);
      const double vs = fm.reliability_variogram.sill();
      for (Eigen::Index q = 0; q < S; ++q) var[q] += fm.reliability_sill * (v[q] / vs);
      sill += fm.reliability_sill;
    }
    for (Eigen::Index q = 0; q < S; ++q)
      out[first + q] = sill > 0 ? geostat::reliability(var[q] / sill) : 1.0;
  }
}

void Synthesizer::reliabilities_after(const Eigen::Ref<const Eigen::MatrixXd>& controls,
                                      const Eigen::Ref<const Eigen::MatrixXd>& extras,
                                      Eigen::Ref<Eigen::MatrixXd> out) {
  check_queries(controls, "control vectors", "control vector");
  check_queries(extras, "added control vectors", "added control vector");
  if (out.rows() != controls.rows() || out.cols() != extras.rows())
    fail("reliabilities_after", "output is " + std::to_string(out.rows()) + " x " +
                                    std::to_string(out.cols()) + " for " +
                                    std::to_string(controls.rows()) + " control vectors and " +
                                    std::to_string(extras.rows()) + " added");
  nus_after(controls, extras, out);
  out = out.unaryExpr([](double nu) { return geostat::reliability(nu); });
}

void Synthesizer::nus_after(const Eigen::Ref<const Eigen::MatrixXd>& controls,
                            const Eigen::Ref<const Eigen::MatrixXd>& extras,
                            Eigen::Ref<Eigen::MatrixXd> out) {
  // Per frame, the variance with x as one more datum (geostat::FactoredKriging::variances_after:
  // conditioning, exact for kriging when the kernel is held fixed), in units of the frame's sill;
  // then summed over the frames as reliability() sums them.
  const Model& m = *model_;
  check_queries(controls, "control vectors", "control vector");
  check_queries(extras, "added control vectors", "added control vector");
  if (out.rows() != controls.rows() || out.cols() != extras.rows())
    fail("nus_after", "output is " + std::to_string(out.rows()) + " x " +
                          std::to_string(out.cols()) + " for " + std::to_string(controls.rows()) +
                          " control vectors and " + std::to_string(extras.rows()) + " added");
  const Eigen::Index S = controls.rows(), E = extras.rows();
  Eigen::MatrixXd dist_c, dist_x, dist_cx(S, E);
  std::vector<char> on_c, on_x;
  query_distances(controls, 0, S, dist_c, on_c);
  query_distances(extras, 0, E, dist_x, on_x);
  for (Eigen::Index e = 0; e < E; ++e)
    for (Eigen::Index q = 0; q < S; ++q) {
      double s = 0;
      for (int d = 0; d < m.dimension(); ++d) {
        const double a = controls(q, d) / m.scales()[d] - extras(e, d) / m.scales()[d];
        s += a * a;
      }
      dist_cx(q, e) = std::sqrt(s);
    }
  const int T = m.frames();
  const Eigen::MatrixXd none;  // the ordinary form reads no query coordinates
  Eigen::MatrixXd after(S, E);
  Eigen::ArrayXXd var = Eigen::ArrayXXd::Zero(S, E);
  double sill = 0;
  for (int t = 0; t < T; ++t) {
    const FrameModel& fm = m.frame(t);
    fm.reliability_kriging.variances_after(dist_c, dist_x, dist_cx, none, none, after);
    var += (fm.reliability_sill / fm.reliability_variogram.sill()) * after.array();
    sill += fm.reliability_sill;
  }
  for (Eigen::Index e = 0; e < E; ++e)
    for (Eigen::Index q = 0; q < S; ++q)
      out(q, e) = sill > 0 ? var(q, e) / sill : 0.0;
}

}  // namespace gmi
