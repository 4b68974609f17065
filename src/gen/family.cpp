// Families of reaching clips (family.hpp): layout, clip seeds, manifest and files.

#include "gmi/gen/family.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "gmi/gen/random.hpp"
#include "gmi/interp/manifest_writer.hpp"
#include "gmi/motion/bvh_io.hpp"

namespace gmi::gen {

Eigen::MatrixX2d reach_layout(const ReachSettings& settings) {
  settings.validate();
  const int n = settings.samples;
  Eigen::MatrixX2d unit;  // in [0, 1]^2
  SplitMix64 rng{settings.seed ^ 0x5EED1A7017ull};
  switch (settings.layout) {
    case ReachLayout::grid: {
      const int rows = std::max(1, static_cast<int>(std::lround(std::sqrt(n))));
      const int cols = std::max(1, static_cast<int>(std::lround(static_cast<double>(n) / rows)));
      unit.resize(rows * cols, 2);
      for (int r = 0; r < rows; ++r)
        for (int c = 0; c < cols; ++c) {
          unit(r * cols + c, 0) = cols == 1 ? 0.5 : static_cast<double>(c) / (cols - 1);
          unit(r * cols + c, 1) = rows == 1 ? 0.5 : static_cast<double>(r) / (rows - 1);
        }
      break;
    }
    case ReachLayout::random:
      unit.resize(n, 2);
      for (int i = 0; i < n; ++i) {
        unit(i, 0) = rng.uniform();
        unit(i, 1) = rng.uniform();
      }
      break;
    case ReachLayout::scattered: {
      unit.resize(n, 2);
      const double corners[4][2] = {{0, 0}, {1, 1}, {1, 0}, {0, 1}};
      const int fixed = n >= 4 ? 4 : 0;
      for (int i = 0; i < fixed; ++i) unit.row(i) << corners[i][0], corners[i][1];
      // Mitchell's best candidate: of 30 * n uniform candidates, the one farthest from the
      // points so far.
      for (int i = fixed; i < n; ++i) {
        double best = -1, bx = 0.5, by = 0.5;
        for (int k = 0; k < 30 * n; ++k) {
          const double x = rng.uniform(), y = rng.uniform();
          double nearest = 1e300;
          for (int j = 0; j < i; ++j)
            nearest = std::min(
                nearest, (unit(j, 0) - x) * (unit(j, 0) - x) + (unit(j, 1) - y) * (unit(j, 1) - y));
          if (nearest > best) {
            best = nearest;
            bx = x;
            by = y;
          }
        }
        unit.row(i) << bx, by;
      }
      break;
    }
  }
  Eigen::MatrixX2d c(unit.rows(), 2);
  for (Eigen::Index i = 0; i < unit.rows(); ++i) {
    c(i, 0) = settings.turn_min + unit(i, 0) * (settings.turn_max - settings.turn_min);
    c(i, 1) = settings.height_min + unit(i, 1) * (settings.height_max - settings.height_min);
  }
  return c;
}

std::uint64_t reach_clip_seed(std::uint64_t family_seed, int index) {
  SplitMix64 rng{family_seed * 0x2545F4914F6CDD1Dull + static_cast<std::uint64_t>(index) + 1};
  rng.next();
  return rng.next();
}

std::vector<ReachClip> reach_family_clips(const std::filesystem::path& dir,
                                          const ReachSettings& settings) {
  const Eigen::MatrixX2d c = reach_layout(settings);
  const int width = c.rows() > 100 ? 3 : 2;
  std::vector<ReachClip> clips;
  clips.reserve(static_cast<std::size_t>(c.rows()));
  for (int i = 0; i < c.rows(); ++i) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "_%0*d", width, i);
    ReachClip clip;
    clip.name = settings.name + buf;
    clip.file = dir / (clip.name + ".bvh");
    clip.turn_deg = c(i, 0);
    clip.height = c(i, 1);
    if (settings.noise) clip.noise_seed = reach_clip_seed(settings.seed, i);
    clips.push_back(std::move(clip));
  }
  return clips;
}

namespace {

// x as the manifest's text has always written it: the double nearest its 6-decimal rounding.
double six_decimals(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6f", x);
  return std::strtod(buf, nullptr);
}

// The manifest's comment: what the family is and the settings that made it.
std::string family_comment(const ReachSettings& settings) {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "Procedural reaching family (gmi generate reach): the right hand reaches a target "
                "at\n%.1f cm from the start root's vertical axis; turn in [%.1f, %.1f] deg, "
                "height in [%.1f, %.1f] cm.\n",
                settings.radius, settings.turn_min, settings.turn_max, settings.height_min,
                settings.height_max);
  std::string comment = buf;
  std::snprintf(buf, sizeof buf, "layout = %s, seed = %llu, noise = %s, noise_scale = %g",
                std::string(to_string(settings.layout)).c_str(),
                static_cast<unsigned long long>(settings.seed), settings.noise ? "true" : "false",
                settings.noise_scale);
  return comment + buf;
}

}  // namespace

Manifest reach_manifest(const std::filesystem::path& dir, const ReachSettings& settings,
                        const std::vector<ReachClip>& clips) {
  Manifest m;
  m.path = dir / (settings.name + ".toml");
  m.name = settings.name;
  m.up = UpAxis::Y;
  m.length_unit = "cm";  // glTF outputs of the model in metres without --scale
  m.mode = Mode::PerPose;
  m.axes = {"turn", "height"};
  m.units = {"deg", "cm"};
  m.extractor.kind = ExtractorKind::EndEffector;
  m.extractor.joint = std::string(reach_hand_joint);
  m.extractor.frame = -1;
  for (const ReachClip& c : clips) {
    ManifestClip mc;
    mc.name = c.name;
    mc.file = c.file;
    mc.control = std::vector<double>{six_decimals(c.turn_deg), six_decimals(c.height)};
    m.clips.push_back(std::move(mc));
  }
  return m;
}

std::string reach_manifest_text(const std::filesystem::path& dir, const ReachSettings& settings,
                                const std::vector<ReachClip>& clips) {
  return manifest_text(reach_manifest(dir, settings, clips), family_comment(settings));
}

ReachFamily write_reach_family(const std::filesystem::path& dir, const ReachSettings& settings) {
  settings.validate();
  ReachFamily family;
  family.clips = reach_family_clips(dir, settings);
  for (ReachClip& c : family.clips) {
    const Motion m = reach_motion(settings, c.turn_deg, c.height, c.noise_seed);
    c.frames = m.frames;
    save_bvh(m, c.file);
  }
  const Manifest manifest = reach_manifest(dir, settings, family.clips);
  write_manifest(manifest, family_comment(settings));
  family.manifest = manifest.path;
  return family;
}

}  // namespace gmi::gen
