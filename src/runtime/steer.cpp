#include "gmi/runtime/steer.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "gmi/align/contacts.hpp"
#include "gmi/align/facing.hpp"
#include "gmi/core/error.hpp"
#include "gmi/math/rotation.hpp"
#include "gmi/runtime/pose_layout.hpp"

namespace gmi {

namespace steer_detail {

double smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3 - 2 * x);
}

double wrap(double a) {
  a = std::fmod(a + M_PI, 2 * M_PI);
  if (a < 0) a += 2 * M_PI;
  return a - M_PI;
}

Quat angle_axis(double angle, const Vec3& axis) {
  return Quat(Eigen::AngleAxisd(angle, axis));
}

double safe_acos(double x) {
  return std::acos(std::clamp(x, -1.0, 1.0));
}

[[noreturn]] void steer_fault(const std::string& where, const std::string& what,
                              const std::string& hint) {
  throw ModelFault(format_error(where, what, hint));
}

}  // namespace steer_detail

using namespace steer_detail;

struct Steer::Window {
  explicit Window(const std::shared_ptr<const Model>& m) : synth(m), c(m->dimension()) {}
  Synthesizer synth;
  Eigen::VectorXd c;    // the control synthesized (axes' units, every axis)
  double L = 1, P = 1;  // output frames - 1, frames per stride
  double heading = 0;   // placement: canonical -> world yaw
  Quat yaw = Quat::Identity();  // ... as a rotation (yaw_rotation(heading), kept with it)
  Eigen::Vector2d shift{0, 0};
  align::FloorPlacement frame;  // its control frame in the world
  double rho = 1;
  bool clamped = false, extrapolated = false;
  int cache_t[2] = {-1, -1};
  int next = 0;
  bool has_end = false;       // end: its last stride's frame (Steer::last_stride_frame), cached
  align::FloorPlacement end;
  std::vector<Vec3> clt[2];
  std::vector<Quat> clr[2];
};

Steer::Steer(std::shared_ptr<const Model> model, const SteerSettings& settings,
             const SteerControl& control)
    : model_(std::move(model)), settings_(settings) {
  if (!model_) fail("steer", "no model");
  const Model& m = *model_;
  K_ = m.extractor().gait_strides;
  if (K_ < 2)
    fail("steer", "model '" + printable(m.name()) + "' has no gait windows",
         "steer a model built with [alignment] gait = true and strides >= 2 (gmi demo --walk's "
         "walk.toml)");
  if (m.dimension() < 2 || m.extractor().kind != ExtractorKind::RootDisplacement)
    fail("steer",
         "model '" + printable(m.name()) +
             "' is not controlled by its two-stride root displacement (forward, left)",
         "steer a walk model with extractor = \"root-displacement\" (declared axes, such as a "
         "style, may follow it)");
  if (!(settings_.extrapolation >= 0 && settings_.extrapolation <= 10))
    fail("steer settings", "extrapolation must be within 0..10 of an axis's range");
  if (!(settings_.fade > 0 && settings_.fade <= 1))
    fail("steer settings", "fade must be within (0, 1] strides");
  if (!(settings_.resynthesize_threshold >= 0 && std::isfinite(settings_.resynthesize_threshold)))
    fail("steer settings", "resynthesize_threshold must be finite and >= 0");
  if (!(settings_.lock_release >= 0 && settings_.lock_release <= 10))
    fail("steer settings", "lock_release must be within 0..10 s");
  if (!(settings_.prepare >= 0 && settings_.prepare < 1))
    fail("steer settings", "prepare must be within [0, 1) strides");
  if (!(settings_.warp >= 0 && settings_.warp <= 180))
    fail("steer settings", "warp must be within 0..180 degrees per stride");
  if (!(settings_.warp_beyond >= 0 && settings_.warp_beyond <= 180))
    fail("steer settings", "warp_beyond must be within 0..180 degrees");
  if (!(settings_.warp_slew > 0 && settings_.warp_slew <= 10))
    fail("steer settings", "warp_slew must be within (0, 10] strides");
  if (!(settings_.warp_pivot >= 0 && settings_.warp_pivot <= 10))
    fail("steer settings", "warp_pivot must be within 0..10 s");
  J_ = m.skeleton()->size();
  body_root_ = m.body_root();
  up_ = up_vector(m.skeleton()->up());
  fwd_ = forward_vector(m.skeleton()->up());
  left_ = up_.cross(fwd_);
  declared_ = Eigen::VectorXd::Zero(m.dimension() - 2);
  for (int i = 0; i < m.samples(); ++i) {
    mean_d_ += m.controls().row(i).head<2>().norm() / m.samples();
    mean_c_ += m.controls().row(i).transpose().head<2>() / m.samples();
    declared_ += m.controls().row(i).transpose().tail(m.dimension() - 2) / m.samples();
  }
  root_q_ = Eigen::VectorXd::Zero(3);

  const auto J = static_cast<std::size_t>(J_);
  for (auto* v : {&lt_, &lt_b_, &lt_c_, &gp_, &gp_out_}) v->assign(J, Vec3(0, 0, 0));
  for (auto* v : {&lr_, &lr_b_, &lr_c_, &gr_}) v->assign(J, Quat::Identity());
  for (int k = 0; k < 3; ++k) {
    auto w = std::make_unique<Window>(model_);
    for (int s = 0; s < 2; ++s)
      w->clt[s].assign(J, Vec3(0, 0, 0)), w->clr[s].assign(J, Quat::Identity());
    windows_.push_back(std::move(w));
  }
  // The static transform above the body root (the reference's frame 0, as Synthesizer copies it).
  sample_pose(m.reference_motion(), 0, lt_.data(), lr_.data());
  forward_kinematics(*m.skeleton(), lt_.data(), lr_.data(), gp_.data(), gr_.data());
  const int parent = m.skeleton()->parent(body_root_);
  if (parent >= 0)
    parent_r_ = gr_[static_cast<std::size_t>(parent)],
    parent_t_ = gp_[static_cast<std::size_t>(parent)];

  if (settings_.foot_lock)
    if (auto f = align::guess_feet(*m.skeleton())) {
      const align::ContactSettings cs = align::ContactSettings{}.resolved(*m.skeleton());
      contact_height_ = *cs.height;
      contact_speed_ = *cs.speed;
      hysteresis_ = cs.hysteresis;
      const Motion& ref = m.reference_motion();
      const Eigen::MatrixXd p = joint_positions(ref);
      lock_ = true;
      for (int side = 0; side < 2; ++side) {
        Foot& foot = feet_[static_cast<std::size_t>(side)];
        foot.ankle = side == 0 ? f->left : f->right;
        foot.knee = m.skeleton()->parent(foot.ankle);
        foot.hip = foot.knee >= 0 ? m.skeleton()->parent(foot.knee) : -1;
        foot.toe = align::toe_of(*m.skeleton(), foot.ankle);
        if (foot.hip < 0) lock_ = false;
        foot.ankle_low = foot.toe_low = INFINITY;
        for (int fr = 0; fr < ref.frames; ++fr) {
          foot.ankle_low =
              std::min(foot.ankle_low, p.block<1, 3>(fr, 3 * foot.ankle).dot(up_.transpose()));
          if (foot.toe >= 0)
            foot.toe_low =
                std::min(foot.toe_low, p.block<1, 3>(fr, 3 * foot.toe).dot(up_.transpose()));
        }
      }
    }
  frame_.joints = J_;
  frame_.rotations = lr_.data();
  frame_.translations = lt_.data();
  frame_.positions = settings_.positions ? gp_out_.data() : nullptr;
  reset(settings_.start, control);
}

