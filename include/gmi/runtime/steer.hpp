#pragma once
// Steer: a live controller over a gait model for game loops (docs/steer.md). Every frame the game
// calls advance(dt, control); the controller returns the pose for the new time. It walks the way
// gmi chain does (docs/chain.md), online: the model's two-stride windows (K strides each) overlap
// by one stride; when a stride completes, the next window is synthesized for the control of that
// moment, placed at the current window's last stride (its body root's floor position at stride
// boundary K - 1 and the direction of its floor travel over that stride) and blended in phase with
// smoothstep weights over the stride the two share, the gait phase advancing at the blended rate.
// The planted foot is held online (contacts detected on the blended pose as it streams, the leg
// placed by two-bone IK while the foot is down, released with an ease-out).
//
// Controls: the model's own axes (the window's (forward, left) displacement in its facing frame),
// a heading and a speed, or a target point on the floor, mapped onto the axes when a window is
// synthesized (docs/steer.md says how), clamped to the samples' bounds (flagged) unless
// extrapolation is asked for. A control changed in mid-stride takes effect at the next stride
// boundary (SteerSwitch::NextStride, the default: within one stride, and a control that swings
// cannot make the motion jitter), or at once by re-synthesizing the incoming window with its phase
// held and cross-fading to it (SteerSwitch::Resynthesize); docs/steer.md has both measured.
//
// Orientation warp: a heading (or a far target) asked beyond what the next window turns is turned
// by rotating the whole body about the planted foot, rate-limited (SteerSettings::warp), so that a
// sudden turn does not wait for the windows, which the samples limit to a chord's angle per stride.
//
// Declared axes: a model whose axes are the two-axis root displacement followed by declared ones
// (a style such as energy, docs/manifest-reference.toml) is steered with the declared axes' values
// set by set_declared (the samples' mean until then), used by every window synthesized from then on.
//
// Cost: the next window's synthesis is spread over the frames before its stride boundary (its
// control is taken SteerSettings::prepare strides before the boundary; a piece of its timeline and
// reliability per advance), so no single advance synthesizes a whole window.
//
// Once constructed, advance() allocates nothing (tests/interp/steer_test.cpp counts) and is
// deterministic for the same inputs. One Steer per character and thread.

#include <array>
#include <memory>
#include <span>
#include <vector>

#include "gmi/align/root.hpp"
#include "gmi/runtime/model.hpp"
#include "gmi/runtime/synthesizer.hpp"

