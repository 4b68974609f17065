#include <gtest/gtest.h>

#include <gmock/gmock.h>

#include <algorithm>
#include <iomanip>
#include <tuple>

#include "align_test_util.hpp"
#include "gmi/align/contacts.hpp"
#include "gmi/align/facing.hpp"
#include "gmi/align/root.hpp"
#include "gmi/core/error.hpp"

namespace gmi::align {
namespace {

using gmi::test::bandai;
using ::testing::AllOf;
using ::testing::HasSubstr;

std::shared_ptr<const Skeleton> named(const std::vector<std::string>& names) {
  std::vector<SkeletonJoint> js;
  for (std::size_t i = 0; i < names.size(); ++i) {
    SkeletonJoint j;
    j.name = names[i];
    j.parent = i == 0 ? -1 : 0;
    js.push_back(j);
  }
  return std::make_shared<const Skeleton>(js);
}

TEST(Feet, GuessedFromNames) {
  const auto b = guess_feet(*bandai("dataset-2_walk_normal_007.bvh").skeleton);
  ASSERT_TRUE(b);
  const Skeleton& s = *bandai("dataset-2_walk_normal_007.bvh").skeleton;
  EXPECT_EQ(s.joint(b->left).name, "Foot_L");
  EXPECT_EQ(s.joint(b->right).name, "Foot_R");
  struct Case {
    std::vector<std::string> names;
    std::string left, right;
  };
  for (const Case& c : std::vector<Case>{
           {{"Hips", "LeftUpLeg", "LeftFoot", "LeftToeBase", "RightFoot", "RightToeBase"},
            "LeftFoot",
            "RightFoot"},
           {{"Hips", "LeftHip", "LeftKnee", "LeftAnkle", "LeftToe", "RightAnkle", "RightToe"},
            "LeftAnkle",
            "RightAnkle"},
           {{"root", "lfemur", "ltibia", "lfoot", "ltoes", "rfoot", "rtoes"}, "lfoot", "rfoot"},
           {{"pelvis", "L_Hip", "L_Foot", "R_Hip", "R_Foot"}, "L_Foot", "R_Foot"},
           {{"Hips", "toe.L", "toe.R"}, "toe.L", "toe.R"}}) {
    const auto sk = named(c.names);
    const auto f = guess_feet(*sk);
    ASSERT_TRUE(f) << c.left;
    EXPECT_EQ(sk->joint(f->left).name, c.left);
    EXPECT_EQ(sk->joint(f->right).name, c.right);
  }
  EXPECT_FALSE(guess_feet(*named({"Hips", "Spine", "Head"})));
}

TEST(Feet, ResolveFootByWordOrJointName) {
  const Skeleton& s = *bandai("dataset-2_walk_normal_007.bvh").skeleton;
  EXPECT_EQ(resolve_foot(s, "left"), s.index("Foot_L"));
  EXPECT_EQ(resolve_foot(s, "R"), s.index("Foot_R"));
  EXPECT_EQ(resolve_foot(s, "Toes_L"), s.index("Toes_L"));
  EXPECT_THROW(resolve_foot(s, "LeftFoot"), Error);
  EXPECT_THAT(
      [] {
        resolve_foot(*named({"Hips", "Spine"}), "left");
      },
      ::testing::ThrowsMessage<Error>(AllOf(HasSubstr("cannot guess"), HasSubstr("Spine"))));
}

TEST(Contacts, RealWalkAlternatesFeet) {
  const Motion& m = bandai("dataset-2_walk_normal_007.bvh");
  const auto feet = *guess_feet(*m.skeleton);
  const auto l = detect_contacts(m, feet.left), r = detect_contacts(m, feet.right);
  ASSERT_GE(l.size(), 6u);
  ASSERT_GE(r.size(), 6u);
  // Stance lasts about half a second; one gait cycle is about 32 frames at this speed.
  for (std::size_t k = 1; k + 1 < l.size(); ++k) {
    EXPECT_GE(l[k].length(), 8);
    EXPECT_LE(l[k].length(), 25);
    EXPECT_NEAR(l[k].start - l[k - 1].start, 32, 5);
  }
  // Each left touchdown is followed by a right one before the next left one.
  const auto ls = contact_starts(l), rs = contact_starts(r);
  for (std::size_t k = 0; k + 1 < ls.size(); ++k) {
    const auto between =
        std::count_if(rs.begin(), rs.end(), [&](int x) { return x > ls[k] && x < ls[k + 1]; });
    EXPECT_EQ(between, 1) << ls[k];
  }
}

// A two-joint clip whose foot height follows `h` (cm) and stays still on the floor plane.
Motion foot_track(const std::vector<double>& h) {
  std::vector<SkeletonJoint> js(2);
  js[0].name = "Root";
  js[1].name = "Foot_L";
  js[1].parent = 0;
  Motion m =
      Motion::rest(std::make_shared<const Skeleton>(js), static_cast<int>(h.size()), 1.0 / 30);
  for (int f = 0; f < m.frames; ++f) m.translation(f, 1) = Vec3(0, h[f], 0);
  return m;
}

TEST(Contacts, HysteresisKeepsANoisyContactWhole) {
  // Height hovering around the 8 cm threshold inside one contact.
  const Motion m = foot_track({20, 20, 0, 7.5, 8.5, 7.5, 9.0, 7.0, 8.8, 6, 20, 20, 20});
  const auto runs = detect_contacts(m, 1);
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].start, 2);
  EXPECT_EQ(runs[0].end, 10);
  ContactSettings strict;
  strict.hysteresis = 0;
  strict.max_gap = 0;
  strict.min_frames = 1;
  EXPECT_EQ(detect_contacts(m, 1, strict).size(), 4u);  // without hysteresis it splits
}

