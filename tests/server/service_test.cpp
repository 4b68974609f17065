// gmi serve's request handlers without a socket (server/service.hpp): what the API returns agrees
// with the library called directly (rho 1 and one-hot weights at a sample, positions equal to the
// synthesizer's forward kinematics, the BVH reads back), and every bad request is a 4xx naming its
// field. Static files: every traversal form is refused.

#include "gmi/server/service.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "feed.hpp"
#include "gmi/bvh/document.hpp"
#include "gmi/core/error.hpp"
#include "gmi/gen/family.hpp"
#include "gmi/gltf/gltf.hpp"
#include "gmi/interp/character.hpp"
#include "gmi/interp/builder.hpp"
#include "gmi/interp/manifest.hpp"
#include "gmi/server/limits.hpp"
#include "model_bytes.hpp"
#include "reach_family.hpp"
#include "test_paths.hpp"

namespace {

using json = nlohmann::json;
using gmi::server::Reply;
using gmi::server::Service;

// A small reaching family (8 scattered clips, seed 3) built once per process.
std::shared_ptr<const gmi::Model> model() {
  static const std::shared_ptr<const gmi::Model> m = [] {
    gmi::gen::ReachSettings rs;
    rs.samples = 8;
    rs.seed = 3;
    const gmi::SampleSet samples = gmi::test::reach_family_samples("server_family", rs);
    gmi::SilentProgress quiet;
    gmi::BuildSettings bs = gmi::BuildSettings::from(samples.manifest);
    bs.variogram.p.fixed = gmi::geostat::VariogramShape::stable(1.5);
    return gmi::build_model(samples, bs, quiet);
  }();
  return m;
}

Service& service() {
  static Service s(model());
  return s;
}

json body_of(const Reply& r) {
  return json::parse(r.body);
}

std::string control_body(const Eigen::VectorXd& c, const std::string& extra = "") {
  json j;
  j["control"] = std::vector<double>(c.data(), c.data() + c.size());
  std::string s = j.dump();
  if (!extra.empty()) s = s.substr(0, s.size() - 1) + "," + extra + "}";
  return s;
}

// The reply is `status` with a JSON error naming `field`.
void expect_error(const Reply& r, int status, const std::string& field) {
  EXPECT_EQ(r.status, status) << r.body;
  ASSERT_EQ(r.content_type, gmi::server::kJsonType);
  const json j = json::parse(r.body);
  ASSERT_TRUE(j.contains("error")) << r.body;
  EXPECT_EQ(j["error"]["field"], field) << r.body;
  EXPECT_FALSE(j["error"]["message"].get<std::string>().empty());
}

TEST(ServerApi, ModelSummaryNamesAxesBoundsAndSamples) {
  const auto& m = *model();
  const Reply r = service().handle("GET", "/api/model", "");
  ASSERT_EQ(r.status, 200);
  const json j = body_of(r);
  EXPECT_EQ(j["samples"], m.samples());
  EXPECT_EQ(j["dimension"], 2);
  EXPECT_EQ(j["axes"], json({"turn", "height"}));
  EXPECT_EQ(j["units"], json({"deg", "cm"}));
  EXPECT_EQ(j["frames"], m.frames());
  EXPECT_DOUBLE_EQ(j["frame_time"].get<double>(), m.frame_time());
  ASSERT_EQ(j["sample_list"].size(), 8u);
  for (int i = 0; i < m.samples(); ++i)
    for (int d = 0; d < 2; ++d)
      EXPECT_DOUBLE_EQ(j["sample_list"][i]["control"][d].get<double>(), m.controls()(i, d));
  EXPECT_DOUBLE_EQ(j["upper"][0].get<double>(), m.upper()[0]);
  EXPECT_EQ(j["skeleton"]["joints"].size(), static_cast<std::size_t>(m.skeleton()->size()));
  EXPECT_EQ(j["skeleton"]["body_root"], m.body_root());
  EXPECT_EQ(j["skeleton"]["up"], "y");
  // p is a number (the model's stable exponent), not its text "1.5".
  ASSERT_TRUE(j["p"].is_number()) << j["p"].dump();
  EXPECT_DOUBLE_EQ(j["p"].get<double>(), 1.5);
  EXPECT_EQ(j["shape"], "stable");
  // HEAD is GET without a body (the HTTP layer drops it).
  EXPECT_EQ(service().handle("HEAD", "/api/model", "").status, 200);
}

// GET /api/model.gmi: the model's file, which loads back as the same model (the page's runtime
// opens it); any other method is refused.
TEST(ServerApi, ModelFileLoadsBackAsTheServedModel) {
  const auto& m = *model();
  const Reply r = service().handle("GET", "/api/model.gmi", "");
  ASSERT_EQ(r.status, 200);
  EXPECT_EQ(r.content_type, "application/octet-stream");
  const auto back = gmi::Model::deserialize(r.body, "api/model.gmi");
  EXPECT_EQ(back->samples(), m.samples());
  EXPECT_EQ(back->frames(), m.frames());
  EXPECT_EQ(back->controls(), m.controls());
  EXPECT_EQ(back->serialize(), m.serialize());
  expect_error(service().handle("POST", "/api/model.gmi", ""), 405, "method");
}

// GET /api/character.glb: the model's character (here the generated body of the reaching
// family's BVH skeleton), a GLB with one skin over every joint, one mesh, no animation; the bytes
// of gmi::model_character (what `gmi character` writes).
TEST(ServerApi, CharacterIsTheModelsSkinnedBody) {
  const auto& m = *model();
  const Reply r = service().handle("GET", "/api/character.glb", "");
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(r.content_type, "model/gltf-binary");
  EXPECT_EQ(r.body, gmi::model_character(m).glb);
  ASSERT_GT(r.body.size(), 12u);
  EXPECT_EQ(r.body.substr(0, 4), "glTF");
  const auto file = gmi::test::scratch("server_character") / "character.glb";
  std::ofstream(file, std::ios::binary) << r.body;
  const gmi::gltf::FileInfo fi = gmi::gltf::info(file);
  EXPECT_EQ(fi.generator, "gmi");
  EXPECT_EQ(fi.meshes, 1);
  ASSERT_EQ(fi.skins, 1);
  EXPECT_EQ(fi.skin_joints[0], m.skeleton()->size());
  EXPECT_TRUE(fi.animations.empty());
  expect_error(service().handle("POST", "/api/character.glb", ""), 405, "method");
}

TEST(ServerApi, SynthesizeAtASampleGivesRhoOneAndOneHotWeights) {
  const auto& m = *model();
  for (int i : {0, 5}) {
    const Eigen::VectorXd c = m.controls().row(i).transpose();
    const Reply r = service().handle("POST", "/api/synthesize", control_body(c));
    ASSERT_EQ(r.status, 200) << r.body;
    const json j = body_of(r);
    EXPECT_NEAR(j["rho"].get<double>(), 1.0, 1e-9) << "sample " << i;
    for (const auto& row : j["weights"]) {
      ASSERT_EQ(row.size(), 8u);
      for (int k = 0; k < 8; ++k) EXPECT_NEAR(row[k].get<double>(), k == i ? 1.0 : 0.0, 1e-4);
    }
    EXPECT_EQ(j["rho_per_frame"].size(), static_cast<std::size_t>(m.frames()));
  }
}

// Issue 24: the page marks the reach target. The reply's target is the point at the control's
// turn and height, at the horizontal distance from the body root's frame-0 position that the hand
// reaches at the measured frame: measured like the end-effector extractor measures (turn from +Z
// toward +X, height up), it gives the control back.
TEST(ServerApi, SynthesizeGivesTheTargetTheControlAsksFor) {
  const auto& m = *model();
  ASSERT_EQ(m.extractor().kind, gmi::ExtractorKind::EndEffector);
  const Eigen::Vector2d c(100, 60);
  const json j = body_of(service().handle("POST", "/api/synthesize", control_body(c)));
  ASSERT_TRUE(j["target"].is_array()) << j["target"].dump();
  const Eigen::Vector3d t(j["target"][0].get<double>(), j["target"][1].get<double>(),
                          j["target"][2].get<double>());
  const int root = m.body_root(), hand = *m.skeleton()->find(m.extractor().joint);
  const int last = j["frames"].get<int>() - 1;
  auto at = [&](int f, int joint) {
    return Eigen::Vector3d(j["positions"][f][3 * joint].get<double>(),
                           j["positions"][f][3 * joint + 1].get<double>(),
                           j["positions"][f][3 * joint + 2].get<double>());
  };
  const Eigen::Vector3d d = t - at(0, root), h = at(last, hand) - at(0, root);
  EXPECT_NEAR(std::atan2(d.x(), d.z()) * 180 / std::numbers::pi, 100, 0.01);
  EXPECT_NEAR(t.y(), 60, 2e-3);
  EXPECT_NEAR(std::hypot(d.x(), d.z()), std::hypot(h.x(), h.z()), 2e-3);
}

TEST(ServerApi, SynthesizePositionsAreTheSynthesizersForwardKinematics) {
  const auto& m = *model();
  const Eigen::Vector2d c(100, 60);
  const Reply r = service().handle("POST", "/api/synthesize", control_body(c));
  ASSERT_EQ(r.status, 200) << r.body;
  const json j = body_of(r);
  gmi::Synthesizer s(model());
  const gmi::Motion motion = s.synthesize(c);
  const Eigen::MatrixXd p = gmi::joint_positions(motion);
  ASSERT_EQ(j["frames"], motion.frames);
  ASSERT_EQ(j["joints"], m.skeleton()->size());
  ASSERT_EQ(j["positions"].size(), static_cast<std::size_t>(motion.frames));
  for (int f = 0; f < motion.frames; f += 7)
    for (Eigen::Index k = 0; k < p.cols(); ++k)
      EXPECT_NEAR(j["positions"][f][k].get<double>(), p(f, k), 5e-4 + 1e-12);
  EXPECT_NEAR(j["rho"].get<double>(), s.reliability(), 1e-12);
  EXPECT_LT(j["rho"].get<double>(), 1.0);
  Eigen::VectorXd b(m.samples());
  s.weights(10, b);
  for (int i = 0; i < m.samples(); ++i)
    EXPECT_NEAR(j["weights"][10][i].get<double>(), b[i], 5e-5 + 1e-12);
  // Output frame -> aligned frame: first and last are aligned frames 0 and T-1.
  EXPECT_EQ(j["aligned_frame"][0], 0);
  EXPECT_EQ(j["aligned_frame"].back(), m.frames() - 1);
  EXPECT_FALSE(j.contains("bvh"));
}

TEST(ServerApi, WeightsAgreeWithSynthesize) {
  const Eigen::Vector2d c(30, 150);
  const json a = body_of(service().handle("POST", "/api/weights", control_body(c)));
  const json b = body_of(service().handle("POST", "/api/synthesize", control_body(c)));
  EXPECT_EQ(a["rho"], b["rho"]);
  EXPECT_EQ(a["weights"], b["weights"]);
  double sum = 0;
  for (const auto& w : a["weights"][0]) sum += w.get<double>();
  EXPECT_NEAR(sum, 1.0, 8 * 5e-5);
}

TEST(ServerApi, BvhOnRequestReadsBack) {
  const Eigen::Vector2d c(150, 120);
  const Reply r = service().handle("POST", "/api/synthesize", control_body(c, "\"bvh\": true"));
  ASSERT_EQ(r.status, 200) << r.body;
  const json j = body_of(r);
  const gmi::bvh::Document doc = gmi::bvh::parse(j["bvh"].get<std::string>(), "reply");
  EXPECT_EQ(doc.frame_count(), j["frames"].get<int>());
  EXPECT_EQ(doc.joints.size(), static_cast<std::size_t>(model()->skeleton()->size()));
}

TEST(ServerApi, ExtrapolationOnlyWhenAskedAndOnlyOneRangeOut) {
  const Eigen::Vector2d near(230, 100);  // 10 deg past the 220 bound: 4.5% of the range
  EXPECT_EQ(service().handle("POST", "/api/weights", control_body(near)).status, 200);
  const Eigen::Vector2d out(330, 100);  // 50% out
  expect_error(service().handle("POST", "/api/weights", control_body(out)), 400, "control");
  const Reply r =
      service().handle("POST", "/api/weights", control_body(out, "\"allow_extrapolation\": true"));
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_NEAR(body_of(r)["excess"].get<double>(), 0.5, 1e-9);
  const Eigen::Vector2d far(1000, 100);
  expect_error(
      service().handle("POST", "/api/weights", control_body(far, "\"allow_extrapolation\": true")),
      400, "control");
}

TEST(ServerApi, EveryBadBodyIsA4xxNamingItsField) {
  Service& s = service();
  for (const char* route : {"/api/synthesize", "/api/weights"}) {
    SCOPED_TRACE(route);
    expect_error(s.handle("POST", route, ""), 400, "body");
    expect_error(s.handle("POST", route, "{\"control\": [120,"), 400, "body");
    expect_error(s.handle("POST", route, "[120, 90]"), 400, "body");
    expect_error(s.handle("POST", route, "\"x\""), 400, "body");
    expect_error(s.handle("POST", route, "{\"control\": [NaN, 90]}"), 400, "body");
    expect_error(s.handle("POST", route, "{\"control\": [1e400, 90]}"), 400, "body");
    expect_error(s.handle("POST", route, "{}"), 400, "control");
    expect_error(s.handle("POST", route, "{\"control\": 120}"), 400, "control");
    expect_error(s.handle("POST", route, "{\"control\": [120]}"), 400, "control");
    expect_error(s.handle("POST", route, "{\"control\": [120, 90, 1]}"), 400, "control");
    expect_error(s.handle("POST", route, "{\"control\": [120, \"90\"]}"), 400, "control[1]");
    expect_error(s.handle("POST", route, "{\"control\": [null, 90]}"), 400, "control[0]");
    expect_error(s.handle("POST", route, "{\"control\": [true, 90]}"), 400, "control[0]");
    expect_error(s.handle("POST", route, "{\"control\": [[1], 90]}"), 400, "control[0]");
    expect_error(s.handle("POST", route, "{\"control\": [120, 90], \"contrl\": 1}"), 400, "contrl");
    expect_error(s.handle("POST", route, "{\"control\": [120, 90], \"allow_extrapolation\": 1}"),
                 400, "allow_extrapolation");
    expect_error(s.handle("POST", route, std::string(gmi::server::limits::kMaxBodyBytes + 1, ' ')),
                 413, "body");
    // Deep nesting inside the size limit: refused, not a stack overflow.
    const std::string deep =
        "{\"control\": " + std::string(30000, '[') + std::string(30000, ']') + "}";
    EXPECT_EQ(s.handle("POST", route, deep).status, 400);
  }
  expect_error(s.handle("POST", "/api/synthesize", "{\"control\": [120, 90], \"bvh\": \"yes\"}"),
               400, "bvh");
}

// Issue 24, item 14: the JSON is the whole body. nlohmann's parser takes a NUL byte for the end
// of its input, so a valid object followed by "\0junk" used to be accepted.
TEST(ServerApi, TheBodyIsOneJsonObjectWithNothingAfterIt) {
  Service& s = service();
  const Eigen::VectorXd c = model()->controls().row(0).transpose();
  const std::string good = control_body(c);
  ASSERT_EQ(s.handle("POST", "/api/weights", good).status, 200);
  using namespace std::string_literals;
  for (const std::string& tail : {"\0junk"s, "\0"s, " \0"s, "\0{}"s, "x"s, "{}"s}) {
    SCOPED_TRACE(::testing::PrintToString(tail));
    const Reply r = s.handle("POST", "/api/weights", good + tail);
    expect_error(r, 400, "body");
    if (r.status == 400) {
      EXPECT_NE(body_of(r)["error"]["message"].get<std::string>().find("byte"), std::string::npos);
    }
  }
  expect_error(s.handle("POST", "/api/weights", "\0"s + good), 400, "body");
  // Whitespace after the object is still fine (JSON allows it).
  EXPECT_EQ(s.handle("POST", "/api/weights", good + " \r\n\t").status, 200);
}

TEST(ServerApi, VariogramOfAFrame) {
  const auto& m = *model();
  const Reply r = service().handle("POST", "/api/variogram", "{\"frame\": 12, \"points\": 5}");
  ASSERT_EQ(r.status, 200) << r.body;
  const json j = body_of(r);
  const auto& fm = m.frame(12);
  const double scale = fm.reliability_sill / fm.reliability_variogram.sill();
  EXPECT_NEAR(j["theta1"].get<double>(), fm.reliability_variogram.theta1 * scale, 1e-15);
  ASSERT_EQ(j["curve"]["gamma"].size(), 5u);
  EXPECT_EQ(j["curve"]["gamma"][0].get<double>(), j["theta0"].get<double>() * 0);  // gamma(0) = 0
  // Non-decreasing, at most the sill.
  for (int k = 1; k < 5; ++k) {
    EXPECT_GE(j["curve"]["gamma"][k].get<double>(), j["curve"]["gamma"][k - 1].get<double>());
    EXPECT_LE(j["curve"]["gamma"][k].get<double>(),
              (j["theta0"].get<double>() + j["theta1"].get<double>()) * (1 + 1e-12));
  }
  EXPECT_EQ(j["theta_over_time"].size(), static_cast<std::size_t>(m.frames()));
  expect_error(service().handle("POST", "/api/variogram", "{}"), 400, "frame");
  expect_error(service().handle("POST", "/api/variogram", "{\"frame\": -1}"), 400, "frame");
  expect_error(
      service().handle("POST", "/api/variogram", "{\"frame\": " + std::to_string(m.frames()) + "}"),
      400, "frame");
  expect_error(service().handle("POST", "/api/variogram", "{\"frame\": 1.5}"), 400, "frame");
  expect_error(service().handle("POST", "/api/variogram", "{\"frame\": \"1\"}"), 400, "frame");
  expect_error(service().handle("POST", "/api/variogram", "{\"frame\": 1, \"points\": 100000}"),
               400, "points");
}

TEST(ServerApi, GridIsTheLibrarysRhoAtEachCell) {
  const Reply r = service().handle("POST", "/api/grid", "{\"nx\": 7, \"ny\": 5}");
  ASSERT_EQ(r.status, 200) << r.body;
  const json j = body_of(r);
  ASSERT_EQ(j["xs"].size(), 7u);
  ASSERT_EQ(j["ys"].size(), 5u);
  ASSERT_EQ(j["rho"].size(), 5u);
  gmi::Synthesizer s(model());
  for (int y = 0; y < 5; ++y) {
    ASSERT_EQ(j["rho"][y].size(), 7u);
    for (int x = 0; x < 7; ++x) {
      s.set_control(Eigen::Vector2d(j["xs"][x].get<double>(), j["ys"][y].get<double>()));
      EXPECT_NEAR(j["rho"][y][x].get<double>(), s.reliability(), 5e-5 + 1e-12) << x << "," << y;
    }
  }
  // Cell centres inside the bounds by default.
  EXPECT_NEAR(j["xs"][0].get<double>(),
              model()->lower()[0] + 0.5 * (model()->upper()[0] - model()->lower()[0]) / 7, 1e-9);
  const Reply z = service().handle("POST", "/api/grid",
                                   "{\"nx\": 3, \"ny\": 3, \"x_min\": -20, \"x_max\": 20}");
  ASSERT_EQ(z.status, 200) << z.body;
  EXPECT_NEAR(body_of(z)["xs"][1].get<double>(), 0.0, 1e-9);
}

TEST(ServerApi, BadGridsAreRefusedBeforeAnyWork) {
  Service& s = service();
  expect_error(s.handle("POST", "/api/grid", "{\"nx\": 1}"), 400, "nx");
  expect_error(s.handle("POST", "/api/grid", "{\"nx\": 100000}"), 400, "nx");
  expect_error(s.handle("POST", "/api/grid", "{\"nx\": 400, \"ny\": 400}"), 400, "nx");
  expect_error(s.handle("POST", "/api/grid", "{\"ny\": 1e12}"), 400, "ny");
  expect_error(s.handle("POST", "/api/grid", "{\"nx\": \"64\"}"), 400, "nx");
  expect_error(s.handle("POST", "/api/grid", "{\"nx\": 10.5}"), 400, "nx");
  expect_error(s.handle("POST", "/api/grid", "{\"axis_x\": 1, \"axis_y\": 1}"), 400, "axis_y");
  expect_error(s.handle("POST", "/api/grid", "{\"axis_x\": 2}"), 400, "axis_x");
  expect_error(s.handle("POST", "/api/grid", "{\"axis_y\": -1}"), 400, "axis_y");
  expect_error(s.handle("POST", "/api/grid", "{\"fixed\": [1, 2, 3]}"), 400, "fixed");
  expect_error(s.handle("POST", "/api/grid", "{\"fixed\": [1, null]}"), 400, "fixed[1]");
  expect_error(s.handle("POST", "/api/grid", "{\"x_min\": 100, \"x_max\": 50}"), 400, "x_max");
  expect_error(s.handle("POST", "/api/grid", "{\"x_min\": -1e9}"), 400, "x_min");
  expect_error(s.handle("POST", "/api/grid", "{\"y_max\": 1e9}"), 400, "y_max");
  expect_error(s.handle("POST", "/api/grid", "{\"y_min\": \"low\"}"), 400, "y_min");
  expect_error(s.handle("POST", "/api/grid", "{\"nxx\": 5}"), 400, "nxx");
}

TEST(ServerApi, RoutingRefusesUnknownRoutesAndMethods) {
  Service& s = service();
  expect_error(s.handle("GET", "/api/nothing", ""), 404, "target");
  expect_error(s.handle("GET", "/api", ""), 404, "target");
  const Reply r = s.handle("GET", "/api/synthesize", "");
  expect_error(r, 405, "method");
  ASSERT_EQ(r.headers.size(), 1u);
  EXPECT_EQ(r.headers[0], (std::pair<std::string, std::string>("Allow", "POST")));
  expect_error(s.handle("DELETE", "/api/model", ""), 405, "method");
  expect_error(s.handle("POST", "/index.html", ""), 405, "method");
  // No page folder given: no static files at all.
  expect_error(s.handle("GET", "/index.html", ""), 404, "target");
  expect_error(s.handle("GET", "/api/model" + std::string(5000, 'x'), ""), 414, "target");
}

TEST(ServerApi, ConcurrentRequestsGetTheSameAnswersAsOneByOne) {
  const std::vector<Eigen::Vector2d> cs = {{10, 10}, {200, 30}, {110, 190}, {60, 120}};
  std::vector<json> expected;
  for (const auto& c : cs)
    expected.push_back(body_of(service().handle("POST", "/api/synthesize", control_body(c))));
  std::vector<std::thread> threads;
  std::vector<int> mismatches(6, 0);
  for (int k = 0; k < 6; ++k)
    threads.emplace_back([&, k] {
      for (int n = 0; n < 8; ++n) {
        const std::size_t i = static_cast<std::size_t>(k + n) % cs.size();
        const json j = body_of(service().handle("POST", "/api/synthesize", control_body(cs[i])));
        if (j != expected[i]) ++mismatches[static_cast<std::size_t>(k)];
      }
    });
  for (auto& t : threads) t.join();
  for (int k = 0; k < 6; ++k) EXPECT_EQ(mismatches[static_cast<std::size_t>(k)], 0) << k;
  EXPECT_LE(service().pool().created(), 7);  // one per concurrent caller at most
}

// A page folder with a file beside it (outside) that no target may reach.
struct PageFolder {
  gmi::test::ScratchDir dir{"server_static"};
  std::filesystem::path page = dir.path / "page";
  PageFolder() {
    std::filesystem::create_directories(page / "sub");
    std::ofstream(page / "index.html") << "<!doctype html><title>gmi</title>";
    std::ofstream(page / "sub" / "app.js") << "export const x = 1;";
    std::ofstream(page / ".hidden") << "hidden";
    std::ofstream(page / "%2e%2e") << "a file with that literal name";
    std::ofstream(dir.path / "secret.txt") << "SECRET";
    std::filesystem::create_symlink(dir.path / "secret.txt", page / "link.txt");
  }
};

TEST(ServerStatic, ServesThePagesFiles) {
  PageFolder f;
  Service s(model(), f.page);
  Reply r = s.handle("GET", "/", "");
  ASSERT_EQ(r.status, 200);
  EXPECT_EQ(r.content_type, "text/html; charset=utf-8");
  EXPECT_EQ(r.body, "<!doctype html><title>gmi</title>");
  r = s.handle("GET", "/sub/app.js?v=2", "");
  ASSERT_EQ(r.status, 200);
  EXPECT_EQ(r.content_type, "application/javascript; charset=utf-8");
  EXPECT_EQ(r.body, "export const x = 1;");
  EXPECT_EQ(s.handle("GET", "/sub/app%2Ejs", "").body, "export const x = 1;");
  EXPECT_EQ(s.handle("GET", "//sub//app.js", "").status, 200);
  // Double encoding decodes once: a literal file name, not a parent folder.
  EXPECT_EQ(s.handle("GET", "/%252e%252e", "").body, "a file with that literal name");
  expect_error(s.handle("GET", "/missing.js", ""), 404, "target");
  expect_error(s.handle("GET", "/sub/", ""), 404, "target");  // no sub/index.html
  expect_error(s.handle("GET", "/.hidden", ""), 404, "target");
}

TEST(ServerStatic, RefusesEveryTraversal) {
  PageFolder f;
  Service s(model(), f.page);
  for (const char* target : {"/../secret.txt",
                             "/../../etc/passwd",
                             "/sub/../../secret.txt",
                             "/./index.html",
                             "/%2e%2e/secret.txt",
                             "/%2E%2E/secret.txt",
                             "/.%2e/secret.txt",
                             "/%2e%2e%2fsecret.txt",
                             "/sub/..%2f..%2fsecret.txt",
                             "/%2e%2e%2f%2e%2e%2fetc%2fpasswd",
                             "/..\\secret.txt",
                             "/%5c..%5csecret.txt",
                             "/sub\\..\\..\\secret.txt",
                             "/index.html%00.js",
                             "/%0a",
                             "/%zz",
                             "/%2",
                             "/%",
                             "../secret.txt",
                             "secret.txt",
                             "http://host/../secret.txt",
                             "",
                             "*"}) {
    SCOPED_TRACE(target);
    const Reply r = s.handle("GET", target, "");
    EXPECT_EQ(r.status, 400) << r.body;
    EXPECT_EQ(r.body.find("SECRET"), std::string::npos);
    EXPECT_EQ(r.body.find("root:"), std::string::npos);
  }
  // A link inside the folder that leads out of it.
  const Reply r = s.handle("GET", "/link.txt", "");
  expect_error(r, 403, "target");
  EXPECT_EQ(r.body.find("SECRET"), std::string::npos);
}

// Issue 24, item 14: a name too long for the file system is a file that is not there (404), not
// a path outside the page's folder (403, which weakly_canonical's ENAMETOOLONG used to give).
TEST(ServerStatic, ANameTooLongForTheFileSystemIsNotFound) {
  PageFolder f;
  Service s(model(), f.page);
  for (const std::string& target :
       {"/" + std::string(300, 'a'), "/sub/" + std::string(1000, 'b') + ".js",
        "/" + std::string(300, 'c') + "/index.html"}) {
    SCOPED_TRACE(target.substr(0, 40));
    expect_error(s.handle("GET", target, ""), 404, "target");
  }
  expect_error(s.handle("GET", "/link.txt", ""), 403, "target");  // still the link's answer
}

// Issue 24, item 10: a damaged model answered /api/synthesize with 200 and every position null. A
// model with a bad parameter does not load (tests/interp/hostile_test.cpp); one whose numbers are
// each in range but whose timing overflows (a timing trend of 1e150) is refused when the service
// is made, before any request: gmi serve never listens with it.
TEST(ServerApi, AModelWhoseTimingOverflowsIsRefusedBeforeServing) {
  using namespace gmi::test;
  const gmi::Model& m = *model();
  const std::string payload = m.serialize().substr(kModelHeaderBytes);
  const LastFrameBytes last = last_frame_bytes(m, payload.size());
  const gmi::FrameModel& f = m.frame(m.frames() - 1);
  const int timing = m.layout().timing();
  std::size_t k = 0;
  while (f.groups[k].first_channel + f.groups[k].channels <= timing) ++k;
  const std::size_t at =
      last.groups[k].trend +
      static_cast<std::size_t>(timing - f.groups[k].first_channel) * (m.dimension() + 1) * 8;
  ASSERT_EQ(double_at(payload, at), f.groups[k].trend(0, timing - f.groups[k].first_channel));
  auto damaged =
      gmi::Model::deserialize(gmi::fuzz::framed_model(with_double(payload, at, 1e150)), "m.gmi");
  EXPECT_THROW(Service{damaged}, gmi::ModelFault);
  // A theta2 of -0 in the last frame's pose group does not even load.
  std::size_t pose = 0;
  while (f.groups[pose].channels == 1) ++pose;
  EXPECT_THROW(
      gmi::Model::deserialize(gmi::fuzz::framed_model(with_double(
                                  payload, last.groups[pose].variogram + kVarioTheta2, -0.0)),
                              "m.gmi"),
      gmi::Error);
}

TEST(ServerStatic, RootMustBeAFolder) {
  EXPECT_THROW(Service(model(), std::filesystem::path("/nonexistent/page")), gmi::Error);
}

}  // namespace