namespace gmi {

struct SteerControl {
  enum class Kind {
    Axes,          // a, b: the model's axes (forward, left), its units
    HeadingSpeed,  // a: the heading to walk (radians, counter-clockwise from above, world);
                   // b: the speed, file units per second
    Target         // a, b: a floor point (x, z for a Y-up skeleton, x, y for Z-up), file units
  };
  Kind kind = Kind::Axes;
  double a = 0, b = 0;
  static SteerControl axes(double forward, double left) { return {Kind::Axes, forward, left}; }
  static SteerControl heading_speed(double heading, double speed) {
    return {Kind::HeadingSpeed, heading, speed};
  }
  static SteerControl target(double x, double y) { return {Kind::Target, x, y}; }
};

enum class SteerSwitch {
  NextStride,   // a new control is taken at the next stride boundary (default)
  Resynthesize  // at once: the incoming window re-synthesized, phase held, cross-faded
};

struct SteerSettings {
  align::FloorPlacement start;  // the first window's control frame (floor position, heading)
  SteerSwitch policy = SteerSwitch::NextStride;
  bool foot_lock = true;  // hold the planted foot (when the skeleton's feet can be named)
  // Mapped controls outside the samples' bounds: clamped to them (false, default; flagged), or
  // used out to `extrapolation` of each axis's range beyond them (true).
  bool extrapolate = false;
  double extrapolation = 0.25;
  bool positions = false;  // also compute every joint's global position per frame
  // Resynthesize: a new version of the incoming window when its mapped control moved by more
  // than this fraction of an axis's range; the cross-fade lasts `fade` strides.
  double resynthesize_threshold = 0.02;
  double fade = 0.25;
  // Ease-out of a released foot lock, seconds (default 0.3: at 0.133, the offline lock's 4
  // frames, the knee's acceleration at a release reached 1.8 times the captured walks' largest
  // on the jumping-target script; docs/steer.md).
  double lock_release = 0.3;
  // NextStride: the next window's control is taken this many strides before its stride boundary
  // and its synthesis spread over the advances until then (0: all of it at the boundary, in one
  // advance). Within [0, 1). Resynthesize synthesizes at the boundary.
  double prepare = 0.25;
  // Orientation warping (heading and target controls): of a turn asked, the next window takes up
  // to `warp_beyond` degrees; the rest is turned by the warp, the whole body turned beyond what
  // the blend gives, at most `warp` degrees per stride (its rate changing by that over
  // `warp_slew` strides), pivoting about the planted foot so that it does not slide
  // (docs/steer.md, "Turning faster"). warp 0: off.
  double warp = 90;
  double warp_beyond = 10;
  double warp_slew = 0.25;
  // ... the pivot eased from foot to foot over this many seconds (the double support's time).
  double warp_pivot = 0.18;
};

// What advance() returns: views into the controller's buffers, valid until its next call.
struct SteerFrame {
  int joints = 0;
  const Quat* rotations = nullptr;     // local rotations, joints entries
  const Vec3* translations = nullptr;  // local translations, joints entries
  const Vec3* positions = nullptr;     // global positions (SteerSettings::positions), else null
  Vec3 root_position{0, 0, 0};         // the body root's global transform
  Quat root_rotation = Quat::Identity();
  bool contact[2] = {false, false};  // left, right foot planted (foot locking on)
  double rho = 1;                    // the blended windows' reliability
  double time = 0;                   // seconds since reset
  double phase = 0;                  // gait phase of the newest window, strides (0..K)
  bool blending = false;             // two windows blended (the overlap)
  bool switched = false;             // a window was synthesized during this call
  bool clamped = false;              // the newest window's mapped control was clamped
  bool extrapolated = false;         // ... or lies outside the bounds (extrapolate)
  long windows = 0;                  // windows synthesized since reset
  double warp = 0;                   // the yaw the warp has added since reset, radians
};

class Steer {
 public:
  // Throws gmi::Error naming the model when it has no gait windows (gait_strides < 2), is not
  // controlled by its two-axis root displacement, or for settings out of range; `control` is the
  // first window's.
  Steer(std::shared_ptr<const Model> model, const SteerSettings& settings = {},
        const SteerControl& control = SteerControl::axes(0, 0));
  ~Steer();
  Steer(const Steer&) = delete;
  Steer& operator=(const Steer&) = delete;

  // Starts over at `start` with `control` (synthesizes the first window). A control of (0, 0)
  // axes means the samples' mean displacement. Throws gmi::Error for a non-finite control (the
  // state is kept).
  void reset(const align::FloorPlacement& start, const SteerControl& control);
  // Advances by dt seconds (0 <= dt <= 10, finite) under `control` and returns the new pose. No
  // allocation. Throws gmi::Error for a non-finite control or a bad dt, before anything changes.
  const SteerFrame& advance(double dt, const SteerControl& control);
  const SteerFrame& frame() const { return frame_; }

  const Model& model() const { return *model_; }
  const SteerSettings& settings() const { return settings_; }
  // The newest window: its control frame (in the world: the orientation warp applied), control
  // (axes' units), rho.
  align::FloorPlacement window_frame() const;
  Eigen::Vector2d window_control() const;
  // ... all its axes (the two displacement axes, then the declared ones).
  const Eigen::VectorXd& window_axes() const;
  double window_rho() const;

  // The declared axes (the model's axes after the two displacement axes; none for a 2-axis
  // model): their values for every window synthesized from now on, in the model's axis order.
  // Clamped to the samples' bounds (the window flagged clamped) unless extrapolating (then up to
  // `extrapolation` of the axis's range beyond them, flagged extrapolated). Throws gmi::Error naming
  // the axis for a non-finite value, or for a count other than declared_count(); the state is then
  // kept. No allocation.
  void set_declared(std::span<const double> values);
  int declared_count() const { return static_cast<int>(declared_.size()); }
  const Eigen::VectorXd& declared() const { return declared_; }
  // Maps a control onto the axes from a window frame (what a window synthesized there would be
  // asked); *clamped / *extrapolated receive the flags (may be null). No allocation.
  Eigen::Vector2d map_control(const SteerControl& control, const align::FloorPlacement& frame,
                              bool* clamped, bool* extrapolated) const;

