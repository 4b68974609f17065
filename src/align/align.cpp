#include "gmi/align/align.hpp"

#include <algorithm>
#include <cassert>

#include "gmi/core/error.hpp"

namespace gmi::align {

void check_same_skeleton(const Motion& reference, const Motion& sample,
                         const std::string& reference_name, const std::string& sample_name) {
  if (!reference.skeleton || !sample.skeleton)
    fail(reference.skeleton ? sample_name : reference_name, "clip has no skeleton");
  std::string why;
  if (!reference.skeleton->same_topology(*sample.skeleton, &why))
    fail(sample_name, "skeleton differs from the reference '" + reference_name + "': " + why,
         "all clips of a family must share joint names and hierarchy");
  if (reference.skeleton->up() != sample.skeleton->up())
    fail(sample_name, "up axis differs from the reference '" + reference_name + "'");
}

Motion resample_along(const Motion& sample, const Warp& warp) {
  Motion out;
  out.skeleton = sample.skeleton;
  out.frame_time = sample.frame_time;
  out.frames = warp.frames();
  const std::size_t n = static_cast<std::size_t>(out.frames) * sample.joints();
  out.translations.resize(n);
  out.rotations.resize(n);
  const double last = sample.frames - 1;
  for (int t = 0; t < out.frames; ++t) {
    const double s = warp.values()[t];
    assert(s >= -1e-9 && s <= last + 1e-9);
    sample_pose(sample, std::clamp(s, 0.0, last), &out.translation(t, 0), &out.rotation(t, 0));
  }
  return out;
}

Alignment align(const Motion& reference, const Motion& sample, const AlignSettings& settings,
                const std::string& reference_name, const std::string& sample_name) {
  check_same_skeleton(reference, sample, reference_name, sample_name);
  const PoseFeatures ref(reference, settings.distance, reference_name);
  return align(ref, reference, sample, settings, reference_name, sample_name);
}

Alignment align(const PoseFeatures& ref, const Motion& reference, const Motion& sample,
                const AlignSettings& settings, const std::string& reference_name,
                const std::string& sample_name) {
  check_same_skeleton(reference, sample, reference_name, sample_name);
  const PoseFeatures smp(sample, settings.distance, sample_name);
  const Eigen::MatrixXd cost = pose_distance_matrix(ref, smp);

  DtwSettings dtw_settings = settings.dtw;
  if (!settings.contact_feet.empty()) {
    const auto keys = contact_keyframes(reference, sample, settings.contact_feet, settings.contacts,
                                        dtw_settings.max_run);
    dtw_settings.keyframes.insert(dtw_settings.keyframes.end(), keys.begin(), keys.end());
    std::sort(dtw_settings.keyframes.begin(), dtw_settings.keyframes.end());
    dtw_settings.keyframes.erase(
        std::unique(dtw_settings.keyframes.begin(), dtw_settings.keyframes.end()),
        dtw_settings.keyframes.end());
  }

  Alignment a;
  a.keyframes = dtw_settings.keyframes;
  a.path = dtw(cost, dtw_settings, "aligning '" + sample_name + "' to '" + reference_name + "'");
  // The explicit keyframes (a manifest's per-clip keyframes) are kept exactly by the warp; the
  // contact keyframes of gait families only constrain the path.
  a.warp = Warp::from_path(a.path, reference.frames, sample.frames, settings.dtw.keyframes);
  a.length_ratio = static_cast<double>(sample.frames - 1) / (reference.frames - 1);
  const Motion before = resample_along(sample, Warp::uniform(reference.frames, sample.frames));
  const Motion after = resample_along(sample, a.warp);
  a.mean_distance_before =
      mean_frame_distance(ref, PoseFeatures(before, settings.distance, sample_name));
  a.mean_distance_after =
      mean_frame_distance(ref, PoseFeatures(after, settings.distance, sample_name));
  return a;
}

}  // namespace gmi::align
