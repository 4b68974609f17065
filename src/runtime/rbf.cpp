#include "gmi/runtime/rbf.hpp"

namespace gmi {

double rbf_basis(double d, double r) {
  const double x = d / r;
  if (x < 0.5) return 2.0 / 3.0 - 4 * x * x + 4 * x * x * x;
  if (x < 1.0) return 4.0 / 3.0 * (1 - x) * (1 - x) * (1 - x);
  return 0.0;
}

}  // namespace gmi
