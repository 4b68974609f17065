// glTF 2.0 -> Motion (docs/gltf.md, "Reading"). tinygltf parses the JSON and loads the buffers
// (through callbacks that keep external files inside the file's folder); everything it does not
// check is checked here before it is used: the GLB container, every index, every accessor's
// bytes against its buffer view and buffer, key counts and times, the node tree.

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <set>

#include "character.hpp"
#include "gmi/core/error.hpp"
#include "gmi/core/io.hpp"
#include "gmi/core/limits.hpp"
#include "gmi/gltf/gltf.hpp"

namespace gmi::gltf {
namespace {

constexpr std::size_t kMaxNodes = 100'000;      // nodes, skin joints of one file
constexpr std::size_t kMaxKeys = std::size_t{1} << 24;  // keys (accessor elements) of one channel

struct Reader {
  std::string source;
  const tinygltf::Model& g;

  [[noreturn]] void bad(const std::string& where, const std::string& what) const {
    fail(source, where + ": " + what);
  }

  // Elements of accessor `index` as doubles (components per element), after checking that every
  // byte it reads lies in its buffer view and buffer. Floats as they are; normalized integers
  // (rotations may be stored so) mapped to [-1, 1] / [0, 1] as the spec says.
  std::vector<double> accessor(int index, int want_type, const std::string& what,
                               bool allow_normalized = false) const {
    const std::string where = "accessors[" + std::to_string(index) + "] (" + what + ")";
    if (index < 0 || static_cast<std::size_t>(index) >= g.accessors.size())
      bad(what, "accessor " + std::to_string(index) + " is out of range (the file has " +
                    std::to_string(g.accessors.size()) + ")");
    const auto& a = g.accessors[static_cast<std::size_t>(index)];
    if (a.sparse.isSparse) bad(where, "sparse accessors are not read");
    if (a.type != want_type)
      bad(where, "type " + std::to_string(a.type) + " where " + std::to_string(want_type) +
                     " (tinygltf's code for the glTF type) is needed");
    const int comps = tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(a.type));
    int csize = 0;
    switch (a.componentType) {
      case TINYGLTF_COMPONENT_TYPE_FLOAT: csize = 4; break;
      case TINYGLTF_COMPONENT_TYPE_BYTE:
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: csize = allow_normalized && a.normalized ? 1 : 0; break;
      case TINYGLTF_COMPONENT_TYPE_SHORT:
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: csize = allow_normalized && a.normalized ? 2 : 0; break;
      default: break;
    }
    if (csize == 0)
      bad(where, "component type " + std::to_string(a.componentType) +
                     (allow_normalized ? " is not float or a normalized integer"
                                       : " is not float (5126)"));
    if (a.count < 1 || a.count > kMaxKeys)
      bad(where, "count " + std::to_string(a.count) + " is outside 1 to " +
                     std::to_string(kMaxKeys));
    if (a.bufferView < 0 || static_cast<std::size_t>(a.bufferView) >= g.bufferViews.size())
      bad(where, "bufferView " + std::to_string(a.bufferView) + " is out of range (the file has " +
                     std::to_string(g.bufferViews.size()) + ")");
    const auto& v = g.bufferViews[static_cast<std::size_t>(a.bufferView)];
    if (v.buffer < 0 || static_cast<std::size_t>(v.buffer) >= g.buffers.size())
      bad("bufferViews[" + std::to_string(a.bufferView) + "]",
          "buffer " + std::to_string(v.buffer) + " is out of range");
    const auto& buf = g.buffers[static_cast<std::size_t>(v.buffer)].data;
    const std::uint64_t elem = static_cast<std::uint64_t>(comps) * static_cast<std::uint64_t>(csize);
    const std::uint64_t stride = v.byteStride ? v.byteStride : elem;
    if (stride < elem || stride > 252 || stride % static_cast<std::uint64_t>(csize))
      bad("bufferViews[" + std::to_string(a.bufferView) + "]",
          "byteStride " + std::to_string(v.byteStride) + " does not fit elements of " +
              std::to_string(elem) + " bytes");
    if (v.byteOffset > buf.size() || v.byteLength > buf.size() - v.byteOffset)
      bad("bufferViews[" + std::to_string(a.bufferView) + "]",
          "bytes " + std::to_string(v.byteOffset) + " + " + std::to_string(v.byteLength) +
              " run past the end of buffer " + std::to_string(v.buffer) + " (" +
              std::to_string(buf.size()) + " bytes)");
    const std::uint64_t need = a.byteOffset + stride * (a.count - 1) + elem;
    if (a.byteOffset > v.byteLength || need > v.byteLength)
      bad(where, std::to_string(a.count) + " elements from byte " + std::to_string(a.byteOffset) +
                     " need " + std::to_string(need) + " bytes; the buffer view has " +
                     std::to_string(v.byteLength));
    if (a.byteOffset % static_cast<std::size_t>(csize) ||
        v.byteOffset % static_cast<std::size_t>(csize))
      bad(where, "byte offset is not a multiple of the component size " + std::to_string(csize));
    const unsigned char* base = buf.data() + v.byteOffset + a.byteOffset;
    std::vector<double> out(a.count * static_cast<std::size_t>(comps));
    for (std::size_t e = 0; e < a.count; ++e)
      for (int c = 0; c < comps; ++c) {
        const unsigned char* p = base + e * stride + static_cast<std::size_t>(c * csize);
        double x = 0;
        switch (a.componentType) {
          case TINYGLTF_COMPONENT_TYPE_FLOAT: { float f; std::memcpy(&f, p, 4); x = f; break; }
          case TINYGLTF_COMPONENT_TYPE_BYTE: { std::int8_t i; std::memcpy(&i, p, 1); x = std::max(i / 127.0, -1.0); break; }
          case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: x = *p / 255.0; break;
          case TINYGLTF_COMPONENT_TYPE_SHORT: { std::int16_t i; std::memcpy(&i, p, 2); x = std::max(i / 32767.0, -1.0); break; }
          case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: { std::uint16_t i; std::memcpy(&i, p, 2); x = i / 65535.0; break; }
          default: break;
        }
        if (!std::isfinite(x) || std::abs(x) > limits::kMaxCoordinate)
          bad(where, "element " + std::to_string(e) + " is " + shortest(x) +
                         ", not a finite number within 1e150");
        out[e * static_cast<std::size_t>(comps) + static_cast<std::size_t>(c)] = x;
      }
    return out;
  }
};

// A node's static transform, checked: TRS or a matrix (decomposed: rotation and positive scale,
// no shear).
struct Trs {
  Vec3 t = Vec3::Zero();
  Quat r = Quat::Identity();
  Vec3 s = Vec3::Ones();
};
Trs node_trs(const Reader& rd, int index) {
  const auto& n = rd.g.nodes[static_cast<std::size_t>(index)];
  const std::string where = "nodes[" + std::to_string(index) + "]";
  Trs x;
  auto finite = [&](const std::vector<double>& v, std::size_t size, const char* field) {
    if (v.empty()) return false;
    if (v.size() != size) rd.bad(where, std::string(field) + " has " + std::to_string(v.size()) +
                                            " numbers, needs " + std::to_string(size));
    for (double d : v)
      if (!std::isfinite(d) || std::abs(d) > limits::kMaxCoordinate)
        rd.bad(where, std::string(field) + " holds " + shortest(d) + ", not a finite number within 1e150");
    return true;
  };
  if (finite(n.matrix, 16, "matrix")) {
    Eigen::Matrix4d m;
    for (int c = 0; c < 16; ++c) m.data()[c] = n.matrix[static_cast<std::size_t>(c)];
    const Mat3 a = m.block<3, 3>(0, 0);
    for (int c = 0; c < 3; ++c) x.s[c] = a.col(c).norm();
    if (!(x.s.minCoeff() > 0) || a.determinant() <= 0)
      rd.bad(where, "matrix is singular or mirrors");
    const Mat3 r = a * x.s.cwiseInverse().asDiagonal();
    if (!((r.transpose() * r - Mat3::Identity()).cwiseAbs().maxCoeff() < 1e-4))
      rd.bad(where, "matrix has shear (not translation, rotation and scale)");
    x.r = Quat(r).normalized();
    x.t = m.block<3, 1>(0, 3);
    if (m.row(3).cwiseAbs().maxCoeff() != 1.0 || m(3, 3) != 1.0 ||
        m.block<1, 3>(3, 0).cwiseAbs().maxCoeff() != 0)
      rd.bad(where, "matrix's last row is not (0, 0, 0, 1)");
    return x;
  }
  if (finite(n.translation, 3, "translation")) x.t = Vec3(n.translation[0], n.translation[1], n.translation[2]);
  if (finite(n.rotation, 4, "rotation")) {
    x.r = Quat(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]);
    if (!(std::abs(x.r.norm() - 1) < 1e-3)) rd.bad(where, "rotation is not a unit quaternion");
    x.r.normalize();
  }
  if (finite(n.scale, 3, "scale")) x.s = Vec3(n.scale[0], n.scale[1], n.scale[2]);
  return x;
}

