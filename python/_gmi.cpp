// _gmi: gmi's Python bindings (pybind11), the compiled half of the package `gmi` (python/gmi;
// docs/python.md). Arrays in and out are numpy float64, C order; every gmi::Error becomes
// gmi.Error with gmi's one-line message (gmi.ModelFault for a model that cannot synthesize).
// Models are the runtime's immutable gmi::Model, shared by every Synthesizer (one per thread);
// work that takes time runs with the GIL released.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <memory>
#include <mutex>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include "gmi/align/contacts.hpp"
#include "gmi/align/root.hpp"
#include "gmi/core/error.hpp"
#include "gmi/core/progress.hpp"
#include "gmi/runtime/aim.hpp"
#include "gmi/interp/builder.hpp"
#include "gmi/interp/frame_variogram.hpp"
#include "gmi/interp/manifest.hpp"
#include "gmi/interp/sample_set.hpp"
#include "gmi/runtime/expected_error.hpp"
#include "gmi/runtime/synthesizer.hpp"
#include "gmi/motion/bvh_io.hpp"

namespace py = pybind11;

namespace gmi::python {
namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A new C-order float64 array of the given shape.
template <typename T = double>
py::array_t<T> new_array(std::vector<py::ssize_t> shape) {
  return py::array_t<T>(shape);
}

py::array_t<double> vector_array(const Eigen::VectorXd& v) {
  auto a = new_array({v.size()});
  std::copy(v.data(), v.data() + v.size(), a.mutable_data());
  return a;
}

py::array_t<double> matrix_array(const Eigen::MatrixXd& m) {
  auto a = new_array({m.rows(), m.cols()});
  auto r = a.mutable_unchecked<2>();
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j) r(i, j) = m(i, j);
  return a;
}

// A control vector (D entries) from anything numpy reads as one; `what` names it in errors.
Eigen::VectorXd control_of(const py::handle& obj, int dimension, const std::string& what) {
  Array a = Array::ensure(obj);
  if (!a) {
    PyErr_Clear();
    fail(what, "is not an array of numbers");
  }
  // The length is the model's to check (Model::check_control, Synthesizer::set_control: gmi's
  // own message).
  if (a.ndim() != 1)
    fail(what, "has shape " + py::str(py::cast(std::vector<py::ssize_t>(
                                  a.shape(), a.shape() + a.ndim()))).cast<std::string>() +
                   ", the model's control vectors have shape (" + std::to_string(dimension) + ",)",
         "one value per axis, in the axes' units");
  return Eigen::Map<const Eigen::VectorXd>(a.data(), a.shape(0));
}

// S x D controls (row-major in, Eigen's column-major out).
Eigen::MatrixXd controls_of(const py::handle& obj, int dimension, const std::string& what) {
  Array a = Array::ensure(obj);
  if (!a) {
    PyErr_Clear();
    fail(what, "is not an array of numbers");
  }
  if (a.ndim() != 2 || a.shape(1) != dimension)
    fail(what,
         "has shape " + py::str(py::cast(std::vector<py::ssize_t>(a.shape(), a.shape() + a.ndim())))
                            .cast<std::string>() +
             ", expected (S, " + std::to_string(dimension) + "): one control vector per row",
         "a single control: model.synthesize(c)");
  Eigen::MatrixXd m(a.shape(0), dimension);
  auto r = a.unchecked<2>();
  for (py::ssize_t i = 0; i < a.shape(0); ++i)
    for (int d = 0; d < dimension; ++d) m(i, d) = r(i, d);
  return m;
}

// ---------------------------------------------------------------- skeleton

struct PySkeleton {
  std::shared_ptr<const Skeleton> skeleton;
};

// The skeleton as a one-frame BVH at 17 digits (exact), for pickling.
std::string skeleton_text(const Skeleton& skeleton) {
  Motion rest = Motion::rest(std::make_shared<const Skeleton>(skeleton), 1, 1.0 / 30);
  return bvh::write(motion_to_bvh(rest), bvh::WriteOptions{17});
}

std::shared_ptr<const Skeleton> skeleton_from_text(const std::string& text, char up) {
  const bvh::Document doc = bvh::parse(text, "<pickled skeleton>");
  return motion_from_bvh(doc, up == 'z' ? UpAxis::Z : UpAxis::Y).skeleton;
}

// ---------------------------------------------------------------- motion

struct PyMotion {
  Motion motion;
  int body_root = 0;
  // Synthesis only (NaN / empty for a motion read from BVH).
  double rho = kNaN;
  Eigen::VectorXd rho_per_frame;
  Eigen::VectorXd control, control_used;
  bool length_clamped = false;
  // The expected error at the control asked for (runtime/expected_error.hpp): expected, lower,
  // upper of the pose and of the control (NaN without kriging, without an extractor, from BVH).
  Eigen::Vector3d expected_pose = Eigen::Vector3d::Constant(kNaN);
  Eigen::Vector3d expected_control = Eigen::Vector3d::Constant(kNaN);
};

Eigen::Vector3d interval_of(const ErrorInterval& e) { return {e.expected, e.lower, e.upper}; }

PyMotion from_bvh_motion(Motion m) {
  PyMotion out;
  out.body_root = align::body_root(m);
  out.motion = std::move(m);
  return out;
}

void copy_rotations(const Motion& m, double* out) {
  for (std::size_t i = 0; i < m.rotations.size(); ++i)
    std::memcpy(out + 4 * i, m.rotations[i].coeffs().data(), 4 * sizeof(double));  // x y z w
}
void copy_translations(const Motion& m, double* out) {
  for (std::size_t i = 0; i < m.translations.size(); ++i)
    std::memcpy(out + 3 * i, m.translations[i].data(), 3 * sizeof(double));
}
// Global positions of every frame into out (frames x joints x 3). `scratch`: joints entries.
void copy_positions(const Motion& m, double* out, std::vector<Vec3>& scratch,
                    std::vector<Quat>& scratch_r) {
  const int J = m.joints();
  scratch.resize(J);
  scratch_r.resize(J);
  for (int f = 0; f < m.frames; ++f) {
    const std::size_t o = static_cast<std::size_t>(f) * J;
    forward_kinematics(*m.skeleton, &m.translations[o], &m.rotations[o], scratch.data(),
                       scratch_r.data());
    for (int j = 0; j < J; ++j) std::memcpy(out + 3 * (o + j), scratch[j].data(), 3 * sizeof(double));
  }
}

py::array_t<double> positions_of(const Motion& m) {
  auto a = new_array({m.frames, m.joints(), 3});
  std::vector<Vec3> s;
  std::vector<Quat> r;
  copy_positions(m, a.mutable_data(), s, r);
  return a;
}

