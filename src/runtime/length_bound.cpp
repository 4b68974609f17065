#include "gmi/runtime/length_bound.hpp"

#include <algorithm>

namespace gmi {

LengthBound length_bound(const Eigen::Ref<const Eigen::VectorXd>& sample_lengths) {
  LengthBound b;
  if (sample_lengths.size() == 0) return b;
  b.lower = sample_lengths.minCoeff() / kLengthFactor;
  b.upper = sample_lengths.maxCoeff() * kLengthFactor;
  return b;
}

bool clamp_length(Eigen::Ref<Eigen::VectorXd> a, const LengthBound& bound) {
  const Eigen::Index T = a.size();
  if (T < 2) return false;
  const double length = a[T - 1];
  const double target = std::clamp(length, bound.lower, bound.upper);
  if (target == length || !(length > 0)) return false;
  a *= target / length;
  a[T - 1] = target;
  return true;
}

}  // namespace gmi
