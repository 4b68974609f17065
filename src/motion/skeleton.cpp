#include "gmi/motion/skeleton.hpp"

#include <unordered_map>

#include "gmi/core/error.hpp"

namespace gmi {

Vec3 up_vector(UpAxis up) {
  return up == UpAxis::Y ? Vec3::UnitY() : Vec3::UnitZ();
}
Vec3 forward_vector(UpAxis up) {
  return up == UpAxis::Y ? Vec3::UnitZ() : Vec3::UnitY();
}

Skeleton::Skeleton(std::vector<SkeletonJoint> joints, UpAxis up)
    : joints_(std::move(joints)), up_(up) {
  std::unordered_map<std::string, int> seen;
  for (int i = 0; i < size(); ++i) {
    const SkeletonJoint& j = joints_[static_cast<std::size_t>(i)];
    if (j.parent >= i || j.parent < -1)
      fail(
          "skeleton",
          "joint " + std::to_string(i) + " '" + j.name + "' has parent " + std::to_string(j.parent),
          "parents precede children (-1 for a root)");
    auto [it, inserted] = seen.emplace(j.name, i);
    if (!inserted)
      fail("skeleton", "joints " + std::to_string(it->second) + " and " + std::to_string(i) +
                           " are both named '" + j.name + "'");
  }
}

std::optional<int> Skeleton::find(const std::string& name) const {
  for (int i = 0; i < size(); ++i)
    if (joints_[static_cast<std::size_t>(i)].name == name) return i;
  return std::nullopt;
}

int Skeleton::index(const std::string& name) const {
  if (auto i = find(name)) return *i;
  std::string list;
  for (const auto& j : joints_) {
    if (!list.empty()) list += ", ";
    list += j.name;
  }
  fail("skeleton", "no joint named '" + name + "'", "joints are: " + list);
}

bool Skeleton::same_topology(const Skeleton& other, std::string* why) const {
  const int n = std::min(size(), other.size());
  for (int i = 0; i < n; ++i) {
    const auto& a = joints_[static_cast<std::size_t>(i)];
    const auto& b = other.joints_[static_cast<std::size_t>(i)];
    if (a.name != b.name) {
      if (why) *why = "joint " + std::to_string(i) + ": '" + a.name + "' vs '" + b.name + "'";
      return false;
    }
    if (a.parent != b.parent) {
      auto pname = [](const Skeleton& s, int p) {
        return p < 0 ? std::string("(none)") : "'" + s.joint(p).name + "'";
      };
      if (why)
        *why = "joint " + std::to_string(i) + " '" + a.name + "': parent " +
               pname(*this, a.parent) + " vs " + pname(other, b.parent);
      return false;
    }
  }
  if (size() != other.size()) {
    if (why) {
      const bool mine = size() > other.size();
      *why = "joint " + std::to_string(n) + ": '" +
             (mine ? joints_[static_cast<std::size_t>(n)].name : "(none)") + "' vs '" +
             (mine ? "(none)" : other.joints_[static_cast<std::size_t>(n)].name) + "' (" +
             std::to_string(size()) + " vs " + std::to_string(other.size()) + " joints)";
    }
    return false;
  }
  return true;
}

}  // namespace gmi
