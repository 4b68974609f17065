// gmi align (time-align a clip to a reference), gmi contacts (foot contacts of a clip) and
// gmi segment (cut a gait clip to K strides starting at a touchdown). Parsing, printing and files
// only; the work is in gmi::align.

#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "gmi/align/align.hpp"
#include "gmi/align/contacts.hpp"
#include "gmi/align/facing.hpp"
#include "gmi/core/error.hpp"
#include "gmi/core/io.hpp"
#include "gmi/core/limits.hpp"
#include "gmi/motion/bvh_io.hpp"

namespace gmi::cli {
namespace {

struct ContactOptions {
  double height = 0, speed = 0;
  CLI::Option *height_opt = nullptr, *speed_opt = nullptr;
  void add(CLI::App* c) {
    height_opt = c->add_option("--contact-height", height,
                               "Contact: height above the foot's lowest in the clip, file units "
                               "(default: 8 times the body scale, 8 cm on the Bandai skeleton)")
                     ->check(CLI::PositiveNumber);
    speed_opt = c->add_option("--contact-speed", speed,
                              "Contact: horizontal speed below, file units/s (default: 30 times "
                              "the body scale, 30 cm/s on the Bandai skeleton)")
                    ->check(CLI::PositiveNumber);
  }
  align::ContactSettings settings() const {
    align::ContactSettings s;
    if (height_opt->count()) s.height = height;
    if (speed_opt->count()) s.speed = speed;
    return s;
  }
};

constexpr const char* kBodyScaleHelp =
    "Lengths: the defaults of the contact thresholds follow the body's size, so they fit any\n"
    "file's units: 8 (height) and 30 (speed per second) times the body scale, the skeleton's\n"
    "leg length (hip to ankle along the bones) over the Bandai skeleton's 86.9 cm: 8 cm and\n"
    "30 cm/s on the Bandai clips, 1.51 units and 5.65 units/s on the CMU clips (leg 16.4 units).\n"
    "A threshold given is in file units.\n";

// "thresholds: height 1.51 units, speed 5.66 units/s (body scale 0.189: leg 16.4 units)".
std::string thresholds_line(const Motion& m, const align::ContactSettings& cs) {
  const align::ContactSettings r = cs.resolved(*m.skeleton);
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "thresholds: height %.3g units, speed %.3g units/s (body scale %.3g: leg %.3g "
                "units)",
                *r.height, *r.speed, align::body_scale(*m.skeleton),
                align::leg_length(*m.skeleton));
  return buf;
}

// Foot joints to use: --foot-joint names, else the left and right feet guessed from the names.
std::vector<int> feet_of(const Motion& m, const std::vector<std::string>& names,
                         const std::string& file) {
  std::vector<int> feet;
  for (const auto& n : names) feet.push_back(align::resolve_foot(*m.skeleton, n));
  if (feet.empty()) {
    const auto g = align::guess_feet(*m.skeleton);
    if (!g)
      fail(file, "cannot guess the foot joints from the joint names",
           "name them with --foot-joint (e.g. --foot-joint Foot_L --foot-joint Foot_R)");
    feet = {g->left, g->right};
  }
  return feet;
}

std::string runs_text(const std::vector<align::ContactRun>& runs) {
  std::string t;
  for (const auto& r : runs) {
    if (!t.empty()) t += ' ';
    t.append(1, '[').append(std::to_string(r.start)).append(1, ',');
    t.append(std::to_string(r.end)).append(1, ')');
  }
  return t.empty() ? "(none)" : t;
}

void print_contacts(const Motion& m, const std::vector<int>& feet, const align::ContactSettings& cs,
                    bool csv) {
  if (csv) std::printf("foot,start,end,frames\n");
  for (int f : feet) {
    const auto runs = align::detect_contacts(m, f, cs);
    const std::string& name = m.skeleton->joint(f).name;
    if (csv) {
      for (const auto& r : runs)
        std::printf("%s,%d,%d,%d\n", name.c_str(), r.start, r.end, r.length());
    } else {
      std::printf("%-12s %zu contacts: %s\n", name.c_str(), runs.size(), runs_text(runs).c_str());
    }
  }
}

void register_align_command(CLI::App& app) {
  auto* c =
      app.add_subcommand("align", "Time-align a clip to a reference clip (pose distance + DTW)");
  c->footer(
      "Prints the warp statistics: length ratio, min/max slope of A(t), and the mean pose "
      "distance\n"
      "per reference frame before (uniform time normalisation) and after alignment.\n\n"
      "Example:\n"
      "  gmi align ref.bvh walk.bvh -o walk_aligned.bvh --path path.csv --contact-keyframes");
  auto ref = std::make_shared<std::string>();
  auto clip = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto path_csv = std::make_shared<std::string>();
  auto window = std::make_shared<int>(5);
  auto max_run = std::make_shared<int>(3);
  auto contact_keys = std::make_shared<bool>(false);
  auto foot_joints = std::make_shared<std::vector<std::string>>();
  auto co = std::make_shared<ContactOptions>();
  c->add_option("REF.bvh", *ref, "Reference clip")->required()->check(CLI::ExistingFile);
  c->add_option("CLIP.bvh", *clip, "Clip to align")->required()->check(CLI::ExistingFile);
  c->add_option("-o,--output", *out, "Write the clip resampled on the reference timeline (BVH)");
  c->add_option("--path", *path_csv, "Write the DTW path and the warp (CSV)");
  c->add_option("--window", *window, "Pose-distance window, frames (odd)")
      ->check(CLI::Range(1, 999))
      ->capture_default_str();
  c->add_option("--max-run", *max_run, "Most consecutive horizontal/vertical DTW steps (L)")
      ->check(CLI::Range(1, static_cast<int>(limits::kMaxRun)))
      ->capture_default_str();
  c->add_flag("--contact-keyframes", *contact_keys,
              "Force the feet's touchdowns to correspond (matched in order)");
  c->add_option("--foot-joint", *foot_joints,
                "Foot joint for --contact-keyframes (repeatable; default: guessed left/right)");
  co->add(c);
  c->callback([=] {
    for (const std::string* o : {out.get(), path_csv.get()})
      if (!o->empty()) check_output_is_not_input(*o, {*ref, *clip}, *o == *out ? "-o" : "--path");
    const Motion r = load_bvh(*ref), s = load_bvh(*clip);
    align::AlignSettings st;
    st.distance.window = *window;
    st.dtw.max_run = *max_run;
    st.contacts = co->settings();
    if (*contact_keys) st.contact_feet = feet_of(r, *foot_joints, *ref);
    const align::Alignment a = align::align(r, s, st, *ref, *clip);
    std::printf("reference     %s: %d frames\n", ref->c_str(), r.frames);
    std::printf("clip          %s: %d frames\n", clip->c_str(), s.frames);
    std::printf("length ratio  %.4f (clip / reference, in frame intervals)\n", a.length_ratio);
    std::printf("slope A'(t)   min %.3f  max %.3f (sample frames per reference frame)\n",
                a.warp.min_slope(), a.warp.max_slope());
    std::printf("path          %zu cells, cost %.6g; %zu keyframes\n", a.path.cells.size(),
                a.path.cost, a.keyframes.size());
    std::printf(
        "pose distance mean per frame: before %.4g (RMS %.3g), after %.4g (RMS %.3g) "
        "file units^2\n",
        a.mean_distance_before, std::sqrt(a.mean_distance_before), a.mean_distance_after,
        std::sqrt(a.mean_distance_after));
    if (!path_csv->empty()) {
      std::ostringstream os;
      os << "ref_frame,sample_frame\n";
      for (const auto& [i, j] : a.path.cells) os << i << "," << j << "\n";
      os << "\nref_frame,warp,increment\n";
      const auto inc = a.warp.increments();
      os.precision(10);
      for (int t = 0; t < a.warp.frames(); ++t)
        os << t << "," << a.warp.values()[t] << "," << (t == 0 ? 0.0 : inc[t - 1]) << "\n";
      write_file_atomic(*path_csv, os.str());
      std::printf("wrote %s\n", path_csv->c_str());
    }
    if (!out->empty()) {
      save_bvh(align::resample_along(s, a.warp), *out);
      std::printf("wrote %s (%d frames)\n", out->c_str(), a.warp.frames());
    }
  });
}

void register_contacts_command(CLI::App& app) {
  auto* c = app.add_subcommand("contacts", "Foot contacts of a clip (height and speed thresholds)");
  c->footer(
      "Contact runs are [start, end) frame ranges. A frame is a contact frame when the foot joint\n"
      "is within --contact-height of its lowest height in the clip and slower than\n"
      "--contact-speed horizontally (hysteresis 0.25, gaps <= 2 frames closed, runs < 3 "
      "dropped).\n"
      + std::string(kBodyScaleHelp) +
      "\nExample:\n"
      "  gmi contacts walk.bvh --csv > contacts.csv\n"
      "  gmi contacts ../shared/data/mocap/cmu-via-bvh11/131_01.bvh\n"
      "  gmi contacts walk.bvh --foot-joint Toes_L --foot-joint Toes_R");
  auto clip = std::make_shared<std::string>();
  auto csv = std::make_shared<bool>(false);
  auto foot_joints = std::make_shared<std::vector<std::string>>();
  auto co = std::make_shared<ContactOptions>();
  c->add_option("CLIP.bvh", *clip, "Clip")->required()->check(CLI::ExistingFile);
  c->add_flag("--csv", *csv, "Print CSV (foot,start,end,frames)");
  c->add_option("--foot-joint", *foot_joints,
                "Foot joint (repeatable; 'left'/'right' or a joint name; default: guessed feet)");
  co->add(c);
  c->callback([=] {
    const Motion m = load_bvh(*clip);
    const auto feet = feet_of(m, *foot_joints, *clip);
    if (!*csv)
      std::printf("%s: %d frames at %.4g fps; %s\n", clip->c_str(), m.frames, m.fps(),
                  thresholds_line(m, co->settings()).c_str());
    print_contacts(m, feet, co->settings(), *csv);
  });
}

// gmi segment's options.
struct SegmentArgs {
  std::string clip, out, foot = "left", foot_joint, frames;
  int strides = 2;
  double start_speed = 0.0;
  bool start_speed_given = false;  // --start-speed on the command line
  ContactOptions co;
};

// --frames FIRST:LAST: the explicit window, checked against the clip; prints its displacement.
std::pair<int, int> explicit_window(const Motion& m, const SegmentArgs& a) {
  const auto colon = a.frames.find(':');
  int first = -1, last = -1;
  if (colon == std::string::npos || std::sscanf(a.frames.c_str(), "%d:%d", &first, &last) != 2 ||
      first < 0 || last <= first || last >= m.frames)
    fail("--frames " + a.frames,
         "expected FIRST:LAST with 0 <= FIRST < LAST <= " + std::to_string(m.frames - 1));
  const Eigen::Vector2d disp =
      align::window_displacement(slice(m, first, last + 1), align::body_root(m), a.strides);
  std::printf("window [%d, %d] (%d frames); body root displacement fwd %.1f, left %.1f units"
              " (facing frame of %d strides)\n",
              first, last, last - first + 1, disp.x(), disp.y(), a.strides);
  return {first, last};
}

// The gait window of K strides from a touchdown of the chosen foot; prints the contacts, the
// window, its strides and its displacement.
std::pair<int, int> detected_window(const Motion& m, const SegmentArgs& a) {
  const int f = align::resolve_foot(*m.skeleton, a.foot_joint.empty() ? a.foot : a.foot_joint);
  align::SegmentSettings st;
  st.strides = a.strides;
  if (a.start_speed_given) st.start_speed = a.start_speed;
  st.contacts = a.co.settings();
  print_contacts(m, feet_of(m, {}, a.clip), st.contacts, false);
  const align::GaitWindow w = align::find_gait_window(m, f, st, a.clip);
  for (const std::string& note : w.notes) std::fprintf(stderr, "warning: %s\n", note.c_str());
  std::printf("moving from frame %d; window [%d, %d] (%d frames, %d strides of %s)\n",
              w.moving_frame, w.first, w.last, w.frames(), a.strides,
              m.skeleton->joint(f).name.c_str());
  std::string lengths;
  for (int d : w.strides) lengths += (lengths.empty() ? "" : ", ") + std::to_string(d);
  const Eigen::Vector2d disp =
      align::window_displacement(align::cut(m, w), align::body_root(m), a.strides);
  std::printf("strides %s frames (clip median %s); body root displacement fwd %.1f, left %.1f"
              " units (facing frame)\n",
              lengths.c_str(), w.median_stride > 0 ? std::to_string(w.median_stride).c_str() : "n/a",
              disp.x(), disp.y());
  return {w.first, w.last};
}

void run_segment(const SegmentArgs& a) {
  if (!a.out.empty()) check_output_is_not_input(a.out, {a.clip});
  const Motion m = load_bvh(a.clip);
  const auto [first, last] = a.frames.empty() ? detected_window(m, a) : explicit_window(m, a);
  if (!a.out.empty()) {
    save_bvh(slice(m, first, last + 1), a.out);
    std::printf("wrote %s (frames %d..%d)\n", a.out.c_str(), first, last);
  }
}

void register_segment_command(CLI::App& app) {
  auto* c = app.add_subcommand("segment", "Cut a gait clip to K strides starting at a touchdown");
  c->footer(
      "The window starts at the first touchdown of the chosen foot after the body root moves\n"
      "faster than --start-speed, and ends at the K-th following touchdown of the same foot\n"
      "(inclusive), so both ends are in the same phase. A stride under 0.6 x the clip's median\n"
      "stride is a contact fragment and is merged; no window spans a stride over 1.6 x the\n"
      "median (a missed contact or a pause): each is a warning naming the clip. Prints the\n"
      "window, its strides and the body root's displacement in the window's facing frame.\n"
      "--frames A:B cuts an explicit range.\n"
      + std::string(kBodyScaleHelp) +
      "The start speed's default is 40 times the body scale (40 cm/s on the Bandai skeleton).\n\n"
      "Example:\n"
      "  gmi segment walk.bvh --foot left --strides 2 -o walk_2strides.bvh\n"
      "  gmi segment walk.bvh --frames 10:76 -o walk_cut.bvh");
  auto a = std::make_shared<SegmentArgs>();
  c->add_option("CLIP.bvh", a->clip, "Gait clip")->required()->check(CLI::ExistingFile);
  c->add_option("-o,--output", a->out, "Write the window (BVH)");
  c->add_option("--foot", a->foot, "left or right (feet guessed from joint names)")
      ->capture_default_str();
  c->add_option("--foot-joint", a->foot_joint, "Foot joint name (overrides --foot)");
  c->add_option("--strides", a->strides, "Gait cycles in the window (K)")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  auto* start_speed_opt =
      c->add_option("--start-speed", a->start_speed,
                    "Body-root speed that marks moving, file units/s (default: 40 times the body "
                    "scale, 40 cm/s on the Bandai skeleton)")
          ->check(CLI::NonNegativeNumber);
  c->add_option("--frames", a->frames,
                "Explicit range FIRST:LAST (inclusive) instead of detection");
  a->co.add(c);
  c->callback([a, start_speed_opt] {
    a->start_speed_given = start_speed_opt->count() > 0;
    run_segment(*a);
  });
}

}  // namespace

void register_align(CLI::App& app) {
  register_align_command(app);
  register_contacts_command(app);
  register_segment_command(app);
}

}  // namespace gmi::cli
