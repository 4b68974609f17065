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
#include "gmi/interp/synthesizer.hpp"
#include "gmi/motion/bvh_io.hpp"
#include "reach_family.hpp"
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

// Writes `m` as FILE.glb and FILE.gltf, runs the validator and the three.js position check on
// both, and returns three.js' largest error relative to the body height.
void check_with_clients(const gmi::Motion& m, double scale, const std::string& name,
                        const gmi::gltf::WriteOptions* custom = nullptr) {
  const auto dir = gmi::test::scratch("gltf_clients");
  gmi::gltf::WriteOptions wo;
  if (custom) wo = *custom;
  wo.scale = scale;
  const Eigen::MatrixXd p = gmi::test::gltf_space_positions(m, scale);
  nlohmann::json e;
  e["frame_time"] = m.frame_time;
  e["frames"] = m.frames;
  e["height"] = gmi::test::body_height(p);
  e["joints"] = nlohmann::json::array();
  for (const auto& j : m.skeleton->joints()) e["joints"].push_back(j.name);
  e["positions"] = nlohmann::json::array();
  for (int f = 0; f < m.frames; ++f) {
    std::vector<double> row(p.row(f).data(), p.row(f).data() + 0);
    row.assign(static_cast<std::size_t>(p.cols()), 0);
    for (int c = 0; c < p.cols(); ++c) row[static_cast<std::size_t>(c)] = p(f, c);
    e["positions"].push_back(row);
  }
  const auto expected = dir / (name + ".json");
  std::ofstream(expected) << e.dump();
  for (const char* ext : {".glb", ".gltf"}) {
    const auto file = dir / (name + ext);
    gmi::gltf::save(m, file, wo);
    const NodeRun v = run_node("validate " + file.string());
    EXPECT_EQ(v.rc, 0) << v.out;
    const auto report = nlohmann::json::parse(v.out.substr(0, v.out.find('\n')), nullptr, false);
    ASSERT_FALSE(report.is_discarded()) << v.out;
    EXPECT_EQ(report["errors"], 0) << v.out;
    EXPECT_EQ(report["warnings"], 0) << v.out;
    const NodeRun t = run_node("positions " + file.string() + " " + expected.string());
    EXPECT_EQ(t.rc, 0) << t.out;
    const auto r = nlohmann::json::parse(t.out.substr(0, t.out.find('\n')), nullptr, false);
    ASSERT_FALSE(r.is_discarded()) << t.out;
    EXPECT_LE(r["relative"].get<double>(), 1e-5) << t.out;
    EXPECT_GT(r["height"].get<double>(), 0) << t.out;
    EXPECT_EQ(r["skinned_meshes"], 1) << "three.js should find the body mesh: " << t.out;
    std::printf("%s%s: validator %d errors %d warnings; three.js max error %.3g m = %.3g of the height\n",
                name.c_str(), ext, report["errors"].get<int>(), report["warnings"].get<int>(),
                r["max_error"].get<double>(), r["relative"].get<double>());
  }
}

TEST(GltfClients, BandaiWalkInCentimetres) {
  const gmi::Motion m = gmi::load_bvh(
      gmi::test::mocap("bandai-namco-research-motiondataset/dataset-1_walk_normal_001.bvh"));
  check_with_clients(m, 0.01, "bandai_walk");
}

TEST(GltfClients, CmuClip) {
  const gmi::Motion m = gmi::load_bvh(gmi::test::mocap("cmu-via-bvh11/131_01.bvh"));
  check_with_clients(gmi::slice(m, 0, std::min(m.frames, 240)), 0.056444, "cmu_131_01");
}

TEST(GltfClients, ZUpMotionIsTurnedYUp) {
  const gmi::Motion y = gmi::load_bvh(
      gmi::test::mocap("bandai-namco-research-motiondataset/dataset-1_walk_normal_001.bvh"));
  // The same clip read as Z up: its joints' positions keep their numbers, the writer turns them.
  const gmi::Motion z = gmi::load_bvh(
      gmi::test::mocap("bandai-namco-research-motiondataset/dataset-1_walk_normal_001.bvh"),
      gmi::UpAxis::Z);
  ASSERT_EQ(z.skeleton->up(), gmi::UpAxis::Z);
  check_with_clients(gmi::slice(z, 0, 60), 0.01, "zup_walk");
  (void)y;
}

TEST(GltfClients, SynthesizedReach) {
  gmi::SilentProgress quiet;
  gmi::BuildSettings bs;
  const auto model = gmi::build_model(gmi::test::reach9_family_samples(), bs, quiet);
  gmi::Synthesizer synth(model);
  const Eigen::VectorXd c = (model->lower() + model->upper()) / 2;
  const gmi::Motion m = synth.synthesize(c);
  ASSERT_GT(m.frames, 10);
  check_with_clients(m, 0.01, "synth_reach");
}

}  // namespace
