#include "gmi/align/contacts.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <limits>

#include "gmi/align/root.hpp"
#include "gmi/core/error.hpp"
#include "internal.hpp"

namespace gmi::align {
namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// `s` resolved (height and speed set).
std::string thresholds(const ContactSettings& s) {
  return "height within " + num(*s.height) + " units of its lowest, horizontal speed below " +
         num(*s.speed) + " units/s, hysteresis " + num(s.hysteresis) + ", min " +
         std::to_string(s.min_frames) + " frames";
}

// Horizontal speed (units/s) of a point track, central differences, one-sided at the ends.
std::vector<double> floor_speeds(const std::vector<Vec3>& p, UpAxis up, double frame_time) {
  const int T = static_cast<int>(p.size());
  std::vector<double> v(p.size(), 0.0);
  if (T < 2) return v;
  for (int f = 0; f < T; ++f) {
    const int a = std::max(f - 1, 0), b = std::min(f + 1, T - 1);
    const double d = (detail::floor_of(p[b], up) - detail::floor_of(p[a], up)).norm();
    v[f] = d / ((b - a) * frame_time);
  }
  return v;
}

std::vector<Vec3> track(const Motion& m, int joint) {
  const auto g = global_transforms(m, joint);
  std::vector<Vec3> p(g.size());
  for (std::size_t f = 0; f < g.size(); ++f) p[f] = g[f].position;
  return p;
}

std::string lower_alnum(const std::string& s) {
  std::string out;
  for (char c : s)
    if (std::isalnum(static_cast<unsigned char>(c)))
      out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::string lower(const std::string& s) {
  std::string out = s;
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

// Side of a joint name: 'l', 'r' or 0.
char side_of(const std::string& name) {
  const std::string n = lower(name);
  const std::string a = lower_alnum(name);
  auto ends = [&](const char* suf) {
    const std::string s = suf;
    return n.size() >= s.size() && n.compare(n.size() - s.size(), s.size(), s) == 0;
  };
  if (a.find("left") != std::string::npos) return 'l';
  if (a.find("right") != std::string::npos) return 'r';
  if (ends("_l") || ends(".l") || ends("-l") || n.rfind("l_", 0) == 0 || n.rfind("l.", 0) == 0)
    return 'l';
  if (ends("_r") || ends(".r") || ends("-r") || n.rfind("r_", 0) == 0 || n.rfind("r.", 0) == 0)
    return 'r';
  // lfoot, rankle, ltoe: a one-letter prefix before a foot word.
  for (const char* w : {"foot", "ankle", "toe"}) {
    if (a.size() > 1 && a.compare(1, std::string(w).size(), w) == 0) {
      if (a[0] == 'l') return 'l';
      if (a[0] == 'r') return 'r';
    }
  }
  return 0;
}

// 0 = foot, 1 = ankle, 2 = toe, -1 = not a foot joint.
int foot_rank(const std::string& name) {
  const std::string a = lower_alnum(name);
  if (a.find("foot") != std::string::npos) return 0;
  if (a.find("ankle") != std::string::npos) return 1;
  if (a.find("toe") != std::string::npos) return 2;
  return -1;
}

}  // namespace

double leg_length(const Skeleton& skeleton) {
  const auto feet = guess_feet(skeleton);
  if (!feet) return 0;
  std::vector<int> children(static_cast<std::size_t>(skeleton.size()), 0);
  for (int j = 0; j < skeleton.size(); ++j)
    if (skeleton.parent(j) >= 0) ++children[static_cast<std::size_t>(skeleton.parent(j))];
  double sum = 0;
  for (int j : {feet->left, feet->right})
    while (true) {
      sum += skeleton.joint(j).offset.norm();
      const int p = skeleton.parent(j);
      if (p < 0 || children[static_cast<std::size_t>(p)] > 1) break;
      j = p;
    }
  return sum / 2;
}

double body_scale(const Skeleton& skeleton) {
  const double leg = leg_length(skeleton);
  return leg > 0 && std::isfinite(leg) ? leg / kReferenceLegLength : 1.0;
}

ContactSettings ContactSettings::resolved(const Skeleton& skeleton) const {
  ContactSettings r = *this;
  if (!r.height || !r.speed) {
    const double k = body_scale(skeleton);
    if (!r.height) r.height = 8.0 * k;
    if (!r.speed) r.speed = 30.0 * k;
  }
  return r;
}

void ContactSettings::validate(const std::string& where) const {
  if (height && (!(*height > 0) || !std::isfinite(*height)))
    fail(where, "height = " + num(*height) + " is invalid",
         "use > 0, file units (default 8 times the body scale: 8 cm on the Bandai skeleton)");
  if (speed && (!(*speed > 0) || !std::isfinite(*speed)))
    fail(where, "speed = " + num(*speed) + " is invalid",
         "use > 0, file units per second (default 30 times the body scale: 30 cm/s on the Bandai "
         "skeleton)");
  if (!(hysteresis >= 0) || !std::isfinite(hysteresis))
    fail(where, "hysteresis = " + num(hysteresis) + " is invalid", "use >= 0 (default 0.25)");
  if (max_gap < 0) fail(where, "max_gap = " + std::to_string(max_gap) + " is invalid", "use >= 0");
  if (min_frames < 1)
    fail(where, "min_frames = " + std::to_string(min_frames) + " is invalid", "use >= 1");
}

std::vector<ContactRun> detect_contacts(const Motion& motion, int foot,
                                        const ContactSettings& settings) {
  settings.validate();
  if (!motion.skeleton || foot < 0 || foot >= motion.joints())
    fail("contacts", "foot joint index " + std::to_string(foot) + " out of range");
  if (motion.frames == 0) return {};
  const ContactSettings s = settings.resolved(*motion.skeleton);
  const UpAxis up = motion.skeleton->up();
  const std::vector<Vec3> p = track(motion, foot);
  const std::vector<double> v = floor_speeds(p, up, motion.frame_time);
  double lowest = std::numeric_limits<double>::infinity();
  for (const Vec3& x : p) lowest = std::min(lowest, detail::height_of(x, up));

  const double h_in = *s.height, v_in = *s.speed;
  const double h_stay = h_in * (1 + s.hysteresis), v_stay = v_in * (1 + s.hysteresis);
  std::vector<ContactRun> runs;
  bool in = false;
  for (int f = 0; f < motion.frames; ++f) {
    const double h = detail::height_of(p[f], up) - lowest;
    if (!in && h <= h_in && v[f] <= v_in) {
      in = true;
      runs.push_back({f, f + 1});
    } else if (in && h <= h_stay && v[f] <= v_stay) {
      runs.back().end = f + 1;
    } else {
      in = false;
    }
  }
  std::vector<ContactRun> merged;
  for (const ContactRun& r : runs) {
    if (!merged.empty() && r.start - merged.back().end <= settings.max_gap)
      merged.back().end = r.end;
    else
      merged.push_back(r);
  }
  std::vector<ContactRun> out;
  for (const ContactRun& r : merged)
    if (r.length() >= settings.min_frames) out.push_back(r);
  return out;
}

std::vector<int> contact_starts(const std::vector<ContactRun>& runs) {
  std::vector<int> s;
  for (const ContactRun& r : runs)
    if (r.start > 0) s.push_back(r.start);
  return s;
}

int toe_of(const Skeleton& skeleton, int foot) {
  int toe = -1;
  for (int j = foot + 1; j < skeleton.size(); ++j)
    if (skeleton.parent(j) == foot) {
      if (toe >= 0) return -1;
      toe = j;
    }
  return toe;
}

std::optional<FootJoints> guess_feet(const Skeleton& skeleton) {
  FootJoints f;
  int best_l = 99, best_r = 99;
  for (int j = 0; j < skeleton.size(); ++j) {
    const std::string& name = skeleton.joint(j).name;
    const int rank = foot_rank(name);
    if (rank < 0) continue;
    const char side = side_of(name);
    if (side == 'l' && rank < best_l) best_l = rank, f.left = j;
    if (side == 'r' && rank < best_r) best_r = rank, f.right = j;
  }
  if (f.left < 0 || f.right < 0) return std::nullopt;
  return f;
}

int resolve_foot(const Skeleton& skeleton, const std::string& foot_or_joint,
                 const std::string& how_to_name) {
  const std::string k = lower(foot_or_joint);
  const bool left = k == "left" || k == "l", right = k == "right" || k == "r";
  if (left || right) {
    const auto feet = guess_feet(skeleton);
    if (!feet) {
      std::string names;
      for (const auto& j : skeleton.joints()) names += (names.empty() ? "" : ", ") + j.name;
      fail("foot '" + foot_or_joint + "'",
           "cannot guess the left and right foot joints from the joint names",
           "name the joint (" + how_to_name + "); joints: " + names);
    }
    return left ? feet->left : feet->right;
  }
  return skeleton.index(foot_or_joint);
}

void SegmentSettings::validate(const std::string& where) const {
  if (strides < 1)
    fail(where, "strides = " + std::to_string(strides) + " is invalid", "use >= 1 (default 2)");
  if (start_speed && (!(*start_speed >= 0) || !std::isfinite(*start_speed)))
    fail(where, "start_speed = " + num(*start_speed) + " is invalid",
         "use >= 0, file units per second (default 40 times the body scale: 40 cm/s on the Bandai "
         "skeleton)");
  contacts.validate(where + ": contacts");
}

namespace {

int median_of(std::vector<int> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2] + 1) / 2;
}

// Merges the contact fragments of w.contacts (stride shorter than kShortStride x the clip's
// median stride, the touchdowns over the whole clip), one at a time, shortest stride first, until
// none is left; sets w.median_stride (of the strides as they were detected) and w.notes.
void merge_fragments(GaitWindow& w, const std::string& name) {
  std::vector<ContactRun>& runs = w.contacts;
  auto touchdown_runs = [&] {
    std::vector<std::size_t> idx;
    for (std::size_t r = 0; r < runs.size(); ++r)
      if (runs[r].start > 0) idx.push_back(r);
    return idx;
  };
  std::vector<std::size_t> td = touchdown_runs();
  if (td.size() < 4) return;  // fewer than 3 strides: nothing to judge them against
  std::vector<int> lengths;
  for (std::size_t k = 0; k + 1 < td.size(); ++k)
    lengths.push_back(runs[td[k + 1]].start - runs[td[k]].start);
  const int m = median_of(lengths);
  w.median_stride = m;
  const double too_short = kShortStride * m;
  for (;;) {
    td = touchdown_runs();
    // The shortest stride; done when it is plausible.
    std::size_t k_best = td.size();
    int shortest = 0;
    for (std::size_t k = 1; k < td.size(); ++k) {
      const int d = runs[td[k]].start - runs[td[k - 1]].start;
      if (d < too_short && (k_best == td.size() || d < shortest)) k_best = k, shortest = d;
    }
    if (k_best == td.size()) return;
    const std::size_t k = k_best;  // the stride td[k - 1] -> td[k]
    auto start = [&](std::size_t i) { return runs[td[i]].start; };
    // Dropping the later touchdown joins its run to the earlier one: the stride becomes
    // start(k - 1) -> start(k + 1). Dropping the earlier one removes its run: start(k - 2) ->
    // start(k). The one nearer the median wins (a missing neighbour loses).
    const double miss_later =
        k + 1 < td.size() ? std::abs(start(k + 1) - start(k - 1) - m) : INFINITY;
    const double miss_earlier = k >= 2 ? std::abs(start(k) - start(k - 2) - m) : INFINITY;
    const ContactRun a = runs[td[k - 1]], b = runs[td[k]];
    char what[200];
    if (miss_later <= miss_earlier) {
      runs[td[k - 1]].end = b.end;
      runs.erase(runs.begin() + static_cast<std::ptrdiff_t>(td[k]));
      std::snprintf(what, sizeof what, "contact [%d, %d) joined to [%d, %d)", b.start, b.end,
                    a.start, a.end);
    } else {
      runs.erase(runs.begin() + static_cast<std::ptrdiff_t>(td[k - 1]));
      std::snprintf(what, sizeof what, "contact [%d, %d) dropped before [%d, %d)", a.start, a.end,
                    b.start, b.end);
    }
    w.notes.push_back(name + ": stride " + std::to_string(a.start) + " -> " +
                      std::to_string(b.start) + " (" + std::to_string(shortest) +
                      " frames) is under " + num(kShortStride) +
                      " x the clip's median stride (" + std::to_string(m) +
                      " frames), a contact fragment: " + what);
  }
}

}  // namespace

