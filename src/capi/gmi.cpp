// The C ABI (include/gmi/gmi.h) over the runtime: every entry point catches everything, so no
// exception crosses it, and hands out only opaque handles, C scalars and C strings.
#include "gmi/gmi.h"

#include <Eigen/Core>
#include <cmath>
#include <cstring>
#include <exception>
#include <filesystem>
#include <memory>
#include <new>
#include <optional>
#include <string>
#include <vector>

#include "gmi/core/error.hpp"
#include "gmi/core/io.hpp"
#include "gmi/runtime/expected_error.hpp"
#include "gmi/runtime/model.hpp"
#include "gmi/runtime/steer.hpp"
#include "gmi/runtime/synthesizer.hpp"
#include "gmi/motion/bvh_io.hpp"

struct gmi_model {
  std::shared_ptr<const gmi::Model> model;
};

struct gmi_synth {
  std::shared_ptr<const gmi::Model> model;
  gmi::Synthesizer synth;
  gmi::align::FloorPlacement start;
  double margin = 0.05;
  explicit gmi_synth(std::shared_ptr<const gmi::Model> m) : model(m), synth(std::move(m)) {}
};

struct gmi_steer {
  std::shared_ptr<const gmi::Model> model;
  gmi::Steer steer;
  std::vector<gmi::Vec3> gp;
  std::vector<gmi::Quat> gr;
  gmi_steer(std::shared_ptr<const gmi::Model> m, const gmi::SteerSettings& s,
            const gmi::SteerControl& c)
      : model(m), steer(std::move(m), s, c) {
    gp.resize(static_cast<std::size_t>(model->skeleton()->size()));
    gr.resize(gp.size());
  }
};

namespace {

thread_local std::string t_error;

// Sets this thread's message and returns the status, for `return failure(...)`.
gmi_status failure(gmi_status status, std::string message) {
  try {
    t_error = std::move(message);
  } catch (...) {
    // No memory for the message: keep the old one rather than throw across the boundary.
  }
  return status;
}

// Runs `body` (returning a gmi_status), mapping every exception to a status and a message:
// gmi::Error to `error_status` (what the call's gmi::Errors mean), std::bad_alloc to
// GMI_ERROR_MEMORY, anything else to GMI_ERROR_INTERNAL.
template <class Body>
gmi_status guarded(const char* function, gmi_status error_status, Body&& body) noexcept {
  try {
    return body();
  } catch (const gmi::Error& e) {
    return failure(error_status, e.what());
  } catch (const std::bad_alloc&) {
    return failure(GMI_ERROR_MEMORY, std::string(function) + ": out of memory");
  } catch (const std::exception& e) {
    return failure(GMI_ERROR_INTERNAL, std::string(function) + ": " + e.what());
  } catch (...) {
    return failure(GMI_ERROR_INTERNAL, std::string(function) + ": unknown exception");
  }
}

gmi_status null_argument(const char* function, const char* name) {
  return failure(GMI_ERROR_ARGUMENT, std::string(function) + ": " + name + " is NULL");
}

// For the queries that return a value: the model, or null (and the message) for a null handle.
const gmi::Model* model_of(const gmi_model* m, const char* function) {
  if (m && m->model) return m->model.get();
  failure(GMI_ERROR_ARGUMENT, std::string(function) + ": model is NULL");
  return nullptr;
}

bool in_range(int i, int n, const char* function, const char* what) {
  if (i >= 0 && i < n) return true;
  failure(GMI_ERROR_ARGUMENT, std::string(function) + ": " + what + " " + std::to_string(i) +
                                  " is outside 0.." + std::to_string(n - 1));
  return false;
}

// The control vector's size, finiteness (gmi::Error) and bounds against the synth's margin; sets
// *extrapolated. Returns GMI_OK or the out-of-bounds status with its message.
gmi_status check_control(gmi_synth* s, const double* control, const char* function,
                         bool* extrapolated) {
  const gmi::Model& m = *s->model;
  const Eigen::Map<const Eigen::VectorXd> c(control, m.dimension());
  const double excess = m.check_control(c);
  *extrapolated = excess > 0;
  // Beyond 1e15 ranges a double cannot tell c from c plus the whole range of the samples.
  if (excess > std::min(s->margin, 1e15)) {
    std::string bounds;
    for (int d = 0; d < m.dimension(); ++d)
      bounds += " " + m.axes()[d] + " [" + std::to_string(m.lower()[d]) + ", " +
                std::to_string(m.upper()[d]) + "]";
    return failure(GMI_ERROR_OUT_OF_BOUNDS,
                   std::string(function) + ": the control is outside the samples' bounds by " +
                       std::to_string(excess * 100) + "% of an axis's range (allowed " +
                       std::to_string(std::min(s->margin, 1e15) * 100) + "%); bounds:" + bounds +
                       " (hint: gmi_synth_set_margin allows more)");
  }
  return GMI_OK;
}

}  // namespace

