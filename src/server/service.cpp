// gmi serve's request handlers: JSON in, JSON out (service.hpp).

#include "gmi/server/service.hpp"

#include "gmi/runtime/extract.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <new>
#include <nlohmann/json.hpp>
#include <sstream>

#include "gmi/align/contacts.hpp"
#include "gmi/bvh/document.hpp"
#include "gmi/core/error.hpp"
#include "gmi/core/io.hpp"
#include "gmi/interp/character.hpp"
#include "gmi/runtime/extract.hpp"
#include "gmi/runtime/kernel_series.hpp"
#include "gmi/runtime/reliability_grid.hpp"
#include "gmi/motion/bvh_io.hpp"
#include "gmi/server/limits.hpp"

namespace gmi::server {

using json = nlohmann::ordered_json;

namespace {

// A bad request, turned into error_reply by handle().
struct BadRequest {
  int status;
  std::string field, message, hint;
};

[[noreturn]] void bad(const std::string& field, const std::string& message,
                      const std::string& hint = {}, int status = 400) {
  throw BadRequest{status, field, message, hint};
}

Reply json_reply(const json& j, int status = 200) {
  Reply r;
  r.status = status;
  r.body = j.dump(-1, ' ', false, json::error_handler_t::replace);
  return r;
}

// Rounded to `step` (positions to 1e-3 file units, weights to 1e-4) so that the JSON stays short;
// nlohmann writes the shortest text that reads back the same double.
double rounded(double x, double step) {
  return std::round(x / step) * step;
}

json vector_json(const Eigen::Ref<const Eigen::VectorXd>& v) {
  json a = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

// The body as a JSON object whose keys are all among `allowed`.
json parse_object(std::string_view body, std::initializer_list<std::string_view> allowed) {
  if (body.size() > limits::kMaxBodyBytes)
    bad("body", "request body of " + std::to_string(body.size()) + " bytes is too large",
        "at most " + std::to_string(limits::kMaxBodyBytes) + " bytes", 413);
  // nlohmann's parser takes a NUL byte for the end of its input and would accept what follows
  // unread; JSON has no NUL outside a string, and inside one it must be escaped.
  if (const std::size_t nul = body.find('\0'); nul != std::string_view::npos)
    bad("body", "malformed JSON at byte " + std::to_string(nul + 1) + ": a NUL byte",
        "send one JSON object and nothing after it");
  json j;
  try {
    j = json::parse(body.begin(), body.end());
  } catch (const json::parse_error& e) {
    bad("body", "malformed JSON at byte " + std::to_string(e.byte),
        "send one JSON object, e.g. {\"control\": [120, 90]}");
  } catch (const json::exception&) {  // e.g. a number too large for a double (1e400)
    bad("body", "a number in the body is out of range",
        "send finite numbers within the double range");
  }
  if (!j.is_object()) bad("body", "expected a JSON object, got " + std::string(j.type_name()));
  for (const auto& [key, value] : j.items()) {
    (void)value;
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      std::string names;
      for (auto a : allowed) names += (names.empty() ? "" : ", ") + std::string(a);
      bad(printable(key), "unknown field", "the fields are: " + names);
    }
  }
  return j;
}

double finite_number(const json& v, const std::string& field) {
  if (!v.is_number()) bad(field, "expected a number, got " + std::string(v.type_name()));
  const double x = v.get<double>();
  if (!std::isfinite(x)) bad(field, "not a finite number");
  return x;
}

bool flag(const json& j, const char* key) {
  if (!j.contains(key)) return false;
  if (!j[key].is_boolean())
    bad(key, "expected true or false, got " + std::string(j[key].type_name()));
  return j[key].get<bool>();
}

long integer(const json& j, const char* key, long fallback, long lo, long hi) {
  if (!j.contains(key)) return fallback;
  const json& v = j[key];
  if (!v.is_number()) bad(key, "expected an integer, got " + std::string(v.type_name()));
  const double x = v.get<double>();
  if (!std::isfinite(x) || x != std::floor(x)) bad(key, "expected an integer");
  if (x < static_cast<double>(lo) || x > static_cast<double>(hi))
    bad(key, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]",
        key[0] == 'n' ? "a grid has at most " + std::to_string(limits::kMaxGridCells) + " cells"
                      : std::string());
  return static_cast<long>(x);
}

// A vector of exactly D finite numbers under `key` (D = the model's dimension).
Eigen::VectorXd control_vector(const json& j, const char* key, const Model& model) {
  if (!j.contains(key)) bad(key, "missing", "send the control vector, e.g. [120, 90]");
  const json& a = j[key];
  const int d = model.dimension();
  if (!a.is_array()) bad(key, "expected an array of " + std::to_string(d) + " numbers");
  if (static_cast<long>(a.size()) != d)
    bad(key,
        "wrong dimension: expected " + std::to_string(d) + " numbers, got " +
            std::to_string(a.size()),
        "one number per control axis");
  Eigen::VectorXd c(d);
  for (int i = 0; i < d; ++i)
    c[i] = finite_number(a[static_cast<std::size_t>(i)],
                         std::string(key) + "[" + std::to_string(i) + "]");
  return c;
}

// The request's control vector, checked against the samples' bounds. Returns the excess
// (Model::check_control).
double checked_control(const json& j, const Model& model, Eigen::VectorXd& c) {
  c = control_vector(j, "control", model);
  const bool allow = flag(j, "allow_extrapolation");
  const double excess = model.check_control(c);
  const double margin = allow ? limits::kMaxExtrapolation : limits::kBoundsMargin;
  if (excess > margin) {
    std::ostringstream os;
    os << "outside the samples' bounds by " << excess * 100 << "% of an axis's range (allowed "
       << margin * 100 << "%); bounds:";
    for (int d = 0; d < model.dimension(); ++d)
      os << " " << model.axes()[d] << " [" << model.lower()[d] << ", " << model.upper()[d] << "]";
    bad("control", os.str(),
        allow ? "stay within one axis range of the bounds"
              : "send \"allow_extrapolation\": true to go up to one axis range outside");
  }
  return excess;
}

// Weights (T x N, rounded) and rho of the synthesizer's current control.
void add_weights(Synthesizer& s, json& out) {
  const Model& m = s.model();
  const int T = m.frames(), N = m.samples();
  Eigen::VectorXd rho(T), b(N);
  s.reliability_per_frame(rho);
  out["rho"] = s.reliability();
  json per_frame = json::array();
  for (int t = 0; t < T; ++t) per_frame.push_back(rounded(rho[t], 1e-6));
  out["rho_per_frame"] = std::move(per_frame);
  json w = json::array();
  for (int t = 0; t < T; ++t) {
    s.weights(t, b);
    json row = json::array();
    for (int i = 0; i < N; ++i) row.push_back(rounded(b[i], 1e-4));
    w.push_back(std::move(row));
  }
  out["weights"] = std::move(w);
}

// Content types. Every one the page needs at size (JSON, JavaScript) is written with a charset
// parameter: cpp-httplib 0.11 compresses text/* and the exact "application/json" with brotli at its
// highest quality when the client accepts it, which takes seconds for three.js and far longer than
// sending it over loopback (docs/serve.md); with a parameter it sends the bytes as they are.
std::string mime_type(const std::filesystem::path& p) {
  const std::string e = p.extension().string();
  if (e == ".html") return "text/html; charset=utf-8";
  if (e == ".js" || e == ".mjs") return "application/javascript; charset=utf-8";
  if (e == ".css") return "text/css; charset=utf-8";
  if (e == ".json" || e == ".map") return kJsonType;
  if (e == ".png") return "image/png";
  if (e == ".svg") return "image/svg+xml";
  if (e == ".ico") return "image/x-icon";
  if (e == ".txt") return "text/plain; charset=utf-8";
  if (e == ".wasm") return "application/wasm";  // the page's runtime (compiled while it streams)
  return "application/octet-stream";
}

int hex_digit(char ch) {
  if (ch >= '0' && ch <= '9') return ch - '0';
  if (ch >= 'a' && ch <= 'f') return ch - 'a' + 10;
  if (ch >= 'A' && ch <= 'F') return ch - 'A' + 10;
  return -1;
}

// Is `p` (canonical) inside `root` (canonical), component by component?
bool inside(const std::filesystem::path& root, const std::filesystem::path& p) {
  auto r = root.begin(), q = p.begin();
  for (; r != root.end(); ++r, ++q)
    if (q == p.end() || *r != *q) return false;
  return true;
}

}  // namespace

