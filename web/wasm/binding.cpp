// The page's runtime (docs/serve.md, "The page"): gmi::runtime compiled to WebAssembly, bound to
// JavaScript with embind. One Runtime holds a model (loaded from the file's bytes) and a
// Synthesizer; synthesize() fills flat buffers (joint positions, local rotations, the root's
// translation, weights, the aligned frame of each output frame, foot contacts) that
// the page reads as typed arrays over the module's memory, never as JSON. No exception crosses
// into JavaScript: every call that can fail returns its one-line message ("" on success).

#include <emscripten/bind.h>
#include <emscripten/val.h>

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <exception>
#include <memory>
#include <new>
#include <optional>
#include <string>
#include <vector>

#include "gmi/align/contacts.hpp"
#include "gmi/bvh/document.hpp"
#include "gmi/core/error.hpp"
#include "gmi/runtime/expected_error.hpp"
#include "gmi/runtime/extract.hpp"
#include "gmi/runtime/model.hpp"
#include "gmi/runtime/reliability_grid.hpp"
#include "gmi/runtime/steer.hpp"
#include "gmi/runtime/synthesizer.hpp"
#include "gmi/motion/bvh_io.hpp"

namespace {

using emscripten::val;

// As gmi serve's API (server/limits.hpp, which the runtime does not link): a control may lie 5%
// of an axis's range outside the samples' bounds.
constexpr double kBoundsMargin = 0.05;

template <class T>
val view(const std::vector<T>& v) {
  return val(emscripten::typed_memory_view(v.size(), v.data()));
}

val strings(const std::vector<std::string>& v) {
  val a = val::array();
  for (const auto& s : v) a.call<void>("push", s);
  return a;
}

val numbers(const Eigen::Ref<const Eigen::VectorXd>& v) {
  val a = val::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.call<void>("push", v[i]);
  return a;
}

// Runs `body`, turning every exception into its message ("" when none).
template <class Body>
std::string guarded(Body&& body) {
  try {
    body();
    return {};
  } catch (const std::bad_alloc&) {
    return "out of memory";
  } catch (const std::exception& e) {
    return e.what();
  } catch (...) {
    return "unknown error";
  }
}

class Runtime {
 public:
  // Loads a model from the bytes of its file (`source` names it in messages).
  std::string open(const std::string& bytes, const std::string& source) {
    return guarded([&] {
      auto model = gmi::Model::deserialize(bytes, source);
      auto synth = std::make_unique<gmi::Synthesizer>(model);  // ModelFault here, not later
      model_ = std::move(model);
      synth_ = std::move(synth);
      frames_ = 0;
      motion_.reset();
    });
  }

  // The model's description (the fields of gmi serve's GET /api/model): read once per model.
  val info() const {
    val j = val::object();
    if (!model_) return val::null();
    const gmi::Model& m = *model_;
    j.set("name", m.name());
    j.set("mode", std::string(gmi::to_string(m.mode())));
    const bool spherical = m.shape().type == gmi::geostat::ModelType::spherical;
    j.set("shape", spherical ? "spherical" : "stable");
    j.set("p", spherical ? val::null() : val(m.shape().p));
    j.set("samples", m.samples());
    j.set("dimension", m.dimension());
    j.set("frames", m.frames());
    j.set("frame_time", m.frame_time());
    j.set("axes", strings(m.axes()));
    j.set("units", strings(m.units()));
    j.set("lower", numbers(m.lower()));
    j.set("upper", numbers(m.upper()));
    j.set("scales", numbers(m.scales()));
    j.set("reference", m.reference());
    // Gait windows of K strides (K >= 2: the walk mode can steer it), and how many of the first
    // axes the extractor measures (the axes after them are declared per clip, such as a style).
    j.set("gait_strides", m.extractor().gait_strides);
    j.set("measured_axes", m.extractor().kind == gmi::ExtractorKind::Explicit
                               ? m.dimension()
                               : std::min(m.dimension(), m.extractor().dimension()));
    val samples = val::array();
    for (int i = 0; i < m.samples(); ++i) {
      val s = val::object();
      s.set("name", m.sample_names()[static_cast<std::size_t>(i)]);
      s.set("control", numbers(m.controls().row(i).transpose()));
      samples.call<void>("push", s);
    }
    j.set("sample_list", samples);
    const gmi::Skeleton& sk = *m.skeleton();
    val joints = val::array();
    for (int i = 0; i < sk.size(); ++i) {
      val jo = val::object();
      jo.set("name", sk.joint(i).name);
      jo.set("parent", sk.parent(i));
      joints.call<void>("push", jo);
    }
    val skel = val::object();
    skel.set("joints", joints);
    skel.set("body_root", m.body_root());
    skel.set("up", sk.up() == gmi::UpAxis::Y ? "y" : "z");
    if (auto feet = gmi::align::guess_feet(sk)) {
      val f = val::object();
      f.set("left", feet->left);
      f.set("right", feet->right);
      skel.set("feet", f);
    } else {
      skel.set("feet", val::null());
    }
    j.set("skeleton", skel);
    return j;
  }

