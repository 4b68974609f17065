// Motion -> glTF 2.0 (docs/gltf.md, "Writing"): the skeleton as nodes, one animation with a
// translation and a rotation channel per joint (LINEAR, keys at the frames), and either the
// source file's character or a generated body: a box along every bone, skinned rigidly to the
// bone's parent joint.

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>

#include "character.hpp"
#include "gmi/core/error.hpp"
#include "gmi/core/io.hpp"
#include "gmi/gltf/gltf.hpp"

namespace gmi::gltf {
namespace {

// glTF space (metres, Y up) from the motion's: lengths times `scale`; a Z-up motion turned -90
// degrees about X ((x, y, z) -> (x, z, -y)), a proper rotation, so rotations are conjugated.
struct ToGltf {
  double scale = 1;
  bool z_up = false;
  Vec3 point(const Vec3& v) const {
    return z_up ? Vec3(v.x(), v.z(), -v.y()) * scale : Vec3(v * scale);
  }
  Quat rotation(const Quat& q) const {
    if (!z_up) return q;
    const Quat c(Eigen::AngleAxisd(-M_PI / 2, Vec3::UnitX()));
    return (c * q * c.conjugate()).normalized();
  }
};

class Buffers {
 public:
  explicit Buffers(tinygltf::Model& m, int buffer) : m_(m), buffer_(buffer) {}
  int view(const void* data, std::size_t bytes, int target = 0) {
    auto& b = m_.buffers[static_cast<std::size_t>(buffer_)].data;
    while (b.size() % 4) b.push_back(0);
    tinygltf::BufferView v;
    v.buffer = buffer_;
    v.byteOffset = b.size();
    v.byteLength = bytes;
    if (target) v.target = target;
    const auto* p = static_cast<const unsigned char*>(data);
    b.insert(b.end(), p, p + bytes);
    m_.bufferViews.push_back(v);
    return static_cast<int>(m_.bufferViews.size() - 1);
  }
  int accessor(const std::vector<float>& values, int type, int components,
               bool bounds = false, int target = 0) {
    tinygltf::Accessor a;
    a.bufferView = view(values.data(), values.size() * sizeof(float), target);
    a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    a.type = type;
    a.count = values.size() / static_cast<std::size_t>(components);
    if (bounds) {
      a.minValues.assign(static_cast<std::size_t>(components), INFINITY);
      a.maxValues.assign(static_cast<std::size_t>(components), -INFINITY);
      for (std::size_t i = 0; i < values.size(); ++i) {
        const auto k = i % static_cast<std::size_t>(components);
        a.minValues[k] = std::min<double>(a.minValues[k], values[i]);
        a.maxValues[k] = std::max<double>(a.maxValues[k], values[i]);
      }
    }
    m_.accessors.push_back(a);
    return static_cast<int>(m_.accessors.size() - 1);
  }
  template <class T>
  int integers(const std::vector<T>& values, int component_type, int type, std::size_t count,
               int target) {
    tinygltf::Accessor a;
    a.bufferView = view(values.data(), values.size() * sizeof(T), target);
    a.componentType = component_type;
    a.type = type;
    a.count = count;
    m_.accessors.push_back(a);
    return static_cast<int>(m_.accessors.size() - 1);
  }

