// Hostile manifests, model files and control vectors: every count a user can write is bounded and
// named with file:line, a model holding a NaN or an empty matrix is refused, and an extrapolated
// synthesis keeps a bounded length.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <iomanip>
#include <sstream>

#include "feed.hpp"
#include "gmi/core/error.hpp"
#include "gmi/core/io.hpp"
#include "gmi/core/progress.hpp"
#include "gmi/interp/builder.hpp"
#include "gmi/interp/manifest.hpp"
#include "gmi/runtime/synthesizer.hpp"
#include "model_bytes.hpp"
#include "test_paths.hpp"

namespace fs = std::filesystem;
using ::testing::HasSubstr;

namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const gmi::Error& e) {
    return e.what();
  }
  return "no error";
}

std::string manifest_error(const std::string& text) {
  return error_of([&] { gmi::parse_manifest(text, "/tmp/m.toml"); });
}

const char* kHead = "[control]\naxes = [\"a\", \"b\"]\n";  // lines 1-2
std::string clips(int n) {
  std::string s;
  for (int i = 0; i < n; ++i)
    s += "[[clip]]\nfile = \"c" + std::to_string(i) + ".bvh\"\ncontrol = [" + std::to_string(i) +
         ", " + std::to_string(i * i) + "]\n";
  return s;
}
// Lines 3-14 are four clips; a table appended after them starts at line 15.
std::string with(const std::string& table) {
  return std::string(kHead) + clips(4) + table;
}

// A one-axis family of five stick clips of 20, 24, ..., 36 frames (control a = 0, 10, ..., 40),
// written by a few lines of code into a private folder.
struct StickFamily {
  fs::path dir;
  gmi::Manifest manifest;
  gmi::SampleSet samples;
  std::shared_ptr<const gmi::Model> model;
};

std::string stick_clip(int frames, double amplitude) {
  std::string s =
      "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 6 Xposition Yposition Zposition "
      "Zrotation Xrotation Yrotation\n  JOINT Spine\n  {\n    OFFSET 0 10 0\n    CHANNELS 3 "
      "Zrotation Xrotation Yrotation\n    End Site\n    {\n      OFFSET 0 10 0\n    }\n  }\n}\n"
      "MOTION\nFrames: " +
      std::to_string(frames) + "\nFrame Time: 0.0333333\n";
  for (int f = 0; f < frames; ++f) {
    const double u = static_cast<double>(f) / (frames - 1);
    s += std::to_string(2.0 * f) + " 90 0 0 0 0 " +
         std::to_string(amplitude * std::sin(3.14159265 * u)) + " " +
         std::to_string(0.3 * amplitude * u) + " 0\n";
  }
  return s;
}

const StickFamily& sticks(const std::string& variogram = "") {
  static std::map<std::string, StickFamily> families;
  auto it = families.find(variogram);
  if (it != families.end()) return it->second;
  StickFamily f;
  f.dir = fs::temp_directory_path() / ("gmi_hostile_sticks_" + std::to_string(::getpid()) + "_" +
                                       std::to_string(families.size()));
  fs::remove_all(f.dir);
  std::string m = "name = \"sticks\"\n[control]\naxes = [\"a\"]\n" + variogram;
  for (int i = 0; i < 5; ++i) {
    const std::string name = "s" + std::to_string(i) + ".bvh";
    gmi::write_file_atomic(f.dir / name, stick_clip(20 + 4 * i, 10.0 + 8.0 * i));
    m += "[[clip]]\nfile = \"" + name + "\"\ncontrol = [" + std::to_string(10 * i) + "]\n";
  }
  gmi::write_file_atomic(f.dir / "sticks.toml", m);
  f.manifest = gmi::load_manifest(f.dir / "sticks.toml");
  gmi::SilentProgress quiet;
  f.samples = gmi::prepare_samples(f.manifest, quiet);
  if (variogram.empty())
    f.model = gmi::build_model(f.samples, gmi::BuildSettings::from(f.manifest), quiet);
  return families.emplace(variogram, std::move(f)).first->second;
}

struct Cleanup {
  ~Cleanup() {
    std::error_code ec;
    for (int k = 0; k < 4; ++k)
      fs::remove_all(
          fs::temp_directory_path() /
              ("gmi_hostile_sticks_" + std::to_string(::getpid()) + "_" + std::to_string(k)),
          ec);
  }
} cleanup_at_exit;

}  // namespace

