// The long check of gmi::geostat::write_shortest (`gmi geostat`'s number printing) against
// std::to_chars, whose characters it must give: RUNS x 8 values (default 10^7 x 8) of the kinds
// gmi prints, random bits within and around its own path's domain and over all doubles, short
// decimals and their neighbours, powers of two and the domain's edges; then both functions'
// time per number on values like a kriging variance. Exit status 1 on any mismatch.
//   build/release/experiments/shortest_check/gmi_shortest_check [RUNS]

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <vector>

#include "gmi/geostat/csv.hpp"

namespace {

long shortest_check_bad = 0;

void shortest_check_one(double v) {
  char a[64], b[64];
  char* const ea = gmi::geostat::write_shortest(a, v);
  char* const eb = std::to_chars(b, b + sizeof b, v).ptr;
  if (ea - a != eb - b || std::memcmp(a, b, static_cast<std::size_t>(ea - a)) != 0) {
    if (shortest_check_bad < 20)
      std::printf("MISMATCH %.17g: write_shortest '%.*s', std::to_chars '%.*s'\n", v,
                  static_cast<int>(ea - a), a, static_cast<int>(eb - b), b);
    ++shortest_check_bad;
  }
}

}  // namespace

int main(int argc, char** argv) {
  const long runs = argc > 1 ? std::atol(argv[1]) : 10000000;
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u01(0, 1), wide(-1e3, 1e3);
  std::uniform_int_distribution<int> exponent(-12, 52);
  for (long i = 0; i < runs; ++i) {
    shortest_check_one(u01(rng));
    shortest_check_one(wide(rng));
    std::uint64_t bits = (rng() & ((std::uint64_t{1} << 52) - 1)) |
                         (static_cast<std::uint64_t>(1023 + exponent(rng)) << 52) |
                         (rng() & (std::uint64_t{1} << 63));
    double v;
    std::memcpy(&v, &bits, sizeof v);
    shortest_check_one(v);
    const double d =
        static_cast<double>(rng() % 100000) / std::pow(10.0, static_cast<double>(rng() % 9));
    shortest_check_one(d);
    shortest_check_one(std::nextafter(d, 0.0));
    shortest_check_one(std::nextafter(d, 1e300));
    bits = rng();
    std::memcpy(&v, &bits, sizeof v);
    if (std::isfinite(v)) shortest_check_one(v);
    shortest_check_one(std::ldexp(u01(rng) + 1.0, exponent(rng)) * (i % 2 ? 1 : -1));
  }
  for (int e = -12; e < 52; ++e) {
    const double p = std::ldexp(1.0, e);
    for (double x : {p, -p, std::nextafter(p, 0.0), std::nextafter(p, 1e300)}) shortest_check_one(x);
  }
  for (const double edge : {1e-3, 1e15}) {
    double lo = edge, hi = edge;
    for (int k = 0; k < 100000; ++k) {
      shortest_check_one(lo);
      shortest_check_one(hi);
      lo = std::nextafter(lo, 0.0);
      hi = std::nextafter(hi, 1e300);
    }
  }
  std::printf("checked %ld values: %ld mismatches\n", runs * 8 + 64 * 4 + 400000,
              shortest_check_bad);
  // Time per number on values like a kriging variance (the faster of 5 passes each).
  std::vector<double> xs(300000);
  for (double& x : xs) x = 0.3 * u01(rng);
  char buf[64];
  std::size_t total = 0;
  double best_mine = 1e30, best_std = 1e30;
  for (int rep = 0; rep < 5; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
    for (const double x : xs)
      total += static_cast<std::size_t>(gmi::geostat::write_shortest(buf, x) - buf);
    const auto t1 = std::chrono::steady_clock::now();
    for (const double x : xs)
      total += static_cast<std::size_t>(std::to_chars(buf, buf + sizeof buf, x).ptr - buf);
    const auto t2 = std::chrono::steady_clock::now();
    best_mine = std::min(best_mine, std::chrono::duration<double, std::nano>(t1 - t0).count());
    best_std = std::min(best_std, std::chrono::duration<double, std::nano>(t2 - t1).count());
  }
  std::printf("ns per number: write_shortest %.1f, std::to_chars %.1f (%zu characters)\n",
              best_mine / static_cast<double>(xs.size()), best_std / static_cast<double>(xs.size()),
              total);
  return shortest_check_bad == 0 ? 0 : 1;
}
