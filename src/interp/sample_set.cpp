#include "gmi/interp/sample_set.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "gmi/align/align.hpp"
#include "gmi/align/facing.hpp"
#include "gmi/align/root.hpp"
#include "gmi/core/error.hpp"
#include "gmi/core/limits.hpp"
#include "gmi/gltf/gltf.hpp"
#include "gmi/runtime/extract.hpp"
#include "gmi/runtime/synthesizer.hpp"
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
      if (gltf::is_gltf_path(c.file)) {
        gltf::ReadOptions ro;
        ro.animation = c.animation;
        ro.scale = units_per_metre(manifest.length_unit);
        ro.up = manifest.up;
        m = gltf::read(c.file, ro).motion;
      } else {
        m = load_bvh(c.file, manifest.up);
      }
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
      for (const std::string& note : w.notes) progress.warn(note);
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
    s.takes.push_back({c.name});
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

// 3. Control vectors (the manifest's, or measured by its extractor) and the scales per axis (over
// the distinct control vectors). Returns the groups of clips with equal control vectors (repeated
// takes, two or more each, manifest order), which merge_takes makes one sample each.
std::vector<std::vector<int>> measure_controls(const Manifest& manifest, SampleSet& s) {
  const int N = static_cast<int>(manifest.clips.size());
  const int D = manifest.dimension();
  const std::string mwhere = manifest.path.empty() ? "<manifest>" : manifest.path.string();
  s.controls.resize(N, D);
  for (int i = 0; i < N; ++i) {
    const auto& c = manifest.clips[i];
    if (c.control) {
      for (int d = 0; d < D; ++d) s.controls(i, d) = (*c.control)[d];
    } else {
      // The measured axes first (the extractor's), then the declared ones (docs/method.md 1).
      const int k = manifest.measured();
      if (k > 0)
        s.controls.row(i).head(k) =
            extract_control(s.clips[i], s.manifest.extractor, s.body_root, clip_where(manifest, c))
                .transpose();
      for (int d = k; d < D; ++d)
        s.controls(i, d) = c.declared_values[static_cast<std::size_t>(d - k)];
    }
  }
  std::vector<std::vector<int>> groups;
  std::vector<int> distinct;
  std::vector<char> taken(static_cast<std::size_t>(N), 0);
  for (int i = 0; i < N; ++i) {
    if (taken[static_cast<std::size_t>(i)]) continue;
    distinct.push_back(i);
    std::vector<int> g{i};
    for (int j = i + 1; j < N; ++j)
      if (!taken[static_cast<std::size_t>(j)] && s.controls.row(i) == s.controls.row(j)) {
        g.push_back(j);
        taken[static_cast<std::size_t>(j)] = 1;
      }
    if (g.size() > 1) groups.push_back(std::move(g));
  }
  if (static_cast<int>(distinct.size()) < D + 2)
    fail(mwhere,
         std::to_string(distinct.size()) + " distinct control vector(s) among " +
             std::to_string(N) + " clips for " + std::to_string(D) +
             " control axes: the linear trend needs at least D + 2 = " + std::to_string(D + 2),
         "repeated takes (equal control vectors) count once: add samples or remove axes");
  // Scales: manifest, else the sample standard deviation of each axis over the distinct vectors.
  s.scales.resize(D);
  const int n = static_cast<int>(distinct.size());
  Eigen::MatrixXd u(n, D);
  for (int k = 0; k < n; ++k) u.row(k) = s.controls.row(distinct[static_cast<std::size_t>(k)]);
  for (int d = 0; d < D; ++d) {
    if (!manifest.scales.empty()) {
      s.scales[d] = manifest.scales[d];
      continue;
    }
    double mean = u.col(d).mean();
    double var = (u.col(d).array() - mean).square().sum() / std::max(1, n - 1);
    if (!(var > 0))
      fail(mwhere, "control axis '" + manifest.axes[d] + "' has the same value in every clip",
           "drop the axis or vary it across samples");
    s.scales[d] = std::sqrt(var);
  }
  return groups;
}

