// gmi::gltf: round trips on every shared clip, the reader's sampling rules (non-uniform keys,
// STEP / LINEAR / CUBICSPLINE, a stated rate, units and up axis) on hand-made files, and bad files
// refused with one line (docs/gltf.md, docs/limits.md).

#include <gtest/gtest.h>

#include <gmock/gmock.h>
#include <cstring>
#include <nlohmann/json.hpp>

#include "error_of.hpp"
#include "gltf_helpers.hpp"
#include "gmi/core/error.hpp"
#include "gmi/core/io.hpp"
#include "gmi/gltf/gltf.hpp"
#include "gmi/motion/bvh_io.hpp"
#include "test_paths.hpp"

namespace {

using json = nlohmann::json;
using gmi::test::body_height;
using gmi::test::max_joint_distance;

std::string bvh_text_roundtrip(const gmi::Motion& m, gmi::Motion& back) {
  // 10 significant digits: Euler angles unwrapped over a long clip reach thousands of degrees,
  // where BVH's default 6 digits alone move a hand by 1e-5 of the height.
  gmi::MotionWriteOptions wo;
  gmi::bvh::WriteOptions text_options;
  text_options.precision = 10;
  const std::string text = gmi::bvh::write(gmi::motion_to_bvh(m, wo), text_options);
  back = gmi::motion_from_bvh(gmi::bvh::parse(text, "roundtrip.bvh"), m.skeleton->up());
  return text;
}

// BVH -> glTF -> BVH and glTF -> BVH -> glTF on every shared clip (Bandai in cm, CMU): every
// joint of every frame within 1e-5 of the body height.
TEST(GltfRoundTrip, EverySharedClipBothWays) {
  const auto files = gmi::test::mocap_bvh_files();
  ASSERT_EQ(files.size(), gmi::test::mocap_readme_total());
  double worst_bgb = 0, worst_gbg = 0;
  for (const auto& file : files) {
    SCOPED_TRACE(file.string());
    const gmi::Motion src = gmi::load_bvh(file);
    const Eigen::MatrixXd p0 = gmi::joint_positions(src);
    const double h = body_height(p0);
    ASSERT_GT(h, 0);
    // BVH -> glTF (metres: x 0.01) -> motion (x 100) -> BVH text -> motion.
    gmi::gltf::WriteOptions wo;
    wo.scale = 0.01;
    gmi::gltf::ReadOptions ro;
    ro.scale = 100;
    const std::string glb = gmi::gltf::write(src, true, wo);
    const gmi::gltf::Clip clip = gmi::gltf::parse(glb, file.filename().string() + ".glb", {}, ro);
    ASSERT_EQ(clip.motion.joints(), src.joints());
    ASSERT_EQ(clip.motion.frames, src.frames);
    EXPECT_NEAR(clip.motion.frame_time, src.frame_time, 1e-6 * src.frame_time);
    for (int j = 0; j < src.joints(); ++j) {
      EXPECT_EQ(clip.motion.skeleton->joint(j).name, src.skeleton->joint(j).name);
      EXPECT_EQ(clip.motion.skeleton->parent(j), src.skeleton->parent(j));
      EXPECT_EQ(clip.motion.skeleton->joint(j).has_end_site, src.skeleton->joint(j).has_end_site);
    }
    const double e1 = max_joint_distance(gmi::joint_positions(clip.motion), p0) / h;
    gmi::Motion bvh_back;
    bvh_text_roundtrip(clip.motion, bvh_back);
    const double e2 = max_joint_distance(gmi::joint_positions(bvh_back), p0) / h;
    EXPECT_LE(e1, 1e-5);
    EXPECT_LE(e2, 1e-5);
    worst_bgb = std::max({worst_bgb, e1, e2});

    // glTF -> BVH -> glTF: the glTF as read (metres), through BVH text, written and read again.
    const gmi::gltf::Clip g1 = gmi::gltf::parse(glb, "g1.glb", {});
    gmi::Motion via_bvh;
    bvh_text_roundtrip(g1.motion, via_bvh);
    const gmi::gltf::Clip g2 = gmi::gltf::parse(gmi::gltf::write(via_bvh, false), "g2.gltf", {});
    const Eigen::MatrixXd q1 = gmi::joint_positions(g1.motion);
    const double e3 = max_joint_distance(gmi::joint_positions(g2.motion), q1) / body_height(q1);
    EXPECT_LE(e3, 1e-5);
    worst_gbg = std::max(worst_gbg, e3);
  }
  std::printf("%zu clips: BVH->glTF->BVH worst %.3g of the body height, glTF->BVH->glTF %.3g\n",
              files.size(), worst_bgb, worst_gbg);
}

// ---- hand-made files ----

std::string base64(const std::string& in) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  std::size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(in[i]) << 16) |
                       (static_cast<unsigned char>(in[i + 1]) << 8) | static_cast<unsigned char>(in[i + 2]);
    for (int k = 3; k >= 0; --k) out += t[(v >> (6 * k)) & 63];
  }
  if (i < in.size()) {
    unsigned v = static_cast<unsigned char>(in[i]) << 16;
    if (i + 1 < in.size()) v |= static_cast<unsigned char>(in[i + 1]) << 8;
    out += t[(v >> 18) & 63];
    out += t[(v >> 12) & 63];
    out += i + 1 < in.size() ? t[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

// A two-node file (root "hip" at (0, 1, 0), child "knee" 0.5 below) whose root translation is
// keyed at times [0, 0.1, 0.3] with x = [0, 1, 3], y = 1 (CUBICSPLINE: tangents (in, out) (0, 0), (0,
// 10), (0, 0)), and the knee's rotation keyed at [0, 0.3]: identity, then 90 degrees about Z.
json two_node_file(const std::string& interpolation) {
  std::string bin;
  auto put = [&](std::initializer_list<float> v) {
    const std::size_t at = bin.size();
    for (float f : v) bin.append(reinterpret_cast<const char*>(&f), 4);
    return at;
  };
  const bool cubic = interpolation == "CUBICSPLINE";
  const std::size_t times = put({0.f, 0.1f, 0.3f});
  const std::size_t tvals =
      cubic ? put({0, 0, 0, 0, 1, 0, 0, 0, 0,  0, 0, 0, 1, 1, 0, 10, 0, 0,  0, 0, 0, 3, 1, 0, 0, 0, 0})
            : put({0, 1, 0, 1, 1, 0, 3, 1, 0});
  const std::size_t rtimes = put({0.f, 0.3f});
  const float s = static_cast<float>(std::sqrt(0.5));
  const std::size_t rvals = cubic ? put({0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0,  0, 0, 0, 0, 0, 0, s, s, 0, 0, 0, 0})
                                  : put({0, 0, 0, 1, 0, 0, s, s});
  json j;
  j["asset"] = {{"version", "2.0"}};
  j["scene"] = 0;
  j["scenes"] = json::array({{{"nodes", {0}}}});
  j["nodes"] = json::array({{{"name", "hip"}, {"translation", {0, 1, 0}}, {"children", {1}}},
                            {{"name", "knee"}, {"translation", {0, -0.5, 0}}}});
  j["buffers"] = json::array({{{"byteLength", bin.size()},
                               {"uri", "data:application/octet-stream;base64," + base64(bin)}}});
  auto view = [&](std::size_t off, std::size_t len) {
    j["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", off}, {"byteLength", len}});
    return j["bufferViews"].size() - 1;
  };
  auto acc = [&](std::size_t v, std::size_t count, const char* type) {
    j["accessors"].push_back({{"bufferView", v}, {"componentType", 5126}, {"count", count}, {"type", type}});
    return j["accessors"].size() - 1;
  };
  const auto a_t = acc(view(times, 12), 3, "SCALAR");
  j["accessors"][a_t]["min"] = {0};
  j["accessors"][a_t]["max"] = {0.3};
  const auto a_tv = acc(view(tvals, cubic ? 108 : 36), cubic ? 9 : 3, "VEC3");
  const auto a_rt = acc(view(rtimes, 8), 2, "SCALAR");
  const auto a_rv = acc(view(rvals, cubic ? 96 : 32), cubic ? 6 : 2, "VEC4");
  j["animations"] = json::array(
      {{{"name", "test"},
        {"samplers", {{{"input", a_t}, {"output", a_tv}, {"interpolation", interpolation}},
                      {{"input", a_rt}, {"output", a_rv}, {"interpolation", interpolation}}}},
        {"channels", {{{"sampler", 0}, {"target", {{"node", 0}, {"path", "translation"}}}},
                      {{"sampler", 1}, {"target", {{"node", 1}, {"path", "rotation"}}}}}}}});
  return j;
}