Steer::~Steer() = default;

Eigen::Vector2d Steer::floor_of(const Vec3& p) const {
  return model_->skeleton()->up() == UpAxis::Y ? Eigen::Vector2d(p.x(), p.z())
                                               : Eigen::Vector2d(p.x(), p.y());
}
Vec3 Steer::to3(const Eigen::Vector2d& f) const {
  return model_->skeleton()->up() == UpAxis::Y ? Vec3(f[0], 0, f[1]) : Vec3(f[0], f[1], 0);
}
double Steer::floor_heading(const Eigen::Vector2d& d) const {
  const Vec3 v = to3(d);
  return std::atan2(v.dot(left_), v.dot(fwd_));
}

void Steer::check(const SteerControl& c) const {
  if (!std::isfinite(c.a) || !std::isfinite(c.b)) {
    const char* names[3][2] = {{"forward", "left"}, {"heading", "speed"}, {"target x", "target y"}};
    const auto k = static_cast<int>(c.kind);
    fail("steer control",
         std::string(names[k][0]) + " = " + shortest(c.a) + ", " + names[k][1] + " = " +
             shortest(c.b) + " is not finite",
         "pass finite numbers; the controller kept its state");
  }
  if (std::abs(c.a) > 1e9 || std::abs(c.b) > 1e9)
    fail("steer control", "beyond +-1e9", "the controller kept its state");
}