// --- Manifest integers wrap no more -------------------------------------------------------------

TEST(HostileManifest, WindowBeyondIntIsRefusedNotWrapped) {
  // 4294967297 used to become 1.
  EXPECT_THAT(manifest_error(with("[alignment]\nwindow = 4294967297\n")),
              HasSubstr("/tmp/m.toml:16: 'window' = 4294967297 is out of range (hint: use a whole "
                        "number from 1 to 999)"));
}

TEST(HostileManifest, ExtractorFrameBeyondIntIsRefusedNotWrapped) {
  // 4294967295 used to become -1 (the last frame).
  EXPECT_THAT(manifest_error("[control]\naxes = [\"a\", \"b\"]\nframe = 4294967295\n" + clips(4)),
              HasSubstr("/tmp/m.toml:3: 'frame' = 4294967295 is out of range"));
}

TEST(HostileManifest, BinsAreBounded) {
  // 4294967298 used to become 2; 100000000 took 4-5 GB.
  EXPECT_THAT(manifest_error(with("[variogram]\nbins = 4294967298\n")),
              HasSubstr("/tmp/m.toml:16: 'bins' = 4294967298 is out of range (hint: use a whole "
                        "number from 2 to 1000)"));
  EXPECT_THAT(manifest_error(with("[variogram]\nbins = 100000000\n")),
              HasSubstr("/tmp/m.toml:16: 'bins' = 100000000 is out of range"));
  EXPECT_EQ(gmi::parse_manifest(with("[variogram]\nbins = 1000\n"), "/tmp/m.toml").variogram.bins,
            1000);
}

TEST(HostileManifest, MaxRunAndStridesAreBounded) {
  EXPECT_THAT(manifest_error(with("[alignment]\nmax_run = 1073741824\n")),
              HasSubstr("/tmp/m.toml:16: 'max_run' = 1073741824 is out of range (hint: use a "
                        "whole number from 1 to 63)"));
  EXPECT_THAT(manifest_error(with("[alignment]\nmax_run = 99999999\n")),
              HasSubstr("'max_run' = 99999999 is out of range"));
  EXPECT_THAT(manifest_error(with("[alignment]\nstrides = -4294967295\n")),
              HasSubstr("/tmp/m.toml:16: 'strides' = -4294967295 is out of range"));
}

TEST(HostileManifest, FramesMustBeWholeNumbersInRange) {
  // [0.5, 3.5] used to be truncated to [0, 3]; [0, 1e300] said "slice: frames [0, -2147483648)".
  const std::string head = std::string(kHead) + clips(3) + "[[clip]]\nfile = \"x.bvh\"\n";
  EXPECT_THAT(manifest_error(head + "control = [9, 9]\nframes = [0.5, 3.5]\n"),
              HasSubstr("/tmp/m.toml:15: clip 'x': 'frames' first must be a whole number"));
  EXPECT_THAT(manifest_error(head + "control = [9, 9]\nframes = [0, 1e300]\n"),
              HasSubstr("/tmp/m.toml:15: clip 'x': 'frames' last must be a whole number"));
  EXPECT_THAT(manifest_error(head + "control = [9, 9]\nframes = [0, 4294967296]\n"),
              HasSubstr("/tmp/m.toml:15: clip 'x': 'frames' last = 4294967296 is out of range"));
  EXPECT_THAT(manifest_error(head + "control = [9, 9]\nframes = [5, 5]\n"),
              HasSubstr("/tmp/m.toml:15: clip 'x': 'frames' must be [first, last) with 0 <= first "
                        "< last"));
  const auto m = gmi::parse_manifest(head + "control = [9, 9]\nframes = [2, 7]\n", "/tmp/m.toml");
  EXPECT_EQ(*m.clips[3].frames, std::make_pair(2, 7));
}

TEST(HostileManifest, NulByteInAStringIsRefused) {
  // "reach_00.bvh\u0000.txt" used to load reach_00.bvh.
  EXPECT_THAT(manifest_error(std::string(kHead) + clips(3) +
                             "[[clip]]\nfile = \"reach_00.bvh\\u0000.txt\"\ncontrol = [9, 9]\n"),
              HasSubstr("/tmp/m.toml:13: 'file' holds a NUL byte"));
  EXPECT_THAT(manifest_error("[control]\naxes = [\"a\\u0000\", \"b\"]\n" + clips(4)),
              HasSubstr("/tmp/m.toml:2: 'axes' holds a NUL byte"));
}

