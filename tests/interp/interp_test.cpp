// The interpolator on a small generated reaching family: exactness at the samples in every mode,
// weights, reliability, the model file, synthesized BVHs, and bad inputs with their messages.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>

#include "error_of.hpp"
#include "gmi/bvh/document.hpp"
#include "gmi/core/error.hpp"
#include "gmi/core/io.hpp"
#include "gmi/gen/family.hpp"
#include "gmi/interp/builder.hpp"
#include "gmi/runtime/extract.hpp"
#include "gmi/runtime/synthesizer.hpp"
#include "gmi/motion/bvh_io.hpp"
#include "test_paths.hpp"

namespace fs = std::filesystem;
using gmi::test::error_of;
using ::testing::HasSubstr;

namespace {

// The generated families of this file's tests, each generated and aligned once per test process.
struct Family {
  fs::path dir;
  gmi::Manifest manifest;
  gmi::SampleSet samples;
};

Family make_family(const std::string& name, const gmi::gen::ReachSettings& rs) {
  Family f;
  f.dir = gmi::test::scratch(name);
  fs::remove_all(f.dir);
  auto fam = gmi::gen::write_reach_family(f.dir, rs);
  f.manifest = gmi::load_manifest(fam.manifest);
  gmi::SilentProgress quiet;
  f.samples = gmi::prepare_samples(f.manifest, quiet);
  return f;
}

// The family of every test: 8 scattered reaching clips (about 100 frames each).
const Family& family() {
  static const Family f = [] {
    gmi::gen::ReachSettings rs;
    rs.samples = 8;
    rs.seed = 3;
    return make_family("interp_family", rs);
  }();
  return f;
}

// A short family for per-element mode, whose build fits a variogram and a kriging system per
// channel and frame (about 30 times the per-pose build): 6 scattered clips, seed 3, of about 30
// frames (fast reaches, a short hold).
const Family& short_family() {
  static const Family f = [] {
    gmi::gen::ReachSettings rs;
    rs.samples = 6;
    rs.seed = 3;
    rs.base_frames = 12;
    rs.frames_per_cm = 0.08;
    rs.hold_frames = 3;
    return make_family("interp_short_family", rs);
  }();
  return f;
}

// The family the EveryMode tests of `mode` use.
const Family& family_of(gmi::Mode mode) {
  return mode == gmi::Mode::PerElement ? short_family() : family();
}

// The model of family_of(mode) in `mode`, built once per test process and shared by the tests
// (they only read it).
std::shared_ptr<const gmi::Model> build(gmi::Mode mode) {
  static std::map<gmi::Mode, std::shared_ptr<const gmi::Model>> built;
  std::shared_ptr<const gmi::Model>& model = built[mode];
  if (!model) {
    gmi::SilentProgress quiet;
    const Family& f = family_of(mode);
    gmi::BuildSettings bs = gmi::BuildSettings::from(f.manifest);
    bs.mode = mode;
    // p fixed (the demo family's leave-one-out choice): choosing it rebuilds the model 5 N
    // times, which ChoosingP below tests once on the short family.
    bs.variogram.p.fixed = gmi::geostat::VariogramShape::stable(1.5);
    model = gmi::build_model(f.samples, bs, quiet);
  }
  return model;
}

fs::path write_manifest(const std::string& name, const std::string& text) {
  fs::path p = gmi::test::scratch("interp_manifests") / name;
  gmi::write_file_atomic(p, text);
  return p;
}

}  // namespace

class EveryMode : public ::testing::TestWithParam<gmi::Mode> {};

TEST_P(EveryMode, ReproducesEverySampleAtItsControlVector) {
  auto model = build(GetParam());
  const auto& s = family_of(GetParam()).samples;
  gmi::Synthesizer syn(model);
  Eigen::VectorXd q(model->channels());
  for (int i = 0; i < s.size(); ++i) {
    syn.set_control(s.controls.row(i).transpose());
    double worst = 0;
    for (int t = 0; t < model->frames(); ++t) {
      syn.pose_vector(t, q);
      worst = std::max(worst, (q - s.values[t].row(i).transpose()).cwiseAbs().maxCoeff());
    }
    EXPECT_LT(worst, 1e-6) << "sample " << s.names[i];
    EXPECT_NEAR(syn.reliability(), 1.0, 1e-9) << "sample " << s.names[i];
    // The time warp is the sample's own: the output has the sample's window length.
    EXPECT_EQ(syn.output_frames(), s.clips[i].frames) << "sample " << s.names[i];
  }
}

