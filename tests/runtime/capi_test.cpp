// The C ABI (include/gmi/gmi.h, libgmi.so) against the C++ runtime it wraps and against gmi synth:
// the same motion, rho and weights, its queries, its errors as codes and one-line messages.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "gmi/core/io.hpp"
#include "gmi/gmi.h"
#include "gmi/runtime/expected_error.hpp"
#include "gmi/runtime/model.hpp"
#include "gmi/runtime/synthesizer.hpp"
#include "gmi/motion/bvh_io.hpp"
#include "test_paths.hpp"

namespace {

const std::filesystem::path kCapiWork = GMI_RUNTIME_WORK;

struct CModel {
  gmi_model* m = nullptr;
  CModel() {
    const gmi_status s = gmi_model_load((kCapiWork / "m.gmi").c_str(), &m);
    EXPECT_EQ(s, GMI_OK) << gmi_last_error();
  }
  ~CModel() { gmi_model_free(m); }
};

struct CSynth {
  gmi_synth* s = nullptr;
  explicit CSynth(const gmi_model* m) { EXPECT_EQ(gmi_synth_create(m, &s), GMI_OK); }
  ~CSynth() { gmi_synth_free(s); }
};

struct CMotion {
  int frames = 0;
  unsigned flags = 0;
  std::vector<double> rotations, translations, positions;
};

CMotion c_synthesize(gmi_synth* s, const double* c, int joints) {
  CMotion out;
  EXPECT_EQ(gmi_synth_frame_count(s, c, &out.frames), GMI_OK) << gmi_last_error();
  const std::size_t poses = static_cast<std::size_t>(out.frames) * joints;
  out.rotations.assign(4 * poses, 0);
  out.translations.assign(3 * poses, 0);
  out.positions.assign(3 * poses, 0);
  int frames = -1;
  EXPECT_EQ(gmi_synthesize(s, c, out.frames, out.rotations.data(), out.translations.data(),
                           out.positions.data(), &frames, &out.flags),
            GMI_OK)
      << gmi_last_error();
  EXPECT_EQ(frames, out.frames);
  return out;
}

TEST(CApi, VersionAndModelQueries) {
  EXPECT_STREQ(gmi_version(), GMI_TEST_VERSION);
  CModel cm;
  ASSERT_NE(cm.m, nullptr);
  auto model = gmi::Model::load(kCapiWork / "m.gmi");
  EXPECT_STREQ(gmi_model_name(cm.m), "reach");
  ASSERT_EQ(gmi_model_dimension(cm.m), 2);
  EXPECT_STREQ(gmi_model_axis_name(cm.m, 0), "turn");
  EXPECT_STREQ(gmi_model_axis_name(cm.m, 1), "height");
  EXPECT_EQ(gmi_model_axis_unit(cm.m, 0), model->units()[0]);
  double lo[2], hi[2];
  ASSERT_EQ(gmi_model_bounds(cm.m, lo, hi), GMI_OK);
  for (int d = 0; d < 2; ++d) {
    EXPECT_EQ(lo[d], model->lower()[d]);
    EXPECT_EQ(hi[d], model->upper()[d]);
    EXPECT_LT(lo[d], hi[d]);
  }
  ASSERT_EQ(gmi_model_samples(cm.m), 8);
  double c[2];
  ASSERT_EQ(gmi_model_sample_control(cm.m, 3, c), GMI_OK);
  EXPECT_EQ(c[0], model->controls()(3, 0));
  EXPECT_EQ(gmi_model_sample_name(cm.m, 3), model->sample_names()[3]);
  EXPECT_DOUBLE_EQ(gmi_model_frame_rate(cm.m), 30.0);
  EXPECT_EQ(gmi_model_aligned_frames(cm.m), model->frames());
  EXPECT_EQ(gmi_model_up_axis(cm.m), 'y');
  EXPECT_EQ(gmi_model_body_root(cm.m), model->body_root());
  const gmi::Skeleton& sk = *model->skeleton();
  ASSERT_EQ(gmi_model_joints(cm.m), sk.size());
  for (int j = 0; j < sk.size(); ++j) {
    EXPECT_EQ(gmi_model_joint_name(cm.m, j), sk.joint(j).name);
    EXPECT_EQ(gmi_model_joint_parent(cm.m, j), sk.parent(j));
    double o[3];
    ASSERT_EQ(gmi_model_joint_offset(cm.m, j, o), GMI_OK);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(o[k], sk.joint(j).offset[k]);
  }
  EXPECT_EQ(gmi_model_joint_parent(cm.m, 0), -1);
  // Out of range: NULL / -1 and a message naming the index and the range.
  EXPECT_EQ(gmi_model_joint_name(cm.m, sk.size()), nullptr);
  EXPECT_EQ(std::string(gmi_last_error()),
            "gmi_model_joint_name: joint " + std::to_string(sk.size()) + " is outside 0.." +
                std::to_string(sk.size() - 1));
  EXPECT_EQ(gmi_model_axis_name(cm.m, -1), nullptr);
  EXPECT_EQ(gmi_model_joint_parent(nullptr, 0), -1);
  EXPECT_STREQ(gmi_last_error(), "gmi_model_joint_parent: model is NULL");
}

// The C ABI's motion is the C++ Synthesizer's, number for number (rotations, translations), its
// positions the forward kinematics of that motion, its rho and weights the Synthesizer's.
TEST(CApi, MotionIsTheSynthesizers) {
  CModel cm;
  CSynth cs(cm.m);
  ASSERT_EQ(gmi_synth_set_start(cs.s, 50, -20, 30), GMI_OK);
  const double c[2] = {130, 70};
  const int J = gmi_model_joints(cm.m);
  const CMotion cmo = c_synthesize(cs.s, c, J);

  auto model = gmi::Model::load(kCapiWork / "m.gmi");
  gmi::Synthesizer synth(model);
  gmi::align::FloorPlacement start;
  start.floor = Eigen::Vector2d(50, -20);
  start.heading = 30 * std::numbers::pi / 180;
  const gmi::Motion motion = synth.synthesize(Eigen::Vector2d(130, 70), start);
  ASSERT_EQ(cmo.frames, motion.frames);
  EXPECT_EQ(cmo.flags, 0u);
  const Eigen::MatrixXd p = gmi::joint_positions(motion);
  double worst = 0;
  for (int f = 0; f < motion.frames; ++f)
    for (int j = 0; j < J; ++j) {
      const std::size_t i = static_cast<std::size_t>(f) * J + j;
      const gmi::Quat& q = motion.rotation(f, j);
      ASSERT_EQ(cmo.rotations[4 * i + 0], q.x());
      ASSERT_EQ(cmo.rotations[4 * i + 1], q.y());
      ASSERT_EQ(cmo.rotations[4 * i + 2], q.z());
      ASSERT_EQ(cmo.rotations[4 * i + 3], q.w());
      for (int k = 0; k < 3; ++k) {
        ASSERT_EQ(cmo.translations[3 * i + k], motion.translation(f, j)[k]);
        worst = std::max(worst, std::abs(cmo.positions[3 * i + k] - p(f, 3 * j + k)));
      }
    }
  EXPECT_LT(worst, 1e-9);
  // The body root starts where it was placed (x, z on the floor of a Y-up skeleton).
  const int br = gmi_model_body_root(cm.m);
  EXPECT_NEAR(cmo.positions[3 * br + 0], 50, 1e-9);
  EXPECT_NEAR(cmo.positions[3 * br + 2], -20, 1e-9);

  double rho = -1;
  std::vector<double> per_frame(static_cast<std::size_t>(model->frames()));
  ASSERT_EQ(gmi_synth_rho(cs.s, c, &rho, per_frame.data()), GMI_OK);
  EXPECT_EQ(rho, synth.reliability());
  EXPECT_GT(rho, 0.0);
  EXPECT_LT(rho, 1.0);
  Eigen::VectorXd rho_t(model->frames());
  synth.reliability_per_frame(rho_t);
  for (int t = 0; t < model->frames(); ++t) EXPECT_EQ(per_frame[t], rho_t[t]);

  std::vector<double> w(8);
  ASSERT_EQ(gmi_synth_weights(cs.s, c, 10, w.data()), GMI_OK);
  Eigen::VectorXd b(8);
  synth.weights(10, b);
  double sum = 0;
  for (int i = 0; i < 8; ++i) {
    EXPECT_EQ(w[i], b[i]);
    sum += w[i];
  }
  EXPECT_NEAR(sum, 1.0, 1e-12);

  // The expected error: ErrorModel's (the C++ API) at the same control, the control's seen part
  // measured on the motion there; 0 at a sample.
  double pose[3], ctrl[3];
  ASSERT_EQ(gmi_synth_expected_error(cs.s, c, pose, ctrl), GMI_OK);
  const gmi::ErrorModel em(model);
  const gmi::ExpectedError e = em.measured_at(synth, Eigen::Map<const Eigen::VectorXd>(c, 2));
  ASSERT_TRUE(std::isfinite(e.control_measured));
  EXPECT_GT(e.control_measured, 0.0);
  EXPECT_GE(ctrl[0], e.control_measured);  // the unseen part only adds to it
  EXPECT_EQ(ctrl[1], e.control.lower);
  EXPECT_EQ(pose[0], e.pose.expected);
  EXPECT_EQ(pose[1], e.pose.lower);
  EXPECT_EQ(pose[2], e.pose.upper);
  EXPECT_EQ(ctrl[0], e.control.expected);
  EXPECT_EQ(ctrl[2], e.control.upper);
  EXPECT_GT(pose[0], 0.0);
  EXPECT_LE(pose[1], pose[0]);
  EXPECT_GE(pose[2], pose[0]);
  EXPECT_EQ(gmi_synth_expected_error(cs.s, c, nullptr, ctrl), GMI_ERROR_ARGUMENT);
  // One computation: a synthesis job asked for the expected error gives the same numbers, from
  // the model's one ErrorModel (Model::error_model); not asked, NaN.
  {
    gmi::SynthesisWorkspace ws(*model);
    gmi::SynthesisSettings job;
    job.expected_error = true;
    gmi::SynthesisResult r;
    gmi::synthesize(*model, Eigen::Map<const Eigen::VectorXd>(c, 2), job, ws, r);
    EXPECT_EQ(r.expected_error.pose.expected, pose[0]);
    EXPECT_EQ(r.expected_error.pose.lower, pose[1]);
    EXPECT_EQ(r.expected_error.pose.upper, pose[2]);
    EXPECT_EQ(r.expected_error.control.expected, ctrl[0]);
    EXPECT_EQ(r.expected_error.control.lower, ctrl[1]);
    EXPECT_EQ(r.expected_error.control.upper, ctrl[2]);
    job.expected_error = false;
    gmi::synthesize(*model, Eigen::Map<const Eigen::VectorXd>(c, 2), job, ws, r);
    EXPECT_TRUE(std::isnan(r.expected_error.pose.expected));
    EXPECT_TRUE(std::isnan(r.expected_error.control.upper));
    // A synthesizer of another model is refused, not read.
    auto other = gmi::Model::load(kCapiWork / "m.gmi");
    gmi::Synthesizer theirs(other);
    EXPECT_THROW(model->error_model().estimate(theirs), gmi::Error);
  }

  // At a sample: rho 1 and the sample's weight 1.
  double at[2];
  ASSERT_EQ(gmi_model_sample_control(cm.m, 5, at), GMI_OK);
  ASSERT_EQ(gmi_synth_rho(cs.s, at, &rho, nullptr), GMI_OK);
  EXPECT_NEAR(rho, 1.0, 1e-9);
  ASSERT_EQ(gmi_synth_weights(cs.s, at, 0, w.data()), GMI_OK);
  EXPECT_NEAR(w[5], 1.0, 1e-9);
  // Its expected pose error is the model's measured reproduction error of that sample, the
  // interval too (the kriging variance is 0 there).
  ASSERT_EQ(gmi_synth_expected_error(cs.s, at, pose, nullptr), GMI_OK);
  ASSERT_EQ(model->reproduction_errors().size(), model->samples());
  EXPECT_NEAR(pose[0], model->reproduction_errors()[5], 1e-12);
  EXPECT_NEAR(pose[2], model->reproduction_errors()[5], 1e-12);
  EXPECT_GT(pose[0], 0.0);
}

// The motion through the C ABI, written with gmi_write_bvh, is the file gmi synth wrote (the
// same control and placement: cli.runtime.synth), byte for byte; its positions are that file's
// forward kinematics to the file's 6 significant digits.
// Model::error_model is made once per model, whichever thread asks first: every thread gets the
// same object, calibrated as a fresh ErrorModel is.
TEST(CApi, ErrorModelIsMadeOncePerModel) {
  auto model = gmi::Model::load(kCapiWork / "m.gmi");
  std::vector<const gmi::ErrorModel*> seen(4, nullptr);
  std::vector<std::thread> threads;
  for (std::size_t k = 0; k < seen.size(); ++k)
    threads.emplace_back([&, k] { seen[k] = &model->error_model(); });
  for (auto& t : threads) t.join();
  for (const auto* p : seen) EXPECT_EQ(p, seen[0]);
  const gmi::ErrorModel fresh(model);
  ASSERT_TRUE(seen[0]->available());
  EXPECT_EQ(seen[0]->pose_samples().error, fresh.pose_samples().error);
  EXPECT_EQ(seen[0]->control_samples().sd, fresh.control_samples().sd);
}

TEST(CApi, MotionIsGmiSynths) {
  CModel cm;
  CSynth cs(cm.m);
  ASSERT_EQ(gmi_synth_set_start(cs.s, 50, -20, 30), GMI_OK);
  const double c[2] = {130, 70};
  const int J = gmi_model_joints(cm.m);
  const CMotion cmo = c_synthesize(cs.s, c, J);
  const auto out = gmi::test::scratch("capi_bvh") / "c.bvh";
  ASSERT_EQ(gmi_write_bvh(cm.m, out.c_str(), cmo.frames, cmo.rotations.data(),
                          cmo.translations.data()),
            GMI_OK)
      << gmi_last_error();
  EXPECT_EQ(gmi::read_file(out), gmi::read_file(kCapiWork / "cli" / "s.bvh"));
  const gmi::Motion cli = gmi::load_bvh(kCapiWork / "cli" / "s.bvh");
  ASSERT_EQ(cli.frames, cmo.frames);
  const Eigen::MatrixXd p = gmi::joint_positions(cli);
  double worst = 0, largest = 0;
  for (int f = 0; f < cli.frames; ++f)
    for (int j = 0; j < J; ++j)
      for (int k = 0; k < 3; ++k) {
        const double v = cmo.positions[3 * (static_cast<std::size_t>(f) * J + j) + k];
        worst = std::max(worst, std::abs(v - p(f, 3 * j + k)));
        largest = std::max(largest, std::abs(v));
      }
  // 6 significant digits of angles and of the root's translation: about 1e-5 of the figure's
  // size per joint of the chain.
  EXPECT_LT(worst, 1e-4 * largest) << "largest coordinate " << largest;
  EXPECT_GT(largest, 10.0);
}

// The example built against the installed tree (runtime.install; its BVH and rho were checked
// against the installed gmi synth there) wrote the C ABI's positions: the same numbers here, to
// the 17 digits it printed.
TEST(CApi, InstalledExampleWroteTheMotion) {
  const auto dir = kCapiWork / "installed" / "pkgconfig" / "example";
  ASSERT_TRUE(std::filesystem::exists(dir / "positions.csv"))
      << dir << ": runtime.install did not run (ctest -R runtime runs it first)";
  CModel cm;
  CSynth cs(cm.m);
  const double c[2] = {130, 70};
  const int J = gmi_model_joints(cm.m);
  const CMotion cmo = c_synthesize(cs.s, c, J);
  std::ifstream in(dir / "positions.csv");
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "frame,joint,x,y,z");
  std::size_t rows = 0;
  double worst = 0;
  while (std::getline(in, line)) {
    std::istringstream row(line);
    std::string f, j, x, y, z;
    std::getline(row, f, ',');
    std::getline(row, j, ',');
    std::getline(row, x, ',');
    std::getline(row, y, ',');
    std::getline(row, z, ',');
    const std::size_t i = rows++;
    ASSERT_LT(i, static_cast<std::size_t>(cmo.frames) * J);
    EXPECT_EQ(std::stoi(f), static_cast<int>(i / J));
    EXPECT_EQ(j, gmi_model_joint_name(cm.m, static_cast<int>(i % J)));
    const double v[3] = {std::stod(x), std::stod(y), std::stod(z)};
    for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs(v[k] - cmo.positions[3 * i + k]));
  }
  EXPECT_EQ(rows, static_cast<std::size_t>(cmo.frames) * J);
  EXPECT_LT(worst, 1e-9);
}