gmi::gltf::Clip parse_json(const json& j, const gmi::gltf::ReadOptions& ro = {}) {
  return gmi::gltf::parse(j.dump(), "test.gltf", {}, ro);
}

TEST(GltfReader, NonUniformKeysSampledAtTheSmallestInterval) {
  const auto c = parse_json(two_node_file("LINEAR"));
  const gmi::Motion& m = c.motion;
  ASSERT_EQ(m.joints(), 2);
  EXPECT_EQ(c.animation, "test");
  // Keys 0.1 s apart at the closest over 0.3 s: 4 frames, 0.1 s each (float key times).
  ASSERT_EQ(m.frames, 4);
  EXPECT_NEAR(m.frame_time, 0.1, 1e-7);
  const double xs[] = {0, 1, 2, 3};  // LINEAR: frame 2 (t = 0.2) halfway between 1 and 3
  for (int f = 0; f < 4; ++f) EXPECT_NEAR(m.translation(f, 0).x(), xs[f], 1e-6) << f;
  EXPECT_NEAR(m.translation(0, 0).y(), 1, 1e-12);
  // The knee: slerp from identity to 90 degrees about Z, at 2/3 of the way at t = 0.2.
  EXPECT_NEAR(m.rotation(2, 1).angularDistance(gmi::Quat(Eigen::AngleAxisd(M_PI / 3, gmi::Vec3::UnitZ()))), 0, 1e-6);
  EXPECT_EQ(m.skeleton->joint(1).has_position, false);  // its translation never moves: an offset
  EXPECT_NEAR(m.skeleton->joint(1).offset.y(), -0.5, 1e-12);
}

