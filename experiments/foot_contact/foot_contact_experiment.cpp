// Experiment of issue 10 (not a timing benchmark): where a synthesized walk's planted foot slides,
// and what holding it does to the knee.
//
// The walk demo's foot sliding (eval::foot_sliding) was measured at the ankle joints (Bandai's
// Foot_L/R), and foot locking (align::lock_feet) held the ankle at its run's mean floor position:
// the synthesized walks slid less than the captured clips (0.31 against 1.98 cm per contact), whose
// ankles roll with the foot. This measures, on the 26 Bandai normal walks, leave-one-out
// (per-pose, the demo's settings), the horizontal travel per contact run of the ankle and of the
// toe joint (Toes_L/R) over the runs of each, and eval's planted figure (the toe while it is down,
// else the ankle), for the captured clips and the synthesized motions: raw
// (Synthesizer::set_foot_lock(false)), locked at the ankle alone with the hard leg limit (the lock
// gmi had: FootLockSettings::toes = false, soft = 0), locked at the toe with the hard limit
// (soft = 0), and locked as gmi synth does (toe, soft extension). With each: the mean pose error,
// and the knee: leg-frames straighter than 178 degrees, the largest change of the knee angle
// between two frames, and how many changes exceed 10 degrees (a knee that snaps straight when a
// held foot pulls the leg to full length).
// With a PNG path, draws the left foot of the first walk seen from the side (ankle and toe: floor
// travel along the walk against height, zoomed on its contact in the middle of the window) for the
// capture, the raw blend and the locked motion.
//   build/release/experiments/foot_contact/gmi_experiment_foot_contact [data folder, default
//   ../shared/data/mocap/bandai-namco-research-motiondataset] [figure.png]

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "gmi/align/contacts.hpp"
#include "gmi/align/foot_lock.hpp"
#include "gmi/core/io.hpp"
#include "gmi/eval/demo.hpp"
#include "gmi/eval/evaluate.hpp"
#include "gmi/metrics/foot_sliding.hpp"
#include "gmi/metrics/motion_metrics.hpp"
#include "gmi/interp/builder.hpp"
#include "gmi/runtime/extract.hpp"
#include "gmi/interp/manifest.hpp"
#include "gmi/interp/sample_set.hpp"
#include "gmi/runtime/synthesizer.hpp"
#include "gmi/plot/plot.hpp"

namespace fs = std::filesystem;

