#include "gmi/geostat/quadratic_forms.hpp"

#include <cstdlib>

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define GMI_QUADRATIC_FORMS_AVX2 1
#include <immintrin.h>
#endif

namespace gmi::geostat::detail {

#ifdef GMI_QUADRATIC_FORMS_AVX2

bool quadratic_forms_fast() {
  static const bool yes = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") &&
                          std::getenv("GMI_NO_AVX2") == nullptr;
  return yes;
}

namespace {
__attribute__((target("avx2,fma"))) double quadratic_forms_hsum(__m256d v) {
  const __m128d lo = _mm256_castpd256_pd128(v), hi = _mm256_extractf128_pd(v, 1);
  const __m128d s = _mm_add_pd(lo, hi);
  return _mm_cvtsd_f64(_mm_add_sd(s, _mm_unpackhi_pd(s, s)));
}

// The kernels' shared inner loop: for one block of 8 rows of a column-major matrix (block: its
// first row's entry in column 0, stride: the column length), the products of its columns
// 0..j_end-1 with four vectors v[q]: a[q] holds rows 0..3 of the block's product with v[q],
// b[q] rows 4..7. Each entry of the block is loaded once for the four vectors.
struct QuadraticFormsRows {
  __m256d a[4], b[4];
};
__attribute__((target("avx2,fma"))) inline QuadraticFormsRows quadratic_forms_rows(
    const double* block, std::ptrdiff_t stride, std::ptrdiff_t j_end, const double* const v[4]) {
  QuadraticFormsRows r;
  for (int q = 0; q < 4; ++q) r.a[q] = r.b[q] = _mm256_setzero_pd();
  const double* col = block;
  for (std::ptrdiff_t j = 0; j < j_end; ++j, col += stride) {
    const __m256d m0 = _mm256_loadu_pd(col), m1 = _mm256_loadu_pd(col + 4);
    for (int q = 0; q < 4; ++q) {
      const __m256d x = _mm256_broadcast_sd(v[q] + j);
      r.a[q] = _mm256_fmadd_pd(m0, x, r.a[q]);
      r.b[q] = _mm256_fmadd_pd(m1, x, r.b[q]);
    }
  }
  return r;
}
}  // namespace

// Four queries at a time; for each block of 8 rows i, y = M(i, :) k over every column j (8
// accumulators: 2 row halves x 4 queries, M(i..i+7, j) contiguous since M is symmetric and
// column-major), then forms += k(i..i+7) . y. Every entry of M is loaded once per 4 queries.
__attribute__((target("avx2,fma"))) void quadratic_forms_avx2(const double* m, std::ptrdiff_t n1p,
                                                             const double* k, std::ptrdiff_t s4,
                                                             double* forms) {
  for (std::ptrdiff_t q = 0; q < s4; q += 4) {
    const double* const v[4] = {k + q * n1p, k + (q + 1) * n1p, k + (q + 2) * n1p,
                                k + (q + 3) * n1p};
    __m256d f[4] = {_mm256_setzero_pd(), _mm256_setzero_pd(), _mm256_setzero_pd(),
                    _mm256_setzero_pd()};
    for (std::ptrdiff_t i = 0; i < n1p; i += 8) {
      const QuadraticFormsRows y = quadratic_forms_rows(m + i, n1p, n1p, v);
      for (int r = 0; r < 4; ++r) {
        f[r] = _mm256_fmadd_pd(y.a[r], _mm256_loadu_pd(v[r] + i), f[r]);
        f[r] = _mm256_fmadd_pd(y.b[r], _mm256_loadu_pd(v[r] + i + 4), f[r]);
      }
    }
    for (int r = 0; r < 4; ++r) forms[q + r] = quadratic_forms_hsum(f[r]);
  }
}

// Four queries at a time; for each block of 8 rows i, y = L(i..i+7, 0..i+7) c over the columns
// up to the block's last row (L lower triangular, zero above its diagonal), then
// norms += sign(i..i+7) . y^2. Every stored entry of L is loaded once per 4 queries.
__attribute__((target("avx2,fma"))) void lower_triangular_norms_avx2(const double* l,
                                                                    const double* sign,
                                                                    std::ptrdiff_t n8,
                                                                    const double* c,
                                                                    std::ptrdiff_t s4,
                                                                    double* norms) {
  for (std::ptrdiff_t q = 0; q < s4; q += 4) {
    const double* const v[4] = {c + q * n8, c + (q + 1) * n8, c + (q + 2) * n8, c + (q + 3) * n8};
    __m256d f[4] = {_mm256_setzero_pd(), _mm256_setzero_pd(), _mm256_setzero_pd(),
                    _mm256_setzero_pd()};
    for (std::ptrdiff_t i = 0; i < n8; i += 8) {
      const QuadraticFormsRows y = quadratic_forms_rows(l + i, n8, i + 8, v);
      const __m256d s0 = _mm256_loadu_pd(sign + i), s1 = _mm256_loadu_pd(sign + i + 4);
      for (int r = 0; r < 4; ++r) {
        f[r] = _mm256_fmadd_pd(_mm256_mul_pd(s0, y.a[r]), y.a[r], f[r]);
        f[r] = _mm256_fmadd_pd(_mm256_mul_pd(s1, y.b[r]), y.b[r], f[r]);
      }
    }
    for (int r = 0; r < 4; ++r) norms[q + r] = quadratic_forms_hsum(f[r]);
  }
}

// h[i] = sqrt(sum_a (points[a n + i] - q[a])^2), the coordinates' squares summed in order a = 0, 1,
// .. (the order of the Eigen loop of the fallback, so the distances agree bit for bit: no FMA in
// this function's target, sqrt is exact). Returns the first i with h[i] == 0, or -1.
__attribute__((target("avx2"))) std::ptrdiff_t sample_distances_avx2(const double* points,
                                                                     std::ptrdiff_t n,
                                                                     std::ptrdiff_t d,
                                                                     const double* q, double* h) {
  const std::ptrdiff_t n4 = n - n % 4;
  const __m256d zero = _mm256_setzero_pd();
  std::ptrdiff_t first = -1;
  for (std::ptrdiff_t i = 0; i < n4; i += 4) {
    __m256d t = _mm256_sub_pd(_mm256_loadu_pd(points + i), _mm256_set1_pd(q[0]));
    __m256d s = _mm256_mul_pd(t, t);
    for (std::ptrdiff_t a = 1; a < d; ++a) {
      t = _mm256_sub_pd(_mm256_loadu_pd(points + a * n + i), _mm256_set1_pd(q[a]));
      s = _mm256_add_pd(s, _mm256_mul_pd(t, t));
    }
    const int hit = _mm256_movemask_pd(_mm256_cmp_pd(s, zero, _CMP_EQ_OQ));
    if (hit != 0 && first < 0) first = i + __builtin_ctz(static_cast<unsigned>(hit));
    _mm256_storeu_pd(h + i, _mm256_sqrt_pd(s));
  }
  for (std::ptrdiff_t i = n4; i < n; ++i) {
    double t = points[i] - q[0];
    double s = t * t;
    for (std::ptrdiff_t a = 1; a < d; ++a) {
      t = points[a * n + i] - q[a];
      s += t * t;
    }
    if (s == 0 && first < 0) first = i;
    h[i] = __builtin_sqrt(s);
  }
  return first;
}

// out[i] = 1 - g[i] s, a product then a difference (no FMA in this target: the doubles of the
// Eigen expression of the fallback).
__attribute__((target("avx2"))) void one_minus_scaled_avx2(const double* g, double s, double* out,
                                                           std::ptrdiff_t n) {
  const std::ptrdiff_t n4 = n - n % 4;
  const __m256d one = _mm256_set1_pd(1.0), sv = _mm256_set1_pd(s);
  for (std::ptrdiff_t i = 0; i < n4; i += 4)
    _mm256_storeu_pd(out + i, _mm256_sub_pd(one, _mm256_mul_pd(_mm256_loadu_pd(g + i), sv)));
  for (std::ptrdiff_t i = n4; i < n; ++i) out[i] = 1.0 - g[i] * s;
}

#else

bool quadratic_forms_fast() { return false; }
void quadratic_forms_avx2(const double*, std::ptrdiff_t, const double*, std::ptrdiff_t,
                          double*) {}
void lower_triangular_norms_avx2(const double*, const double*, std::ptrdiff_t, const double*,
                                 std::ptrdiff_t, double*) {}
std::ptrdiff_t sample_distances_avx2(const double*, std::ptrdiff_t, std::ptrdiff_t, const double*,
                                     double*) {
  return -1;
}
void one_minus_scaled_avx2(const double*, double, double*, std::ptrdiff_t) {}

#endif

}  // namespace gmi::geostat::detail
