// Real clients on the glTF files gmi writes (docs/gltf.md, "Tests"): Khronos' glTF-Validator (0
// errors, 0 warnings) and three.js' GLTFLoader in node (world joint positions at every frame equal
// gmi's forward kinematics to 1e-5 of the body height), on captured clips (Bandai in cm, CMU), a
// Z-up motion and a synthesized one, each as .glb and .gltf.

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "gltf_helpers.hpp"
#include "gmi/core/progress.hpp"
#include "gmi/gltf/gltf.hpp"
#include "gmi/interp/builder.hpp"
#include "gmi/runtime/synthesizer.hpp"
#include "gmi/motion/bvh_io.hpp"
#include "gmi/chain/chain.hpp"
#include "reach_family.hpp"
#include "walk_family.hpp"
#include "test_paths.hpp"

namespace {

struct NodeRun {
  int rc = -1;
  std::string out;
};
NodeRun run_node(const std::string& args) {
  const std::string cmd = std::string(GMI_NODE) + " " + GMI_GLTF_CHECK + " " + args + " 2>&1";
  NodeRun r;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, p)) r.out += buf;
  const int status = ::pclose(p);
  r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

// The files of this binary: each case writes FILE.glb and FILE.gltf and the expected positions;
// the clients run once over all of them (node and the validator start once: about 1 s each).
struct Case {
  std::string name;
  double height = 0;
};
std::vector<Case>& cases() {
  static std::vector<Case> c;
  return c;
}
nlohmann::json& jobs() {
  static nlohmann::json j = nlohmann::json::array();
  return j;
}

// The expected world positions of `m`'s joints (gmi's forward kinematics, glTF space).
std::filesystem::path expected_positions(const gmi::Motion& m, double scale, const std::string& name,
                                         double start_time = 0) {
  const auto dir = gmi::test::scratch("gltf_clients");
  const Eigen::MatrixXd p = gmi::test::gltf_space_positions(m, scale);
  nlohmann::json e;
  e["frame_time"] = m.frame_time;
  e["start_time"] = start_time;
  e["frames"] = m.frames;
  e["height"] = gmi::test::body_height(p);
  e["joints"] = nlohmann::json::array();
  for (const auto& j : m.skeleton->joints()) e["joints"].push_back(j.name);
  e["positions"] = nlohmann::json::array();
  for (int f = 0; f < m.frames; ++f) {
    std::vector<double> row(static_cast<std::size_t>(p.cols()));
    for (int c = 0; c < p.cols(); ++c) row[static_cast<std::size_t>(c)] = p(f, c);
    e["positions"].push_back(row);
  }
  const auto expected = dir / (name + ".json");
  std::ofstream(expected) << e.dump();
  cases().push_back({name, e["height"].get<double>()});
  return expected;
}

void add_case(const gmi::Motion& m, double scale, const std::string& name) {
  const auto dir = gmi::test::scratch("gltf_clients");
  gmi::gltf::WriteOptions wo;
  wo.scale = scale;
  const auto expected = expected_positions(m, scale, name);
  for (const char* ext : {".glb", ".gltf"}) {
    const auto file = dir / (name + ext);
    gmi::gltf::save(m, file, wo);
    jobs().push_back({{"file", file.string()}, {"expected", expected.string()}, {"skinned", 1}});
  }
}

TEST(GltfClients, CapturedClips) {
  const gmi::Motion m = gmi::load_bvh(
      gmi::test::mocap("bandai-namco-research-motiondataset/dataset-1_walk_normal_001.bvh"));
  add_case(m, 0.01, "bandai_walk");  // centimetres
  const gmi::Motion cmu = gmi::load_bvh(gmi::test::mocap("cmu-via-bvh11/131_01.bvh"));
  // bvh11's CMU conversions are in the CMU's own unit (0.45 inch, 0.056444 m per the CMU notes).
  add_case(gmi::slice(cmu, 0, std::min(cmu.frames, 240)), 0.056444, "cmu_131_01");
}

// The Bandai walk stood up along Z: (x, y, z) -> (x, -z, y), rotations conjugated (+90 degrees
// about X), skeleton Z up.
gmi::Motion z_up_of(const gmi::Motion& y) {
  const gmi::Quat c(Eigen::AngleAxisd(M_PI / 2, gmi::Vec3::UnitX()));
  auto turn = [](const gmi::Vec3& v) { return gmi::Vec3(v.x(), -v.z(), v.y()); };
  std::vector<gmi::SkeletonJoint> joints = y.skeleton->joints();
  for (auto& j : joints) {
    j.offset = turn(j.offset);
    j.end_site = turn(j.end_site);
  }
  gmi::Motion z = y;
  z.skeleton = std::make_shared<const gmi::Skeleton>(std::move(joints), gmi::UpAxis::Z);
  for (auto& t : z.translations) t = turn(t);
  for (auto& q : z.rotations) q = (c * q * c.conjugate()).normalized();
  return z;
}

TEST(GltfClients, ZUpMotionIsTurnedYUp) {
  const gmi::Motion y = gmi::slice(gmi::load_bvh(gmi::test::mocap(
      "bandai-namco-research-motiondataset/dataset-1_walk_normal_001.bvh")), 0, 60);
  const gmi::Motion z = z_up_of(y);
  // The Z-up motion's positions are the Y-up clip's turned; written as glTF they are the Y-up
  // clip's again (the writer's turn, checked here against the clip itself, and by three.js).
  const Eigen::MatrixXd py = gmi::joint_positions(y) * 0.01,
                        pz = gmi::test::gltf_space_positions(z, 0.01);
  EXPECT_LT(gmi::test::max_joint_distance(py, pz), 1e-9);
  add_case(z, 0.01, "zup_walk");
}