  // Synthesizes the motion for `control` (D numbers) into the buffers below.
  std::string synthesize(const val& control) {
    return guarded([&] {
      const Eigen::VectorXd c = checked(control);
      gmi::Motion motion = synth_->synthesize(c);
      const int F = motion.frames, J = motion.joints(), T = model_->frames(),
                N = model_->samples();
      const Eigen::MatrixXd p = gmi::joint_positions(motion);  // F x 3J, row-major order below
      if (!p.allFinite())
        throw gmi::Error("model: the synthesized joint positions are not finite numbers (the "
                         "model's coefficients overflow at this control; rebuild it)");
      positions_.resize(static_cast<std::size_t>(F) * 3 * J);
      for (int f = 0; f < F; ++f)
        for (int k = 0; k < 3 * J; ++k) positions_[static_cast<std::size_t>(f) * 3 * J + k] = p(f, k);
      rotations_.resize(static_cast<std::size_t>(F) * 4 * J);
      root_.resize(static_cast<std::size_t>(F) * 3);
      for (int f = 0; f < F; ++f) {
        for (int j = 0; j < J; ++j) {
          const gmi::Quat& q = motion.rotation(f, j);
          double* r = &rotations_[(static_cast<std::size_t>(f) * J + j) * 4];
          r[0] = q.x(), r[1] = q.y(), r[2] = q.z(), r[3] = q.w();
        }
        const gmi::Vec3& t = motion.translation(f, 0);
        for (int a = 0; a < 3; ++a) root_[static_cast<std::size_t>(f) * 3 + a] = t[a];
      }
      aligned_.resize(static_cast<std::size_t>(F));
      for (int f = 0; f < F; ++f)
        aligned_[static_cast<std::size_t>(f)] =
            std::clamp(static_cast<int>(std::lround(synth_->aligned_time(f))), 0, T - 1);
      for (auto& runs : contacts_) runs.clear();
      contact_joint_[0] = contact_joint_[1] = -1;
      if (auto feet = gmi::align::guess_feet(*motion.skeleton)) {
        contact_joint_[0] = feet->left;
        contact_joint_[1] = feet->right;
        for (int side = 0; side < 2; ++side)
          for (const auto& run : gmi::align::detect_contacts(motion, contact_joint_[side])) {
            contacts_[side].push_back(run.start);
            contacts_[side].push_back(run.end);
          }
      }
      target_.clear();
      if (const auto t = gmi::control_target(motion, model_->extractor(), model_->body_root(), c))
        target_ = {(*t)[0], (*t)[1], (*t)[2]};
      // rho of the whole motion; rho per frame (another T kriging products) only when asked.
      rho_ = synth_->reliability();
      weights_.resize(static_cast<std::size_t>(T) * N);
      for (int t = 0; t < T; ++t)
        synth_->weights(t, Eigen::Map<Eigen::VectorXd>(&weights_[static_cast<std::size_t>(t) * N], N));
      length_clamped_ = synth_->length_clamped();
      frames_ = F;
      motion_ = std::move(motion);
    });
  }

  // The last synthesized motion as BVH text (the samples' skeleton and channel layout).
  std::string bvh() const {
    return motion_ ? gmi::bvh::write(gmi::motion_to_bvh(*motion_)) : std::string();
  }

  // rho over a 64 x 64-style grid of two axes (gmi::interp::reliability_grid; here on one thread:
  // the module is built without pthreads).
  std::string grid(int axis_x, int axis_y, const val& fixed, int nx, int ny) {
    return guarded([&] {
      if (!model_) throw gmi::Error("no model is open");
      gmi::interp::GridSpec spec;
      spec.axis_x = axis_x;
      spec.axis_y = axis_y;
      spec.nx = nx;
      spec.ny = ny;
      spec.fixed = vector_of(fixed);
      const gmi::interp::ReliabilityGrid g = gmi::interp::reliability_grid(*model_, spec);
      grid_xs_.assign(g.xs.data(), g.xs.data() + g.xs.size());
      grid_ys_.assign(g.ys.data(), g.ys.data() + g.ys.size());
      grid_rho_.resize(static_cast<std::size_t>(g.rho.size()));
      for (Eigen::Index j = 0; j < g.rho.rows(); ++j)
        for (Eigen::Index i = 0; i < g.rho.cols(); ++i)
          grid_rho_[static_cast<std::size_t>(j * g.rho.cols() + i)] = g.rho(j, i);
    });
  }