TEST(Contacts, ShortDipsAreDropped) {
  const Motion m = foot_track({20, 20, 0, 20, 20, 20, 0, 0, 0, 0, 20, 20});
  const auto runs = detect_contacts(m, 1);
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].start, 6);
  EXPECT_EQ(runs[0].end, 10);
}

TEST(Contacts, SpeedThresholdSeparatesSlidingFromStance) {
  // On the floor but moving 60 cm/s: not a contact.
  Motion m = foot_track(std::vector<double>(20, 0.0));
  for (int f = 0; f < m.frames; ++f) m.translation(f, 1).x() = f < 10 ? 0.0 : 2.0 * (f - 10);
  const auto runs = detect_contacts(m, 1);
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].start, 0);
  EXPECT_EQ(runs[0].end, 11);  // frame 10's central difference is 30 cm/s, inside the looser bound
}

TEST(Segment, WindowStartsAtALeftTouchdownAndSpansTwoStrides) {
  const Motion& m = bandai("dataset-2_walk_normal_001.bvh");  // starts from standing
  const int left = resolve_foot(*m.skeleton, "left");
  const GaitWindow w = find_gait_window(m, left, {}, "walk_normal_001");
  const auto starts = contact_starts(w.contacts);
  const auto it = std::find(starts.begin(), starts.end(), w.first);
  ASSERT_NE(it, starts.end());
  ASSERT_LT(it + 2, starts.end());
  EXPECT_EQ(*(it + 2), w.last);
  EXPECT_GE(w.first, w.moving_frame);
  EXPECT_GT(w.moving_frame, 0);  // standing start: the hips are slow at first
  EXPECT_NEAR(w.frames(), 67, 5);
  const Motion c = cut(m, w);
  EXPECT_EQ(c.frames, w.frames());
}

// Issue 24: Bandai's walk_active_001 has a contact run of Foot_L split by a 3-frame gap, [46, 54)
// and [57, 60); counted as a touchdown it made an 11-frame stride and cut the window at [17, 57],
// whose forward displacement was 198.9 cm against 253 and 263 for the style's two other takes.
// The fragment is joined to its contact (a note names the clip) and the window spans two real
// strides.
TEST(Segment, ContactFragmentIsMergedNotCountedAsAStride) {
  const Motion& m = bandai("dataset-2_walk_active_001.bvh");
  const int left = resolve_foot(*m.skeleton, "left");
  const GaitWindow w = find_gait_window(m, left, {}, "dataset-2_walk_active_001.bvh");
  EXPECT_EQ(w.first, 17);
  EXPECT_EQ(w.last, 77);
  EXPECT_EQ(w.strides, (std::vector<int>{29, 31}));
  EXPECT_EQ(w.median_stride, 30);
  ASSERT_EQ(w.notes.size(), 1u);
  EXPECT_THAT(w.notes[0], AllOf(HasSubstr("dataset-2_walk_active_001.bvh"),
                                HasSubstr("stride 46 -> 57 (11 frames)"),
                                HasSubstr("contact [57, 60) joined to [46, 54)")));
  const auto starts = contact_starts(w.contacts);
  EXPECT_EQ(std::count(starts.begin(), starts.end(), 57), 0);
  const Eigen::Vector2d d = window_displacement(cut(m, w), body_root(m), 2);
  EXPECT_NEAR(d.x(), 298.5, 0.5);  // was 198.9 over [17, 57]
  EXPECT_NEAR(d.y(), -7.2, 0.5);
  // The other two takes of the style were and stay regular: no note, their windows as before.
  for (const auto& [file, first, last] :
       std::vector<std::tuple<std::string, int, int>>{{"dataset-2_walk_active_002.bvh", 2, 62},
                                                      {"dataset-2_walk_active_003.bvh", 6, 66}}) {
    const Motion& o = bandai(file);
    const GaitWindow ow = find_gait_window(o, resolve_foot(*o.skeleton, "left"), {}, file);
    EXPECT_TRUE(ow.notes.empty()) << file;
    EXPECT_EQ(ow.first, first) << file;
    EXPECT_EQ(ow.last, last) << file;
  }
}