GaitWindow find_gait_window(const Motion& motion, int foot, const SegmentSettings& settings,
                            const std::string& name) {
  settings.validate(name + ": segment");
  if (!motion.skeleton || foot < 0 || foot >= motion.joints())
    fail(name, "foot joint index " + std::to_string(foot) + " out of range");
  const std::string foot_name = motion.skeleton->joint(foot).name;
  if (motion.frames < 3)
    fail(name, "clip too short to segment: " + std::to_string(motion.frames) + " frames");

  const ContactSettings contacts = settings.contacts.resolved(*motion.skeleton);
  const double start_speed =
      settings.start_speed.value_or(40.0 * body_scale(*motion.skeleton));
  GaitWindow w;
  const int root = body_root(motion);
  const std::vector<Vec3> rp = track(motion, root);
  const std::vector<double> rv = floor_speeds(rp, motion.skeleton->up(), motion.frame_time);
  w.moving_frame = -1;
  for (int f = 0; f < motion.frames; ++f)
    if (rv[f] > start_speed) {
      w.moving_frame = f;
      break;
    }
  if (w.moving_frame < 0)
    fail(name,
         "the body root '" + motion.skeleton->joint(root).name + "' never moves faster than " +
             num(start_speed) + " units/s (fastest " +
             num(*std::max_element(rv.begin(), rv.end())) + ")",
         "lower start_speed or give an explicit frame range");

  w.contacts = detect_contacts(motion, foot, contacts);
  if (w.contacts.empty())
    fail(name,
         "no contact found for foot '" + foot_name + "' (" + thresholds(contacts) + ")",
         "check the foot joint (" + settings.foot_hint + ") or loosen the thresholds (" +
             settings.thresholds_hint + ")");
  merge_fragments(w, name);
  std::vector<int> starts;
  for (int s : contact_starts(w.contacts))
    if (s >= w.moving_frame) starts.push_back(s);
  const int K = settings.strides;
  if (static_cast<int>(starts.size()) >= K + 1 && w.median_stride > 0) {
    // The first K consecutive strides none of which is implausibly long.
    const double too_long = kLongStride * w.median_stride;
    std::size_t first = 0;
    for (std::size_t k = 0; k + 1 < starts.size() && k < first + K; ++k)
      if (starts[k + 1] - starts[k] > too_long) {
        w.notes.push_back(name + ": foot '" + foot_name + "' stride " + std::to_string(starts[k]) +
                          " -> " + std::to_string(starts[k + 1]) + " (" +
                          std::to_string(starts[k + 1] - starts[k]) +
                          " frames) is over " + num(kLongStride) + " x the clip's median stride (" +
                          std::to_string(w.median_stride) + " frames): the window starts after it");
        first = k + 1;
      }
    if (first + K >= starts.size())
      fail(name,
           "no " + std::to_string(K) + " consecutive plausible strides of foot '" + foot_name +
               "' after the body starts moving at frame " + std::to_string(w.moving_frame) +
               " (median stride " + std::to_string(w.median_stride) + " frames; strides over " +
               num(kLongStride) + " x it are skipped)",
           "give an explicit frame range, or check the contact thresholds (" +
               thresholds(settings.contacts) + ")");
    starts.erase(starts.begin(), starts.begin() + static_cast<std::ptrdiff_t>(first));
  }
  if (static_cast<int>(starts.size()) < settings.strides + 1)
    fail(name,
         "only " + std::to_string(starts.size()) + " touchdowns of foot '" + foot_name +
             "' after the body starts moving at frame " + std::to_string(w.moving_frame) +
             ", need " + std::to_string(settings.strides + 1) + " for " +
             std::to_string(settings.strides) + " strides (" + thresholds(contacts) + ")",
         "use fewer strides or an explicit frame range");
  w.first = starts[0];
  w.last = starts[settings.strides];
  for (int k = 0; k < settings.strides; ++k) w.strides.push_back(starts[k + 1] - starts[k]);
  return w;
}