Eigen::Vector2d Steer::map_control(const SteerControl& control, const align::FloorPlacement& f,
                                   bool* clamped, bool* extrapolated) const {
  const Model& m = *model_;
  Eigen::Vector2d c(0, 0);
  switch (control.kind) {
    case SteerControl::Kind::Axes:
      c = Eigen::Vector2d(control.a, control.b);
      if (c.isZero()) c = mean_c_;
      break;
    case SteerControl::Kind::HeadingSpeed: {
      // The window turns by twice its chord's angle (a circular arc): half the requested turn.
      const double psi = wrap(control.a - f.heading) / 2;
      // Two strides at the requested speed, for the reference's window duration.
      const double d = std::abs(control.b) * (m.frames() - 1) * m.frame_time();
      c = d * Eigen::Vector2d(std::cos(psi), std::sin(psi));
      break;
    }
    case SteerControl::Kind::Target: {
      const Vec3 d3 = to3(Eigen::Vector2d(control.a, control.b) - f.floor);
      const Quat q = yaw_rotation(f.heading, up_);
      const Eigen::Vector2d local(d3.dot(q * fwd_), d3.dot(q * left_));
      if (local.norm() <= mean_d_) {
        c = local;  // the window ends at the target
      } else {      // far: head for it at the samples' mean displacement
        const double psi = std::atan2(local[1], local[0]) / 2;
        c = mean_d_ * Eigen::Vector2d(std::cos(psi), std::sin(psi));
      }
      break;
    }
  }
  bool cut = false, out = false;
  for (int d = 0; d < 2; ++d) {
    const double lo = m.lower()[d], hi = m.upper()[d];
    const double widen = settings_.extrapolate ? settings_.extrapolation * (hi - lo) : 0;
    const double v = std::clamp(c[d], lo - widen, hi + widen);
    if (std::abs(v - c[d]) > 1e-9) cut = true;
    if (v < lo - 1e-9 || v > hi + 1e-9) out = true;
    c[d] = v;
  }
  if (clamped) *clamped = cut;
  if (extrapolated) *extrapolated = out;
  return c;
}

void Steer::full_control(const Eigen::Vector2d& c, Eigen::VectorXd& out) const {
  out.head<2>() = c;
  out.tail(declared_.size()) = declared_;
}

void Steer::start_window(Window& w, const Eigen::Vector2d& c, const align::FloorPlacement& f) {
  full_control(c, w.c);
  w.synth.set_control(w.c);
  w.cache_t[0] = w.cache_t[1] = -1;
  place_window(w, f);
  w.rho = w.synth.reliability();
}

void Steer::place_window(Window& w, const align::FloorPlacement& f) {
  w.L = std::max(1, w.synth.output_frames() - 1);
  w.P = w.L / K_;
  w.has_end = false;
  w.frame = f;
  w.heading = 0;
  w.yaw = yaw_rotation(0, up_);
  w.shift.setZero();
  // Its canonical facing heading (align/facing.hpp): the body root's travel over the first stride.
  const Vec3 p0 = body_root_at(w, 0), p1 = body_root_at(w, 1);
  const Eigen::Vector2d d = floor_of(p1) - floor_of(p0);
  double h0 = 0;
  if (d.norm() > align::kMinTravel * std::abs(p0.dot(up_))) {
    h0 = floor_heading(d);
  } else {
    sample(w, 0, lt_c_.data(), lr_c_.data());
    h0 = align::heading_of(parent_r_ * lr_c_[static_cast<std::size_t>(body_root_)], up_);
  }
  w.heading = f.heading - h0;
  w.yaw = yaw_rotation(w.heading, up_);
  const Vec3 r0 = w.yaw * p0;
  w.shift = f.floor - floor_of(r0);
}

// The aligned frames t0 <= t1 around a window's phase u and the weight a of t1 (its output time
// u * P, through the window's time warp).
struct Steer::Bracket {
  int t0, t1;
  double a;
};

Steer::Bracket Steer::bracket(const Window& w, double u) const {
  const int T = model_->frames();
  const double t = w.synth.aligned_time(std::clamp(u * w.P, 0.0, w.L));
  const int t0 = std::clamp(static_cast<int>(std::floor(t)), 0, T - 1);
  return {t0, std::min(t0 + 1, T - 1), t - t0};
}

void Steer::sample(Window& w, double u, Vec3* lt, Quat* lr) {
  const auto [t0, t1, a] = bracket(w, u);
  auto slot = [&](int tt) {
    for (int s = 0; s < 2; ++s)
      if (w.cache_t[s] == tt) {
        w.next = 1 - s;  // the other slot is the one to reuse: t0 survives t1's fill
        return s;
      }
    const int s = w.next;
    w.next = 1 - w.next;
    w.synth.aligned_pose(tt, w.clt[s].data(), w.clr[s].data());
    w.cache_t[s] = tt;
    return s;
  };
  const int s0 = slot(t0);
  const int s1 = t1 != t0 && a > 1e-12 ? slot(t1) : s0;
  const auto br = static_cast<std::size_t>(body_root_);
  for (std::size_t j = 0; j < static_cast<std::size_t>(J_); ++j)
    lt[j] = (1 - a) * w.clt[s0][j] + a * w.clt[s1][j];
  if (s0 == s1)
    std::copy(w.clr[s0].begin(), w.clr[s0].end(), lr);
  else
    slerp_batch(w.clr[s0].data(), w.clr[s1].data(), a, J_, lr);
  // Placement of the body root (its parent is static): world = yaw * canonical + shift.
  const Quat& yaw = w.yaw;
  const Quat gr = yaw * (parent_r_ * lr[br]);
  const Vec3 gp = yaw * (parent_r_ * lt[br] + parent_t_) + to3(w.shift);
  lr[br] = (parent_r_.conjugate() * gr).normalized();
  lt[br] = parent_r_.conjugate() * (gp - parent_t_);
}