extern "C" {

const char* gmi_version(void) { return GMI_VERSION_STRING; }

const char* gmi_last_error(void) { return t_error.c_str(); }

const char* gmi_status_name(gmi_status status) {
  switch (status) {
    case GMI_OK: return "GMI_OK";
    case GMI_ERROR_ARGUMENT: return "GMI_ERROR_ARGUMENT";
    case GMI_ERROR_IO: return "GMI_ERROR_IO";
    case GMI_ERROR_MODEL: return "GMI_ERROR_MODEL";
    case GMI_ERROR_OUT_OF_BOUNDS: return "GMI_ERROR_OUT_OF_BOUNDS";
    case GMI_ERROR_BUFFER: return "GMI_ERROR_BUFFER";
    case GMI_ERROR_MEMORY: return "GMI_ERROR_MEMORY";
    case GMI_ERROR_INTERNAL: return "GMI_ERROR_INTERNAL";
  }
  return "GMI_ERROR_UNKNOWN";
}

// ---- models

gmi_status gmi_model_load(const char* path, gmi_model** out) {
  if (!path) return null_argument("gmi_model_load", "path");
  if (!out) return null_argument("gmi_model_load", "out");
  std::string bytes;
  const gmi_status read = guarded("gmi_model_load", GMI_ERROR_IO, [&] {
    bytes = gmi::read_file(path);
    return GMI_OK;
  });
  if (read != GMI_OK) return read;
  return guarded("gmi_model_load", GMI_ERROR_MODEL, [&] {
    auto m = std::make_unique<gmi_model>();
    m->model = gmi::Model::deserialize(bytes, path);
    *out = m.release();
    return GMI_OK;
  });
}

gmi_status gmi_model_load_memory(const void* data, size_t size, gmi_model** out) {
  if (!data && size > 0) return null_argument("gmi_model_load_memory", "data");
  if (!out) return null_argument("gmi_model_load_memory", "out");
  return guarded("gmi_model_load_memory", GMI_ERROR_MODEL, [&] {
    auto m = std::make_unique<gmi_model>();
    m->model = gmi::Model::deserialize(
        size ? std::string(static_cast<const char*>(data), size) : std::string(), "<memory>");
    *out = m.release();
    return GMI_OK;
  });
}

void gmi_model_free(gmi_model* model) { delete model; }

const char* gmi_model_name(const gmi_model* model) {
  const gmi::Model* m = model_of(model, "gmi_model_name");
  return m ? m->name().c_str() : nullptr;
}

int gmi_model_dimension(const gmi_model* model) {
  const gmi::Model* m = model_of(model, "gmi_model_dimension");
  return m ? m->dimension() : 0;
}

const char* gmi_model_axis_name(const gmi_model* model, int axis) {
  const gmi::Model* m = model_of(model, "gmi_model_axis_name");
  if (!m || !in_range(axis, m->dimension(), "gmi_model_axis_name", "axis")) return nullptr;
  return m->axes()[static_cast<std::size_t>(axis)].c_str();
}

const char* gmi_model_axis_unit(const gmi_model* model, int axis) {
  const gmi::Model* m = model_of(model, "gmi_model_axis_unit");
  if (!m || !in_range(axis, m->dimension(), "gmi_model_axis_unit", "axis")) return nullptr;
  return m->units()[static_cast<std::size_t>(axis)].c_str();
}

gmi_status gmi_model_bounds(const gmi_model* model, double* lower, double* upper) {
  const gmi::Model* m = model_of(model, "gmi_model_bounds");
  if (!m) return GMI_ERROR_ARGUMENT;
  for (int d = 0; d < m->dimension(); ++d) {
    if (lower) lower[d] = m->lower()[d];
    if (upper) upper[d] = m->upper()[d];
  }
  return GMI_OK;
}

int gmi_model_samples(const gmi_model* model) {
  const gmi::Model* m = model_of(model, "gmi_model_samples");
  return m ? m->samples() : 0;
}

const char* gmi_model_sample_name(const gmi_model* model, int sample) {
  const gmi::Model* m = model_of(model, "gmi_model_sample_name");
  if (!m || !in_range(sample, m->samples(), "gmi_model_sample_name", "sample")) return nullptr;
  return m->sample_names()[static_cast<std::size_t>(sample)].c_str();
}

gmi_status gmi_model_sample_control(const gmi_model* model, int sample, double* control) {
  const gmi::Model* m = model_of(model, "gmi_model_sample_control");
  if (!m) return GMI_ERROR_ARGUMENT;
  if (!control) return null_argument("gmi_model_sample_control", "control");
  if (!in_range(sample, m->samples(), "gmi_model_sample_control", "sample"))
    return GMI_ERROR_ARGUMENT;
  for (int d = 0; d < m->dimension(); ++d) control[d] = m->controls()(sample, d);
  return GMI_OK;
}

double gmi_model_frame_rate(const gmi_model* model) {
  const gmi::Model* m = model_of(model, "gmi_model_frame_rate");
  return m ? 1.0 / m->frame_time() : 0.0;
}

int gmi_model_aligned_frames(const gmi_model* model) {
  const gmi::Model* m = model_of(model, "gmi_model_aligned_frames");
  return m ? m->frames() : 0;
}

int gmi_model_joints(const gmi_model* model) {
  const gmi::Model* m = model_of(model, "gmi_model_joints");
  return m ? m->skeleton()->size() : 0;
}

const char* gmi_model_joint_name(const gmi_model* model, int joint) {
  const gmi::Model* m = model_of(model, "gmi_model_joint_name");
  if (!m || !in_range(joint, m->skeleton()->size(), "gmi_model_joint_name", "joint"))
    return nullptr;
  return m->skeleton()->joint(joint).name.c_str();
}

int gmi_model_joint_parent(const gmi_model* model, int joint) {
  const gmi::Model* m = model_of(model, "gmi_model_joint_parent");
  if (!m || !in_range(joint, m->skeleton()->size(), "gmi_model_joint_parent", "joint")) return -1;
  return m->skeleton()->parent(joint);
}

gmi_status gmi_model_joint_offset(const gmi_model* model, int joint, double* offset) {
  const gmi::Model* m = model_of(model, "gmi_model_joint_offset");
  if (!m) return GMI_ERROR_ARGUMENT;
  if (!offset) return null_argument("gmi_model_joint_offset", "offset");
  if (!in_range(joint, m->skeleton()->size(), "gmi_model_joint_offset", "joint"))
    return GMI_ERROR_ARGUMENT;
  const gmi::Vec3& o = m->skeleton()->joint(joint).offset;
  for (int k = 0; k < 3; ++k) offset[k] = o[k];
  return GMI_OK;
}

char gmi_model_up_axis(const gmi_model* model) {
  const gmi::Model* m = model_of(model, "gmi_model_up_axis");
  if (!m) return '\0';
  return m->skeleton()->up() == gmi::UpAxis::Y ? 'y' : 'z';
}

int gmi_model_body_root(const gmi_model* model) {
  const gmi::Model* m = model_of(model, "gmi_model_body_root");
  return m ? m->body_root() : -1;
}

// ---- synthesis

gmi_status gmi_synth_create(const gmi_model* model, gmi_synth** out) {
  if (!model || !model->model) return null_argument("gmi_synth_create", "model");
  if (!out) return null_argument("gmi_synth_create", "out");
  return guarded("gmi_synth_create", GMI_ERROR_MODEL, [&] {
    *out = new gmi_synth(model->model);
    return GMI_OK;
  });
}

void gmi_synth_free(gmi_synth* synth) { delete synth; }

gmi_status gmi_synth_set_start(gmi_synth* synth, double floor_x, double floor_y,
                               double heading_degrees) {
  if (!synth) return null_argument("gmi_synth_set_start", "synth");
  if (!std::isfinite(floor_x) || !std::isfinite(floor_y) || !std::isfinite(heading_degrees))
    return failure(GMI_ERROR_ARGUMENT, "gmi_synth_set_start: the start is not finite");
  synth->start.floor = Eigen::Vector2d(floor_x, floor_y);
  // Reduced to (-180, 180] first (exactly), as gmi synth --heading does.
  synth->start.heading = std::remainder(heading_degrees, 360.0) * 3.14159265358979323846 / 180.0;
  return GMI_OK;
}

gmi_status gmi_synth_set_foot_lock(gmi_synth* synth, int on) {
  if (!synth) return null_argument("gmi_synth_set_foot_lock", "synth");
  synth->synth.set_foot_lock(on != 0);
  return GMI_OK;
}

gmi_status gmi_synth_set_margin(gmi_synth* synth, double margin) {
  if (!synth) return null_argument("gmi_synth_set_margin", "synth");
  if (!(margin >= 0))
    return failure(GMI_ERROR_ARGUMENT, "gmi_synth_set_margin: the margin must be >= 0, got " +
                                           std::to_string(margin));
  synth->margin = margin;
  return GMI_OK;
}

gmi_status gmi_synth_frame_count(gmi_synth* synth, const double* control, int* frames) {
  if (!synth) return null_argument("gmi_synth_frame_count", "synth");
  if (!control) return null_argument("gmi_synth_frame_count", "control");
  if (!frames) return null_argument("gmi_synth_frame_count", "frames");
  return guarded("gmi_synth_frame_count", GMI_ERROR_ARGUMENT, [&] {
    bool extrapolated = false;
    if (gmi_status s = check_control(synth, control, "gmi_synth_frame_count", &extrapolated))
      return s;
    synth->synth.set_control(Eigen::Map<const Eigen::VectorXd>(control, synth->model->dimension()));
    *frames = synth->synth.output_frames();
    return GMI_OK;
  });
}

gmi_status gmi_synthesize(gmi_synth* synth, const double* control, int capacity,
                          double* rotations, double* translations, double* positions,
                          int* frames, unsigned* flags) {
  if (!synth) return null_argument("gmi_synthesize", "synth");
  if (!control) return null_argument("gmi_synthesize", "control");
  if (!rotations) return null_argument("gmi_synthesize", "rotations");
  if (!frames) return null_argument("gmi_synthesize", "frames");
  return guarded("gmi_synthesize", GMI_ERROR_ARGUMENT, [&] {
    bool extrapolated = false;
    if (gmi_status s = check_control(synth, control, "gmi_synthesize", &extrapolated)) return s;
    const gmi::Model& m = *synth->model;
    const gmi::Motion motion = synth->synth.synthesize(
        Eigen::Map<const Eigen::VectorXd>(control, m.dimension()), synth->start);
    if (motion.frames > capacity)
      return failure(GMI_ERROR_BUFFER, "gmi_synthesize: the motion has " +
                                           std::to_string(motion.frames) +
                                           " frames, the buffers hold " +
                                           std::to_string(capacity) +
                                           " (hint: ask gmi_synth_frame_count first)");
    const std::size_t J = static_cast<std::size_t>(motion.joints());
    const std::size_t poses = static_cast<std::size_t>(motion.frames) * J;
    for (std::size_t i = 0; i < poses; ++i) {
      const gmi::Quat& q = motion.rotations[i];
      rotations[4 * i + 0] = q.x();
      rotations[4 * i + 1] = q.y();
      rotations[4 * i + 2] = q.z();
      rotations[4 * i + 3] = q.w();
    }
    if (translations)
      for (std::size_t i = 0; i < poses; ++i)
        for (int k = 0; k < 3; ++k) translations[3 * i + k] = motion.translations[i][k];
    if (positions) {
      std::vector<gmi::Vec3> p(J);
      std::vector<gmi::Quat> r(J);
      for (int f = 0; f < motion.frames; ++f) {
        const std::size_t first = static_cast<std::size_t>(f) * J;
        gmi::forward_kinematics(*m.skeleton(), &motion.translations[first],
                                &motion.rotations[first], p.data(), r.data());
        for (std::size_t j = 0; j < J; ++j)
          for (int k = 0; k < 3; ++k) positions[3 * (first + j) + k] = p[j][k];
      }
    }
    *frames = motion.frames;
    if (flags)
      *flags = (synth->synth.length_clamped() ? GMI_FLAG_LENGTH_CLAMPED : 0u) |
               (extrapolated ? GMI_FLAG_EXTRAPOLATED : 0u);
    return GMI_OK;
  });
}

gmi_status gmi_synth_rho(gmi_synth* synth, const double* control, double* rho,
                         double* rho_per_frame) {
  if (!synth) return null_argument("gmi_synth_rho", "synth");
  if (!control) return null_argument("gmi_synth_rho", "control");
  if (!rho) return null_argument("gmi_synth_rho", "rho");
  return guarded("gmi_synth_rho", GMI_ERROR_ARGUMENT, [&] {
    bool extrapolated = false;
    if (gmi_status s = check_control(synth, control, "gmi_synth_rho", &extrapolated)) return s;
    const gmi::Model& m = *synth->model;
    synth->synth.set_control(Eigen::Map<const Eigen::VectorXd>(control, m.dimension()));
    *rho = synth->synth.reliability();
    if (rho_per_frame)
      synth->synth.reliability_per_frame(Eigen::Map<Eigen::VectorXd>(rho_per_frame, m.frames()));
    return GMI_OK;
  });
}

gmi_status gmi_synth_expected_error(gmi_synth* synth, const double* control, double* pose,
                                    double* control_error) {
  if (!synth) return null_argument("gmi_synth_expected_error", "synth");
  if (!control) return null_argument("gmi_synth_expected_error", "control");
  if (!pose) return null_argument("gmi_synth_expected_error", "pose");
  return guarded("gmi_synth_expected_error", GMI_ERROR_ARGUMENT, [&] {
    bool extrapolated = false;
    if (gmi_status s = check_control(synth, control, "gmi_synth_expected_error", &extrapolated))
      return s;
    // The model's ErrorModel: calibrated on the first call of any handle over the model.
    const gmi::Model& m = *synth->model;
    // The control's seen part measured on the motion at `control` (synthesized here, placed at
    // the origin).
    const gmi::ExpectedError e = m.error_model().measured_at(
        synth->synth, Eigen::Map<const Eigen::VectorXd>(control, m.dimension()));
    pose[0] = e.pose.expected;
    pose[1] = e.pose.lower;
    pose[2] = e.pose.upper;
    if (control_error) {
      control_error[0] = e.control.expected;
      control_error[1] = e.control.lower;
      control_error[2] = e.control.upper;
    }
    return GMI_OK;
  });
}

gmi_status gmi_synth_weights(gmi_synth* synth, const double* control, int frame,
                             double* weights) {
  if (!synth) return null_argument("gmi_synth_weights", "synth");
  if (!control) return null_argument("gmi_synth_weights", "control");
  if (!weights) return null_argument("gmi_synth_weights", "weights");
  const gmi::Model& m = *synth->model;
  if (!in_range(frame, m.frames(), "gmi_synth_weights", "frame")) return GMI_ERROR_ARGUMENT;
  return guarded("gmi_synth_weights", GMI_ERROR_ARGUMENT, [&] {
    bool extrapolated = false;
    if (gmi_status s = check_control(synth, control, "gmi_synth_weights", &extrapolated)) return s;
    synth->synth.set_control(Eigen::Map<const Eigen::VectorXd>(control, m.dimension()));
    synth->synth.weights(frame, Eigen::Map<Eigen::VectorXd>(weights, m.samples()));
    return GMI_OK;
  });
}

gmi_status gmi_write_bvh(const gmi_model* model, const char* path, int frames,
                         const double* rotations, const double* translations) {
  const gmi::Model* m = model_of(model, "gmi_write_bvh");
  if (!m) return GMI_ERROR_ARGUMENT;
  if (!path) return null_argument("gmi_write_bvh", "path");
  if (!rotations) return null_argument("gmi_write_bvh", "rotations");
  if (frames < 1)
    return failure(GMI_ERROR_ARGUMENT,
                   "gmi_write_bvh: a motion needs at least one frame, got " + std::to_string(frames));
  gmi::Motion motion;
  const gmi_status built = guarded("gmi_write_bvh", GMI_ERROR_ARGUMENT, [&] {
    const int J = m->skeleton()->size();
    gmi::check_motion_size("gmi_write_bvh", frames, J);
    motion = gmi::Motion::rest(m->skeleton(), frames, m->frame_time());
    const std::size_t poses = static_cast<std::size_t>(frames) * static_cast<std::size_t>(J);
    for (std::size_t i = 0; i < poses; ++i) {
      const double* q = rotations + 4 * i;
      const double* t = translations ? translations + 3 * i : nullptr;
      bool finite = std::isfinite(q[0]) && std::isfinite(q[1]) && std::isfinite(q[2]) &&
                    std::isfinite(q[3]);
      if (t) finite = finite && std::isfinite(t[0]) && std::isfinite(t[1]) && std::isfinite(t[2]);
      const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
      if (!finite || !(norm > 0.5 && norm < 2))
        return failure(GMI_ERROR_ARGUMENT,
                       "gmi_write_bvh: frame " + std::to_string(i / J) + ", joint " +
                           std::to_string(i % J) +
                           (finite ? ": the rotation is not a unit quaternion"
                                   : ": a value is not finite"));
      // Kept as given when unit to rounding (gmi_synthesize's are), so that the file is the
      // one gmi synth writes; else normalized.
      const gmi::Quat r(q[3], q[0], q[1], q[2]);
      motion.rotations[i] = std::abs(norm - 1) < 1e-12 ? r : r.normalized();
      if (t) motion.translations[i] = gmi::Vec3(t[0], t[1], t[2]);
    }
    return GMI_OK;
  });
  if (built != GMI_OK) return built;
  return guarded("gmi_write_bvh", GMI_ERROR_IO, [&] {
    gmi::save_bvh(motion, path);
    return GMI_OK;
  });
}

}  // extern "C"