Reply error_reply(int status, const std::string& field, const std::string& message,
                  const std::string& hint) {
  json e;
  e["field"] = field;
  e["message"] = message;
  e["hint"] = hint;
  json j;
  j["error"] = std::move(e);
  return json_reply(j, status);
}

// --- SynthesizerPool

SynthesizerPool::Lease::~Lease() {
  if (!s_) return;
  std::lock_guard<std::mutex> lock(pool_->mutex_);
  pool_->free_.push_back(std::move(s_));
}

SynthesizerPool::Lease SynthesizerPool::acquire() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!free_.empty()) {
      auto s = std::move(free_.back());
      free_.pop_back();
      return Lease(*this, std::move(s));
    }
    ++created_;
  }
  return Lease(*this, std::make_unique<Synthesizer>(model_));  // made outside the lock
}

int SynthesizerPool::created() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return created_;
}

// --- StaticFiles

StaticFiles::StaticFiles(const std::filesystem::path& root) {
  std::error_code ec;
  if (!std::filesystem::is_directory(root, ec))
    fail(root.string(), "no such folder", "pass --static DIR with the page's files (index.html)");
  root_ = std::filesystem::canonical(root);
}

Reply StaticFiles::serve(std::string_view target) const {
  const std::string shown = printable(target.substr(0, 200));
  if (target.empty() || target.front() != '/')
    return error_reply(400, "target", "'" + shown + "' is not an absolute path");
  const std::size_t end = target.find_first_of("?#");
  const std::string_view raw = target.substr(0, end);
  // Percent-decoding, strict: a malformed escape or a decoded control byte is refused.
  std::string path;
  for (std::size_t i = 0; i < raw.size(); ++i) {
    char ch = raw[i];
    if (ch == '%') {
      if (i + 2 >= raw.size())
        return error_reply(400, "target", "'" + shown + "' has a truncated percent escape");
      const int hi = hex_digit(raw[i + 1]), lo = hex_digit(raw[i + 2]);
      if (hi < 0 || lo < 0)
        return error_reply(400, "target", "'" + shown + "' has a malformed percent escape");
      ch = static_cast<char>(hi * 16 + lo);
      i += 2;
    }
    if (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f)
      return error_reply(400, "target", "'" + shown + "' contains a control byte");
    if (ch == '\\') return error_reply(400, "target", "'" + shown + "' contains a backslash");
    path += ch;
  }
  // Segments: "." and ".." are refused (whether sent plainly or encoded); names starting with a dot
  // are hidden.
  std::filesystem::path rel;
  std::size_t pos = 1;
  while (pos <= path.size()) {
    std::size_t slash = path.find('/', pos);
    if (slash == std::string::npos) slash = path.size();
    const std::string seg = path.substr(pos, slash - pos);
    pos = slash + 1;
    if (seg.empty()) continue;
    if (seg == "." || seg == "..")
      return error_reply(400, "target", "'" + shown + "' has a '" + seg + "' segment",
                         "static files are served only from the page's folder");
    if (seg.front() == '.') return error_reply(404, "target", "'" + shown + "' not found");
    rel /= seg;
  }
  if (rel.empty()) rel = "index.html";
  std::error_code ec;
  std::filesystem::path file = std::filesystem::weakly_canonical(root_ / rel, ec);
  // A path that cannot be resolved (a name too long for the file system, a loop of links) names
  // no file; only one that resolves outside the folder is "outside".
  if (ec) return error_reply(404, "target", "'" + shown + "' not found");
  if (!inside(root_, file))
    return error_reply(403, "target", "'" + shown + "' is outside the page's folder");
  if (std::filesystem::is_directory(file, ec)) file /= "index.html";
  if (!std::filesystem::is_regular_file(file, ec))
    return error_reply(404, "target", "'" + shown + "' not found");
  const auto size = std::filesystem::file_size(file, ec);
  if (ec || size > limits::kMaxStaticFileBytes)
    return error_reply(404, "target", "'" + shown + "' not found");
  Reply r;
  try {
    r.body = read_file(file, limits::kMaxStaticFileBytes);
  } catch (const Error&) {
    return error_reply(404, "target", "'" + shown + "' not found");
  }
  r.content_type = mime_type(file);
  r.headers.emplace_back("Cache-Control", "no-cache");
  return r;
}