// One animated property of a node: key times and values (CUBICSPLINE: in-tangent, value,
// out-tangent per key).
struct Track {
  std::vector<double> times;
  std::vector<double> values;
  int width = 3;  // 3 (translation, scale) or 4 (rotation)
  enum class Interp { Step, Linear, Cubic } interp = Interp::Linear;

  // The value at time t: held before the first key and after the last; STEP holds the key at or
  // before t; LINEAR lerps (rotations: slerp the short way); CUBICSPLINE evaluates the spec's
  // Hermite spline (rotations normalized after).
  Eigen::VectorXd at(double t) const {
    const std::size_t n = times.size();
    auto value = [&](std::size_t k) {
      const std::size_t off = (interp == Interp::Cubic ? 3 * k + 1 : k) * static_cast<std::size_t>(width);
      return Eigen::Map<const Eigen::VectorXd>(values.data() + off, width).eval();
    };
    if (t <= times[0]) return value(0);
    if (t >= times[n - 1]) return value(n - 1);
    const std::size_t k = static_cast<std::size_t>(
        std::upper_bound(times.begin(), times.end(), t) - times.begin() - 1);
    const double dt = times[k + 1] - times[k], u = (t - times[k]) / dt;
    if (interp == Interp::Step) return value(k);
    if (interp == Interp::Linear) {
      if (width == 4) {
        const Eigen::VectorXd a = value(k), b = value(k + 1);
        const Quat qa(a[3], a[0], a[1], a[2]), qb(b[3], b[0], b[1], b[2]);
        const Quat q = slerp(qa.normalized(), qb.normalized(), u);
        Eigen::VectorXd r(4);
        r << q.x(), q.y(), q.z(), q.w();
        return r;
      }
      return (1 - u) * value(k) + u * value(k + 1);
    }
    auto part = [&](std::size_t key, int which) {  // 0 in-tangent, 1 value, 2 out-tangent
      return Eigen::Map<const Eigen::VectorXd>(
                 values.data() + (3 * key + static_cast<std::size_t>(which)) * static_cast<std::size_t>(width), width)
          .eval();
    };
    const double u2 = u * u, u3 = u2 * u;
    Eigen::VectorXd r = (2 * u3 - 3 * u2 + 1) * part(k, 1) + (u3 - 2 * u2 + u) * dt * part(k, 2) +
                        (-2 * u3 + 3 * u2) * part(k + 1, 1) + (u3 - u2) * dt * part(k + 1, 0);
    if (width == 4 && r.norm() > 0) r.normalize();
    return r;
  }
};