TEST_P(EveryMode, SynthesizedMotionAtASampleMatchesItsJointPositions) {
  auto model = build(GetParam());
  const auto& s = family_of(GetParam()).samples;
  gmi::Synthesizer syn(model);
  const int i = (model->reference() + 1) % s.size();
  // The raw blend: foot locking (on by default) would replace the sample's own foot roll during
  // its contacts by a planted foot (align/foot_lock.hpp, tested there).
  syn.set_foot_lock(false);
  gmi::Motion m = syn.synthesize(s.controls.row(i).transpose());
  ASSERT_EQ(m.frames, s.clips[i].frames);
  Eigen::MatrixXd a = gmi::joint_positions(m), b = gmi::joint_positions(s.clips[i]);
  // Exact at the sample up to resampling twice between integer frames (along the DTW warp onto
  // the reference timeline, and back through the inverse warp): measured 1.28 cm at worst, on the
  // fast-moving hand; 0.05 cm on average.
  EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 2.0) << "cm";
  EXPECT_LT((a - b).cwiseAbs().mean(), 0.05) << "cm";
}

INSTANTIATE_TEST_SUITE_P(Modes, EveryMode,
                         ::testing::Values(gmi::Mode::PerPose, gmi::Mode::PerElement,
                                           gmi::Mode::Rbf),
                         [](const auto& info) {
                           std::string n(gmi::to_string(info.param));
                           n.erase(std::remove(n.begin(), n.end(), '-'), n.end());
                           return n;
                         });

TEST(Synthesizer, WeightsSumToOneAndAreUnitAtSamples) {
  auto model = build(gmi::Mode::PerPose);
  gmi::Synthesizer syn(model);
  Eigen::VectorXd b(model->samples());
  syn.set_control(Eigen::Vector2d(100, 100));
  for (int t = 0; t < model->frames(); t += 7) {
    syn.weights(t, b);
    EXPECT_NEAR(b.sum(), 1.0, 1e-9);
  }
  const int i = 2;
  syn.set_control(model->controls().row(i).transpose());
  syn.weights(model->frames() / 2, b);
  for (int k = 0; k < model->samples(); ++k) EXPECT_NEAR(b[k], k == i ? 1.0 : 0.0, 1e-8);
}

TEST(Synthesizer, ReliabilityFallsAwayFromSamples) {
  auto model = build(gmi::Mode::PerPose);
  gmi::Synthesizer syn(model);
  Eigen::VectorXd c0 = model->controls().row(0).transpose();
  syn.set_control(c0);
  const double at = syn.reliability();
  syn.set_control(c0 + Eigen::Vector2d(15, 15));
  const double near = syn.reliability();
  syn.set_control(Eigen::Vector2d(500, -300));
  const double far = syn.reliability();
  EXPECT_NEAR(at, 1.0, 1e-9);
  EXPECT_LT(near, at);
  EXPECT_LT(far, near);
  EXPECT_GE(far, 0.0);
}

TEST(Synthesizer, WrongControlSizeIsAnError) {
  auto model = build(gmi::Mode::PerPose);
  gmi::Synthesizer syn(model);
  EXPECT_THAT(error_of([&] { syn.set_control(Eigen::Vector3d(1, 2, 3)); }),
              HasSubstr("has 3 value(s), the model has 2 axes"));
  EXPECT_THAT(error_of([&] { model->check_control(Eigen::VectorXd::Constant(1, 4)); }),
              HasSubstr("the model has 2 axes (turn,height)"));
}

