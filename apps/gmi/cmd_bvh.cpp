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

void run_info(const std::string& file, bool as_json, const std::string& up_text) {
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
};

void run_convert(const ConvertArgs& a) {
  check_output_is_not_input(a.out, {a.in}, "output");
  Motion m = load_bvh(a.in);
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
  if (a.fps > 0) m = resample(m, 1.0 / a.fps);
  MotionWriteOptions opt;
  if (!a.rotation_order.empty()) opt.rotation_order = parse_euler_order(a.rotation_order);
  opt.precision = a.precision;
  opt.scale = a.scale;
  save_bvh(m, a.out, opt);
  std::cout << "wrote " << a.out << ": " << m.frames << " frames at " << fmt(m.fps()) << " fps\n";
}

}  // namespace

CLI::Option* add_scale_option(CLI::App* cmd, double& scale) {
  return cmd
      ->add_option("--scale", scale,
                   "multiply every length written (OFFSETs, end sites, position channels; never "
                   "rotations) by F: the output's units. gmi keeps the clips' own units, which "
                   "it does not know (the Bandai clips are in cm: --scale 0.01 writes metres, "
                   "--scale 10 millimetres, --scale 0.3937 inches)")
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
        "bounding box of the motion and how far the root travels.");
    auto file = std::make_shared<std::string>();
    auto as_json = std::make_shared<bool>(false);
    auto up = std::make_shared<std::string>("Y");
    cmd->add_option("file", *file, "BVH file to describe")->required();
    cmd->add_flag("--json", *as_json, "Print one JSON object instead of text (for scripts)");
    cmd->add_option("--up", *up, "Up axis of the file: Y (BVH convention) or Z")
        ->check(CLI::IsMember({"Y", "Z"}))
        ->capture_default_str();
    cmd->footer(
        "Example:\n"
        "  gmi info ../shared/data/mocap/cmu-via-bvh11/131_01.bvh\n"
        "  gmi info walk.bvh --json | jq .frames");
    cmd->callback([file, as_json, up] { run_info(*file, *as_json, *up); });
  }
  {
    auto* cmd = app.add_subcommand(
        "convert",
        "Rewrite a BVH file, optionally in another Euler rotation order, at another\n"
        "frame rate (rotations slerped, positions interpolated linearly) and/or\n"
        "for a range of frames. The output is written atomically.");
    auto a = std::make_shared<ConvertArgs>();
    cmd->add_option("input", a->in, "BVH file to read")->required();
    cmd->add_option("output", a->out, "BVH file to write (replaced atomically)")->required();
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
        "  gmi convert walk.bvh walk_m.bvh --scale 0.01   # centimetres to metres");
    cmd->callback([a] { run_convert(*a); });
  }
}

}  // namespace gmi::cli