// --- Service

Service::Service(std::shared_ptr<const Model> model,
                 std::optional<std::filesystem::path> static_root)
    : model_(std::move(model)), pool_(model_) {
  if (static_root) static_.emplace(*static_root);
  // One synthesizer made now: a model whose own samples cannot be synthesized (ModelFault) is
  // refused before the server listens, and the first request does not pay for it.
  { auto warm = pool_.acquire(); }
  const Model& m = *model_;
  json j;
  j["name"] = m.name();
  j["mode"] = std::string(to_string(m.mode()));
  // The stable exponent as a number; a spherical model has no exponent: null, and "shape" says so.
  const bool spherical = m.shape().type == geostat::ModelType::spherical;
  j["shape"] = spherical ? "spherical" : "stable";
  if (spherical)
    j["p"] = nullptr;
  else
    j["p"] = m.shape().p;
  j["samples"] = m.samples();
  j["dimension"] = m.dimension();
  j["frames"] = m.frames();
  j["frame_time"] = m.frame_time();
  j["axes"] = m.axes();
  j["units"] = m.units();
  j["lower"] = vector_json(m.lower());
  j["upper"] = vector_json(m.upper());
  j["scales"] = vector_json(m.scales());
  j["reference"] = m.reference();
  json samples = json::array();
  for (int i = 0; i < m.samples(); ++i) {
    json s;
    s["name"] = m.sample_names()[static_cast<std::size_t>(i)];
    s["control"] = vector_json(m.controls().row(i).transpose());
    samples.push_back(std::move(s));
  }
  j["sample_list"] = std::move(samples);
  const Skeleton& sk = *m.skeleton();
  json joints = json::array();
  for (int i = 0; i < sk.size(); ++i)
    joints.push_back({{"name", sk.joint(i).name}, {"parent", sk.parent(i)}});
  json skel;
  skel["joints"] = std::move(joints);
  skel["body_root"] = m.body_root();
  skel["up"] = sk.up() == UpAxis::Y ? "y" : "z";
  if (auto feet = align::guess_feet(sk))
    skel["feet"] = {{"left", feet->left}, {"right", feet->right}};
  else
    skel["feet"] = nullptr;
  j["skeleton"] = std::move(skel);
  j["limits"] = {{"body_bytes", limits::kMaxBodyBytes},
                 {"grid_cells", limits::kMaxGridCells},
                 {"grid_axis_cells", limits::kMaxGridAxisCells},
                 {"bounds_margin", limits::kBoundsMargin},
                 {"max_extrapolation", limits::kMaxExtrapolation}};
  summary_ = j.dump(-1, ' ', false, json::error_handler_t::replace);
  model_bytes_ = m.serialize();
  // The model's character, made once (the samples' skinned mesh re-read from their glTF files, or
  // the generated body); a skeleton without a bone to put a body on has none (404).
  try {
    character_ = model_character(m).glb;
  } catch (const Error& e) {
    character_error_ = e.what();
  }
}