Vec3 Steer::body_root_at(Window& w, double u) {
  // The body root's global position from the root state's floor and height channels alone (the
  // pose vector's first three), at the two aligned frames around u, placed as sample places it.
  const auto [t0, t1, a] = bracket(w, u);
  auto at = [&](int tt) {
    w.synth.pose_channels(tt, PoseLayout::kFloor0, 3, root_q_);
    const double f0 = root_q_[PoseLayout::kFloor0], f1 = root_q_[PoseLayout::kFloor1];
    const double h = root_q_[PoseLayout::kHeight];
    return model_->skeleton()->up() == UpAxis::Y ? Vec3(f0, h, f1) : Vec3(f0, f1, h);
  };
  Vec3 p = at(t0);
  if (t1 != t0 && a > 1e-12) p = (1 - a) * p + a * at(t1);
  return w.yaw * p + to3(w.shift);
}

align::FloorPlacement Steer::last_stride_frame(Window& w) {
  if (w.has_end) return w.end;
  const Vec3 pa = body_root_at(w, K_ - 1), pb = body_root_at(w, K_);
  align::FloorPlacement f;
  f.floor = floor_of(pa);
  const Eigen::Vector2d d = floor_of(pb) - f.floor;
  if (d.norm() > align::kMinTravel * std::abs(pa.dot(up_))) {
    f.heading = floor_heading(d);
  } else {
    sample(w, K_ - 1, lt_c_.data(), lr_c_.data());
    f.heading = align::heading_of(parent_r_ * lr_c_[static_cast<std::size_t>(body_root_)], up_);
  }
  w.end = f, w.has_end = true;
  return f;
}

void Steer::reset(const align::FloorPlacement& start, const SteerControl& control) {
  check(control);
  if (!start.floor.allFinite() || !std::isfinite(start.heading) ||
      start.floor.cwiseAbs().maxCoeff() > 1e9)
    fail("steer start", "not finite or beyond +-1e9");
  older_ = -1, fading_ = -1, newest_ = 0;
  u_ = 0, fade_v_ = 1, time_ = 0;
  warp_ = 0, warp_rate_ = 0, warp_budget_ = 0;
  warp_t_.setZero();
  pivot_set_ = false;
  job_.active = false;
  Window& w = *windows_[0];
  bool cut = false, out = false;
  start_window(w, map_control(control, start, &cut, &out), start);
  w.clamped = cut || declared_clamped_, w.extrapolated = out || declared_extrapolated_;
  for (Foot& f : feet_) {
    f.ankle_down = f.toe_down = false;
    f.planted = 0;
    f.offset.setZero();
    f.release.setZero();
    f.released = 1e9;
    f.yaw_offset = f.yaw_release = 0, f.yaw_released = 1e9, f.yaw_held = false;
    f.has_prev = false;
    f.planted_at = 0;
  }
  frame_.windows = 1;
  frame_.switched = true;
  compose();
  warp_pose();
  lock_feet(0);
}

align::FloorPlacement Steer::window_frame() const {
  return warped(windows_[static_cast<std::size_t>(newest_)]->frame);
}

align::FloorPlacement Steer::warped(const align::FloorPlacement& f) const {
  if (warp_ == 0 && warp_t_.isZero()) return f;
  align::FloorPlacement out;
  out.floor = floor_of(yaw_rotation(warp_, up_) * to3(f.floor)) + warp_t_;
  out.heading = wrap(f.heading + warp_);
  return out;
}
Eigen::Vector2d Steer::window_control() const {
  const Window& w = *windows_[static_cast<std::size_t>(newest_)];
  return {w.c[0], w.c[1]};
}
const Eigen::VectorXd& Steer::window_axes() const {
  return windows_[static_cast<std::size_t>(newest_)]->c;
}

void Steer::set_declared(std::span<const double> values) {
  const Model& m = *model_;
  const auto n = static_cast<std::size_t>(declared_.size());
  if (values.size() != n) {
    std::string names;
    for (int d = 2; d < m.dimension(); ++d) names += (d > 2 ? ", " : "") + m.axes()[d];
    fail("steer declared axes",
         std::to_string(values.size()) + " value(s) given, the model '" + printable(m.name()) +
             "' declares " + std::to_string(n) + (n ? " (" + names + ")" : std::string()),
         "the controller kept its state");
  }
  for (std::size_t k = 0; k < n; ++k)
    if (!std::isfinite(values[k]))
      fail("steer declared axes",
           "axis '" + printable(m.axes()[k + 2]) + "' = " + shortest(values[k]) + " is not finite",
           "pass finite numbers; the controller kept its state");
  bool cut = false, out = false;
  for (std::size_t k = 0; k < n; ++k) {
    const int d = static_cast<int>(k) + 2;
    const double lo = m.lower()[d], hi = m.upper()[d];
    const double widen = settings_.extrapolate ? settings_.extrapolation * (hi - lo) : 0;
    const double v = std::clamp(values[k], lo - widen, hi + widen);
    if (std::abs(v - values[k]) > 1e-9 * std::max(1.0, hi - lo)) cut = true;
    if (v < lo - 1e-9 * std::max(1.0, hi - lo) || v > hi + 1e-9 * std::max(1.0, hi - lo)) out = true;
    declared_[static_cast<Eigen::Index>(k)] = v;
  }
  declared_clamped_ = cut, declared_extrapolated_ = out;
}