namespace {

struct Row {
  std::string name;
  gmi::FootSliding ankle, toe;
  double pose_error = 0;
  bool has_pose_error = false;
  int straight = 0, snaps = 0;
  double largest_change = 0;
};

// Knee angles (degrees, 180 = straight) of both legs: straight frames, largest frame-to-frame
// change, changes over 10 degrees.
void knee(const gmi::Motion& m, const std::vector<int>& ankles, Row& row) {
  const gmi::Skeleton& sk = *m.skeleton;
  const Eigen::MatrixXd P = gmi::joint_positions(m);
  auto pos = [&](int f, int j) { return gmi::Vec3(P.block<1, 3>(f, 3 * j).transpose()); };
  for (int foot : ankles) {
    const int kn = sk.parent(foot), hip = sk.parent(kn);
    double prev = -1;
    for (int f = 0; f < m.frames; ++f) {
      const gmi::Vec3 a = (pos(f, hip) - pos(f, kn)).normalized(), b = (pos(f, foot) - pos(f, kn)).normalized();
      const double angle = std::acos(std::clamp(a.dot(b), -1.0, 1.0)) * 180 / M_PI;
      if (angle > 178) ++row.straight;
      if (prev >= 0) {
        row.largest_change = std::max(row.largest_change, std::abs(angle - prev));
        if (std::abs(angle - prev) > 10) ++row.snaps;
      }
      prev = angle;
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  const fs::path data =
      argc > 1 ? fs::path(argv[1])
               : fs::path("../shared/data/mocap/bandai-namco-research-motiondataset");
  const fs::path dir = fs::temp_directory_path() / "gmi_experiment_foot_contact";
  fs::create_directories(dir);
  const fs::path manifest_path = dir / "walk.toml";
  gmi::write_file_atomic(manifest_path, gmi::eval::walk_manifest_text(data));
  gmi::SilentProgress quiet;
  const gmi::Manifest manifest = gmi::load_manifest(manifest_path);
  const gmi::SampleSet samples = gmi::prepare_samples(manifest, quiet);
  const gmi::Skeleton& sk = *samples.skeleton;
  const std::vector<int> ankles{gmi::align::resolve_foot(sk, "left"),
                                gmi::align::resolve_foot(sk, "right")};
  const std::vector<int> toes{sk.index("Toes_L"), sk.index("Toes_R")};
  const gmi::FootSlidingSettings fss;
  const int N = samples.size();
  gmi::BuildSettings bs = gmi::BuildSettings::from(manifest);
  bs.variogram.p.fixed = gmi::choose_p(samples, bs);
  gmi::PoseErrorSettings pes;
  pes.gait_strides = gmi::gait_strides_of(manifest.alignment);

  gmi::align::FootLockSettings old_lock, toe_hard;
  old_lock.toes = false;
  old_lock.soft = 0;
  toe_hard.soft = 0;
  std::vector<Row> rows(5);
  rows[0].name = "captured";
  rows[1].name = "raw blend";
  rows[2].name = "ankle, hard limit (before)";
  rows[3].name = "toe, hard limit";
  rows[4].name = "toe, soft (gmi's)";
  auto measure = [&](Row& row, const gmi::Motion& m, const gmi::Motion* captured) {
    row.ankle += gmi::foot_sliding(m, ankles, fss);
    row.toe += gmi::foot_sliding(m, toes, fss);
    knee(m, ankles, row);
    if (captured) {
      row.pose_error += gmi::pose_error(m, *captured, samples.body_root, pes) / N;
      row.has_pose_error = true;
    }
  };
  for (const gmi::Motion& m : samples.clips) measure(rows[0], m, nullptr);

  gmi::plot::Figure figure(1500, 520, 1, 3);
  // Side view of the left ankle and toe: travel along the walk's start-to-end direction, height.
  auto side_view = [&](gmi::plot::Axes& ax, const gmi::Motion& m, const std::string& title) {
    const Eigen::MatrixXd P = gmi::joint_positions(m);
    const gmi::Vec3 up = gmi::up_vector(sk.up());
    const int root = samples.body_root;
    gmi::Vec3 dir = (P.block<1, 3>(m.frames - 1, 3 * root) - P.block<1, 3>(0, 3 * root)).transpose();
    dir = (dir - dir.dot(up) * up).normalized();
    for (int k = 0; k < 2; ++k) {
      const int j = k == 0 ? ankles[0] : toes[0];
      std::vector<double> x, y;
      for (int f = 0; f < m.frames; ++f) {
        const gmi::Vec3 p = P.block<1, 3>(f, 3 * j).transpose();
        x.push_back(p.dot(dir));
        y.push_back(p.dot(up));
      }
      gmi::plot::LineOptions lo;
      lo.label = k == 0 ? "ankle (Foot_L)" : "toe (Toes_L)";
      lo.markers = true;
      ax.line(x, y, lo);
    }
    ax.set_title(title);
    ax.set_xlabel("along the walk, cm");
    ax.set_ylabel("height, cm");
    ax.set_xlim(140, 190);  // the left foot's contact in the middle of the window
    ax.set_ylim(0, 30);
  };
  for (int x = 0; x < N; ++x) {
    bs.subset.clear();
    for (int i = 0; i < N; ++i)
      if (i != x) bs.subset.push_back(i);
    gmi::Synthesizer syn(gmi::build_model(samples, bs, quiet));
    const Eigen::VectorXd c = samples.controls.row(x).transpose();
    const gmi::Motion locked = syn.synthesize(c);
    syn.set_foot_lock(false);
    const gmi::Motion raw = syn.synthesize(c);
    gmi::Motion ankle = raw, hard = raw;
    gmi::align::lock_feet(ankle, ankles, old_lock);
    gmi::align::lock_feet(hard, ankles, toe_hard);
    const gmi::Motion& truth = samples.clips[x];
    measure(rows[1], raw, &truth);
    measure(rows[2], ankle, &truth);
    measure(rows[3], hard, &truth);
    measure(rows[4], locked, &truth);
    if (x == 0 && argc > 2) {
      side_view(figure.axes(0, 0), truth, "captured " + samples.names[0]);
      side_view(figure.axes(0, 1), raw, "per-pose leave-one-out, raw blend");
      side_view(figure.axes(0, 2), locked, "the same, feet locked (toe, else ankle)");
    }
  }
  std::printf("| motion | ankle cm/contact (runs) | toe | planted (eval's) | pose error cm | knee: "
              "frames > 178 deg | largest change deg/frame | changes > 10 deg |\n"
              "|---|---|---|---|---|---|---|---|\n");
  for (const Row& r : rows)
    std::printf("| %s | %.2f (%d) | %.2f (%d) | %.2f (%d) | %s | %d | %.1f | %d |\n",
                r.name.c_str(), r.ankle.per_contact(), r.ankle.contacts, r.toe.per_contact(),
                r.toe.contacts, r.ankle.planted_per_contact(), r.ankle.planted_contacts,
                r.has_pose_error ? std::to_string(r.pose_error).substr(0, 5).c_str() : "-",
                r.straight, r.largest_change, r.snaps);
  if (argc > 2) {
    figure.set_title(
        "The left foot's middle contact seen from the side, first of the 26 Bandai walks (dots: "
        "frames)");
    figure.save(argv[2]);
    std::printf("figure: %s\n", argv[2]);
  }
  fs::remove_all(dir);
  return 0;
}