TEST(HostileManifest, ContactThresholdsNameTheirKey) {
  // contact_height = nan said "must be > 0" without the key.
  EXPECT_THAT(manifest_error(with("[alignment]\ncontact_height = nan\n")),
              HasSubstr("/tmp/m.toml:16: 'contact_height' must be a finite number"));
  EXPECT_THAT(manifest_error(with("[alignment]\ncontact_speed = -1\n")),
              HasSubstr("/tmp/m.toml:16: 'contact_speed' must be > 0"));
}

// The pairwise kernel's keys with the scalar kernel built without a word: a warning naming the
// file, the line and the key.
TEST(HostileManifest, PairwiseKeysWithTheScalarKernelWarn) {
  const gmi::Manifest m = gmi::parse_manifest(
      with("[variogram]\nkernel = \"scalar\"\nanisotropy = true\npose_trend = \"constant\"\n"),
      "/tmp/m.toml");
  ASSERT_EQ(m.warnings.size(), 2u);
  EXPECT_THAT(m.warnings[0],
              HasSubstr("/tmp/m.toml:17: 'anisotropy' has no effect with kernel = \"scalar\""));
  EXPECT_THAT(m.warnings[1],
              HasSubstr("/tmp/m.toml:18: 'pose_trend' has no effect with kernel = \"scalar\""));
  EXPECT_TRUE(gmi::parse_manifest(with("[variogram]\nanisotropy = true\npose_trend = \"auto\"\n"),
                                  "/tmp/m.toml")
                  .warnings.empty());
}

// A gait manifest whose segmentation finds no contact: the hint named the CLI's --foot-joint; it
// names the manifest's keys, and the error the manifest's line of the clip.
TEST(HostileManifest, GaitContactHintNamesTheManifestKeys) {
  std::string text =
      "[control]\naxes = [\"a\"]\n[alignment]\ngait = true\nfoot_left = \"Head\"\n";  // 1-5
  const std::string walks = "bandai-namco-research-motiondataset/dataset-2_walk_normal_";
  int k = 0;
  for (const char* t : {"007", "013", "017"})
    text += "[[clip]]\nfile = \"" + gmi::test::mocap(walks + t + ".bvh").string() +
            "\"\ncontrol = [" + std::to_string(k++) + "]\n";
  gmi::SilentProgress quiet;
  const std::string e =
      error_of([&] { gmi::prepare_samples(gmi::parse_manifest(text, "/tmp/m.toml"), quiet); });
  EXPECT_THAT(e, HasSubstr("/tmp/m.toml:6: clip 'dataset-2_walk_normal_007': no contact found for "
                           "foot 'Head'"));
  EXPECT_THAT(e, HasSubstr("[alignment] foot_left, foot_right"));
  EXPECT_THAT(e, HasSubstr("[alignment] contact_height, contact_speed"));
  EXPECT_THAT(e, ::testing::Not(HasSubstr("--")));
}

TEST(HostileManifest, RepresentativeFrameIsBounded) {
  EXPECT_THAT(manifest_error(with("[variogram]\nrepresentative_frame = 4294967296\n")),
              HasSubstr("/tmp/m.toml:16: 'representative_frame' = 4294967296 is out of range"));
  EXPECT_THAT(manifest_error(with("[variogram]\nrepresentative_frame = -2\n")),
              HasSubstr("'representative_frame' = -2 is out of range"));
  // 99999 parses (the manifest does not know the frames) and the build refuses it by name.
  const auto& f = sticks("[variogram]\nrepresentative_frame = 99999\n");
  gmi::SilentProgress quiet;
  EXPECT_THAT(
      error_of([&] { gmi::build_model(f.samples, gmi::BuildSettings::from(f.manifest), quiet); }),
      HasSubstr("sticks.toml: [variogram] representative_frame = 99999 is not an aligned frame"));
}

TEST(HostileManifest, TooManyClipsAreRefused) {
  EXPECT_THAT(manifest_error(std::string(kHead) + clips(1001)),
              HasSubstr("/tmp/m.toml:3: 1001 clips; gmi builds models of at most 1000 samples"));
}