TEST(GltfReader, StepHoldsTheKeyBefore) {
  const gmi::Motion m = parse_json(two_node_file("STEP")).motion;
  ASSERT_EQ(m.frames, 4);
  EXPECT_NEAR(m.translation(2, 0).x(), 1, 1e-6);  // t = 0.2 holds the key at 0.1
  EXPECT_NEAR(m.translation(3, 0).x(), 3, 1e-6);
  EXPECT_NEAR(m.rotation(2, 1).angularDistance(gmi::Quat::Identity()), 0, 1e-6);
}

TEST(GltfReader, CubicSplineIsTheSpecsHermite) {
  const gmi::Motion m = parse_json(two_node_file("CUBICSPLINE")).motion;
  ASSERT_EQ(m.frames, 4);
  // On [0.1, 0.3] at u = 1/2: 1/2 * 1 + (1/8) * 0.2 * 10 + 1/2 * 3 = 2.25.
  EXPECT_NEAR(m.translation(2, 0).x(), 2.25, 1e-5);
  EXPECT_NEAR(m.translation(1, 0).x(), 1, 1e-6);
}

TEST(GltfReader, StatedRateUnitsAndUpAxis) {
  gmi::gltf::ReadOptions ro;
  ro.fps = 20;
  ro.scale = 100;  // centimetres
  ro.up = gmi::UpAxis::Z;
  const gmi::Motion m = parse_json(two_node_file("LINEAR"), ro).motion;
  ASSERT_EQ(m.frames, 7);  // 0.3 s at 20 fps: frames at 0, 0.05, ..., 0.3
  EXPECT_DOUBLE_EQ(m.frame_time, 0.05);
  EXPECT_EQ(m.skeleton->up(), gmi::UpAxis::Z);
  // glTF (x, y, z) m -> Z up (x, -z, y) cm: the hip 1 m up is 100 cm along Z.
  EXPECT_NEAR(m.translation(0, 0).z(), 100, 1e-9);
  EXPECT_NEAR(m.translation(3, 0).x(), 150, 1e-4);  // t = 0.15: 1.5 m
  const Eigen::MatrixX3d p = gmi::joint_positions(m, 0);
  EXPECT_NEAR(p(1, 2), 50, 1e-9);  // the knee 50 cm above the floor
}

TEST(GltfReader, ChoosesAnAnimationByNameOrIndex) {
  json j = two_node_file("LINEAR");
  json second = j["animations"][0];
  second["name"] = "second";
  j["animations"].push_back(second);
  EXPECT_THAT(gmi::test::error_of([&] { parse_json(j); }),
              testing::HasSubstr("2 animations (0 'test', 1 'second'); choose one"));
  gmi::gltf::ReadOptions ro;
  ro.animation = "second";
  EXPECT_EQ(parse_json(j, ro).animation_index, 1);
  ro.animation = "0";
  EXPECT_EQ(parse_json(j, ro).animation, "test");
  ro.animation = "7";
  EXPECT_THAT(gmi::test::error_of([&] { parse_json(j, ro); }),
              testing::HasSubstr("no animation named or numbered '7'"));
}

// ---- bad files: one line naming the file and the field ----

void expect_refused(const std::string& bytes, const std::string& what,
                    const std::filesystem::path& base = {}) {
  const std::string e = gmi::test::error_of([&] { gmi::gltf::parse(bytes, "bad.glb", base); });
  EXPECT_THAT(e, testing::HasSubstr(what));
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  EXPECT_EQ(e.rfind("bad.glb: ", 0), 0u) << e;
}

std::string small_glb() {
  const gmi::Motion m = gmi::load_bvh(
      gmi::test::mocap("bandai-namco-research-motiondataset/dataset-1_walk_normal_001.bvh"));
  return gmi::gltf::write(gmi::slice(m, 0, 5), true);
}