struct ParsedFile {
  tinygltf::Model model;
  std::string fs_error;  // why a file callback refused, if one did
  std::filesystem::path base;
};

bool fs_exists(const std::string& path, void* user) {
  auto* pf = static_cast<ParsedFile*>(user);
  // tinygltf passes folder + "/" + uri; a "data:" URI it did not take as base64 data comes so.
  const bool data_uri = path.rfind("data:", 0) == 0 || path.find("/data:") != std::string::npos;
  if (data_uri || pf->base.empty()) {
    if (pf->fs_error.empty())
      pf->fs_error = data_uri
                         ? "a buffer's data URI is not base64 data (data:...;base64,...)"
                         : "a buffer names an external file, which bytes given without a folder cannot have";
    return false;
  }
  std::error_code ec;
  const auto base = std::filesystem::weakly_canonical(pf->base, ec);
  const auto file = std::filesystem::weakly_canonical(path, ec);
  const auto rel = file.lexically_relative(base);
  if (ec || rel.empty() || *rel.begin() == "..") {
    if (pf->fs_error.empty())
      pf->fs_error = "buffer uri names '" + printable(path) +
                     "', outside the glTF file's folder (gmi reads buffers beside the file only)";
    return false;
  }
  return std::filesystem::is_regular_file(file, ec);
}
std::string fs_expand(const std::string& path, void*) { return path; }
bool fs_read(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* user) {
  if (!fs_exists(path, user)) {
    if (err) *err = static_cast<ParsedFile*>(user)->fs_error;
    return false;
  }
  try {
    const std::string bytes = read_file(path);
    out->assign(bytes.begin(), bytes.end());
    return true;
  } catch (const Error& e) {
    static_cast<ParsedFile*>(user)->fs_error = e.what();
    if (err) *err = e.what();
    return false;
  }
}
bool fs_write(std::string*, const std::string&, const std::vector<unsigned char>&, void*) {
  return false;
}
// Images are carried as their bytes, never decoded.
bool keep_image(tinygltf::Image*, const int, std::string*, std::string*, int, int,
                const unsigned char*, int, void*) {
  return true;
}

std::uint32_t u32(std::string_view b, std::size_t at) {
  std::uint32_t v;
  std::memcpy(&v, b.data() + at, 4);
  return v;  // GLB is little-endian, as every machine gmi builds for
}

