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
}  // namespace

// Four queries at a time; for each block of 8 rows i, y = M(i, :) k over every column j (8
// accumulators: 2 row halves x 4 queries, M(i..i+7, j) contiguous since M is symmetric and
// column-major), then forms += k(i..i+7) . y. Every entry of M is loaded once per 4 queries.
__attribute__((target("avx2,fma"))) void quadratic_forms_avx2(const double* m, std::ptrdiff_t n1p,
                                                             const double* k, std::ptrdiff_t s4,
                                                             double* forms) {
  for (std::ptrdiff_t q = 0; q < s4; q += 4) {
    const double* k0 = k + q * n1p;
    const double* k1 = k0 + n1p;
    const double* k2 = k1 + n1p;
    const double* k3 = k2 + n1p;
    __m256d f0 = _mm256_setzero_pd(), f1 = f0, f2 = f0, f3 = f0;
    for (std::ptrdiff_t i = 0; i < n1p; i += 8) {
      __m256d a0 = _mm256_setzero_pd(), a1 = a0, a2 = a0, a3 = a0;
      __m256d b0 = a0, b1 = a0, b2 = a0, b3 = a0;
      const double* col = m + i;
      for (std::ptrdiff_t j = 0; j < n1p; ++j, col += n1p) {
        const __m256d m0 = _mm256_loadu_pd(col), m1 = _mm256_loadu_pd(col + 4);
        __m256d x = _mm256_broadcast_sd(k0 + j);
        a0 = _mm256_fmadd_pd(m0, x, a0);
        b0 = _mm256_fmadd_pd(m1, x, b0);
        x = _mm256_broadcast_sd(k1 + j);
        a1 = _mm256_fmadd_pd(m0, x, a1);
        b1 = _mm256_fmadd_pd(m1, x, b1);
        x = _mm256_broadcast_sd(k2 + j);
        a2 = _mm256_fmadd_pd(m0, x, a2);
        b2 = _mm256_fmadd_pd(m1, x, b2);
        x = _mm256_broadcast_sd(k3 + j);
        a3 = _mm256_fmadd_pd(m0, x, a3);
        b3 = _mm256_fmadd_pd(m1, x, b3);
      }
      f0 = _mm256_fmadd_pd(a0, _mm256_loadu_pd(k0 + i), f0);
      f0 = _mm256_fmadd_pd(b0, _mm256_loadu_pd(k0 + i + 4), f0);
      f1 = _mm256_fmadd_pd(a1, _mm256_loadu_pd(k1 + i), f1);
      f1 = _mm256_fmadd_pd(b1, _mm256_loadu_pd(k1 + i + 4), f1);
      f2 = _mm256_fmadd_pd(a2, _mm256_loadu_pd(k2 + i), f2);
      f2 = _mm256_fmadd_pd(b2, _mm256_loadu_pd(k2 + i + 4), f2);
      f3 = _mm256_fmadd_pd(a3, _mm256_loadu_pd(k3 + i), f3);
      f3 = _mm256_fmadd_pd(b3, _mm256_loadu_pd(k3 + i + 4), f3);
    }
    forms[q] = quadratic_forms_hsum(f0);
    forms[q + 1] = quadratic_forms_hsum(f1);
    forms[q + 2] = quadratic_forms_hsum(f2);
    forms[q + 3] = quadratic_forms_hsum(f3);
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
    const double* c0 = c + q * n8;
    const double* c1 = c0 + n8;
    const double* c2 = c1 + n8;
    const double* c3 = c2 + n8;
    __m256d f0 = _mm256_setzero_pd(), f1 = f0, f2 = f0, f3 = f0;
    for (std::ptrdiff_t i = 0; i < n8; i += 8) {
      __m256d a0 = _mm256_setzero_pd(), a1 = a0, a2 = a0, a3 = a0;
      __m256d b0 = a0, b1 = a0, b2 = a0, b3 = a0;
      const double* col = l + i;
      for (std::ptrdiff_t j = 0; j < i + 8; ++j, col += n8) {
        const __m256d m0 = _mm256_loadu_pd(col), m1 = _mm256_loadu_pd(col + 4);
        __m256d x = _mm256_broadcast_sd(c0 + j);
        a0 = _mm256_fmadd_pd(m0, x, a0);
        b0 = _mm256_fmadd_pd(m1, x, b0);
        x = _mm256_broadcast_sd(c1 + j);
        a1 = _mm256_fmadd_pd(m0, x, a1);
        b1 = _mm256_fmadd_pd(m1, x, b1);
        x = _mm256_broadcast_sd(c2 + j);
        a2 = _mm256_fmadd_pd(m0, x, a2);
        b2 = _mm256_fmadd_pd(m1, x, b2);
        x = _mm256_broadcast_sd(c3 + j);
        a3 = _mm256_fmadd_pd(m0, x, a3);
        b3 = _mm256_fmadd_pd(m1, x, b3);
      }
      const __m256d s0 = _mm256_loadu_pd(sign + i), s1 = _mm256_loadu_pd(sign + i + 4);
      f0 = _mm256_fmadd_pd(_mm256_mul_pd(s0, a0), a0, f0);
      f0 = _mm256_fmadd_pd(_mm256_mul_pd(s1, b0), b0, f0);
      f1 = _mm256_fmadd_pd(_mm256_mul_pd(s0, a1), a1, f1);
      f1 = _mm256_fmadd_pd(_mm256_mul_pd(s1, b1), b1, f1);
      f2 = _mm256_fmadd_pd(_mm256_mul_pd(s0, a2), a2, f2);
      f2 = _mm256_fmadd_pd(_mm256_mul_pd(s1, b2), b2, f2);
      f3 = _mm256_fmadd_pd(_mm256_mul_pd(s0, a3), a3, f3);
      f3 = _mm256_fmadd_pd(_mm256_mul_pd(s1, b3), b3, f3);
    }
    norms[q] = quadratic_forms_hsum(f0);
    norms[q + 1] = quadratic_forms_hsum(f1);
    norms[q + 2] = quadratic_forms_hsum(f2);
    norms[q + 3] = quadratic_forms_hsum(f3);
  }
}

#else

bool quadratic_forms_fast() { return false; }
void quadratic_forms_avx2(const double*, std::ptrdiff_t, const double*, std::ptrdiff_t,
                          double*) {}
void lower_triangular_norms_avx2(const double*, const double*, std::ptrdiff_t, const double*,
                                 std::ptrdiff_t, double*) {}

#endif

}  // namespace gmi::geostat::detail