TEST(GltfClients, SynthesizedReach) {
  gmi::SilentProgress quiet;
  gmi::BuildSettings bs;
  const auto model = gmi::build_model(gmi::test::reach9_family_samples(), bs, quiet);
  gmi::Synthesizer synth(model);
  const Eigen::VectorXd c = (model->lower() + model->upper()) / 2;
  const gmi::Motion m = synth.synthesize(c);
  ASSERT_GT(m.frames, 10);
  add_case(m, 0.01, "synth_reach");
}

TEST(GltfClients, ChainedWalk) {
  const gmi::Manifest loaded = gmi::test::bandai_walk_manifest(
      "gltf_walk", "walk5",
      {"dataset-2_walk_normal_001", "dataset-2_walk_normal_007",
       "dataset-2_walk-turn-left_normal_001", "dataset-2_walk-turn-right_normal_001",
       "dataset-2_walk-turn-right_normal_010"});
  gmi::SilentProgress quiet;
  const auto model = gmi::build_model(gmi::prepare_samples(loaded, quiet),
                                      gmi::BuildSettings::from(loaded), quiet);
  gmi::chain::Path path;
  path.kind = gmi::chain::Path::Kind::Displacements;
  path.rows = {{230, 0}, {220, 30}};
  const gmi::Motion m = gmi::chain::chain_walk(model, path).motion;
  ASSERT_GT(m.frames, 60);
  add_case(m, 0.01, "chain_walk");
}

// Files written by other tools (tests/data/gltf, with the scripts that made them): three.js' world
// positions of their bones equal gmi's reading of them; the skinned ones, written back by gmi with
// their character, keep their mesh, skin and material and move the same (validated, as every
// file gmi writes).
TEST(GltfClients, ThirdPartyFilesAndTheirCharacters) {
  const auto dir = gmi::test::scratch("gltf_clients");
  for (const auto& [name, skinned] : {std::pair{"blender_armature", 0}, std::pair{"blender_skinned", 1},
                                       std::pair{"three_skinned", 1}}) {
    const auto source = gmi::test::fixture(std::string("gltf/") + name + ".glb");
    const gmi::gltf::Clip clip = gmi::gltf::read(source);
    EXPECT_EQ(clip.character != nullptr, skinned == 1) << name;
    const auto expected = expected_positions(clip.motion, 1.0, name, clip.start_time);
    jobs().push_back({{"file", source.string()}, {"expected", expected.string()},
                      {"skinned", skinned}, {"validate", false}});
    gmi::gltf::WriteOptions wo;
    wo.character = clip.character;
    const auto out = dir / (std::string(name) + "_by_gmi.glb");
    gmi::gltf::save(clip.motion, out, wo);
    const gmi::gltf::FileInfo fi = gmi::gltf::info(out);
    EXPECT_EQ(fi.generator, "gmi");
    EXPECT_EQ(fi.animations.size(), 1u);
    EXPECT_EQ(fi.meshes, 1) << name << ": the character's mesh, or gmi's body without one";
    EXPECT_EQ(fi.materials, 1) << name;
    EXPECT_EQ(fi.skins, 1) << name;
    // gmi's keys start at 0: the same positions, without the source's start time.
    jobs().push_back({{"file", out.string()},
                      {"expected", expected_positions(clip.motion, 1.0, std::string(name) + "_by_gmi").string()},
                      {"skinned", 1}});
  }
}

// Runs after the tests above (GoogleTest keeps a file's order): the validator and three.js on
// every file they wrote.
TEST(GltfClients, ValidatorAndThreeJs) {
  ASSERT_EQ(cases().size(), 11u) << "the writing tests above must run first (no --gtest_filter)";
  const auto list = gmi::test::scratch("gltf_clients") / "jobs.json";
  std::ofstream(list) << jobs().dump();
  const NodeRun r = run_node("batch " + list.string());
  EXPECT_EQ(r.rc, 0) << r.out;
  std::size_t validated = 0, positioned = 0;
  std::size_t at = 0;
  while (at < r.out.size()) {
    const std::size_t nl = r.out.find('\n', at);
    const std::string line = r.out.substr(at, nl == std::string::npos ? std::string::npos : nl - at);
    at = nl == std::string::npos ? r.out.size() : nl + 1;
    const auto j = nlohmann::json::parse(line, nullptr, false);
    ASSERT_FALSE(j.is_discarded()) << line << "\n" << r.out;
    if (j.contains("errors")) {
      ++validated;
      EXPECT_EQ(j["errors"], 0) << line;
      EXPECT_EQ(j["warnings"], 0) << line;
    } else {
      ++positioned;
      EXPECT_LE(j["relative"].get<double>(), 1e-5) << line;
      EXPECT_GT(j["height"].get<double>(), 0.5) << line;  // metres: a body, not a point
      EXPECT_EQ(j["skinned_meshes"], j["skinned"]) << "three.js' skinned meshes: " << line;
      std::printf("%s: three.js max error %.3g m = %.3g of the height\n",
                  j["file"].get<std::string>().c_str(), j["max_error"].get<double>(),
                  j["relative"].get<double>());
    }
  }
  std::size_t to_validate = 0;
  for (const auto& job : jobs()) to_validate += job.value("validate", true) ? 1 : 0;
  EXPECT_EQ(validated, to_validate);
  EXPECT_EQ(positioned, jobs().size());
}

}  // namespace
