// Model file: "GMIMODEL" magic (8 bytes), u32 format version, u64 payload size, u64 FNV-1a checksum
// of the payload, payload. Numbers are little-endian as the machine writes them (x86-64 and ARM64
// alike); a file from a big-endian machine is refused by the magic/version check.

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <utility>

#include "gmi/core/charconv.hpp"
#include "gmi/core/error.hpp"
#include "gmi/core/io.hpp"
#include "gmi/core/limits.hpp"
#include "gmi/runtime/model.hpp"

namespace gmi {
namespace {

constexpr char kMagic[8] = {'G', 'M', 'I', 'M', 'O', 'D', 'E', 'L'};

std::uint64_t fnv1a(const char* data, std::size_t n) {
  std::uint64_t h = 1469598103934665603ull;
  for (std::size_t i = 0; i < n; ++i) {
    h ^= static_cast<unsigned char>(data[i]);
    h *= 1099511628211ull;
  }
  return h;
}

class ModelWriter {
 public:
  template <typename T>
  void pod(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    buf_.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  void i32(int v) { pod<std::int32_t>(v); }
  void f64(double v) { pod<double>(v); }
  void str(const std::string& s) {
    pod<std::uint64_t>(s.size());
    buf_.append(s);
  }
  void strings(const std::vector<std::string>& v) {
    pod<std::uint64_t>(v.size());
    for (auto& s : v) str(s);
  }
  void ints(const std::vector<int>& v) {
    pod<std::uint64_t>(v.size());
    for (int x : v) i32(x);
  }
  void mat(const Eigen::MatrixXd& m) {
    pod<std::int64_t>(m.rows());
    pod<std::int64_t>(m.cols());
    buf_.append(reinterpret_cast<const char*>(m.data()), sizeof(double) * m.size());
  }
  void vec(const Eigen::VectorXd& v) { mat(v); }
  void v3(const Vec3& v) { f64(v.x()), f64(v.y()), f64(v.z()); }
  void q(const Quat& v) { f64(v.w()), f64(v.x()), f64(v.y()), f64(v.z()); }
  void vario(const geostat::VariogramModel& m) {
    i32(static_cast<int>(m.type));
    f64(m.p), f64(m.theta0), f64(m.theta1), f64(m.theta2);
  }
  std::string& bytes() { return buf_; }

 private:
  std::string buf_;
};

// The largest magnitude of a number the loader accepts where synthesis multiplies and sums it
// (offsets, translations, kernel coefficients, trends, K^-1, the samples' normalized controls): the
// product of two such numbers, summed over a thousand terms, is still finite. A built model's
// numbers are many orders of magnitude smaller.
constexpr double kMaxMagnitude = limits::kMaxCoordinate;

// Shortest text that reads back as the same double ("-0", "1e+308", "0.1").
std::string num(double v) {
  char buf[32];
  return std::string(buf, to_chars_shortest(buf, buf + sizeof buf, v));
}

class ModelReader {
 public:
  ModelReader(const std::string& bytes, std::size_t begin, std::string source)
      : b_(bytes), pos_(begin), source_(std::move(source)) {}
  template <typename T>
  T pod() {
    if (pos_ + sizeof(T) > b_.size()) damaged("ends early");
    T v;
    std::memcpy(&v, b_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  int i32() { return pod<std::int32_t>(); }
  // The part of the model being read, prefixed to the field in messages ("frame 3, kernel group
  // 0, "); empty outside the per-frame models.
  void at(std::string where) { where_ = std::move(where); }
  // Every number a model holds is finite: a NaN or inf would flow into every synthesized frame.
  // `field` names it in the message; `cap` bounds its magnitude (0: no bound).
  double f64(const char* field, double cap = kMaxMagnitude) {
    const double v = pod<double>();
    if (!std::isfinite(v)) damaged("holds a non-finite number (" + where_ + field + ")");
    if (cap > 0 && std::abs(v) > cap) too_large(field, v);
    return v;
  }
  std::uint64_t count(std::uint64_t limit = 1ull << 32) {
    auto n = pod<std::uint64_t>();
    if (n > limit || n > b_.size()) damaged("holds an impossible size");
    return n;
  }
  std::string str() {
    auto n = count();
    if (pos_ + n > b_.size()) damaged("ends early");
    std::string s = b_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  std::vector<std::string> strings() {
    std::vector<std::string> v(count());
    for (auto& s : v) s = str();
    return v;
  }
  std::vector<int> ints() {
    std::vector<int> v(count());
    for (auto& x : v) x = i32();
    return v;
  }
  // rows x cols doubles; 0 rows or 0 columns is an empty matrix (no bytes follow). Each side is
  // at most kMaxSide (no model matrix is larger: N + 1 <= 1001 rows, 5 + 3 x joints columns), so an
  // empty 0 x 2^40 matrix cannot make a loop over its columns either. Every entry finite and, when
  // `cap` > 0, at most `cap` in magnitude.
  Eigen::MatrixXd mat(const char* field, double cap = kMaxMagnitude) {
    constexpr std::int64_t kMaxSide = std::int64_t{1} << 24;
    const auto r = pod<std::int64_t>(), c = pod<std::int64_t>();
    const std::uint64_t left = (b_.size() - pos_) / sizeof(double);
    if (r < 0 || c < 0 || r > kMaxSide || c > kMaxSide ||
        (c > 0 && static_cast<std::uint64_t>(r) > left / static_cast<std::uint64_t>(c)))
      damaged("holds an impossible matrix size");
    Eigen::MatrixXd m(r, c);
    if (m.size() == 0) return m;
    std::memcpy(m.data(), b_.data() + pos_, sizeof(double) * static_cast<std::size_t>(m.size()));
    pos_ += sizeof(double) * static_cast<std::size_t>(m.size());
    for (Eigen::Index j = 0; j < m.cols(); ++j)
      for (Eigen::Index i = 0; i < m.rows(); ++i) {
        const double v = m(i, j);
        if (std::isfinite(v) && (cap <= 0 || std::abs(v) <= cap)) continue;
        const std::string entry = std::string(field) + " (row " + std::to_string(i) + ", column " +
                                  std::to_string(j) + ")";
        if (!std::isfinite(v)) damaged("holds a non-finite number (" + where_ + entry + ")");
        too_large(entry, v);
      }
    return m;
  }
  Eigen::VectorXd vec(const char* field, double cap = kMaxMagnitude) {
    Eigen::MatrixXd m = mat(field, cap);
    if (m.cols() != 1 && m.size() != 0) damaged("holds a matrix where a vector belongs");
    return Eigen::Map<Eigen::VectorXd>(m.data(), m.size());
  }
  Vec3 v3(const char* field) {
    double x = f64(field), y = f64(field), z = f64(field);
    return {x, y, z};
  }
  // A rotation: unit to 1e-6 (the writer stores unit quaternions; a zero one would normalize to
  // NaN).
  Quat q(const char* field) {
    double w = f64(field), x = f64(field), y = f64(field), z = f64(field);
    const double norm = std::sqrt(w * w + x * x + y * y + z * z);
    if (!(std::abs(norm - 1) <= 1e-6))
      invalid(field, "is a quaternion of norm " + num(norm) + ", not a unit rotation");
    return Quat(w, x, y, z);
  }
  // A variogram as the model stores it: nugget and partial sill >= 0, range in
  // [1/kMaxMagnitude, kMaxMagnitude], a stable exponent in (0, 2]; scaled to unit sill
  // (theta0 + theta1 at most 1 + the builder's regularizing nugget; > 0 when `positive_sill`,
  // as the reliability kernel divides by it).
  geostat::VariogramModel vario(const std::string& name, bool positive_sill) {
    geostat::VariogramModel m;
    int t = i32();
    if (t < 0 || t > 2) damaged("holds an unknown variogram type");
    m.type = static_cast<geostat::ModelType>(t);
    const std::string p = name + " p", t0 = name + " theta0", t1 = name + " theta1",
                      t2 = name + " theta2";
    m.p = f64(p.c_str()), m.theta0 = f64(t0.c_str()), m.theta1 = f64(t1.c_str());
    m.theta2 = f64(t2.c_str());
    if (m.type == geostat::ModelType::stable && !(m.p > 0 && m.p <= 2))
      invalid(p, "= " + num(m.p) + ", the stable exponent must be in (0, 2]");
    if (!(m.theta0 >= 0)) invalid(t0, "(nugget) = " + num(m.theta0) + ", must be >= 0");
    if (!(m.theta1 >= 0)) invalid(t1, "(partial sill) = " + num(m.theta1) + ", must be >= 0");
    if (std::signbit(m.theta2) || !(m.theta2 >= 1 / kMaxMagnitude))
      invalid(t2, "(range) = " + num(m.theta2) + ", must be > 0 (at least 1e-150)");
    const double sill = m.theta0 + m.theta1;
    if (sill > 1.01)
      invalid(name, "sill theta0 + theta1 = " + num(sill) + ", the model stores unit sills");
    if (positive_sill && !(sill > 0))
      invalid(name, "sill theta0 + theta1 = " + num(sill) + ", must be > 0");
    return m;
  }
  bool at_end() const { return pos_ == b_.size(); }
  [[noreturn]] void damaged(const std::string& what) const {
    fail(source_, "damaged model file: its content " + what,
         "rebuild it with 'gmi build MANIFEST.toml -o MODEL.gmi'");
  }
  // A field read whole but out of its range: "damaged model file: frame 3, kernel group 0,
  // variogram theta2 (range) = -0, must be > 0".
  [[noreturn]] void invalid(const std::string& field, const std::string& what) const {
    fail(source_, "damaged model file: " + where_ + field + " " + what,
         "rebuild it with 'gmi build MANIFEST.toml -o MODEL.gmi'");
  }

 private:
  [[noreturn]] void too_large(const std::string& field, double v) const {
    invalid(field,
            "= " + num(v) + ", beyond the 1e150 in magnitude that synthesis can compute with");
  }
  const std::string& b_;
  std::size_t pos_;
  std::string source_;
  std::string where_;
};

void write_skeleton(ModelWriter& w, const Skeleton& s) {
  w.i32(s.up() == UpAxis::Y ? 0 : 1);
  w.i32(s.size());
  for (auto& j : s.joints()) {
    w.str(j.name);
    w.i32(j.parent);
    w.v3(j.offset);
    w.i32(j.has_end_site);
    w.v3(j.end_site);
    w.i32(static_cast<int>(j.channels.size()));
    for (auto c : j.channels) w.i32(static_cast<int>(c));
    w.i32(j.has_position);
    w.i32(j.has_rotation);
    w.i32(static_cast<int>(j.rotation_order));
  }
}

std::shared_ptr<const Skeleton> read_skeleton(ModelReader& r) {
  const int up_code = r.i32();
  if (up_code != 0 && up_code != 1)
    r.invalid("skeleton up axis", "code " + std::to_string(up_code) + ", not 0 (Y) or 1 (Z)");
  const UpAxis up = up_code == 0 ? UpAxis::Y : UpAxis::Z;
  int n = r.i32();
  if (n <= 0 || n > 100000) r.damaged("holds an impossible joint count");
  std::vector<SkeletonJoint> joints(n);
  for (int i = 0; i < n; ++i) {
    auto& j = joints[i];
    j.name = r.str();
    j.parent = r.i32();
    if (j.parent >= i || j.parent < -1 || (i > 0 && j.parent < 0))
      r.damaged("holds an invalid joint parent");
    j.offset = r.v3("skeleton joint offset");
    j.has_end_site = r.i32() != 0;
    j.end_site = r.v3("skeleton end site");
    int nc = r.i32();
    if (nc < 0 || nc > 6) r.damaged("holds an invalid channel count");
    for (int c = 0; c < nc; ++c) {
      int t = r.i32();
      if (t < 0 || t > 5) r.damaged("holds an invalid channel type");
      j.channels.push_back(static_cast<bvh::ChannelType>(t));
    }
    j.has_position = r.i32() != 0;
    j.has_rotation = r.i32() != 0;
    int o = r.i32();
    if (o < 0 || o > 5) r.damaged("holds an invalid rotation order");
    j.rotation_order = static_cast<EulerOrder>(o);
  }
  try {
    return std::make_shared<const Skeleton>(std::move(joints), up);
  } catch (const Error& e) {
    r.invalid("skeleton", std::string("is invalid: ") + e.what());
  }
}

}  // namespace

std::string Model::serialize() const {
  ModelWriter w;
  w.str(name_);
  w.str(manifest_text_);
  w.i32(static_cast<int>(mode_));
  w.i32(static_cast<int>(extractor_.kind));
  w.str(extractor_.joint);
  w.i32(extractor_.frame);
  w.i32(extractor_.gait_strides);
  w.i32(static_cast<int>(shape_.type)), w.f64(shape_.p);
  w.strings(axes_), w.strings(units_), w.strings(sample_names_);
  w.mat(controls_), w.vec(scales_), w.vec(lower_), w.vec(upper_), w.vec(rbf_radius_);
  w.ints(blend_simplices_);
  w.i32(reference_);
  write_skeleton(w, *skeleton_);
  w.i32(body_root_);
  w.ints(rotation_joints_);
  w.f64(frame_time_);
  w.i32(reference_motion_.frames);
  w.f64(reference_motion_.frame_time);
  for (auto& t : reference_motion_.translations) w.v3(t);
  for (auto& q : reference_motion_.rotations) w.q(q);
  w.pod<std::uint64_t>(frame_models_.size());
  for (auto& f : frame_models_) {
    w.pod<std::uint64_t>(f.groups.size());
    for (auto& g : f.groups) {
      w.i32(static_cast<int>(g.kind)), w.i32(g.first_channel), w.i32(g.channels);
      w.vario(g.variogram);
      w.f64(g.sill);
      w.mat(g.trend), w.mat(g.alpha);
      w.i32(g.trend_exact);
    }
    w.vario(f.reliability_variogram);
    w.f64(f.reliability_sill);
    w.mat(f.k_inverse);
  }
  w.str(manifest_path_);  // version 5
  w.vec(reproduction_errors_);  // version 6 (empty: not measured)
  std::string payload = std::move(w.bytes());
  std::string out(kMagic, 8);
  std::uint32_t version = kModelFormatVersion;
  std::uint64_t size = payload.size(), sum = fnv1a(payload.data(), payload.size());
  out.append(reinterpret_cast<const char*>(&version), 4);
  out.append(reinterpret_cast<const char*>(&size), 8);
  out.append(reinterpret_cast<const char*>(&sum), 8);
  out += payload;
  return out;
}

std::shared_ptr<const Model> Model::deserialize(const std::string& b, const std::string& source) {
  const std::size_t header = 8 + 4 + 8 + 8;
  if (b.size() < 8 || std::memcmp(b.data(), kMagic, 8) != 0)
    fail(source, "not a gmi model file (no GMIMODEL magic)",
         "build one with 'gmi build MANIFEST.toml -o MODEL.gmi'");
  if (b.size() < header) fail(source, "truncated model file (header incomplete)");
  std::uint32_t version;
  std::uint64_t size, sum;
  std::memcpy(&version, b.data() + 8, 4);
  std::memcpy(&size, b.data() + 12, 8);
  std::memcpy(&sum, b.data() + 20, 8);
  if (version < kOldestModelFormatVersion || version > kModelFormatVersion)
    fail(source,
         "model file format version " + std::to_string(version) + ", this gmi reads " +
             std::to_string(kOldestModelFormatVersion) + " to " +
             std::to_string(kModelFormatVersion),
         "rebuild the model with this gmi");
  if (b.size() - header != size)
    fail(source, "truncated or padded model file: payload is " + std::to_string(b.size() - header) +
                     " bytes, header says " + std::to_string(size));
  if (fnv1a(b.data() + header, size) != sum)
    fail(source, "damaged model file: checksum mismatch", "rebuild it or copy it again");

  std::shared_ptr<Model> m(new Model);
  ModelReader r(b, header, source);
  m->name_ = r.str();
  m->manifest_text_ = r.str();
  int mode = r.i32();
  if (mode < 0 || mode > 4) r.damaged("holds an unknown mode");
  m->mode_ = static_cast<Mode>(mode);
  int ek = r.i32();
  if (ek < 0 || ek > static_cast<int>(ExtractorKind::Footprints))
    r.damaged("holds an unknown extractor");
  m->extractor_.kind = static_cast<ExtractorKind>(ek);
  m->extractor_.joint = r.str();
  m->extractor_.frame = r.i32();
  m->extractor_.gait_strides = r.i32();
  if (m->extractor_.gait_strides < 0 || m->extractor_.gait_strides > 1000)
    r.damaged("holds an invalid stride count");
  const int shape_type = r.i32();
  if (shape_type < 0 || shape_type > 1) r.damaged("holds an unknown variogram shape");
  m->shape_.type = static_cast<geostat::ModelType>(shape_type);
  m->shape_.p = r.f64("variogram shape p");
  try {
    m->shape_.validate();
  } catch (const Error&) {
    r.damaged("holds an invalid variogram exponent");
  }
  m->axes_ = r.strings(), m->units_ = r.strings(), m->sample_names_ = r.strings();
  // Controls, scales and bounds are in the axes' own units (any finite number); their quotients,
  // the normalized controls, are bounded below.
  m->controls_ = r.mat("controls", 0), m->scales_ = r.vec("scales", 0);
  m->lower_ = r.vec("lower bounds", 0), m->upper_ = r.vec("upper bounds", 0);
  m->rbf_radius_ = r.vec("rbf radius");
  m->blend_simplices_ = r.ints();
  m->reference_ = r.i32();
  m->skeleton_ = read_skeleton(r);
  m->body_root_ = r.i32();
  m->rotation_joints_ = r.ints();
  m->frame_time_ = r.f64("frame time");
  Motion& ref = m->reference_motion_;
  ref.skeleton = m->skeleton_;
  ref.frames = r.i32();
  ref.frame_time = r.f64("reference motion frame time");
  const int J = m->skeleton_->size();
  if (ref.frames < 1 || static_cast<std::uint64_t>(ref.frames) * J * 56 > b.size())
    r.damaged("holds an impossible frame count");
  ref.translations.resize(static_cast<std::size_t>(ref.frames) * J);
  ref.rotations.resize(ref.translations.size());
  for (auto& t : ref.translations) t = r.v3("reference motion translation");
  for (auto& q : ref.rotations) q = r.q("reference motion rotation");
  auto nf = r.count();
  m->frame_models_.resize(nf);
  for (std::size_t t = 0; t < nf; ++t) {
    FrameModel& f = m->frame_models_[t];
    const std::string frame = "frame " + std::to_string(t) + ", ";
    f.groups.resize(r.count(1 << 20));
    for (std::size_t k = 0; k < f.groups.size(); ++k) {
      KernelGroup& g = f.groups[k];
      r.at(frame + "kernel group " + std::to_string(k) + ", ");
      int kind = r.i32();
      if (kind < 0 || kind > 2) r.damaged("holds an unknown kernel kind");
      g.kind = static_cast<KernelGroup::Kind>(kind);
      g.first_channel = r.i32(), g.channels = r.i32();
      g.variogram = r.vario("variogram", false);
      g.sill = r.f64("sill");
      if (!(g.sill >= 0)) r.invalid("sill", "= " + num(g.sill) + ", must be >= 0");
      g.trend = r.mat("trend"), g.alpha = r.mat("dual coefficients");
      g.trend_exact = r.i32() != 0;
    }
    r.at(frame);
    f.reliability_variogram = r.vario("reliability variogram", true);
    f.reliability_sill = r.f64("reliability sill");
    if (!(f.reliability_sill >= 0))
      r.invalid("reliability sill", "= " + num(f.reliability_sill) + ", must be >= 0");
    f.k_inverse = r.mat("reliability K^-1");
  }
  r.at("");
  if (version >= 5) m->manifest_path_ = r.str();
  if (version >= 6) m->reproduction_errors_ = r.vec("reproduction errors");
  if (!r.at_end()) r.damaged("has trailing bytes");
  // Consistency of shapes: a file that passed the checksum but was written wrongly is still
  // refused.
  const int N = m->samples(), D = m->dimension(), C = m->channels();
  if (N < 1 || D < 1 || m->scales_.size() != D || m->lower_.size() != D || m->upper_.size() != D ||
      static_cast<int>(m->axes_.size()) != D || static_cast<int>(m->units_.size()) != D ||
      static_cast<int>(m->sample_names_.size()) != N || m->frames() != ref.frames ||
      m->rbf_radius_.size() != N || m->reference_ < 0 || m->reference_ >= N || m->body_root_ < 0 ||
      m->body_root_ >= J)
    r.damaged("is inconsistent (sizes disagree)");
  if (m->frames() < 2) r.damaged("is inconsistent (fewer than 2 frames)");
  if (m->reproduction_errors_.size() != 0 && m->reproduction_errors_.size() != N)
    r.damaged("is inconsistent (reproduction errors for " +
              std::to_string(m->reproduction_errors_.size()) + " of " + std::to_string(N) +
              " samples)");
  for (Eigen::Index i = 0; i < m->reproduction_errors_.size(); ++i)
    if (!(m->reproduction_errors_[i] >= 0))
      r.invalid("reproduction error of sample " + std::to_string(i),
                "= " + num(m->reproduction_errors_[i]) + ", must be >= 0");
  // The extractor measures the first dimension() axes; any after them are declared.
  if (m->extractor_.dimension() > D)
    r.damaged("is inconsistent (the extractor measures more values than the model has axes)");
  // Ranges, each refused by name.
  for (const auto& [name, value] : {std::pair{"frame time", m->frame_time_},
                                    std::pair{"reference motion frame time", ref.frame_time}})
    if (!(value >= limits::kMinFrameTime && value <= limits::kMaxFrameTime))
      r.invalid(name, "= " + num(value) + " s, outside [1e-05, 60] s");
  for (int d = 0; d < D; ++d) {
    const std::string axis = "axis '" + printable(m->axes_[d]) + "'";
    if (!(m->scales_[d] > 0))
      r.invalid(axis + " scale", "= " + num(m->scales_[d]) + ", must be > 0");
    if (!(m->lower_[d] <= m->upper_[d]))
      r.invalid(axis + " bounds", "[" + num(m->lower_[d]) + ", " + num(m->upper_[d]) +
                                      "] have the lower above the upper");
    for (int i = 0; i < N; ++i) {
      const double c = m->controls_(i, d), u = c / m->scales_[d];
      if (!(c >= m->lower_[d] && c <= m->upper_[d]))
        r.invalid("sample " + std::to_string(i) + " control on " + axis,
                  "= " + num(c) + ", outside the model's bounds [" + num(m->lower_[d]) + ", " +
                      num(m->upper_[d]) + "]");
      // The build refuses controls beyond 1e150 of the manifest's scales; the model's scales may
      // be those times an axis factor (anisotropy), hence the margin.
      if (!(std::abs(u) <= 100 * kMaxMagnitude))
        r.invalid("sample " + std::to_string(i) + " control on " + axis,
                  "= " + num(c) + " is " + num(u) +
                      " scales from 0, beyond the 1e152 that distances can be computed with");
    }
  }
  for (int i = 0; i < N; ++i)
    if (!(m->rbf_radius_[i] >= 0))
      r.invalid("rbf radius of sample " + std::to_string(i),
                "= " + num(m->rbf_radius_[i]) + ", must be >= 0");
  for (int j : m->rotation_joints_)
    if (j < 0 || j >= J) r.damaged("is inconsistent (rotation joints)");
  {
    const auto D = m->controls_.cols();
    const auto N = m->controls_.rows();
    const auto& bs = m->blend_simplices_;
    if (bs.size() % static_cast<std::size_t>(D + 1) != 0 ||
        std::any_of(bs.begin(), bs.end(), [N](int i) { return i < 0 || i >= N; }) ||
        (m->mode_ == Mode::BlendSpace && bs.empty()))
      r.damaged("is inconsistent (blend-space simplices)");
  }
  for (auto& f : m->frame_models_) {
    int covered = 0;
    for (auto& g : f.groups) {
      if (g.first_channel != covered || g.channels < 1 || g.trend.rows() != D + 1 ||
          g.trend.cols() != g.channels || g.alpha.rows() != N + 1 || g.alpha.cols() != g.channels)
        r.damaged("is inconsistent (kernel group shapes)");
      covered += g.channels;
    }
    if (covered != C || f.k_inverse.rows() != N + 1 || f.k_inverse.cols() != N + 1)
      r.damaged("is inconsistent (channels per frame)");
  }
  m->finish();
  return m;
}

void Model::finish() {
  points_ = controls_.array().rowwise() / scales_.transpose().array();
  lazy_errors_ = detail::new_lazy_error_model();
  if (frame_models_.empty()) return;  // the builder's first call, before the frames
  for (FrameModel& f : frame_models_)
    if (f.reliability_kriging.size() == 0)  // loaded (the builder factors its own)
      f.reliability_kriging = geostat::FactoredKriging(points_, f.reliability_variogram,
                                                     geostat::KrigingForm::ordinary, f.k_inverse);
  derive_length_bound();
}

void Model::save(const std::filesystem::path& path) const {
  write_file_atomic(path, serialize());
}

std::shared_ptr<const Model> Model::load(const std::filesystem::path& path) {
  return deserialize(read_file(path), path.string());
}

double Model::check_control(const Eigen::Ref<const Eigen::VectorXd>& c) const {
  if (c.size() != dimension()) {
    std::string names;
    for (auto& a : axes_) names += (names.empty() ? "" : ",") + a;
    fail("control vector", "has " + std::to_string(c.size()) + " value(s), the model has " +
                               std::to_string(dimension()) + " axes (" + names + ")");
  }
  double excess = 0;
  for (int d = 0; d < dimension(); ++d) {
    if (!std::isfinite(c[d])) fail("control vector", "axis '" + axes_[d] + "' is not finite");
    double range = std::max(upper_[d] - lower_[d], 1e-12);
    double out = std::max(lower_[d] - c[d], c[d] - upper_[d]);
    excess = std::max(excess, out / range);
  }
  return excess;
}

}  // namespace gmi