// Issue 24, item 9: controls times 1e298 with scales = [1] crashed gmi build (exit 139: squared
// distances inf, a NaN bin index). Refused by the clip's line, naming the axis and its scale; so is
// a default scale (the standard deviation) that overflows.
TEST(HostileManifest, ControlsBeyondTheRangeOfDistancesAreRefusedByClip) {
  const auto& f = sticks();
  const auto prepare_error = [&](const std::string& head, double factor) {
    std::string m = head;
    for (int i = 0; i < 5; ++i) {
      std::ostringstream c;
      c << std::setprecision(17) << factor * i;
      m += "[[clip]]\nfile = \"s" + std::to_string(i) + ".bvh\"\ncontrol = [" + c.str() + "]\n";
    }
    gmi::write_file_atomic(f.dir / "big.toml", m);
    gmi::SilentProgress quiet;
    return error_of([&] { gmi::prepare_samples(gmi::load_manifest(f.dir / "big.toml"), quiet); });
  };
  // Lines 1-4 the head; clip 1 at line 8.
  EXPECT_THAT(prepare_error("name = \"big\"\n[control]\naxes = [\"a\"]\nscales = [1]\n", 1e298),
              HasSubstr("big.toml:8: clip 's1': control axis 'a' = 1e+298 is 1e+298 times its "
                        "scale 1; distances are computed up to 1e+150 scales"));
  EXPECT_THAT(prepare_error("name = \"big\"\n[control]\naxes = [\"a\"]\n", 1e300),
              HasSubstr("big.toml: control axis 'a': its scale (the samples' standard deviation) "
                        "overflows a double"));
  // Within range, the same clips prepare.
  EXPECT_EQ(prepare_error("name = \"big\"\n[control]\naxes = [\"a\"]\nscales = [1]\n", 1e140),
            "no error");
}

// --- Model files ---------------------------------------------------------------------------------

TEST(HostileModel, NonFiniteNumberIsRefusedOnLoad) {
  // A checksum-valid model holding a NaN used to load, and synth wrote NaN.
  const std::string bytes = sticks().model->serialize();
  std::string payload = bytes.substr(28);
  const double nan = std::nan("");
  // The last entry of the last K^-1, before the manifest path and the reproduction errors.
  const std::size_t tail = gmi::test::model_tail_bytes(*sticks().model);
  std::memcpy(payload.data() + payload.size() - tail - 8, &nan, 8);
  EXPECT_THAT(error_of([&] { gmi::Model::deserialize(gmi::fuzz::framed_model(payload), "m.gmi"); }),
              HasSubstr("m.gmi: damaged model file: its content holds a non-finite number"));
  EXPECT_NO_THROW(gmi::Model::deserialize(gmi::fuzz::framed_model(bytes.substr(28)), "m.gmi"));
}

TEST(HostileModel, EmptyMatrixIsReadWithoutTouchingNullAndRefused) {
  // A 0-row matrix passed a null pointer to memcpy (UBSan). Replace the controls (5 x 1, after
  // the sample names "s0".."s4") by a 0 x 1 matrix.
  const std::string bytes = sticks().model->serialize();
  std::string payload = bytes.substr(28);
  const std::string last_name = std::string("\x02\0\0\0\0\0\0\0s4", 10);
  const std::size_t at = payload.find(last_name);
  ASSERT_NE(at, std::string::npos);
  const std::size_t mat = at + last_name.size();
  std::int64_t rows = 0, cols = 0;
  std::memcpy(&rows, payload.data() + mat, 8);
  std::memcpy(&cols, payload.data() + mat + 8, 8);
  ASSERT_EQ(rows, 5);
  ASSERT_EQ(cols, 1);
  const std::int64_t zero = 0;
  payload.replace(mat, 16 + 5 * 8,
                  std::string(reinterpret_cast<const char*>(&zero), 8) +
                      std::string(reinterpret_cast<const char*>(&cols), 8));
  EXPECT_THAT(error_of([&] { gmi::Model::deserialize(gmi::fuzz::framed_model(payload), "m.gmi"); }),
              HasSubstr("m.gmi: damaged model file"));
  // A matrix size whose byte count overflows 64 bits is refused, not allocated.
  std::string huge = bytes.substr(28);
  const std::int64_t big = std::int64_t{1} << 33;
  std::memcpy(huge.data() + mat, &big, 8);
  std::memcpy(huge.data() + mat + 8, &big, 8);
  EXPECT_THAT(error_of([&] { gmi::Model::deserialize(gmi::fuzz::framed_model(huge), "m.gmi"); }),
              HasSubstr("m.gmi: damaged model file: its content holds an impossible matrix size"));
  // Found by fuzz_model (tests/data/fuzz/model/timeout-empty-matrix-2e40-columns.payload): an
  // empty 0 x 2^40 matrix passed the byte count and its finiteness check looped for minutes.
  std::string wide = bytes.substr(28);
  const std::int64_t wide_cols = std::int64_t{1} << 40;
  std::memcpy(wide.data() + mat, &zero, 8);
  std::memcpy(wide.data() + mat + 8, &wide_cols, 8);
  EXPECT_THAT(error_of([&] { gmi::Model::deserialize(gmi::fuzz::framed_model(wide), "m.gmi"); }),
              HasSubstr("m.gmi: damaged model file: its content holds an impossible matrix size"));
}