double Steer::window_rho() const {
  return windows_[static_cast<std::size_t>(newest_)]->rho;
}

const SteerFrame& Steer::advance(double dt, const SteerControl& control) {
  check(control);
  if (!(dt >= 0 && dt <= 10))
    fail("steer advance", "dt = " + shortest(dt) + " s is not within 0..10");
  frame_.switched = false;
  const Model& m = *model_;
  const double ft = m.frame_time();
  double left = dt / ft;  // model frames to go
  const double range0 = m.upper()[0] - m.lower()[0], range1 = m.upper()[1] - m.lower()[1];
  // Orientation warp: a turn asked beyond what the next window takes is budgeted to the warp.
  plan_warp(control);
  while (left > 0) {
    const double step = std::min(left, 1.0);
    left -= step;
    Window& n = *windows_[static_cast<std::size_t>(newest_)];
    if (settings_.warp > 0) {
      // The budget spent at up to `warp` degrees per stride, the rate changing by at most that
      // over `warp_slew` strides, slowing down as the budget runs out.
      const double most = settings_.warp * M_PI / 180 / n.P;  // radians per model frame
      const double slew = most / (settings_.warp_slew * n.P);
      const double stop = std::sqrt(2 * slew * std::abs(warp_budget_));  // can still stop
      const double want = std::copysign(std::min(most, stop), warp_budget_);
      warp_rate_ += std::clamp(want - warp_rate_, -slew * step, slew * step);
      double turn = warp_rate_ * step;
      if (turn * warp_budget_ > 0 && std::abs(turn) > std::abs(warp_budget_)) turn = warp_budget_;
      if (turn != 0) {
        // Turned about the pivot (the planted foot): the pivot stays where it is.
        const Vec3 c = to3(pivot_);
        warp_t_ = floor_of(yaw_rotation(turn, up_) * (to3(warp_t_) - c) + c);
        warp_ += turn;
        warp_budget_ -= turn;

      }
    }
    double pn = n.P;
    if (fading_ >= 0)
      pn = (1 - fade_v_) * windows_[static_cast<std::size_t>(fading_)]->P + fade_v_ * n.P;
    double rate = 1 / pn;
    if (older_ >= 0) {
      const double w = smoothstep(u_);
      rate = (1 - w) / windows_[static_cast<std::size_t>(older_)]->P + w / pn;
    }
    u_ += step * rate;
    if (fading_ >= 0) {
      fade_v_ += step / (settings_.fade * pn);
      if (fade_v_ >= 1) fade_v_ = 1, fading_ = -1;
    }
    if (older_ >= 0 && u_ >= 1) older_ = -1;  // the blend is over
    // NextStride: the next window's control is taken `prepare` strides before the boundary and its
    // synthesis spread over the steps until then, in proportion to the phase gone.
    if (!job_.active && settings_.policy == SteerSwitch::NextStride && settings_.prepare > 0 &&
        u_ >= K_ - 1 - settings_.prepare)
      begin_job(control);
    if (u_ >= K_ - 1) {
      // A stride completed: the newest window's last stride begins; the next window starts there
      // (for the control taken `prepare` strides ago, or of this moment).
      if (fading_ >= 0) fading_ = -1, fade_v_ = 1;
      if (!job_.active) begin_job(control);
      finish_job();
    } else if (job_.active) {
      const double span = K_ - 1 - job_.take_u;
      const double gone = span > 1e-9 ? std::clamp((u_ - job_.take_u) / span, 0.0, 1.0) : 1.0;
      work_job(static_cast<int>(std::ceil(gone * job_units())));
    } else if (settings_.policy == SteerSwitch::Resynthesize && fading_ < 0) {
      // A new control in mid-stride: the incoming window again for it, in the same frame and
      // phase, cross-faded in.
      bool cut = false, out = false;
      const Eigen::Vector2d c = map_control(control, planned(n.frame), &cut, &out);
      if (std::abs(c[0] - n.c[0]) > settings_.resynthesize_threshold * range0 ||
          std::abs(c[1] - n.c[1]) > settings_.resynthesize_threshold * range1) {
        int spare = 0;
        while (spare == newest_ || spare == older_) ++spare;
        Window& w = *windows_[static_cast<std::size_t>(spare)];
        start_window(w, c, n.frame);
        w.clamped = cut, w.extrapolated = out;
        fading_ = newest_;
        newest_ = spare;
        fade_v_ = 0;
        ++frame_.windows;
        frame_.switched = true;
      }
    }
  }
  time_ += dt;
  compose();
  warp_pose();
  lock_feet(dt);
  return frame_;
}