// Contact frames of the feet guessed from the joint names (left, right), frames x 2; frames x 0
// when no pair of feet can be named.
py::array_t<bool> contacts_of(const Motion& m) {
  const auto feet = align::guess_feet(*m.skeleton);
  const bool two = feet && feet->left >= 0 && feet->right >= 0;
  auto a = new_array<bool>({m.frames, two ? 2 : 0});
  if (!two) return a;
  auto r = a.mutable_unchecked<2>();
  for (int f = 0; f < m.frames; ++f) r(f, 0) = r(f, 1) = false;
  const int joints[2] = {feet->left, feet->right};
  for (int k = 0; k < 2; ++k)
    for (const auto& run : align::detect_contacts(m, joints[k]))
      for (int f = run.start; f < run.end; ++f) r(f, k) = true;
  return a;
}

std::vector<std::string> contact_joint_names(const Skeleton& s) {
  const auto feet = align::guess_feet(s);
  if (!feet || feet->left < 0 || feet->right < 0) return {};
  return {s.joint(feet->left).name, s.joint(feet->right).name};
}

void check_scale(double scale) {
  if (!std::isfinite(scale) || !(scale > 0))
    fail("scale", "must be a finite number > 0, got " + shortest(scale));
}

// ---------------------------------------------------------------- synthesis options

struct SynthOptions {
  int aim = -1;  // corrections, -1: no aim
  align::FloorPlacement start;
  bool foot_lock = true;
  double margin = 0.05;
  bool allow_extrapolation = false;
};

SynthOptions synth_options(const py::object& aim, const py::object& start, double heading,
                           bool foot_lock, double margin, bool allow_extrapolation) {
  SynthOptions o;
  if (py::isinstance<py::bool_>(aim)) {
    o.aim = aim.cast<bool>() ? 4 : -1;
  } else if (!aim.is_none()) {
    const int n = aim.cast<int>();
    if (n < 0 || n > 100)
      fail("aim", "expected True, False or a whole number of corrections 0..100, got " +
                      std::to_string(n));
    o.aim = n;
  }
  if (!start.is_none()) {
    Array s = Array::ensure(start);
    if (!s || s.ndim() != 1 || s.shape(0) != 2 || !std::isfinite(s.at(0)) || !std::isfinite(s.at(1)))
      fail("start", "needs two finite floor coordinates, e.g. (100, 0)");
    o.start.floor = Eigen::Vector2d(s.at(0), s.at(1));
  }
  if (!std::isfinite(heading)) fail("heading", "must be a finite number of degrees");
  o.start.heading = std::remainder(heading, 360.0) * std::numbers::pi / 180.0;
  if (!std::isfinite(margin) || margin < 0)
    fail("margin", "must be a finite fraction >= 0 of each axis's range, got " + shortest(margin));
  o.foot_lock = foot_lock;
  o.margin = margin;
  o.allow_extrapolation = allow_extrapolation;
  return o;
}

// gmi synth's bounds check (cmd_model.cpp check_at), `what` naming the control. Returns whether
// the control is outside the bounds (within what is allowed).
bool check_bounds(const Model& m, const Eigen::VectorXd& c, const SynthOptions& o,
                  const std::string& what) {
  const double excess = m.check_control(c);
  if (excess <= o.margin) return excess > 0;
  std::ostringstream os;
  os << "outside the samples' bounds by " << excess * 100 << "% of an axis's range (allowed "
     << o.margin * 100 << "%); bounds:";
  for (int d = 0; d < m.dimension(); ++d)
    os << " " << m.axes()[d] << " [" << m.lower()[d] << ", " << m.upper()[d] << "]";
  if (!o.allow_extrapolation)
    fail(what, os.str(), "pass allow_extrapolation=True to synthesize anyway (reliability drops)");
  if (excess > 1e15)
    fail(what, os.str() + ": too far to extrapolate",
         "stay within 1e15 times each axis's range of the bounds");
  return true;
}

// One motion for c with a Synthesizer over the model (GIL not needed).
PyMotion synthesize_one(Synthesizer& synth, const Eigen::VectorXd& c, const SynthOptions& o) {
  synth.set_foot_lock(o.foot_lock);
  PyMotion out;
  out.control = c;
  if (o.aim >= 0) {
    interp::AimSettings as;
    as.start = o.start;
    as.max_iterations = o.aim;
    interp::AimResult a = interp::aim(synth, c, as);
    out.motion = std::move(a.motion);
    out.control_used = a.control;
  } else {
    out.motion = synth.synthesize(c, o.start);
    out.control_used = c;
  }
  out.length_clamped = synth.length_clamped();
  out.rho = synth.reliability();
  out.rho_per_frame.resize(synth.model().frames());
  synth.reliability_per_frame(out.rho_per_frame);
  out.body_root = synth.model().body_root();
  // The model's one ErrorModel (made on the first call); aimed: at the target, as gmi synth; the
  // control's seen part measured on the motion.
  const ErrorModel& em = synth.model().error_model();
  if (o.aim >= 0) synth.set_control(c);
  const ExpectedError e = em.estimate(synth, out.motion);
  out.expected_pose = interval_of(e.pose);
  out.expected_control = interval_of(e.control);
  return out;
}

// ---------------------------------------------------------------- model

// Synthesizers over one model, kept between calls: constructing one costs about as much as
// synthesizing a motion (its workspace and the decoded reference), which a loop of
// model.synthesize(c) or many small synthesize_many tasks would otherwise pay every time. A
// synthesizer is lent to one caller (thread) at a time; every call sets what it uses (control,
// foot locking).
class SynthPool {
 public:
  explicit SynthPool(std::shared_ptr<const Model> model) : model_(std::move(model)) {}
  struct Lease {
    SynthPool* pool;
    std::unique_ptr<Synthesizer> synth;
    Lease(SynthPool* p, std::unique_ptr<Synthesizer> s) : pool(p), synth(std::move(s)) {}
    Lease(Lease&&) = default;
    ~Lease() {
      if (synth) pool->give_back(std::move(synth));
    }
    Synthesizer& operator*() { return *synth; }
  };
  Lease take() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!free_.empty()) {
        auto s = std::move(free_.back());
        free_.pop_back();
        return Lease(this, std::move(s));
      }
    }
    return Lease(this, std::make_unique<Synthesizer>(model_));
  }

 private:
  void give_back(std::unique_ptr<Synthesizer> s) {
    std::lock_guard<std::mutex> lock(mutex_);
    free_.push_back(std::move(s));
  }
  std::shared_ptr<const Model> model_;
  std::mutex mutex_;
  std::vector<std::unique_ptr<Synthesizer>> free_;
};

