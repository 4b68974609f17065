// A model built from glTF clips is the model of the same clips as BVH: the Bandai walks written
// as .glb (metres) and listed with length_unit = "cm" give the same controls and, synthesized at
// the same control, the same motion to 1e-5 of the body height.

#include <gtest/gtest.h>

#include "gltf_helpers.hpp"
#include "gmi/core/io.hpp"
#include "gmi/core/progress.hpp"
#include "gmi/gltf/gltf.hpp"
#include "gmi/interp/builder.hpp"
#include "gmi/interp/manifest.hpp"
#include "gmi/interp/manifest_writer.hpp"
#include "gmi/interp/sample_set.hpp"
#include "gmi/runtime/synthesizer.hpp"
#include "walk_family.hpp"

namespace {

TEST(GltfModel, GltfClipsBuildTheModelOfTheirBvh) {
  const std::vector<std::string> names = {
      "dataset-2_walk_normal_001", "dataset-2_walk_normal_007",
      "dataset-2_walk-turn-left_normal_001", "dataset-2_walk-turn-right_normal_001",
      "dataset-2_walk-turn-right_normal_010"};
  const gmi::Manifest bvh = gmi::test::bandai_walk_manifest("gltf_model_bvh", "walk5", names);
  gmi::Manifest g = bvh;
  const auto dir = gmi::test::scratch("gltf_model_glb");
  gmi::gltf::WriteOptions wo;
  wo.scale = 0.01;  // centimetres -> metres
  for (auto& c : g.clips) {
    const auto glb = dir / (c.name + ".glb");
    gmi::gltf::save(gmi::load_bvh(c.file), glb, wo);
    c.file = glb;
  }
  g.length_unit = "cm";
  const auto path = dir / "walk5.toml";
  gmi::write_file_atomic(path, gmi::manifest_text(g, "5 walks as glTF"));
  const gmi::Manifest loaded = gmi::load_manifest(path);
  EXPECT_EQ(loaded.length_unit, "cm");

  gmi::SilentProgress quiet;
  const gmi::SampleSet sb = gmi::prepare_samples(bvh, quiet);
  const gmi::SampleSet sg = gmi::prepare_samples(loaded, quiet);
  ASSERT_EQ(sb.controls.rows(), sg.controls.rows());
  // The same controls in the same units (cm): the glTF clips were read back in centimetres.
  EXPECT_LT((sb.controls - sg.controls).cwiseAbs().maxCoeff(), 1e-3);
  const auto mb = gmi::build_model(sb, gmi::BuildSettings::from(bvh), quiet);
  const auto mg = gmi::build_model(sg, gmi::BuildSettings::from(loaded), quiet);
  gmi::Synthesizer yb(mb), yg(mg);
  for (const Eigen::Vector2d& c : {Eigen::Vector2d(225, 0), Eigen::Vector2d(220, 35)}) {
    const gmi::Motion a = yb.synthesize(c), b = yg.synthesize(c);
    ASSERT_EQ(a.frames, b.frames);
    const Eigen::MatrixXd pa = gmi::joint_positions(a);
    const double rel = gmi::test::max_joint_distance(pa, gmi::joint_positions(b)) /
                       gmi::test::body_height(pa);
    EXPECT_LE(rel, 1e-5) << c.transpose();
    std::printf("at (%g, %g): %d frames, the glTF-built model's motion within %.3g of the height\n",
                c.x(), c.y(), a.frames, rel);
  }
  // Its glTF outputs carry the samples' character (here the body gmi wrote into them: 1 mesh,
  // 1 skin, 1 material, on the samples' joint nodes) and move as the motion does.
  const auto character = gmi::samples_character(loaded);
  ASSERT_NE(character, nullptr);
  EXPECT_EQ(gmi::samples_character(bvh), nullptr);
  const gmi::Motion a = yg.synthesize(Eigen::Vector2d(225, 0));
  wo.character = character;
  const std::string out = gmi::gltf::write(a, true, wo);
  gmi::gltf::ReadOptions ro;
  ro.scale = 100;
  const gmi::gltf::Clip back = gmi::gltf::parse(out, "synth.glb", {}, ro);
  EXPECT_NE(back.character, nullptr);
  const Eigen::MatrixXd pa = gmi::joint_positions(a);
  EXPECT_LE(gmi::test::max_joint_distance(pa, gmi::joint_positions(back.motion)) /
                gmi::test::body_height(pa), 1e-5);
}

}  // namespace