void Steer::plan_warp(const SteerControl& control) {
  if (settings_.warp <= 0) return;
  if (control.kind == SteerControl::Kind::Axes) {  // the model's own axes: walked as asked
    warp_budget_ = 0;
    return;
  }
  // Where the walk is headed: the next window's control frame (the newest window's last stride),
  // or, when its control is taken, that window's own last stride (a window on a circular arc
  // turning twice its chord's angle psi: psi (2K - 1) / K beyond its frame), in the world.
  Window& n = *windows_[static_cast<std::size_t>(newest_)];
  align::FloorPlacement end;
  if (job_.active) {
    const Window& w = *windows_[static_cast<std::size_t>(job_.slot)];
    end = warped(job_.frame);
    end.heading += std::atan2(w.c[1], w.c[0]) * (2 * K_ - 1) / K_;
  } else {
    end = warped(last_stride_frame(n));
  }
  double want = 0;
  if (control.kind == SteerControl::Kind::HeadingSpeed) {
    want = control.a;
  } else {
    // A target near enough for a window to end at is the windows' to reach.
    const Eigen::Vector2d d = Eigen::Vector2d(control.a, control.b) - end.floor;
    if (d.norm() <= mean_d_) return;
    want = floor_heading(d);
  }
  const double rest = wrap(want - (end.heading + warp_budget_));
  const double take = settings_.warp_beyond * M_PI / 180;
  if (std::abs(rest) > take) warp_budget_ += std::copysign(std::abs(rest) - take, rest);
}

align::FloorPlacement Steer::planned(const align::FloorPlacement& f) const {
  align::FloorPlacement out = warped(f);
  out.heading = wrap(out.heading + warp_budget_);
  return out;
}

void Steer::warp_pose() {
  frame_.warp = warp_;
  if (warp_ == 0 && warp_t_.isZero()) return;
  const auto br = static_cast<std::size_t>(body_root_);
  const Quat yaw = yaw_rotation(warp_, up_);
  const Quat gr = yaw * (parent_r_ * lr_[br]);
  const Vec3 gp = yaw * (parent_r_ * lt_[br] + parent_t_) + to3(warp_t_);
  lr_[br] = (parent_r_.conjugate() * gr).normalized();
  lt_[br] = parent_r_.conjugate() * (gp - parent_t_);
}

int Steer::job_units() const { return 2 * model_->frames() - 1 + 2 * kPoseUnits; }

void Steer::begin_job(const SteerControl& control) {
  Window& n = *windows_[static_cast<std::size_t>(newest_)];
  job_.slot = (newest_ + 1) % 3;  // neither the newest nor the older (NextStride never fades)
  Window& w = *windows_[static_cast<std::size_t>(job_.slot)];
  job_.frame = last_stride_frame(n);
  bool cut = false, out = false;
  full_control(map_control(control, planned(job_.frame), &cut, &out), w.c);
  job_.clamped = cut || declared_clamped_;
  job_.extrapolated = out || declared_extrapolated_;
  w.synth.begin_control(w.c);
  w.cache_t[0] = w.cache_t[1] = -1;
  w.has_end = false;
  job_.take_u = u_;
  job_.done = 0;
  job_.var = job_.sill = 0;
  job_.active = true;
}

void Steer::work_job(int units) {
  // Units 0..T-2: the timing of aligned frames 1..T-1, then the timeline finished; units
  // T-1..2T-2: the reliability of aligned frames 0..T-1; the last two (kPoseUnits, each worth
  // several frames): its aligned poses 0 and 1 into its cache, the first it shows.
  const int T = model_->frames();
  units = std::min(units, job_units());
  if (units <= job_.done) return;
  Window& w = *windows_[static_cast<std::size_t>(job_.slot)];
  Synthesizer& s = w.synth;
  if (job_.done < T - 1) {
    const int to = std::min(units, T - 1);
    s.control_timing(job_.done + 1, to - job_.done);
    job_.done = to;
    if (job_.done == T - 1) s.finish_control();
  }
  if (units > job_.done && job_.done < 2 * T - 1) {
    const int to = std::min(units, 2 * T - 1);
    s.reliability_sums(job_.done - (T - 1), to - job_.done, job_.var, job_.sill);
    job_.done = to;
  }
  // The poses: one per kPoseUnits units.
  const int base = 2 * T - 1;
  for (int k = 0; k < 2; ++k)
    if (units >= base + (k + 1) * kPoseUnits && job_.done < base + (k + 1) * kPoseUnits) {
      const int slot = w.next;
      w.next = 1 - w.next;
      s.aligned_pose(k, w.clt[slot].data(), w.clr[slot].data());
      w.cache_t[slot] = k;
      job_.done = base + (k + 1) * kPoseUnits;
    }
  job_.done = std::max(job_.done, units);
}