// Found by the robustness probe (issue 24, item 10): a checksum-valid model with one bad variogram
// value (a pose group's theta2 = -0, or theta0 = 1e308 and theta1 = -1e308) loaded; synth then read
// a_[-1] from a NaN timing curve (ASan), Release wrote "frame 0 holds a non-finite number", and gmi
// serve answered 200 with every position null. Each class of field, damaged alone, is refused on
// load by its name.
TEST(HostileModel, OneBadParameterWithAValidChecksumIsRefusedByName) {
  using namespace gmi::test;
  const auto& model = *sticks().model;
  const std::string payload = model.serialize().substr(kModelHeaderBytes);
  const LastFrameBytes last = last_frame_bytes(model, payload.size());
  const int T = model.frames();
  const gmi::FrameModel& f = model.frame(T - 1);
  // The offsets are those of the fields (the layout helper agrees with the writer).
  ASSERT_EQ(double_at(payload, last.reliability_sill), f.reliability_sill);
  ASSERT_EQ(double_at(payload, last.reliability_variogram + kVarioTheta2),
            f.reliability_variogram.theta2);
  std::size_t pose = f.groups.size();  // the pose group: the one kriged over several channels
  for (std::size_t k = 0; k < f.groups.size(); ++k) {
    ASSERT_EQ(double_at(payload, last.groups[k].variogram + kVarioTheta2),
              f.groups[k].variogram.theta2);
    ASSERT_EQ(double_at(payload, last.groups[k].sill), f.groups[k].sill);
    ASSERT_EQ(double_at(payload, last.groups[k].trend), f.groups[k].trend(0, 0));
    ASSERT_EQ(double_at(payload, last.groups[k].alpha), f.groups[k].alpha(0, 0));
    if (f.groups[k].channels > 1 && f.groups[k].kind == gmi::KernelGroup::Kind::Kriging) pose = k;
  }
  ASSERT_LT(pose, f.groups.size());
  const auto load = [](const std::string& p) {
    return error_of([&] { gmi::Model::deserialize(gmi::fuzz::framed_model(p), "m.gmi"); });
  };
  const GroupBytes& g = last.groups[pose];
  const std::string group = "m.gmi: damaged model file: frame " + std::to_string(T - 1) +
                            ", kernel group " + std::to_string(pose) + ", ";
  const std::string frame = "m.gmi: damaged model file: frame " + std::to_string(T - 1) + ", ";
  // Variogram parameters: signs, zero range, magnitude, unit sill.
  EXPECT_THAT(load(with_double(payload, g.variogram + kVarioTheta2, -0.0)),
              HasSubstr(group + "variogram theta2 (range) = -0, must be > 0"));
  EXPECT_THAT(load(with_double(payload, g.variogram + kVarioTheta2, 0.0)),
              HasSubstr(group + "variogram theta2 (range) = 0, must be > 0"));
  EXPECT_THAT(load(with_double(payload, g.variogram + kVarioTheta0, 1e308)),
              HasSubstr(group + "variogram theta0 = 1e+308, beyond the 1e150"));
  EXPECT_THAT(load(with_double(payload, g.variogram + kVarioTheta1, -1e308)),
              HasSubstr(group + "variogram theta1 = -1e+308, beyond the 1e150"));
  EXPECT_THAT(load(with_double(payload, g.variogram + kVarioTheta1, -0.5)),
              HasSubstr(group + "variogram theta1 (partial sill) = -0.5, must be >= 0"));
  EXPECT_THAT(load(with_double(payload, g.variogram + kVarioTheta0, -1e-300)),
              HasSubstr(group + "variogram theta0 (nugget) = -1e-300, must be >= 0"));
  EXPECT_THAT(load(with_double(payload, g.variogram + kVarioTheta0, 3.0)),
              HasSubstr(group + "variogram sill theta0 + theta1 = "));
  EXPECT_THAT(load(with_double(payload, g.sill, -2.0)),
              HasSubstr(group + "sill = -2, must be >= 0"));
  // The reliability kernel is divided by its sill: a zero one is refused.
  EXPECT_THAT(load(with_double(with_double(payload, last.reliability_variogram + kVarioTheta0, 0),
                               last.reliability_variogram + kVarioTheta1, 0)),
              HasSubstr(frame + "reliability variogram sill theta0 + theta1 = 0, must be > 0"));
  EXPECT_THAT(load(with_double(payload, last.reliability_sill, -1.0)),
              HasSubstr(frame + "reliability sill = -1, must be >= 0"));
  if (f.reliability_variogram.type == gmi::geostat::ModelType::stable) {
    EXPECT_THAT(load(with_double(payload, last.reliability_variogram + kVarioP, 2.5)),
                HasSubstr(frame + "reliability variogram p = 2.5, the stable exponent must be in "
                                  "(0, 2]"));
  }
  // Trend, dual coefficients and K^-1: finite and within what synthesis can multiply.
  EXPECT_THAT(load(with_double(payload, g.trend, 1e200)),
              HasSubstr(group + "trend (row 0, column 0) = 1e+200, beyond the 1e150"));
  EXPECT_THAT(load(with_double(payload, g.alpha, std::nan(""))),
              HasSubstr("m.gmi: damaged model file: its content holds a non-finite number (frame " +
                        std::to_string(T - 1) + ", kernel group " + std::to_string(pose) +
                        ", dual coefficients (row 0, column 0))"));
  EXPECT_THAT(load(with_double(payload, last.k_inverse, -1e151)),
              HasSubstr(frame + "reliability K^-1 (row 0, column 0) = -1e+151"));

  // The control space (after the sample names "s0".."s4"): controls 5 x 1, scales, lower, upper,
  // RBF radii, each a matrix of a 16-byte size and its doubles.
  const std::string last_name = std::string("\x02\0\0\0\0\0\0\0s4", 10);
  const std::size_t controls = payload.find(last_name) + last_name.size() + 16;
  const std::size_t scale = controls + 5 * 8 + 16, lower = scale + 8 + 16, upper = lower + 8 + 16,
                    radius = upper + 8 + 16;
  ASSERT_EQ(double_at(payload, controls + 4 * 8), 40.0);
  ASSERT_EQ(double_at(payload, scale), model.scales()[0]);
  ASSERT_EQ(double_at(payload, lower), 0.0);
  ASSERT_EQ(double_at(payload, upper), 40.0);
  ASSERT_EQ(double_at(payload, radius), model.rbf_radius()[0]);
  const std::string head = "m.gmi: damaged model file: ";
  EXPECT_THAT(load(with_double(payload, scale, 0.0)),
              HasSubstr(head + "axis 'a' scale = 0, must be > 0"));
  EXPECT_THAT(load(with_double(payload, scale, 1e-300)),
              HasSubstr(head + "sample 1 control on axis 'a' = 10 is 9.999999999999999e+300 "
                               "scales from 0, beyond the 1e152"));
  EXPECT_THAT(load(with_double(payload, lower, 50.0)),
              HasSubstr(head + "axis 'a' bounds [50, 40] have the lower above the upper"));
  EXPECT_THAT(load(with_double(payload, upper, 30.0)),
              HasSubstr(head + "sample 4 control on axis 'a' = 40, outside the model's bounds "
                               "[0, 30]"));
  EXPECT_THAT(load(with_double(payload, radius, -1.0)),
              HasSubstr(head + "rbf radius of sample 0 = -1, must be >= 0"));

  // The skeleton: joint Spine's offset (0, 10, 0) follows its name and parent.
  const std::string spine = std::string("\x05\0\0\0\0\0\0\0Spine", 13);
  const std::size_t offset = payload.find(spine) + spine.size() + 4;
  ASSERT_EQ(double_at(payload, offset + 8), 10.0);
  EXPECT_THAT(load(with_double(payload, offset + 8, -1e300)),
              HasSubstr(head + "skeleton joint offset = -1e+300, beyond the 1e150"));
  // Frame times: the model's, then (after the reference's frame count) the reference motion's;
  // then the reference's translations and rotations.
  const std::size_t frame_time =
      offset + 24 + 4 + 24 + 4 + 3 * 4 + 4 + 4 + 4 + 8 + 4 * model.rotation_joints().size() + 4;
  ASSERT_EQ(double_at(payload, frame_time), model.frame_time());
  const std::size_t ref_time = frame_time + 8 + 4;
  ASSERT_EQ(double_at(payload, ref_time), model.reference_motion().frame_time);
  EXPECT_THAT(load(with_double(payload, frame_time, 0.0)),
              HasSubstr(head + "frame time = 0 s, outside [1e-05, 60] s"));
  EXPECT_THAT(load(with_double(payload, ref_time, 1e6)),
              HasSubstr(head + "reference motion frame time = 1e+06 s, outside [1e-05, 60] s"));
  const std::size_t rotations = ref_time + 8 + 24 * model.reference_motion().translations.size();
  ASSERT_EQ(double_at(payload, rotations), model.reference_motion().rotations[0].w());
  std::string zero_rotation = payload;
  for (int k = 0; k < 4; ++k) zero_rotation = with_double(zero_rotation, rotations + 8 * k, 0.0);
  EXPECT_THAT(load(zero_rotation),
              HasSubstr(head + "reference motion rotation is a quaternion of norm 0, not a unit "
                               "rotation"));
  // Untouched, it loads.
  EXPECT_EQ(load(payload), "no error");
}