// The 26 walks of the demo's family (group A) have no implausible stride: segmentation leaves
// them as they were (gmi demo --walk's table does not move).
TEST(Segment, GroupAWalksHaveNoImplausibleStride) {
  for (const std::string& file : gmi::test::group_a()) {
    const Motion& m = bandai(file);
    const GaitWindow w = find_gait_window(m, resolve_foot(*m.skeleton, "left"), {}, file);
    EXPECT_TRUE(w.notes.empty()) << file << ": " << (w.notes.empty() ? "" : w.notes[0]);
    for (int d : w.strides)
      if (w.median_stride > 0) {
        EXPECT_GE(d, kShortStride * w.median_stride) << file;
        EXPECT_LE(d, kLongStride * w.median_stride) << file;
      }
  }
}

// A walk along x at 100 cm/s whose foot stays put on the floor at (0, h, 0): contact runs where
// h = 0 (10 frames each, from each given touchdown frame, or 3 frames for a fragment).
Motion gait_track(int frames, const std::vector<std::pair<int, int>>& runs) {
  std::vector<SkeletonJoint> js(2);
  js[0].name = "Root";
  js[1].name = "Foot_L";
  js[1].parent = 0;
  Motion m = Motion::rest(std::make_shared<const Skeleton>(js), frames, 1.0 / 30);
  for (int f = 0; f < frames; ++f) {
    const double x = 100.0 * f / 30;
    m.translation(f, 0) = Vec3(x, 90, 0);
    double h = 20;
    for (const auto& [start, length] : runs)
      if (f >= start && f < start + length) h = 0;
    m.translation(f, 1) = Vec3(-x, h - 90, 0);
  }
  return m;
}

TEST(Segment, FragmentBeforeAContactIsDroppedAndALongStrideIsSkipped) {
  // Touchdowns 10, 40, 62 (a 3-frame fragment), 70, 100, 130: the shortest stride 62 -> 70 goes by
  // dropping the fragment (40 -> 70 is 30 frames, the median; joining 70 to it would make 62 ->
  // 100, 38); then 10 -> 40 -> 70 is the window.
  const Motion a = gait_track(150, {{10, 10}, {40, 10}, {62, 3}, {70, 10}, {100, 10}, {130, 10}});
  const GaitWindow wa = find_gait_window(a, 1, {}, "fragment.bvh");
  EXPECT_EQ(wa.first, 10);
  EXPECT_EQ(wa.last, 70);
  ASSERT_EQ(wa.notes.size(), 1u);
  EXPECT_THAT(wa.notes[0], AllOf(HasSubstr("fragment.bvh"),
                                 HasSubstr("contact [62, 65) dropped before [70, 80)")));
  // Touchdowns 10, 70 (a contact missed), 100, 130, 160, 190: strides 60, 30, 30, 30, 30; the
  // first is over 1.6 x the median 30, so the window starts after it.
  const Motion b = gait_track(210, {{10, 10}, {70, 10}, {100, 10}, {130, 10}, {160, 10}, {190, 10}});
  const GaitWindow wb = find_gait_window(b, 1, {}, "missed.bvh");
  EXPECT_EQ(wb.first, 70);
  EXPECT_EQ(wb.last, 130);
  ASSERT_EQ(wb.notes.size(), 1u);
  EXPECT_THAT(wb.notes[0], AllOf(HasSubstr("missed.bvh"), HasSubstr("stride 10 -> 70 (60 frames)"),
                                 HasSubstr("the window starts after it")));
  // Strides 30, 30, 60, 30, 30, 60, 30, 30 (median 30): every 3 consecutive ones hold a long one,
  // so 3 strides are refused, naming the clip.
  const Motion c = gait_track(330, {{10, 10}, {40, 10}, {70, 10}, {130, 10}, {160, 10}, {190, 10},
                                    {250, 10}, {280, 10}, {310, 10}});
  SegmentSettings three;
  three.strides = 3;
  EXPECT_THAT([&] { find_gait_window(c, 1, three, "gappy.bvh"); },
              ::testing::ThrowsMessage<Error>(AllOf(
                  HasSubstr("gappy.bvh"), HasSubstr("no 3 consecutive plausible strides"))));
}