struct PyModel {
  explicit PyModel(std::shared_ptr<const Model> m)
      : model(std::move(m)), pool(std::make_shared<SynthPool>(model)) {}
  std::shared_ptr<const Model> model;
  std::shared_ptr<SynthPool> pool;
  const Model& m() const { return *model; }
};

int thread_count(const py::object& threads, std::size_t work) {
  int n = 0;
  if (!threads.is_none()) {
    n = threads.cast<int>();
    if (n < 1) fail("threads", "must be >= 1 (None: one per core), got " + std::to_string(n));
  } else {
    n = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  }
  return static_cast<int>(std::max<std::size_t>(1, std::min<std::size_t>(n, work)));
}

// Runs job(synth, i) for i in [0, count) on `threads` threads, one Synthesizer each; a failing
// item's message goes to errors[i] (the others go on). GIL released by the caller.
template <typename Job>
void run_parallel(SynthPool& pool, std::size_t count, int threads, std::vector<std::string>& errors,
                  Job job) {
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    std::optional<SynthPool::Lease> synth;
    try {
      synth.emplace(pool.take());
    } catch (const std::exception& e) {
      for (std::size_t i; (i = next++) < count;) errors[i] = e.what();
      return;
    }
    for (std::size_t i; (i = next++) < count;) {
      try {
        job(**synth, i);
      } catch (const std::exception& e) {
        errors[i] = e.what();
      }
    }
  };
  std::vector<std::thread> others;
  for (int t = 1; t < threads; ++t) {
    try {
      others.emplace_back(worker);
    } catch (const std::system_error&) {
      break;  // no more threads: the ones started do the work
    }
  }
  worker();
  for (auto& t : others) t.join();
}

struct Batch {
  py::object positions = py::none(), rotations = py::none(), translations = py::none();
  py::array_t<int> frames;
  py::array_t<double> rho, rho_per_frame, control_used, expected_pose, expected_control;
  py::array_t<bool> length_clamped;
  py::object paths = py::none();
  py::list errors;
  int failed = 0;
};

Batch synthesize_many(const PyModel& self, const py::object& controls, bool positions,
                      bool rotations, bool translations, const py::object& folder,
                      const py::object& paths, const std::string& name, double scale,
                      const py::object& threads_obj, const std::string& on_error,
                      const py::object& aim, const py::object& start, double heading,
                      bool foot_lock, double margin, bool allow_extrapolation) {
  const Model& m = self.m();
  const Eigen::MatrixXd C = controls_of(controls, m.dimension(), "controls");
  const SynthOptions o = synth_options(aim, start, heading, foot_lock, margin, allow_extrapolation);
  if (on_error != "raise" && on_error != "keep")
    fail("errors", "must be 'raise' or 'keep', got '" + printable(on_error) + "'");
  check_scale(scale);
  const std::size_t S = static_cast<std::size_t>(C.rows());
  const int J = m.skeleton()->size(), T = m.frames(), D = m.dimension();
  std::vector<std::string> errors(S);
  // Every row's size, finiteness and bounds first: nothing is synthesized for a bad batch.
  for (std::size_t i = 0; i < S; ++i) {
    const std::string where = "controls row " + std::to_string(i);
    try {
      check_bounds(m, C.row(static_cast<Eigen::Index>(i)).transpose(), o, where);
    } catch (const Error& e) {
      std::string msg = e.what();
      if (msg.rfind(where + ":", 0) != 0) msg = where + ": " + msg;
      if (on_error == "raise") throw Error(msg);
      errors[i] = msg;
    }
  }
  // Files: explicit paths or folder/name.format(i).
  std::vector<std::filesystem::path> files;
  if (!paths.is_none() && !folder.is_none()) fail("paths", "give either paths or folder, not both");
  if (!paths.is_none()) {
    for (const auto& p : paths) files.push_back(p.cast<std::filesystem::path>());
    if (files.size() != S)
      fail("paths", "has " + std::to_string(files.size()) + " entries for " + std::to_string(S) +
                        " control vectors");
  } else if (!folder.is_none()) {
    const auto dir = folder.cast<std::filesystem::path>();
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) fail(dir.string(), "cannot create the folder: " + ec.message());
    py::object fmt = py::str(name).attr("format");
    for (std::size_t i = 0; i < S; ++i) files.push_back(dir / fmt(i).cast<std::string>());
  }
  const bool to_files = !files.empty() || (!paths.is_none() || !folder.is_none());
  const int threads = thread_count(threads_obj, S);

  Batch b;
  b.frames = new_array<int>({static_cast<py::ssize_t>(S)});
  b.rho = new_array({static_cast<py::ssize_t>(S)});
  b.rho_per_frame = new_array({static_cast<py::ssize_t>(S), T});
  b.control_used = new_array({static_cast<py::ssize_t>(S), D});
  b.length_clamped = new_array<bool>({static_cast<py::ssize_t>(S)});
  b.expected_pose = new_array({static_cast<py::ssize_t>(S), 3});
  b.expected_control = new_array({static_cast<py::ssize_t>(S), 3});
  double* xp = b.expected_pose.mutable_data();
  double* xc = b.expected_control.mutable_data();
  std::fill(xp, xp + 3 * S, kNaN);
  std::fill(xc, xc + 3 * S, kNaN);
  int* frames = b.frames.mutable_data();
  double* rho = b.rho.mutable_data();
  double* rho_t = b.rho_per_frame.mutable_data();
  double* used = b.control_used.mutable_data();
  bool* clamped = b.length_clamped.mutable_data();
  std::fill(frames, frames + S, 0);
  std::fill(rho, rho + S, kNaN);
  std::fill(rho_t, rho_t + S * T, kNaN);
  std::fill(used, used + S * D, kNaN);
  std::fill(clamped, clamped + S, false);

  auto record = [&](std::size_t i, const PyMotion& pm) {
    frames[i] = pm.motion.frames;
    rho[i] = pm.rho;
    std::copy(pm.rho_per_frame.data(), pm.rho_per_frame.data() + T, rho_t + i * T);
    std::copy(pm.control_used.data(), pm.control_used.data() + D, used + i * D);
    clamped[i] = pm.length_clamped;
    std::copy(pm.expected_pose.data(), pm.expected_pose.data() + 3, xp + 3 * i);
    std::copy(pm.expected_control.data(), pm.expected_control.data() + 3, xc + 3 * i);
  };
  auto row = [&](std::size_t i) -> Eigen::VectorXd {
    return C.row(static_cast<Eigen::Index>(i)).transpose();
  };

  if (to_files) {
    MotionWriteOptions wo;
    wo.scale = scale;
    py::gil_scoped_release release;
    run_parallel(*self.pool, S, threads, errors, [&](Synthesizer& synth, std::size_t i) {
      if (!errors[i].empty()) return;
      PyMotion pm = synthesize_one(synth, row(i), o);
      save_bvh(pm.motion, files[i], wo);
      record(i, pm);
    });
  } else {
    // Arrays: the frame counts first (aim: the motions themselves), then arrays of the longest
    // motion's frames for all (NaN past a motion's own frames), filled in place by the threads.
    std::vector<PyMotion> aimed(o.aim >= 0 ? S : 0);
    {
      py::gil_scoped_release release;
      run_parallel(*self.pool, S, threads, errors, [&](Synthesizer& synth, std::size_t i) {
        if (!errors[i].empty()) return;
        if (o.aim >= 0) {
          aimed[i] = synthesize_one(synth, row(i), o);
          frames[i] = aimed[i].motion.frames;
        } else {
          synth.set_control(row(i));
          frames[i] = synth.output_frames();
        }
      });
    }
    const int F = S ? *std::max_element(frames, frames + S) : 0;
    const py::ssize_t s = static_cast<py::ssize_t>(S);
    double *pp = nullptr, *pr = nullptr, *pt = nullptr;
    auto make = [&](bool want, py::object& slot, int width, double*& ptr) {
      if (!want) return;
      auto a = new_array({s, F, J, width});
      ptr = a.mutable_data();
      std::fill(ptr, ptr + a.size(), kNaN);
      slot = a;
    };
    make(positions, b.positions, 3, pp);
    make(rotations, b.rotations, 4, pr);
    make(translations, b.translations, 3, pt);
    const std::size_t per = static_cast<std::size_t>(F) * J;
    py::gil_scoped_release release;
    run_parallel(*self.pool, S, threads, errors, [&](Synthesizer& synth, std::size_t i) {
      if (!errors[i].empty()) return;
      PyMotion pm = o.aim >= 0 ? std::move(aimed[i]) : synthesize_one(synth, row(i), o);
      if (pm.motion.frames != frames[i])  // cannot happen: the same control, the same timeline
        fail("controls row " + std::to_string(i), "the motion's length changed between passes");
      thread_local std::vector<Vec3> scratch;
      thread_local std::vector<Quat> scratch_r;
      if (pp) copy_positions(pm.motion, pp + 3 * i * per, scratch, scratch_r);
      if (pr) copy_rotations(pm.motion, pr + 4 * i * per);
      if (pt) copy_translations(pm.motion, pt + 3 * i * per);
      record(i, pm);
    });
  }
  std::size_t first = S;
  for (std::size_t i = 0; i < S; ++i) {
    if (errors[i].empty()) {
      b.errors.append(py::none());
    } else {
      b.errors.append(py::str(errors[i]));
      ++b.failed;
      first = std::min(first, i);
      frames[i] = 0;
      rho[i] = kNaN;
      std::fill(xp + 3 * i, xp + 3 * i + 3, kNaN);
      std::fill(xc + 3 * i, xc + 3 * i + 3, kNaN);
    }
  }
  if (first < S && on_error == "raise") {
    std::string msg = errors[first];
    if (msg.rfind("controls row ", 0) != 0) msg = "controls row " + std::to_string(first) + ": " + msg;
    if (b.failed > 1) msg += " (and " + std::to_string(b.failed - 1) + " more rows failed)";
    throw Error(msg);
  }
  if (to_files) {
    py::list p;
    for (const auto& f : files) p.append(py::str(f.string()));
    b.paths = p;
  }
  return b;
}