TEST(Synthesizer, PoseAtEqualsSynthesizeFrameByFrame) {
  auto model = build(gmi::Mode::PerPose);
  gmi::Synthesizer a(model), b(model);
  Eigen::Vector2d c(77, 123);
  // pose_at streams the blend; synthesize also locks the feet unless asked not to.
  a.set_foot_lock(false);
  gmi::Motion m = a.synthesize(c);
  b.set_control(c);
  const int J = model->skeleton()->size();
  std::vector<gmi::Vec3> lt(J);
  std::vector<gmi::Quat> lr(J);
  for (int s = m.frames - 1; s >= 0; s -= 3) {  // random access order, not streaming order
    b.pose_at(s, lt.data(), lr.data());
    for (int j = 0; j < J; ++j) {
      EXPECT_LT((lt[j] - m.translation(s, j)).norm(), 1e-12);
      EXPECT_LT(lr[j].angularDistance(m.rotation(s, j)), 1e-12);
    }
  }
}

TEST(Synthesizer, SynthesizedBvhParsesRoundTripsAndIsContinuous) {
  auto model = build(gmi::Mode::PerPose);
  gmi::Synthesizer syn(model);
  gmi::Motion m = syn.synthesize(Eigen::Vector2d(150, 60));
  fs::path out = gmi::test::scratch("interp_synth") / "synth.bvh";
  gmi::save_bvh(m, out);
  gmi::Motion back = gmi::load_bvh(out);
  ASSERT_EQ(back.frames, m.frames);
  Eigen::MatrixXd a = gmi::joint_positions(m), b = gmi::joint_positions(back);
  EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-3);
  // No jump between frames larger than the samples' own largest.
  double sample_jump = 0;
  for (auto& clip : family().samples.clips) {
    Eigen::MatrixXd p = gmi::joint_positions(clip);
    for (int f = 1; f < clip.frames; ++f)
      for (int j = 0; j < clip.joints(); ++j)
        sample_jump =
            std::max(sample_jump, (p.block<1, 3>(f, 3 * j) - p.block<1, 3>(f - 1, 3 * j)).norm());
  }
  double jump = 0;
  for (int f = 1; f < back.frames; ++f)
    for (int j = 0; j < back.joints(); ++j)
      jump = std::max(jump, (b.block<1, 3>(f, 3 * j) - b.block<1, 3>(f - 1, 3 * j)).norm());
  EXPECT_GT(jump, 0.0);
  EXPECT_LE(jump, sample_jump);
  // The hand reaches (near) the requested target: the measured control of the synthesized motion.
  Eigen::VectorXd ch = gmi::extract_control(m, model->extractor(), model->body_root());
  EXPECT_LT((ch - Eigen::Vector2d(150, 60)).norm(), 25.0);
}

TEST(Synthesizer, StartPlacementMovesAndTurnsTheMotion) {
  auto model = build(gmi::Mode::PerPose);
  gmi::Synthesizer syn(model);
  gmi::align::FloorPlacement start;
  start.floor = Eigen::Vector2d(100, -50);
  start.heading = M_PI / 2;
  gmi::Motion m0 = syn.synthesize(Eigen::Vector2d(90, 90));
  gmi::Motion m1 = syn.synthesize(Eigen::Vector2d(90, 90), start);
  auto r0 = gmi::align::root_states(m0, model->body_root());
  auto r1 = gmi::align::root_states(m1, model->body_root());
  EXPECT_NEAR(r1(0, 0), 100, 1e-6);
  EXPECT_NEAR(r1(0, 1), -50, 1e-6);
  EXPECT_NEAR(r1(0, 3) - r0(0, 3), M_PI / 2, 1e-6);
  EXPECT_NEAR(r1(m1.frames - 1, 2), r0(m0.frames - 1, 2), 1e-6);  // heights unchanged
}