namespace {

constexpr double kDegree = 3.14159265358979323846 / 180.0;

// The C control as the runtime's, or false (and the message) for an unknown kind.
bool steer_control(const char* function, int kind, double a, double b, gmi::SteerControl& out) {
  switch (kind) {
    case GMI_STEER_AXES:
      out = gmi::SteerControl::axes(a, b);
      return true;
    case GMI_STEER_HEADING_SPEED:
      out = gmi::SteerControl::heading_speed(std::isfinite(a) ? std::remainder(a, 360.0) * kDegree : a, b);
      return true;
    case GMI_STEER_TARGET:
      out = gmi::SteerControl::target(a, b);
      return true;
    default:
      failure(GMI_ERROR_ARGUMENT, std::string(function) + ": control kind " + std::to_string(kind) +
                                      " is not GMI_STEER_AXES, _HEADING_SPEED or _TARGET");
      return false;
  }
}

bool steer_start(const char* function, double x, double y, double heading_degrees,
                 gmi::align::FloorPlacement& out) {
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(heading_degrees)) {
    failure(GMI_ERROR_ARGUMENT, std::string(function) + ": the start is not finite");
    return false;
  }
  out.floor = Eigen::Vector2d(x, y);
  out.heading = std::remainder(heading_degrees, 360.0) * kDegree;
  return true;
}

}  // namespace

