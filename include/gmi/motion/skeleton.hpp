#pragma once
// Skeleton: joint names, parents, rest offsets, end sites and the BVH channel layout of each joint
// (kept so that a motion written back has the samples' own layout).

#include <optional>
#include <string>
#include <vector>

#include "gmi/bvh/document.hpp"
#include "gmi/math/rotation.hpp"

namespace gmi {

enum class UpAxis { Y, Z };
// Unit vector of the up axis, and a forward axis on the floor used for headings (Z for Y-up,
// Y for Z-up).
Vec3 up_vector(UpAxis up);
Vec3 forward_vector(UpAxis up);

struct SkeletonJoint {
  std::string name;
  int parent = -1;       // -1 for the root; parents always precede children
  Vec3 offset{0, 0, 0};  // rest translation from the parent, file units
  bool has_end_site = false;
  Vec3 end_site{0, 0, 0};
  // Channel layout for BVH output: the joint's full CHANNELS list in file order (positions and
  // rotations). has_position / has_rotation say whether any position / rotation channel is
  // listed; rotation_order is the order of the listed rotation channels, completed with the
  // missing axes in X, Y, Z order when fewer than 3 are listed (those angles are written as
  // nothing, so such a joint can only carry rotations about its listed axes).
  std::vector<bvh::ChannelType> channels;
  bool has_position = false;
  bool has_rotation = false;
  EulerOrder rotation_order = EulerOrder::ZXY;
};

class Skeleton {
 public:
  Skeleton() = default;
  // Throws gmi::Error when a parent does not precede its child, or two joints share a name.
  explicit Skeleton(std::vector<SkeletonJoint> joints, UpAxis up = UpAxis::Y);

  int size() const { return static_cast<int>(joints_.size()); }
  const SkeletonJoint& joint(int i) const { return joints_[i]; }
  const std::vector<SkeletonJoint>& joints() const { return joints_; }
  int parent(int i) const { return joints_[i].parent; }
  UpAxis up() const { return up_; }
  // Index of the joint with this name, or nullopt.
  std::optional<int> find(const std::string& name) const;
  // Throws gmi::Error naming the joint and the skeleton's joints when absent.
  int index(const std::string& name) const;
  // Same names and parents (offsets may differ). When not, `why` receives a description of the
  // first differing joint ("joint 5: 'LeftArm' vs 'LArm'").
  bool same_topology(const Skeleton& other, std::string* why = nullptr) const;

 private:
  std::vector<SkeletonJoint> joints_;
  UpAxis up_ = UpAxis::Y;
};

}  // namespace gmi
