// The runtime alone (gmi::runtime: this binary links neither gmi::interp nor anything offline):
// the model that cli.runtime.build wrote, loaded and synthesized here, gives gmi synth's motion.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "gmi/core/io.hpp"
#include "gmi/runtime/model.hpp"
#include "gmi/runtime/synthesizer.hpp"
#include "gmi/motion/bvh_io.hpp"
#include "test_paths.hpp"

namespace {

const std::filesystem::path kRuntimeWork = GMI_RUNTIME_WORK;

TEST(RuntimeAlone, SynthesizesWhatGmiSynthWrites) {
  // cli.runtime.synth: gmi synth m.gmi --at 130,70 --start 50,-20 --heading 30 -o cli/s.bvh
  auto model = gmi::Model::load(kRuntimeWork / "m.gmi");
  ASSERT_EQ(model->dimension(), 2);
  EXPECT_EQ(model->axes()[0], "turn");
  gmi::Synthesizer synth(model);
  gmi::align::FloorPlacement start;
  start.floor = Eigen::Vector2d(50, -20);
  start.heading = 30 * std::numbers::pi / 180;
  const gmi::Motion motion = synth.synthesize(Eigen::Vector2d(130, 70), start);
  const auto out = gmi::test::scratch("runtime_alone") / "s.bvh";
  gmi::save_bvh(motion, out);
  EXPECT_EQ(gmi::read_file(out), gmi::read_file(kRuntimeWork / "cli" / "s.bvh"));
  // The file read back is the motion to the file's 6 significant digits; the body root starts at
  // (50, -20) on the floor (x, z: Y up).
  const gmi::Motion back = gmi::load_bvh(kRuntimeWork / "cli" / "s.bvh");
  ASSERT_EQ(back.frames, motion.frames);
  const int br = model->body_root();
  const Eigen::MatrixX3d p0 = gmi::joint_positions(back, 0);
  EXPECT_NEAR(p0(br, 0), 50, 1e-3);
  EXPECT_NEAR(p0(br, 2), -20, 1e-3);
  EXPECT_GT(synth.reliability(), 0.0);
  EXPECT_LT(synth.reliability(), 1.0);
}

}  // namespace