gmi_status gmi_steer_create(const gmi_model* model, double start_x, double start_y,
                            double heading_degrees, unsigned options, int kind, double a, double b,
                            gmi_steer** out) {
  if (!model || !model->model) return null_argument("gmi_steer_create", "model");
  if (!out) return null_argument("gmi_steer_create", "out");
  gmi::SteerSettings s;
  gmi::SteerControl c;
  if (!steer_start("gmi_steer_create", start_x, start_y, heading_degrees, s.start) ||
      !steer_control("gmi_steer_create", kind, a, b, c))
    return GMI_ERROR_ARGUMENT;
  if (options & ~15u)
    return failure(GMI_ERROR_ARGUMENT, "gmi_steer_create: unknown option bits " +
                                           std::to_string(options & ~15u));
  s.policy = options & GMI_STEER_RESYNTHESIZE ? gmi::SteerSwitch::Resynthesize
                                              : gmi::SteerSwitch::NextStride;
  s.foot_lock = !(options & GMI_STEER_NO_FOOT_LOCK);
  s.extrapolate = options & GMI_STEER_EXTRAPOLATE;
  if (options & GMI_STEER_NO_WARP) s.warp = 0;
  if (!std::isfinite(a) || !std::isfinite(b))
    return failure(GMI_ERROR_ARGUMENT, "gmi_steer_create: the control is not finite");
  return guarded("gmi_steer_create", GMI_ERROR_MODEL, [&] {
    *out = new gmi_steer(model->model, s, c);
    return GMI_OK;
  });
}

