#pragma once
// exp() of many values at once for the variogram models (internal to gmi::geostat).

#include <cstddef>

namespace gmi::geostat::detail {

// v[i] = exp(v[i]) for i < n. On x86-64 glibc with AVX2 and FMA (checked at run time), every
// entry goes through glibc's vector exp (libmvec, _ZGVdN4v_exp: within 4 ulp; libm.so's linker
// script links it as needed), the last n % 4 in a padded block; elsewhere, or with the
// environment variable GMI_NO_AVX2 set, std::exp throughout. Either way an entry's result depends
// on its value alone, never on its place in the array or the array's length. About four times faster than a loop of std::exp on the development
// machine (a reliability map evaluates about 10^8 of them).
void exp_inplace(double* v, std::size_t n);

// The stable model gamma(h) = theta0 + theta1 (1 - exp(-(h * (1 / theta2))^p)), 0 where h <= 0,
// for p in {0.5, 1, 1.5, 2}, over all n entries in AVX2 (glibc's vector exp as above, the tail
// padded); returns how many entries it wrote: n, or 0 (no AVX2, another p, or GMI_NO_AVX2), the
// caller then computing them all. out may alias h.
std::size_t stable_variogram_avx2(const double* h, double* out, std::size_t n, double theta0,
                                  double theta1, double theta2, double p);

}  // namespace gmi::geostat::detail