Reply Service::model_summary() const {
  Reply r;
  r.body = summary_;
  return r;
}

Reply Service::model_file() const {
  Reply r;
  r.content_type = "application/octet-stream";
  r.body = model_bytes_;
  return r;
}

Reply Service::character_file() const {
  if (character_.empty())
    return error_reply(404, "character", "the model has no character: " + character_error_,
                       "the page draws its skeleton");
  Reply r;
  r.content_type = "model/gltf-binary";
  r.body = character_;
  return r;
}

Reply Service::handle(std::string_view method, std::string_view target, std::string_view body) {
  try {
    if (target.size() > limits::kMaxTargetBytes)
      return error_reply(414, "target", "request target too long",
                         "at most " + std::to_string(limits::kMaxTargetBytes) + " bytes");
    const std::string_view path = target.substr(0, target.find_first_of("?#"));
    if (path.substr(0, 5) == "/api/" || path == "/api") {
      struct Route {
        std::string_view path, method;
      };
      static constexpr Route routes[] = {{"/api/model", "GET"},
                                         {"/api/model.gmi", "GET"},
                                         {"/api/character.glb", "GET"},
                                         {"/api/synthesize", "POST"},
                                         {"/api/weights", "POST"},
                                         {"/api/grid", "POST"},
                                         {"/api/variogram", "POST"}};
      for (const Route& r : routes) {
        if (path != r.path) continue;
        if (method != r.method && !(method == "HEAD" && r.method == "GET")) {
          Reply e = error_reply(405, "method",
                                std::string(r.path) + " takes " + std::string(r.method) + ", not " +
                                    printable(method.substr(0, 20)));
          e.headers.emplace_back("Allow", std::string(r.method));
          return e;
        }
        if (path == "/api/model") return model_summary();
        if (path == "/api/model.gmi") return model_file();
        if (path == "/api/character.glb") return character_file();
        if (path == "/api/synthesize") return synthesize(body);
        if (path == "/api/weights") return weights(body);
        if (path == "/api/grid") return grid(body);
        return variogram(body);
      }
      return error_reply(404, "target", "no API route '" + printable(path.substr(0, 200)) + "'",
                         "routes: /api/model, /api/model.gmi, /api/character.glb, /api/synthesize, "
                         "/api/weights, "
                         "/api/grid, "
                         "/api/variogram");
    }
    if (method != "GET" && method != "HEAD")
      return error_reply(405, "method", "static files take GET");
    if (!static_)
      return error_reply(404, "target", "no page folder is served", "gmi serve --static DIR");
    return static_->serve(target);
  } catch (const BadRequest& e) {
    return error_reply(e.status, e.field, e.message, e.hint);
  } catch (const ModelFault& e) {
    return error_reply(500, "model", e.what());
  } catch (const Error& e) {
    return error_reply(400, "request", e.what());
  } catch (const std::bad_alloc&) {
    return error_reply(503, "request", "out of memory");
  } catch (const std::exception& e) {
    return error_reply(500, "request", std::string("internal error: ") + e.what());
  }
}

