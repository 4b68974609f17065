#include "vector_exp.hpp"

#include <cmath>
#include <cstdlib>

#if defined(__x86_64__) && defined(__GLIBC__) && (defined(__GNUC__) || defined(__clang__))
#define GMI_VECTOR_EXP_LIBMVEC 1
#include <immintrin.h>
#endif

namespace gmi::geostat::detail {

#ifdef GMI_VECTOR_EXP_LIBMVEC
namespace {

extern "C" __attribute__((target("avx2,fma"))) __m256d _ZGVdN4v_exp(__m256d);

__attribute__((target("avx2,fma"))) void vector_exp_avx2(double* v, std::size_t n4) {
  for (std::size_t i = 0; i < n4; i += 4) _mm256_storeu_pd(v + i, _ZGVdN4v_exp(_mm256_loadu_pd(v + i)));
}

bool vector_exp_has_avx2() {
  static const bool yes = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") &&
                          std::getenv("GMI_NO_AVX2") == nullptr;
  return yes;
}

__attribute__((target("avx2,fma"))) void vector_exp_stable_avx2(const double* h, double* out,
                                                                std::size_t n4, double theta0,
                                                                double theta1, double theta2,
                                                                int kind) {
  const __m256d inv = _mm256_set1_pd(1.0 / theta2), t0 = _mm256_set1_pd(theta0),
                t1 = _mm256_set1_pd(theta1), one = _mm256_set1_pd(1.0),
                zero = _mm256_setzero_pd();
  for (std::size_t i = 0; i < n4; i += 4) {
    const __m256d hv = _mm256_loadu_pd(h + i);
    const __m256d x = _mm256_mul_pd(hv, inv);
    __m256d a;
    switch (kind) {
      case 0:  // p = 0.5
        a = _mm256_sqrt_pd(x);
        break;
      case 1:  // p = 1
        a = x;
        break;
      case 2:  // p = 1.5
        a = _mm256_mul_pd(x, _mm256_sqrt_pd(x));
        break;
      default:  // p = 2
        a = _mm256_mul_pd(x, x);
        break;
    }
    const __m256d e = _ZGVdN4v_exp(_mm256_sub_pd(zero, a));
    const __m256d g = _mm256_add_pd(t0, _mm256_mul_pd(t1, _mm256_sub_pd(one, e)));
    // 0 on a sample (h <= 0; a NaN h keeps the NaN, as the scalar path does).
    _mm256_storeu_pd(out + i, _mm256_blendv_pd(g, zero, _mm256_cmp_pd(hv, zero, _CMP_LE_OQ)));
  }
}

}  // namespace
#endif

std::size_t stable_variogram_avx2(const double* h, double* out, std::size_t n, double theta0,
                                  double theta1, double theta2, double p) {
#ifdef GMI_VECTOR_EXP_LIBMVEC
  const int kind = p == 0.5 ? 0 : p == 1.0 ? 1 : p == 1.5 ? 2 : p == 2.0 ? 3 : -1;
  if (kind < 0 || n == 0 || !vector_exp_has_avx2()) return 0;
  const std::size_t n4 = n - n % 4;
  vector_exp_stable_avx2(h, out, n4, theta0, theta1, theta2, kind);
  if (n4 < n) {
    // The last n % 4 entries through the same vector exp (padded), so that every entry's value
    // depends on its h alone, not on its place in the array: a kriging matrix row and the
    // gamma* of a query on that sample agree bit for bit, and the variance there is exactly 0.
    double hb[4] = {0, 0, 0, 0}, ob[4];
    for (std::size_t k = n4; k < n; ++k) hb[k - n4] = h[k];
    vector_exp_stable_avx2(hb, ob, 4, theta0, theta1, theta2, kind);
    for (std::size_t k = n4; k < n; ++k) out[k] = ob[k - n4];
  }
  return n;
#else
  (void)h, (void)out, (void)n, (void)theta0, (void)theta1, (void)theta2, (void)p;
  return 0;
#endif
}

void exp_inplace(double* v, std::size_t n) {
  std::size_t i = 0;
#ifdef GMI_VECTOR_EXP_LIBMVEC
  if (n > 0 && vector_exp_has_avx2()) {
    const std::size_t n4 = n - n % 4;
    vector_exp_avx2(v, n4);
    if (n4 < n) {  // the tail through the same vector exp (padded): a value's exp never depends
                   // on its place in the array
      double b[4] = {0, 0, 0, 0};
      for (std::size_t k = n4; k < n; ++k) b[k - n4] = v[k];
      vector_exp_avx2(b, 4);
      for (std::size_t k = n4; k < n; ++k) v[k] = b[k - n4];
    }
    return;
  }
#endif
  for (; i < n; ++i) v[i] = std::exp(v[i]);
}

}  // namespace gmi::geostat::detail