  int frames() const { return frames_; }
  double frame_time() const { return motion_ ? motion_->frame_time : 0.0; }
  int joints() const { return model_ ? model_->skeleton()->size() : 0; }
  double rho() const { return rho_; }
  bool length_clamped() const { return length_clamped_; }
  double excess() const { return excess_; }
  int contact_joint(int side) const { return contact_joint_[side & 1]; }
  // Views over the module's memory: valid until the next call into the module (copy them).
  val positions() const { return view(positions_); }  // frames x joints x 3, global, file units
  val rotations() const { return view(rotations_); }  // frames x joints x 4, local (x, y, z, w)
  val root() const { return view(root_); }            // frames x 3, the root's local translation
  // Every joint's local translation of the last motion (frames x joints x 3, file units), filled
  // on this call: the page's character drives its bones with them (web/character.js).
  val translations() {
    const std::size_t n = motion_ ? motion_->translations.size() : 0;
    translations_.resize(3 * n);
    for (std::size_t i = 0; i < n; ++i)
      for (int a = 0; a < 3; ++a) translations_[3 * i + a] = motion_->translations[i][a];
    return view(translations_);
  }
  val aligned_frame() const { return view(aligned_); }      // frames
  // rho per aligned frame of the last synthesized control (computed on this call).
  val rho_per_frame() {
    rho_per_frame_.resize(model_ ? static_cast<std::size_t>(model_->frames()) : 0);
    if (synth_ && frames_ > 0)
      synth_->reliability_per_frame(
          Eigen::Map<Eigen::VectorXd>(rho_per_frame_.data(), model_->frames()));
    return view(rho_per_frame_);
  }
  // The expected error at the last synthesized control (runtime/expected_error.hpp, the model's
  // one ErrorModel: the first call calibrates it, N syntheses): {pose: [expected, lower, upper],
  // control: [...] or null, measure, coverage}, in file units (a control measure of "control":
  // the axes' units); null before a motion, without kriging (rbf, blend-space, trend) or when the
  // estimate fails. Call it right after synthesize (another synthesize moves the control).
  val expected_error() {
    if (!model_ || !synth_ || frames_ == 0) return val::null();
    const gmi::ErrorModel* em = nullptr;
    gmi::ExpectedError e;
    const std::string error = guarded([&] {
      em = &model_->error_model();
      if (em->available()) e = motion_ ? em->estimate(*synth_, *motion_) : em->estimate(*synth_);
    });
    if (!error.empty() || !em || !em->available()) return val::null();
    auto triple = [](const gmi::ErrorInterval& i) {
      val a = val::array();
      a.call<void>("push", i.expected);
      a.call<void>("push", i.lower);
      a.call<void>("push", i.upper);
      return a;
    };
    val j = val::object();
    j.set("pose", triple(e.pose));
    j.set("control", em->has_control() ? triple(e.control) : val::null());
    j.set("measure", em->control_measure());
    // The control error's part measured on the motion (null: none), and whether that is all of
    // it (the extractor sees the whole control).
    j.set("measured", std::isfinite(e.control_measured) ? val(e.control_measured) : val::null());
    j.set("measured_whole", em->has_control() && !em->has_unseen_control());
    j.set("coverage", em->coverage());
    return j;
  }
  val weights() const { return view(weights_); }  // aligned frames x samples
  val contacts(int side) const { return view(contacts_[side & 1]); }  // [start, end) pairs
  val target() const { return view(target_); }  // 3 numbers, or none
  val grid_xs() const { return view(grid_xs_); }
  val grid_ys() const { return view(grid_ys_); }
  val grid_rho() const { return view(grid_rho_); }  // ny x nx
  // The open model (null when none): the walk mode's controller is created over it.
  const std::shared_ptr<const gmi::Model>& model() const { return model_; }

 private:
  Eigen::VectorXd vector_of(const val& a) const {
    const std::vector<double> v = emscripten::vecFromJSArray<double>(a);
    return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
  }
  // The control as the API checks it: D finite numbers, at most 5% of a range outside the bounds.
  Eigen::VectorXd checked(const val& control) {
    if (!model_) throw gmi::Error("no model is open");
    const Eigen::VectorXd c = vector_of(control);
    const double excess = model_->check_control(c);
    if (excess > kBoundsMargin)
      throw gmi::Error("control: outside the samples' bounds by " + std::to_string(excess * 100) +
                       "% of an axis's range (at most 5%)");
    excess_ = excess;
    return c;
  }