void gmi_steer_free(gmi_steer* steer) { delete steer; }

gmi_status gmi_steer_reset(gmi_steer* steer, double start_x, double start_y,
                           double heading_degrees, int kind, double a, double b) {
  if (!steer) return null_argument("gmi_steer_reset", "steer");
  gmi::align::FloorPlacement start;
  gmi::SteerControl c;
  if (!steer_start("gmi_steer_reset", start_x, start_y, heading_degrees, start) ||
      !steer_control("gmi_steer_reset", kind, a, b, c))
    return GMI_ERROR_ARGUMENT;
  return guarded("gmi_steer_reset", GMI_ERROR_ARGUMENT, [&] {
    steer->steer.reset(start, c);
    return GMI_OK;
  });
}

gmi_status gmi_steer_advance(gmi_steer* steer, double dt, int kind, double a, double b,
                             double* rho, unsigned* flags) {
  if (!steer) return null_argument("gmi_steer_advance", "steer");
  gmi::SteerControl c;
  if (!steer_control("gmi_steer_advance", kind, a, b, c)) return GMI_ERROR_ARGUMENT;
  return guarded("gmi_steer_advance", GMI_ERROR_ARGUMENT, [&] {
    const gmi::SteerFrame& f = steer->steer.advance(dt, c);
    if (rho) *rho = f.rho;
    if (flags)
      *flags = (f.clamped ? GMI_STEER_FLAG_CLAMPED : 0u) |
               (f.extrapolated ? GMI_STEER_FLAG_EXTRAPOLATED : 0u) |
               (f.switched ? GMI_STEER_FLAG_SWITCHED : 0u) |
               (f.blending ? GMI_STEER_FLAG_BLENDING : 0u) |
               (f.contact[0] ? GMI_STEER_FLAG_LEFT_CONTACT : 0u) |
               (f.contact[1] ? GMI_STEER_FLAG_RIGHT_CONTACT : 0u);
    return GMI_OK;
  });
}