// The GLB container (header, JSON chunk, optional BIN chunk), checked before tinygltf sees it.
void check_glb(std::string_view b, const std::string& source) {
  if (b.size() < 20) fail(source, "GLB of " + std::to_string(b.size()) + " bytes is shorter than its 20-byte header and first chunk header");
  if (u32(b, 4) != 2) fail(source, "GLB version " + std::to_string(u32(b, 4)) + " (gmi reads glTF 2.0: version 2)");
  if (u32(b, 8) != b.size())
    fail(source, "GLB header says " + std::to_string(u32(b, 8)) + " bytes, the file has " +
                     std::to_string(b.size()) + " (truncated?)");
  const std::uint64_t json_len = u32(b, 12);
  if (u32(b, 16) != 0x4E4F534Au) fail(source, "GLB's first chunk is not JSON");
  if (json_len > b.size() - 20)
    fail(source, "GLB's JSON chunk of " + std::to_string(json_len) + " bytes runs past the end of the file (" +
                     std::to_string(b.size()) + " bytes)");
  std::uint64_t at = 20 + json_len;
  if (at < b.size()) {
    if (b.size() - at < 8) fail(source, "GLB's second chunk header is truncated");
    const std::uint64_t bin_len = u32(b, at);
    if (u32(b, at + 4) != 0x004E4942u) fail(source, "GLB's second chunk is not BIN");
    if (bin_len > b.size() - at - 8)
      fail(source, "GLB's BIN chunk of " + std::to_string(bin_len) + " bytes runs past the end of the file");
  }
}

ParsedFile load_model(std::string_view bytes, const std::string& source,
                      const std::filesystem::path& base_dir) {
  ParsedFile pf;
  pf.base = base_dir;
  tinygltf::TinyGLTF io;
  io.SetFsCallbacks({&fs_exists, &fs_expand, &fs_read, &fs_write, &pf});
  io.SetImageLoader(&keep_image, nullptr);
  std::string err, warn;
  bool ok = false;
  const std::string base = base_dir.empty() ? std::string("/nonexistent-gmi-base") : base_dir.string();
  if (bytes.size() >= 4 && bytes.substr(0, 4) == "glTF") {
    check_glb(bytes, source);
    ok = io.LoadBinaryFromMemory(&pf.model, &err, &warn,
                                 reinterpret_cast<const unsigned char*>(bytes.data()),
                                 static_cast<unsigned int>(bytes.size()), base);
  } else {
    ok = io.LoadASCIIFromString(&pf.model, &err, &warn, bytes.data(),
                                static_cast<unsigned int>(bytes.size()), base);
  }
  if (!ok) {
    std::string why = !pf.fs_error.empty() ? pf.fs_error : err;
    if (const auto nl = why.find('\n'); nl != std::string::npos) why.resize(nl);
    if (why.empty()) why = "not a glTF 2.0 file tinygltf can read";
    fail(source, printable(why));
  }
  if (pf.model.nodes.size() > kMaxNodes)
    fail(source, "nodes: " + std::to_string(pf.model.nodes.size()) + " nodes, more than " +
                     std::to_string(kMaxNodes));
  return pf;
}

// Parents of every node (-1 for none), after checking children indices, single parents and that
// the graph has no cycle.
std::vector<int> parents_of(const Reader& rd) {
  const std::size_t n = rd.g.nodes.size();
  std::vector<int> parent(n, -1);
  for (std::size_t i = 0; i < n; ++i)
    for (int c : rd.g.nodes[i].children) {
      if (c < 0 || static_cast<std::size_t>(c) >= n)
        rd.bad("nodes[" + std::to_string(i) + "]", "child " + std::to_string(c) + " is out of range (the file has " + std::to_string(n) + " nodes)");
      if (parent[static_cast<std::size_t>(c)] != -1 || static_cast<std::size_t>(c) == i)
        rd.bad("nodes[" + std::to_string(c) + "]", "has more than one parent");
      parent[static_cast<std::size_t>(c)] = static_cast<int>(i);
    }
  for (std::size_t i = 0; i < n; ++i) {  // a cycle would make some chain longer than n
    std::size_t steps = 0;
    for (int p = parent[i]; p >= 0; p = parent[static_cast<std::size_t>(p)])
      if (++steps > n) rd.bad("nodes[" + std::to_string(i) + "]", "is its own ancestor");
  }
  return parent;
}

std::string node_name(const tinygltf::Model& g, int i) {
  const std::string& n = g.nodes[static_cast<std::size_t>(i)].name;
  return n.empty() ? "node" + std::to_string(i) : n;
}

int choose_animation(const Reader& rd, const std::string& want) {
  const auto& anims = rd.g.animations;
  if (anims.empty()) fail(rd.source, "animations: the file has no animation (gmi reads motions)");
  if (want.empty()) {
    if (anims.size() == 1) return 0;
    std::string names;
    for (std::size_t i = 0; i < anims.size() && i < 8; ++i)
      names += (i ? ", " : "") + std::to_string(i) + " '" + printable(anims[i].name) + "'";
    fail(rd.source, "animations: the file has " + std::to_string(anims.size()) + " animations (" +
                        names + "); choose one", "animation = \"name\" or an index");
  }
  for (std::size_t i = 0; i < anims.size(); ++i)
    if (anims[i].name == want) return static_cast<int>(i);
  if (!want.empty() && std::all_of(want.begin(), want.end(), [](char c) { return c >= '0' && c <= '9'; }) &&
      want.size() < 10) {
    const auto i = std::stoul(want);
    if (i < anims.size()) return static_cast<int>(i);
  }
  fail(rd.source, "animations: no animation named or numbered '" + printable(want) + "' (the file has " +
                      std::to_string(anims.size()) + ")");
}