Motion cut(const Motion& motion, const GaitWindow& window) {
  return slice(motion, window.first, window.last + 1);
}

std::vector<Keyframe> contact_keyframes(const Motion& reference, const Motion& sample,
                                        const std::vector<int>& feet,
                                        const ContactSettings& settings, int max_run,
                                        double tolerance) {
  const int Tr = reference.frames, Ts = sample.frames;
  if (Tr < 2 || Ts < 2) return {};
  const double scale = static_cast<double>(Ts - 1) / (Tr - 1);
  std::vector<Keyframe> pairs;
  for (int foot : feet) {
    const std::vector<int> rs = contact_starts(detect_contacts(reference, foot, settings));
    const std::vector<int> ss = contact_starts(detect_contacts(sample, foot, settings));
    std::size_t next = 0;  // first sample touchdown still free
    for (int r : rs) {
      const double target = r * scale;
      std::size_t best = ss.size();
      double best_d = tolerance * (Ts - 1);
      for (std::size_t k = next; k < ss.size(); ++k) {
        const double d = std::abs(ss[k] - target);
        if (d <= best_d) best_d = d, best = k;
      }
      if (best < ss.size()) {
        pairs.push_back({r, ss[best]});
        next = best + 1;
      }
    }
  }
  std::sort(pairs.begin(), pairs.end());
  const double L1 = max_run + 1.0;
  auto slope_ok = [&](const Keyframe& a, const Keyframe& b) {
    const double dr = b.first - a.first, ds = b.second - a.second;
    return dr > 0 && ds > 0 && ds <= L1 * dr && dr <= L1 * ds;
  };
  std::vector<Keyframe> kept;
  Keyframe prev{0, 0};
  const Keyframe end{Tr - 1, Ts - 1};
  for (const Keyframe& k : pairs) {
    if (k.first >= Tr - 1 || k.second >= Ts - 1) continue;
    if (slope_ok(prev, k)) kept.push_back(k), prev = k;
  }
  while (!kept.empty() && !slope_ok(kept.back(), end)) kept.pop_back();
  return kept;
}

}  // namespace gmi::align