py::dict fitted_variogram(const Model& m, int frame) {
  if (frame < 0 || frame >= m.frames())
    fail("frame", std::to_string(frame) + " is outside the model's aligned frames 0.." +
                      std::to_string(m.frames() - 1));
  const auto& fm = m.frame(frame);
  const auto& v = fm.reliability_variogram;
  const double sill = fm.reliability_sill / v.sill();
  py::dict d;
  d["frame"] = frame;
  d["model"] = v.name();
  d["theta0"] = v.theta0 * sill;
  d["theta1"] = v.theta1 * sill;
  d["theta2"] = v.theta2;
  return d;
}

PyModel build(const std::filesystem::path& manifest_path, const py::kwargs& settings) {
  std::optional<std::string> mode, p, output;
  bool quiet = true;
  for (const auto& [key, value] : settings) {
    const std::string k = key.cast<std::string>();
    if (k == "mode")
      mode = value.cast<std::string>();
    else if (k == "p")
      p = py::str(value).cast<std::string>();
    else if (k == "output")
      output = value.cast<std::filesystem::path>().string();
    else if (k == "quiet")
      quiet = value.cast<bool>();
    else
      fail("gmi.build", "unknown setting '" + printable(k) + "'",
           "settings: mode, p, output, quiet (the manifest holds the others: "
           "docs/manifest-reference.toml)");
  }
  std::vector<std::string> warnings;
  std::shared_ptr<const Model> model;
  {
    py::gil_scoped_release release;
    Manifest man = load_manifest(manifest_path);
    warnings = man.warnings;
    BuildSettings bs = BuildSettings::from(man);
    if (mode) {
      const auto parsed = parse_mode(*mode);
      if (!parsed)
        fail("mode", "'" + printable(*mode) + "' is not a mode",
             "per-pose, per-element, rbf, trend or blend-space");
      bs.mode = *parsed;
    }
    if (p) bs.variogram.p = geostat::ShapeChoice::parse(*p, "p");
    TerminalProgress progress(quiet);
    SampleSet samples = prepare_samples(man, progress);
    model = build_model(samples, bs, progress);
    if (output) model->save(*output);
  }
  for (const auto& w : warnings)
    if (PyErr_WarnEx(PyExc_UserWarning, w.c_str(), 1) < 0) throw py::error_already_set();
  return PyModel{model};
}

}  // namespace
}  // namespace gmi::python

using namespace gmi;
using namespace gmi::python;