 private:
  tinygltf::Model& m_;
  int buffer_;
};

std::vector<double> vec(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
std::vector<double> vec(const Quat& q) { return {q.x(), q.y(), q.z(), q.w()}; }

// Local transforms of every joint and frame in glTF space; quaternions kept in one hemisphere
// from frame to frame (the keys are hit exactly either way; between them a client slerps the
// short way).
struct Tracks {
  std::vector<Vec3> t;  // frames x joints
  std::vector<Quat> r;
};
Tracks tracks_of(const Motion& m, const ToGltf& to) {
  const int n = m.joints();
  Tracks k;
  k.t.resize(m.translations.size());
  k.r.resize(m.rotations.size());
  for (int f = 0; f < m.frames; ++f)
    for (int j = 0; j < n; ++j) {
      const std::size_t i = static_cast<std::size_t>(f) * n + j;
      k.t[i] = to.point(m.translations[i]);
      Quat q = to.rotation(m.rotations[i].normalized());
      if (f > 0 && q.dot(k.r[i - n]) < 0) q.coeffs() = -q.coeffs();
      k.r[i] = q;
    }
  return k;
}

// Checks that the key times f * frame_time are strictly increasing as 32-bit floats (what glTF
// stores), and returns them.
std::vector<float> key_times(const Motion& m) {
  std::vector<float> t(static_cast<std::size_t>(m.frames));
  for (int f = 0; f < m.frames; ++f) {
    t[static_cast<std::size_t>(f)] = static_cast<float>(f * m.frame_time);
    if (f > 0 && !(t[static_cast<std::size_t>(f)] > t[static_cast<std::size_t>(f) - 1]))
      fail("glTF output",
           "frame " + std::to_string(f) + " at " + shortest(f * m.frame_time) +
               " s is not after the frame before it in 32-bit float seconds (glTF's key times)",
           "a shorter motion or a longer frame time");
  }
  return t;
}

void add_animation(tinygltf::Model& g, Buffers& b, const Motion& m, const Tracks& k,
                   const std::vector<int>& joint_node) {
  const int n = m.joints();
  tinygltf::Animation anim;
  anim.name = "gmi";
  const int input = b.accessor(key_times(m), TINYGLTF_TYPE_SCALAR, 1, true);
  for (int j = 0; j < n; ++j) {
    std::vector<float> tv, rv;
    tv.reserve(static_cast<std::size_t>(m.frames) * 3);
    rv.reserve(static_cast<std::size_t>(m.frames) * 4);
    for (int f = 0; f < m.frames; ++f) {
      const std::size_t i = static_cast<std::size_t>(f) * n + j;
      for (int c = 0; c < 3; ++c) tv.push_back(static_cast<float>(k.t[i][c]));
      // Normalized again in float, so that the stored quaternion is unit to float precision.
      Eigen::Vector4f q(static_cast<float>(k.r[i].x()), static_cast<float>(k.r[i].y()),
                        static_cast<float>(k.r[i].z()), static_cast<float>(k.r[i].w()));
      q.normalize();
      for (int c = 0; c < 4; ++c) rv.push_back(q[c]);
    }
    for (int path = 0; path < 2; ++path) {
      tinygltf::AnimationSampler s;
      s.input = input;
      s.output = path == 0 ? b.accessor(tv, TINYGLTF_TYPE_VEC3, 3)
                           : b.accessor(rv, TINYGLTF_TYPE_VEC4, 4);
      s.interpolation = "LINEAR";
      anim.samplers.push_back(s);
      tinygltf::AnimationChannel c;
      c.sampler = static_cast<int>(anim.samplers.size() - 1);
      c.target_node = joint_node[static_cast<std::size_t>(j)];
      c.target_path = path == 0 ? "translation" : "rotation";
      anim.channels.push_back(c);
    }
  }
  g.animations.push_back(std::move(anim));
}

// A box from a to b (global rest positions, glTF space) of half-width w, skinned to joint `bone`.
void add_box(const Vec3& a, const Vec3& b, double w, int bone, std::vector<float>& pos,
             std::vector<std::uint16_t>& joints, std::vector<float>& weights,
             std::vector<std::uint32_t>& index) {
  const Vec3 d = (b - a).normalized();
  const Vec3 helper = std::abs(d.y()) < 0.9 ? Vec3::UnitY() : Vec3::UnitX();
  const Vec3 u = d.cross(helper).normalized() * w, v = d.cross(u).normalized() * w;
  const auto base = static_cast<std::uint32_t>(pos.size() / 3);
  for (int end = 0; end < 2; ++end)
    for (int corner = 0; corner < 4; ++corner) {
      const Vec3 p = (end ? b : a) + (corner & 1 ? u : Vec3(-u)) + (corner & 2 ? v : Vec3(-v));
      for (int c = 0; c < 3; ++c) pos.push_back(static_cast<float>(p[c]));
      joints.insert(joints.end(), {static_cast<std::uint16_t>(bone), 0, 0, 0});
      weights.insert(weights.end(), {1.f, 0.f, 0.f, 0.f});
    }
  // Corners: bit 0 = +u, bit 1 = +v, +4 = the b end. Faces wound outward (counter-clockwise).
  static constexpr std::uint32_t faces[12][3] = {
      {0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6},   // a end (-d), b end (+d)
      {0, 1, 4}, {1, 5, 4}, {2, 6, 3}, {3, 6, 7},   // -v, +v
      {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};  // -u, +u
  for (const auto& f : faces)
    for (std::uint32_t c : f) index.push_back(base + c);
}

// The generated body: rest pose (offsets, identity rotations) in glTF space; a box along every
// bone (joint to child joint, joint to end site) skinned to the joint it hangs from. Returns
// false when the skeleton has no bone of positive length.
bool add_body(tinygltf::Model& g, Buffers& b, const Skeleton& s, const ToGltf& to,
              const std::vector<int>& joint_node, int body_root = 0) {
  const int n = s.size();
  std::vector<bool> above(static_cast<std::size_t>(n), false);  // the body root's ancestors
  if (body_root > 0 && body_root < n)
    for (int j = s.parent(body_root); j >= 0; j = s.parent(j)) above[static_cast<std::size_t>(j)] = true;
  std::vector<Vec3> rest(static_cast<std::size_t>(n));
  for (int j = 0; j < n; ++j)
    rest[static_cast<std::size_t>(j)] =
        to.point(s.joint(j).offset) +
        (s.parent(j) >= 0 ? rest[static_cast<std::size_t>(s.parent(j))] : Vec3::Zero());
  std::vector<std::pair<Vec3, std::pair<Vec3, int>>> bones;  // (from, (to, joint))
  for (int j = 0; j < n; ++j) {
    if (above[static_cast<std::size_t>(j)]) continue;  // no box hangs from it
    if (s.parent(j) >= 0 && !above[static_cast<std::size_t>(s.parent(j))])
      bones.push_back({rest[static_cast<std::size_t>(s.parent(j))],
                       {rest[static_cast<std::size_t>(j)], s.parent(j)}});
    if (s.joint(j).has_end_site)
      bones.push_back({rest[static_cast<std::size_t>(j)],
                       {rest[static_cast<std::size_t>(j)] + to.point(s.joint(j).end_site), j}});
  }
  Vec3 lo = Vec3::Constant(INFINITY), hi = Vec3::Constant(-INFINITY);
  for (const auto& bone : bones) {
    lo = lo.cwiseMin(bone.first).cwiseMin(bone.second.first);
    hi = hi.cwiseMax(bone.first).cwiseMax(bone.second.first);
  }
  const double size = bones.empty() ? 0 : (hi - lo).maxCoeff();
  std::vector<float> pos, weights;
  std::vector<std::uint16_t> joints;
  std::vector<std::uint32_t> index;
  for (const auto& [from, rest_to] : bones) {
    const double length = (rest_to.first - from).norm();
    if (!(length > 1e-6 * size)) continue;
    const double w = std::clamp(0.12 * length, 0.012 * size, 0.05 * size);
    add_box(from, rest_to.first, w, rest_to.second, pos, joints, weights, index);
  }
  if (pos.empty()) return false;

  tinygltf::Primitive prim;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  prim.attributes["POSITION"] =
      b.accessor(pos, TINYGLTF_TYPE_VEC3, 3, true, TINYGLTF_TARGET_ARRAY_BUFFER);
  const std::size_t vertices = pos.size() / 3;
  if (n <= 256) {
    std::vector<std::uint8_t> j8(joints.begin(), joints.end());
    prim.attributes["JOINTS_0"] = b.integers(j8, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                                             TINYGLTF_TYPE_VEC4, vertices,
                                             TINYGLTF_TARGET_ARRAY_BUFFER);
  } else {
    prim.attributes["JOINTS_0"] = b.integers(joints, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                                             TINYGLTF_TYPE_VEC4, vertices,
                                             TINYGLTF_TARGET_ARRAY_BUFFER);
  }
  prim.attributes["WEIGHTS_0"] =
      b.accessor(weights, TINYGLTF_TYPE_VEC4, 4, false, TINYGLTF_TARGET_ARRAY_BUFFER);
  prim.indices = b.integers(index, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR,
                            index.size(), TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
  tinygltf::Material mat;
  mat.name = "body";
  mat.pbrMetallicRoughness.baseColorFactor = {0.78, 0.74, 0.68, 1.0};
  mat.pbrMetallicRoughness.metallicFactor = 0.0;
  mat.pbrMetallicRoughness.roughnessFactor = 0.8;
  g.materials.push_back(mat);
  prim.material = static_cast<int>(g.materials.size() - 1);
  tinygltf::Mesh mesh;
  mesh.name = "body";
  mesh.primitives.push_back(prim);
  g.meshes.push_back(mesh);

  // Inverse bind matrices: the rest pose has identity rotations, so each is a translation.
  std::vector<float> ibm;
  tinygltf::Skin skin;
  skin.name = "skeleton";
  for (int j = 0; j < n; ++j) {
    Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
    m.block<3, 1>(0, 3) = -rest[static_cast<std::size_t>(j)].cast<float>();
    for (int c = 0; c < 16; ++c) ibm.push_back(m.data()[c]);  // column-major, as glTF
    skin.joints.push_back(joint_node[static_cast<std::size_t>(j)]);
  }
  skin.inverseBindMatrices = b.accessor(ibm, TINYGLTF_TYPE_MAT4, 16);
  skin.skeleton = joint_node[0];
  g.skins.push_back(skin);

  tinygltf::Node node;
  node.name = "body";
  node.mesh = static_cast<int>(g.meshes.size() - 1);
  node.skin = static_cast<int>(g.skins.size() - 1);
  g.nodes.push_back(node);
  g.scenes[0].nodes.push_back(static_cast<int>(g.nodes.size() - 1));
  return true;
}

tinygltf::Model fresh_model(const Motion& m, const ToGltf& to, std::vector<int>& joint_node) {
  tinygltf::Model g;
  g.asset.version = "2.0";
  g.asset.generator = "gmi";
  g.buffers.emplace_back();
  g.scenes.emplace_back();
  g.defaultScene = 0;
  const Skeleton& s = *m.skeleton;
  const int n = s.size();
  joint_node.assign(static_cast<std::size_t>(n), -1);
  for (int j = 0; j < n; ++j) {
    tinygltf::Node node;
    node.name = s.joint(j).name;
    // The node's own transform is the first frame's pose: what a client shows without playing.
    node.translation = vec(to.point(m.translation(0, j)));
    node.rotation = vec(to.rotation(m.rotation(0, j).normalized()));
    g.nodes.push_back(node);
    joint_node[static_cast<std::size_t>(j)] = static_cast<int>(g.nodes.size() - 1);
    if (s.parent(j) >= 0)
      g.nodes[static_cast<std::size_t>(joint_node[static_cast<std::size_t>(s.parent(j))])]
          .children.push_back(joint_node[static_cast<std::size_t>(j)]);
    else
      g.scenes[0].nodes.push_back(joint_node[static_cast<std::size_t>(j)]);
  }
  // End sites as leaf nodes (no animation: their offset never changes), read back as end sites.
  for (int j = 0; j < n; ++j) {
    if (!s.joint(j).has_end_site) continue;
    tinygltf::Node node;
    node.name = s.joint(j).name + "_end";
    node.translation = vec(to.point(s.joint(j).end_site));
    g.nodes.push_back(node);
    g.nodes[static_cast<std::size_t>(joint_node[static_cast<std::size_t>(j)])].children.push_back(
        static_cast<int>(g.nodes.size() - 1));
  }
  return g;
}

void meshes_to_root(tinygltf::Model& g);

// The character's joints are the skeleton's, by name and in order.
void check_joints(const Skeleton& s, const Character& ch) {
  const int n = s.size();
  if (n != static_cast<int>(ch.names.size()))
    fail("glTF output", "the motion has " + std::to_string(n) + " joints, its character " +
                            std::to_string(ch.names.size()));
  for (int j = 0; j < n; ++j)
    if (s.joint(j).name != ch.names[static_cast<std::size_t>(j)])
      fail("glTF output", "joint " + std::to_string(j) + " is '" + s.joint(j).name +
                              "', its character's '" + ch.names[static_cast<std::size_t>(j)] + "'");
}

// The character's file with the motion as its one animation: the joints' tracks in the file's
// own frame (the folded transform above the root taken back out of the root).
tinygltf::Model on_character(const Motion& m, const Character& ch, Tracks k) {
  const Skeleton& s = *m.skeleton;
  const int n = s.size();
  check_joints(s, ch);
  const Eigen::Matrix4d above_inv = ch.above.inverse();
  const Mat3 a = above_inv.block<3, 3>(0, 0);
  const double sa = std::cbrt(a.determinant());
  const Quat ra(a / sa);
  for (int f = 0; f < m.frames; ++f)
    for (int j = 0; j < n; ++j) {
      const std::size_t i = static_cast<std::size_t>(f) * n + j;
      if (s.parent(j) < 0) {
        k.t[i] = a * k.t[i] + above_inv.block<3, 1>(0, 3);
        k.r[i] = (ra * k.r[i]).normalized();
      } else {
        k.t[i] *= sa;
      }
    }
  tinygltf::Model g = ch.model;
  g.asset.generator = "gmi";
  if (g.buffers.empty()) g.buffers.emplace_back();
  Buffers b(g, 0);
  for (int j = 0; j < n; ++j) {
    auto& node = g.nodes[static_cast<std::size_t>(ch.joint_node[static_cast<std::size_t>(j)])];
    node.matrix.clear();
    node.translation = vec(k.t[static_cast<std::size_t>(j)]);
    node.rotation = vec(k.r[static_cast<std::size_t>(j)]);
    node.scale.clear();
  }
  add_animation(g, b, m, k, ch.joint_node);
  meshes_to_root(g);
  return g;
}

// A skinned mesh's node is placed at the scene's root without a transform of its own (the spec
// ignores both for skinned meshes; Blender exports it under the armature, which the validator
// warns about). Nodes with children stay where they are.
void meshes_to_root(tinygltf::Model& g) {
  std::vector<int> parent(g.nodes.size(), -1);
  for (std::size_t i = 0; i < g.nodes.size(); ++i)
    for (int c : g.nodes[i].children) parent[static_cast<std::size_t>(c)] = static_cast<int>(i);
  for (std::size_t i = 0; i < g.nodes.size(); ++i) {
    auto& node = g.nodes[i];
    if (node.skin < 0 || node.mesh < 0 || !node.children.empty()) continue;
    node.translation.clear();
    node.rotation.clear();
    node.scale.clear();
    node.matrix.clear();
    const int p = parent[i];
    if (p < 0) continue;
    auto& siblings = g.nodes[static_cast<std::size_t>(p)].children;
    siblings.erase(std::remove(siblings.begin(), siblings.end(), static_cast<int>(i)), siblings.end());
    if (g.scenes.empty()) g.scenes.emplace_back();
    const int scene = g.defaultScene >= 0 && static_cast<std::size_t>(g.defaultScene) < g.scenes.size()
                          ? g.defaultScene : 0;
    g.scenes[static_cast<std::size_t>(scene)].nodes.push_back(static_cast<int>(i));
  }
}

std::string bytes_of(tinygltf::Model& g, bool binary) {
  tinygltf::TinyGLTF io;
  std::ostringstream out;
  if (!io.WriteGltfSceneToStream(&g, out, /*prettyPrint=*/!binary, binary))
    fail("glTF output", "tinygltf could not write the file");
  return out.str();
}

}  // namespace

std::string write(const Motion& m, bool binary, const WriteOptions& options) {
  if (!m.skeleton || m.joints() == 0 || m.frames == 0)
    fail("glTF output", "the motion has no joints or no frames");
  if (!(options.scale > 0) || !std::isfinite(options.scale))
    fail("glTF output", "scale " + shortest(options.scale) + " must be finite and > 0");
  const ToGltf to{options.scale, m.skeleton->up() == UpAxis::Z};
  Tracks k = tracks_of(m, to);
  tinygltf::Model g;
  if (options.character) {
    g = on_character(m, *options.character, std::move(k));
  } else {
    std::vector<int> joint_node;
    g = fresh_model(m, to, joint_node);
    Buffers b(g, 0);
    add_animation(g, b, m, k, joint_node);
    if (options.body_mesh) add_body(g, b, *m.skeleton, to, joint_node, options.body_root);
  }
  return bytes_of(g, binary);
}

std::string write_character(const Skeleton& s, bool binary, const WriteOptions& options) {
  if (s.size() == 0) fail("glTF output", "the skeleton has no joints");
  if (!(options.scale > 0) || !std::isfinite(options.scale))
    fail("glTF output", "scale " + shortest(options.scale) + " must be finite and > 0");
  tinygltf::Model g;
  if (options.character) {
    check_joints(s, *options.character);
    g = options.character->model;  // read without its animations: the file's rest pose
    g.asset.generator = "gmi";
    meshes_to_root(g);
  } else {
    // One frame at rest: the joints at their offsets, identity rotations (the body's bind pose).
    const Motion rest = Motion::rest(std::make_shared<const Skeleton>(s), 1, 1.0 / 30);
    const ToGltf to{options.scale, s.up() == UpAxis::Z};
    std::vector<int> joint_node;
    g = fresh_model(rest, to, joint_node);
    Buffers b(g, 0);
    if (!add_body(g, b, s, to, joint_node, options.body_root))
      fail("glTF output", "the skeleton has no bone of positive length to put a body on");
  }
  return bytes_of(g, binary);
}

void save(const Motion& motion, const std::filesystem::path& path, const WriteOptions& options) {
  try {
    write_file_atomic(path, write(motion, !is_gltf_json_path(path), options));
  } catch (const Error& e) {
    const std::string what = e.what();
    if (what.rfind("glTF output", 0) == 0) throw Error(path.string() + what.substr(11));
    throw;
  }
}

namespace {

std::string lower_extension(const std::filesystem::path& path) {
  std::string e = path.extension().string();
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

}  // namespace

bool is_gltf_path(const std::filesystem::path& path) {
  const std::string e = lower_extension(path);
  return e == ".glb" || e == ".gltf";
}

bool is_gltf_json_path(const std::filesystem::path& path) { return lower_extension(path) == ".gltf"; }

}  // namespace gmi::gltf
