#pragma once
// Quadratic forms k_q^T M k_q of many kernel vectors at once, M = K^-1 of a kriging system: the
// kernels of geostat::FactoredKriging::variances (the kriging variances of a query batch: the
// reliability map, `gmi geostat krige` through KrigingBatch). Internal to geostat: no other module
// calls them.

#include <cstddef>

namespace gmi::geostat::detail {

// True when quadratic_forms_avx2 may run: an x86-64 GCC/Clang build, a CPU with AVX2 and FMA
// (checked once, at run time; the rest of gmi keeps the baseline instruction set), and no
// environment variable GMI_NO_AVX2 (set, it keeps the fallback: tests/interp runs the reliability
// tests both ways).
bool quadratic_forms_fast();

// forms[q] = k_q^T M k_q for q < s4 (a multiple of 4). M: n1p x n1p column-major, symmetric,
// n1p a multiple of 8, zero beyond the system's size; k: n1p x s4 column-major (column q = k_q,
// zero beyond the system's size). Only when quadratic_forms_fast().
void quadratic_forms_avx2(const double* m, std::ptrdiff_t n1p, const double* k, std::ptrdiff_t s4,
                          double* forms);

// norms[q] = sum_i sign[i] (L c_q)_i^2 for q < s4 (a multiple of 4): L n8 x n8 column-major,
// lower triangular (zero above the diagonal and beyond the system's size), n8 a multiple of 8;
// sign: n8 entries (e.g. -1, +1, 0 for padding); c: n8 x s4 column-major (zero beyond the
// system's size). KrigingBatch's variances (L: the covariance form's triangular transform).
// Only when quadratic_forms_fast().
void lower_triangular_norms_avx2(const double* l, const double* sign, std::ptrdiff_t n8,
                                 const double* c, std::ptrdiff_t s4, double* norms);

// h[i] = |x_i - q| for the n samples x_i (points: n x d column-major) and the query q (d
// coordinates), the squares summed coordinate by coordinate in order (the same doubles as the
// Eigen expression of the fallback); returns the first i with h[i] == 0, or -1. KrigingBatch's
// distances. Only when quadratic_forms_fast().
std::ptrdiff_t sample_distances_avx2(const double* points, std::ptrdiff_t n, std::ptrdiff_t d,
                                     const double* q, double* h);

// out[i] = 1 - g[i] s for i < n (the product rounded, then the difference: the doubles of the
// Eigen expression of the fallback). KrigingBatch's covariances from the variogram values. Only
// when quadratic_forms_fast().
void one_minus_scaled_avx2(const double* g, double s, double* out, std::ptrdiff_t n);

}  // namespace gmi::geostat::detail