PYBIND11_MODULE(_gmi, mod) {
  mod.doc() = "gmi's compiled core (use the package gmi; docs/python.md).";
  static py::exception<Error> error(mod, "Error", PyExc_Exception);
  static py::exception<ModelFault> fault(mod, "ModelFault", error.ptr());
  // Translators run newest first: the model fault before the general error.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ModelFault& e) {
      PyErr_SetString(fault.ptr(), e.what());
    } catch (const Error& e) {
      PyErr_SetString(error.ptr(), e.what());
    }
  });
  error.doc() = "A gmi error: the message is gmi's one line naming the file, line and field.";

  py::class_<PySkeleton>(mod, "Skeleton",
                         "A skeleton: J joints in hierarchy order (parents precede children).")
      .def_property_readonly("names", [](const PySkeleton& s) {
        std::vector<std::string> n;
        for (const auto& j : s.skeleton->joints()) n.push_back(j.name);
        return n;
      }, "Joint names, a list of J str.")
      .def_property_readonly("parents", [](const PySkeleton& s) {
        auto a = new_array<int>({s.skeleton->size()});
        for (int j = 0; j < s.skeleton->size(); ++j) a.mutable_data()[j] = s.skeleton->parent(j);
        return a;
      }, "Parent of each joint, shape (J,) int32; -1 for the root.")
      .def_property_readonly("offsets", [](const PySkeleton& s) {
        auto a = new_array({s.skeleton->size(), 3});
        for (int j = 0; j < s.skeleton->size(); ++j)
          for (int k = 0; k < 3; ++k) a.mutable_at(j, k) = s.skeleton->joint(j).offset[k];
        return a;
      }, "Rest offsets from the parent, shape (J, 3) float64, file units.")
      .def_property_readonly("up", [](const PySkeleton& s) {
        return std::string(s.skeleton->up() == UpAxis::Z ? "z" : "y");
      }, "The up axis, 'y' or 'z'.")
      .def("index", [](const PySkeleton& s, const std::string& name) {
        return s.skeleton->index(name);
      }, py::arg("name"), "The index of a joint by name (gmi.Error when absent).")
      .def("__len__", [](const PySkeleton& s) { return s.skeleton->size(); })
      .def("__repr__", [](const PySkeleton& s) {
        return "<gmi.Skeleton: " + std::to_string(s.skeleton->size()) + " joints, root '" +
               (s.skeleton->size() ? s.skeleton->joint(0).name : std::string()) + "'>";
      })
      .def(py::pickle(
          [](const PySkeleton& s) {
            return py::make_tuple(py::bytes(skeleton_text(*s.skeleton)),
                                  std::string(s.skeleton->up() == UpAxis::Z ? "z" : "y"));
          },
          [](const py::tuple& t) {
            return PySkeleton{skeleton_from_text(t[0].cast<std::string>(),
                                                 t[1].cast<std::string>()[0])};
          }));

  py::class_<PyMotion>(mod, "Motion",
                       "A motion: F frames of a skeleton of J joints. Arrays are new copies on "
                       "each access.")
      .def_property_readonly("frames", [](const PyMotion& m) { return m.motion.frames; },
                             "F, the number of frames.")
      .def_property_readonly("joints", [](const PyMotion& m) { return m.motion.joints(); },
                             "J, the number of joints.")
      .def_property_readonly("frame_time", [](const PyMotion& m) { return m.motion.frame_time; },
                             "Seconds per frame.")
      .def_property_readonly("frame_rate", [](const PyMotion& m) { return m.motion.fps(); },
                             "Frames per second.")
      .def_property_readonly("skeleton", [](const PyMotion& m) { return PySkeleton{m.motion.skeleton}; },
                             "The gmi.Skeleton.")
      .def_property_readonly("body_root", [](const PyMotion& m) { return m.body_root; },
                             "Index of the body root (the joint motion is measured at and below).")
      .def_property_readonly("positions", [](const PyMotion& m) { return positions_of(m.motion); },
                             "Global joint positions, shape (F, J, 3) float64, file units.")
      .def_property_readonly("rotations", [](const PyMotion& m) {
        auto a = new_array({m.motion.frames, m.motion.joints(), 4});
        copy_rotations(m.motion, a.mutable_data());
        return a;
      }, "Local joint rotations (relative to the parent), unit quaternions (x, y, z, w), "
         "shape (F, J, 4) float64.")
      .def_property_readonly("translations", [](const PyMotion& m) {
        auto a = new_array({m.motion.frames, m.motion.joints(), 3});
        copy_translations(m.motion, a.mutable_data());
        return a;
      }, "Local joint translations (the offset, or the position channels), shape (F, J, 3).")
      .def_property_readonly("root_translation", [](const PyMotion& m) {
        auto a = new_array({m.motion.frames, 3});
        for (int f = 0; f < m.motion.frames; ++f)
          std::memcpy(a.mutable_data() + 3 * f, m.motion.translation(f, 0).data(), 3 * sizeof(double));
        return a;
      }, "The root joint's (joint 0's) translation, shape (F, 3): the BVH ROOT's position. The "
         "body root's path is positions[:, body_root].")
      .def_property_readonly("rho", [](const PyMotion& m) { return m.rho; },
                             "Reliability of the whole motion in [0, 1] (NaN when read from BVH).")
      .def_property_readonly("rho_per_frame", [](const PyMotion& m) { return vector_array(m.rho_per_frame); },
                             "Reliability per aligned frame, shape (T,) (empty when read from BVH).")
      .def_property_readonly("control", [](const PyMotion& m) { return vector_array(m.control); },
                             "The control vector asked for, shape (D,).")
      .def_property_readonly("control_used", [](const PyMotion& m) { return vector_array(m.control_used); },
                             "The control vector synthesized (aim: the corrected one), shape (D,).")
      .def_property_readonly("length_clamped", [](const PyMotion& m) { return m.length_clamped; },
                             "Whether the predicted length was clamped to 1/3..3 times the samples'.")
      .def_property_readonly("expected_pose_error", [](const PyMotion& m) { return vector_array(m.expected_pose); },
                             "The expected pose error at the control asked for and its 80% interval,\n"
                             "(expected, lower, upper) in file units, as gmi synth prints it: the mean\n"
                             "body-joint position error against a capture at that control (docs/method.md\n"
                             "\"Expected error\"). NaN without kriging (rbf, blend-space, trend) or from BVH.")
      .def_property_readonly("expected_control_error", [](const PyMotion& m) { return vector_array(m.expected_control); },
                             "The expected control error and its 80% interval, (expected, lower, upper):\n"
                             "an end effector's 3D distance (file units) or ||c - c_hat|| (axes' units),\n"
                             "as Model.control_error_measure says. NaN without an extractor.")
      .def_property_readonly("contacts", [](const PyMotion& m) { return contacts_of(m.motion); },
                             "Foot contact frames, shape (F, 2) bool (left, right foot: "
                             "contact_joints), detected on the motion (8 cm, 30 cm/s on the "
                             "Bandai skeleton, scaled with the body); (F, 0) when no feet can be "
                             "named.")
      .def_property_readonly("contact_joints", [](const PyMotion& m) {
        return contact_joint_names(*m.motion.skeleton);
      }, "The joints of contacts' columns: [left foot, right foot], or [].")
      .def("save", [](const PyMotion& m, const std::filesystem::path& path, double scale, int precision) {
        check_scale(scale);
        if (precision < 1 || precision > 17) fail("precision", "must be 1..17");
        MotionWriteOptions wo;
        wo.scale = scale;
        wo.precision = precision;
        py::gil_scoped_release release;
        save_bvh(m.motion, path, wo);
      }, py::arg("path"), py::arg("scale") = 1.0, py::arg("precision") = 6,
         "Writes the motion as BVH (the skeleton's channel layout), atomically: the bytes gmi "
         "synth writes. scale multiplies lengths (0.01: cm to m); precision: significant digits.")
      .def("__repr__", [](const PyMotion& m) {
        std::ostringstream os;
        os << "<gmi.Motion: " << m.motion.frames << " frames x " << m.motion.joints()
           << " joints at " << m.motion.fps() << " fps";
        if (!std::isnan(m.rho)) os << ", rho " << m.rho;
        os << ">";
        return os.str();
      })
      .def(py::pickle(
          [](const PyMotion& m) {
            return py::make_tuple(PySkeleton{m.motion.skeleton}, m.motion.frame_time,
                                  m.motion.frames,
                                  [&] { auto a = new_array({m.motion.frames, m.motion.joints(), 3});
                                        copy_translations(m.motion, a.mutable_data()); return a; }(),
                                  [&] { auto a = new_array({m.motion.frames, m.motion.joints(), 4});
                                        copy_rotations(m.motion, a.mutable_data()); return a; }(),
                                  m.body_root, m.rho, vector_array(m.rho_per_frame),
                                  vector_array(m.control), vector_array(m.control_used),
                                  m.length_clamped, vector_array(m.expected_pose),
                                  vector_array(m.expected_control));
          },
          [](const py::tuple& t) {
            PyMotion m;
            m.motion.skeleton = t[0].cast<PySkeleton>().skeleton;
            m.motion.frame_time = t[1].cast<double>();
            m.motion.frames = t[2].cast<int>();
            const std::size_t n = static_cast<std::size_t>(m.motion.frames) * m.motion.joints();
            Array tr = t[3].cast<Array>(), ro = t[4].cast<Array>();
            m.motion.translations.resize(n);
            m.motion.rotations.resize(n);
            for (std::size_t i = 0; i < n; ++i) {
              m.motion.translations[i] = Vec3(tr.data()[3 * i], tr.data()[3 * i + 1], tr.data()[3 * i + 2]);
              m.motion.rotations[i].coeffs() = Eigen::Map<const Eigen::Vector4d>(ro.data() + 4 * i);
            }
            m.body_root = t[5].cast<int>();
            m.rho = t[6].cast<double>();
            auto vec = [](const py::handle& h) {
              Array a = h.cast<Array>();
              return Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(a.data(), a.size()));
            };
            m.rho_per_frame = vec(t[7]);
            m.control = vec(t[8]);
            m.control_used = vec(t[9]);
            m.length_clamped = t[10].cast<bool>();
            if (t.size() >= 13) {  // pickled before the expected error: NaN
              const Eigen::VectorXd p = vec(t[11]), q = vec(t[12]);
              if (p.size() == 3) m.expected_pose = p;
              if (q.size() == 3) m.expected_control = q;
            }
            return m;
          }));

  py::class_<Batch>(mod, "Batch",
                    "The result of Model.synthesize_many for S control vectors (F: the longest "
                    "motion's frames; rows past a motion's own frames are NaN).")
      .def_readonly("positions", &Batch::positions,
                    "Global joint positions, shape (S, F, J, 3) float64, or None.")
      .def_readonly("rotations", &Batch::rotations,
                    "Local rotations (x, y, z, w), shape (S, F, J, 4) float64, or None.")
      .def_readonly("translations", &Batch::translations,
                    "Local translations, shape (S, F, J, 3) float64, or None.")
      .def_readonly("frames", &Batch::frames, "Each motion's frame count, shape (S,) int32 (0: failed).")
      .def_readonly("rho", &Batch::rho, "Reliability of each motion, shape (S,) (NaN: failed).")
      .def_readonly("rho_per_frame", &Batch::rho_per_frame, "Reliability per aligned frame, shape (S, T).")
      .def_readonly("control_used", &Batch::control_used, "The controls synthesized (aim: corrected), shape (S, D).")
      .def_readonly("length_clamped", &Batch::length_clamped, "shape (S,) bool.")
      .def_readonly("expected_pose_error", &Batch::expected_pose,
                    "Each motion's expected pose error and 80% interval, shape (S, 3): expected,\n"
                    "lower, upper (Motion.expected_pose_error; NaN: failed or no kriging).")
      .def_readonly("expected_control_error", &Batch::expected_control,
                    "Each motion's expected control error and 80% interval, shape (S, 3)\n"
                    "(Motion.expected_control_error; NaN without an extractor).")
      .def_readonly("paths", &Batch::paths, "The BVH files written (S str), or None for arrays.")
      .def_readonly("errors", &Batch::errors,
                    "Per row None or gmi's one-line message (errors='keep').")
      .def_readonly("failed", &Batch::failed, "The number of rows that failed.")
      .def("__len__", [](const Batch& b) { return b.frames.size(); })
      .def("__repr__", [](const Batch& b) {
        return "<gmi.Batch: " + std::to_string(b.frames.size()) + " motions, " +
               std::to_string(b.failed) + " failed>";
      });

  py::class_<PyModel>(mod, "Model",
                      "A built gmi model (immutable; shared by threads). N samples in a control "
                      "space of D axes, T aligned frames, a skeleton of J joints.")
      .def_static("load", [](const std::filesystem::path& path) {
        py::gil_scoped_release release;
        return PyModel{Model::load(path)};
      }, py::arg("path"), "Loads a model file written by gmi build (gmi.Error naming the file "
                          "and what is wrong otherwise).")
      .def_static("from_bytes", [](const py::bytes& b, const std::string& source) {
        return PyModel{Model::deserialize(b.cast<std::string>(), source)};
      }, py::arg("data"), py::arg("source") = "<bytes>", "A model from a model file's bytes.")
      .def("to_bytes", [](const PyModel& s) { return py::bytes(s.m().serialize()); },
           "The model file's bytes.")
      .def("save", [](const PyModel& s, const std::filesystem::path& path) {
        py::gil_scoped_release release;
        s.m().save(path);
      }, py::arg("path"), "Writes the model file atomically.")
      .def_property_readonly("name", [](const PyModel& s) { return s.m().name(); })
      .def_property_readonly("mode", [](const PyModel& s) { return std::string(to_string(s.m().mode())); },
                             "per-pose, per-element, rbf, trend or blend-space.")
      .def_property_readonly("p", [](const PyModel& s) { return s.m().shape().name(); },
                             "The variogram exponent chosen for every kernel.")
      .def_property_readonly("axes", [](const PyModel& s) { return s.m().axes(); }, "D axis names.")
      .def_property_readonly("units", [](const PyModel& s) { return s.m().units(); },
                             "D axis units ('' when not given).")
      .def_property_readonly("dimension", [](const PyModel& s) { return s.m().dimension(); }, "D.")
      .def_property_readonly("samples", [](const PyModel& s) { return s.m().samples(); }, "N.")
      .def_property_readonly("control_error_measure", [](const PyModel& s) {
        py::gil_scoped_release release;  // the first call calibrates the expected error
        return s.m().error_model().control_measure();
      }, "What Motion.expected_control_error measures: 'effector position' (file units),\n"
         "'control' (||c - c_hat||, the axes' units) or '' (no extractor, or no kriging).")
      .def_property_readonly("sample_names", [](const PyModel& s) { return s.m().sample_names(); },
                             "N sample names.")
      .def_property_readonly("reproduction_errors",
                             [](const PyModel& s) { return vector_array(s.m().reproduction_errors()); },
                             "The pose error of the model's own motion at each sample's control against\n"
                             "that capture, shape (N,), file units: what the expected pose error adds\n"
                             "(empty: a model file from before, or no kriging).")
      .def_property_readonly("controls", [](const PyModel& s) { return matrix_array(s.m().controls()); },
                             "The samples' control vectors, shape (N, D), axes' units.")
      .def_property_readonly("lower", [](const PyModel& s) { return vector_array(s.m().lower()); },
                             "Lower bounds of the samples' controls, shape (D,).")
      .def_property_readonly("upper", [](const PyModel& s) { return vector_array(s.m().upper()); },
                             "Upper bounds, shape (D,).")
      .def_property_readonly("bounds", [](const PyModel& s) {
        Eigen::MatrixXd b(2, s.m().dimension());
        b.row(0) = s.m().lower().transpose();
        b.row(1) = s.m().upper().transpose();
        return matrix_array(b);
      }, "Shape (2, D): lower and upper bounds.")
      .def_property_readonly("scales", [](const PyModel& s) { return vector_array(s.m().scales()); },
                             "Per-axis scales u = c / scales, shape (D,).")
      .def_property_readonly("frame_rate", [](const PyModel& s) { return 1.0 / s.m().frame_time(); },
                             "Frames per second of synthesized motions.")
      .def_property_readonly("frame_time", [](const PyModel& s) { return s.m().frame_time(); })
      .def_property_readonly("aligned_frames", [](const PyModel& s) { return s.m().frames(); },
                             "T, the aligned frames (of rho_per_frame and weights).")
      .def_property_readonly("skeleton", [](const PyModel& s) { return PySkeleton{s.m().skeleton()}; })
      .def_property_readonly("joints", [](const PyModel& s) { return s.m().skeleton()->size(); }, "J.")
      .def_property_readonly("body_root", [](const PyModel& s) { return s.m().body_root(); },
                             "Index of the body root.")
      .def_property_readonly("manifest_path", [](const PyModel& s) { return s.m().manifest_path(); })
      .def_property_readonly("manifest_text", [](const PyModel& s) { return s.m().manifest_text(); })
      .def("frame_count", [](const PyModel& s, const py::object& c) {
        Eigen::VectorXd v = control_of(c, s.m().dimension(), "c");
        auto lease = s.pool->take();
        Synthesizer& synth = *lease;
        synth.set_control(v);
        return synth.output_frames();
      }, py::arg("c"), "Frames of the (unaimed) motion for c, shape (D,).")
      .def("synthesize", [](const PyModel& s, const py::object& c, const py::object& aim,
                            const py::object& start, double heading, bool foot_lock, double margin,
                            bool allow_extrapolation) {
        Eigen::VectorXd v = control_of(c, s.m().dimension(), "c");
        const SynthOptions o = synth_options(aim, start, heading, foot_lock, margin, allow_extrapolation);
        check_bounds(s.m(), v, o, "c");
        py::gil_scoped_release release;
        auto lease = s.pool->take();
        return synthesize_one(*lease, v, o);
      }, py::arg("c"), py::arg("aim") = false, py::arg("start") = py::none(),
         py::arg("heading") = 0.0, py::arg("foot_lock") = true, py::arg("margin") = 0.05,
         py::arg("allow_extrapolation") = false,
         "The motion for control vector c, shape (D,) (axes' units), as gmi synth --at.\n"
         "aim: True (4 corrections) or a number of corrections 0..100; start: the body root's\n"
         "floor position at frame 0, shape (2,); heading: degrees about the up axis; margin: the\n"
         "fraction of each axis's range c may be outside the bounds (else gmi.Error, unless\n"
         "allow_extrapolation). Returns a gmi.Motion: positions (F, J, 3), rotations (F, J, 4),\n"
         "root_translation (F, 3), rho, rho_per_frame (T,), contacts (F, 2), expected_pose_error\n"
         "and expected_control_error (3,): the expected error and its 80% interval.")
      .def("synthesize_many", &synthesize_many, py::arg("controls"), py::kw_only(),
           py::arg("positions") = true, py::arg("rotations") = true,
           py::arg("translations") = false, py::arg("folder") = py::none(),
           py::arg("paths") = py::none(), py::arg("name") = "motion_{:06d}.bvh",
           py::arg("scale") = 1.0, py::arg("threads") = py::none(), py::arg("errors") = "raise",
           py::arg("aim") = false, py::arg("start") = py::none(), py::arg("heading") = 0.0,
           py::arg("foot_lock") = true, py::arg("margin") = 0.05,
           py::arg("allow_extrapolation") = false,
           "Motions for S control vectors, controls shape (S, D), on `threads` C++ threads (None:\n"
           "one per core) with the GIL released. Into arrays allocated once (gmi.Batch:\n"
           "positions (S, F, J, 3), rotations (S, F, J, 4), translations (S, F, J, 3) when asked,\n"
           "frames (S,), rho (S,), rho_per_frame (S, T), expected_pose_error and\n"
           "expected_control_error (S, 3); F the longest motion, NaN past each\n"
           "motion's end), or with folder= (files folder/name.format(i)) or paths= (S paths) into\n"
           "BVH files, written atomically (batch.paths). errors='raise' (default): gmi.Error for\n"
           "the first failing row after all are done; 'keep': batch.errors per row, the others\n"
           "kept. Other options as synthesize; scale multiplies the files' lengths.")
      .def("weights", [](const PyModel& s, const py::object& c, const py::object& frame) {
        Eigen::VectorXd v = control_of(c, s.m().dimension(), "c");
        s.m().check_control(v);
        auto lease = s.pool->take();
        Synthesizer& synth = *lease;
        synth.set_control(v);
        const int N = s.m().samples(), T = s.m().frames();
        Eigen::VectorXd b(N);
        if (!frame.is_none()) {
          const int t = frame.cast<int>();
          if (t < 0 || t >= T)
            fail("frame", std::to_string(t) + " is outside the model's aligned frames 0.." +
                              std::to_string(T - 1));
          synth.weights(t, b);
          return py::object(vector_array(b));
        }
        auto a = new_array({T, N});
        for (int t = 0; t < T; ++t) {
          synth.weights(t, b);
          std::copy(b.data(), b.data() + N, a.mutable_data() + static_cast<std::size_t>(t) * N);
        }
        return py::object(a);
      }, py::arg("c"), py::arg("frame") = py::none(),
         "Kernel weights b(c) of the N samples for control c, shape (D,): at aligned frame\n"
         "`frame`, shape (N,), or at every aligned frame, shape (T, N). Each row sums to 1.")
      .def("reliability", [](const PyModel& s, const py::object& C) {
        Array a = Array::ensure(C);
        if (a && a.ndim() == 1) {
          Eigen::VectorXd v = control_of(C, s.m().dimension(), "c");
          auto lease = s.pool->take();
          Synthesizer& synth = *lease;
          synth.set_control(v);
          return py::object(py::float_(synth.reliability()));
        }
        if (!a) PyErr_Clear();
        Eigen::MatrixXd m = controls_of(C, s.m().dimension(), "controls");
        Eigen::VectorXd out(m.rows());
        {
          py::gil_scoped_release release;
          auto lease = s.pool->take();
          (*lease).reliabilities(m, out);
        }
        return py::object(vector_array(out));
      }, py::arg("controls"),
         "Reliability rho in [0, 1]: a float for one control, shape (D,); shape (S,) for\n"
         "controls of shape (S, D) (batched, GIL released).")
      .def("reliability_per_frame", [](const PyModel& s, const py::object& c) {
        Eigen::VectorXd v = control_of(c, s.m().dimension(), "c");
        auto lease = s.pool->take();
        Synthesizer& synth = *lease;
        synth.set_control(v);
        Eigen::VectorXd out(s.m().frames());
        synth.reliability_per_frame(out);
        return vector_array(out);
      }, py::arg("c"), "Reliability per aligned frame for control c, shape (T,).")
      .def("variogram", [](const PyModel& s, int frame, bool experimental) {
        py::dict d = fitted_variogram(s.m(), frame);
        if (!experimental) return d;
        interp::FrameVariogram v;
        {
          py::gil_scoped_release release;
          const Manifest man = parse_manifest(s.m().manifest_text(), s.m().manifest_path());
          SilentProgress progress;
          const SampleSet samples = prepare_samples(man, progress);
          v = interp::frame_variogram(samples, s.m(), frame);
        }
        d["pairwise"] = v.pairwise;
        auto ivec = [](const Eigen::VectorXi& x) {
          auto a = new_array<int>({x.size()});
          std::copy(x.data(), x.data() + x.size(), a.mutable_data());
          return a;
        };
        d["pair_i"] = ivec(v.pair_i);
        d["pair_j"] = ivec(v.pair_j);
        d["pair_h"] = vector_array(v.pair_h);
        d["pair_gamma"] = vector_array(v.pair_gamma);
        d["h_max"] = v.h_max;
        d["bin_center"] = vector_array(v.bin_center);
        d["bin_count"] = vector_array(v.bin_count);
        d["bin_gamma"] = vector_array(v.bin_gamma);
        d["fitted_to"] = vector_array(v.fitted_to);
        Eigen::VectorXd g(v.bin_center.size());
        for (Eigen::Index i = 0; i < g.size(); ++i) g[i] = v.fitted.evaluate(v.bin_center[i]);
        d["fitted_gamma"] = vector_array(g);
        return d;
      }, py::arg("frame"), py::arg("experimental") = false,
         "The reliability (per-pose) kernel's variogram at aligned frame `frame`: a dict of the\n"
         "fitted model ('model', 'theta0' nugget, 'theta1' partial sill, 'theta2' range, as gmi\n"
         "model prints them). experimental=True also measures the frame's pair cloud again from\n"
         "the model's manifest and clips (gmi variogram --frame): 'pair_i', 'pair_j' (P,) int32,\n"
         "'pair_h', 'pair_gamma' (P,), 'bin_center', 'bin_count', 'bin_gamma', 'fitted_to',\n"
         "'fitted_gamma' (B,).")
      .def("__repr__", [](const PyModel& s) {
        return "<gmi.Model '" + s.m().name() + "': " + std::to_string(s.m().samples()) +
               " samples, " + std::to_string(s.m().dimension()) + " axes, " +
               std::to_string(s.m().frames()) + " aligned frames, mode " +
               std::string(to_string(s.m().mode())) + ">";
      })
      .def(py::pickle([](const PyModel& s) { return py::make_tuple(py::bytes(s.m().serialize())); },
                      [](const py::tuple& t) {
                        return PyModel{Model::deserialize(t[0].cast<std::string>(), "<pickled model>")};
                      }));

  mod.def("build", &build, py::arg("manifest_path"),
          "Builds a model from a manifest (gmi build): gmi.build(manifest_path, mode=None, p=None,\n"
          "output=None, quiet=True). mode overrides the manifest's (per-pose, per-element, rbf,\n"
          "trend, blend-space), p its variogram exponent ('auto', 'sph' or a number in (0, 2]);\n"
          "output also saves the model file. Returns a gmi.Model. The manifest's warnings are\n"
          "Python warnings.");
  mod.def("read_bvh", [](const std::filesystem::path& path, const std::string& up) {
    if (up != "y" && up != "z") fail("up", "must be 'y' or 'z', got '" + printable(up) + "'");
    py::gil_scoped_release release;
    return from_bvh_motion(load_bvh(path, up == "z" ? UpAxis::Z : UpAxis::Y));
  }, py::arg("path"), py::arg("up") = "y",
     "Reads a BVH file into a gmi.Motion: positions (F, J, 3), rotations (F, J, 4), ...; errors\n"
     "name the file and line.");
}
