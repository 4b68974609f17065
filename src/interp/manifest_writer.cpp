#include "gmi/interp/manifest_writer.hpp"

#include <toml++/toml.h>
#include <sstream>

#include "gmi/core/error.hpp"
#include "gmi/core/io.hpp"

namespace gmi {
namespace fs = std::filesystem;

namespace {

toml::array strings(const std::vector<std::string>& v) {
  toml::array a;
  for (const std::string& s : v) a.push_back(s);
  return a;
}
toml::array numbers(const std::vector<double>& v) {
  toml::array a;
  for (double x : v) a.push_back(x);
  return a;
}

// `file` relative to `folder` when it lies there or below, else absolute.
std::string clip_path(const fs::path& file, const fs::path& manifest_path) {
  if (manifest_path.empty()) return file.generic_string();
  const fs::path folder = fs::absolute(manifest_path).parent_path().lexically_normal();
  const fs::path abs = fs::absolute(file).lexically_normal();
  const fs::path rel = abs.lexically_relative(folder);
  if (rel.empty() || *rel.begin() == "..") return abs.generic_string();
  return rel.generic_string();
}

toml::table control_table(const Manifest& m) {
  toml::table t;
  t.insert("axes", strings(m.axes));
  bool any_unit = false;
  for (const std::string& u : m.units) any_unit = any_unit || !u.empty();
  if (any_unit) t.insert("units", strings(m.units));
  if (!m.scales.empty()) t.insert("scales", numbers(m.scales));
  if (!m.declared.empty()) t.insert("declared", strings(m.declared));
  const ExtractorSettings def;
  if (m.extractor.kind != def.kind) t.insert("extractor", std::string(to_string(m.extractor.kind)));
  const bool end_effector = m.extractor.kind == ExtractorKind::EndEffector;
  if (end_effector || m.extractor.joint != def.joint) t.insert("joint", m.extractor.joint);
  if (end_effector || m.extractor.frame != def.frame) t.insert("frame", m.extractor.frame);
  return t;
}

toml::table alignment_table(const AlignmentSettings& a) {
  const AlignmentSettings def;
  toml::table t;
  if (a.window != def.window) t.insert("window", a.window);
  if (a.max_run != def.max_run) t.insert("max_run", a.max_run);
  t.insert("gait", a.gait);
  if (a.foot_left != def.foot_left) t.insert("foot_left", a.foot_left);
  if (a.foot_right != def.foot_right) t.insert("foot_right", a.foot_right);
  if (a.segment_foot != def.segment_foot) t.insert("segment_foot", a.segment_foot);
  if (a.strides != def.strides) t.insert("strides", a.strides);
  if (a.contact_height) t.insert("contact_height", *a.contact_height);
  if (a.contact_speed) t.insert("contact_speed", *a.contact_speed);
  return t;
}

toml::table variogram_table(const VariogramOptions& v) {
  const VariogramOptions def;
  toml::table t;
  if (v.bins != def.bins) t.insert("bins", v.bins);
  if (v.p.fixed) t.insert("p", v.p.name());
  if (v.representative_frame != def.representative_frame)
    t.insert("representative_frame", v.representative_frame);
  if (!v.p_criterion.empty())
    t.insert("p_criterion", v.p_criterion);
  else if (v.p_from_scalar)
    t.insert("p_criterion", "scalar");
  if (v.scalar_kernel != def.scalar_kernel)
    t.insert("kernel", v.scalar_kernel ? "scalar" : "pairwise");
  if (v.pool != def.pool) t.insert("pool", v.pool);
  if (v.nugget != def.nugget) t.insert("nugget", v.nugget);
  if (v.anisotropy != def.anisotropy) t.insert("anisotropy", v.anisotropy);
  if (!v.pose_trend.empty()) t.insert("pose_trend", v.pose_trend);
  return t;
}

// `declared = { axis = value, ... }`, inline.
toml::table declared_table(const std::vector<std::pair<std::string, double>>& values) {
  toml::table t;
  for (const auto& [axis, v] : values) t.insert(axis, v);
  t.is_inline(true);
  return t;
}

toml::table clip_table(const ManifestClip& c, const fs::path& manifest_path) {
  toml::table t;
  t.insert("name", c.name);
  t.insert("file", clip_path(c.file, manifest_path));
  if (c.control) t.insert("control", numbers(*c.control));
  if (c.frames) t.insert("frames", toml::array{c.frames->first, c.frames->second});
  if (!c.keyframes.empty()) {
    toml::array k;
    for (int f : c.keyframes) k.push_back(f);
    t.insert("keyframes", k);
  }
  if (!c.declared.empty()) t.insert("declared", declared_table(c.declared));
  if (!c.animation.empty()) t.insert("animation", c.animation);
  return t;
}

}  // namespace

std::string manifest_text(const Manifest& m, std::string_view comment) {
  toml::table root;
  root.insert("name", m.name);
  root.insert("up", m.up == UpAxis::Z ? "Z" : "Y");
  if (!m.length_unit.empty()) root.insert("length_unit", m.length_unit);
  root.insert("mode", std::string(to_string(m.mode)));
  if (m.root_per_element) root.insert("root_kernel", "per-element");
  if (!m.reference.empty()) root.insert("reference", m.reference);
  root.insert("control", control_table(m));
  root.insert("alignment", alignment_table(m.alignment));
  if (toml::table v = variogram_table(m.variogram); !v.empty()) root.insert("variogram", v);
  toml::array clips;
  for (const ManifestClip& c : m.clips) clips.push_back(clip_table(c, m.path));
  root.insert("clip", std::move(clips));
  if (!m.groups.empty()) {
    toml::array groups;
    for (const ManifestGroup& g : m.groups) {
      toml::table t;
      t.insert("clips", strings(g.clips));
      t.insert("declared", declared_table(g.declared));
      groups.push_back(std::move(t));
    }
    root.insert("group", std::move(groups));
  }

  std::ostringstream o;
  if (!comment.empty()) {
    std::istringstream lines{std::string(comment)};
    for (std::string line; std::getline(lines, line);)
      o << (line.empty() ? "#" : "# " + line) << "\n";
    o << "\n";
  }
  // Basic (double-quoted) strings as in docs/manifest-reference.toml; no indentation of tables.
  constexpr auto flags =
      toml::toml_formatter::default_flags &
      ~(toml::format_flags::indentation | toml::format_flags::allow_literal_strings);
  o << toml::toml_formatter(root, flags) << "\n";
  return o.str();
}

void write_manifest(const Manifest& m, std::string_view comment) {
  if (m.path.empty())
    fail("write_manifest", "manifest '" + m.name + "' has no path", "set Manifest::path");
  write_file_atomic(m.path, manifest_text(m, comment));
}

}  // namespace gmi
