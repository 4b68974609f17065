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

}  // namespace
#endif

void exp_inplace(double* v, std::size_t n) {
  std::size_t i = 0;
#ifdef GMI_VECTOR_EXP_LIBMVEC
  if (n >= 4 && vector_exp_has_avx2()) {
    i = n - n % 4;
    vector_exp_avx2(v, i);
  }
#endif
  for (; i < n; ++i) v[i] = std::exp(v[i]);
}

}  // namespace gmi::geostat::detail