Trs trs_of_matrix(const Eigen::Matrix4d& m) {
  Trs x;
  const Mat3 a = m.block<3, 3>(0, 0);
  for (int c = 0; c < 3; ++c) x.s[c] = a.col(c).norm();
  x.r = Quat(Mat3(a * x.s.cwiseInverse().asDiagonal())).normalized();
  x.t = m.block<3, 1>(0, 3);
  return x;
}
Eigen::Matrix4d matrix_of(const Trs& x) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<3, 3>(0, 0) = x.r.toRotationMatrix() * x.s.asDiagonal();
  m.block<3, 1>(0, 3) = x.t;
  return m;
}

}  // namespace

Clip parse(std::string_view bytes, const std::string& source,
           const std::filesystem::path& base_dir, const ReadOptions& opt) {
  if (!(opt.scale > 0) || !std::isfinite(opt.scale))
    fail(source, "scale " + shortest(opt.scale) + " must be finite and > 0");
  ParsedFile pf = load_model(bytes, source, base_dir);
  const tinygltf::Model& g = pf.model;
  const Reader rd{source, g};
  const std::vector<int> parent = parents_of(rd);
  const int ai = choose_animation(rd, opt.animation);
  const auto& anim = g.animations[static_cast<std::size_t>(ai)];
  const std::string aw = "animations[" + std::to_string(ai) + "]";

  // Channels: target node and path, sampler checked.
  std::map<std::pair<int, std::string>, int> channel_of;  // (node, path) -> sampler
  for (std::size_t c = 0; c < anim.channels.size(); ++c) {
    const auto& ch = anim.channels[c];
    const std::string cw = aw + ".channels[" + std::to_string(c) + "]";
    if (ch.sampler < 0 || static_cast<std::size_t>(ch.sampler) >= anim.samplers.size())
      rd.bad(cw, "sampler " + std::to_string(ch.sampler) + " is out of range");
    if (ch.target_path == "weights" || ch.target_node < 0) continue;  // morph weights: not motion
    if (static_cast<std::size_t>(ch.target_node) >= g.nodes.size())
      rd.bad(cw, "target node " + std::to_string(ch.target_node) + " is out of range");
    if (ch.target_path != "translation" && ch.target_path != "rotation" && ch.target_path != "scale")
      rd.bad(cw, "target path '" + printable(ch.target_path) + "' is not translation, rotation, scale or weights");
    channel_of[{ch.target_node, ch.target_path}] = ch.sampler;
  }
  std::set<int> animated;
  for (const auto& [key, s] : channel_of) animated.insert(key.first);
  if (animated.empty()) rd.bad(aw, "has no translation, rotation or scale channel");

  // The skeleton's nodes: the skin's joints (the skin that holds most animated nodes) or, without
  // a skin, the animated nodes; closed under the paths up to their lowest common ancestor, and
  // that ancestor raised to the highest animated node above it.
  int skin = -1;
  std::size_t best = 0;
  for (std::size_t s = 0; s < g.skins.size(); ++s) {
    if (g.skins[s].joints.size() > kMaxNodes) rd.bad("skins[" + std::to_string(s) + "]", "too many joints");
    std::size_t hits = 0;
    for (int j : g.skins[s].joints) {
      if (j < 0 || static_cast<std::size_t>(j) >= g.nodes.size())
        rd.bad("skins[" + std::to_string(s) + "]", "joint " + std::to_string(j) + " is out of range");
      hits += animated.count(j);
    }
    if (hits > best) best = hits, skin = static_cast<int>(s);
  }
  std::vector<int> seeds = skin >= 0 ? g.skins[static_cast<std::size_t>(skin)].joints
                                     : std::vector<int>(animated.begin(), animated.end());
  auto chain_up = [&](int i) {
    std::vector<int> c;
    for (int p = i; p >= 0; p = parent[static_cast<std::size_t>(p)]) c.push_back(p);
    std::reverse(c.begin(), c.end());  // root first
    return c;
  };
  std::vector<int> common = chain_up(seeds[0]);
  for (int s : seeds) {
    const std::vector<int> c = chain_up(s);
    std::size_t k = 0;
    while (k < common.size() && k < c.size() && common[k] == c[k]) ++k;
    common.resize(k);
  }
  if (common.empty())
    rd.bad(skin >= 0 ? "skins[" + std::to_string(skin) + "]" : aw,
           "its joints are not one tree (no common ancestor node); gmi needs one skeleton");
  for (std::size_t k = 0; k + 1 < common.size(); ++k)  // an animated node above: the root goes up
    if (animated.count(common[k])) {
      common.resize(k + 1);
      break;
    }
  const int root = common.back();
  std::vector<char> in(g.nodes.size(), 0);
  in[static_cast<std::size_t>(root)] = 1;
  for (int s : seeds)
    for (int p = s; p != root; p = parent[static_cast<std::size_t>(p)]) in[static_cast<std::size_t>(p)] = 1;
  if (skin < 0) {  // without a skin: the whole subtree below the root
    std::vector<int> stack{root};
    while (!stack.empty()) {
      const int i = stack.back();
      stack.pop_back();
      in[static_cast<std::size_t>(i)] = 1;
      for (int c : g.nodes[static_cast<std::size_t>(i)].children) stack.push_back(c);
    }
  }
  // End sites: a leaf child outside the skeleton (with a skin) or an unanimated leaf without a
  // mesh (without one) becomes its parent's end site, one per joint.
  std::vector<int> end_site(g.nodes.size(), -1);
  for (std::size_t i = 0; i < g.nodes.size(); ++i) {
    const auto& n = g.nodes[i];
    const int p = parent[i];
    if (p < 0 || !in[static_cast<std::size_t>(p)] || !n.children.empty() || n.mesh >= 0 ||
        animated.count(static_cast<int>(i)) || static_cast<int>(i) == root)
      continue;
    if (skin >= 0 && in[i]) continue;
    if (end_site[static_cast<std::size_t>(p)] >= 0) continue;
    end_site[static_cast<std::size_t>(p)] = static_cast<int>(i);
    in[i] = 0;
  }
  // Depth-first order from the root: parents before children.
  std::vector<int> order;
  {
    std::vector<int> stack{root};
    while (!stack.empty()) {
      const int i = stack.back();
      stack.pop_back();
      order.push_back(i);
      const auto& ch = g.nodes[static_cast<std::size_t>(i)].children;
      for (auto it = ch.rbegin(); it != ch.rend(); ++it)
        if (in[static_cast<std::size_t>(*it)]) stack.push_back(*it);
    }
  }
  std::vector<int> index_of(g.nodes.size(), -1);
  for (std::size_t j = 0; j < order.size(); ++j) index_of[static_cast<std::size_t>(order[j])] = static_cast<int>(j);

  // The static transform above the root, folded into the root: rotation, translation and a
  // uniform scale (which scales every length below it).
  Eigen::Matrix4d above = Eigen::Matrix4d::Identity();
  for (int p = parent[static_cast<std::size_t>(root)]; p >= 0; p = parent[static_cast<std::size_t>(p)])
    above = matrix_of(node_trs(rd, p)) * above;
  const Trs a = trs_of_matrix(above);
  if (!(a.s.minCoeff() > 0) || (a.s.maxCoeff() - a.s.minCoeff()) > 1e-6 * a.s.maxCoeff() ||
      above.block<3, 3>(0, 0).determinant() <= 0)
    rd.bad("nodes[" + std::to_string(root) + "]",
           "the transform above the skeleton's root has a non-uniform or mirroring scale");
  const double sa = a.s.mean();

  // Tracks.
  auto track = [&](int sampler, int width, const std::string& what) {
    const auto& s = anim.samplers[static_cast<std::size_t>(sampler)];
    const std::string sw = aw + ".samplers[" + std::to_string(sampler) + "]";
    Track t;
    t.width = width;
    if (s.interpolation == "STEP") t.interp = Track::Interp::Step;
    else if (s.interpolation == "CUBICSPLINE") t.interp = Track::Interp::Cubic;
    else if (s.interpolation.empty() || s.interpolation == "LINEAR") t.interp = Track::Interp::Linear;
    else rd.bad(sw, "interpolation '" + printable(s.interpolation) + "' is not LINEAR, STEP or CUBICSPLINE");
    t.times = rd.accessor(s.input, TINYGLTF_TYPE_SCALAR, sw + " input");
    for (std::size_t k = 1; k < t.times.size(); ++k)
      if (!(t.times[k] > t.times[k - 1]))
        rd.bad(sw, "key " + std::to_string(k) + " at " + shortest(t.times[k]) +
                       " s is not after the key before it (" + shortest(t.times[k - 1]) + " s)");
    t.values = rd.accessor(s.output, width == 4 ? TINYGLTF_TYPE_VEC4 : TINYGLTF_TYPE_VEC3,
                           sw + " output (" + what + ")", width == 4);
    const std::size_t per = t.interp == Track::Interp::Cubic ? 3 : 1;
    if (t.values.size() != t.times.size() * per * static_cast<std::size_t>(width))
      rd.bad(sw, std::to_string(t.values.size() / static_cast<std::size_t>(width)) + " values for " +
                     std::to_string(t.times.size()) + " keys" + (per == 3 ? " (CUBICSPLINE needs 3 per key)" : ""));
    return t;
  };
  const std::size_t n = order.size();
  std::vector<Trs> rest(n);
  std::vector<std::optional<Track>> tt(n), tr(n);
  double t0 = INFINITY, t1 = -INFINITY, dt_min = INFINITY;
  for (std::size_t j = 0; j < n; ++j) {
    const int node = order[j];
    rest[j] = node_trs(rd, node);
    const std::string nw = "nodes[" + std::to_string(node) + "] '" + printable(node_name(g, node)) + "'";
    if ((rest[j].s - Vec3::Ones()).cwiseAbs().maxCoeff() > 1e-5)
      rd.bad(nw, "scale (" + shortest(rest[j].s.x()) + ", " + shortest(rest[j].s.y()) + ", " +
                     shortest(rest[j].s.z()) + "): gmi's skeletons have no scale below their root");
    if (auto it = channel_of.find({node, "scale"}); it != channel_of.end()) {
      const Track s = track(it->second, 3, "scale");
      for (std::size_t k = 0; k < s.values.size(); ++k)
        if (std::abs(s.values[k] - 1) > 1e-5 && (s.interp != Track::Interp::Cubic || (k / 3) % 3 == 1))
          rd.bad(nw, "scale is animated away from 1: gmi's skeletons have no scale");
    }
    if (auto it = channel_of.find({node, "translation"}); it != channel_of.end()) tt[j] = track(it->second, 3, "translation");
    if (auto it = channel_of.find({node, "rotation"}); it != channel_of.end()) tr[j] = track(it->second, 4, "rotation");
    for (const auto* t : {tt[j] ? &*tt[j] : nullptr, tr[j] ? &*tr[j] : nullptr}) {
      if (!t) continue;
      t0 = std::min(t0, t->times.front());
      t1 = std::max(t1, t->times.back());
      for (std::size_t k = 1; k < t->times.size(); ++k) dt_min = std::min(dt_min, t->times[k] - t->times[k - 1]);
    }
  }
  if (!std::isfinite(t0)) rd.bad(aw, "animates no node of the skeleton");

  // Sampling: at a stated rate, or at the smallest key interval (rounded so that the frames span
  // the keys exactly: uniform keys are hit).
  double frame_time = 0;
  double frames_d = 1;
  const double duration = t1 - t0;
  if (opt.fps > 0) {
    frame_time = 1.0 / opt.fps;
    // Key times are 32-bit floats: a duration within 1/1000 of a frame of whole frames is whole.
    frames_d = std::floor(duration * opt.fps + 1e-3) + 1;
  } else if (duration > 0 && std::isfinite(dt_min)) {
    frames_d = std::round(duration / dt_min) + 1;
    frame_time = frames_d > 1 ? duration / (frames_d - 1) : dt_min;
  } else {
    frame_time = 1.0 / 30;
  }
  if (!(frame_time >= limits::kMinFrameTime && frame_time <= limits::kMaxFrameTime))
    rd.bad(aw, "frame time " + shortest(frame_time) + " s is outside 0.00001 to 60 s (keys " +
                   shortest(dt_min) + " s apart at the closest)");
  check_motion_size(source, frames_d, static_cast<int>(n));
  const int frames = static_cast<int>(frames_d);

  // Skeleton.
  std::vector<SkeletonJoint> joints(n);
  std::set<std::string> used;
  for (std::size_t j = 0; j < n; ++j) {
    const int node = order[j];
    SkeletonJoint& sj = joints[j];
    sj.name = node_name(g, node);
    for (int k = 2; used.count(sj.name); ++k) sj.name = node_name(g, node) + "_" + std::to_string(k);
    used.insert(sj.name);
    sj.parent = j == 0 ? -1 : index_of[static_cast<std::size_t>(parent[static_cast<std::size_t>(node)])];
    if (end_site[static_cast<std::size_t>(node)] >= 0) {
      sj.has_end_site = true;
      sj.end_site = node_trs(rd, end_site[static_cast<std::size_t>(node)]).t;
    }
  }
  auto to_motion = [&](Vec3 t, bool is_root) {  // glTF metres -> the motion's units and axes
    t = is_root ? Vec3(a.t + sa * (a.r * t)) : Vec3(sa * t);
    t *= opt.scale;
    return opt.up == UpAxis::Z ? Vec3(t.x(), -t.z(), t.y()) : t;
  };
  const Quat cz(Eigen::AngleAxisd(M_PI / 2, Vec3::UnitX()));  // Y up -> Z up
  auto rot_motion = [&](Quat q, bool is_root) {
    if (is_root) q = a.r * q;
    return opt.up == UpAxis::Z ? Quat((cz * q * cz.conjugate()).normalized()) : q.normalized();
  };
  Motion m;
  m.frame_time = frame_time;
  m.frames = frames;
  m.translations.resize(static_cast<std::size_t>(frames) * n);
  m.rotations.resize(static_cast<std::size_t>(frames) * n);
  for (int f = 0; f < frames; ++f) {
    const double t = t0 + f * frame_time;
    for (std::size_t j = 0; j < n; ++j) {
      Vec3 tv = rest[j].t;
      Quat q = rest[j].r;
      if (tt[j]) tv = tt[j]->at(t);
      if (tr[j]) {
        const Eigen::VectorXd v = tr[j]->at(t);
        q = Quat(v[3], v[0], v[1], v[2]);
        if (!(q.norm() > 1e-6)) rd.bad("nodes[" + std::to_string(order[j]) + "]", "rotation key of length 0");
      }
      const std::size_t i = static_cast<std::size_t>(f) * n + j;
      m.translations[i] = to_motion(tv, j == 0);
      m.rotations[i] = rot_motion(q, j == 0);
    }
  }
  for (std::size_t j = 0; j < n; ++j) {
    SkeletonJoint& sj = joints[j];
    sj.offset = to_motion(rest[j].t, j == 0);
    if (sj.has_end_site) sj.end_site = to_motion(sj.end_site, false);
    bool moves = j == 0;
    for (int f = 0; f < frames && !moves; ++f)
      moves = (m.translations[static_cast<std::size_t>(f) * n + j] - sj.offset).norm() >
              1e-9 * (1 + sj.offset.norm());
    using C = bvh::ChannelType;
    if (moves) {
      sj.channels = {C::Xposition, C::Yposition, C::Zposition};
      sj.has_position = true;
      if (j == 0) sj.offset = m.translations[j];
    }
    sj.channels.insert(sj.channels.end(), {C::Zrotation, C::Xrotation, C::Yrotation});
    sj.has_rotation = true;
    sj.rotation_order = EulerOrder::ZXY;
  }
  // A root without position channels would be written at its offset: the root always has them.
  m.skeleton = std::make_shared<const Skeleton>(std::move(joints), opt.up);

  Clip clip;
  clip.animation = anim.name.empty() ? "animation " + std::to_string(ai) : anim.name;
  clip.animation_index = ai;
  clip.start_time = t0;
  clip.motion = std::move(m);
  if (skin >= 0 && !g.meshes.empty()) {
    auto ch = std::make_shared<Character>();
    ch->model = std::move(pf.model);
    ch->model.animations.clear();
    ch->joint_node = order;
    ch->above = above;
    ch->scale = opt.scale;
    ch->up = opt.up;
    for (const auto& j : clip.motion.skeleton->joints()) ch->names.push_back(j.name);
    clip.character = std::move(ch);
  }
  return clip;
}