TEST(Segment, NoContactNamesTheFootAndThresholds) {
  const Motion& m = bandai("dataset-2_walk_normal_007.bvh");
  const int head = m.skeleton->index("Head");  // never slow: walks at about 1.2 m/s
  EXPECT_THAT([&] { find_gait_window(m, head, {}, "walk_normal_007.bvh"); },
              ::testing::ThrowsMessage<Error>(AllOf(
                  HasSubstr("walk_normal_007.bvh"), HasSubstr("no contact found for foot 'Head'"),
                  HasSubstr("within 8 units"), HasSubstr("below 30 units/s"))));
}

TEST(Segment, TooFewStridesIsAnError) {
  const Motion& m = bandai("dataset-2_walk-turn-right_normal_001.bvh");  // 100 frames
  SegmentSettings s;
  s.strides = 5;
  EXPECT_THAT([&] { find_gait_window(m, resolve_foot(*m.skeleton, "left"), s, "turn_right_001"); },
              ::testing::ThrowsMessage<Error>(AllOf(HasSubstr("touchdowns of foot 'Foot_L'"),
                                                    HasSubstr("need 6 for 5 strides"))));
}

TEST(Segment, StandingClipNeverMoves) {
  const Motion m = foot_track(std::vector<double>(40, 0.0));
  EXPECT_THAT([&] { find_gait_window(m, 1, {}, "still.bvh"); },
              ::testing::ThrowsMessage<Error>(HasSubstr("never moves faster than 40")));
}

TEST(Segment, InvalidSettingsNameTheField) {
  SegmentSettings s;
  s.strides = 0;
  EXPECT_THAT([&] { s.validate(); }, ::testing::ThrowsMessage<Error>(HasSubstr("strides = 0")));
  s.strides = 2;
  s.contacts.height = -1;
  EXPECT_THAT([&] { s.validate(); }, ::testing::ThrowsMessage<Error>(HasSubstr("height = -1")));
}


// The contact thresholds' defaults follow the body's size (body_scale, docs/method.md 4): the
// Bandai skeleton is the reference, exactly (its clips keep 8 cm and 30 cm/s to the bit); the CMU
// skeletons are in units of 5.64 cm (and one copy in metres).
TEST(BodyScale, BandaiIsTheReferenceExactly) {
  for (const std::string& f : gmi::test::group_a()) {
    SCOPED_TRACE(f);
    const Skeleton& s = *bandai(f).skeleton;
    // Foot_L (40.9854) + LowerLeg_L (39.0811) + UpperLeg_L (6.83086, the hip offset): Hips has
    // three children, so the leg stops there.
    EXPECT_NEAR(leg_length(s), 6.83086 + 39.0811 + 40.9854, 1e-4);
    EXPECT_EQ(leg_length(s), kReferenceLegLength) << std::setprecision(17) << leg_length(s);
    EXPECT_EQ(body_scale(s), 1.0);
    const ContactSettings r = ContactSettings{}.resolved(s);
    EXPECT_EQ(*r.height, 8.0);
    EXPECT_EQ(*r.speed, 30.0);
  }
  ContactSettings given;
  given.height = 5;
  EXPECT_EQ(*given.resolved(*bandai("dataset-2_walk_normal_001.bvh").skeleton).height, 5.0)
      << "a threshold given is in file units";
  EXPECT_EQ(body_scale(*named({"Hips", "Spine", "Head"})), 1.0) << "no feet: file units";
}

