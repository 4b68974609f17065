#include "gmi/motion/bvh_io.hpp"

#include <array>
#include <cmath>

#include "gmi/core/error.hpp"

namespace gmi {
namespace {

// The Euler order whose first axes are `listed` (distinct, 0..3 of them), completed with the
// missing axes in X, Y, Z order.
EulerOrder completed_order(const std::vector<int>& listed) {
  std::array<int, 3> axes{};
  std::size_t n = 0;
  for (int a : listed) axes[n++] = a;
  for (int a = 0; a < 3 && n < 3; ++a) {
    bool used = false;
    for (int b : listed) used = used || a == b;
    if (!used) axes[n++] = a;
  }
  for (int i = 0; i < 6; ++i) {
    const auto o = static_cast<EulerOrder>(i);
    if (euler_axis(o, 0) == axes[0] && euler_axis(o, 1) == axes[1] && euler_axis(o, 2) == axes[2])
      return o;
  }
  return EulerOrder::ZXY;  // unreachable: every permutation is one of the six orders
}

Quat axis_rotation(int axis, double degrees) {
  return Quat(Eigen::AngleAxisd(degrees * (3.14159265358979323846 / 180.0), Vec3::Unit(axis)));
}

}  // namespace

Motion motion_from_bvh(const bvh::Document& doc, UpAxis up) {
  if (doc.joints.empty()) fail("BVH document", "no joints");
  if (doc.frames.cols() != doc.channel_count())
    fail("BVH document", "frame table has " + std::to_string(doc.frames.cols()) + " columns for " +
                             std::to_string(doc.channel_count()) + " channels");
  std::vector<SkeletonJoint> joints;
  joints.reserve(doc.joints.size());
  for (const bvh::Joint& bj : doc.joints) {
    SkeletonJoint j;
    j.name = bj.name;
    j.parent = bj.parent;
    j.offset = bj.offset;
    j.has_end_site = bj.has_end_site;
    j.end_site = bj.end_site;
    j.channels = bj.channels;
    std::vector<int> rot_axes;
    for (bvh::ChannelType c : bj.channels) {
      if (bvh::is_position(c))
        j.has_position = true;
      else
        rot_axes.push_back(bvh::channel_axis(c));
    }
    j.has_rotation = !rot_axes.empty();
    j.rotation_order = completed_order(rot_axes);
    joints.push_back(std::move(j));
  }

  check_motion_size("BVH document", doc.frame_count(), static_cast<int>(doc.joints.size()));
  Motion m;
  m.skeleton = std::make_shared<const Skeleton>(std::move(joints), up);
  m.frame_time = doc.frame_time;
  m.frames = doc.frame_count();
  const int n = m.joints();
  m.translations.resize(static_cast<std::size_t>(m.frames) * n);
  m.rotations.resize(static_cast<std::size_t>(m.frames) * n);
  for (int f = 0; f < m.frames; ++f) {
    for (int j = 0; j < n; ++j) {
      const bvh::Joint& bj = doc.joints[static_cast<std::size_t>(j)];
      Vec3 t = bj.offset;  // replaced component-wise by position channels
      Quat q = Quat::Identity();
      for (std::size_t k = 0; k < bj.channels.size(); ++k) {
        const double v = doc.frames(f, bj.first_channel + static_cast<Eigen::Index>(k));
        const bvh::ChannelType c = bj.channels[k];
        if (bvh::is_position(c))
          t[bvh::channel_axis(c)] = v;
        else
          q = q * axis_rotation(bvh::channel_axis(c), v);
      }
      m.translation(f, j) = t;
      m.rotation(f, j) = q.normalized();
    }
  }
  return m;
}

bvh::Document motion_to_bvh(const Motion& motion, const MotionWriteOptions& options) {
  if (!motion.skeleton) fail("motion_to_bvh", "motion has no skeleton");
  if (!(options.scale > 0) || !std::isfinite(options.scale))
    fail("motion_to_bvh", "scale " + shortest(options.scale) + " is invalid",
         "use a finite number > 0");
  const double scale = options.scale;
  const Skeleton& sk = *motion.skeleton;
  const int n = sk.size();
  bvh::Document doc;
  doc.frame_time = motion.frame_time;
  std::vector<EulerOrder> orders(static_cast<std::size_t>(n));
  int col = 0;
  for (int j = 0; j < n; ++j) {
    const SkeletonJoint& sj = sk.joint(j);
    bvh::Joint bj;
    bj.name = sj.name;
    bj.parent = sj.parent;
    bj.offset = sj.offset * scale;
    bj.has_end_site = sj.has_end_site;
    bj.end_site = sj.end_site * scale;
    orders[static_cast<std::size_t>(j)] = sj.rotation_order;
    if (options.rotation_order && sj.has_rotation) {
      orders[static_cast<std::size_t>(j)] = *options.rotation_order;
      for (bvh::ChannelType c : sj.channels)
        if (bvh::is_position(c)) bj.channels.push_back(c);
      for (int i = 0; i < 3; ++i)
        bj.channels.push_back(
            static_cast<bvh::ChannelType>(3 + euler_axis(*options.rotation_order, i)));
    } else {
      bj.channels = sj.channels;
    }
    bj.first_channel = col;
    col += static_cast<int>(bj.channels.size());
    doc.joints.push_back(std::move(bj));
  }
  doc.frames.resize(motion.frames, col);
  std::vector<Vec3> previous(static_cast<std::size_t>(n));
  for (int f = 0; f < motion.frames; ++f) {
    for (int j = 0; j < n; ++j) {
      const bvh::Joint& bj = doc.joints[static_cast<std::size_t>(j)];
      const EulerOrder order = orders[static_cast<std::size_t>(j)];
      Vec3& angles = previous[static_cast<std::size_t>(j)];
      const Quat& q = motion.rotation(f, j);
      angles = f == 0 ? quat_to_euler(q, order) : quat_to_euler_near(q, order, angles);
      const Vec3& t = motion.translation(f, j);
      for (std::size_t k = 0; k < bj.channels.size(); ++k) {
        const bvh::ChannelType c = bj.channels[k];
        const int axis = bvh::channel_axis(c);
        double v = 0;
        if (bvh::is_position(c)) {
          v = t[axis] * scale;
        } else {
          for (int i = 0; i < 3; ++i)
            if (euler_axis(order, i) == axis) v = angles[i];
        }
        doc.frames(f, bj.first_channel + static_cast<Eigen::Index>(k)) = v;
      }
    }
  }
  return doc;
}

Motion load_bvh(const std::filesystem::path& path, UpAxis up) {
  const bvh::Document doc = bvh::read(path);
  try {
    return motion_from_bvh(doc, up);
  } catch (const Error& e) {
    fail(path.string(), e.what());
  }
}

void save_bvh(const Motion& motion, const std::filesystem::path& path,
              const MotionWriteOptions& options) {
  bvh::write(motion_to_bvh(motion, options), path, bvh::WriteOptions{options.precision});
}

}  // namespace gmi