Clip read(const std::filesystem::path& path, const ReadOptions& options) {
  const std::string bytes = read_file(path);
  std::filesystem::path base = path.parent_path();
  if (base.empty()) base = ".";
  return parse(bytes, path.string(), base, options);
}

FileInfo info(const std::filesystem::path& path) {
  const std::string bytes = read_file(path);
  std::filesystem::path base = path.parent_path();
  if (base.empty()) base = ".";
  ParsedFile pf = load_model(bytes, path.string(), base);
  const tinygltf::Model& g = pf.model;
  const Reader rd{path.string(), g};
  FileInfo fi;
  fi.generator = g.asset.generator;
  fi.nodes = static_cast<int>(g.nodes.size());
  fi.meshes = static_cast<int>(g.meshes.size());
  fi.skins = static_cast<int>(g.skins.size());
  fi.materials = static_cast<int>(g.materials.size());
  for (const auto& s : g.skins) fi.skin_joints.push_back(static_cast<int>(s.joints.size()));
  for (std::size_t i = 0; i < g.animations.size(); ++i) {
    const auto& an = g.animations[i];
    AnimationInfo ai;
    ai.name = an.name.empty() ? "animation " + std::to_string(i) : an.name;
    ai.channels = static_cast<int>(an.channels.size());
    double lo = INFINITY, hi = -INFINITY;
    for (std::size_t s = 0; s < an.samplers.size(); ++s) {
      const auto& sm = an.samplers[s];
      const std::string in = sm.interpolation.empty() ? "LINEAR" : sm.interpolation;
      if (std::find(ai.interpolations.begin(), ai.interpolations.end(), in) == ai.interpolations.end())
        ai.interpolations.push_back(in);
      const std::vector<double> t = rd.accessor(sm.input, TINYGLTF_TYPE_SCALAR,
                                                "animations[" + std::to_string(i) + "].samplers[" + std::to_string(s) + "] input");
      lo = std::min(lo, t.front());
      hi = std::max(hi, t.back());
      ai.keys = std::max(ai.keys, static_cast<int>(t.size()));
      for (std::size_t k = 2; k < t.size(); ++k)
        if (std::abs((t[k] - t[k - 1]) - (t[1] - t[0])) > 1e-4 * (t[1] - t[0])) ai.uniform = false;
    }
    ai.duration = std::isfinite(lo) ? hi - lo : 0;
    fi.animations.push_back(std::move(ai));
  }
  return fi;
}

}  // namespace gmi::gltf
