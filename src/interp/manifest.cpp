#include "gmi/interp/manifest.hpp"

#include <toml++/toml.h>

#include <fnmatch.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <set>
#include <sstream>

#include "gmi/core/error.hpp"
#include "gmi/core/io.hpp"
#include "gmi/core/limits.hpp"
#include "gmi/gltf/gltf.hpp"

namespace gmi {

std::shared_ptr<const gltf::Character> samples_character(const Manifest& m) {
  for (const auto& c : m.clips) {
    if (!gltf::is_gltf_path(c.file)) continue;
    try {
      gltf::ReadOptions ro;
      ro.animation = c.animation;
      ro.scale = units_per_metre(m.length_unit);
      ro.up = m.up;
      if (auto clip = gltf::read(c.file, ro); clip.character) return clip.character;
    } catch (const Error&) {
    }
  }
  return nullptr;
}

double units_per_metre(const std::string& u) {
  if (u == "cm") return 100;
  if (u == "mm") return 1000;
  if (u == "in") return 1 / 0.0254;
  if (u == "ft") return 1 / 0.3048;
  return 1;
}
namespace fs = std::filesystem;

namespace {
// Largest pose-distance window and gait window the manifest accepts (frames, strides).
constexpr long kMaxWindow = 999;
constexpr long kMaxStrides = 1000;
}  // namespace

namespace {

// Reads typed values out of a toml table, with errors that name file:line and the key. Whole
// numbers are range-checked before they are narrowed; strings may not hold NUL bytes (a file name
// "a.bvh\0.txt" would silently open "a.bvh").
class Reader {
 public:
  Reader(const fs::path& file) : file_(file.empty() ? std::string("<manifest>") : file.string()) {}

  std::string where(const toml::node& n) const { return at(file_, n.source().begin.line); }
  std::string where(const toml::table& t, const std::string& key) const {
    if (auto* n = t.get(key)) return where(*n);
    return at(file_, t.source().begin.line);
  }

