// gmi info (describe a BVH file) and gmi convert (rotation order, frame rate, frame range).
// Parsing, printing and file handling only; the work is in gmi::bvh and gmi::motion.

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>

#include "commands.hpp"
#include "gmi/align/root.hpp"
#include "gmi/core/error.hpp"
#include "gmi/core/io.hpp"
#include "gmi/gltf/gltf.hpp"
#include "gmi/gltf/motion_file.hpp"
#include "gmi/motion/bvh_io.hpp"

namespace gmi::cli {
namespace {

// One finite number > 0, nothing else ("nan", "inf", "2x" and "0" refused): `expected` names it
// in the message, `name` in the help.
CLI::Validator positive_number(std::string expected, std::string name) {
  return CLI::Validator(
      [expected](std::string& v) {
        double x = 0;
        const auto r = std::from_chars(v.data(), v.data() + v.size(), x);
        if (r.ec == std::errc() && r.ptr == v.data() + v.size() && x > 0 && std::isfinite(x))
          return std::string();
        return "expected " + expected + ", got '" + v + "'";
      },
      std::move(name));
}

using json = nlohmann::ordered_json;

struct Summary {
  Eigen::Vector3d box_min{0, 0, 0}, box_max{0, 0, 0};
  int travel_joint = 0;
  double floor_path = 0;                  // path length projected on the floor, file units
  Eigen::Vector3d displacement{0, 0, 0};  // last frame minus first frame, file units
};

Summary summarize(const Motion& m) {
  Summary s;
  const Eigen::MatrixXd p = joint_positions(m);
  const int n = m.joints();
  if (m.frames == 0) return s;
  s.box_min = Eigen::Vector3d::Constant(INFINITY);
  s.box_max = Eigen::Vector3d::Constant(-INFINITY);
  for (int j = 0; j < n; ++j)
    for (int k = 0; k < 3; ++k) {
      s.box_min[k] = std::min(s.box_min[k], p.col(3 * j + k).minCoeff());
      s.box_max[k] = std::max(s.box_max[k], p.col(3 * j + k).maxCoeff());
    }
  s.travel_joint = align::body_root(m);  // the joint whose position is where the body goes
  const Vec3 up = up_vector(m.skeleton->up());
  for (int f = 1; f < m.frames; ++f) {
    Vec3 d = (p.block<1, 3>(f, 3 * s.travel_joint) - p.block<1, 3>(f - 1, 3 * s.travel_joint))
                 .transpose();
    d -= d.dot(up) * up;
    s.floor_path += d.norm();
  }
  s.displacement =
      (p.block<1, 3>(m.frames - 1, 3 * s.travel_joint) - p.block<1, 3>(0, 3 * s.travel_joint))
          .transpose();
  return s;
}

std::string channels_text(const std::vector<bvh::ChannelType>& channels) {
  std::string t;
  for (auto c : channels) {
    if (!t.empty()) t += ' ';
    t += bvh::to_string(c);
  }
  return t;
}

std::string fmt(double v, int digits = 6) {
  std::ostringstream s;
  s.precision(digits);
  s << v;
  return s.str();
}

std::string fmt3(const Eigen::Vector3d& v) {
  return "(" + fmt(v[0]) + ", " + fmt(v[1]) + ", " + fmt(v[2]) + ")";
}

json vec_json(const Eigen::Vector3d& v) {
  return json::array({v[0], v[1], v[2]});
}

// gmi info on a .glb / .gltf: the file's objects and animations, then the chosen animation as
// the motion gmi reads (its joints, frames and travel, in metres, Y up).
void run_info_gltf(const std::string& file, bool as_json, const std::string& animation) {
  const gltf::FileInfo fi = gltf::info(file);
  gltf::ReadOptions ro;
  ro.animation = animation;
  if (animation.empty() && fi.animations.size() > 1) ro.animation = "0";
  std::optional<gltf::Clip> clip;
  if (!fi.animations.empty()) clip = gltf::read(file, ro);
  if (as_json) {
    json j;
    j["file"] = file;
    j["format"] = "glTF 2.0";
    j["generator"] = fi.generator;
    j["nodes"] = fi.nodes;
    j["meshes"] = fi.meshes;
    j["materials"] = fi.materials;
    j["skins"] = json::array();
    for (int n : fi.skin_joints) j["skins"].push_back({{"joints", n}});
    j["animations"] = json::array();
    for (const auto& a : fi.animations)
      j["animations"].push_back({{"name", a.name},
                                 {"channels", a.channels},
                                 {"keys", a.keys},
                                 {"duration", a.duration},
                                 {"uniform_keys", a.uniform},
                                 {"interpolations", a.interpolations}});
    if (clip) {
      const Motion& m = clip->motion;
      const Summary s = summarize(m);
      json mj;
      mj["animation"] = clip->animation;
      mj["joint_count"] = m.joints();
      mj["frames"] = m.frames;
      mj["frame_time"] = m.frame_time;
      mj["fps"] = m.fps();
      mj["bounding_box"] = {{"min", vec_json(s.box_min)}, {"max", vec_json(s.box_max)}};
      mj["root_travel"] = {{"joint", m.skeleton->joint(s.travel_joint).name},
                           {"floor_path_length", s.floor_path},
                           {"displacement", vec_json(s.displacement)}};
      mj["character"] = clip->character != nullptr;
      json joints = json::array();
      for (const auto& sj : m.skeleton->joints())
        joints.push_back({{"name", sj.name},
                          {"parent", sj.parent < 0 ? json(nullptr)
                                                   : json(m.skeleton->joint(sj.parent).name)},
                          {"offset", vec_json(sj.offset)}});
      mj["joints"] = std::move(joints);
      j["motion"] = std::move(mj);
    }
    std::cout << j.dump(2, ' ', false, json::error_handler_t::replace) << "\n";
    return;
  }
  std::cout << "file:        " << file << " (glTF 2.0"
            << (fi.generator.empty() ? "" : ", written by " + printable(fi.generator)) << ")\n"
            << "contents:    " << fi.nodes << " nodes, " << fi.meshes << " meshes, " << fi.skins
            << " skins, " << fi.materials << " materials\n";
  for (std::size_t i = 0; i < fi.skin_joints.size(); ++i)
    std::cout << "skin " << i << ":      " << fi.skin_joints[i] << " joints\n";
  for (std::size_t i = 0; i < fi.animations.size(); ++i) {
    const auto& a = fi.animations[i];
    std::string in;
    for (const auto& x : a.interpolations) in += (in.empty() ? "" : ", ") + x;
    std::cout << "animation " << i << ": '" << printable(a.name) << "', " << a.channels
              << " channels, up to " << a.keys << " keys over " << fmt(a.duration) << " s ("
              << (a.uniform ? "uniform" : "non-uniform") << " keys; " << in << ")\n";
  }
  if (!clip) return;
  const Motion& m = clip->motion;
  const Summary s = summarize(m);
  std::cout << "as read:     animation '" << printable(clip->animation) << "': " << m.joints()
            << " joints, " << m.frames << " frames at " << fmt(m.fps()) << " fps"
            << (clip->character ? ", with its character (skinned mesh)" : "") << "\n"
            << "bounding box of all joints over all frames (metres, Y up):\n"
            << "             min " << fmt3(s.box_min) << "  max " << fmt3(s.box_max) << "\n"
            << "root travel: joint " << m.skeleton->joint(s.travel_joint).name
            << ", path on the floor " << fmt(s.floor_path) << "\n"
            << "hierarchy:\n";
  std::vector<int> depth(static_cast<std::size_t>(m.joints()), 0);
  for (int i = 0; i < m.joints(); ++i) {
    const auto& sj = m.skeleton->joint(i);
    if (sj.parent >= 0) depth[static_cast<std::size_t>(i)] = depth[static_cast<std::size_t>(sj.parent)] + 1;
    std::cout << "  " << std::string(static_cast<std::size_t>(2 * depth[static_cast<std::size_t>(i)]), ' ')
              << sj.name << (sj.has_end_site ? "  (end site)" : "") << "\n";
  }
}

void run_info(const std::string& file, bool as_json, const std::string& up_text,
              const std::string& animation) {
  if (gltf::is_gltf_path(file)) return run_info_gltf(file, as_json, animation);
  const UpAxis up = up_text == "Z" ? UpAxis::Z : UpAxis::Y;
  const bvh::Document doc = bvh::read(file);
  const Motion m = motion_from_bvh(doc, up);
  const Summary s = summarize(m);
  const double duration = m.frames * m.frame_time;
  int end_sites = 0;
  for (const auto& j : doc.joints) end_sites += j.has_end_site ? 1 : 0;
  const std::string travel_name = doc.joints[static_cast<std::size_t>(s.travel_joint)].name;
  const Vec3 upv = up_vector(up);
  const Vec3 floor_disp = s.displacement - s.displacement.dot(upv) * upv;

  if (as_json) {
    json j;
    j["file"] = file;
    j["up"] = up_text;
    j["joint_count"] = doc.joints.size();
    j["end_site_count"] = end_sites;
    j["channel_count"] = doc.channel_count();
    j["frames"] = doc.frame_count();
    j["frame_time"] = doc.frame_time;
    j["fps"] = 1.0 / doc.frame_time;
    j["duration"] = duration;
    j["bounding_box"] = {{"min", vec_json(s.box_min)}, {"max", vec_json(s.box_max)}};
    j["root_travel"] = {{"joint", travel_name},
                        {"floor_path_length", s.floor_path},
                        {"displacement", vec_json(s.displacement)},
                        {"floor_distance", floor_disp.norm()}};
    json joints = json::array();
    for (const auto& bj : doc.joints) {
      json jj{
          {"name", bj.name},
          {"parent", bj.parent < 0 ? json(nullptr)
                                   : json(doc.joints[static_cast<std::size_t>(bj.parent)].name)},
          {"offset", vec_json(bj.offset)},
          {"channels", json::array()}};
      for (auto c : bj.channels) jj["channels"].push_back(std::string(bvh::to_string(c)));
      if (bj.has_end_site) jj["end_site"] = vec_json(bj.end_site);
      joints.push_back(std::move(jj));
    }
    j["joints"] = std::move(joints);
    // Joint names are bytes: invalid UTF-8 is replaced by U+FFFD instead of failing the dump.
    std::cout << j.dump(2, ' ', false, json::error_handler_t::replace) << "\n";
    return;
  }

  std::cout << "file:        " << file << "\n"
            << "joints:      " << doc.joints.size() << " (+ " << end_sites << " end sites), "
            << doc.channel_count() << " channels\n"
            << "frames:      " << doc.frame_count() << " at " << fmt(1.0 / doc.frame_time)
            << " fps (frame time " << fmt(doc.frame_time) << " s), duration " << fmt(duration, 5)
            << " s\n"
            << "bounding box of all joints over all frames (file units, up " << up_text << "):\n"
            << "             min " << fmt3(s.box_min) << "  max " << fmt3(s.box_max) << "  size "
            << fmt3(s.box_max - s.box_min) << "\n"
            << "root travel: joint " << travel_name << ", path on the floor " << fmt(s.floor_path)
            << ", first to last frame " << fmt3(s.displacement) << " (" << fmt(floor_disp.norm())
            << " on the floor)\n"
            << "hierarchy:\n";
  std::vector<int> depth(doc.joints.size(), 0);
  for (std::size_t i = 0; i < doc.joints.size(); ++i) {
    const auto& bj = doc.joints[i];
    if (bj.parent >= 0) depth[i] = depth[static_cast<std::size_t>(bj.parent)] + 1;
    std::cout << "  " << std::string(static_cast<std::size_t>(2 * depth[i]), ' ') << bj.name;
    if (!bj.channels.empty()) std::cout << "  [" << channels_text(bj.channels) << "]";
    if (bj.has_end_site) std::cout << "  (end site)";
    std::cout << "\n";
  }
}

// "A:B" (half-open, 0-based, either side may be empty) -> [first, last); last = -1 means the end.
std::pair<int, int> parse_range(const std::string& text) {
  const auto colon = text.find(':');
  auto num = [&](std::string_view s, int fallback) {
    if (s.empty()) return fallback;
    int v = 0;
    const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    if (r.ec != std::errc() || r.ptr != s.data() + s.size() || v < 0)
      throw CLI::ValidationError("--frames",
                                 "'" + text + "' is not A:B with whole numbers A, B >= 0");
    return v;
  };
  if (colon == std::string::npos)
    throw CLI::ValidationError("--frames", "'" + text + "' is not A:B (e.g. 10:200, 10: or :200)");
  const std::string_view sv(text);
  return {num(sv.substr(0, colon), 0), num(sv.substr(colon + 1), -1)};
}

struct ConvertArgs {
  std::string in, out;
  std::string rotation_order;
  double fps = 0;
  std::string frames;
  int precision = 6;
  double scale = 1.0;
  std::string animation;
};

void run_convert(const ConvertArgs& a) {
  check_output_is_not_input(a.out, {a.in}, "output");
  const bool from_gltf = gltf::is_gltf_path(a.in);
  if (!from_gltf && !a.animation.empty())
    fail("--animation", "applies to a .glb or .gltf input; " + a.in + " is read as BVH");
  std::shared_ptr<const gltf::Character> character;
  Motion m;
  if (from_gltf) {
    gltf::ReadOptions ro;
    ro.animation = a.animation;
    ro.fps = a.fps;  // the keys sampled at the stated rate directly
    gltf::Clip clip = gltf::read(a.in, ro);
    m = std::move(clip.motion);
    character = std::move(clip.character);
  } else {
    m = load_bvh(a.in);
  }
  if (!a.frames.empty()) {
    auto [first, last] = parse_range(a.frames);
    if (last < 0) last = m.frames;
    if (first >= last || last > m.frames)
      fail(a.in,
           "--frames " + a.frames + " selects [" + std::to_string(first) + ", " +
               std::to_string(last) + ") but the file has " + std::to_string(m.frames) + " frames",
           "0 <= A < B <= " + std::to_string(m.frames) + ", B exclusive");
    m = slice(m, first, last);
  }
  if (a.fps > 0 && !from_gltf) m = resample(m, 1.0 / a.fps);
  MotionWriteOptions opt;
  if (!a.rotation_order.empty()) opt.rotation_order = parse_euler_order(a.rotation_order);
  opt.precision = a.precision;
  opt.scale = a.scale;
  // A glTF written from a skinned glTF carries its character (at the lengths it was read in).
  if (character && a.scale != 1.0) character = nullptr;
  save_motion(m, a.out, opt, character);
  std::cout << "wrote " << a.out << ": " << m.frames << " frames at " << fmt(m.fps()) << " fps\n";
}

}  // namespace

CLI::Option* add_scale_option(CLI::App* cmd, double& scale) {
  return cmd
      ->add_option("--scale", scale,
                   "multiply every length written (OFFSETs, end sites, position channels; never "
                   "rotations) by F: the output's units. gmi keeps the clips' own units, which "
                   "it does not know (the Bandai clips are in cm: --scale 0.01 writes metres, "
                   "--scale 10 millimetres, --scale 0.3937 inches). A .glb/.gltf output is metres: F is "
                   "then the metres per unit (0.01 for the Bandai clips)")
      ->check(positive_number("a finite number > 0", "F>0"))
      ->capture_default_str();
}

CLI::Validator seed_check() {
  return CLI::Validator(
      [](std::string& v) {
        std::uint64_t x = 0;
        const auto r = std::from_chars(v.data(), v.data() + v.size(), x);
        if (!v.empty() && r.ec == std::errc() && r.ptr == v.data() + v.size())
          return std::string();
        return "expected a whole number from 0 to 18446744073709551615 (2^64 - 1), got '" + v +
               "'";
      },
      "SEED");
}

void register_info_convert(CLI::App& app) {
  {
    auto* cmd = app.add_subcommand(
        "info",
        "Describe a BVH file: joint tree, channels, frames, frame rate, duration,\n"
        "bounding box of the motion and how far the root travels. On a .glb or .gltf file:\n"
        "its nodes, meshes, skins and animations, then the animation as gmi reads it\n"
        "(docs/gltf.md).");
    auto file = std::make_shared<std::string>();
    auto as_json = std::make_shared<bool>(false);
    auto up = std::make_shared<std::string>("Y");
    auto animation = std::make_shared<std::string>();
    cmd->add_option("file", *file, "BVH, .glb or .gltf file to describe")->required();
    cmd->add_option("--animation", *animation,
                    "glTF: the animation to read, by name or index (default: the only one, or 0)");
    cmd->add_flag("--json", *as_json, "Print one JSON object instead of text (for scripts)");
    cmd->add_option("--up", *up, "Up axis of the file: Y (BVH convention) or Z")
        ->check(CLI::IsMember({"Y", "Z"}))
        ->capture_default_str();
    cmd->footer(
        "Example:\n"
        "  gmi info ../shared/data/mocap/cmu-via-bvh11/131_01.bvh\n"
        "  gmi info walk.bvh --json | jq .frames\n"
        "  gmi info tests/data/gltf/blender_armature.glb");
    cmd->callback([file, as_json, up, animation] { run_info(*file, *as_json, *up, *animation); });
  }
  {
    auto* cmd = app.add_subcommand(
        "convert",
        "Rewrite a BVH file, optionally in another Euler rotation order, at another\n"
        "frame rate (rotations slerped, positions interpolated linearly) and/or\n"
        "for a range of frames. The output is written atomically.\n"
        "glTF 2.0 both ways, by the extensions (.glb, .gltf; docs/gltf.md): a glTF input's\n"
        "animation is read in metres and Y up (sampled at its keys' rate, or --fps); a glTF\n"
        "output is in metres, so --scale gives the metres per unit of a BVH input (0.01 for\n"
        "centimetres), and a BVH output from glTF takes --scale 100 for centimetres.");
    auto a = std::make_shared<ConvertArgs>();
    cmd->add_option("input", a->in, "BVH, .glb or .gltf file to read")->required();
    cmd->add_option("output", a->out, "BVH, .glb or .gltf file to write (replaced atomically)")
        ->required();
    cmd->add_option("--animation", a->animation,
                    "glTF input: the animation to read, by name or index (default: the only one)");
    cmd->add_option(
           "--rotation-order", a->rotation_order,
           "Euler order of every rotated joint in the output (default: the input's own, per joint)")
        ->check(CLI::IsMember({"XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"}));
    cmd->add_option("--fps", a->fps,
                    "Output frame rate in frames per second (default: the input's)")
        ->check(positive_number("a positive number of frames per second", "FPS>0"));
    cmd->add_option(
        "--frames", a->frames,
        "Frames A:B of the input to keep, 0-based, B exclusive; A: or :B for open ends.\n"
        "Applied before --fps.");
    cmd->add_option("--precision", a->precision, "Significant digits of every number written")
        ->check(CLI::Range(1, 17))
        ->capture_default_str();
    add_scale_option(cmd, a->scale);
    cmd->footer(
        "Example:\n"
        "  gmi convert 131_01.bvh out.bvh --rotation-order ZXY --fps 30 --frames 100:400\n"
        "  gmi convert walk.bvh walk_m.bvh --scale 0.01   # centimetres to metres\n"
        "  gmi convert walk.bvh walk.glb --scale 0.01     # cm BVH to glTF (metres)\n"
        "  gmi convert walk.glb walk.bvh --scale 100      # and back, in cm");
    cmd->callback([a] { run_convert(*a); });
  }
}

}  // namespace gmi::cli