Reply Service::synthesize(std::string_view body) {
  try {
    const json j = parse_object(body, {"control", "bvh", "allow_extrapolation"});
    Eigen::VectorXd c;
    const double excess = checked_control(j, *model_, c);
    const bool want_bvh = flag(j, "bvh");
    auto s = pool_.acquire();
    const Motion motion = s->synthesize(c);
    if (motion.frames > limits::kMaxResponseFrames)
      bad("control", "the synthesized motion has " + std::to_string(motion.frames) +
                         " frames, more than " + std::to_string(limits::kMaxResponseFrames));
    json out;
    out["control"] = vector_json(c);
    out["excess"] = excess;
    out["frames"] = motion.frames;
    out["frame_time"] = motion.frame_time;
    out["joints"] = motion.joints();
    out["length_clamped"] = s->length_clamped();
    const Eigen::MatrixXd p = joint_positions(motion);  // frames x 3J
    // Never a 200 with null positions.
    if (!p.allFinite())
      return error_reply(500, "model", "the synthesized joint positions are not finite numbers",
                         "the model's coefficients overflow at this control; rebuild it");
    json positions = json::array();
    for (Eigen::Index f = 0; f < p.rows(); ++f) {
      json row = json::array();
      for (Eigen::Index k = 0; k < p.cols(); ++k) row.push_back(rounded(p(f, k), 1e-3));
      positions.push_back(std::move(row));
    }
    out["positions"] = std::move(positions);
    json aligned = json::array();
    for (int f = 0; f < motion.frames; ++f)
      aligned.push_back(
          std::clamp(static_cast<int>(std::lround(s->aligned_time(f))), 0, model_->frames() - 1));
    out["aligned_frame"] = std::move(aligned);
    json contacts = json::object();
    if (auto feet = align::guess_feet(*motion.skeleton)) {
      for (auto [side, joint] : {std::pair{"left", feet->left}, std::pair{"right", feet->right}}) {
        json runs = json::array();
        for (const auto& run : align::detect_contacts(motion, joint))
          runs.push_back({run.start, run.end});
        contacts[side] = {{"joint", joint}, {"runs", std::move(runs)}};
      }
    }
    out["contacts"] = std::move(contacts);
    // Where the control asks the motion to go (a reach's target, a walk's end point), for the
    // page's marker; null when the extractor names no place.
    if (const auto t = control_target(motion, model_->extractor(), model_->body_root(), c))
      out["target"] = {rounded((*t)[0], 1e-3), rounded((*t)[1], 1e-3), rounded((*t)[2], 1e-3)};
    else
      out["target"] = nullptr;
    add_weights(*s, out);
    if (want_bvh) out["bvh"] = bvh::write(motion_to_bvh(motion));
    return json_reply(out);
  } catch (const BadRequest& e) {
    return error_reply(e.status, e.field, e.message, e.hint);
  } catch (const ModelFault& e) {
    return error_reply(500, "model", e.what());
  } catch (const Error& e) {
    return error_reply(400, "control", e.what());
  }
}