  void only_keys(const toml::table& t, const std::set<std::string>& allowed,
                 const std::string& section) const {
    for (auto&& [k, v] : t) {
      std::string key(k.str());
      if (!allowed.count(key)) {
        std::string list;
        for (auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail(where(v), "unknown key '" + printable(key) + "' in " + section, "known keys: " + list);
      }
    }
  }

  std::optional<std::string> string(const toml::table& t, const std::string& key) const {
    auto* n = t.get(key);
    if (!n) return std::nullopt;
    if (auto s = n->value<std::string>()) return no_nul(*n, key, *s);
    fail(where(*n), "'" + key + "' must be a string");
  }
  // A finite number (integer or floating point).
  std::optional<double> number(const toml::table& t, const std::string& key) const {
    auto* n = t.get(key);
    if (!n) return std::nullopt;
    if (!(n->is_integer() || n->is_floating_point()))
      fail(where(*n), "'" + key + "' must be a number");
    const double v = *n->value<double>();
    if (!std::isfinite(v)) fail(where(*n), "'" + key + "' must be a finite number, not nan or inf");
    return v;
  }
  // A number > 0; `fallback` when the key is absent.
  double positive(const toml::table& t, const std::string& key, double fallback) const {
    const double v = number(t, key).value_or(fallback);
    if (!(v > 0)) fail(where(t, key), "'" + key + "' must be > 0");
    return v;
  }
  // A whole number in [lo, hi]; `fallback` when the key is absent.
  int integer(const toml::table& t, const std::string& key, long lo, long hi, int fallback) const {
    auto* n = t.get(key);
    if (!n) return fallback;
    return whole(*n, "'" + key + "'", lo, hi);
  }
  // One TOML integer in [lo, hi] (`what` names it in messages).
  int whole(const toml::node& n, const std::string& what, long lo, long hi) const {
    if (!n.is_integer()) fail(where(n), what + " must be a whole number");
    const std::int64_t v = *n.value<std::int64_t>();
    if (v < lo || v > hi)
      fail(where(n), what + " = " + std::to_string(v) + " is out of range",
           "use a whole number from " + std::to_string(lo) + " to " + std::to_string(hi));
    return static_cast<int>(v);
  }
  std::optional<bool> boolean(const toml::table& t, const std::string& key) const {
    auto* n = t.get(key);
    if (!n) return std::nullopt;
    if (n->is_boolean()) return n->value<bool>();
    fail(where(*n), "'" + key + "' must be true or false");
  }
  std::optional<std::vector<double>> numbers(const toml::table& t, const std::string& key) const {
    auto* n = t.get(key);
    if (!n) return std::nullopt;
    auto* a = n->as_array();
    if (!a) fail(where(*n), "'" + key + "' must be an array of numbers");
    std::vector<double> out;
    for (auto& e : *a) {
      if (!(e.is_integer() || e.is_floating_point()))
        fail(where(e), "'" + key + "' must hold only numbers");
      double v = *e.value<double>();
      if (!std::isfinite(v)) fail(where(e), "'" + key + "' holds a non-finite number");
      out.push_back(v);
    }
    return out;
  }
  std::optional<std::vector<std::string>> strings(const toml::table& t,
                                                  const std::string& key) const {
    auto* n = t.get(key);
    if (!n) return std::nullopt;
    auto* a = n->as_array();
    if (!a) fail(where(*n), "'" + key + "' must be an array of strings");
    std::vector<std::string> out;
    for (auto& e : *a) {
      auto s = e.value<std::string>();
      if (!s) fail(where(e), "'" + key + "' must hold only strings");
      out.push_back(no_nul(e, key, *s));
    }
    return out;
  }
  const toml::table* table(const toml::table& t, const std::string& key) const {
    auto* n = t.get(key);
    if (!n) return nullptr;
    if (auto* tt = n->as_table()) return tt;
    fail(where(*n), "'" + key + "' must be a table ([" + key + "])");
  }

  const std::string& file() const { return file_; }

 private:
  const std::string& no_nul(const toml::node& n, const std::string& key,
                            const std::string& s) const {
    if (s.find('\0') != std::string::npos)
      fail(where(n), "'" + key + "' holds a NUL byte (\\u0000)", "remove it");
    return s;
  }

  std::string file_;
};

// The top-level keys: name, up, mode, root_kernel, reference.
void read_top_level(const Reader& r, const toml::table& root, const fs::path& source, Manifest& m) {
  m.name = r.string(root, "name").value_or(source.empty() ? "family" : source.stem().string());
  if (auto up = r.string(root, "up")) {
    if (*up == "Y" || *up == "y")
      m.up = UpAxis::Y;
    else if (*up == "Z" || *up == "z")
      m.up = UpAxis::Z;
    else
      fail(r.where(root, "up"), "'up' must be \"Y\" or \"Z\", not \"" + *up + "\"");
  }
  if (auto unit = r.string(root, "length_unit")) {
    if (*unit != "m" && *unit != "cm" && *unit != "mm" && *unit != "in" && *unit != "ft")
      fail(r.where(root, "length_unit"),
           "'length_unit' must be \"m\", \"cm\", \"mm\", \"in\" or \"ft\", not \"" + *unit + "\"");
    m.length_unit = *unit;
  }
  if (auto mode = r.string(root, "mode")) {
    auto parsed = parse_mode(*mode);
    if (!parsed)
      fail(r.where(root, "mode"), "unknown mode \"" + *mode + "\"",
           "use \"per-pose\", \"per-element\", \"rbf\", \"trend\" or \"blend-space\"");
    m.mode = *parsed;
  }
  if (auto rk = r.string(root, "root_kernel")) {
    if (*rk != "pose" && *rk != "per-element")
      fail(r.where(root, "root_kernel"), "'root_kernel' must be \"pose\" or \"per-element\"");
    m.root_per_element = *rk == "per-element";
  }
  m.reference = r.string(root, "reference").value_or("");
}

// [control] declared: the axes given per clip or per [[group]] instead of measured; they must be
// the last axes of 'axes', in order.
void read_declared_axes(const Reader& r, const toml::table& control, Manifest& m) {
  auto declared = r.strings(control, "declared");
  if (!declared) return;
  const std::string where = r.where(control, "declared");
  std::set<std::string> seen;
  for (const std::string& d : *declared) {
    if (std::find(m.axes.begin(), m.axes.end(), d) == m.axes.end())
      fail(where, "declared axis '" + printable(d) + "' is not one of 'axes'",
           "list it in [control] axes too (the declared axes come last)");
    if (!seen.insert(d).second) fail(where, "declared axis '" + printable(d) + "' is listed twice");
  }
  const std::size_t k = declared->size(), D = m.axes.size();
  if (!std::equal(declared->begin(), declared->end(), m.axes.begin() + static_cast<long>(D - k)))
    fail(where, "the declared axes must be the last " + std::to_string(k) + " of 'axes', in order",
         "put the measured axes first, e.g. axes = [\"forward\", \"left\", \"energy\"] with "
         "declared = [\"energy\"]");
  m.declared = *declared;
}

// A `declared = { axis = value, ... }` table of a [[clip]] or [[group]] (`what` names it).
std::vector<std::pair<std::string, double>> read_declared_values(const Reader& r,
                                                                 const toml::node& node,
                                                                 const Manifest& m,
                                                                 const std::string& what) {
  auto* t = node.as_table();
  if (!t)
    fail(r.where(node), what + ": 'declared' must be a table of axis = number",
         "e.g. declared = { energy = 0.5 }");
  std::vector<std::pair<std::string, double>> out;
  for (auto&& [k, v] : *t) {
    const std::string key(k.str());
    if (std::find(m.declared.begin(), m.declared.end(), key) == m.declared.end())
      fail(
          r.where(v), what + ": '" + printable(key) + "' is not a declared axis",
          m.declared.empty() ? std::string("list it in [control] declared")
                             : "declared axes: " + [&] {
                                 std::string list;
                                 for (const auto& d : m.declared)
                                   list += (list.empty() ? "" : ", ") + d;
                                 return list;
                               }());
    if (!(v.is_integer() || v.is_floating_point()))
      fail(r.where(v), what + ": declared '" + key + "' must be a number");
    const double x = *v.value<double>();
    if (!std::isfinite(x))
      fail(r.where(v), what + ": declared '" + key + "' must be a finite number, not nan or inf");
    out.emplace_back(key, x);
  }
  return out;
}

// [control]: axes, units, scales, extractor, joint, frame.
void read_control(const Reader& r, const toml::table& root, Manifest& m) {
  const toml::table* control = r.table(root, "control");
  if (!control) fail(at(r.file(), 1), "missing [control] table", "it must list the axes");
  r.only_keys(*control, {"axes", "units", "scales", "extractor", "joint", "frame", "declared"},
              "[control]");
  auto axes = r.strings(*control, "axes");
  if (!axes || axes->empty())
    fail(r.where(*control, "axes"), "[control] needs 'axes', a non-empty list of axis names");
  m.axes = *axes;
  m.units = r.strings(*control, "units").value_or(std::vector<std::string>(m.axes.size()));
  if (m.units.size() != m.axes.size())
    fail(r.where(*control, "units"), "'units' has " + std::to_string(m.units.size()) +
                                         " entries but 'axes' has " +
                                         std::to_string(m.axes.size()));
  m.scales = r.numbers(*control, "scales").value_or(std::vector<double>{});
  if (!m.scales.empty() && m.scales.size() != m.axes.size())
    fail(r.where(*control, "scales"),
         "'scales' has " + std::to_string(m.scales.size()) + " entries but 'axes' has " +
             std::to_string(m.axes.size()),
         "give one scale per axis, or leave it out to use standard deviations");
  for (double s : m.scales)
    if (!(s > 0)) fail(r.where(*control, "scales"), "every scale must be > 0");
  if (auto ex = r.string(*control, "extractor")) {
    auto k = parse_extractor(*ex);
    if (!k)
      fail(r.where(*control, "extractor"), "unknown extractor \"" + *ex + "\"",
           "use explicit, end-effector, root-displacement, heading-change or mean-speed");
    m.extractor.kind = *k;
  }
  m.extractor.joint = r.string(*control, "joint").value_or("");
  m.extractor.frame = r.integer(*control, "frame", -1, limits::kMaxFrames - 1, -1);
  if (m.extractor.kind == ExtractorKind::EndEffector && m.extractor.joint.empty())
    fail(r.where(*control, "extractor"), "the end-effector extractor needs 'joint'");
  read_declared_axes(r, *control, m);
  if (m.extractor.kind != ExtractorKind::Explicit && m.extractor.dimension() != m.measured()) {
    const std::string measures = "extractor \"" + std::string(to_string(m.extractor.kind)) +
                                 "\" measures " + std::to_string(m.extractor.dimension()) +
                                 " value(s) but 'axes' has " + std::to_string(m.axes.size());
    if (m.declared.empty())
      fail(r.where(*control, "extractor"), measures,
           m.extractor.dimension() < m.dimension()
               ? "list the axes it does not measure, the last ones, in [control] declared "
                 "(their values per [[clip]] or [[group]])"
               : "");
    fail(r.where(*control, "declared"),
         measures + ", " + std::to_string(m.declared.size()) + " of them declared",
         "the extractor measures the first " + std::to_string(m.extractor.dimension()) +
             " axes; declare exactly the axes after them");
  }
}

// [alignment]: DTW and gait settings.
void read_alignment(const Reader& r, const toml::table& root, AlignmentSettings& a) {
  const toml::table* al = r.table(root, "alignment");
  if (!al) return;
  r.only_keys(*al,
              {"window", "max_run", "gait", "foot_left", "foot_right", "segment_foot", "strides",
               "contact_height", "contact_speed"},
              "[alignment]");
  a.window = r.integer(*al, "window", 1, kMaxWindow, a.window);
  if (a.window % 2 == 0) fail(r.where(*al, "window"), "'window' must be an odd number >= 1");
  a.max_run = r.integer(*al, "max_run", 1, limits::kMaxRun, a.max_run);
  a.gait = r.boolean(*al, "gait").value_or(a.gait);
  a.foot_left = r.string(*al, "foot_left").value_or("");
  a.foot_right = r.string(*al, "foot_right").value_or("");
  a.segment_foot = r.string(*al, "segment_foot").value_or(a.segment_foot);
  if (a.segment_foot != "left" && a.segment_foot != "right")
    fail(r.where(*al, "segment_foot"), "'segment_foot' must be \"left\" or \"right\"");
  a.strides = r.integer(*al, "strides", 1, kMaxStrides, a.strides);
  if (al->get("contact_height")) a.contact_height = r.positive(*al, "contact_height", 0);
  if (al->get("contact_speed")) a.contact_speed = r.positive(*al, "contact_speed", 0);
}

// [variogram]: bins, p, representative_frame, p_criterion, kernel, pool, nugget, anisotropy.
void read_variogram(const Reader& r, const toml::table& root, VariogramOptions& v,
                    std::vector<std::string>& warnings) {
  const toml::table* vg = r.table(root, "variogram");
  if (!vg) return;
  r.only_keys(*vg,
              {"bins", "p", "representative_frame", "p_criterion", "kernel", "pool", "nugget",
               "anisotropy", "pose_trend"},
              "[variogram]");
  v.bins = r.integer(*vg, "bins", 2, limits::kMaxBins, v.bins);
  if (auto* pn = vg->get("p")) {
    // A string ("auto", "sph", "1.5") or a number (1.5), read by the one parser of the exponent.
    std::string text;
    if (auto str = pn->value<std::string>()) {
      text = *str;
    } else if (pn->is_integer() || pn->is_floating_point()) {
      std::ostringstream os;
      os.precision(17);
      os << *pn->value<double>();
      text = os.str();
    } else {
      fail(r.where(*pn), "'p' must be \"auto\", \"sph\" or a number in (0, 2]");
    }
    v.p = geostat::ShapeChoice::parse(text, r.where(*pn) + ": 'p'");
  }
  v.representative_frame = r.integer(*vg, "representative_frame", -1, limits::kMaxFrames - 1, -1);
  if (auto pc = r.string(*vg, "p_criterion")) {
    if (*pc != "constraint" && *pc != "positions" && *pc != "pose-channels" && *pc != "scalar")
      fail(r.where(*vg, "p_criterion"),
           "'p_criterion' must be \"constraint\", \"positions\", \"pose-channels\" or \"scalar\"");
    v.p_criterion = *pc;
    v.p_from_scalar = *pc == "scalar";
  }
  if (auto k = r.string(*vg, "kernel")) {
    if (*k != "pairwise" && *k != "scalar")
      fail(r.where(*vg, "kernel"), "'kernel' must be \"pairwise\" or \"scalar\"");
    v.scalar_kernel = *k == "scalar";
  }
  v.pool = r.integer(*vg, "pool", 0, 100, v.pool);
  if (auto n = vg->get("nugget")) {
    if (!n->is_boolean()) fail(r.where(*n), "'nugget' must be true or false");
    v.nugget = *n->value<bool>();
  }
  if (auto a = vg->get("anisotropy")) {
    if (!a->is_boolean()) fail(r.where(*a), "'anisotropy' must be true or false");
    v.anisotropy = *a->value<bool>();
  }
  if (auto pt = r.string(*vg, "pose_trend")) {
    if (*pt != "two-step" && *pt != "constant" && *pt != "auto")
      fail(r.where(*vg, "pose_trend"),
           "'pose_trend' must be \"two-step\", \"constant\" or \"auto\"");
    v.pose_trend = *pt == "two-step" ? "" : *pt;
  }
  if (v.scalar_kernel) {
    if (v.anisotropy)
      warnings.push_back(r.where(*vg, "anisotropy") +
                           ": 'anisotropy' has no effect with kernel = \"scalar\" (it chooses "
                           "the pairwise kernel's axis scales)");
    if (vg->get("pose_trend"))
      warnings.push_back(r.where(*vg, "pose_trend") +
                           ": 'pose_trend' has no effect with kernel = \"scalar\" (it is the "
                           "pairwise kernel's trend of the pose channels)");
  }
}

// One [[clip]]: name, file, control, frames.
ManifestClip read_clip(const Reader& r, const toml::node& node, const fs::path& folder,
                       const Manifest& m, std::set<std::string>& names) {
  auto* t = node.as_table();
  if (!t) fail(r.where(node), "each [[clip]] must be a table");
  r.only_keys(*t, {"name", "file", "control", "frames", "keyframes", "declared", "animation"},
              "[[clip]]");
  ManifestClip c;
  c.line = static_cast<int>(t->source().begin.line);
  auto file = r.string(*t, "file");
  if (!file || file->empty()) fail(r.where(node), "[[clip]] without 'file'");
  c.file = fs::path(*file).is_absolute() ? fs::path(*file) : folder / *file;
  c.name = r.string(*t, "name").value_or(fs::path(*file).stem().string());
  if (auto* an = t->get("animation")) {
    if (auto name = an->value<std::string>())
      c.animation = *name;
    else if (auto index = an->value<std::int64_t>(); index && *index >= 0 && *index < 1000000)
      c.animation = std::to_string(*index);
    else
      fail(r.where(*an), "clip '" + c.name + "': 'animation' must be a name (string) or an index >= 0");
    if (!gltf::is_gltf_path(c.file))
      fail(r.where(*an), "clip '" + c.name + "': 'animation' applies to a .glb or .gltf file");
  }
  if (!names.insert(c.name).second) fail(r.where(node), "duplicate clip name '" + c.name + "'");
  if (auto ctl = r.numbers(*t, "control")) {
    if (ctl->size() != m.axes.size())
      fail(r.where(*t, "control"), "clip '" + c.name + "': 'control' has " +
                                       std::to_string(ctl->size()) + " values but there are " +
                                       std::to_string(m.axes.size()) + " axes");
    c.control = *ctl;
  } else if (m.extractor.kind == ExtractorKind::Explicit && m.measured() > 0) {
    fail(r.where(node), "clip '" + c.name + "' has no 'control'",
         "give control = [...] or set [control] extractor to measure it");
  }
  if (auto* dn = t->get("declared")) {
    c.declared = read_declared_values(r, *dn, m, "clip '" + c.name + "'");
    if (c.control)
      fail(r.where(*dn), "clip '" + c.name + "' gives both 'control' (every axis) and 'declared'",
           "drop one of them");
  }
  if (auto* fr = t->get("frames")) {
    const std::string what = "clip '" + c.name + "': 'frames'";
    auto* a = fr->as_array();
    if (!a) fail(r.where(*fr), what + " must be [first, last), two whole numbers");
    if (!a->empty()) {
      if (a->size() != 2)
        fail(r.where(*fr), what + " must be [first, last) with 0 <= first < last");
      const int first = r.whole(*a->get(0), what + " first", 0, limits::kMaxFrames - 1);
      const int last = r.whole(*a->get(1), what + " last", 1, limits::kMaxFrames);
      if (last <= first) fail(r.where(*fr), what + " must be [first, last) with 0 <= first < last");
      c.frames = std::make_pair(first, last);
    }
  }
  if (auto* kf = t->get("keyframes")) {
    const std::string what = "clip '" + c.name + "': 'keyframes'";
    auto* a = kf->as_array();
    if (!a) fail(r.where(*kf), what + " must be an array of whole frame numbers");
    if (!a->empty() && m.alignment.gait)
      fail(r.where(*kf), what + " cannot be used with [alignment] gait = true",
           "gait windows are aligned through their foot contacts; drop 'keyframes' or gait");
    for (std::size_t k = 0; k < a->size(); ++k) {
      const int f = r.whole(*a->get(k), what + " element", 0, limits::kMaxFrames - 1);
      if (!c.keyframes.empty() && f <= c.keyframes.back())
        fail(r.where(*a->get(k)), what + " must be strictly increasing",
             "list the clip's keyframes in time order, each once");
      if (c.frames && (f < c.frames->first || f >= c.frames->second))
        fail(r.where(*a->get(k)), what + " frame " + std::to_string(f) + " is outside 'frames' [" +
                                      std::to_string(c.frames->first) + ", " +
                                      std::to_string(c.frames->second) + ")");
      c.keyframes.push_back(f);
    }
  }
  return c;
}

// [[clip]] array: every clip, paths resolved against the manifest's folder.
void read_clips(const Reader& r, const toml::table& root, const fs::path& source, Manifest& m) {
  auto* clips_node = root.get("clip");
  if (!clips_node) fail(at(r.file(), 1), "no [[clip]] entries", "list one [[clip]] per sample");
  auto* clips = clips_node->as_array();
  if (!clips) fail(r.where(*clips_node), "'clip' must be an array of tables ([[clip]])");
  if (static_cast<long>(clips->size()) > limits::kMaxSamples)
    fail(r.where(*clips_node),
         std::to_string(clips->size()) + " clips; gmi builds models of at most " +
             std::to_string(limits::kMaxSamples) + " samples",
         "reduce the samples");
  const fs::path folder = source.empty() ? fs::current_path() : fs::absolute(source).parent_path();
  std::set<std::string> names;
  for (auto& node : *clips) m.clips.push_back(read_clip(r, node, folder, m, names));
  for (std::size_t i = 1; i < m.clips.size(); ++i)
    if (m.clips[i].keyframes.size() != m.clips[0].keyframes.size())
      fail(at(r.file(), m.clips[i].line),
           "clip '" + m.clips[i].name + "' has " + std::to_string(m.clips[i].keyframes.size()) +
               " keyframes, clip '" + m.clips[0].name + "' has " +
               std::to_string(m.clips[0].keyframes.size()),
           "give every clip the same number of keyframes (they are matched by rank), or none");
  if (!m.reference.empty() && !names.count(m.reference))
    fail(r.where(root, "reference"), "reference clip '" + m.reference + "' is not a [[clip]] name");
}

// [[group]] array: declared values for every clip whose name matches one of its patterns.
void read_groups(const Reader& r, const toml::table& root, Manifest& m) {
  auto* groups_node = root.get("group");
  if (!groups_node) return;
  auto* groups = groups_node->as_array();
  if (!groups) fail(r.where(*groups_node), "'group' must be an array of tables ([[group]])");
  for (auto& node : *groups) {
    auto* t = node.as_table();
    if (!t) fail(r.where(node), "each [[group]] must be a table");
    r.only_keys(*t, {"clips", "declared"}, "[[group]]");
    ManifestGroup g;
    g.line = static_cast<int>(t->source().begin.line);
    if (m.declared.empty())
      fail(r.where(node), "[[group]] without declared axes",
           "list the axes that groups give in [control] declared");
    auto* cn = t->get("clips");
    if (!cn) fail(r.where(node), "[[group]] without 'clips'", "clips = [\"name or pattern\", ...]");
    if (auto one = cn->value<std::string>()) {
      g.clips.push_back(*one);
    } else {
      auto many = r.strings(*t, "clips");
      g.clips = *many;
    }
    if (g.clips.empty()) fail(r.where(*cn), "[[group]] 'clips' is empty");
    for (const std::string& pattern : g.clips) {
      bool any = false;
      for (const ManifestClip& c : m.clips)
        any = any || fnmatch(pattern.c_str(), c.name.c_str(), 0) == 0;
      if (!any)
        fail(r.where(*cn), "[[group]] clips pattern '" + printable(pattern) + "' matches no clip",
             "patterns match [[clip]] names (default: the file's stem) with *, ? and [...]");
    }
    auto* dn = t->get("declared");
    if (!dn) fail(r.where(node), "[[group]] without 'declared'", "e.g. declared = { energy = 0 }");
    g.declared = read_declared_values(r, *dn, m, "[[group]]");
    if (g.declared.empty()) fail(r.where(*dn), "[[group]] 'declared' is empty");
    m.groups.push_back(std::move(g));
  }
}

// Every clip without `control` gets one value per declared axis: its own, else its one matching
// [[group]]'s; a clip with `control` gets none from a group.
void resolve_declared(const Reader& r, Manifest& m) {
  for (ManifestClip& c : m.clips) {
    const std::string where = at(r.file(), c.line);
    for (const std::string& axis : m.declared) {
      std::optional<double> value;
      for (const auto& [k, v] : c.declared)
        if (k == axis) value = v;
      const ManifestGroup* from = nullptr;
      for (const ManifestGroup& g : m.groups) {
        bool matches = false;
        for (const std::string& pattern : g.clips)
          matches = matches || fnmatch(pattern.c_str(), c.name.c_str(), 0) == 0;
        if (!matches) continue;
        bool gives = false;
        for (const auto& [k, v] : g.declared) gives = gives || k == axis;
        if (!gives) continue;
        if (c.control)
          fail(where,
               "clip '" + c.name + "' gives 'control' (every axis), and the [[group]] at " +
                   at(r.file(), g.line) + " declares '" + axis + "' for it",
               "give the clip one of them: drop its 'control' or keep it out of the group");
        if (from && !value)
          fail(where,
               "clip '" + c.name + "' gets declared '" + axis + "' from two [[group]]s, " +
                   at(r.file(), from->line) + " and " + at(r.file(), g.line),
               "make the groups' patterns disjoint, or give the clip its own declared value");
        if (!from) from = &g;
      }
      if (c.control) continue;
      if (!value && from)
        for (const auto& [k, v] : from->declared)
          if (k == axis) value = v;
      if (!value)
        fail(where, "clip '" + c.name + "' has no value for declared axis '" + axis + "'",
             "give it declared = { " + axis + " = ... } or a [[group]] whose clips match it");
      c.declared_values.push_back(*value);
    }
  }
}

}  // namespace

Manifest parse_manifest(const std::string& text, const fs::path& source) {
  Manifest m;
  m.path = source;
  m.text = text;
  Reader r(source);
  toml::table root;
  try {
    root = toml::parse(text, source.string());
  } catch (const toml::parse_error& e) {
    fail(at(r.file(), e.source().begin.line),
         std::string("not valid TOML: ") + std::string(e.description()));
  }
  r.only_keys(root,
              {"name", "up", "length_unit", "mode", "root_kernel", "reference", "control",
               "alignment", "variogram", "clip", "group"},
              "the manifest");
  read_top_level(r, root, source, m);
  read_control(r, root, m);
  read_alignment(r, root, m.alignment);
  read_variogram(r, root, m.variogram, m.warnings);
  read_clips(r, root, source, m);
  read_groups(r, root, m);
  resolve_declared(r, m);
  m.validate();
  return m;
}

void Manifest::validate() const {
  const std::string where = path.empty() ? std::string("<manifest>") : path.string();
  const int d = dimension();
  if (d < 1) fail(where, "no control axes");
  const int n = static_cast<int>(clips.size());
  if (n < d + 2)
    fail(where,
         std::to_string(n) + " clip(s) for " + std::to_string(d) +
             " control axes: the linear trend needs at least D + 2 = " + std::to_string(d + 2),
         "add samples or remove axes");
}

Manifest load_manifest(const fs::path& path) {
  return parse_manifest(read_file(path), path);
}

}  // namespace gmi