// A model whose every number is in range can still overflow in synthesis: a timing trend of 1e150
// (under the loader's bound) predicts 1e150 frames for the model's own samples. The synthesizer
// refuses such a model when it is made (ModelFault: gmi serve refuses it before listening), never
// indexing a NaN or inf timeline.
TEST(HostileModel, TimingThatOverflowsIsAModelFaultNotANanMotion) {
  using namespace gmi::test;
  const auto& model = *sticks().model;
  const std::string payload = model.serialize().substr(kModelHeaderBytes);
  const LastFrameBytes last = last_frame_bytes(model, payload.size());
  const gmi::FrameModel& f = model.frame(model.frames() - 1);
  const int timing = model.layout().timing();
  std::size_t k = 0;
  while (f.groups[k].first_channel + f.groups[k].channels <= timing) ++k;
  const int column = timing - f.groups[k].first_channel;
  const std::size_t at =
      last.groups[k].trend + static_cast<std::size_t>(column) * (model.dimension() + 1) * 8;
  ASSERT_EQ(double_at(payload, at), f.groups[k].trend(0, column));
  const auto damaged =
      gmi::Model::deserialize(gmi::fuzz::framed_model(with_double(payload, at, 1e150)), "m.gmi");
  try {
    gmi::Synthesizer s(damaged);
    ADD_FAILURE() << "a model predicting 1e150 frames was accepted";
  } catch (const gmi::ModelFault& e) {
    EXPECT_THAT(std::string(e.what()),
                HasSubstr("model 'sticks': predicts 1e+150 frames for its own sample 's0'"));
  }
}