void Steer::finish_job() {
  work_job(job_units());
  Window& w = *windows_[static_cast<std::size_t>(job_.slot)];
  place_window(w, job_.frame);
  w.rho = Synthesizer::reliability_of(job_.var, job_.sill);
  w.clamped = job_.clamped, w.extrapolated = job_.extrapolated;
  job_.active = false;
  older_ = newest_;
  newest_ = job_.slot;
  u_ -= K_ - 1;
  ++frame_.windows;
  frame_.switched = true;
}

void Steer::compose() {
  const auto J = static_cast<std::size_t>(J_);
  Window& n = *windows_[static_cast<std::size_t>(newest_)];
  sample(n, u_, lt_.data(), lr_.data());
  double rho = n.rho;
  if (fading_ >= 0) {
    Window& o = *windows_[static_cast<std::size_t>(fading_)];
    sample(o, u_, lt_b_.data(), lr_b_.data());
    const double v = smoothstep(fade_v_);
    for (std::size_t j = 0; j < J; ++j) lt_[j] = (1 - v) * lt_b_[j] + v * lt_[j];
    slerp_batch(lr_b_.data(), lr_.data(), v, J_, lr_.data());
    rho = (1 - v) * o.rho + v * rho;
  }
  if (older_ >= 0) {
    Window& o = *windows_[static_cast<std::size_t>(older_)];
    sample(o, u_ + K_ - 1, lt_b_.data(), lr_b_.data());
    const double w = smoothstep(u_);
    for (std::size_t j = 0; j < J; ++j) lt_[j] = (1 - w) * lt_b_[j] + w * lt_[j];
    slerp_batch(lr_b_.data(), lr_.data(), w, J_, lr_.data());
    rho = (1 - w) * o.rho + w * rho;
  }
  for (std::size_t j = 0; j < J; ++j)
    if (!lt_[j].allFinite() || !lr_[j].coeffs().allFinite())
      steer_fault("model '" + printable(model_->name()) + "'",
                  "synthesized a non-finite pose while steering (joint '" +
                      printable(model_->skeleton()->joint(static_cast<int>(j)).name) + "')",
                  "its predictions overflow this far outside its samples, or the model is damaged");
  frame_.rho = rho;
  frame_.time = time_;
  frame_.phase = u_;
  frame_.blending = older_ >= 0;
  frame_.clamped = n.clamped;
  frame_.extrapolated = n.extrapolated;
}