TEST(ModelFile, RoundTripGivesIdenticalPredictions) {
  auto model = build(gmi::Mode::PerPose);
  fs::path file = gmi::test::scratch("interp_model") / "model.gmi";
  model->save(file);
  auto loaded = gmi::Model::load(file);
  gmi::Synthesizer a(model), b(loaded);
  Eigen::Vector2d c(33, 144);
  gmi::Motion ma = a.synthesize(c), mb = b.synthesize(c);
  ASSERT_EQ(ma.frames, mb.frames);
  EXPECT_EQ((gmi::joint_positions(ma) - gmi::joint_positions(mb)).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(a.reliability(), b.reliability());
  EXPECT_EQ(loaded->manifest_text(), model->manifest_text());
  EXPECT_EQ(loaded->sample_names(), model->sample_names());
}

TEST(ModelFile, DamagedWrongAndTruncatedFilesAreRefused) {
  auto model = build(gmi::Mode::Rbf);
  std::string bytes = model->serialize();
  std::string flipped = bytes;
  flipped[bytes.size() / 2] ^= 0x5a;
  EXPECT_THAT(error_of([&] { gmi::Model::deserialize(flipped, "m.gmi"); }),
              HasSubstr("m.gmi: damaged model file: checksum mismatch"));
  EXPECT_THAT(
      error_of([&] { gmi::Model::deserialize(bytes.substr(0, bytes.size() - 9), "m.gmi"); }),
      HasSubstr("m.gmi: truncated or padded model file"));
  EXPECT_THAT(error_of([&] { gmi::Model::deserialize("HIERARCHY\nROOT", "m.gmi"); }),
              HasSubstr("not a gmi model file"));
  std::string other = bytes;
  other[8] = 99;  // format version
  EXPECT_THAT(error_of([&] { gmi::Model::deserialize(other, "m.gmi"); }),
              HasSubstr("model file format version 99"));
}

// Version 5 records the manifest's absolute path (Model::manifest_path, issue 24); a version 4
// file (the same payload without it) still loads, with an empty path.
TEST(ModelFile, RecordsTheManifestPathAndReadsVersionsFourAndFive) {
  auto model = build(gmi::Mode::PerPose);
  const fs::path manifest = fs::absolute(family().manifest.path).lexically_normal();
  EXPECT_EQ(model->manifest_path(), manifest.string());
  // Version 6: the samples' reproduction errors, measured by the builder, read back.
  const int N = model->samples();
  ASSERT_EQ(model->reproduction_errors().size(), N);
  EXPECT_GT(model->reproduction_errors().minCoeff(), 0.0);
  const std::string bytes = model->serialize();
  const auto v6 = gmi::Model::deserialize(bytes, "m.gmi");
  EXPECT_EQ(v6->manifest_path(), manifest.string());
  EXPECT_EQ(v6->reproduction_errors(), model->reproduction_errors());
  // The older layouts: version 5 without the trailing reproduction errors (two sizes and N
  // doubles), version 4 without the manifest path string either.
  const std::size_t header = 8 + 4 + 8 + 8;
  auto older = [&](std::uint32_t version, std::size_t drop) {
    std::string payload = bytes.substr(header);
    payload.resize(payload.size() - drop);
    std::uint64_t size = payload.size(), sum = 1469598103934665603ull;
    for (unsigned char ch : payload) sum = (sum ^ ch) * 1099511628211ull;
    std::string old = bytes.substr(0, 8);
    old.append(reinterpret_cast<const char*>(&version), 4);
    old.append(reinterpret_cast<const char*>(&size), 8);
    old.append(reinterpret_cast<const char*>(&sum), 8);
    return old + payload;
  };
  const std::size_t errors = 8 + 8 + 8 * static_cast<std::size_t>(N);
  const auto v5 = gmi::Model::deserialize(older(5, errors), "v5.gmi");
  EXPECT_EQ(v5->manifest_path(), manifest.string());
  EXPECT_EQ(v5->reproduction_errors().size(), 0);
  const auto v4 =
      gmi::Model::deserialize(older(4, errors + 8 + manifest.string().size()), "old.gmi");
  EXPECT_EQ(v4->manifest_path(), "");
  EXPECT_EQ(v4->manifest_text(), model->manifest_text());
  gmi::Synthesizer a(model), b(v4);
  const Eigen::Vector2d c(33, 144);
  EXPECT_EQ((gmi::joint_positions(a.synthesize(c)) - gmi::joint_positions(b.synthesize(c)))
                .cwiseAbs()
                .maxCoeff(),
            0.0);
  // Version 3 and 7 are refused, naming the versions this gmi reads.
  for (std::uint32_t v : {3u, 7u}) {
    std::string other = bytes;
    std::memcpy(other.data() + 8, &v, 4);
    EXPECT_THAT(
        error_of([&] { gmi::Model::deserialize(other, "m.gmi"); }),
        HasSubstr("model file format version " + std::to_string(v) + ", this gmi reads 4 to 6"));
  }
}

// The embedded manifest resolves its relative clip paths against the recorded folder, from any
// current folder, and its messages name the recorded manifest.
TEST(ModelFile, EmbeddedManifestResolvesAgainstItsRecordedFolder) {
  auto model = build(gmi::Mode::PerPose);
  const fs::path cwd = fs::current_path();
  fs::current_path(gmi::test::scratch("interp_elsewhere"));
  const gmi::Manifest m = gmi::parse_manifest(model->manifest_text(), model->manifest_path());
  fs::current_path(cwd);
  ASSERT_EQ(m.clips.size(), family().manifest.clips.size());
  for (std::size_t i = 0; i < m.clips.size(); ++i)
    EXPECT_EQ(m.clips[i].file, family().manifest.clips[i].file);
  EXPECT_EQ(m.path.string(), model->manifest_path());
}

TEST(ModelFile, DeserializedModelKeepsFramesAndChosenP) {
  // A model read back from its bytes has the built model's frames and variogram exponent.
  auto model = build(gmi::Mode::PerPose);
  auto loaded = gmi::Model::deserialize(model->serialize(), "mem");
  EXPECT_EQ(loaded->frames(), model->frames());
  EXPECT_EQ(loaded->shape(), model->shape());
}

TEST(ChoosingP, ConstraintLeaveOneOutScoresEveryCandidateAndKeepsTheBest) {
  // p = auto on a per-pose model: each candidate scored by the leave-one-out error of the
  // extractor's constraint (the hand's position at the reach frame, cm), the lowest chosen and
  // reported, and the model built with it.
  const Family& f = short_family();
  gmi::SilentProgress quiet;
  gmi::BuildSettings bs = gmi::BuildSettings::from(f.manifest);
  bs.mode = gmi::Mode::PerPose;
  ASSERT_FALSE(bs.variogram.p.fixed.has_value());
  gmi::BuildReport report;
  auto model = gmi::build_model(f.samples, bs, quiet, &report);
  ASSERT_EQ(report.p_scores.size(), bs.variogram.p_candidates.size());
  EXPECT_EQ(report.p_criterion, "constraint");
  auto best = report.p_scores.front();
  for (const auto& [shape, score] : report.p_scores) {
    EXPECT_TRUE(std::isfinite(score) && score > 0) << shape.name() << ": " << score;
    if (score < best.second) best = {shape, score};
  }
  EXPECT_EQ(model->shape(), best.first);
  EXPECT_EQ(report.shape, best.first);
  EXPECT_GT(report.p_seconds, 0);
  // The scores are real errors (cm), not all alike, and better than knowing nothing: predicting
  // each left-out hand by the mean of the other hands (6 scattered reaches, so each fold mostly
  // extrapolates; the best candidate's error is about half that).
  double worst = 0;
  for (const auto& sc : report.p_scores) worst = std::max(worst, sc.second);
  EXPECT_GT(worst, best.second);
  const gmi::ExtractorSettings& e = f.manifest.extractor;
  const int n = f.samples.size();
  Eigen::MatrixXd hands(n, 3);
  for (int i = 0; i < n; ++i) {
    const gmi::Motion& clip = f.samples.clips[static_cast<std::size_t>(i)];
    const auto joint = clip.skeleton->find(e.joint);
    ASSERT_TRUE(joint.has_value()) << e.joint;
    hands.row(i) = gmi::joint_positions(clip, e.frame < 0 ? clip.frames + e.frame : e.frame)
                       .row(*joint);
  }
  double sse = 0;
  for (int i = 0; i < n; ++i) {
    const Eigen::RowVector3d others = (hands.colwise().sum() - hands.row(i)) / (n - 1);
    sse += (hands.row(i) - others).squaredNorm();
  }
  EXPECT_LT(best.second, std::sqrt(sse / n));
}

TEST(BadSamples, MissingClipNamesManifestLineAndClip) {
  auto p = write_manifest("missing.toml",
                          "[control]\naxes = [\"a\"]\n"
                          "[[clip]]\nfile = \"nope.bvh\"\ncontrol = [1]\n"
                          "[[clip]]\nfile = \"nope2.bvh\"\ncontrol = [2]\n"
                          "[[clip]]\nfile = \"nope3.bvh\"\ncontrol = [3]\n");
  gmi::SilentProgress quiet;
  EXPECT_THAT(error_of([&] { gmi::prepare_samples(gmi::load_manifest(p), quiet); }),
              HasSubstr("missing.toml:3: clip 'nope': cannot load"));
}

TEST(BadSamples, MixedSkeletonsNameTheFirstDifferingJoint) {
  const fs::path a = gmi::test::fixture("interp/stick_a.bvh"),
                 b = gmi::test::fixture("interp/stick_b.bvh");
  auto p = write_manifest("mixed.toml",
                          "[control]\naxes = [\"a\"]\n"
                          "[[clip]]\nname = \"one\"\nfile = \"" +
                              a.string() +
                              "\"\ncontrol = [1]\n"
                              "[[clip]]\nname = \"two\"\nfile = \"" +
                              a.string() +
                              "\"\ncontrol = [2]\n"
                              "[[clip]]\nname = \"three\"\nfile = \"" +
                              b.string() + "\"\ncontrol = [3]\n");
  gmi::SilentProgress quiet;
  const std::string e = error_of([&] { gmi::prepare_samples(gmi::load_manifest(p), quiet); });
  EXPECT_THAT(e, HasSubstr("clip 'three': skeleton differs from clip 'one'"));
  EXPECT_THAT(e, HasSubstr("Spine"));
  EXPECT_THAT(e, HasSubstr("Chest"));
}

// Equal control vectors are repeated takes, merged into one sample (docs/method.md "Repeated
// takes"; tests/interp/repeated_takes_test.cpp): they count once toward the trend's D + 2.
// (Before issue 24 they were refused: "clips 'one' and 'three' have the same control vector".)
TEST(BadSamples, RepeatedTakesCountOnceTowardTheTrendsSamples) {
  const fs::path a = gmi::test::fixture("interp/stick_a.bvh");
  auto p = write_manifest("dup.toml",
                          "[control]\naxes = [\"a\"]\n"
                          "[[clip]]\nname = \"one\"\nfile = \"" +
                              a.string() +
                              "\"\ncontrol = [1]\n"
                              "[[clip]]\nname = \"two\"\nfile = \"" +
                              a.string() +
                              "\"\ncontrol = [2]\n"
                              "[[clip]]\nname = \"three\"\nfile = \"" +
                              a.string() + "\"\ncontrol = [1]\n");
  gmi::SilentProgress quiet;
  EXPECT_THAT(error_of([&] { gmi::prepare_samples(gmi::load_manifest(p), quiet); }),
              HasSubstr("dup.toml: 2 distinct control vector(s) among 3 clips for 1 control axes: "
                        "the linear trend needs at least D + 2 = 3"));
}

TEST(BadSamples, ConstantAxisIsAnError) {
  const fs::path a = gmi::test::fixture("interp/stick_a.bvh");
  std::string text = "[control]\naxes = [\"a\", \"b\"]\n";
  for (int i = 0; i < 4; ++i)
    text += "[[clip]]\nname = \"c" + std::to_string(i) + "\"\nfile = \"" + a.string() +
            "\"\ncontrol = [" + std::to_string(i) + ", 5]\n";
  auto p = write_manifest("const.toml", text);
  gmi::SilentProgress quiet;
  EXPECT_THAT(error_of([&] { gmi::prepare_samples(gmi::load_manifest(p), quiet); }),
              HasSubstr("control axis 'b' has the same value in every clip"));
}

TEST(BadSamples, TooFewSamplesForASubset) {
  gmi::SilentProgress quiet;
  gmi::BuildSettings bs = gmi::BuildSettings::from(family().manifest);
  bs.subset = {0, 1, 2};
  EXPECT_THAT(error_of([&] { gmi::build_model(family().samples, bs, quiet); }),
              HasSubstr("3 samples for 2 control axes: need at least D + 2 = 4"));
}

TEST(Extract, EndEffectorMeasuresTheGeneratorsTargets) {
  const auto& s = family().samples;
  for (int i = 0; i < s.size(); ++i) {
    Eigen::VectorXd c = gmi::extract_control(s.clips[i], s.manifest.extractor, s.body_root);
    EXPECT_NEAR(c[0], s.controls(i, 0), 1.0) << s.names[i];  // degrees (radius 40 cm: ~0.7 cm)
    EXPECT_NEAR(c[1], s.controls(i, 1), 1.0) << s.names[i];  // cm
  }
}

// --- Synthesis as a job (synthesizer.hpp: gmi::synthesize) --------------------------------------

namespace {
// Every number of two motions equal.
void expect_same_motion(const gmi::Motion& a, const gmi::Motion& b) {
  ASSERT_EQ(a.frames, b.frames);
  ASSERT_EQ(a.translations.size(), b.translations.size());
  for (std::size_t i = 0; i < a.translations.size(); ++i) {
    EXPECT_EQ(a.translations[i], b.translations[i]) << "entry " << i;
    EXPECT_EQ(a.rotations[i].coeffs(), b.rotations[i].coeffs()) << "entry " << i;
  }
}
}  // namespace

// The job's one result is what the Synthesizer's methods give one by one: the motion, rho overall
// and per frame, the length and the extrapolation, the weights.
TEST(SynthesisJob, ResultIsWhatTheSynthesizerGives) {
  auto model = build(gmi::Mode::PerPose);
  const Eigen::Vector2d c(77, 123);
  gmi::SynthesisWorkspace ws(*model);
  gmi::SynthesisSettings settings;
  settings.weights = true;
  settings.start.floor = Eigen::Vector2d(1, 2);
  settings.start.heading = 0.5;
  gmi::SynthesisResult r;
  gmi::synthesize(*model, c, settings, ws, r);
  gmi::Synthesizer syn(model);
  const gmi::Motion m = syn.synthesize(c, settings.start);
  expect_same_motion(r.motion, m);
  EXPECT_EQ(r.rho, syn.reliability());
  Eigen::VectorXd per_frame(model->frames()), b(model->samples());
  syn.reliability_per_frame(per_frame);
  EXPECT_EQ(r.rho_per_frame, per_frame);
  EXPECT_EQ(r.predicted_length, syn.predicted_length());
  EXPECT_EQ(r.length_clamped, syn.length_clamped());
  EXPECT_EQ(r.extrapolation, model->check_control(c));
  EXPECT_FALSE(r.extrapolated);
  ASSERT_EQ(r.weights.rows(), model->samples());
  ASSERT_EQ(r.weights.cols(), model->frames());
  for (int t = 0; t < model->frames(); t += 5) {
    syn.weights(t, b);
    EXPECT_EQ(r.weights.col(t), b) << "frame " << t;
  }
  // Far outside the bounds: extrapolated, the length clamped into the model's bound.
  gmi::synthesize(*model, Eigen::Vector2d(1e7, 1e7), settings, ws, r);
  EXPECT_TRUE(r.extrapolated);
  EXPECT_GT(r.extrapolation, 1000);
  EXPECT_TRUE(r.length_clamped);
  EXPECT_LE(r.motion.frames, std::lround(model->length_bound().upper) + 1);
}

// Nothing observable is carried from one job to the next: a reused workspace gives, bit for bit,
// what a fresh one gives, whatever ran in it before (another control, a streamed pose, given
// poses through the Synthesizer on the same engine).
TEST(SynthesisJob, NothingIsCarriedBetweenCalls) {
  auto model = build(gmi::Mode::PerPose);
  const Eigen::Vector2d c1(77, 123), c2(150, 40);
  gmi::SynthesisSettings settings;
  settings.weights = true;
  gmi::SynthesisWorkspace fresh(*model), reused(*model);
  gmi::SynthesisResult first, again, other;
  gmi::synthesize(*model, c1, settings, fresh, first);
  gmi::synthesize(*model, c2, settings, reused, other);
  gmi::synthesize(*model, c1, settings, reused, again);
  expect_same_motion(again.motion, first.motion);
  EXPECT_EQ(again.rho, first.rho);
  EXPECT_EQ(again.rho_per_frame, first.rho_per_frame);
  EXPECT_EQ(again.weights, first.weights);
  EXPECT_NE(other.rho, first.rho);
  // Without reliability or weights asked, they are left empty, the motion the same.
  settings.reliability = false;
  settings.weights = false;
  gmi::synthesize(*model, c1, settings, reused, again);
  expect_same_motion(again.motion, first.motion);
  EXPECT_EQ(again.rho, 1.0);
  EXPECT_EQ(again.rho_per_frame.size(), 0);
  EXPECT_EQ(again.weights.size(), 0);
  // synthesize_poses leaves the Synthesizer's control, its timeline and its streamed poses as
  // they were.
  gmi::Synthesizer syn(model);
  syn.set_foot_lock(false);
  const gmi::Motion before = syn.synthesize(c1);
  const int J = model->skeleton()->size();
  std::vector<gmi::Vec3> lt(J), lt2(J);
  std::vector<gmi::Quat> lr(J), lr2(J);
  syn.pose_at(3, lt.data(), lr.data());
  Eigen::MatrixXd poses(model->channels(), model->frames());
  gmi::Synthesizer at_sample(model);
  at_sample.set_control(model->controls().row(1).transpose());
  for (int t = 0; t < model->frames(); ++t) at_sample.pose_vector(t, poses.col(t));
  (void)syn.synthesize_poses(poses);
  EXPECT_EQ(syn.control(), Eigen::VectorXd(c1));
  EXPECT_EQ(syn.output_frames(), before.frames);
  syn.pose_at(3, lt2.data(), lr2.data());
  for (int j = 0; j < J; ++j) {
    EXPECT_EQ(lt2[j], lt[j]);
    EXPECT_EQ(lr2[j].coeffs(), lr[j].coeffs());
  }
  // A workspace belongs to its model.
  auto other_model = build(gmi::Mode::Rbf);
  EXPECT_THAT(error_of([&] { gmi::synthesize(*other_model, c1, settings, reused, again); }),
              HasSubstr("the workspace was made for model"));
}

// The length bound is the model's, derived once when it is built or loaded: the samples' own
// predicted lengths, within 1/3 to 3 times (length_bound.hpp), the same after a round trip.
TEST(SynthesisJob, TheLengthBoundIsTheModelsFromItsSamplesLengths) {
  auto model = build(gmi::Mode::PerPose);
  gmi::Synthesizer syn(model);
  double lo = INFINITY, hi = 0;
  for (int i = 0; i < model->samples(); ++i) {
    syn.set_control(model->controls().row(i).transpose());
    EXPECT_FALSE(syn.length_clamped());
    lo = std::min(lo, syn.predicted_length());
    hi = std::max(hi, syn.predicted_length());
  }
  EXPECT_TRUE(model->length_fault().empty());
  EXPECT_EQ(model->length_bound().lower, lo / gmi::kLengthFactor);
  EXPECT_EQ(model->length_bound().upper, hi * gmi::kLengthFactor);
  const auto loaded = gmi::Model::deserialize(model->serialize(), "m.gmi");
  EXPECT_EQ(loaded->length_bound().lower, model->length_bound().lower);
  EXPECT_EQ(loaded->length_bound().upper, model->length_bound().upper);
}