// 3b. Distances are taken of the normalized controls c / scale: each finite scale and every
// normalized control within limits::kMaxCoordinate, so that no squared distance overflows (controls
// times 1e298 with scales = [1, 1] crashed the build).
void check_normalized_controls(const Manifest& manifest, const SampleSet& s) {
  const std::string mwhere = manifest.path.empty() ? "<manifest>" : manifest.path.string();
  for (Eigen::Index d = 0; d < s.controls.cols(); ++d) {
    const std::string axis = "control axis '" + manifest.axes[static_cast<std::size_t>(d)] + "'";
    if (!(std::isfinite(s.scales[d]) && s.scales[d] > 0))
      fail(mwhere, axis + ": its scale (the samples' standard deviation) overflows a double",
           "give the controls in a smaller unit, or set [control] scales");
    for (Eigen::Index i = 0; i < s.controls.rows(); ++i) {
      const double c = s.controls(i, d), u = c / s.scales[d];
      if (!(std::abs(u) <= limits::kMaxCoordinate))
        fail(clip_where(manifest, manifest.clips[static_cast<std::size_t>(i)]),
             axis + " = " + shortest(c) + " is " + shortest(std::abs(u)) + " times its scale " +
                 shortest(s.scales[d]) + "; distances are computed up to " +
                 shortest(limits::kMaxCoordinate) + " scales",
             "give the controls in a smaller unit, or a larger [control] scales entry");
    }
  }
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

// A motion on its own timeline from its aligned frames (T, the reference's timeline) and warp, as
// the synthesizer plays one (docs/method.md 7): round(A(T-1)) + 1 frames, frame f showing the
// aligned pose at A^{-1}(f A(T-1) / (frames - 1)), so the first and last are aligned frames 0 and
// T - 1.
Motion replay_along(const Motion& aligned, const align::Warp& warp) {
  const double end = warp.values().back();
  const int F = std::max(2, static_cast<int>(std::lround(end)) + 1);
  Motion out = Motion::rest(aligned.skeleton, F, aligned.frame_time);
  const auto J = static_cast<std::size_t>(aligned.joints());
  for (int f = 0; f < F; ++f)
    sample_pose(aligned, warp.inverse(f * end / (F - 1)), &out.translations[f * J],
                &out.rotations[f * J]);
  return out;
}

// 7. Repeated takes (clips with equal control vectors; docs/method.md "Repeated takes") become one
// sample each: its pose vectors the mean of the takes' at every aligned frame (root state,
// rotations relative to the reference, time increments: the mean warp), its aligned motion that
// mean decoded against the reference, its clip the aligned mean replayed along the mean warp. The
// other takes are dropped. When the reference is among the takes, the aligned mean becomes the
// reference (on the reference timeline) and every sample's pose vectors are built again against
// it.
void merge_takes(const std::vector<std::vector<int>>& groups, const align::AlignSettings& as,
                 SampleSet& s) {
  const int T = s.frames();
  const int C = s.channels();
  const auto J = static_cast<std::size_t>(s.skeleton->size());
  const PoseDecoder decoder(s.clips[s.reference], s.body_root, s.rotation_joints);
  const std::vector<int> ref_keys = s.keyframes[s.reference];
  std::vector<char> drop(static_cast<std::size_t>(s.size()), 0);
  std::vector<Eigen::MatrixXd> means;  // per group: T x C, the mean pose vectors
  bool new_reference = false;
  for (const auto& g : groups) {
    const int i0 = g[0];
    const double n = static_cast<double>(g.size());
    Eigen::MatrixXd q = Eigen::MatrixXd::Zero(T, C);
    Motion mean = Motion::rest(s.skeleton, T, s.clips[s.reference].frame_time);
    std::vector<double> a(static_cast<std::size_t>(T), 0.0);
    for (int t = 0; t < T; ++t) {
      for (int k : g) {
        q.row(t) += s.values[t].row(k) / n;
        a[t] += s.warps[k].values()[t] / n;
      }
      decoder.decode(t, q.row(t).transpose(), &mean.translations[t * J], &mean.rotations[t * J]);
    }
    means.push_back(std::move(q));
    align::Warp warp(std::move(a));
    bool has_reference = false;
    std::string name;
    std::vector<std::string> takes;
    for (int k : g) {
      has_reference = has_reference || k == s.reference;
      name += (name.empty() ? "" : "+") + s.names[k];
      takes.push_back(s.names[k]);
      if (k != i0) drop[static_cast<std::size_t>(k)] = 1;
    }
    if (has_reference) {
      s.clips[i0] = mean;
      s.keyframes[i0] = ref_keys;
      s.reference = i0;
      new_reference = true;
    } else {
      s.clips[i0] = replay_along(mean, warp);
      std::vector<int> keys;
      for (int t : ref_keys) keys.push_back(static_cast<int>(std::lround(warp(t))));
      s.keyframes[i0] = std::move(keys);
    }
    s.aligned[i0] = std::move(mean);
    s.warps[i0] = std::move(warp);
    s.names[i0] = name;
    s.takes[i0] = std::move(takes);
  }
  // Drop the other takes (indices shift; the reference's with them).
  const int N = s.size();
  std::vector<int> keep, new_index(static_cast<std::size_t>(N), -1);
  for (int i = 0; i < N; ++i)
    if (!drop[static_cast<std::size_t>(i)]) {
      new_index[static_cast<std::size_t>(i)] = static_cast<int>(keep.size());
      keep.push_back(i);
    }
  auto pick = [&](auto& v) {
    std::remove_reference_t<decltype(v)> out;
    for (int i : keep) out.push_back(std::move(v[static_cast<std::size_t>(i)]));
    v = std::move(out);
  };
  pick(s.names), pick(s.takes), pick(s.clips), pick(s.keyframes), pick(s.warps), pick(s.aligned);
  const auto rows = static_cast<Eigen::Index>(keep.size());
  auto pick_rows = [&](const auto& m) {
    std::remove_cvref_t<decltype(m)> out(rows, m.cols());
    for (Eigen::Index k = 0; k < rows; ++k) out.row(k) = m.row(keep[static_cast<std::size_t>(k)]);
    return out;
  };
  s.controls = pick_rows(s.controls);
  s.reference = new_index[static_cast<std::size_t>(s.reference)];
  const align::PoseFeatures ref_features(s.clips[s.reference], as.distance, s.names[s.reference]);
  if (new_reference) {
    pose_vectors(ref_features, as, s);
    return;
  }
  // The reference stands: the others' pose vectors as they were, the merged ones the exact means
  // (and their per-pose scalar measured on the aligned mean).
  for (int t = 0; t < T; ++t) {
    s.values[t] = pick_rows(s.values[t]);
    Eigen::VectorXd scalar(rows);
    for (Eigen::Index k = 0; k < rows; ++k)
      scalar[k] = s.pose_scalar[t][keep[static_cast<std::size_t>(k)]];
    s.pose_scalar[t] = std::move(scalar);
  }
  Eigen::MatrixXd values;
  Eigen::VectorXd scalar;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    const int k = new_index[static_cast<std::size_t>(groups[g][0])];
    clip_pose_vectors(s, ref_features, as, s.aligned[k], s.warps[k], s.names[k], values, scalar);
    for (int t = 0; t < T; ++t) {
      s.values[t].row(k) = means[g].row(t);
      s.pose_scalar[t][k] = scalar[t];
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
  const std::vector<std::vector<int>> takes = measure_controls(manifest, s);
  check_normalized_controls(manifest, s);
  choose_reference(manifest, s);
  const align::AlignSettings as = align_settings(manifest, s);
  const Motion& ref = s.clips[s.reference];
  if (ref.frames < 2)
    fail(clip_where(manifest, manifest.clips[s.reference]), "reference has < 2 frames");
  const align::PoseFeatures ref_features(ref, as.distance, s.names[s.reference]);
  align_to_reference(ref_features, as, s, progress);
  pose_vectors(ref_features, as, s);
  if (!takes.empty()) merge_takes(takes, as, s);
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