  std::shared_ptr<const gmi::Model> model_;
  std::unique_ptr<gmi::Synthesizer> synth_;
  std::optional<gmi::Motion> motion_;
  int frames_ = 0;
  double rho_ = 0, excess_ = 0;
  bool length_clamped_ = false;
  std::vector<double> positions_, rotations_, root_, rho_per_frame_, weights_, target_;
  std::vector<double> translations_;
  std::vector<int> aligned_;
  std::vector<int> contacts_[2];
  int contact_joint_[2] = {-1, -1};
  std::vector<double> grid_xs_, grid_ys_, grid_rho_;
};

// The page's walk mode (docs/serve.md, "Walk mode"): gmi::Steer, the live steering controller
// (docs/steer.md), over the model a Runtime has open. One advance per displayed frame; the pose
// (global joint positions, local rotations, the body root's global transform) and the frame's
// scalars are read as typed arrays over buffers sized once at create(). create() and reset()
// return their one-line message ("" on success), as Runtime's calls do; an advance returns true,
// or false with the message in message() (a bool crosses into JavaScript without the string a
// message would cost, so advancing allocates nothing on the module's heap). A failed call keeps
// the state as it was.
class Walk {
 public:
  // Creates the controller over `rt`'s model, starting at the floor point (x, y) (x, z for a
  // Y-up skeleton) facing `heading` (radians, counter-clockwise from above; 0 is the model's
  // forward), its first window for the axes (forward, left) (0, 0: the samples' mean
  // displacement). Refused by name for a model without gait windows ("steer: model 'reach' has
  // no gait windows").
  std::string create(const Runtime& rt, double x, double y, double heading, double forward,
                     double left) {
    return guarded([&] {
      if (!rt.model()) throw gmi::Error("no model is open");
      gmi::SteerSettings s;
      s.positions = true;
      s.start = start_of(x, y, heading);
      auto steer =
          std::make_unique<gmi::Steer>(rt.model(), s, gmi::SteerControl::axes(forward, left));
      const auto J = static_cast<std::size_t>(steer->frame().joints);
      positions_.assign(3 * J, 0.0);
      rotations_.assign(4 * J, 0.0);
      translations_.assign(3 * J, 0.0);
      steer_ = std::move(steer);
      copy_frame();
    });
  }
  // Starts over at (x, y) facing `heading`, the first window for the axes (forward, left).
  std::string reset(double x, double y, double heading, double forward, double left) {
    return guarded([&] {
      if (!steer_) throw gmi::Error("walk: no controller (create it first)");
      steer_->reset(start_of(x, y, heading), gmi::SteerControl::axes(forward, left));
      copy_frame();
    });
  }
  // One step of dt seconds (0..10) toward the floor point (x, y), under a heading (radians) and a
  // speed (file units per second), or under the model's axes (forward, left; 0, 0 the mean).
  bool advance_target(double dt, double x, double y) {
    return advance(dt, gmi::SteerControl::target(x, y));
  }
  bool advance_heading_speed(double dt, double heading, double speed) {
    return advance(dt, gmi::SteerControl::heading_speed(heading, speed));
  }
  bool advance_axes(double dt, double forward, double left) {
    return advance(dt, gmi::SteerControl::axes(forward, left));
  }
  // Why the last advance failed ("" after one that did not).
  std::string message() const { return message_; }

  int joints() const { return steer_ ? steer_->frame().joints : 0; }
  // Views over the module's memory, valid until the next call into the module.
  val positions() const { return view(positions_); }  // joints x 3, global, file units
  val rotations() const { return view(rotations_); }  // joints x 4, local (x, y, z, w)
  val translations() const { return view(translations_); }  // joints x 3, local, file units
  // The declared axes' values (a style such as energy) for the windows synthesized from now on
  // (gmi::Steer::set_declared: clamped to the samples' bounds, flagged). "" or the message (a
  // wrong count, a value that is not finite; the state is kept).
  std::string set_declared(const val& values) {
    return guarded([&] {
      if (!steer_) throw gmi::Error("walk: no controller (create it first)");
      declared_ = emscripten::vecFromJSArray<double>(values);
      steer_->set_declared(declared_);
    });
  }
  val root() const { return val(emscripten::typed_memory_view(root_.size(), root_.data())); }
  // The frame's 12 scalars, in this order: rho, time (s since reset), phase (strides), the flags
  // clamped, extrapolated, switched, blending, left contact, right contact (0 or 1), the windows
  // synthesized since reset, and the newest window's control (forward, left; axes' units).
  val frame() const { return val(emscripten::typed_memory_view(frame_.size(), frame_.data())); }