gmi_status gmi_steer_pose(gmi_steer* steer, double* rotations, double* translations,
                          double* positions, double* root) {
  if (!steer) return null_argument("gmi_steer_pose", "steer");
  const gmi::SteerFrame& f = steer->steer.frame();
  for (int j = 0; j < f.joints; ++j) {
    if (rotations) {
      const gmi::Quat& q = f.rotations[j];
      double* r = rotations + 4 * j;
      r[0] = q.x(), r[1] = q.y(), r[2] = q.z(), r[3] = q.w();
    }
    if (translations)
      for (int k = 0; k < 3; ++k) translations[3 * j + k] = f.translations[j][k];
  }
  if (positions) {
    gmi::forward_kinematics(*steer->model->skeleton(), f.translations, f.rotations,
                            steer->gp.data(), steer->gr.data());
    for (int j = 0; j < f.joints; ++j)
      for (int k = 0; k < 3; ++k) positions[3 * j + k] = steer->gp[static_cast<std::size_t>(j)][k];
  }
  if (root) {
    for (int k = 0; k < 3; ++k) root[k] = f.root_position[k];
    root[3] = f.root_rotation.x(), root[4] = f.root_rotation.y(), root[5] = f.root_rotation.z(),
    root[6] = f.root_rotation.w();
  }
  return GMI_OK;
}

double gmi_steer_time(const gmi_steer* steer) {
  if (!steer) {
    failure(GMI_ERROR_ARGUMENT, "gmi_steer_time: steer is NULL");
    return -1;
  }
  return steer->steer.frame().time;
}

gmi_status gmi_steer_set_declared(gmi_steer* steer, const double* values, int count) {
  if (!steer) return null_argument("gmi_steer_set_declared", "steer");
  if (!values && count > 0) return null_argument("gmi_steer_set_declared", "values");
  return guarded("gmi_steer_set_declared", GMI_ERROR_ARGUMENT, [&] {
    if (count < 0) gmi::fail("gmi_steer_set_declared", "count " + std::to_string(count) + " is negative");
    steer->steer.set_declared(std::span<const double>(values, static_cast<std::size_t>(count)));
    return GMI_OK;
  });
}

gmi_status gmi_steer_window_control(const gmi_steer* steer, double* control) {
  if (!steer) return null_argument("gmi_steer_window_control", "steer");
  if (!control) return null_argument("gmi_steer_window_control", "control");
  const Eigen::Vector2d c = steer->steer.window_control();
  control[0] = c[0], control[1] = c[1];
  return GMI_OK;
}