TEST(CApi, LoadsFromMemoryAsFromTheFile) {
  const std::string bytes = gmi::read_file(kCapiWork / "m.gmi");
  gmi_model* m = nullptr;
  ASSERT_EQ(gmi_model_load_memory(bytes.data(), bytes.size(), &m), GMI_OK) << gmi_last_error();
  CModel cm;
  CSynth a(m), b(cm.m);
  gmi_model_free(m);  // the synthesizer keeps the model alive
  const double c[2] = {40, 150};
  const int J = gmi_model_joints(cm.m);
  const CMotion ma = c_synthesize(a.s, c, J), mb = c_synthesize(b.s, c, J);
  EXPECT_EQ(ma.rotations, mb.rotations);
  EXPECT_EQ(ma.positions, mb.positions);
}

TEST(CApi, ErrorsAreCodesAndOneLineMessages) {
  gmi_model* m = nullptr;
  const auto missing = gmi::test::scratch("capi_err") / "missing.gmi";
  EXPECT_EQ(gmi_model_load(missing.c_str(), &m), GMI_ERROR_IO);
  EXPECT_EQ(m, nullptr);
  EXPECT_NE(std::string(gmi_last_error()).find("missing.gmi"), std::string::npos)
      << gmi_last_error();
  const std::string junk = "GMIMODEX and more bytes";
  EXPECT_EQ(gmi_model_load_memory(junk.data(), junk.size(), &m), GMI_ERROR_MODEL);
  EXPECT_NE(std::string(gmi_last_error()).find("not a gmi model file"), std::string::npos);
  std::string truncated = gmi::read_file(kCapiWork / "m.gmi");
  truncated.resize(truncated.size() / 2);
  EXPECT_EQ(gmi_model_load_memory(truncated.data(), truncated.size(), &m), GMI_ERROR_MODEL);
  EXPECT_EQ(m, nullptr);
  EXPECT_EQ(gmi_model_load(nullptr, &m), GMI_ERROR_ARGUMENT);
  EXPECT_STREQ(gmi_last_error(), "gmi_model_load: path is NULL");
  EXPECT_STREQ(gmi_status_name(GMI_ERROR_BUFFER), "GMI_ERROR_BUFFER");

  CModel cm;
  CSynth cs(cm.m);
  int frames = -1;
  const double far[2] = {400, 80};
  EXPECT_EQ(gmi_synth_frame_count(cs.s, far, &frames), GMI_ERROR_OUT_OF_BOUNDS);
  EXPECT_EQ(frames, -1);
  const std::string msg = gmi_last_error();
  EXPECT_NE(msg.find("outside the samples' bounds"), std::string::npos) << msg;
  EXPECT_EQ(msg.find('\n'), std::string::npos);
  // Allowed with a wider margin, and flagged.
  ASSERT_EQ(gmi_synth_set_margin(cs.s, 10), GMI_OK);
  const CMotion mo = c_synthesize(cs.s, far, gmi_model_joints(cm.m));
  EXPECT_TRUE(mo.flags & GMI_FLAG_EXTRAPOLATED);
  EXPECT_EQ(gmi_synth_set_margin(cs.s, -1), GMI_ERROR_ARGUMENT);
  const double nan[2] = {std::nan(""), 80};
  EXPECT_EQ(gmi_synth_frame_count(cs.s, nan, &frames), GMI_ERROR_ARGUMENT);
  EXPECT_STREQ(gmi_last_error(), "control vector: axis 'turn' is not finite");
  EXPECT_EQ(gmi_synth_set_start(cs.s, 0, INFINITY, 0), GMI_ERROR_ARGUMENT);

  // A buffer one frame short: GMI_ERROR_BUFFER, nothing written.
  const double c[2] = {130, 70};
  ASSERT_EQ(gmi_synth_frame_count(cs.s, c, &frames), GMI_OK);
  std::vector<double> rot(4 * static_cast<std::size_t>(frames) * gmi_model_joints(cm.m), 7.0);
  int got = -1;
  EXPECT_EQ(gmi_synthesize(cs.s, c, frames - 1, rot.data(), nullptr, nullptr, &got, nullptr),
            GMI_ERROR_BUFFER);
  EXPECT_EQ(got, -1);
  EXPECT_EQ(rot[0], 7.0);
  EXPECT_NE(std::string(gmi_last_error()).find("the buffers hold " + std::to_string(frames - 1)),
            std::string::npos);
  std::vector<double> w(8);
  EXPECT_EQ(gmi_synth_weights(cs.s, c, gmi_model_aligned_frames(cm.m), w.data()),
            GMI_ERROR_ARGUMENT);
  EXPECT_EQ(gmi_write_bvh(cm.m, "x.bvh", 0, rot.data(), nullptr), GMI_ERROR_ARGUMENT);
  rot.assign(rot.size(), 0.0);  // zero quaternions
  EXPECT_EQ(gmi_write_bvh(cm.m, "x.bvh", 1, rot.data(), nullptr), GMI_ERROR_ARGUMENT);
  EXPECT_NE(std::string(gmi_last_error()).find("not a unit quaternion"), std::string::npos);
  for (std::size_t i = 3; i < rot.size(); i += 4) rot[i] = 1;
  // A folder that cannot be made: under a regular file.
  const auto blocker = gmi::test::scratch("capi_err") / "a_file";
  std::ofstream(blocker) << "x";
  const auto unwritable = blocker / "x.bvh";
  EXPECT_EQ(gmi_write_bvh(cm.m, unwritable.c_str(), 1, rot.data(), nullptr), GMI_ERROR_IO);
  EXPECT_NE(std::string(gmi_last_error()).find("a_file/x.bvh"), std::string::npos)
      << gmi_last_error();
  EXPECT_FALSE(std::filesystem::exists(unwritable));
}

// The message is per thread: a failure on one thread leaves another's message as it was.
TEST(CApi, LastErrorIsPerThread) {
  gmi_model* m = nullptr;
  EXPECT_EQ(gmi_model_load(nullptr, &m), GMI_ERROR_ARGUMENT);
  std::string other;
  std::thread t([&] {
    other = gmi_last_error();
    gmi_model_load_memory(nullptr, 0, nullptr);
  });
  t.join();
  EXPECT_EQ(other, "");
  EXPECT_STREQ(gmi_last_error(), "gmi_model_load: path is NULL");
}

}  // namespace