// --- Synthesis far outside the samples -----------------------------------------------------------

TEST(HostileSynth, ExtrapolatedLengthIsClampedAndSaysSo) {
  // --at 1e7,1e7 gave 2.8 million frames, 1e8 bad_alloc, 1e10 two frames.
  const auto& f = sticks();
  gmi::Synthesizer synth(f.model);
  // At a sample: the sample's own length, untouched.
  synth.set_control(Eigen::VectorXd::Constant(1, 40.0));
  EXPECT_FALSE(synth.length_clamped());
  EXPECT_EQ(synth.output_frames(), 36);
  // Shortest sample 20 frames (19 intervals), longest 36 (35): lengths stay in [19/3, 3 * 35].
  for (double a : {1e4, 1e7, 1e8, 1e10, -1e4, -1e10, 1e300}) {
    synth.set_control(Eigen::VectorXd::Constant(1, a));
    EXPECT_TRUE(synth.length_clamped()) << a;
    EXPECT_GE(synth.output_frames(), 7) << a;
    EXPECT_LE(synth.output_frames(), 3 * 35 + 1) << a;
    const gmi::Motion m = synth.synthesize(Eigen::VectorXd::Constant(1, a));
    EXPECT_EQ(m.frames, synth.output_frames());
    for (const auto& t : m.translations) ASSERT_TRUE(t.allFinite()) << a;
    for (const auto& q : m.rotations) ASSERT_TRUE(q.coeffs().allFinite()) << a;
  }
}