TEST(GltfBadFiles, TruncatedOrLyingGlbChunks) {
  const std::string glb = small_glb();
  gmi::gltf::parse(glb, "ok.glb", {});
  expect_refused(glb.substr(0, glb.size() - 7), "GLB header says");
  expect_refused(glb.substr(0, 12), "shorter than its 20-byte header");
  std::string lie = glb;
  const std::uint32_t huge = 0x7fffffff;
  std::memcpy(lie.data() + 12, &huge, 4);  // the JSON chunk's length
  expect_refused(lie, "JSON chunk of 2147483647 bytes runs past the end");
  std::string bin = glb;  // the BIN chunk's length
  std::uint32_t json_len;
  std::memcpy(&json_len, bin.data() + 12, 4);
  std::memcpy(bin.data() + 20 + json_len, &huge, 4);
  expect_refused(bin, "BIN chunk of 2147483647 bytes runs past the end");
  std::string version = glb;
  version[4] = 1;
  expect_refused(version, "GLB version 1");
}

TEST(GltfBadFiles, BadAccessorsIndicesAndCounts) {
  const json good = json::parse(gmi::gltf::write(
      gmi::slice(gmi::load_bvh(gmi::test::mocap(
                     "bandai-namco-research-motiondataset/dataset-1_walk_normal_001.bvh")),
                 0, 5),
      false));
  auto refused = [&](auto edit, const std::string& what) {
    json j = good;
    edit(j);
    expect_refused(j.dump(), what);
  };
  refused([](json& j) { j["accessors"][0]["count"] = 2000000000; },
          "count 2000000000 is outside 1 to 16777216");
  refused([](json& j) { j["accessors"][1]["count"] = 1000; }, "1000 elements from byte 0 need");
  refused([](json& j) { j["accessors"][0]["bufferView"] = 999; }, "bufferView 999 is out of range");
  refused([](json& j) { j["accessors"][1]["componentType"] = 5121; }, "component type 5121 is not float (5126)");
  refused([](json& j) { j["accessors"][2]["componentType"] = 5125; },
          "component type 5125 is not float or a normalized integer");
  refused([](json& j) { j["animations"][0]["channels"][0]["target"]["node"] = 5000; },
          "target node 5000 is out of range");
  refused([](json& j) { j["animations"][0]["channels"][0]["sampler"] = 5000; },
          "sampler 5000 is out of range");
  refused([](json& j) { j["nodes"][0]["children"].push_back(77777); }, "child 77777 is out of range");
  refused([](json& j) { j["nodes"][1]["children"].push_back(0); }, "nodes[0]: is its own ancestor");
  refused([](json& j) { j["nodes"][2]["children"].push_back(1); }, "nodes[1]: has more than one parent");
  refused([](json& j) { j["bufferViews"][0]["byteLength"] = 1000000000; }, "run past the end of buffer 0");
  refused([](json& j) { j["animations"][0]["samplers"][0]["interpolation"] = "BEZIER"; },
          "interpolation 'BEZIER'");
  refused([](json& j) { j["animations"] = json::array(); }, "the file has no animation");
  refused([](json& j) { j["nodes"][1]["scale"] = {1, 2, 1}; }, "gmi's skeletons have no scale");
  refused([](json& j) { j["buffers"][0]["uri"] = "data:application/octet-stream,AAAA"; },
          "data URI is not base64");
  refused([](json& j) { j["buffers"][0]["uri"] = "data:application/octet-stream;base64,@@@@"; },
          "bad.glb: ");
}

TEST(GltfBadFiles, BufferOutsideTheFilesFolder) {
  const gmi::test::ScratchDir dir("gltf_outside");
  const auto inner = dir.path / "inner";
  std::filesystem::create_directories(inner);
  gmi::write_file_atomic(dir.path / "secret.bin", std::string(64, 'x'));
  json j = two_node_file("LINEAR");
  j["buffers"][0]["uri"] = "../secret.bin";
  j["buffers"][0]["byteLength"] = 64;
  expect_refused(j.dump(), "outside the glTF file's folder", inner);
  j["buffers"][0]["uri"] = (dir.path / "secret.bin").string();
  expect_refused(j.dump(), "outside the glTF file's folder", inner);
  j["buffers"][0]["uri"] = "missing.bin";
  expect_refused(j.dump(), "bad.glb: ", inner);
}

}  // namespace
// The character a clip holds goes with its last clip (nothing else keeps it).
TEST(GltfReader, CharacterGoesWithItsClip) {
  std::weak_ptr<const gmi::gltf::Character> w;
  {
    const auto c = gmi::gltf::read(gmi::test::fixture("gltf/three_skinned.glb"));
    w = c.character;
    EXPECT_FALSE(w.expired());
  }
  EXPECT_TRUE(w.expired()) << w.use_count();
}