Reply Service::weights(std::string_view body) {
  try {
    const json j = parse_object(body, {"control", "allow_extrapolation"});
    Eigen::VectorXd c;
    const double excess = checked_control(j, *model_, c);
    auto s = pool_.acquire();
    s->set_control(c);
    json out;
    out["control"] = vector_json(c);
    out["excess"] = excess;
    add_weights(*s, out);
    return json_reply(out);
  } catch (const BadRequest& e) {
    return error_reply(e.status, e.field, e.message, e.hint);
  } catch (const ModelFault& e) {
    return error_reply(500, "model", e.what());
  } catch (const Error& e) {
    return error_reply(400, "control", e.what());
  }
}

Reply Service::variogram(std::string_view body) const {
  try {
    const json j = parse_object(body, {"frame", "points"});
    const Model& m = *model_;
    if (!j.contains("frame")) bad("frame", "missing", "an aligned frame in [0, frames)");
    const int t = static_cast<int>(integer(j, "frame", 0, 0, m.frames() - 1));
    const int points = static_cast<int>(integer(j, "points", 64, 2, 1000));
    // The fitted reliability (per-pose) kernel of frame t as the model stores it
    // (runtime/kernel_series.hpp): theta in the pose distance's units squared, h in normalized
    // control units; its curve out to the largest sample pair distance.
    const interp::KernelSeries k = interp::kernel_series(m);
    double h_max = 0;
    const Eigen::MatrixXd& u = m.points();
    for (Eigen::Index a = 0; a < u.rows(); ++a)
      for (Eigen::Index b = a + 1; b < u.rows(); ++b)
        h_max = std::max(h_max, (u.row(a) - u.row(b)).norm());
    const Eigen::VectorXd h = Eigen::VectorXd::LinSpaced(points, 0.0, h_max);
    json out;
    out["frame"] = t;
    out["model"] = m.frame(t).reliability_variogram.name();
    out["family"] = k.family;
    out["theta0"] = k.theta0[t];
    out["theta1"] = k.theta1[t];
    out["theta2"] = k.theta2[t];
    out["sill"] = k.sill[t];
    out["h_max"] = h_max;
    out["curve"] = {{"h", vector_json(h)},
                    {"gamma", vector_json(interp::fitted_variogram(m, t, h))}};
    json over_time = json::array();
    for (int f = 0; f < m.frames(); ++f)
      over_time.push_back({k.theta0[f], k.theta1[f], k.theta2[f]});
    out["theta_over_time"] = std::move(over_time);  // [theta0, theta1, theta2] per frame
    return json_reply(out);
  } catch (const BadRequest& e) {
    return error_reply(e.status, e.field, e.message, e.hint);
  } catch (const Error& e) {
    return error_reply(400, "frame", e.what());
  }
}