TEST(BodyScale, CmuSkeletonsInTheirUnitsAndInMetres) {
  const Motion cmu = load_bvh(gmi::test::mocap("cmu-via-bvh11/131_01.bvh"));
  const Motion metres = load_bvh(gmi::test::mocap("cmu-via-bvh11/scaled_131_01.bvh"));
  const Motion assimp = load_bvh(gmi::test::mocap("cmu-via-assimp/01_01.bvh"));
  // LeftAnkle 6.92269 + LeftKnee 7.28989 + LeftHip 2.18388 + LHipJoint 0, and the right leg's
  // 6.97181 + 7.20892 + 2.14764: 16.3624 units.
  EXPECT_NEAR(leg_length(*cmu.skeleton), 16.36242, 1e-4);
  EXPECT_NEAR(leg_length(*metres.skeleton), 0.923561, 1e-5);
  EXPECT_NEAR(leg_length(*assimp.skeleton), 17.18478, 1e-4);
  // In metres: the leg over the CMU units' is the files' own scale (README: 1 unit = 5.644 cm).
  EXPECT_NEAR(leg_length(*metres.skeleton) / leg_length(*cmu.skeleton), 0.05644, 2e-5);
  EXPECT_NEAR(*ContactSettings{}.resolved(*cmu.skeleton).height, 8 * 16.36242 / 86.897373, 1e-4);
}

// Runs of a clip's feet as text, ends clamped to `frames` (for comparing two copies of a clip).
std::string runs_of(const Motion& m, int frames) {
  const auto feet = *guess_feet(*m.skeleton);
  std::string t;
  for (int f : {feet.left, feet.right}) {
    for (const ContactRun& r : detect_contacts(m, f))
      t += "[" + std::to_string(r.start) + "," + std::to_string(std::min(r.end, frames)) + ")";
    t += "; ";
  }
  return t;
}

// CMU 131_01 "Start Walk Stop" at 120 fps (units of 5.64 cm). With the thresholds in file units as
// gmi had them (8 units = 45 cm, 30 units/s = 1.7 m/s) the left ankle's runs merged steps, up to
// [225, 510): 2.4 s; with the body-scaled defaults no stance inside the clip lasts more than 0.75 s
// (the Bandai walks' stances: 8 to 25 frames at 30 fps, at most 0.83 s). The copy in metres gave
// one run of the whole clip per foot; now exactly the runs in CMU units (it has one more frame).
TEST(Contacts, CmuWalkStancesLikeTheBandaiWalksInAnyUnits) {
  const Motion m = load_bvh(gmi::test::mocap("cmu-via-bvh11/131_01.bvh"));
  const auto feet = *guess_feet(*m.skeleton);
  ContactSettings file_units;
  file_units.height = 8;
  file_units.speed = 30;
  int longest_before = 0;
  for (const ContactRun& r : detect_contacts(m, feet.left, file_units))
    longest_before = std::max(longest_before, r.start > 0 && r.end < m.frames ? r.length() : 0);
  EXPECT_EQ(longest_before, 285);
  for (int f : {feet.left, feet.right}) {
    const auto runs = detect_contacts(m, f);
    ASSERT_GE(runs.size(), 7u);
    for (const ContactRun& r : runs)
      if (r.start > 0 && r.end < m.frames) {
        EXPECT_LE(r.length(), 90) << r.start;  // 0.75 s
      }
  }
  const Motion metres = load_bvh(gmi::test::mocap("cmu-via-bvh11/scaled_131_01.bvh"));
  ASSERT_EQ(metres.frames, m.frames + 1);
  EXPECT_EQ(runs_of(metres, m.frames), runs_of(m, m.frames));
  const auto whole = detect_contacts(metres, feet.left, file_units);
  ASSERT_EQ(whole.size(), 1u);
  EXPECT_EQ(whole[0].length(), metres.frames) << "8 file units in metres: always in contact";
}

// CMU 01_01, ten two-footed hops (the mocap README's flight phases start at frames about 226, 428,
// 595, 783, 1284, 1547, 1776, 2214, 2431, 2632): with the body-scaled defaults each foot's contact
// ends within 10 frames before each of them; in file units two hops merged into [2, 438).
TEST(Contacts, CmuHopsTakeOffWhereTheReadmeSays) {
  const Motion m = load_bvh(gmi::test::mocap("cmu-via-assimp/01_01.bvh"));
  const auto feet = *guess_feet(*m.skeleton);
  for (int f : {feet.left, feet.right}) {
    SCOPED_TRACE(m.skeleton->joint(f).name);
    const auto runs = detect_contacts(m, f);
    for (int flight : {226, 428, 595, 783, 1284, 1547, 1776, 2214, 2431, 2632}) {
      const bool ends_there = std::any_of(runs.begin(), runs.end(), [&](const ContactRun& r) {
        return r.end <= flight && r.end >= flight - 10;
      });
      EXPECT_TRUE(ends_there) << flight;
    }
  }
  ContactSettings file_units;
  file_units.height = 8;
  file_units.speed = 30;
  EXPECT_EQ(detect_contacts(m, feet.left, file_units)[0].end, 438);
}

}  // namespace
}  // namespace gmi::align
