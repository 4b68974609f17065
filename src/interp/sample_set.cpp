#include "gmi/interp/sample_set.hpp"

#include <cmath>
#include <set>

#include "gmi/align/align.hpp"
#include "gmi/align/facing.hpp"
#include "gmi/align/root.hpp"
#include "gmi/core/error.hpp"
#include "gmi/interp/extract.hpp"
#include "gmi/motion/bvh_io.hpp"

namespace gmi {

namespace {

std::string clip_where(const Manifest& m, const ManifestClip& c) {
  return at(m.path.empty() ? std::string("<manifest>") : m.path.string(), c.line) + ": clip '" +
         c.name + "'";
}

// Joints strictly above `joint` (its ancestors).
std::set<int> ancestors(const Skeleton& sk, int joint) {
  std::set<int> out;
  for (int p = sk.parent(joint); p >= 0; p = sk.parent(p)) out.insert(p);
  return out;
}

// 1. Loads every clip, checks that they share one skeleton and cuts their windows (the manifest's
// frames, or a gait window). Fills s.names and s.skeleton; returns the clips as loaded.
std::vector<Motion> load_clips(const Manifest& manifest, SampleSet& s, Progress& progress) {
  const int N = static_cast<int>(manifest.clips.size());
  progress.stage("loading clips", N);
  std::vector<Motion> raw;
  for (int i = 0; i < N; ++i) {
    const auto& c = manifest.clips[i];
    Motion m;
    try {
      m = load_bvh(c.file, manifest.up);
    } catch (const Error& e) {
      fail(clip_where(manifest, c), std::string("cannot load: ") + e.what());
    }
    if (!raw.empty()) {
      std::string why;
      if (!raw[0].skeleton->same_topology(*m.skeleton, &why))
        fail(clip_where(manifest, c),
             "skeleton differs from clip '" + manifest.clips[0].name + "': " + why,
             "all samples of a family must share one skeleton");
      m.skeleton = raw[0].skeleton;  // one shared skeleton (topology checked)
    }
    if (c.frames) {
      auto [a, b] = *c.frames;
      if (b > m.frames)
        fail(clip_where(manifest, c), "frames [" + std::to_string(a) + ", " + std::to_string(b) +
                                          ") exceed the clip's " + std::to_string(m.frames) +
                                          " frames");
      m = slice(m, a, b);
    } else if (manifest.alignment.gait) {
      align::SegmentSettings seg;
      seg.strides = manifest.alignment.strides;
      seg.contacts.height = manifest.alignment.contact_height;
      seg.contacts.speed = manifest.alignment.contact_speed;
      const std::string& foot_name = manifest.alignment.segment_foot == "left"
                                         ? manifest.alignment.foot_left
                                         : manifest.alignment.foot_right;
      seg.foot_hint = "[alignment] foot_left, foot_right";
      seg.thresholds_hint = "[alignment] contact_height, contact_speed";
      int foot = align::resolve_foot(
          *m.skeleton, foot_name.empty() ? manifest.alignment.segment_foot : foot_name,
          seg.foot_hint);
      auto w = align::find_gait_window(m, foot, seg, clip_where(manifest, c));
      m = align::cut(m, w);
    }
    std::vector<int> keys;
    const int first = c.frames ? c.frames->first : 0;
    for (int f : c.keyframes) {
      if (f - first >= m.frames)
        fail(clip_where(manifest, c), "keyframe " + std::to_string(f) + " is beyond the clip's " +
                                          std::to_string(first + m.frames) + " frames");
      keys.push_back(f - first);
    }
    s.keyframes.push_back(std::move(keys));
    raw.push_back(std::move(m));
    s.names.push_back(c.name);
    progress.step(i + 1);
  }
  s.skeleton = raw[0].skeleton;
  progress.finish(std::to_string(N) + " clips, " + std::to_string(s.skeleton->size()) + " joints");

  return raw;
}

// 2. Canonicalizes every clip to its window's control frame (the facing heading for gait windows,
// align/facing.hpp); the body root from the first clip (the same skeleton moves the same joints).
void canonicalize_clips(const std::vector<Motion>& raw, SampleSet& s) {
  s.body_root = align::body_root(raw[0]);
  const int gait_strides = s.manifest.extractor.gait_strides;
  for (const auto& m : raw)
    s.clips.push_back(align::canonicalize_window(m, s.body_root, gait_strides));
}

// 3. Control vectors (the manifest's, or measured by its extractor), checked distinct, and the
// scales per axis.
void measure_controls(const Manifest& manifest, SampleSet& s) {
  const int N = static_cast<int>(manifest.clips.size());
  const int D = manifest.dimension();
  const std::string mwhere = manifest.path.empty() ? "<manifest>" : manifest.path.string();
  s.controls.resize(N, D);
  for (int i = 0; i < N; ++i) {
    const auto& c = manifest.clips[i];
    if (c.control) {
      for (int d = 0; d < D; ++d) s.controls(i, d) = (*c.control)[d];
    } else {
      s.controls.row(i) =
          extract_control(s.clips[i], s.manifest.extractor, s.body_root, clip_where(manifest, c))
              .transpose();
    }
  }
  for (int i = 0; i < N; ++i)
    for (int j = i + 1; j < N; ++j)
      if ((s.controls.row(i) - s.controls.row(j)).norm() == 0)
        fail(mwhere,
             "clips '" + s.names[i] + "' and '" + s.names[j] + "' have the same control vector",
             "kriging needs distinct control vectors: remove one or change its control");
  // Scales: manifest, else the sample standard deviation of each axis.
  s.scales.resize(D);
  for (int d = 0; d < D; ++d) {
    if (!manifest.scales.empty()) {
      s.scales[d] = manifest.scales[d];
      continue;
    }
    double mean = s.controls.col(d).mean();
    double var = (s.controls.col(d).array() - mean).square().sum() / std::max(1, N - 1);
    if (!(var > 0))
      fail(mwhere, "control axis '" + manifest.axes[d] + "' has the same value in every clip",
           "drop the axis or vary it across samples");
    s.scales[d] = std::sqrt(var);
  }
  // A tiny scale (say 1e-308) overflows the normalized control u = c / scale: named here, not as a
  // geostat failure further on.
  for (int i = 0; i < N; ++i)
    for (int d = 0; d < D; ++d)
      if (!std::isfinite(s.controls(i, d) / s.scales[d]))
        fail(mwhere,
             "[control] scales: clip '" + s.names[i] + "': control / scale = " +
                 shortest(s.controls(i, d)) + " / " + shortest(s.scales[d]) +
                 " overflows on axis '" + manifest.axes[d] + "'",
             "give scales near the axes' spread, or leave 'scales' out (the samples' standard "
             "deviations)");
}

// 4. The reference (the manifest's, else the sample nearest the centroid in normalized units) and
// the rotation joints: the body root (its tilt) first, then every joint with rotation channels that
// is not an ancestor of the body root (those are static by the body root's definition).
void choose_reference(const Manifest& manifest, SampleSet& s) {
  const int N = static_cast<int>(manifest.clips.size());
  if (!manifest.reference.empty()) {
    for (int i = 0; i < N; ++i)
      if (s.names[i] == manifest.reference) s.reference = i;
  } else {
    Eigen::RowVectorXd centroid = s.controls.colwise().mean();
    double best = INFINITY;
    for (int i = 0; i < N; ++i) {
      double d = ((s.controls.row(i) - centroid).array() / s.scales.transpose().array())
                     .matrix()
                     .squaredNorm();
      if (d < best) best = d, s.reference = i;
    }
  }
  const auto above = ancestors(*s.skeleton, s.body_root);
  s.rotation_joints.push_back(s.body_root);
  for (int j = 0; j < s.skeleton->size(); ++j)
    if (j != s.body_root && !above.count(j) && s.skeleton->joint(j).has_rotation)
      s.rotation_joints.push_back(j);
}

// The alignment settings of the manifest (pose-distance window, DTW run length, gait contacts).
align::AlignSettings align_settings(const Manifest& manifest, const SampleSet& s) {
  align::AlignSettings as;
  as.distance.window = manifest.alignment.window;
  as.dtw.max_run = manifest.alignment.max_run;
  if (manifest.alignment.gait) {
    const std::string keys = "[alignment] foot_left, foot_right";
    int l = align::resolve_foot(
        *s.skeleton, manifest.alignment.foot_left.empty() ? "left" : manifest.alignment.foot_left,
        keys);
    const std::string& right = manifest.alignment.foot_right;
    int r = align::resolve_foot(*s.skeleton, right.empty() ? "right" : right, keys);
    as.contact_feet = {l, r};
    as.contacts.height = manifest.alignment.contact_height;
    as.contacts.speed = manifest.alignment.contact_speed;
  }
  return as;
}

// 5. Aligns every sample to the reference: warps, resampled clips and the mean pose distances.
void align_to_reference(const align::PoseFeatures& ref_features, const align::AlignSettings& as,
                        SampleSet& s, Progress& progress) {
  const int N = s.size();
  const Motion& ref = s.clips[s.reference];
  const int T = ref.frames;
  progress.stage("aligning to '" + s.names[s.reference] + "'", N);
  double before = 0, after = 0;
  for (int i = 0; i < N; ++i) {
    if (i == s.reference) {
      std::vector<double> id(T);
      for (int t = 0; t < T; ++t) id[t] = t;
      s.warps.emplace_back(std::move(id));
      s.aligned.push_back(ref);
    } else {
      align::AlignSettings ai = as;
      // The manifest's keyframes, rank by rank (the corners are implied).
      const auto& rk = s.keyframes[s.reference];
      const auto& sk = s.keyframes[i];
      const int last_s = s.clips[i].frames - 1;
      for (std::size_t k = 0; k < rk.size(); ++k) {
        const align::Keyframe key{rk[k], sk[k]};
        if (key == align::Keyframe{0, 0} || key == align::Keyframe{T - 1, last_s}) continue;
        ai.dtw.keyframes.push_back(key);
      }
      auto a = align::align(ref_features, ref, s.clips[i], ai, s.names[s.reference], s.names[i]);
      before += a.mean_distance_before;
      after += a.mean_distance_after;
      s.aligned.push_back(align::resample_along(s.clips[i], a.warp));
      s.warps.push_back(std::move(a.warp));
    }
    progress.step(i + 1);
  }
  if (N > 1) {
    s.mean_distance_before = before / (N - 1);
    s.mean_distance_after = after / (N - 1);
  }
  progress.finish("mean pose distance per frame " + std::to_string(s.mean_distance_before) +
                  " -> " + std::to_string(s.mean_distance_after));
}

// Pose vectors (PoseLayout) of one aligned clip q (T frames, the reference's timeline) with its
// warp: row t into values (T x C), its per-pose scalar into scalar (T).
void clip_pose_vectors(const SampleSet& s, const align::PoseFeatures& ref_features,
                       const align::AlignSettings& as, const Motion& q, const align::Warp& warp,
                       const std::string& name, Eigen::MatrixXd& values,
                       Eigen::VectorXd& scalar) {
  const Motion& ref = s.clips[s.reference];
  const int T = ref.frames;
  const PoseLayout layout = s.layout();
  values.setZero(T, layout.channels());
  scalar.setZero(T);
  const Vec3 up = up_vector(s.skeleton->up());
  auto ref_global = align::global_transforms(ref, s.body_root);
  auto states = align::root_states(q, s.body_root);
  auto g = align::global_transforms(q, s.body_root);
  auto inc = warp.increments();
  align::PoseFeatures features(q, as.distance, name);
  for (int t = 0; t < T; ++t) {
    auto row = values.row(t);
    for (int k = 0; k < PoseLayout::kRootChannels; ++k) row[k] = states(t, k);
    for (std::size_t k = 0; k < s.rotation_joints.size(); ++k) {
      const int j = s.rotation_joints[k];
      Quat r, rr;
      if (j == s.body_root) {
        r = align::tilt_of(g[t].rotation, up);
        rr = align::tilt_of(ref_global[t].rotation, up);
      } else {
        r = q.rotation(t, j);
        rr = ref.rotation(t, j);
      }
      Vec3 v = log_map(rr.conjugate() * r);
      row.segment<3>(layout.rotation(static_cast<int>(k))) = v.transpose();
    }
    row[layout.timing()] = t == 0 ? 0.0 : inc[t - 1];
    scalar[t] = align::pose_distance(features, t, ref_features, 0);
  }
}

// 6. Pose vectors (PoseLayout) and the per-pose scalar of every sample at every aligned frame.
void pose_vectors(const align::PoseFeatures& ref_features, const align::AlignSettings& as,
                  SampleSet& s) {
  const int N = s.size();
  const int T = s.clips[s.reference].frames;
  s.values.assign(T, Eigen::MatrixXd::Zero(N, s.layout().channels()));
  s.pose_scalar.assign(T, Eigen::VectorXd::Zero(N));
  Eigen::MatrixXd values;
  Eigen::VectorXd scalar;
  for (int i = 0; i < N; ++i) {
    clip_pose_vectors(s, ref_features, as, s.aligned[i], s.warps[i], s.names[i], values, scalar);
    for (int t = 0; t < T; ++t) {
      s.values[t].row(i) = values.row(t);
      s.pose_scalar[t][i] = scalar[t];
    }
  }
}

}  // namespace

SampleSet prepare_samples(const Manifest& manifest, Progress& progress) {
  manifest.validate();
  SampleSet s;
  s.manifest = manifest;
  // The extractor measures in the window's control frame, which for gait windows needs their
  // stride count (kept in the model with the extractor, for synthesized motions).
  s.manifest.extractor.gait_strides = gait_strides_of(manifest.alignment);
  const std::vector<Motion> raw = load_clips(manifest, s, progress);
  canonicalize_clips(raw, s);
  measure_controls(manifest, s);
  choose_reference(manifest, s);
  const align::AlignSettings as = align_settings(manifest, s);
  const Motion& ref = s.clips[s.reference];
  if (ref.frames < 2)
    fail(clip_where(manifest, manifest.clips[s.reference]), "reference has < 2 frames");
  const align::PoseFeatures ref_features(ref, as.distance, s.names[s.reference]);
  align_to_reference(ref_features, as, s, progress);
  pose_vectors(ref_features, as, s);
  return s;
}

}  // namespace gmi

namespace gmi {

AlignedClip align_clip(const SampleSet& s, const Motion& clip, const std::string& name) {
  const std::string& ref_name = s.names[s.reference];
  align::check_same_skeleton(s.clips[s.reference], clip, ref_name, name);
  const align::AlignSettings as = align_settings(s.manifest, s);
  const Motion& ref = s.clips[s.reference];
  const align::PoseFeatures ref_features(ref, as.distance, ref_name);
  AlignedClip out;
  const Motion canonical =
      align::canonicalize_window(clip, s.body_root, s.manifest.extractor.gait_strides);
  auto a = align::align(ref_features, ref, canonical, as, ref_name, name);
  out.aligned = align::resample_along(canonical, a.warp);
  out.warp = std::move(a.warp);
  Eigen::VectorXd scalar;
  clip_pose_vectors(s, ref_features, as, out.aligned, out.warp, name, out.values, scalar);
  return out;
}

}  // namespace gmi