Reply Service::grid(std::string_view body) const {
  try {
    const json j = parse_object(
        body, {"axis_x", "axis_y", "fixed", "nx", "ny", "x_min", "x_max", "y_min", "y_max"});
    const Model& m = *model_;
    const int d = m.dimension();
    if (d < 2) bad("axis_y", "the model has one control axis: a map needs two");
    interp::GridSpec spec;
    spec.axis_x = static_cast<int>(integer(j, "axis_x", 0, 0, d - 1));
    spec.axis_y = static_cast<int>(integer(j, "axis_y", 1, 0, d - 1));
    if (spec.axis_x == spec.axis_y) bad("axis_y", "must differ from axis_x");
    spec.nx = static_cast<int>(integer(j, "nx", 64, 2, limits::kMaxGridAxisCells));
    spec.ny = static_cast<int>(integer(j, "ny", 64, 2, limits::kMaxGridAxisCells));
    if (static_cast<long>(spec.nx) * spec.ny > limits::kMaxGridCells)
      bad("nx", "nx * ny = " + std::to_string(static_cast<long>(spec.nx) * spec.ny) + " cells",
          "a grid has at most " + std::to_string(limits::kMaxGridCells) + " cells");
    if (j.contains("fixed")) spec.fixed = control_vector(j, "fixed", m);
    // Ranges: the model's bounds unless given; at most one axis range outside them.
    auto range = [&](const char* lo_key, const char* hi_key, int axis, double& lo, double& hi) {
      const double a = m.lower()[axis], b = m.upper()[axis], w = b - a;
      lo = j.contains(lo_key) ? finite_number(j[lo_key], lo_key) : a;
      hi = j.contains(hi_key) ? finite_number(j[hi_key], hi_key) : b;
      if (!(lo < hi)) bad(hi_key, "must be greater than " + std::string(lo_key));
      const double reach = limits::kMaxExtrapolation * std::max(w, 1e-12);
      if (lo < a - reach) bad(lo_key, "more than one axis range below the samples' bounds");
      if (hi > b + reach) bad(hi_key, "more than one axis range above the samples' bounds");
    };
    range("x_min", "x_max", spec.axis_x, spec.x_min, spec.x_max);
    range("y_min", "y_max", spec.axis_y, spec.y_min, spec.y_max);
    const interp::ReliabilityGrid g = interp::reliability_grid(m, spec);
    json out;
    out["axis_x"] = g.spec.axis_x;
    out["axis_y"] = g.spec.axis_y;
    out["fixed"] = vector_json(g.spec.fixed);
    out["x_range"] = {g.spec.x_min, g.spec.x_max};
    out["y_range"] = {g.spec.y_min, g.spec.y_max};
    out["xs"] = vector_json(g.xs);
    out["ys"] = vector_json(g.ys);
    json rho = json::array();
    for (Eigen::Index r = 0; r < g.rho.rows(); ++r) {
      json row = json::array();
      for (Eigen::Index c = 0; c < g.rho.cols(); ++c) row.push_back(rounded(g.rho(r, c), 1e-4));
      rho.push_back(std::move(row));
    }
    out["rho"] = std::move(rho);  // ny rows of nx: rho[j][i] at (xs[i], ys[j])
    return json_reply(out);
  } catch (const BadRequest& e) {
    return error_reply(e.status, e.field, e.message, e.hint);
  } catch (const Error& e) {
    return error_reply(400, "grid", e.what());
  }
}

}  // namespace gmi::server