void Steer::lock_feet(double dt) {
  const Skeleton& sk = *model_->skeleton();
  const auto br = static_cast<std::size_t>(body_root_);
  forward_kinematics(sk, lt_.data(), lr_.data(), gp_.data(), gr_.data());
  frame_.contact[0] = frame_.contact[1] = false;
  if (lock_) {
    bool moved = false;
    for (int side = 0; side < 2; ++side) {
      Foot& f = feet_[static_cast<std::size_t>(side)];
      const Vec3 pa = gp_[static_cast<std::size_t>(f.ankle)];
      const Vec3 pt = f.toe >= 0 ? gp_[static_cast<std::size_t>(f.toe)] : pa;
      if (dt > 0 && f.has_prev) {
        auto down = [&](const Vec3& p, const Vec3& prev, double low, bool was) {
          const double loose = was ? 1 + hysteresis_ : 1.0;
          const double h = p.dot(up_) - low;
          const double v = (floor_of(p) - floor_of(prev)).norm() / dt;
          return h < contact_height_ * loose && v < contact_speed_ * loose;
        };
        f.ankle_down = down(pa, f.prev_ankle, f.ankle_low, f.ankle_down);
        f.toe_down = f.toe >= 0 && down(pt, f.prev_toe, f.toe_low, f.toe_down);
      }
      f.prev_ankle = pa, f.prev_toe = pt, f.has_prev = true;
      // The part on the floor: the toe while it is down (the foot pivots on it), else the ankle.
      const int planted = f.toe_down ? 2 : (f.ankle_down ? 1 : 0);
      const Eigen::Vector2d raw = floor_of(planted == 2 ? pt : pa);
      if (planted != 0) {
        // A new hold starts where the (locked) point is now: nothing jumps.
        if (f.planted == 0) f.planted_at = time_;
        if (planted != f.planted) f.lock = raw + f.offset;
        f.offset = f.lock - raw;
        f.released = 0;
      } else {
        if (f.planted != 0) f.release = f.offset, f.released = 0;
        f.released += dt;
        const double k = settings_.lock_release > 0 ? f.released / settings_.lock_release : 1;
        f.offset = (1 - smoothstep(k)) * f.release;
      }
      f.planted = planted;
      frame_.contact[side] = planted != 0;
      // While the whole foot is down (toe and ankle), its yaw is held too, so that a turning blend
      // does not swing the ankle around the planted toe; eased out as the offset when the ankle
      // lifts.
      const auto c = static_cast<std::size_t>(f.ankle);
      const double raw_yaw = align::heading_of(gr_[c], up_);
      if (f.toe_down && f.ankle_down) {
        if (!f.yaw_held) f.yaw_hold = raw_yaw + f.yaw_offset, f.yaw_held = true;
        f.yaw_offset = wrap(f.yaw_hold - raw_yaw);
        f.yaw_released = 0;
      } else {
        if (f.yaw_held) f.yaw_release = f.yaw_offset, f.yaw_released = 0, f.yaw_held = false;
        f.yaw_released += dt;
        const double k = settings_.lock_release > 0 ? f.yaw_released / settings_.lock_release : 1;
        f.yaw_offset = (1 - smoothstep(k)) * f.yaw_release;
      }
      if (f.offset.squaredNorm() < 1e-18 && std::abs(f.yaw_offset) < 1e-12) continue;
      // Two-bone IK: the ankle to its raw position moved by the floor offset, turned by the yaw
      // offset about the planted point.
      const auto a = static_cast<std::size_t>(f.hip), b = static_cast<std::size_t>(f.knee);
      const Quat yaw_q = angle_axis(f.yaw_offset, up_);
      const Vec3 pivot = planted == 2 ? pt : pa;
      const Vec3 goal = pivot + to3(f.offset) + yaw_q * (pa - pivot);
      const Vec3 A = gp_[a], B = gp_[b], C = gp_[c];
      const double lab = (B - A).norm(), lcb = (B - C).norm();
      // A soft limit on the leg's extension (align/foot_lock.hpp's): beyond 0.97 of the leg (or
      // the blend's own stretch, when longer) the reach is approached exponentially, up to half
      // the room left, so a hold the hip cannot reach does not snap the knee straight.
      double lat = std::max((goal - A).norm(), std::abs(lab - lcb) + 1e-6);
      const double soft =
          std::max(0.97 * (lab + lcb), std::min((C - A).norm(), 0.999 * (lab + lcb)));
      const double room = 0.5 * (lab + lcb - soft);
      if (lat > soft) lat = room > 0 ? soft + room * (1 - std::exp(-(lat - soft) / room)) : soft;
      const double ac_ab_0 = safe_acos((C - A).normalized().dot((B - A).normalized()));
      const double ba_bc_0 = safe_acos((A - B).normalized().dot((C - B).normalized()));
      const double ac_at_0 = safe_acos((C - A).normalized().dot((goal - A).normalized()));
      const double ac_ab_1 = safe_acos((lcb * lcb - lab * lab - lat * lat) / (-2 * lab * lat));
      const double ba_bc_1 = safe_acos((lat * lat - lab * lab - lcb * lcb) / (-2 * lab * lcb));
      Vec3 axis0 = (C - A).cross(B - A);
      if (axis0.norm() < 1e-9) axis0 = gr_[b] * Vec3(1, 0, 0);
      axis0.normalize();
      Vec3 axis1 = (C - A).cross(goal - A);
      const Quat foot_gr = yaw_q * gr_[c];
      Quat ra = angle_axis(ac_ab_1 - ac_ab_0, gr_[a].conjugate() * axis0);
      if (axis1.norm() > 1e-12)
        ra = ra * angle_axis(ac_at_0, gr_[a].conjugate() * axis1.normalized());
      const Quat rb = angle_axis(ba_bc_1 - ba_bc_0, gr_[b].conjugate() * axis0);
      lr_[a] = (lr_[a] * ra).normalized();
      lr_[b] = (lr_[b] * rb).normalized();
      // The foot keeps its global orientation.
      const int pa_j = sk.parent(f.hip);
      const Quat hip_parent = pa_j >= 0 ? gr_[static_cast<std::size_t>(pa_j)] : Quat::Identity();
      const Quat knee_g = hip_parent * lr_[a] * lr_[b];
      lr_[c] = (knee_g.conjugate() * foot_gr).normalized();
      moved = true;
    }
    if (moved && settings_.positions)
      forward_kinematics(sk, lt_.data(), lr_.data(), gp_.data(), gr_.data());
  }
  // The warp's pivot: the hold of the foot planted last, else the body root; eased toward it over
  // `warp_pivot` seconds, as the centre of pressure passes from the trailing foot to the leading
  // one over the double support, so that the body's turning velocity does not jump when the next
  // foot lands.
  Eigen::Vector2d pivot = floor_of(gp_[br]);
  const Foot* last = nullptr;
  for (const Foot& f : feet_)
    if (lock_ && f.planted != 0 && (!last || f.planted_at > last->planted_at)) last = &f;
  if (last) pivot = last->lock;
  if (!pivot_set_)
    pivot_ = pivot, pivot_set_ = true;
  else
    pivot_ += (settings_.warp_pivot > 0 ? 1 - std::exp(-dt / settings_.warp_pivot) : 1.0) *
              (pivot - pivot_);
  if (settings_.positions) std::copy(gp_.begin(), gp_.end(), gp_out_.begin());
  frame_.root_position = parent_r_ * lt_[br] + parent_t_;
  frame_.root_rotation = (parent_r_ * lr_[br]).normalized();
}

}  // namespace gmi