 private:
  struct Window;
  void check(const SteerControl& control) const;
  void start_window(Window& w, const Eigen::Vector2d& c, const align::FloorPlacement& f);
  void place_window(Window& w, const align::FloorPlacement& f);
  void full_control(const Eigen::Vector2d& c, Eigen::VectorXd& out) const;
  // The next window's synthesis, spread over the advances before its stride boundary.
  void begin_job(const SteerControl& control);
  void work_job(int units);
  int job_units() const;
  static constexpr int kPoseUnits = 6;  // an aligned pose costs about six frames' timing
  void finish_job();
  struct Bracket;
  Bracket bracket(const Window& w, double u) const;
  void sample(Window& w, double u, Vec3* lt, Quat* lr);
  Vec3 body_root_at(Window& w, double u);
  align::FloorPlacement last_stride_frame(Window& w);
  void compose();
  void warp_pose();
  void plan_warp(const SteerControl& control);
  align::FloorPlacement warped(const align::FloorPlacement& f) const;
  align::FloorPlacement planned(const align::FloorPlacement& f) const;
  void lock_feet(double dt);
  Eigen::Vector2d floor_of(const Vec3& p) const;
  Vec3 to3(const Eigen::Vector2d& f) const;
  double floor_heading(const Eigen::Vector2d& d) const;

  std::shared_ptr<const Model> model_;
  SteerSettings settings_;
  int K_ = 2, J_ = 0, body_root_ = 0;
  Vec3 up_, fwd_, left_;
  Quat parent_r_ = Quat::Identity();  // global transform of the body root's parent (static)
  Vec3 parent_t_{0, 0, 0};
  double mean_d_ = 0;                             // the samples' mean window displacement
  Eigen::Vector2d mean_c_{0, 0};                  // and mean control
  Eigen::VectorXd declared_;                      // the declared axes' values (clamped)
  bool declared_clamped_ = false, declared_extrapolated_ = false;
  Eigen::VectorXd root_q_;                        // scratch: a root state's channels
  struct Job {
    bool active = false;
    int slot = 0;        // the window slot being synthesized
    double take_u = 0;   // the phase its control was taken at
    int done = 0;        // work units done: timing of frames 1..T-1, then T reliability frames
    double var = 0, sill = 0;
    align::FloorPlacement frame;
    bool clamped = false, extrapolated = false;
  };
  Job job_;
  std::vector<std::unique_ptr<Window>> windows_;  // 3 slots
  int older_ = -1, newest_ = 0, fading_ = -1;     // slot indices (-1: none)
  double u_ = 0;                                  // phase of the newest window, strides
  double fade_v_ = 1;                             // cross-fade weight of the newest (Resynthesize)
  double time_ = 0;
  // Orientation warp: world = yaw(warp_) * blended + warp_t_ (floor), turned about pivot_.
  double warp_ = 0, warp_rate_ = 0;  // radians, radians per model frame
  double warp_budget_ = 0;           // the warp still to turn, radians
  Eigen::Vector2d warp_t_{0, 0}, pivot_{0, 0};
  bool pivot_set_ = false;
  // Output and scratch poses (joints entries).
  std::vector<Vec3> lt_, lt_b_, lt_c_, gp_, gp_out_;
  std::vector<Quat> lr_, lr_b_, lr_c_, gr_;
  // Foot locking.
  struct Foot {
    int ankle = -1, toe = -1, knee = -1, hip = -1;
    double ankle_low = 0, toe_low = 0;  // lowest heights in the reference
    bool ankle_down = false, toe_down = false;
    int planted = 0;                // 0 none, 1 ankle, 2 toe
    Eigen::Vector2d lock{0, 0};     // floor point the planted point is held at
    Eigen::Vector2d offset{0, 0};   // applied floor offset of the ankle
    Eigen::Vector2d release{0, 0};  // offset when released
    double released = 1e9;          // seconds since release
    double yaw_hold = 0, yaw_offset = 0, yaw_release = 0;  // the whole foot's held yaw
    double yaw_released = 1e9;
    bool yaw_held = false;
    Vec3 prev_ankle{0, 0, 0}, prev_toe{0, 0, 0};
    bool has_prev = false;
    double planted_at = 0;  // when its current contact began (seconds since reset)
  };
  std::array<Foot, 2> feet_;
  bool lock_ = false;
  double contact_height_ = 8, contact_speed_ = 30, hysteresis_ = 0.25;
  SteerFrame frame_;
};

}  // namespace gmi