 private:
  static gmi::align::FloorPlacement start_of(double x, double y, double heading) {
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(heading))
      throw gmi::Error("walk: the start is not finite");
    gmi::align::FloorPlacement p;
    p.floor = Eigen::Vector2d(x, y);
    p.heading = std::remainder(heading, 2 * M_PI);
    return p;
  }
  bool advance(double dt, const gmi::SteerControl& c) {
    message_ = guarded([&] {  // "" on success: no allocation
      if (!steer_) throw gmi::Error("walk: no controller (create it first)");
      steer_->advance(dt, c);
      copy_frame();
    });
    return message_.empty();
  }
  void copy_frame() {
    const gmi::SteerFrame& f = steer_->frame();
    for (int j = 0; j < f.joints; ++j) {
      const auto k = static_cast<std::size_t>(j);
      for (int a = 0; a < 3; ++a) positions_[3 * k + a] = f.positions[j][a];
      const gmi::Quat& q = f.rotations[j];
      double* r = &rotations_[4 * k];
      r[0] = q.x(), r[1] = q.y(), r[2] = q.z(), r[3] = q.w();
      for (int a = 0; a < 3; ++a) translations_[3 * k + a] = f.translations[j][a];
    }
    for (int a = 0; a < 3; ++a) root_[static_cast<std::size_t>(a)] = f.root_position[a];
    root_[3] = f.root_rotation.x(), root_[4] = f.root_rotation.y(), root_[5] = f.root_rotation.z(),
    root_[6] = f.root_rotation.w();
    const Eigen::Vector2d wc = steer_->window_control();
    const auto flag = [](bool on) { return on ? 1.0 : 0.0; };
    frame_ = {f.rho, f.time, f.phase, flag(f.clamped), flag(f.extrapolated), flag(f.switched),
              flag(f.blending), flag(f.contact[0]), flag(f.contact[1]),
              static_cast<double>(f.windows), wc[0], wc[1]};
  }

  std::unique_ptr<gmi::Steer> steer_;
  std::string message_;
  std::vector<double> positions_, rotations_, translations_, declared_;
  std::array<double, 7> root_{};  // position x y z, rotation x y z w
  std::array<double, 12> frame_{};
};

}  // namespace

EMSCRIPTEN_BINDINGS(gmi_walk) {
  emscripten::class_<Walk>("Walk")
      .constructor<>()
      .function("create", &Walk::create)
      .function("reset", &Walk::reset)
      .function("advanceTarget", &Walk::advance_target)
      .function("advanceHeadingSpeed", &Walk::advance_heading_speed)
      .function("advanceAxes", &Walk::advance_axes)
      .function("message", &Walk::message)
      .function("joints", &Walk::joints)
      .function("positions", &Walk::positions)
      .function("rotations", &Walk::rotations)
      .function("root", &Walk::root)
      .function("translations", &Walk::translations)
      .function("setDeclared", &Walk::set_declared)
      .function("frame", &Walk::frame);
}

EMSCRIPTEN_BINDINGS(gmi_runtime) {
  emscripten::class_<Runtime>("Runtime")
      .constructor<>()
      .function("open", &Runtime::open)
      .function("info", &Runtime::info)
      .function("synthesize", &Runtime::synthesize)
      .function("bvh", &Runtime::bvh)
      .function("grid", &Runtime::grid)
      .function("frames", &Runtime::frames)
      .function("frameTime", &Runtime::frame_time)
      .function("joints", &Runtime::joints)
      .function("rho", &Runtime::rho)
      .function("lengthClamped", &Runtime::length_clamped)
      .function("excess", &Runtime::excess)
      .function("contactJoint", &Runtime::contact_joint)
      .function("positions", &Runtime::positions)
      .function("rotations", &Runtime::rotations)
      .function("root", &Runtime::root)
      .function("translations", &Runtime::translations)
      .function("alignedFrame", &Runtime::aligned_frame)
      .function("rhoPerFrame", &Runtime::rho_per_frame)
      .function("weights", &Runtime::weights)
      .function("expectedError", &Runtime::expected_error)
      .function("contacts", &Runtime::contacts)
      .function("target", &Runtime::target)
      .function("gridXs", &Runtime::grid_xs)
      .function("gridYs", &Runtime::grid_ys)
      .function("gridRho", &Runtime::grid_rho);
}
