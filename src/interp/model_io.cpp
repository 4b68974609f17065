// Model file: "GMIMODEL" magic (8 bytes), u32 format version, u64 payload size, u64 FNV-1a checksum
// of the payload, payload. Numbers are little-endian as the machine writes them (x86-64 and ARM64
// alike); a file from a big-endian machine is refused by the magic/version check.

#include <algorithm>
#include <cmath>
#include <cstring>

#include "gmi/core/error.hpp"
#include "gmi/core/io.hpp"
#include "gmi/interp/model.hpp"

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
  // Every number a model holds is finite: a NaN or inf would flow into every synthesized frame.
  double f64() {
    const double v = pod<double>();
    if (!std::isfinite(v)) damaged("holds a non-finite number");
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
  // empty 0 x 2^40 matrix cannot make a loop over its columns either.
  Eigen::MatrixXd mat() {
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
    if (!m.allFinite()) damaged("holds a non-finite number");
    return m;
  }
  Eigen::VectorXd vec() {
    Eigen::MatrixXd m = mat();
    if (m.cols() != 1 && m.size() != 0) damaged("holds a matrix where a vector belongs");
    return Eigen::Map<Eigen::VectorXd>(m.data(), m.size());
  }
  Vec3 v3() {
    double x = f64(), y = f64(), z = f64();
    return {x, y, z};
  }
  Quat q() {
    double w = f64(), x = f64(), y = f64(), z = f64();
    return Quat(w, x, y, z);
  }
  geostat::VariogramModel vario() {
    geostat::VariogramModel m;
    int t = i32();
    if (t < 0 || t > 2) damaged("holds an unknown variogram type");
    m.type = static_cast<geostat::ModelType>(t);
    m.p = f64(), m.theta0 = f64(), m.theta1 = f64(), m.theta2 = f64();
    return m;
  }
  bool at_end() const { return pos_ == b_.size(); }
  [[noreturn]] void damaged(const std::string& what) const {
    fail(source_, "damaged model file: its content " + what,
         "rebuild it with 'gmi build MANIFEST.toml -o MODEL.gmi'");
  }

 private:
  const std::string& b_;
  std::size_t pos_;
  std::string source_;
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
  UpAxis up = r.i32() == 0 ? UpAxis::Y : UpAxis::Z;
  int n = r.i32();
  if (n <= 0 || n > 100000) r.damaged("holds an impossible joint count");
  std::vector<SkeletonJoint> joints(n);
  for (int i = 0; i < n; ++i) {
    auto& j = joints[i];
    j.name = r.str();
    j.parent = r.i32();
    if (j.parent >= i || j.parent < -1 || (i > 0 && j.parent < 0))
      r.damaged("holds an invalid joint parent");
    j.offset = r.v3();
    j.has_end_site = r.i32() != 0;
    j.end_site = r.v3();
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
  return std::make_shared<const Skeleton>(std::move(joints), up);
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
  m->shape_.p = r.f64();
  try {
    m->shape_.validate();
  } catch (const Error&) {
    r.damaged("holds an invalid variogram exponent");
  }
  m->axes_ = r.strings(), m->units_ = r.strings(), m->sample_names_ = r.strings();
  m->controls_ = r.mat(), m->scales_ = r.vec(), m->lower_ = r.vec(), m->upper_ = r.vec();
  m->rbf_radius_ = r.vec();
  m->blend_simplices_ = r.ints();
  m->reference_ = r.i32();
  m->skeleton_ = read_skeleton(r);
  m->body_root_ = r.i32();
  m->rotation_joints_ = r.ints();
  m->frame_time_ = r.f64();
  Motion& ref = m->reference_motion_;
  ref.skeleton = m->skeleton_;
  ref.frames = r.i32();
  ref.frame_time = r.f64();
  const int J = m->skeleton_->size();
  if (ref.frames < 1 || static_cast<std::uint64_t>(ref.frames) * J * 56 > b.size())
    r.damaged("holds an impossible frame count");
  ref.translations.resize(static_cast<std::size_t>(ref.frames) * J);
  ref.rotations.resize(ref.translations.size());
  for (auto& t : ref.translations) t = r.v3();
  for (auto& q : ref.rotations) q = r.q();
  auto nf = r.count();
  m->frame_models_.resize(nf);
  for (auto& f : m->frame_models_) {
    f.groups.resize(r.count(1 << 20));
    for (auto& g : f.groups) {
      int kind = r.i32();
      if (kind < 0 || kind > 2) r.damaged("holds an unknown kernel kind");
      g.kind = static_cast<KernelGroup::Kind>(kind);
      g.first_channel = r.i32(), g.channels = r.i32();
      g.variogram = r.vario();
      g.sill = r.f64();
      g.trend = r.mat(), g.alpha = r.mat();
      g.trend_exact = r.i32() != 0;
    }
    f.reliability_variogram = r.vario();
    f.reliability_sill = r.f64();
    f.k_inverse = r.mat();
  }
  if (version >= 5) m->manifest_path_ = r.str();
  if (!r.at_end()) r.damaged("has trailing bytes");
  // Consistency of shapes: a file that passed the checksum but was written wrongly is still
  // refused.
  const int N = m->samples(), D = m->dimension(), C = m->channels();
  if (N < 1 || D < 1 || m->scales_.size() != D || m->lower_.size() != D || m->upper_.size() != D ||
      static_cast<int>(m->sample_names_.size()) != N || m->frames() != ref.frames ||
      m->rbf_radius_.size() != N || m->reference_ < 0 || m->reference_ >= N || m->body_root_ < 0 ||
      m->body_root_ >= J)
    r.damaged("is inconsistent (sizes disagree)");
  if (!(m->frame_time_ > 0) || !(ref.frame_time > 0) || m->frames() < 2 ||
      (m->scales_.array() <= 0).any() || (m->upper_.array() < m->lower_.array()).any())
    r.damaged("is inconsistent (frame time, scales or bounds)");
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
