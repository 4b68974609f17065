#pragma once
// The radial basis of the RBF baseline (Rose et al. 1998), shared by the builder (its N x N system)
// and the Synthesizer (its per-query basis vector).

namespace gmi {

// The uniform cubic B-spline of support radius r > 0 at distance d >= 0: B(d / r) with
// B(x) = 2/3 - 4x^2 + 4x^3 for x < 1/2, (4/3)(1 - x)^3 for 1/2 <= x < 1, 0 beyond. Same unit for d
// and r (the builder's normalized control units).
double rbf_basis(double d, double r);

}  // namespace gmi
